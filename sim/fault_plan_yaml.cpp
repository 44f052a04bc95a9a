// YAML -> fault::FaultPlan. The keys are the field names of fault/plan.hpp; the ranges are the
// plan's own (fault::validate_rule), re-worded here with the file, the line and the YAML path.
#include "sim/fault_plan_yaml.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

namespace adrc::sim {

namespace {

constexpr std::uintmax_t kMaxFileBytes = 1 << 20;

std::string hex(std::uint64_t v) {
  std::ostringstream s;
  s << "0x" << std::hex << std::uppercase << v;
  return s.str();
}

// An unsigned integer in decimal or 0x hex, within [lo, hi] (printed in hex when `as_hex`).
std::optional<std::uint64_t> get_integer(MapReader& m, const char* key, std::uint64_t lo,
                                         std::uint64_t hi, bool as_hex = false) {
  if (!m.has(key)) return std::nullopt;
  const YAML::Node n = m.at(key);
  const std::string path = m.path_of(key);
  if (!n.IsScalar() || n.Tag() == "!") {
    m.source().fail(n, path, "expected an integer (decimal or 0x hex), got " + describe_node(n));
  }
  const std::string& s = n.Scalar();
  const bool is_hex = s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
  const char* begin = s.data() + (is_hex ? 2 : 0);
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(begin, s.data() + s.size(), v, is_hex ? 16 : 10);
  if (ec != std::errc() || end != s.data() + s.size()) {
    m.source().fail(n, path, "expected an integer (decimal or 0x hex), got '" + s + "'");
  }
  if (v < lo || v > hi) {
    const auto text = [&](std::uint64_t x) { return as_hex ? hex(x) : std::to_string(x); };
    m.source().fail(n, path,
                    text(v) + " is out of range (allowed: [" + text(lo) + ", " + text(hi) + "])");
  }
  return v;
}

template <class T>
void get_count(MapReader& m, const char* key, T& out, std::uint64_t lo, std::uint64_t hi) {
  if (const auto v = get_integer(m, key, lo, hi)) out = static_cast<T>(*v);
}

void get_bool(MapReader& m, const char* key, bool& out) {
  m.get_enum(key, out, {{"true", true}, {"false", false}});
}

void read_match(MapReader m, fault::Match& match) {
  if (m.has("dronecan_type")) {
    for (const char* other : {"id", "mask", "format"}) {
      if (m.has(other)) {
        m.source().fail(m.at(other), m.path_of(other),
                        "give either dronecan_type (and source_node) or id, mask and format");
      }
    }
    const auto type = get_integer(m, "dronecan_type", 0, 0xFFFF);
    std::optional<std::uint8_t> node;
    if (const auto n = get_integer(m, "source_node", 0, 127)) node = static_cast<std::uint8_t>(*n);
    const fault::Match::Kind kind = match.kind;
    match = fault::Match::dronecan(static_cast<std::uint16_t>(*type), node);
    match.kind = kind;
  } else {
    if (m.has("source_node")) {
      m.source().fail(m.at("source_node"), m.path_of("source_node"), "only with dronecan_type");
    }
    m.get_enum("format", match.format,
               {{"any", fault::Match::Format::any},
                {"standard", fault::Match::Format::standard},
                {"extended", fault::Match::Format::extended}});
    const std::uint32_t width =
        match.format == fault::Match::Format::standard ? can::kStdIdMask : can::kExtIdMask;
    const auto id = get_integer(m, "id", 0, width, true);
    const auto mask = get_integer(m, "mask", 0, width, true);
    match.id = static_cast<std::uint32_t>(id.value_or(0));
    // An ID alone is that one ID: every bit of its width compared.
    match.mask = static_cast<std::uint32_t>(mask.value_or(id ? width : 0));
  }
  m.get_enum("kind", match.kind,
             {{"any", fault::Match::Kind::any},
              {"classic", fault::Match::Kind::classic},
              {"fd", fault::Match::Kind::fd}});
  m.finish();
}

fault::Drop read_drop(MapReader m) {
  fault::Drop d;
  m.get("probability", d.probability);
  const bool burst = m.has("burst");
  if (burst) {
    MapReader b = m.map("burst");
    b.get("p_enter", d.p_enter_burst);
    b.get("p_exit", d.p_exit_burst);
    b.get("loss", d.burst_loss);
    b.finish();
    b.require({"p_enter", "p_exit"});
  }
  m.finish();  // an unknown key (a typo) first, then what is missing
  if (!m.has("probability") && !burst) {
    m.source().fail_at_path({"", m.path(), -1, "", "", "", "give probability, burst or both"});
  }
  return d;
}

fault::Delay read_delay(MapReader m) {
  fault::Delay d;
  m.get("delay_s", d.delay_s);
  m.get("jitter_s", d.jitter_s);
  m.get("probability", d.probability);
  get_bool(m, "keep_order", d.keep_order);
  m.finish();
  m.require({"delay_s"});
  return d;
}

fault::Duplicate read_duplicate(MapReader m) {
  fault::Duplicate d;
  m.get("probability", d.probability);
  get_count(m, "copies", d.copies, 0, 1000);
  m.get("gap_s", d.gap_s);
  m.finish();
  m.require({"probability"});
  return d;
}

fault::Reorder read_reorder(MapReader m) {
  fault::Reorder r;
  m.get("probability", r.probability);
  get_count(m, "distance", r.distance, 0, 1000);
  m.get("max_hold_s", r.max_hold_s);
  m.finish();
  m.require({"probability"});
  return r;
}

fault::Corrupt read_corrupt(MapReader m) {
  fault::Corrupt c;
  m.get("probability", c.probability);
  m.get_enum("target", c.target,
             {{"payload", fault::CorruptTarget::payload},
              {"tail_byte", fault::CorruptTarget::tail_byte},
              {"toggle", fault::CorruptTarget::toggle},
              {"transfer_id", fault::CorruptTarget::transfer_id},
              {"crc", fault::CorruptTarget::crc}});
  get_count(m, "bits", c.bits, 0, 1000);
  if (m.has("bytes")) {
    const YAML::Node n = m.at("bytes");
    const std::string path = m.path_of("bytes");
    if (!n.IsSequence() || n.size() != 2) {
      m.source().fail(n, path, "expected [first, last] (byte numbers, 0 is the first), got " +
                                   describe_node(n));
    }
    YAML::Node pair(YAML::NodeType::Map);
    pair["first"] = n[0];
    pair["last"] = n[1];
    MapReader bytes(m.source(), pair, path);
    get_count(bytes, "first", c.first_byte, 0, 63);
    get_count(bytes, "last", c.last_byte, 0, 63);
  }
  m.finish();
  m.require({"probability"});
  return c;
}

fault::Stuck read_stuck(MapReader m) {
  fault::Stuck s;
  m.get_enum("mode", s.mode,
             {{"freeze", fault::Stuck::Mode::freeze}, {"repeat", fault::Stuck::Mode::repeat}});
  m.get("period_s", s.period_s);
  m.finish();
  return s;
}

void read_hex_bytes(MapReader& m, const char* key, can::Frame& f, bool len_given) {
  if (!m.has(key)) return;
  std::string text;
  m.get(key, text);
  std::string digits;
  for (const char ch : text) {
    if (ch == ' ' || ch == '.' || ch == ':') continue;
    if (!std::isxdigit(static_cast<unsigned char>(ch))) {
      m.source().fail(m.at(key), m.path_of(key),
                      "expected hex bytes such as \"DEADBEEF\" or \"DE AD BE EF\", got '" + text +
                          "'");
    }
    digits += ch;
  }
  if (digits.size() % 2 != 0 || digits.size() / 2 > can::kFdMaxLen) {
    m.source().fail(m.at(key), m.path_of(key),
                    "expected whole bytes, at most 64, got " + std::to_string(digits.size()) +
                        " hex digits");
  }
  const std::size_t n = digits.size() / 2;
  if (len_given && n > f.len) {
    m.source().fail(m.at(key), m.path_of(key),
                    std::to_string(n) + " bytes do not fit len = " + std::to_string(f.len));
  }
  for (std::size_t i = 0; i < n; ++i) {
    f.data[i] = static_cast<std::uint8_t>(std::stoul(digits.substr(2 * i, 2), nullptr, 16));
  }
  if (!len_given) f.len = static_cast<std::uint8_t>(n);
}

fault::Babble read_babble(MapReader m) {
  fault::Babble b;
  can::Frame& f = b.frame;
  get_bool(m, "extended", f.extended);
  get_bool(m, "fd", f.fd);
  get_bool(m, "brs", f.brs);
  get_bool(m, "remote", f.rtr);
  const auto id = get_integer(m, "id", 0, f.extended ? can::kExtIdMask : can::kStdIdMask, true);
  f.id = static_cast<std::uint32_t>(id.value_or(0));
  const auto len = get_integer(m, "len", 0, f.fd ? can::kFdMaxLen : can::kClassicMaxLen);
  f.len = static_cast<std::uint8_t>(len.value_or(8));
  if (len && f.fd && can::fd_round_up_len(f.len) != f.len) {
    m.source().fail(m.at("len"), m.path_of("len"),
                    std::to_string(f.len) +
                        " is not a CAN FD length (0..8, 12, 16, 20, 24, 32, 48, 64)");
  }
  read_hex_bytes(m, "data", f, len.has_value());
  if (f.fd && can::fd_round_up_len(f.len) != f.len) {
    m.source().fail_at_path({"", m.path_of("data"), -1, "", "", "",
                             "an FD frame of " + std::to_string(f.len) +
                                 " bytes: give len (12, 16, 20, 24, 32, 48, 64)"});
  }
  m.get_enum("pattern", b.pattern,
             {{"fixed", fault::Babble::Pattern::fixed},
              {"counter", fault::Babble::Pattern::counter},
              {"random", fault::Babble::Pattern::random}});
  m.get("load", b.load);
  m.get("rate_hz", b.rate_hz);
  m.get("bitrate_bps", b.bitrate_bps);
  m.get("data_bitrate_bps", b.data_bitrate_bps);
  m.finish();
  return b;
}

using Json = nlohmann::ordered_json;

const char* directions_name(fault::Directions d) {
  switch (d) {
    case fault::Directions::to_plant:
      return "to_plant";
    case fault::Directions::to_controller:
      return "to_controller";
    case fault::Directions::both:
      break;
  }
  return "both";
}

Json match_json(const fault::Match& m) {
  static const char* formats[] = {"any", "standard", "extended"};
  static const char* kinds[] = {"any", "classic", "fd"};
  // IDs as plain numbers: the plan files read them back (a quoted "0x80" would be a string).
  return Json{{"id", m.id},
              {"mask", m.mask},
              {"format", formats[static_cast<int>(m.format)]},
              {"kind", kinds[static_cast<int>(m.kind)]}};
}

Json babble_json(const fault::Babble& b) {
  static const char* patterns[] = {"fixed", "counter", "random"};
  std::string data;
  char byte[3];
  for (std::size_t i = 0; i < b.frame.len && !b.frame.rtr; ++i) {
    std::snprintf(byte, sizeof byte, "%02X", b.frame.data[i]);
    data += byte;
  }
  Json j{{"id", b.frame.id}, {"extended", b.frame.extended}, {"fd", b.frame.fd},
         {"brs", b.frame.brs},    {"remote", b.frame.rtr},         {"len", b.frame.len},
         {"data", data},          {"pattern", patterns[static_cast<int>(b.pattern)]}};
  if (b.load > 0) j["load"] = b.load;
  if (b.rate_hz > 0) j["rate_hz"] = b.rate_hz;
  j["bitrate_bps"] = b.bitrate_bps;
  if (b.data_bitrate_bps > 0) j["data_bitrate_bps"] = b.data_bitrate_bps;
  return j;
}

// A rule in the schema of the plan files (docs/faults.md): what --check prints reads back.
Json rule_json(const fault::Rule& r) {
  Json j;
  if (!r.name.empty()) j["name"] = r.name;
  j["direction"] = directions_name(r.directions);
  if (!r.babble) j["match"] = match_json(r.match);
  j["start_s"] = r.start_s;
  if (std::isfinite(r.end_s)) j["end_s"] = r.end_s;
  if (r.stuck) {
    j["stuck"] = {{"mode", r.stuck->mode == fault::Stuck::Mode::repeat ? "repeat" : "freeze"}};
    if (r.stuck->mode == fault::Stuck::Mode::repeat) j["stuck"]["period_s"] = r.stuck->period_s;
  }
  if (r.drop) {
    j["drop"] = {{"probability", r.drop->probability}};
    if (r.drop->p_enter_burst > 0) {
      j["drop"]["burst"] = {{"p_enter", r.drop->p_enter_burst},
                            {"p_exit", r.drop->p_exit_burst},
                            {"loss", r.drop->burst_loss}};
    }
  }
  if (r.corrupt) {
    j["corrupt"] = {{"probability", r.corrupt->probability},
                    {"target", fault::to_string(r.corrupt->target)},
                    {"bits", r.corrupt->bits}};
    if (r.corrupt->target == fault::CorruptTarget::payload) {
      j["corrupt"]["bytes"] = {r.corrupt->first_byte, r.corrupt->last_byte};
    }
  }
  if (r.delay) {
    j["delay"] = {{"delay_s", r.delay->delay_s},
                  {"jitter_s", r.delay->jitter_s},
                  {"probability", r.delay->probability},
                  {"keep_order", r.delay->keep_order}};
  }
  if (r.duplicate) {
    j["duplicate"] = {{"probability", r.duplicate->probability},
                      {"copies", r.duplicate->copies},
                      {"gap_s", r.duplicate->gap_s}};
  }
  if (r.reorder) {
    j["reorder"] = {{"probability", r.reorder->probability},
                    {"distance", r.reorder->distance},
                    {"max_hold_s", r.reorder->max_hold_s}};
  }
  if (r.babble) j["babble"] = babble_json(*r.babble);
  return j;
}

}  // namespace

fault::Rule read_fault_rule(YamlSource& source, const YAML::Node& node, const std::string& path) {
  MapReader m(source, node, path);
  fault::Rule r;
  m.get("name", r.name);
  m.get_enum("direction", r.directions,
             {{"to_plant", fault::Directions::to_plant},
              {"to_controller", fault::Directions::to_controller},
              {"both", fault::Directions::both}});
  if (m.has("match")) read_match(m.map("match"), r.match);
  m.get("start_s", r.start_s);
  m.get("end_s", r.end_s);
  if (m.has("stuck")) r.stuck = read_stuck(m.map("stuck"));
  if (m.has("drop")) r.drop = read_drop(m.map("drop"));
  if (m.has("corrupt")) r.corrupt = read_corrupt(m.map("corrupt"));
  if (m.has("delay")) r.delay = read_delay(m.map("delay"));
  if (m.has("duplicate")) r.duplicate = read_duplicate(m.map("duplicate"));
  if (m.has("reorder")) r.reorder = read_reorder(m.map("reorder"));
  if (m.has("babble")) r.babble = read_babble(m.map("babble"));
  m.finish();
  try {
    fault::validate_rule(r, path);
  } catch (const fault::PlanError& e) {
    // The plan's own wording kept ("= 2 is not allowed (allowed: [0, 1])", as docs/faults.md).
    source.fail_at_path({"", e.field(), -1, e.value(), "", "",
                         e.value().empty() ? e.problem()
                                           : e.problem() + " (allowed: " + e.allowed() + ")"});
  }
  return r;
}

fault::FaultPlan read_fault_plan(MapReader m) {
  fault::FaultPlan plan;
  m.get("seed", plan.seed);
  get_count(m, "queue_frames", plan.queue_frames, 16, 1'000'000);
  const std::vector<YAML::Node> rules = m.sequence("rules");
  for (std::size_t i = 0; i < rules.size(); ++i) {
    plan.rules.push_back(
        read_fault_rule(m.source(), rules[i], m.path_of("rules") + "[" + std::to_string(i) + "]"));
  }
  m.finish();
  return plan;
}

fault::FaultPlan parse_fault_plan(const std::string& yaml_text, const std::string& source_name,
                                  const std::string& section,
                                  const std::vector<std::string>& extra_rules) {
  const YAML::Node root = load_yaml(yaml_text, source_name);
  YamlSource src(source_name);
  fault::FaultPlan plan;
  if (section.empty()) {
    plan = read_fault_plan(MapReader(src, root, ""));
  } else {
    if (!root.IsMap() || !root[section].IsDefined() || root[section].IsNull()) {
      throw ScenarioError(source_name, "no '" + section + "' section (a map of the fault plan)");
    }
    plan = read_fault_plan(MapReader(src, root[section], section));
  }
  for (std::size_t i = 0; i < extra_rules.size(); ++i) {
    const std::string name = "--rule " + std::to_string(i + 1);
    YamlSource rule_src(name);
    plan.rules.push_back(read_fault_rule(rule_src, load_yaml(extra_rules[i], name), ""));
  }
  plan.validate();  // the rules were checked one by one; this is the rest
  return plan;
}

nlohmann::ordered_json fault_plan_json(const fault::FaultPlan& plan) {
  Json rules = Json::array();
  for (const auto& r : plan.rules) rules.push_back(rule_json(r));
  return Json{{"seed", plan.seed}, {"queue_frames", plan.queue_frames}, {"rules", rules}};
}

fault::FaultPlan load_fault_plan(const std::string& path, const std::string& section,
                                 const std::vector<std::string>& extra_rules) {
  return parse_fault_plan(read_yaml_file(path, kMaxFileBytes, "fault plan"), path, section,
                          extra_rules);
}

}  // namespace adrc::sim
