#include "can/busload.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "can/bench_frames.hpp"
#include "can/dronecan/messages.hpp"
#include "can/dronecan/transport.hpp"
#include "common/config_error.hpp"

namespace adrc::can::busload {
namespace {

constexpr std::uint32_t kTrailingBits = 13;  // CRC delimiter, ACK slot + delimiter, EOF, IFS

std::uint32_t worst_stuff(std::uint32_t exposed_bits) noexcept {
  return exposed_bits == 0 ? 0 : (exposed_bits - 1) / 4;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw ConfigError({"busload", "", -1, "", "", "", what});
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::uint32_t classic_frame_bits(bool extended, std::size_t len) noexcept {
  const std::uint32_t g = extended ? 54 : 34;
  const std::uint32_t exposed = g + 8 * static_cast<std::uint32_t>(len);
  return exposed + kTrailingBits + worst_stuff(exposed);
}

FdBits fd_frame_bits(bool extended, std::size_t len, bool brs) noexcept {
  const std::uint32_t arbitration = extended ? 36 : 17;  // SOF .. BRS
  const std::uint32_t dynamic = arbitration + 1 + 4 + 8 * static_cast<std::uint32_t>(len);
  const std::uint32_t crc_field = 4 + (len <= 16 ? 17u : 21u);
  const std::uint32_t fixed_stuff = 1 + (crc_field - 1) / 4;
  const std::uint32_t arb_stuff = worst_stuff(arbitration);
  FdBits b;
  b.nominal = arbitration + arb_stuff + kTrailingBits;
  b.data = (dynamic - arbitration) + (worst_stuff(dynamic) - arb_stuff) + crc_field + fixed_stuff;
  if (!brs) {
    b.nominal += b.data;
    b.data = 0;
  }
  return b;
}

std::uint32_t classic_frame_bits_exact(const Frame& f) noexcept {
  // The bits from SOF to the end of the CRC, before stuffing (dominant = 0).
  std::array<bool, 160> bits{};
  std::size_t n = 0;
  auto push = [&](std::uint32_t value, unsigned width) {
    for (int b = static_cast<int>(width) - 1; b >= 0; --b) bits[n++] = ((value >> b) & 1u) != 0;
  };
  const std::size_t len = f.len > 8 ? 8 : f.len;
  push(0, 1);  // SOF
  if (f.extended) {
    push(f.id >> 18, 11);
    push(1, 1);  // SRR
    push(1, 1);  // IDE
    push(f.id & 0x3FFFFu, 18);
    push(f.rtr ? 1 : 0, 1);
    push(0, 2);  // r1, r0
  } else {
    push(f.id & 0x7FFu, 11);
    push(f.rtr ? 1 : 0, 1);
    push(0, 2);  // IDE, r0
  }
  push(static_cast<std::uint32_t>(len), 4);
  if (!f.rtr) {
    for (std::size_t i = 0; i < len; ++i) push(f.data[i], 8);
  }
  std::uint32_t crc = 0;  // CRC-15/CAN: poly 0x4599, init 0
  for (std::size_t i = 0; i < n; ++i) {
    const bool next = bits[i] != (((crc >> 14) & 1u) != 0);
    crc = (crc << 1) & 0x7FFFu;
    if (next) crc ^= 0x4599u;
  }
  push(crc, 15);
  // A stuff bit after 5 equal bits; it starts the next run.
  std::uint32_t stuff = 0;
  int run = 0;
  bool last = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && bits[i] == last) {
      ++run;
    } else {
      run = 1;
      last = bits[i];
    }
    if (run == 5) {
      ++stuff;
      last = !last;
      run = 1;
    }
  }
  return static_cast<std::uint32_t>(n) + stuff + kTrailingBits;
}

Estimate estimate(const std::vector<FrameSpec>& frames, const Bitrates& rates) {
  require(std::isfinite(rates.nominal_bps) && rates.nominal_bps > 0,
          "nominal bitrate " + number(rates.nominal_bps) + " bit/s must be > 0");
  require(std::isfinite(rates.data_bps) && rates.data_bps >= 0,
          "data bitrate " + number(rates.data_bps) + " bit/s must be >= 0");
  const double data_bps = rates.data_bps > 0 ? rates.data_bps : rates.nominal_bps;
  Estimate e;
  for (const FrameSpec& spec : frames) {
    require(std::isfinite(spec.rate_hz) && spec.rate_hz >= 0,
            "" + spec.name + ": rate " + number(spec.rate_hz) + " Hz must be >= 0");
    FrameLoad fl;
    fl.spec = spec;
    if (spec.fd) {
      require(fd_round_up_len(spec.len) == spec.len,
              "" + spec.name + ": length " + std::to_string(spec.len) +
                  " is not a CAN FD length (0..8, 12, 16, 20, 24, 32, 48, 64)");
      const FdBits b = fd_frame_bits(spec.extended, spec.len, spec.brs);
      fl.bits_nominal = b.nominal;
      fl.bits_data = b.data;
    } else {
      require(spec.len <= kClassicMaxLen,
              "" + spec.name + ": length " + std::to_string(spec.len) + " above 8 (classic)");
      require(!spec.brs, "" + spec.name + ": BRS on a classic frame");
      fl.bits_nominal = classic_frame_bits(spec.extended, spec.len);
    }
    fl.seconds_per_frame = fl.bits_nominal / rates.nominal_bps + fl.bits_data / data_bps;
    fl.load = fl.seconds_per_frame * spec.rate_hz;
    fl.bits_per_second = fl.load * rates.nominal_bps;
    e.load += fl.load;
    e.frames_per_second += spec.rate_hz;
    e.frames.push_back(std::move(fl));
  }
  e.warning = e.load > kWarnLoad;
  return e;
}

std::vector<FrameSpec> bench_frames(const BenchTraffic& t) {
  for (double r : {t.imu_rate_hz, t.command_rate_hz, t.esc_status_rate_hz, t.arming_rate_hz,
                   t.node_status_rate_hz}) {
    require(std::isfinite(r) && r >= 0, "rate " + number(r) + " Hz must be >= 0");
  }
  require(t.escs >= 1 && t.escs <= 20, "escs = " + std::to_string(t.escs) + " outside [1, 20]");
  require(t.nodes >= -1, "nodes = " + std::to_string(t.nodes) + " must be >= 0");
  const bool motors = t.actuation == BenchTraffic::Actuation::motors;
  std::vector<FrameSpec> out;
  auto add_standard = [&](std::string name, std::string from, std::string to, std::uint32_t id,
                          bool fd, std::size_t len, double rate) {
    out.push_back(FrameSpec{std::move(name), std::move(from), std::move(to), id, false, fd,
                            fd && t.brs, len, rate});
  };
  // A DroneCAN transfer of `payload` bytes: one FrameSpec per frame of the split.
  auto add_dronecan = [&](std::string_view type, std::string from, std::string to, std::uint32_t id,
                          std::size_t payload, double rate) {
    std::vector<std::size_t> lens;
    if (payload <= dronecan::kSingleFramePayload) {
      lens.push_back(payload + 1);
    } else {
      lens.push_back(kClassicMaxLen);
      for (std::size_t rest = payload - dronecan::kFirstFramePayload; rest > 0;) {
        const std::size_t n = std::min(rest, dronecan::kSingleFramePayload);
        lens.push_back(n + 1);
        rest -= n;
      }
    }
    for (std::size_t i = 0; i < lens.size(); ++i) {
      std::string name(type);
      if (lens.size() > 1) {
        name += " [" + std::to_string(i + 1) + "/" + std::to_string(lens.size()) + "]";
      }
      out.push_back(FrameSpec{name, from, to, id, true, false, false, lens[i], rate});
    }
  };
  if (t.fd) {
    add_standard("bench.ImuFd", "plant", "controller", bench::kImuFdId, true, bench::kImuFdLen,
                 t.imu_rate_hz);
  } else {
    add_standard("bench.ImuRate", "plant", "controller", bench::kImuRateId, false,
                 bench::kClassicLen, t.imu_rate_hz);
    add_standard("bench.ImuAttitude", "plant", "controller", bench::kImuAttitudeId, false,
                 bench::kClassicLen, t.imu_rate_hz);
  }
  using namespace dronecan;
  if (motors) {
    const std::size_t payload = (static_cast<std::size_t>(t.escs) * 14 + 7) / 8;
    add_dronecan(RawCommand::kName, "controller", "ESCs",
                 compose_message_id(bench::kRawCommandPriority, RawCommand::kDataTypeId,
                                    bench::kControllerNodeId),
                 payload, t.command_rate_hz);
    add_dronecan(ArmingStatus::kName, "controller", "ESCs",
                 compose_message_id(bench::kArmingStatusPriority, ArmingStatus::kDataTypeId,
                                    bench::kControllerNodeId),
                 ArmingStatus::kMaxPayload, t.arming_rate_hz);
    add_dronecan(EscStatus::kName, "ESCs (plant)", "controller",
                 compose_message_id(bench::kEscStatusPriority, EscStatus::kDataTypeId,
                                    bench::kEscNodeIdBase),
                 EscStatus::kMaxPayload, t.esc_status_rate_hz * t.escs);
  } else if (t.fd) {
    add_standard("bench.TorqueCommandFd", "controller", "plant", bench::kTorqueCommandFdId, true,
                 bench::kTorqueCommandFdLen, t.command_rate_hz);
  } else {
    add_standard("bench.TorqueCommand", "controller", "plant", bench::kTorqueCommandId, false,
                 bench::kClassicLen, t.command_rate_hz);
  }
  const int nodes = t.nodes >= 0 ? t.nodes : 2 + (motors ? t.escs : 0);
  add_dronecan(NodeStatus::kName, "every node", "all",
               compose_message_id(bench::kNodeStatusPriority, NodeStatus::kDataTypeId,
                                  bench::kControllerNodeId),
               NodeStatus::kMaxPayload, t.node_status_rate_hz * nodes);
  return out;
}

std::string format_table(const Estimate& e, const Bitrates& rates) {
  std::string s;
  char line[256];
  std::snprintf(line, sizeof line, "%-44s %-10s %-26s %5s %9s %8s %9s %7s\n", "frame", "id",
                "sender -> receiver", "bytes", "bits", "rate/Hz", "kbit/s", "load/%");
  s += line;
  for (const FrameLoad& f : e.frames) {
    char id[16];
    std::snprintf(id, sizeof id, f.spec.extended ? "0x%08X" : "0x%03X", f.spec.id);
    char bits[24];
    if (f.bits_data > 0) {
      std::snprintf(bits, sizeof bits, "%u+%u", f.bits_nominal, f.bits_data);
    } else {
      std::snprintf(bits, sizeof bits, "%u", f.bits_nominal);
    }
    const std::string route = f.spec.sender + " -> " + f.spec.receiver;
    std::snprintf(line, sizeof line, "%-44s %-10s %-26s %5zu %9s %8g %9.1f %7.2f\n",
                  f.spec.name.c_str(), id, route.c_str(), f.spec.len, bits, f.spec.rate_hz,
                  f.bits_per_second / 1000.0, 100.0 * f.load);
    s += line;
  }
  std::snprintf(
      line, sizeof line,
      "total: %.0f frames/s, %.1f %% of %.0f bit/s%s (worst-case bit stuffing)\n",
      e.frames_per_second, 100.0 * e.load, rates.nominal_bps,
      rates.data_bps > 0
          ? (", data phase " + std::to_string(static_cast<long long>(rates.data_bps)) + " bit/s")
                .c_str()
          : "");
  s += line;
  if (e.warning) {
    std::snprintf(line, sizeof line,
                  "WARNING: bus load %.1f %% is above %.0f %%: frames will be delayed; use a "
                  "higher bitrate, CAN FD, or lower rates\n",
                  100.0 * e.load, 100.0 * kWarnLoad);
    s += line;
  }
  return s;
}

}  // namespace adrc::can::busload
