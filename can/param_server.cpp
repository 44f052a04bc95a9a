#include "can/param_server.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "can/dronecan_node.hpp"

namespace adrc::can {
namespace {

namespace dc = dronecan;
using Value = dc::param::Value;

dc::param::NumericValue bound(const ParamEntry& p, std::optional<double> b) noexcept {
  dc::param::NumericValue n;
  if (!b) return n;
  if (p.value.tag == Value::Tag::integer) {
    n.tag = dc::param::NumericValue::Tag::integer;
    n.integer_value = static_cast<std::int64_t>(*b);
  } else if (p.value.tag == Value::Tag::real) {
    n.tag = dc::param::NumericValue::Tag::real;
    n.real_value = static_cast<float>(*b);
  }
  return n;
}

// The value of `text` for a parameter of p's type, or nullopt when it does not parse.
std::optional<Value> parse_value(const ParamEntry& p, const std::string& text) {
  Value v = p.value;
  std::istringstream in(text);
  switch (p.value.tag) {
    case Value::Tag::integer:
      if (!(in >> v.integer_value)) return std::nullopt;
      break;
    case Value::Tag::real:
      if (!(in >> v.real_value)) return std::nullopt;
      break;
    case Value::Tag::boolean: {
      int b = 0;
      if (!(in >> b) || (b != 0 && b != 1)) return std::nullopt;
      v.boolean_value = static_cast<std::uint8_t>(b);
      break;
    }
    case Value::Tag::string:
      if (!v.string_value.assign(text)) return std::nullopt;
      return v;
    case Value::Tag::empty:
      return std::nullopt;
  }
  std::string rest;
  if (in >> rest) return std::nullopt;  // trailing text
  return v;
}

}  // namespace

std::string param_value_text(const Value& v) {
  std::ostringstream out;
  switch (v.tag) {
    case Value::Tag::integer:
      out << v.integer_value;
      break;
    case Value::Tag::real:
      out.precision(9);
      out << v.real_value;
      break;
    case Value::Tag::boolean:
      out << (v.boolean_value != 0 ? 1 : 0);
      break;
    case Value::Tag::string:
      out << v.string_value.str();
      break;
    case Value::Tag::empty:
      break;
  }
  return out.str();
}

ParamServer::ParamServer(std::vector<ParamEntry> entries, std::string state_file)
    : entries_(std::move(entries)), state_file_(std::move(state_file)) {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const std::string& n = entries_[i].name;
    if (n.empty() || n.size() > dc::GetSet::kMaxName) {
      throw std::invalid_argument("parameter name '" + n + "': 1..92 bytes");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (entries_[j].name == n) throw std::invalid_argument("parameter " + n + " twice");
    }
  }
}

void ParamServer::serve(DronecanNode& node) {
  node.services().add<dc::GetSet>(
      [](void* self, const dc::GetSet::Request& req, const dc::RxTransfer&,
         dc::GetSet::Response& resp) noexcept {
        try {
          static_cast<ParamServer*>(self)->get_set(req, resp);
        } catch (...) {
        }
        return true;
      },
      this);
  node.services().add<dc::ExecuteOpcode>(
      [](void* self, const dc::ExecuteOpcode::Request& req, const dc::RxTransfer&,
         dc::ExecuteOpcode::Response& resp) noexcept {
        try {
          resp.ok = static_cast<ParamServer*>(self)->execute_opcode(req.opcode);
        } catch (...) {
          resp.ok = false;
        }
        return true;
      },
      this);
}

