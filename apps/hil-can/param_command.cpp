#include "apps/hil-can/param_command.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

namespace adrc::hil_can {
namespace {

namespace dc = can::dronecan;
using Tag = dc::param::Value::Tag;

std::string real_text(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

[[noreturn]] void bad_value(const std::string& name, Tag tag, const std::string& text,
                            const std::string& why) {
  throw UsageError("cannot set " + name + " (" + dc::param::to_string(tag) + ") to '" + text +
                   "': " + why);
}

// True when v is outside the response's bounds (where the node gave them).
std::optional<std::string> out_of_range(const dc::param::Value& v, const dc::GetSet::Response& r) {
  using NTag = dc::param::NumericValue::Tag;
  const auto as_double = [](const dc::param::NumericValue& n) {
    return n.tag == NTag::integer ? static_cast<double>(n.integer_value)
                                  : static_cast<double>(n.real_value);
  };
  double x = 0;
  if (v.tag == Tag::integer) {
    x = static_cast<double>(v.integer_value);
  } else if (v.tag == Tag::real) {
    x = v.real_value;
  } else {
    return std::nullopt;
  }
  const bool has_min = r.min_value.tag != NTag::empty;
  const bool has_max = r.max_value.tag != NTag::empty;
  if ((has_min && x < as_double(r.min_value)) || (has_max && x > as_double(r.max_value))) {
    return "outside the node's range " + (has_min ? numeric_text(r.min_value) : "") + ".." +
           (has_max ? numeric_text(r.max_value) : "");
  }
  return std::nullopt;
}

std::string no_answer(const ParamOptions& o, const std::string& error) {
  return error + " on " + o.bus.iface + " (is node " + std::to_string(o.node) +
         " on the bus? hil-can nodes " + o.bus.iface + ")";
}

}  // namespace

std::string value_text(const dc::param::Value& v) {
  switch (v.tag) {
    case Tag::empty:
      return "(empty)";
    case Tag::integer:
      return std::to_string(v.integer_value);
    case Tag::real:
      return real_text(v.real_value);
    case Tag::boolean:
      return v.boolean_value != 0 ? "true" : "false";
    case Tag::string:
      return std::string(v.string_value.str());
  }
  return "?";
}

std::string numeric_text(const dc::param::NumericValue& v) {
  switch (v.tag) {
    case dc::param::NumericValue::Tag::empty:
      return "";
    case dc::param::NumericValue::Tag::integer:
      return std::to_string(v.integer_value);
    case dc::param::NumericValue::Tag::real:
      return real_text(v.real_value);
  }
  return "?";
}

dc::param::Value parse_value_like(const dc::param::Value& like, const std::string& text,
                                  const std::string& name) {
  switch (like.tag) {
    case Tag::integer: {
      std::int64_t v = 0;
      const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
      const char* first = text.data() + (hex ? 2 : 0);
      const char* last = text.data() + text.size();
      const auto r = std::from_chars(first, last, v, hex ? 16 : 10);
      if (r.ec == std::errc::result_out_of_range) bad_value(name, like.tag, text, "out of int64 range");
      if (r.ec != std::errc() || r.ptr != last || first == last) {
        bad_value(name, like.tag, text, "not an integer");
      }
      return dc::param::Value::integer(v);
    }
    case Tag::real: {
      float v = 0;
      const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
      if (r.ec != std::errc() || r.ptr != text.data() + text.size() || text.empty()) {
        bad_value(name, like.tag, text, "not a number");
      }
      if (!std::isfinite(v)) bad_value(name, like.tag, text, "not finite");
      return dc::param::Value::real(v);
    }
    case Tag::boolean: {
      const std::string t = lower(text);
      if (t == "true" || t == "1" || t == "yes" || t == "on") return dc::param::Value::boolean(true);
      if (t == "false" || t == "0" || t == "no" || t == "off") {
        return dc::param::Value::boolean(false);
      }
      bad_value(name, like.tag, text, "not a boolean (true/false, 1/0, yes/no, on/off)");
    }
    case Tag::string: {
      const auto v = dc::param::Value::string(text);
      if (!v) bad_value(name, like.tag, text, "longer than 128 bytes");
      return *v;
    }
    case Tag::empty:
      break;
  }
  bad_value(name, like.tag, text, "the node reports no value type for it");
}

std::string param_line(const dc::GetSet::Response& r) {
  std::string s = std::string(r.name.str()) + " = " + value_text(r.value) + " (" +
                  dc::param::to_string(r.value.tag);
  if (r.default_value.tag != Tag::empty) s += ", default " + value_text(r.default_value);
  const bool has_min = r.min_value.tag != dc::param::NumericValue::Tag::empty;
  const bool has_max = r.max_value.tag != dc::param::NumericValue::Tag::empty;
  if (has_min || has_max) s += ", range " + numeric_text(r.min_value) + ".." + numeric_text(r.max_value);
  return s + ")";
}

Json param_json(const dc::GetSet::Response& r, std::optional<unsigned> index) {
  Json j;
  if (index) j["index"] = *index;
  j["name"] = std::string(r.name.str());
  j["type"] = dc::param::to_string(r.value.tag);
  j["value"] = value_json(r.value);
  j["default"] = value_json(r.default_value);
  j["min"] = numeric_json(r.min_value);
  j["max"] = numeric_json(r.max_value);
  return j;
}

int run_param(const ParamOptions& o, std::ostream& out, std::ostream& err) {
  return run_bus_command("param", err, [&]() -> int {
    if (o.save && o.erase) throw UsageError("--save and --erase exclude each other");
    if (o.erase && o.value) throw UsageError("--erase resets every parameter: do not also set one");
    if (o.name && o.name->size() > dc::GetSet::kMaxName) {
      throw UsageError("parameter name '" + *o.name + "' is longer than 92 bytes");
    }
    auto node = open_node(o.bus, "param");
    bool id_warned = false;
    const auto server = static_cast<std::uint8_t>(o.node);
    const auto get_set = [&](const dc::GetSet::Request& req) {
      auto r = node->call_blocking<dc::GetSet>(server, req);
      if (!r) throw std::runtime_error(no_answer(o, r.error));
      warn_once_on_id_conflict(*node, err, id_warned);
      return *r.response;
    };

    if (!o.name && !o.save && !o.erase) {  // list by index
      Json all = Json::array();
      unsigned count = 0;
      for (unsigned index = 0; index <= dc::GetSet::kMaxIndex; ++index) {
        dc::GetSet::Request req;
        req.index = static_cast<std::uint16_t>(index);
        const dc::GetSet::Response r = get_set(req);
        if (r.name.len == 0) break;  // past the last parameter
        ++count;
        if (o.json) {
          all.push_back(param_json(r, index));
        } else {
          out << index << "\t" << param_line(r) << "\n" << std::flush;
        }
      }
      if (o.json) out << all.dump() << "\n";
      if (count == 0) err << "hil-can param: node " << o.node << " has no parameters\n";
      return 0;
    }

    if (o.name) {
      dc::GetSet::Request req;
      req.name.assign(*o.name);
      const dc::GetSet::Response current = get_set(req);
      if (current.name.len == 0) {
        err << "hil-can param: node " << o.node << " has no parameter '" << *o.name
            << "' (list them: hil-can param " << o.bus.iface << " " << o.node << ")\n";
        return 1;
      }
      dc::GetSet::Response shown = current;
      if (o.value) {
        req.value = parse_value_like(current.value, *o.value, *o.name);
        if (const auto why = out_of_range(req.value, current)) {
          throw UsageError("cannot set " + *o.name + " to " + *o.value + ": " + *why);
        }
        shown = get_set(req);
        if (!dc::param::same(shown.value, req.value)) {
          err << "hil-can param: node " << o.node << " kept " << *o.name << " = "
              << value_text(shown.value) << " (asked for " << value_text(req.value) << ")\n";
          return 1;
        }
      }
      if (o.json) {
        out << param_json(shown, std::nullopt).dump() << "\n";
      } else {
        out << param_line(shown) << "\n";
      }
    }

    if (o.save || o.erase) {
      dc::ExecuteOpcode::Request req;
      req.opcode = o.save ? dc::ExecuteOpcode::kOpcodeSave : dc::ExecuteOpcode::kOpcodeErase;
      const auto r = node->call_blocking<dc::ExecuteOpcode>(server, req);
      if (!r) throw std::runtime_error(no_answer(o, r.error));
      const char* what = o.save ? "save" : "erase";
      if (o.json) {
        out << Json{{"opcode", what}, {"ok", r.response->ok}}.dump() << "\n";
      } else {
        out << "node " << o.node << ": " << what << (r.response->ok ? " done" : " FAILED") << "\n";
      }
      if (!r.response->ok) {
        err << "hil-can param: node " << o.node << " answered that the " << what << " failed\n";
        return 1;
      }
      if (o.erase) {
        err << "hil-can param: the defaults usually take effect after a restart (hil-can restart "
            << o.bus.iface << " " << o.node << ")\n";
      }
    }
    return 0;
  });
}

void add_param_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ParamOptions>();
  CLI::App* sub = app.add_subcommand(
      "param",
      "A node's parameters (uavcan.protocol.param.GetSet / ExecuteOpcode): list them (no NAME), "
      "read one (NAME), write one (NAME VALUE, typed as the parameter is), --save to "
      "non-volatile memory, --erase to defaults");
  add_bus_options(sub, o->bus, can::kDefaultToolNodeId);
  sub->add_option("NODE", o->node, "the node's ID")->required()->check(CLI::Range(1u, 127u));
  sub->add_option("NAME", o->name, "parameter name, e.g. ESC_INDEX");
  sub->add_option("VALUE", o->value, "new value (integer, real, true/false or text, as the parameter)");
  sub->add_flag("--save", o->save, "then store the parameters in the node's non-volatile memory");
  sub->add_flag("--erase", o->erase, "reset the node's parameters to their defaults");
  sub->add_flag("--json", o->json, "JSON output");
  sub->callback([o, &exit_code] { exit_code = run_param(*o, std::cout, std::cerr); });
}

}  // namespace adrc::hil_can
