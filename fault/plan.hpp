// A fault plan: what the bus fault injector (apps/hil-fault) does to the frames it forwards
// between the controller's CAN interface and the plant's. docs/faults.md describes every field
// and the YAML schema (sim/fault_plan_yaml.hpp reads it).
//
// A plan is a list of rules. A rule applies to one or both directions, to the frames its Match
// accepts, in its time window [start_s, end_s) (seconds since the injector's time zero), and holds
// one or more faults. A frame passes through every rule of its direction in order; within a rule
// the faults act in this order: stuck, drop, corrupt, delay, duplicate, reorder. A rule with
// `babble` is a source of frames instead (no Match, no other fault).
//
// Units: SI (seconds, bits per second, Hz); converted once, to nanoseconds, by the injector.
// FaultPlan::validate() throws PlanError naming the field ("rules[2].drop.probability"), its
// value and the allowed range. Nothing here is used on the real-time path except Match::matches.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "can/frame.hpp"

namespace adrc::fault {

enum class Direction : std::uint8_t {
  to_plant = 0,       // received on the controller's interface, sent on the plant's
  to_controller = 1,  // received on the plant's interface, sent on the controller's
};
inline constexpr std::size_t kDirections = 2;

// "to_plant", "to_controller". RT-safe.
const char* to_string(Direction d) noexcept;

enum class Directions : std::uint8_t { to_plant, to_controller, both };
// True when `set` includes `d`. RT-safe.
bool includes(Directions set, Direction d) noexcept;

inline constexpr double kForever = std::numeric_limits<double>::infinity();

// Which frames a rule applies to: (frame id & mask) == id, of the given format and kind. The
// default (mask 0, any, any) accepts every frame.
struct Match {
  enum class Format : std::uint8_t { any, standard, extended };
  enum class Kind : std::uint8_t { any, classic, fd };
  std::uint32_t id = 0;
  std::uint32_t mask = 0;  // bits of the ID compared; id may have no bit outside the mask
  Format format = Format::any;
  Kind kind = Kind::any;

  // Exactly one identifier (every bit of its width compared).
  static Match exact(std::uint32_t id, bool extended) noexcept;
  // DroneCAN messages of one data type ID (0..65535), from any node or from `source_node` (1..127;
  // 0: anonymous). Extended frames, service bit clear (docs/protocol.md).
  static Match dronecan(std::uint16_t data_type_id, std::optional<std::uint8_t> source_node) noexcept;

  // RT-safe.
  bool matches(const can::Frame& f) const noexcept;
};

// Frame loss as a Gilbert-Elliott channel: a good and a bad (burst) state, each with its own loss
// probability, and per frame a transition good -> bad with p_enter_burst, bad -> good with
// p_exit_burst (mean burst length 1 / p_exit_burst frames). With p_enter_burst = 0 it is
// independent loss with `probability`.
struct Drop {
  double probability = 0.0;    // loss probability in the good state, [0, 1]
  double p_enter_burst = 0.0;  // [0, 1]
  double p_exit_burst = 1.0;   // (0, 1]
  double burst_loss = 1.0;     // loss probability in the bad state, [0, 1]

