#include "fault/plan.hpp"

#include <cmath>
#include <sstream>

#include "can/busload.hpp"

namespace adrc::fault {

namespace {

constexpr double kMaxDelayS = 10.0;
constexpr double kMaxRateHz = 1e5;

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string hex_text(std::uint32_t v) {
  std::ostringstream s;
  s << "0x" << std::hex << std::uppercase << v;
  return s.str();
}

// Collects the path of the rule being checked, so that every message names its field.
class Checker {
 public:
  explicit Checker(std::string prefix) : prefix_(std::move(prefix)) {}

  // The path of `field`; "" is the rule itself.
  std::string path(const std::string& field) const {
    if (!field.empty()) return prefix_ + field;
    return !prefix_.empty() && prefix_.back() == '.' ? prefix_.substr(0, prefix_.size() - 1)
                                                     : prefix_;
  }
  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw PlanError(path(field), problem);
  }
  [[noreturn]] void out_of_range(const std::string& field, double value,
                                 const std::string& allowed) const {
    throw PlanError(path(field), "is not allowed", number_text(value), allowed);
  }
  // lo <= v <= hi (lo_open: lo < v), finite unless hi is infinite.
  void range(const std::string& field, double v, double lo, double hi, bool lo_open,
             const std::string& unit = "") const {
    const bool ok = !std::isnan(v) && (lo_open ? v > lo : v >= lo) && v <= hi &&
                    (std::isfinite(v) || std::isinf(hi));
    if (!ok) {
      out_of_range(field, v,
                   std::string(lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) +
                       "]" + (unit.empty() ? "" : " " + unit));
    }
  }
  void count(const std::string& field, std::uint64_t v, std::uint64_t lo, std::uint64_t hi) const {
    if (v < lo || v > hi) {
      out_of_range(field, static_cast<double>(v),
                   "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
  }
  void probability(const std::string& field, double p) const { range(field, p, 0.0, 1.0, false); }

 private:
  std::string prefix_;
};

void check_match(const Checker& c, const Match& m) {
  const std::uint32_t width = m.format == Match::Format::standard ? can::kStdIdMask
                                                                  : can::kExtIdMask;
  if ((m.mask & ~width) != 0) {
    c.fail("match.mask", hex_text(m.mask) + " has bits outside the " +
                             (width == can::kStdIdMask ? "11" : "29") + "-bit ID");
  }
  if ((m.id & ~m.mask) != 0) {
    c.fail("match.id", hex_text(m.id) + " has bits outside the mask " + hex_text(m.mask) +
                           " (they would never be compared)");
  }
}

void check_babble(const Checker& c, const Babble& b) {
  if (!can::frame_is_valid(b.frame)) {
    c.fail("babble", "not a valid CAN frame (id within its width, length 0..8, or an FD length "
                     "0..8, 12, 16, 20, 24, 32, 48, 64; no remote FD frame)");
  }
  if ((b.load > 0.0) == (b.rate_hz > 0.0)) {
    c.fail("babble", "give exactly one of load (a share of the bus time) and rate_hz");
  }
  if (b.rate_hz > 0.0) c.range("babble.rate_hz", b.rate_hz, 0.0, kMaxRateHz, true, "Hz");
  if (b.load > 0.0) c.range("babble.load", b.load, 0.0, 1.0, true);
  c.range("babble.bitrate_bps", b.bitrate_bps, 1e4, 1e7, false, "bit/s");
  if (b.data_bitrate_bps != 0.0) {
    c.range("babble.data_bitrate_bps", b.data_bitrate_bps, 1e4, 1e7, false, "bit/s");
  }
  const double rate = b.frames_per_second();
  if (!(rate <= kMaxRateHz)) {
    c.fail("babble.load", number_text(b.load) + " of the bus is " + number_text(rate) +
                              " frames/s, more than the injector sends (" +
                              number_text(kMaxRateHz) + ")");
  }
}

void check_rule(const Checker& c, const Rule& r) {
  c.range("start_s", r.start_s, 0.0, kForever, false, "s");
  if (!std::isfinite(r.start_s)) c.out_of_range("start_s", r.start_s, "finite, >= 0 s");
  if (!(r.end_s > r.start_s)) {
    c.out_of_range("end_s", r.end_s, "> start_s = " + number_text(r.start_s) + " s");
  }
  const bool frame_fault = r.stuck || r.drop || r.corrupt || r.delay || r.duplicate || r.reorder;
  if (r.babble) {
    if (frame_fault) c.fail("babble", "a babble rule is a source of frames: no other fault in it");
    if (r.match.mask != 0 || r.match.format != Match::Format::any ||
        r.match.kind != Match::Kind::any) {
      c.fail("match", "a babble rule matches no frames: leave match out");
    }
    check_babble(c, *r.babble);
    return;
  }
  if (!frame_fault) {
    c.fail("", "no fault: give one or more of stuck, drop, corrupt, delay, duplicate, reorder, "
               "babble");
  }
  check_match(c, r.match);
  if (r.stuck) {
    if (r.stuck->mode == Stuck::Mode::repeat) {
      c.range("stuck.period_s", r.stuck->period_s, 1e-5, kMaxDelayS, false, "s");
    } else if (r.stuck->period_s != 0.0) {
      c.fail("stuck.period_s", "only with mode: repeat (freeze keeps the frames' own timing)");
    }
  }
  if (r.drop) {
    c.probability("drop.probability", r.drop->probability);
    c.probability("drop.burst.p_enter", r.drop->p_enter_burst);
    c.range("drop.burst.p_exit", r.drop->p_exit_burst, 0.0, 1.0, true);
    c.probability("drop.burst.loss", r.drop->burst_loss);
  }
  if (r.corrupt) {
    const Corrupt& k = *r.corrupt;
    c.probability("corrupt.probability", k.probability);
    switch (k.target) {
      case CorruptTarget::payload:
        c.count("corrupt.first_byte", k.first_byte, 0, can::kFdMaxLen - 1);
        c.count("corrupt.last_byte", k.last_byte, k.first_byte, can::kFdMaxLen - 1);
        c.count("corrupt.bits", k.bits, 1, 64);
        break;
      case CorruptTarget::tail_byte:
        c.count("corrupt.bits", k.bits, 1, 8);
        break;
      case CorruptTarget::crc:
        c.count("corrupt.bits", k.bits, 1, 16);
        break;
      case CorruptTarget::toggle:
      case CorruptTarget::transfer_id:
        c.count("corrupt.bits", k.bits, 1, 1);
        break;
    }
    if (k.target != CorruptTarget::payload && (k.first_byte != 0 || k.last_byte != 63)) {
      c.fail("corrupt.first_byte", "first_byte and last_byte are for target: payload only");
    }
  }
  if (r.delay) {
    c.probability("delay.probability", r.delay->probability);
    c.range("delay.delay_s", r.delay->delay_s, 0.0, kMaxDelayS, false, "s");
    c.range("delay.jitter_s", r.delay->jitter_s, 0.0, r.delay->delay_s, false,
            "s, at most delay_s");
  }
  if (r.duplicate) {
    c.probability("duplicate.probability", r.duplicate->probability);
    c.count("duplicate.copies", r.duplicate->copies, 1, 16);
    c.range("duplicate.gap_s", r.duplicate->gap_s, 0.0, 1.0, false, "s");
  }
  if (r.reorder) {
    c.probability("reorder.probability", r.reorder->probability);
    c.count("reorder.distance", r.reorder->distance, 1, 64);
    c.range("reorder.max_hold_s", r.reorder->max_hold_s, 0.0, kMaxDelayS, true, "s");
  }
}

}  // namespace

const char* to_string(Direction d) noexcept {
  return d == Direction::to_plant ? "to_plant" : "to_controller";
}

bool includes(Directions set, Direction d) noexcept {
  return set == Directions::both || (set == Directions::to_plant) == (d == Direction::to_plant);
}

const char* to_string(CorruptTarget t) noexcept {
  switch (t) {
    case CorruptTarget::payload:
      return "payload";
    case CorruptTarget::tail_byte:
      return "tail_byte";
    case CorruptTarget::toggle:
      return "toggle";
    case CorruptTarget::transfer_id:
      return "transfer_id";
    case CorruptTarget::crc:
      return "crc";
  }
  return "?";
}

Match Match::exact(std::uint32_t id, bool extended) noexcept {
  return Match{id, extended ? can::kExtIdMask : can::kStdIdMask,
               extended ? Format::extended : Format::standard, Kind::any};
}

Match Match::dronecan(std::uint16_t data_type_id, std::optional<std::uint8_t> source_node) noexcept {
  // priority[28:24] data_type_id[23:8] service_not_message[7] source_node[6:0]
  Match m;
  m.format = Format::extended;
  m.id = std::uint32_t{data_type_id} << 8;
  m.mask = 0xFFFFu << 8 | 0x80u;
  if (source_node) {
    m.id |= *source_node & 0x7Fu;
    m.mask |= 0x7Fu;
  }
  return m;
}

bool Match::matches(const can::Frame& f) const noexcept {
  if (format == Format::standard && f.extended) return false;
  if (format == Format::extended && !f.extended) return false;
  if (kind == Kind::classic && f.fd) return false;
  if (kind == Kind::fd && !f.fd) return false;
  return (f.id & mask) == id;
}

double Drop::mean_loss() const noexcept {
  if (p_enter_burst <= 0.0) return probability;
  const double pi_bad = p_enter_burst / (p_enter_burst + p_exit_burst);
  return pi_bad * burst_loss + (1.0 - pi_bad) * probability;
}

double Babble::frames_per_second() const noexcept {
  if (rate_hz > 0.0) return rate_hz;
  if (!(bitrate_bps > 0.0)) return 0.0;
  double seconds = 0.0;
  if (frame.fd) {
    const can::busload::FdBits bits = can::busload::fd_frame_bits(frame.extended, frame.len,
                                                                  frame.brs);
    const double data_bps = data_bitrate_bps > 0.0 ? data_bitrate_bps : bitrate_bps;
    seconds = bits.nominal / bitrate_bps + bits.data / data_bps;
  } else {
    seconds = can::busload::classic_frame_bits(frame.extended, frame.rtr ? 0 : frame.len) /
              bitrate_bps;
  }
  return seconds > 0.0 ? load / seconds : 0.0;
}

namespace {
std::string plan_error_text(const std::string& field, const std::string& problem,
                            const std::string& value, const std::string& allowed) {
  if (!value.empty()) {
    return field + " = " + value + " " + problem + " (allowed: " + allowed + ")";
  }
  return field.empty() ? problem : field + ": " + problem;
}
}  // namespace

PlanError::PlanError(std::string field, std::string problem, std::string value,
                     std::string allowed)
    : std::invalid_argument(plan_error_text(field, problem, value, allowed)),
      field_(std::move(field)),
      problem_(std::move(problem)),
      value_(std::move(value)),
      allowed_(std::move(allowed)) {}

void validate_rule(const Rule& rule, const std::string& path) {
  check_rule(Checker(path.empty() ? path : path + "."), rule);
}

void FaultPlan::validate() const {
  const Checker plan("");
  plan.count("queue_frames", queue_frames, 16, 1'000'000);
  for (std::size_t i = 0; i < rules.size(); ++i) {
    validate_rule(rules[i], "rules[" + std::to_string(i) + "]");
  }
}

}  // namespace adrc::fault
