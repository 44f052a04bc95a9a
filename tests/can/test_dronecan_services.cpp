// The uavcan.protocol codecs (Allocation, LogMessage, GetNodeInfo, RestartNode, param.GetSet,
// param.ExecuteOpcode): golden payloads derived by hand from the DSDL (and cross-checked with an
// independent bit packer), the allocation exchange of the DroneCAN specification byte for byte,
// random round trips, and malformed, short and oversized payloads rejected with their status.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "can/dronecan/param.hpp"
#include "can/dronecan/protocol_types.hpp"
#include "can/dronecan/reassembler.hpp"

namespace dc = adrc::can::dronecan;
using adrc::can::Frame;
using Bytes = std::vector<std::uint8_t>;

namespace {

Bytes hex(const std::string& s) {
  Bytes out;
  for (std::size_t i = 0; i + 1 < s.size();) {
    if (s[i] == ' ') {
      ++i;
      continue;
    }
    out.push_back(static_cast<std::uint8_t>(std::stoul(s.substr(i, 2), nullptr, 16)));
    i += 2;
  }
  return out;
}

template <class T>
Bytes encoded(const T& msg) {
  dc::Payload p;
  const auto len = dc::encode(msg, p);
  EXPECT_TRUE(len.has_value());
  return len ? Bytes(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(*len)) : Bytes{};
}

template <class T>
T decoded(const Bytes& b, dc::DecodeStatus expect = dc::DecodeStatus::ok) {
  T out{};
  EXPECT_EQ(dc::decode(b, out), expect);
  return out;
}

template <class T>
dc::DecodeStatus status_of(const Bytes& b) {
  T out{};
  return dc::decode(b, out);
}

Frame frame(std::uint32_t id, const std::string& data) {
  Frame f;
  f.id = id;
  f.extended = true;
  const Bytes b = hex(data);
  f.len = static_cast<std::uint8_t>(b.size());
  std::copy(b.begin(), b.end(), f.data.begin());
  return f;
}

dc::GetSet::Request getset(std::uint16_t index, const dc::param::Value& v, const std::string& name) {
  dc::GetSet::Request r;
  r.index = index;
  r.value = v;
  EXPECT_TRUE(r.name.assign(name));
  return r;
}

dc::param::NumericValue numeric_int(std::int64_t v) {
  dc::param::NumericValue n;
  n.tag = dc::param::NumericValue::Tag::integer;
  n.integer_value = v;
  return n;
}

}  // namespace

// ---- golden payloads ---------------------------------------------------------------------

TEST(DronecanParamGolden, GetSetRequestsByIndexByNameAndEveryValueType) {
  // uint13 index: the low byte, then the 5 high bits left-aligned, followed by the 3-bit tag.
  EXPECT_EQ(encoded(getset(5, {}, "")), hex("05 00"));
  EXPECT_EQ(encoded(getset(300, {}, "")), hex("2C 08"));
  EXPECT_EQ(encoded(getset(8191, {}, "")), hex("FF F8"));
  // By name: the name is the tail array (no length prefix).
  EXPECT_EQ(encoded(getset(0, {}, "ESC_INDEX")), hex("00 00 45 53 43 5F 49 4E 44 45 58"));
  EXPECT_EQ(encoded(getset(0, dc::param::Value::integer(2), "ESC_INDEX")),
            hex("00 01 02 00 00 00 00 00 00 00 45 53 43 5F 49 4E 44 45 58"));
  EXPECT_EQ(encoded(getset(0, dc::param::Value::integer(-3), "X")),
            hex("00 01 FD FF FF FF FF FF FF FF 58"));
  EXPECT_EQ(encoded(getset(0, dc::param::Value::real(1.5f), "X")), hex("00 02 00 00 C0 3F 58"));
  EXPECT_EQ(encoded(getset(0, dc::param::Value::boolean(true), "X")), hex("00 03 01 58"));
  // Value is nested: string_value keeps its 8-bit length prefix.
  EXPECT_EQ(encoded(getset(0, *dc::param::Value::string("ab"), "X")), hex("00 04 02 61 62 58"));
}