  // The long-run share of frames lost: pi_bad * burst_loss + pi_good * probability.
  double mean_loss() const noexcept;
};

// Added latency: delay_s + uniform(-jitter_s, +jitter_s) for a `probability` share of frames.
// keep_order: a frame of this rule never leaves before one that came earlier through this rule
// (a FIFO with a variable delay, as a slow gateway); false lets jitter reorder frames.
struct Delay {
  double probability = 1.0;  // [0, 1]
  double delay_s = 0.0;      // [0, 10] s
  double jitter_s = 0.0;     // [0, delay_s] s
  bool keep_order = true;
};

// Extra copies of a frame: `copies` more, gap_s apart after the original.
struct Duplicate {
  double probability = 0.0;  // [0, 1]
  std::uint32_t copies = 1;  // [1, 16]
  double gap_s = 0.0;        // [0, 1] s
};

// A frame held back until `distance` later frames of its direction have left (or max_hold_s has
// passed, on a quiet bus), then sent: the multiset of frames is kept, their order is not.
struct Reorder {
  double probability = 0.0;   // [0, 1]
  std::uint32_t distance = 1;  // [1, 64]
  double max_hold_s = 0.1;     // (0, 10] s
};

// What corruption changes. The DroneCAN targets use the tail byte (the last data byte: start[7]
// end[6] toggle[5] transfer_id[4:0]) and the transfer CRC (bytes 0-1 of a transfer's first frame).
enum class CorruptTarget : std::uint8_t {
  payload,      // `bits` distinct random bits of data[first_byte .. last_byte]
  tail_byte,    // `bits` distinct random bits of the tail byte
  toggle,       // the toggle bit of the tail byte
  transfer_id,  // the transfer ID: another value (one of the other 31)
  crc,          // `bits` distinct bits of the CRC; only start frames of multi-frame transfers
};
const char* to_string(CorruptTarget t) noexcept;  // "payload", ... RT-safe

struct Corrupt {
  double probability = 0.0;  // [0, 1]
  CorruptTarget target = CorruptTarget::payload;
  std::uint32_t bits = 1;         // [1, 64] payload, [1, 8] tail_byte, [1, 16] crc; 1 otherwise
  std::uint32_t first_byte = 0;   // payload only, [0, 63]
  std::uint32_t last_byte = 63;   // payload only, [first_byte, 63] (cut to the frame's length)
};

// A stuck sender. The first frame of each ID in the window is kept; then
//   freeze: every later frame of that ID leaves with the kept content (stale data, own timing);
//   repeat: later frames of that ID are absorbed and the kept frame is sent every period_s
//           (a transmitter stuck on one frame).
struct Stuck {
  enum class Mode : std::uint8_t { freeze, repeat };
  Mode mode = Mode::freeze;
  double period_s = 0.0;  // repeat: [1e-5, 10] s; freeze: 0
};
inline constexpr std::size_t kStuckIds = 8;  // IDs a stuck rule keeps (more are passed through)

// A babbling node: `frame` sent on the direction's output at a bus load (a share of the bus time
// at the given bit rates, worst-case stuffing: can/busload.hpp) or at a rate, in the window.
struct Babble {
  enum class Pattern : std::uint8_t { fixed, counter, random };
  can::Frame frame;                 // id, format, fd/brs, len, data
  Pattern pattern = Pattern::fixed;  // counter: byte 0 counts; random: seeded random data
  double load = 0.0;                 // (0, 1], or 0 when rate_hz is given
  double rate_hz = 0.0;              // (0, 1e5], or 0 when load is given
  double bitrate_bps = 1e6;          // nominal bit rate for `load`, [1e4, 1e7]
  double data_bitrate_bps = 0.0;     // FD data phase (brs); 0: the nominal rate

  // The frames per second it sends (from rate_hz, or from load and the frame's length).
  double frames_per_second() const noexcept;
};

struct Rule {
  std::string name;  // for the summary; may be empty
  Directions directions = Directions::both;
  Match match;
  double start_s = 0.0;     // [0, inf)
  double end_s = kForever;  // (start_s, inf]
  std::optional<Stuck> stuck;
  std::optional<Drop> drop;
  std::optional<Corrupt> corrupt;
  std::optional<Delay> delay;
  std::optional<Duplicate> duplicate;
  std::optional<Reorder> reorder;
  std::optional<Babble> babble;
};

struct FaultPlan {
  std::uint64_t seed = 1;
  std::vector<Rule> rules;
  // Frames each direction may hold at once (delayed, duplicated, injected), [16, 1e6]. A frame
  // that finds the queue full is lost and counted (queue_full).
  std::size_t queue_frames = 4096;

  // Throws PlanError for the first field out of range.
  void validate() const;
};

// Checks one rule; the fields of a PlanError are prefixed by `path` ("rules[2]", or "" for a rule
// on its own: "drop.probability"). FaultPlan::validate() calls it for every rule.
void validate_rule(const Rule& rule, const std::string& path);

// A plan field out of range. field() is its path in the plan ("rules[2].drop.probability"), so
// that a file reader can point at its line; what() is "<field> = <value> is not allowed (allowed:
// <range>)" or "<field>: <problem>". value(), allowed() and problem() are its parts, for a reader
// that re-frames it as a configuration error (sim/fault_plan_yaml: adrc::ConfigError with file and
// line): value and allowed are empty for a problem that is not about a number.
class PlanError : public std::invalid_argument {
 public:
  PlanError(std::string field, std::string problem, std::string value = "",
            std::string allowed = "");
  const std::string& field() const noexcept { return field_; }
  const std::string& problem() const noexcept { return problem_; }
  const std::string& value() const noexcept { return value_; }
  const std::string& allowed() const noexcept { return allowed_; }

 private:
  std::string field_, problem_, value_, allowed_;
};

}  // namespace adrc::fault
