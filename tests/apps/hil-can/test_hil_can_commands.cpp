// The pure parts of hil-can's DroneCAN commands: the node list and its table, parameter values
// as text and parsed from text, allocation events, motor-test throttle.
#include <gtest/gtest.h>

#include <string>

#include "apps/hil-can/dna_command.hpp"
#include "apps/hil-can/nodes_command.hpp"
#include "apps/hil-can/param_command.hpp"
#include "apps/hil-can/restart_command.hpp"

namespace dc = adrc::can::dronecan;
namespace hc = adrc::hil_can;
using Value = dc::param::Value;

namespace {

dc::GetNodeInfo::Response info(const std::string& name, std::uint8_t uid0) {
  dc::GetNodeInfo::Response r;
  r.name.assign(name);
  r.software_version = {1, 2, dc::SoftwareVersion::kFlagVcsCommit, 0xdeadbeef, 0};
  r.hardware_version.major = 3;
  r.hardware_version.unique_id[0] = uid0;
  return r;
}

}  // namespace

TEST(HilCanNodeList, ATableLineOfNodeStatusAndGetNodeInfoPerNodeOfflineAfter3s) {
  hc::NodeList list;
  dc::NodeStatus ns;
  ns.uptime_sec = 3725;  // 1:02:05
  ns.vendor_specific_status_code = 77;
  ns.health = dc::NodeStatus::kHealthWarning;
  list.on_node_status(42, ns, 1'000'000);
  ns.uptime_sec = 1;
  ns.health = dc::NodeStatus::kHealthOk;
  ns.mode = dc::NodeStatus::kModeMaintenance;
  list.on_node_status(7, ns, 1'000'000);
  EXPECT_EQ(list.next_to_ask(), 7);
  EXPECT_EQ(list.next_to_ask(), 42);
  EXPECT_EQ(list.next_to_ask(), std::nullopt);
  list.ask_later(42);  // no call slot was free
  EXPECT_EQ(list.next_to_ask(), 42);
  EXPECT_FALSE(list.settled());
  list.on_info(42, info("org.example.esc", 0xAB));
  list.on_info_failed(7);
  EXPECT_TRUE(list.settled());
  const std::string table = hc::format_node_table(list, 2'000'000);
  EXPECT_NE(table.find("NID"), std::string::npos) << table;
  EXPECT_NE(table.find(" 7  (no GetNodeInfo answer)  MAINTENANCE"), std::string::npos) << table;
  EXPECT_NE(table.find("42  org.example.esc"), std::string::npos) << table;
  EXPECT_NE(table.find("WARNING  1:02:05  77"), std::string::npos) << table;
  EXPECT_NE(table.find("1.2.deadbeef  3.0  ab000000000000000000000000000000"), std::string::npos)
      << table;
  // Three seconds without NodeStatus: offline.
  EXPECT_NE(hc::format_node_table(list, 4'000'001).find("OFFLINE"), std::string::npos);
  const hc::Json j = hc::node_list_json(list, 4'000'001);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[1]["node_id"], 42);
  EXPECT_EQ(j[1]["online"], false);
  EXPECT_EQ(j[1]["software_version"]["vcs_commit"], 0xdeadbeefu);
  EXPECT_EQ(j[0]["name"], nullptr);
  // A node whose uptime went down restarted: asked again.
  ns.uptime_sec = 0;
  list.on_node_status(42, ns, 5'000'000);
  EXPECT_EQ(list.next_to_ask(), 42);
}

TEST(HilCanNodeList, UptimeAndSoftwareVersionText) {
  EXPECT_EQ(hc::uptime_text(0), "0:00:00");
  EXPECT_EQ(hc::uptime_text(59), "0:00:59");
  EXPECT_EQ(hc::uptime_text(3 * 86400 + 4 * 3600 + 5 * 60 + 6), "3d 04:05:06");
  dc::SoftwareVersion v{4, 10, 0, 0x1234, 0xFF};
  EXPECT_EQ(hc::software_version_text(v), "4.10");
  v.optional_field_flags = 3;
  EXPECT_EQ(hc::software_version_text(v), "4.10.00001234 crc 00000000000000ff");
}