TEST(DronecanParamGolden, GetSetResponsesWithVoidPaddingAndNumericBounds) {
  dc::GetSet::Response r;
  r.value = dc::param::Value::integer(2);
  r.default_value = dc::param::Value::integer(0);
  r.max_value = numeric_int(19);
  r.min_value = numeric_int(0);
  r.name.assign("ESC_INDEX");
  // void5 + tag3, int64; void5 + tag3, int64; void6 + tag2, int64; void6 + tag2, int64; name.
  const Bytes golden = hex(
      "01 02 00 00 00 00 00 00 00 01 00 00 00 00 00 00 00 00 01 13 00 00 00 00 00 00 00 01 00 00 "
      "00 00 00 00 00 00 45 53 43 5F 49 4E 44 45 58");
  EXPECT_EQ(encoded(r), golden);
  const auto d = decoded<dc::GetSet::Response>(golden);
  EXPECT_EQ(d.value.tag, dc::param::Value::Tag::integer);
  EXPECT_EQ(d.value.integer_value, 2);
  EXPECT_EQ(d.max_value.integer_value, 19);
  EXPECT_EQ(d.name.str(), "ESC_INDEX");

  dc::GetSet::Response real;
  real.value = dc::param::Value::real(0.25f);
  real.default_value = dc::param::Value::real(0.5f);
  real.max_value.tag = dc::param::NumericValue::Tag::real;
  real.max_value.real_value = 1.0f;
  real.min_value.tag = dc::param::NumericValue::Tag::real;
  real.name.assign("TIMEOUT");
  EXPECT_EQ(encoded(real),
            hex("02 00 00 80 3E 02 00 00 00 3F 02 00 00 80 3F 02 00 00 00 00 54 49 4D 45 4F 55 54"));

  dc::GetSet::Response str;
  str.value = *dc::param::Value::string("hi");
  str.default_value = *dc::param::Value::string("");
  str.name.assign("NAME");
  EXPECT_EQ(encoded(str), hex("04 02 68 69 04 00 00 00 4E 41 4D 45"));

  // "No such parameter": everything empty, no name.
  EXPECT_EQ(encoded(dc::GetSet::Response{}), hex("00 00 00 00"));
  const auto none = decoded<dc::GetSet::Response>(hex("00 00 00 00"));
  EXPECT_EQ(none.name.len, 0);
  EXPECT_EQ(none.value.tag, dc::param::Value::Tag::empty);
}

TEST(DronecanParamGolden, ExecuteOpcodeAndItsResponse) {
  EXPECT_EQ(encoded(dc::ExecuteOpcode::Request{dc::ExecuteOpcode::kOpcodeSave, 0}),
            hex("00 00 00 00 00 00 00"));
  EXPECT_EQ(encoded(dc::ExecuteOpcode::Request{dc::ExecuteOpcode::kOpcodeErase, -1}),
            hex("01 FF FF FF FF FF FF"));
  EXPECT_EQ(encoded(dc::ExecuteOpcode::Response{0, true}), hex("00 00 00 00 00 00 80"));
  const auto r = decoded<dc::ExecuteOpcode::Response>(hex("00 00 00 00 00 00 80"));
  EXPECT_TRUE(r.ok);
  // int48 argument: clamped, sign-extended.
  const auto big = decoded<dc::ExecuteOpcode::Request>(
      encoded(dc::ExecuteOpcode::Request{1, std::numeric_limits<std::int64_t>::min()}));
  EXPECT_EQ(big.argument, -(std::int64_t{1} << 47));
}

TEST(DronecanProtocolGolden, RestartNodeMagicIsAUint40LowByteFirst) {
  EXPECT_EQ(encoded(dc::RestartNode::Request{}), hex("1E 1B 55 CE AC"));
  EXPECT_EQ(decoded<dc::RestartNode::Request>(hex("1E 1B 55 CE AC")).magic_number,
            0xACCE551B1EULL);
  EXPECT_EQ(encoded(dc::RestartNode::Response{true}), hex("80"));
  EXPECT_FALSE(decoded<dc::RestartNode::Response>(hex("00")).ok);
}

TEST(DronecanProtocolGolden, LogMessageLevelSourcePrefixAndTailText) {
  dc::LogMessage m;
  m.level = dc::LogMessage::kInfo;
  m.source.assign("esc");
  m.text.assign("hi");
  // uint3 level 1, uint5 source length 3, "esc", "hi" (tail).
  EXPECT_EQ(encoded(m), hex("23 65 73 63 68 69"));
  const auto d = decoded<dc::LogMessage>(hex("23 65 73 63 68 69"));
  EXPECT_EQ(d.level, dc::LogMessage::kInfo);
  EXPECT_EQ(d.source.str(), "esc");
  EXPECT_EQ(d.text.str(), "hi");
  EXPECT_STREQ(dc::log_level_name(d.level), "INFO");
}

