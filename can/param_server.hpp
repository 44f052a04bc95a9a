// A node's parameter server (uavcan.protocol.param.GetSet and ExecuteOpcode,
// can/dronecan/param.hpp) as the firmware has one (AM32, libcanard's example ESC): a fixed table of
// named parameters with defaults and numeric bounds, served by index (a tool's listing) and by
// name; SAVE writes the table to a state file, ERASE resets it to the defaults and saves that;
// load() reads the file back at start and after a restart.
//
// Set: a request's value is taken when it has the parameter's type and, for numbers, lies within
// its bounds; otherwise the parameter is unchanged and the response carries the value it keeps
// (how a tool sees the refusal). Every refusal is counted.
//
// The state file: one "NAME VALUE" line per parameter (integers, reals, 0/1, text), written to
// FILE.tmp and renamed. A line that does not parse, names no parameter or holds a value out of
// range is skipped and reported by load(); the parameter keeps its default.
//
// Not RT-safe (strings, files). Not movable once serve() registered it on a node.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "can/dronecan/param.hpp"

namespace adrc::can {

class DronecanNode;

struct ParamEntry {
  std::string name;  // at most 92 bytes
  dronecan::param::Value value;
  dronecan::param::Value default_value;
  std::optional<double> min, max;  // numeric bounds (integers and reals), inclusive
};

struct ParamServerCounters {
  std::uint64_t gets = 0;
  std::uint64_t sets = 0;
  std::uint64_t refused_sets = 0;  // wrong type or out of range
  std::uint64_t unknown = 0;       // no such name or index
  std::uint64_t saves = 0;
  std::uint64_t save_failures = 0;
  std::uint64_t erases = 0;
};

class ParamServer {
 public:
  // Throws std::invalid_argument for an empty or too long name or a duplicate.
  ParamServer(std::vector<ParamEntry> entries, std::string state_file);
  ParamServer(const ParamServer&) = delete;
  ParamServer& operator=(const ParamServer&) = delete;

  // Registers GetSet and ExecuteOpcode on the node (again after the node was recreated).
  void serve(DronecanNode& node);

  // Called after a parameter was set over the bus, and after SAVE / ERASE (ok or not).
  std::function<void(const ParamEntry&)> on_set;
  std::function<void(std::uint8_t opcode, bool ok)> on_opcode;

  ParamEntry* find(std::string_view name) noexcept;
  const ParamEntry* find(std::string_view name) const noexcept;
  // The value of an integer / real parameter (0 when there is no such parameter).
  std::int64_t integer(std::string_view name) const noexcept;
  double real(std::string_view name) const noexcept;
  const std::vector<ParamEntry>& entries() const noexcept { return entries_; }
  const std::string& state_file() const noexcept { return state_file_; }
  const ParamServerCounters& counters() const noexcept { return counters_; }

  void reset_to_defaults() noexcept;
  // Writes the state file; false when there is none or it cannot be written.
  bool save() noexcept;
  // Defaults, then the state file if it exists. Returns one message per line it skipped.
  std::vector<std::string> load();

  // The GetSet semantics on the table (what serve() answers). Pure apart from on_set.
  void get_set(const dronecan::GetSet::Request& req, dronecan::GetSet::Response& resp);
  bool execute_opcode(std::uint8_t opcode);

 private:
  bool accept(const ParamEntry& p, const dronecan::param::Value& v) const noexcept;

  std::vector<ParamEntry> entries_;
  std::string state_file_;
  ParamServerCounters counters_;
};

// "NAME VALUE" text of a value, as the state file holds it.
std::string param_value_text(const dronecan::param::Value& v);

}  // namespace adrc::can