ParamEntry* ParamServer::find(std::string_view name) noexcept {
  for (ParamEntry& p : entries_) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

const ParamEntry* ParamServer::find(std::string_view name) const noexcept {
  return const_cast<ParamServer*>(this)->find(name);
}

std::int64_t ParamServer::integer(std::string_view name) const noexcept {
  const ParamEntry* p = find(name);
  return p != nullptr ? p->value.integer_value : 0;
}

double ParamServer::real(std::string_view name) const noexcept {
  const ParamEntry* p = find(name);
  return p != nullptr ? static_cast<double>(p->value.real_value) : 0.0;
}

bool ParamServer::accept(const ParamEntry& p, const Value& v) const noexcept {
  if (v.tag != p.value.tag) return false;
  double x = 0.0;
  if (v.tag == Value::Tag::integer) {
    x = static_cast<double>(v.integer_value);
  } else if (v.tag == Value::Tag::real) {
    x = static_cast<double>(v.real_value);
    if (!std::isfinite(x)) return false;
  } else {
    return true;
  }
  return (!p.min || x >= *p.min) && (!p.max || x <= *p.max);
}

void ParamServer::get_set(const dc::GetSet::Request& req, dc::GetSet::Response& resp) {
  ParamEntry* p = nullptr;
  if (req.name.len > 0) {
    p = find(req.name.str());
  } else if (req.index < entries_.size()) {
    p = &entries_[req.index];
  }
  if (p == nullptr) {
    ++counters_.unknown;
    return;  // empty response: no such parameter
  }
  if (req.value.tag == Value::Tag::empty) {
    ++counters_.gets;
  } else if (accept(*p, req.value)) {
    p->value = req.value;
    ++counters_.sets;
    if (on_set) on_set(*p);
  } else {
    ++counters_.refused_sets;
  }
  resp.value = p->value;
  resp.default_value = p->default_value;
  resp.min_value = bound(*p, p->min);
  resp.max_value = bound(*p, p->max);
  resp.name.assign(p->name);
}

bool ParamServer::execute_opcode(std::uint8_t opcode) {
  bool ok = false;
  if (opcode == dc::ExecuteOpcode::kOpcodeSave) {
    ok = save();
  } else if (opcode == dc::ExecuteOpcode::kOpcodeErase) {
    reset_to_defaults();
    ++counters_.erases;
    ok = state_file_.empty() || save();
  }
  if (on_opcode) on_opcode(opcode, ok);
  return ok;
}

void ParamServer::reset_to_defaults() noexcept {
  for (ParamEntry& p : entries_) p.value = p.default_value;
}

bool ParamServer::save() noexcept {
  bool ok = false;
  if (!state_file_.empty()) {
    try {
      const std::string tmp = state_file_ + ".tmp";
      std::ofstream f(tmp);
      for (const ParamEntry& p : entries_) f << p.name << ' ' << param_value_text(p.value) << '\n';
      f.close();
      ok = f.good() && std::rename(tmp.c_str(), state_file_.c_str()) == 0;
    } catch (...) {
      ok = false;
    }
  }
  ++(ok ? counters_.saves : counters_.save_failures);
  return ok;
}

std::vector<std::string> ParamServer::load() {
  reset_to_defaults();
  std::vector<std::string> problems;
  if (state_file_.empty()) return problems;
  std::ifstream f(state_file_);
  if (!f) return problems;  // nothing saved yet
  std::string line;
  int number = 0;
  while (std::getline(f, line)) {
    ++number;
    if (line.empty()) continue;
    const std::size_t space = line.find(' ');
    const std::string name = line.substr(0, space);
    const std::string text = space == std::string::npos ? "" : line.substr(space + 1);
    const std::string where = state_file_ + ":" + std::to_string(number) + ": ";
    ParamEntry* p = find(name);
    if (p == nullptr) {
      problems.push_back(where + "no parameter " + name + "; skipped");
      continue;
    }
    const std::optional<Value> v = parse_value(*p, text);
    if (!v || !accept(*p, *v)) {
      problems.push_back(where + name + " = '" + text + "' is not a valid " +
                         dc::param::to_string(p->value.tag) + "; default kept");
      continue;
    }
    p->value = *v;
  }
  return problems;
}

}  // namespace adrc::can