TEST(DronecanProtocolGolden, GetNodeInfoResponseOfLibcanardsExampleEscNode) {
  // What libcanard's examples/ESCNode answers: uptime 7, vendor code 1234, software 1.2,
  // hardware 2.3, unique ID zeros, no certificate, name "ESCNode".
  const Bytes golden = hex(
      "07 00 00 00 00 D2 04 01 02 00 00 00 00 00 00 00 00 00 00 00 00 00 02 03 00 00 00 00 00 00 "
      "00 00 00 00 00 00 00 00 00 00 00 45 53 43 4E 6F 64 65");
  dc::GetNodeInfo::Response r;
  r.status.uptime_sec = 7;
  r.status.vendor_specific_status_code = 1234;
  r.software_version.major = 1;
  r.software_version.minor = 2;
  r.hardware_version.major = 2;
  r.hardware_version.minor = 3;
  r.name.assign("ESCNode");
  EXPECT_EQ(encoded(r), golden);
  const auto d = decoded<dc::GetNodeInfo::Response>(golden);
  EXPECT_EQ(d.name.str(), "ESCNode");
  EXPECT_EQ(d.status.vendor_specific_status_code, 1234);
  EXPECT_EQ(d.hardware_version.minor, 3);
}

TEST(DronecanProtocolGolden, GetNodeInfoResponseWithEveryFieldSet) {
  dc::GetNodeInfo::Response r;
  r.status = {0x01020304, 1, 2, 3, 0xBEEF};
  r.software_version = {3, 4, 3, 0xDEADBEEF, 0x0102030405060708ULL};
  r.hardware_version.major = 5;
  r.hardware_version.minor = 6;
  for (std::size_t i = 0; i < 16; ++i) r.hardware_version.unique_id[i] = static_cast<std::uint8_t>(i);
  r.hardware_version.certificate_of_authenticity.assign(Bytes{0xAA, 0xBB});
  r.name.assign("n");
  // The certificate is nested (HardwareVersion): 8-bit length prefix 02 before AA BB.
  const Bytes golden = hex(
      "04 03 02 01 53 EF BE 03 04 03 EF BE AD DE 08 07 06 05 04 03 02 01 05 06 00 01 02 03 04 05 "
      "06 07 08 09 0A 0B 0C 0D 0E 0F 02 AA BB 6E");
  EXPECT_EQ(encoded(r), golden);
  const auto d = decoded<dc::GetNodeInfo::Response>(golden);
  EXPECT_EQ(d.status.health, 1);
  EXPECT_EQ(d.status.mode, 2);
  EXPECT_EQ(d.status.sub_mode, 3);
  EXPECT_EQ(d.software_version.vcs_commit, 0xDEADBEEFu);
  EXPECT_EQ(d.software_version.image_crc, 0x0102030405060708ULL);
  EXPECT_EQ(d.hardware_version.unique_id[15], 15);
  EXPECT_EQ(d.hardware_version.certificate_of_authenticity.len, 2);
  EXPECT_EQ(d.name.str(), "n");
}

