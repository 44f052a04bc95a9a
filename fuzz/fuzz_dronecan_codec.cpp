// Fuzzes the DroneCAN serialization: message, protocol and service decoders on any payload (and
// the decode -> encode -> decode fixed point), float16 conversions, and the transport round
// trips: any payload split into frames by encode_transfer reassembles to the same bytes, any
// payload of up to 7 bytes as an anonymous frame arrives as the same anonymous transfer.
#include <cstdint>
#include <cstring>

#include "can/dronecan/bit_codec.hpp"
#include "can/dronecan/float16.hpp"
#include "can/dronecan/messages.hpp"
#include "can/dronecan/param.hpp"
#include "can/dronecan/protocol_types.hpp"
#include "can/dronecan/reassembler.hpp"
#include "fuzz_input.hpp"

namespace dc = adrc::can::dronecan;

namespace {

std::optional<dc::AcceptedType> accept_all(std::uint16_t, dc::TransferKind) noexcept {
  return dc::AcceptedType{0x0123456789ABCDEFULL, dc::kMaxTransferPayload};
}

template <class M>
void decode_fixed_point(const std::uint8_t* data, std::size_t size) {
  M m;
  if (dc::decode({data, size}, m) != dc::DecodeStatus::ok) return;
  dc::Payload p;
  const auto len = dc::encode(m, p);
  ADRC_FUZZ_CHECK(len.has_value());
  M m2;
  ADRC_FUZZ_CHECK(dc::decode({p.data(), *len}, m2) == dc::DecodeStatus::ok);
  dc::Payload p2;
  const auto len2 = dc::encode(m2, p2);
  ADRC_FUZZ_CHECK(len2 == len && std::memcmp(p.data(), p2.data(), *len) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  const std::uint8_t selector = data[0];
  const std::uint8_t priority = data[1] & 0x1F;
  const std::uint8_t node = static_cast<std::uint8_t>(1 + data[2] % 127);
  const std::uint8_t tid = data[3] & 0x1F;
  const std::uint8_t* payload = data + 4;
  const std::size_t len = size - 4;

  switch (selector % 16) {
    case 0:
      decode_fixed_point<dc::RawCommand>(payload, len);
      break;
    case 1:
      decode_fixed_point<dc::EscStatus>(payload, len);
      break;
    case 2:
      decode_fixed_point<dc::NodeStatus>(payload, len);
      break;
    case 3:
      decode_fixed_point<dc::ArmingStatus>(payload, len);
      break;
    case 4:
      decode_fixed_point<dc::Allocation>(payload, len);
      break;
    case 5:
      decode_fixed_point<dc::LogMessage>(payload, len);
      break;
    case 6:
      decode_fixed_point<dc::GetNodeInfo::Request>(payload, len);
      break;
    case 7:
      decode_fixed_point<dc::GetNodeInfo::Response>(payload, len);
      break;
    case 8:
      decode_fixed_point<dc::RestartNode::Request>(payload, len);
      break;
    case 9:
      decode_fixed_point<dc::RestartNode::Response>(payload, len);
      break;
    case 10:
      decode_fixed_point<dc::GetSet::Request>(payload, len);
      break;
    case 11:
      decode_fixed_point<dc::GetSet::Response>(payload, len);
      break;
    case 12:
      decode_fixed_point<dc::ExecuteOpcode::Request>(payload, len);
      break;
    case 13:
      decode_fixed_point<dc::ExecuteOpcode::Response>(payload, len);
      break;
    default:  // the same bytes through every decoder: none may crash
      decode_fixed_point<dc::GetSet::Response>(payload, len);
      decode_fixed_point<dc::GetNodeInfo::Response>(payload, len);
      decode_fixed_point<dc::LogMessage>(payload, len);
      break;
  }

  // Anonymous frames: any payload of up to 7 bytes round-trips as an anonymous transfer.
  if (len <= dc::kSingleFramePayload) {
    adrc::can::Frame f;
    const std::uint16_t disc = dc::anonymous_discriminator({payload, len});
    ADRC_FUZZ_CHECK(disc <= 0x3FFF);
    ADRC_FUZZ_CHECK(dc::encode_anonymous_transfer(selector & 3, priority, disc, tid, {payload, len}, f) ==
                    dc::TxStatus::ok);
    ADRC_FUZZ_CHECK(adrc::can::frame_is_valid(f));
    dc::Reassembler rx(dc::ReassemblerConfig{accept_all, 2'000'000, 0});
    dc::RxTransfer got;
    ADRC_FUZZ_CHECK(rx.accept(f, 0, got) == dc::RxStatus::complete);
    ADRC_FUZZ_CHECK(got.anonymous && got.source_node == 0 && got.data_type_id == (selector & 3));
    ADRC_FUZZ_CHECK(got.payload.size() == len &&
                    (len == 0 || std::memcmp(got.payload.data(), payload, len) == 0));
  }

  // float16: every non-NaN half survives the trip through float.
  for (std::size_t i = 0; i + 1 < len; i += 2) {
    const auto h = static_cast<std::uint16_t>(payload[i] | (payload[i + 1] << 8));
    const float f = dc::float16_to_float(h);
    if (f == f) ADRC_FUZZ_CHECK(dc::float16_from_float(f) == h);
  }

  // Bit codec: fields of widths taken from the input read back as written.
  std::array<std::uint8_t, 64> buf{};
  dc::BitWriter w(buf);
  std::uint64_t values[32];
  unsigned widths[32];
  std::size_t n = 0;
  for (std::size_t i = 0; i < len && n < 32; ++i) {
    widths[n] = 1 + payload[i] % 64;
    values[n] = (std::uint64_t{payload[i]} * 0x9E3779B97F4A7C15ULL) >> (64 - widths[n]);
    w.write_unsigned(values[n], widths[n]);
    if (!w.ok()) break;
    ++n;
  }
  dc::BitReader r(buf);
  for (std::size_t i = 0; i < n; ++i) ADRC_FUZZ_CHECK(r.read_unsigned(widths[i]) == values[i]);

  // Transport: split and reassemble.
  if (len <= dc::kMaxTransferPayload) {
    const bool service = (selector & 0x80) != 0;
    const dc::TxTransfer t{static_cast<std::uint16_t>(service ? data[2] : data[1] << 8 | data[2]),
                           0x0123456789ABCDEFULL,
                           priority,
                           service ? dc::TransferKind::service_request : dc::TransferKind::message,
                           node,
                           42,
                           tid};
    dc::TxFrames tx;
    ADRC_FUZZ_CHECK(dc::encode_transfer(t, {payload, len}, tx) == dc::TxStatus::ok);
    dc::Reassembler rx(dc::ReassemblerConfig{accept_all, 2'000'000, 42});
    dc::RxTransfer got;
    std::size_t complete = 0;
    for (std::size_t k = 0; k < tx.count; ++k) {
      ADRC_FUZZ_CHECK(adrc::can::frame_is_valid(tx.frames[k]));
      const dc::RxStatus s = rx.accept(tx.frames[k], k, got);
      ADRC_FUZZ_CHECK(s ==
                      (k + 1 == tx.count ? dc::RxStatus::complete : dc::RxStatus::in_progress));
      complete += s == dc::RxStatus::complete;
    }
    ADRC_FUZZ_CHECK(complete == 1);
    ADRC_FUZZ_CHECK(got.payload.size() == len);
    ADRC_FUZZ_CHECK(len == 0 || std::memcmp(got.payload.data(), payload, len) == 0);
    ADRC_FUZZ_CHECK(got.transfer_id == tid && got.source_node == node && got.priority == priority);
  }
  return 0;
}