TEST(HilCanParam, ValuesAreParsedAsTheParametersTypeOrRefusedWithTheReason) {
  EXPECT_EQ(hc::parse_value_like(Value::integer(0), "-42", "N").integer_value, -42);
  EXPECT_EQ(hc::parse_value_like(Value::integer(0), "0x1F", "N").integer_value, 31);
  EXPECT_FLOAT_EQ(hc::parse_value_like(Value::real(0), "1.5e3", "R").real_value, 1500.0f);
  EXPECT_EQ(hc::parse_value_like(Value::boolean(false), "ON", "B").boolean_value, 1);
  EXPECT_EQ(hc::parse_value_like(Value::boolean(true), "no", "B").boolean_value, 0);
  EXPECT_EQ(hc::parse_value_like(*Value::string("x"), "two words", "S").string_value.str(),
            "two words");
  const auto refused = [](const Value& like, const std::string& text) {
    try {
      hc::parse_value_like(like, text, "P");
    } catch (const hc::UsageError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused(Value::integer(0), "1.5").find("not an integer"), std::string::npos);
  EXPECT_NE(refused(Value::integer(0), "").find("not an integer"), std::string::npos);
  EXPECT_NE(refused(Value::integer(0), "99999999999999999999").find("out of int64"), std::string::npos);
  EXPECT_NE(refused(Value::real(0), "fast").find("not a number"), std::string::npos);
  EXPECT_NE(refused(Value::real(0), "inf").find("not finite"), std::string::npos);
  EXPECT_NE(refused(Value::boolean(false), "maybe").find("not a boolean"), std::string::npos);
  EXPECT_NE(refused(*Value::string(""), std::string(129, 'x')).find("longer than 128"),
            std::string::npos);
  EXPECT_NE(refused(Value{}, "1").find("no value type"), std::string::npos);
  EXPECT_NE(refused(Value::integer(0), "x").find("cannot set P (integer) to 'x'"), std::string::npos);
}

TEST(HilCanParam, ALineShowsValueTypeDefaultAndRange) {
  dc::GetSet::Response r;
  r.name.assign("MOTOR_KV");
  r.value = Value::real(0.25f);
  r.default_value = Value::real(2300.0f);
  r.min_value.tag = dc::param::NumericValue::Tag::real;
  r.min_value.real_value = 100.0f;
  r.max_value.tag = dc::param::NumericValue::Tag::real;
  r.max_value.real_value = 10000.0f;
  EXPECT_EQ(hc::param_line(r), "MOTOR_KV = 0.25 (real, default 2300, range 100..10000)");
  r.value = Value::boolean(true);
  r.default_value = {};
  r.min_value = {};
  r.max_value = {};
  EXPECT_EQ(hc::param_line(r), "MOTOR_KV = true (boolean)");
  const hc::Json j = hc::param_json(r, 3);
  EXPECT_EQ(j["index"], 3);
  EXPECT_EQ(j["value"], true);
  EXPECT_EQ(j["default"], nullptr);
}

TEST(HilCanDna, EventsAsTextAndJson) {
  adrc::can::DnaEvent ev;
  ev.kind = adrc::can::DnaEvent::Kind::allocated;
  ev.node_id = 125;
  ev.new_entry = true;
  ev.unique_id[0] = 0x44;
  EXPECT_EQ(hc::format_dna_event(ev, 2.5, false),
            "[   2.500 s] allocated node 125 to unique ID 44000000000000000000000000000000 (asked "
            "for any; new entry)");
  const auto j = hc::Json::parse(hc::format_dna_event(ev, 2.5, true));
  EXPECT_EQ(j["event"], "allocated");
  EXPECT_EQ(j["node_id"], 125);
  EXPECT_EQ(j["preferred_node_id"], 0);
  ev.kind = adrc::can::DnaEvent::Kind::other_allocator;
  ev.source = 10;
  EXPECT_NE(hc::format_dna_event(ev, 0, false).find("warning: node 10 answers allocation"),
            std::string::npos);
}

TEST(HilCanEscTest, ThrottleIsAFractionOf8191Clamped) {
  EXPECT_EQ(hc::raw_command_value(0.0), 0);
  EXPECT_EQ(hc::raw_command_value(0.2), 1638);
  EXPECT_EQ(hc::raw_command_value(1.0), 8191);
  EXPECT_EQ(hc::raw_command_value(2.0), 8191);
  EXPECT_EQ(hc::raw_command_value(-1.0), -8191);
}