// The allocation exchange printed in the DroneCAN specification (section 6, "Dynamic node ID
// allocation", example): unique ID 44 C0 8B 63 5E 05 F4 BC 10 96 DF 11 A8 BA 54 47, no
// preference, allocator node 1 at priority 30, result node 125.
TEST(DronecanAllocationGolden, TheSpecificationsExampleFramesDecodeAndReencodeByteForByte) {
  dc::Reassembler rx(dc::ReassemblerConfig{dc::accept_node_types, 2'000'000, 0});
  struct Step {
    Frame f;
    bool anonymous;
  };
  const std::vector<Step> log = {
      {frame(0x1EEE8100, "01 44 C0 8B 63 5E 05 C0"), true},
      {frame(0x1E000101, "00 44 C0 8B 63 5E 05 C0"), false},
      {frame(0x1EEBE500, "00 F4 BC 10 96 DF 11 C1"), true},
      {frame(0x1E000101, "05 B0 00 44 C0 8B 63 81"), false},
      {frame(0x1E000101, "5E 05 F4 BC 10 96 DF 21"), false},
      {frame(0x1E000101, "11 41"), false},
      {frame(0x1E41E100, "00 A8 BA 54 47 C2"), true},
      {frame(0x1E000101, "29 BA FA 44 C0 8B 63 82"), false},
      {frame(0x1E000101, "5E 05 F4 BC 10 96 DF 22"), false},
      {frame(0x1E000101, "11 A8 BA 54 47 42"), false},
  };
  std::vector<dc::Allocation> got;
  std::vector<bool> anonymous;
  std::uint64_t t = 1000;
  for (const Step& s : log) {
    dc::RxTransfer tr;
    if (rx.accept(s.f, t += 100, tr) != dc::RxStatus::complete) continue;
    EXPECT_EQ(tr.anonymous, s.anonymous);
    EXPECT_EQ(tr.data_type_id, dc::Allocation::kDataTypeId);
    EXPECT_EQ(tr.priority, 30);
    got.push_back(decoded<dc::Allocation>(Bytes(tr.payload.begin(), tr.payload.end())));
    anonymous.push_back(tr.anonymous);
  }
  ASSERT_EQ(got.size(), 6u);
  EXPECT_EQ(rx.counters().rejected_frames(), 0u);  // both multi-frame CRCs are right
  EXPECT_TRUE(got[0].first_part_of_unique_id);
  EXPECT_EQ(got[0].node_id, 0);
  EXPECT_EQ(got[0].unique_id.view().size(), 6u);
  EXPECT_FALSE(got[2].first_part_of_unique_id);
  EXPECT_EQ(got[3].unique_id.len, 12);
  EXPECT_EQ(got[4].unique_id.len, 4);
  EXPECT_EQ(got[5].node_id, 125);
  EXPECT_EQ(got[5].unique_id.view().size(), 16u);
  EXPECT_EQ(*dc::parse_unique_id("44c08b635e05f4bc1096df11a8ba5447"),
            ([&] {
              dc::UniqueId u{};
              std::copy(got[5].unique_id.data.begin(), got[5].unique_id.data.end(), u.begin());
              return u;
            })());

  // Re-encoded by this core, the allocator's three messages are the log's frames.
  dc::TransferIdTable tids;
  const std::vector<std::vector<std::size_t>> frames_of = {{1}, {3, 4, 5}, {7, 8, 9}};
  for (std::size_t i = 0; i < 3; ++i) {
    dc::TxFrames tx;
    ASSERT_EQ(dc::encode_message(got[2 * i + 1], 30, 1, tids, tx), dc::TxStatus::ok);
    ASSERT_EQ(tx.count, frames_of[i].size());
    for (std::size_t k = 0; k < tx.count; ++k) {
      const Frame& want = log[frames_of[i][k]].f;
      EXPECT_EQ(tx.frames[k].id, want.id);
      EXPECT_EQ(Bytes(tx.frames[k].data.begin(), tx.frames[k].data.begin() + tx.frames[k].len),
                Bytes(want.data.begin(), want.data.begin() + want.len))
          << "message " << i << " frame " << k;
    }
  }
  // And the requests' payloads (the log's allocatee chose random discriminators).
  for (std::size_t i = 0; i < 3; ++i) {
    const Frame& want = log[i == 0 ? 0 : (i == 1 ? 2 : 6)].f;
    EXPECT_EQ(encoded(got[2 * i]), Bytes(want.data.begin(), want.data.begin() + want.len - 1));
  }
}

TEST(DronecanAnonymousFrames, DiscriminatorIsTheCrcBitsAndTheIdLayoutHoldsTwoTypeBits) {
  const Bytes payload = hex("01 44 C0 8B 63 5E 05");
  // CRC-16-CCITT-FALSE of the payload is 0x6AAE: discriminator (0x6AAE >> 1) & 0x3FFF = 0x3557.
  EXPECT_EQ(dc::anonymous_discriminator(payload), 0x3557);
  Frame f;
  ASSERT_EQ(dc::encode_anonymous_transfer(1, 30, 0x3557, 0, payload, f), dc::TxStatus::ok);
  EXPECT_EQ(f.id, 0x1ED55D00u);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(Bytes(f.data.begin(), f.data.begin() + f.len), hex("01 44 C0 8B 63 5E 05 C0"));
  const dc::CanId id = dc::parse_can_id(f.id);
  EXPECT_TRUE(id.anonymous);
  EXPECT_EQ(id.discriminator, 0x3557);
  EXPECT_EQ(id.data_type_id, 1);

  // Refused: more than one frame, a type ID beyond two bits, a 15-bit discriminator.
  Frame untouched;
  untouched.id = 0x123;
  EXPECT_EQ(dc::encode_anonymous_transfer(1, 30, 0, 0, hex("01 02 03 04 05 06 07 08"), untouched),
            dc::TxStatus::payload_too_long);
  EXPECT_EQ(dc::encode_anonymous_transfer(4, 30, 0, 0, payload, untouched),
            dc::TxStatus::invalid_data_type_id);
  EXPECT_EQ(dc::encode_anonymous_transfer(1, 30, 0x4000, 0, payload, untouched),
            dc::TxStatus::invalid_discriminator);
  EXPECT_EQ(dc::encode_anonymous_transfer(1, 32, 0, 0, payload, untouched),
            dc::TxStatus::invalid_priority);
  EXPECT_EQ(untouched.id, 0x123u);
}

