// `hil-can param IFACE NODE [NAME [VALUE]] [--save | --erase]`: a node's configuration
// parameters through uavcan.protocol.param.GetSet and ExecuteOpcode (list by index, read and
// write by name, save to / erase from its non-volatile memory). This is how a new ESC gets its
// ESC_INDEX.
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <optional>
#include <string>

#include "apps/hil-can/bus_command.hpp"
#include "apps/hil-can/message_json.hpp"
#include "can/dronecan/param.hpp"

namespace adrc::hil_can {

struct ParamOptions {
  BusOptions bus;
  unsigned node = 0;
  std::optional<std::string> name;
  std::optional<std::string> value;
  bool save = false;
  bool erase = false;
  bool json = false;
};

// The value as text ("2", "0.25", "true", the string itself; "(empty)"). Pure.
std::string value_text(const can::dronecan::param::Value& v);
std::string numeric_text(const can::dronecan::param::NumericValue& v);
// VALUE parsed as the type of `like` (the parameter's current value): integers in decimal or
// 0x hex, reals (finite), booleans true/false/1/0/yes/no/on/off, strings as they are.
// Throws UsageError naming the parameter, its type and the text. Pure.
can::dronecan::param::Value parse_value_like(const can::dronecan::param::Value& like,
                                             const std::string& text, const std::string& name);
// One parameter as a line: "NAME = VALUE (type, default D, range MIN..MAX)". Pure.
std::string param_line(const can::dronecan::GetSet::Response& r);
Json param_json(const can::dronecan::GetSet::Response& r, std::optional<unsigned> index);

int run_param(const ParamOptions& options, std::ostream& out, std::ostream& err);

void add_param_command(CLI::App& app, int& exit_code);

}  // namespace adrc::hil_can