// ---- reception of service and anonymous frames ---------------------------------------------

TEST(DronecanServiceFrames, RequestsAndResponsesAreFilteredByDestinationAndCounted) {
  dc::Reassembler rx(dc::ReassemblerConfig{dc::accept_node_types, 2'000'000, 42});
  // GetNodeInfo request (service 1) from 127 to 42: priority 24, request bit, empty payload.
  const std::uint32_t to_us = dc::compose_service_id(24, 1, true, 42, 127);
  const std::uint32_t to_other = dc::compose_service_id(24, 1, true, 43, 127);
  EXPECT_EQ(to_us, 0x1801AAFFu);  // 24<<24 | 1<<16 | 1<<15 | 42<<8 | 1<<7 | 127
  dc::RxTransfer t;
  ASSERT_EQ(rx.accept(frame(to_us, "C5"), 1, t), dc::RxStatus::complete);
  EXPECT_EQ(t.kind, dc::TransferKind::service_request);
  EXPECT_EQ(t.source_node, 127);
  EXPECT_EQ(t.destination_node, 42);
  EXPECT_EQ(t.transfer_id, 5);
  EXPECT_TRUE(t.payload.empty());
  EXPECT_EQ(rx.accept(frame(to_other, "C5"), 2, t), dc::RxStatus::not_addressed);
  EXPECT_EQ(rx.counters().not_addressed, 1u);
  // A service frame from node 0: only messages may be anonymous.
  EXPECT_EQ(rx.accept(frame(dc::compose_service_id(24, 1, true, 42, 0), "C0"), 3, t),
            dc::RxStatus::anonymous_service);
  EXPECT_EQ(rx.counters().anonymous_service, 1u);
  // An anonymous message may not be multi-frame.
  EXPECT_EQ(rx.accept(frame(0x1EEE8100, "01 02 03 04 05 06 07 80"), 4, t),
            dc::RxStatus::anonymous_multi_frame);
  // Unknown services are not accepted.
  EXPECT_EQ(rx.accept(frame(dc::compose_service_id(24, 99, true, 42, 127), "C0"), 5, t),
            dc::RxStatus::unaccepted_type);
  // After set_local_node_id, requests to the new ID pass and the old ID does not.
  ASSERT_TRUE(rx.set_local_node_id(43));
  EXPECT_EQ(rx.accept(frame(to_other, "C6"), 6, t), dc::RxStatus::complete);
  EXPECT_EQ(rx.accept(frame(to_us, "C7"), 7, t), dc::RxStatus::not_addressed);
  EXPECT_FALSE(rx.set_local_node_id(128));
}

TEST(DronecanServiceFrames, A376ByteGetNodeInfoResponseReassemblesFrom55Frames) {
  dc::GetNodeInfo::Response r;
  r.hardware_version.certificate_of_authenticity.assign(Bytes(255, 0x5A));
  r.name.assign(std::string(80, 'n'));
  dc::Payload p;
  const auto len = dc::encode(r, p);
  ASSERT_TRUE(len);
  EXPECT_EQ(*len, dc::GetNodeInfo::Response::kMaxPayload);
  const dc::TxTransfer tt{dc::GetNodeInfo::kDataTypeId, dc::GetNodeInfo::kSignature, 24,
                          dc::TransferKind::service_response, 42, 127, 9};
  dc::TxFrames tx;
  ASSERT_EQ(dc::encode_transfer(tt, {p.data(), *len}, tx), dc::TxStatus::ok);
  EXPECT_EQ(tx.count, 1 + (376 - 5 + 6) / 7);
  dc::Reassembler rx(dc::ReassemblerConfig{dc::accept_node_types, 2'000'000, 127});
  dc::RxTransfer t;
  dc::RxStatus last = dc::RxStatus::in_progress;
  for (std::size_t i = 0; i < tx.count; ++i) last = rx.accept(tx.frames[i], i, t);
  ASSERT_EQ(last, dc::RxStatus::complete);
  const auto d = decoded<dc::GetNodeInfo::Response>(Bytes(t.payload.begin(), t.payload.end()));
  EXPECT_EQ(d.name.len, 80);
  EXPECT_EQ(d.hardware_version.certificate_of_authenticity.len, 255);
}

// ---- round trips ---------------------------------------------------------------------------

namespace {

dc::param::Value random_value(std::mt19937& rng) {
  switch (rng() % 5) {
    case 0:
      return {};
    case 1:
      return dc::param::Value::integer(static_cast<std::int64_t>(
          (static_cast<std::uint64_t>(rng()) << 32) | rng()));
    case 2:
      return dc::param::Value::real(std::bit_cast<float>(static_cast<std::uint32_t>(rng())));
    case 3: {
      dc::param::Value v = dc::param::Value::boolean(true);
      v.boolean_value = static_cast<std::uint8_t>(rng());
      return v;
    }
    default: {
      std::string s(rng() % 129, ' ');
      for (char& c : s) c = static_cast<char>(rng());
      return *dc::param::Value::string(s);
    }
  }
}

dc::param::NumericValue random_numeric(std::mt19937& rng) {
  dc::param::NumericValue n;
  n.tag = static_cast<dc::param::NumericValue::Tag>(rng() % 3);
  n.integer_value = n.tag == dc::param::NumericValue::Tag::integer ? static_cast<std::int64_t>(rng()) : 0;
  n.real_value = n.tag == dc::param::NumericValue::Tag::real ? static_cast<float>(rng()) : 0.0f;
  return n;
}

std::string random_name(std::mt19937& rng, std::size_t max) {
  std::string s(rng() % (max + 1), 'a');
  for (char& c : s) c = static_cast<char>('A' + rng() % 26);
  return s;
}

}  // namespace

TEST(DronecanParamRoundTrip, RandomGetSetRequestsAndResponsesOfEverySizeSurviveEncoding) {
  std::mt19937 rng(77);
  for (int trial = 0; trial < 2000; ++trial) {
    dc::GetSet::Request q;
    q.index = static_cast<std::uint16_t>(rng() % 8192);
    q.value = random_value(rng);
    q.name.assign(random_name(rng, 92));
    const Bytes qb = encoded(q);
    ASSERT_LE(qb.size(), dc::GetSet::Request::kMaxPayload);
    const auto qd = decoded<dc::GetSet::Request>(qb);
    EXPECT_EQ(qd.index, q.index);
    EXPECT_TRUE(dc::param::same(qd.value, q.value)) << "trial " << trial;
    EXPECT_EQ(qd.name, q.name);

    dc::GetSet::Response r;
    r.value = random_value(rng);
    r.default_value = random_value(rng);
    r.max_value = random_numeric(rng);
    r.min_value = random_numeric(rng);
    r.name.assign(random_name(rng, 92));
    const Bytes rb = encoded(r);
    ASSERT_LE(rb.size(), dc::GetSet::Response::kMaxPayload);
    const auto rd = decoded<dc::GetSet::Response>(rb);
    EXPECT_TRUE(dc::param::same(rd.value, r.value));
    EXPECT_TRUE(dc::param::same(rd.default_value, r.default_value));
    EXPECT_TRUE(dc::param::same(rd.max_value, r.max_value));
    EXPECT_TRUE(dc::param::same(rd.min_value, r.min_value));
    EXPECT_EQ(rd.name, r.name);
  }
}

TEST(DronecanParamRoundTrip, TheLargestPayloadsAreTheDsdlMaxima) {
  dc::GetSet::Request q;
  q.value = *dc::param::Value::string(std::string(128, 'v'));
  q.name.assign(std::string(92, 'n'));
  EXPECT_EQ(encoded(q).size(), dc::GetSet::Request::kMaxPayload);  // 1784 bits
  dc::GetSet::Response r;
  r.value = q.value;
  r.default_value = q.value;
  r.max_value = numeric_int(1);
  r.min_value = numeric_int(1);
  r.name = q.name;
  EXPECT_EQ(encoded(r).size(), dc::GetSet::Response::kMaxPayload);  // 2960 bits
  dc::LogMessage m;
  m.source.assign(std::string(31, 's'));
  m.text.assign(std::string(90, 't'));
  EXPECT_EQ(encoded(m).size(), dc::LogMessage::kMaxPayload);
  dc::Allocation a;
  a.unique_id.assign(Bytes(16, 1));
  EXPECT_EQ(encoded(a).size(), dc::Allocation::kMaxPayload);
}

TEST(DronecanProtocolRoundTrip, RandomAllocationsLogMessagesAndNodeInfos) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 1000; ++trial) {
    dc::Allocation a;
    a.node_id = static_cast<std::uint8_t>(rng() % 128);
    a.first_part_of_unique_id = (rng() & 1) != 0;
    Bytes uid(rng() % 17);
    for (auto& b : uid) b = static_cast<std::uint8_t>(rng());
    a.unique_id.assign(uid);
    const auto ad = decoded<dc::Allocation>(encoded(a));
    EXPECT_EQ(ad.node_id, a.node_id);
    EXPECT_EQ(ad.first_part_of_unique_id, a.first_part_of_unique_id);
    EXPECT_EQ(ad.unique_id, a.unique_id);

    dc::LogMessage m;
    m.level = static_cast<std::uint8_t>(rng() % 8);
    m.source.assign(random_name(rng, 31));
    m.text.assign(random_name(rng, 90));
    const auto md = decoded<dc::LogMessage>(encoded(m));
    EXPECT_EQ(md.level, m.level);
    EXPECT_EQ(md.source, m.source);
    EXPECT_EQ(md.text, m.text);

    dc::GetNodeInfo::Response n;
    n.status.uptime_sec = static_cast<std::uint32_t>(rng());
    n.software_version.vcs_commit = static_cast<std::uint32_t>(rng());
    n.software_version.image_crc = (static_cast<std::uint64_t>(rng()) << 32) | rng();
    for (auto& b : n.hardware_version.unique_id) b = static_cast<std::uint8_t>(rng());
    n.hardware_version.certificate_of_authenticity.assign(random_name(rng, 255));
    n.name.assign(random_name(rng, 80));
    const auto nd = decoded<dc::GetNodeInfo::Response>(encoded(n));
    EXPECT_EQ(nd.status.uptime_sec, n.status.uptime_sec);
    EXPECT_EQ(nd.software_version.image_crc, n.software_version.image_crc);
    EXPECT_EQ(nd.hardware_version.unique_id, n.hardware_version.unique_id);
    EXPECT_EQ(nd.hardware_version.certificate_of_authenticity,
              n.hardware_version.certificate_of_authenticity);
    EXPECT_EQ(nd.name, n.name);
  }
}

// ---- malformed input -------------------------------------------------------------------------

TEST(DronecanMalformed, UnionTagsBeyondTheFieldsAreRejected) {
  // GetSet request with Value tag 5, 6, 7 (3 bits: only 0..4 exist).
  for (std::uint8_t tag = 5; tag < 8; ++tag) {
    EXPECT_EQ(status_of<dc::GetSet::Request>(Bytes{0x00, tag}), dc::DecodeStatus::bad_union_tag);
  }
  // Response: NumericValue tag 3 in max_value (after two empty Values).
  EXPECT_EQ(status_of<dc::GetSet::Response>(hex("00 00 03 00")), dc::DecodeStatus::bad_union_tag);
  EXPECT_EQ(status_of<dc::GetSet::Response>(hex("00 00 00 03")), dc::DecodeStatus::bad_union_tag);
}

TEST(DronecanMalformed, LengthPrefixesAboveCapacityAndTailArraysTooLongAreRejected) {
  // string_value prefix 129 (> 128).
  Bytes q = hex("00 04 81");
  q.resize(q.size() + 129, 'x');
  EXPECT_EQ(status_of<dc::GetSet::Request>(q), dc::DecodeStatus::array_too_long);
  // Name of 93 bytes (tail > 92).
  Bytes n = hex("00 00");
  n.resize(n.size() + 93, 'n');
  EXPECT_EQ(status_of<dc::GetSet::Request>(n), dc::DecodeStatus::array_too_long);
  // Allocation with 17 unique-ID bytes.
  EXPECT_EQ(status_of<dc::Allocation>(Bytes(18, 1)), dc::DecodeStatus::array_too_long);
  // LogMessage: the 5-bit source prefix can say 31 at most, so a text of 91 bytes.
  Bytes log = hex("00");
  log.resize(1 + 91, 't');
  EXPECT_EQ(status_of<dc::LogMessage>(log), dc::DecodeStatus::array_too_long);
  // GetNodeInfo: name of 81 bytes.
  Bytes info = encoded(dc::GetNodeInfo::Response{});
  info.resize(info.size() + 81, 'n');
  EXPECT_EQ(status_of<dc::GetNodeInfo::Response>(info), dc::DecodeStatus::array_too_long);
}

TEST(DronecanMalformed, TruncatedPayloadsAreRejectedAtEveryLength) {
  dc::GetSet::Request q = getset(1, *dc::param::Value::string("abcdef"), "");
  const Bytes full = encoded(q);  // no name: every byte is inside the Value
  for (std::size_t len = 0; len < full.size(); ++len) {
    EXPECT_NE(status_of<dc::GetSet::Request>(Bytes(full.begin(), full.begin() + len)),
              dc::DecodeStatus::ok)
        << "length " << len;
  }
  dc::GetSet::Response r;
  r.value = dc::param::Value::integer(1);
  r.default_value = dc::param::Value::integer(1);
  r.max_value = numeric_int(1);
  r.min_value = numeric_int(1);
  const Bytes rfull = encoded(r);
  for (std::size_t len = 0; len < rfull.size(); ++len) {
    EXPECT_NE(status_of<dc::GetSet::Response>(Bytes(rfull.begin(), rfull.begin() + len)),
              dc::DecodeStatus::ok)
        << "length " << len;
  }
  for (std::size_t len = 0; len < dc::GetNodeInfo::Response::kMinPayload; ++len) {
    EXPECT_EQ(status_of<dc::GetNodeInfo::Response>(Bytes(len, 0)), dc::DecodeStatus::wrong_length);
  }
  EXPECT_EQ(status_of<dc::Allocation>(Bytes{}), dc::DecodeStatus::wrong_length);
  EXPECT_EQ(status_of<dc::LogMessage>(Bytes{}), dc::DecodeStatus::wrong_length);
}

TEST(DronecanMalformed, FixedSizeTypesRejectEveryOtherLength) {
  for (std::size_t len = 0; len < 12; ++len) {
    const Bytes b(len, 0);
    EXPECT_EQ(status_of<dc::ExecuteOpcode::Request>(b) == dc::DecodeStatus::ok, len == 7);
    EXPECT_EQ(status_of<dc::ExecuteOpcode::Response>(b) == dc::DecodeStatus::ok, len == 7);
    EXPECT_EQ(status_of<dc::RestartNode::Request>(b) == dc::DecodeStatus::ok, len == 5);
    EXPECT_EQ(status_of<dc::RestartNode::Response>(b) == dc::DecodeStatus::ok, len == 1);
    EXPECT_EQ(status_of<dc::GetNodeInfo::Request>(b) == dc::DecodeStatus::ok, len == 0);
  }
}

TEST(DronecanMalformed, EncodersRefuseWhatTheWireCannotCarry) {
  dc::Payload p;
  dc::GetSet::Request q;
  q.index = 8192;
  EXPECT_FALSE(dc::encode(q, p));
  dc::Allocation a;
  a.node_id = 128;
  EXPECT_FALSE(dc::encode(a, p));
  dc::GetSet::Request bad_tag;
  bad_tag.value.tag = static_cast<dc::param::Value::Tag>(6);
  EXPECT_FALSE(dc::encode(bad_tag, p));
  dc::GetSet::Request too_long;
  too_long.name.len = 93;  // set by hand past the capacity
  EXPECT_FALSE(dc::encode(too_long, p));
  EXPECT_FALSE(dc::param::Value::string(std::string(129, 'x')));
  dc::ByteString<4> s;
  EXPECT_FALSE(s.assign("12345"));
  EXPECT_EQ(s.len, 0);
}

TEST(DronecanUniqueId, FormatsAndParsesHexWithOptionalSeparators) {
  const auto id = dc::parse_unique_id("44:C0:8B:63:5E:05:F4:BC:10:96:DF:11:A8:BA:54:47");
  ASSERT_TRUE(id);
  char text[33];
  dc::format_unique_id(*id, text);
  EXPECT_STREQ(text, "44c08b635e05f4bc1096df11a8ba5447");
  EXPECT_EQ(dc::parse_unique_id("44c08b635e05f4bc1096df11a8ba5447"), id);
  EXPECT_FALSE(dc::parse_unique_id("44c08b635e05f4bc1096df11a8ba54"));    // 15 bytes
  EXPECT_FALSE(dc::parse_unique_id("44c08b635e05f4bc1096df11a8ba544700"));  // 17 bytes
  EXPECT_FALSE(dc::parse_unique_id("zzc08b635e05f4bc1096df11a8ba5447"));
  EXPECT_FALSE(dc::parse_unique_id(""));
}

TEST(DronecanProtocolRt, CodecsAllocateNothing) {
  ADRC_SKIP_WITHOUT_ALLOC_COUNTING();
  dc::GetSet::Response r;
  r.value = *dc::param::Value::string("value");
  r.name.assign("NAME");
  dc::GetNodeInfo::Response n;
  n.name.assign("node");
  dc::Payload p;
  adrc::test::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) {
    const auto len = dc::encode(r, p);
    dc::GetSet::Response d;
    (void)dc::decode({p.data(), *len}, d);
    const auto nlen = dc::encode(n, p);
    dc::GetNodeInfo::Response nd;
    (void)dc::decode({p.data(), *nlen}, nd);
  }
  EXPECT_EQ(counter.count(), 0u);
}
