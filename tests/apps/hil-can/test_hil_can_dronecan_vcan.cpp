// hil-can's DroneCAN commands on a real (virtual) bus, as real processes: `hil-can dna` against
// allocatees the test drives with its own sockets (and against hand-made raw frames), and
// `hil-can nodes`, `param`, `restart`, `esc-test` against dronecan_test_node processes (an
// ESC-like node: anonymous at start, allocated, parameters, save, restart).
// Label vcan: scripts/test runs it in the sandbox; without a bus it fails, saying how to get one.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "can/dronecan/node_id_allocatee.hpp"
#include "can/dronecan/protocol_types.hpp"
#include "can/dronecan/reassembler.hpp"
#include "can/socketcan.hpp"
#include "child_process.hpp"
#include "run_process.hpp"
#include "vcan_env.hpp"

namespace dc = adrc::can::dronecan;
using adrc::can::Frame;
using adrc::test::ChildProcess;
using adrc::test::wait_for_line;
using Json = nlohmann::json;
using namespace std::chrono_literals;

namespace {

std::uint64_t now_us() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                        std::chrono::steady_clock::now().time_since_epoch())
                                        .count());
}

dc::UniqueId uid_of(std::uint8_t n) {
  dc::UniqueId u{};
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = static_cast<std::uint8_t>(0x10 * n + i);
  return u;
}

std::string uid_hex(const dc::UniqueId& u) {
  char buf[33];
  dc::format_unique_id(u, buf);
  return buf;
}

// An allocatee the test drives: its own socket (so it hears the other allocatees' frames through
// the kernel's loopback), its own reassembler, the project's allocatee rules.
struct Allocatee {
  Allocatee(const std::string& iface, const dc::AllocateeConfig& c)
      : socket(adrc::can::Socket::open(iface)),
        rx(dc::ReassemblerConfig{dc::accept_node_types, 2'000'000, 0}),
        allocatee(c) {}
  adrc::can::Socket socket;
  dc::Reassembler rx;
  dc::NodeIdAllocatee allocatee;
  std::uint64_t allocated_at_us = 0;
};

// Runs the allocatees until all have an ID or the timeout; true if all have one.
bool drive(std::vector<std::unique_ptr<Allocatee>>& all, std::chrono::milliseconds timeout) {
  const std::uint64_t end = now_us() + static_cast<std::uint64_t>(timeout.count()) * 1000;
  for (auto& a : all) a->allocatee.start(now_us());
  while (now_us() < end) {
    bool done = true;
    for (auto& a : all) {
      Frame f;
      while (a->socket.receive(f, 0).status == adrc::can::RecvStatus::frame) {
        dc::RxTransfer t;
        if (a->rx.accept(f, now_us(), t) != dc::RxStatus::complete ||
            t.data_type_id != dc::Allocation::kDataTypeId || t.kind != dc::TransferKind::message) {
          continue;
        }
        dc::Allocation msg;
        if (dc::decode(t.payload, msg) != dc::DecodeStatus::ok) continue;
        const bool before = a->allocatee.allocated();
        a->allocatee.on_allocation(msg, t.anonymous, now_us());
        if (!before && a->allocatee.allocated()) a->allocated_at_us = now_us();
      }
      if (auto req = a->allocatee.poll(now_us())) a->socket.send(*req);
      done = done && a->allocatee.allocated();
    }
    if (done) return true;
    std::this_thread::sleep_for(1ms);
  }
  return false;
}

std::string temp_dir() {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("hil_can_dc_" + std::to_string(::getpid()) + "_" +
                    ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::create_directories(dir);
  return dir.string();
}

class HilCanDronecanVcan : public adrc::test::VcanTest {
 protected:
  void SetUp() override {
    VcanTest::SetUp();
    dir_ = temp_dir();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // hil-can dna with JSON events, started and listening (its banner is on stderr, so wait until
  // its first NodeStatus is on the bus instead).
  std::unique_ptr<ChildProcess> start_dna(const std::string& table,
                                          const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv = {HIL_CAN_EXE, "dna", iface_, "--json"};
    if (!table.empty()) {
      argv.push_back("--table");
      argv.push_back(table);
    }
    argv.insert(argv.end(), extra.begin(), extra.end());
    auto p = std::make_unique<ChildProcess>(argv);
    EXPECT_TRUE(wait_node_status(126, 5s)) << "hil-can dna did not start on " << iface_;
    return p;
  }

  // True once a NodeStatus from `node` is seen.
  bool wait_node_status(std::uint8_t node, std::chrono::milliseconds timeout) {
    auto s = adrc::can::Socket::open(iface_);
    dc::Reassembler rx(dc::ReassemblerConfig{dc::accept_node_types, 2'000'000, 0});
    const std::uint64_t end = now_us() + static_cast<std::uint64_t>(timeout.count()) * 1000;
    while (now_us() < end) {
      Frame f;
      if (s.receive(f, 50'000'000).status != adrc::can::RecvStatus::frame) continue;
      dc::RxTransfer t;
      if (rx.accept(f, now_us(), t) == dc::RxStatus::complete && !t.anonymous &&
          t.kind == dc::TransferKind::message && t.data_type_id == dc::NodeStatus::kDataTypeId &&
          t.source_node == node) {
        return true;
      }
    }
    return false;
  }

  std::string hil_can(const std::string& args) { return std::string(HIL_CAN_EXE) + " " + args; }
  // stdout only (run_process adds stderr otherwise).
  std::string hil_can_stdout(const std::string& args) {
    return "(" + hil_can(args) + " 2>/dev/null)";
  }

  std::unique_ptr<ChildProcess> start_node(std::uint8_t uid, const std::string& extra = "") {
    std::vector<std::string> argv = {DRONECAN_TEST_NODE, iface_, "--uid", uid_hex(uid_of(uid)),
                                     "--state", dir_ + "/node" + std::to_string(uid) + ".state",
                                     "--seed", std::to_string(uid)};
    std::istringstream more(extra);
    for (std::string w; more >> w;) argv.push_back(w);
    return std::make_unique<ChildProcess>(argv);
  }

  std::string dir_;
};

std::optional<int> allocated_id(ChildProcess& node, std::chrono::milliseconds timeout) {
  const auto line = wait_for_line(node, "allocated ", timeout);
  if (!line) return std::nullopt;
  return std::stoi(line->substr(line->find(' ') + 1));
}

}  // namespace

TEST_F(HilCanDronecanVcan, DnaServesFourAllocateesAtOnceWithDistinctIdsAndKeepsTheTable) {
  // Given the allocation server with a table file, and four allocatees starting together: two
  // prefer node 20, two have no preference
  const std::string table = dir_ + "/dna.table";
  auto dna = start_dna(table);
  std::vector<std::unique_ptr<Allocatee>> all;
  for (std::uint8_t i = 1; i <= 4; ++i) {
    all.push_back(std::make_unique<Allocatee>(
        iface_, dc::AllocateeConfig{uid_of(i), static_cast<std::uint8_t>(i <= 2 ? 20 : 0), 30, i}));
  }
  // When they ask for IDs
  const std::uint64_t t0 = now_us();
  ASSERT_TRUE(drive(all, 30s)) << "not every allocatee got an ID within 30 s";
  std::uint64_t last = 0;
  for (auto& a : all) last = std::max(last, a->allocated_at_us);
  const double seconds = static_cast<double>(last - t0) / 1e6;
  std::printf("4 allocatees at once on %s: all allocated after %.2f s\n", iface_.c_str(), seconds);
  // Then the IDs are distinct, 20 went to one who asked for it, 21 to the other, the rest from 125
  std::set<int> ids;
  for (auto& a : all) ids.insert(a->allocatee.node_id());
  EXPECT_EQ(ids, (std::set<int>{20, 21, 124, 125}));
  EXPECT_LT(seconds, 20.0);
  // And the server printed one allocation event per allocatee, with its unique ID
  std::vector<std::string> lines;
  for (int n = 0; n < 4; ++n) {
    ASSERT_TRUE(wait_for_line(*dna, "\"allocated\"", 5s, &lines)) << n << " events seen";
  }
  std::set<std::string> uids;
  for (const auto& l : lines) {
    const Json j = Json::parse(l);
    if (j["event"] == "allocated") {
      uids.insert(j["unique_id"].get<std::string>());
      EXPECT_TRUE(j["new_entry"].get<bool>());
    }
  }
  for (std::uint8_t i = 1; i <= 4; ++i) EXPECT_TRUE(uids.count(uid_hex(uid_of(i)))) << int(i);
  // And it stops cleanly on SIGINT, with the four entries in its table file
  dna->signal(SIGINT);
  EXPECT_EQ(dna->wait(5s), 0);
  std::ifstream in(table);
  std::stringstream text;
  text << in.rdbuf();
  for (std::uint8_t i = 1; i <= 4; ++i) EXPECT_NE(text.str().find(uid_hex(uid_of(i))), std::string::npos);
  EXPECT_NE(text.str().find("end 4"), std::string::npos) << text.str();
}

TEST_F(HilCanDronecanVcan, AStaticNodeOnTheWantedIdAndATakenPreferenceSearchUpward) {
  // Given a static node 42 on the bus (NodeStatus only, no GetNodeInfo answer)
  auto dna = start_dna(dir_ + "/dna.table");
  auto static_node = adrc::can::Socket::open(iface_);
  dc::TransferIdTable tids;
  const auto send_status = [&] {
    dc::TxFrames tx;
    dc::NodeStatus ns;
    ns.uptime_sec = 100;
    ASSERT_EQ(dc::encode_message(ns, 24, 42, tids, tx), dc::TxStatus::ok);
    static_node.send(tx.frames[0]);
  };
  send_status();
  std::this_thread::sleep_for(200ms);
  // When A wants 42, and then B also wants 42
  std::vector<std::unique_ptr<Allocatee>> a;
  a.push_back(std::make_unique<Allocatee>(iface_, dc::AllocateeConfig{uid_of(7), 42, 30, 7}));
  ASSERT_TRUE(drive(a, 15s));
  std::vector<std::unique_ptr<Allocatee>> b;
  b.push_back(std::make_unique<Allocatee>(iface_, dc::AllocateeConfig{uid_of(8), 42, 30, 8}));
  send_status();
  ASSERT_TRUE(drive(b, 15s));
  // Then A gets 43 (42 is the static node's), B gets 44
  EXPECT_EQ(a[0]->allocatee.node_id(), 43);
  EXPECT_EQ(b[0]->allocatee.node_id(), 44);
  // And the static node, which never answers GetNodeInfo, is recorded as occupied
  std::vector<std::string> lines;
  const auto mock = wait_for_line(*dna, "\"mock_entry\"", 5s, &lines);
  ASSERT_TRUE(mock);
  EXPECT_EQ(Json::parse(*mock)["node_id"], 42);
  dna->signal(SIGTERM);
  EXPECT_EQ(dna->wait(5s), 0);
}

namespace {

Frame anonymous_request(const std::string& hex_payload, std::uint8_t tid) {
  Frame f;
  const auto payload = [&] {
    std::vector<std::uint8_t> b;
    for (std::size_t i = 0; i + 1 < hex_payload.size(); i += 3) {
      b.push_back(static_cast<std::uint8_t>(std::stoul(hex_payload.substr(i, 2), nullptr, 16)));
    }
    return b;
  }();
  // Priority 30, discriminator 0x1234, type 1, source 0 -- composed by hand.
  f.id = (30u << 24) | (0x1234u << 10) | (1u << 8);
  f.extended = true;
  std::copy(payload.begin(), payload.end(), f.data.begin());
  f.data[payload.size()] = static_cast<std::uint8_t>(0xC0 | tid);
  f.len = static_cast<std::uint8_t>(payload.size() + 1);
  return f;
}

// The allocator's answers (Allocation messages from `server`) within the timeout.
std::vector<dc::Allocation> answers(adrc::can::Socket& s, std::uint8_t server,
                                    std::chrono::milliseconds timeout) {
  dc::Reassembler rx(dc::ReassemblerConfig{dc::accept_node_types, 2'000'000, 0});
  std::vector<dc::Allocation> out;
  const std::uint64_t end = now_us() + static_cast<std::uint64_t>(timeout.count()) * 1000;
  while (now_us() < end) {
    Frame f;
    if (s.receive(f, 20'000'000).status != adrc::can::RecvStatus::frame) continue;
    dc::RxTransfer t;
    if (rx.accept(f, now_us(), t) == dc::RxStatus::complete && !t.anonymous &&
        t.data_type_id == dc::Allocation::kDataTypeId && t.source_node == server) {
      dc::Allocation a;
      if (dc::decode(t.payload, a) == dc::DecodeStatus::ok) out.push_back(a);
    }
  }
  return out;
}

}  // namespace

TEST_F(HilCanDronecanVcan, ARequestInterruptedHalfWayIsForgottenAfter500Ms) {
  auto dna = start_dna("");
  auto s = adrc::can::Socket::open(iface_);
  // Unique ID 00 11 22 ... FF, no preference: stage 1 (first part bit set), stage 2.
  s.send(anonymous_request("01 00 11 22 33 44 55", 0));
  auto got = answers(s, 126, 300ms);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].unique_id.len, 6);
  EXPECT_EQ(got[0].node_id, 0);
  s.send(anonymous_request("00 66 77 88 99 AA BB", 1));
  got = answers(s, 126, 300ms);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].unique_id.len, 12);
  // The third stage 700 ms later: the exchange was reset after 500 ms, no answer.
  std::this_thread::sleep_for(400ms);
  s.send(anonymous_request("00 CC DD EE FF", 2));
  EXPECT_TRUE(answers(s, 126, 500ms).empty());
  // A complete exchange works, and gives 125 (no preference: the highest free ID).
  s.send(anonymous_request("01 00 11 22 33 44 55", 3));
  ASSERT_EQ(answers(s, 126, 300ms).size(), 1u);
  s.send(anonymous_request("00 66 77 88 99 AA BB", 4));
  ASSERT_EQ(answers(s, 126, 300ms).size(), 1u);
  s.send(anonymous_request("00 CC DD EE FF", 5));
  got = answers(s, 126, 300ms);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].node_id, 125);
  EXPECT_EQ(got[0].unique_id.len, 16);
  dna->signal(SIGINT);
  EXPECT_EQ(dna->wait(5s), 0);
}

TEST_F(HilCanDronecanVcan, TheServerRestartedWithItsTableGivesTheSameIdAndACorruptTableStopsIt) {
  const std::string table = dir_ + "/dna.table";
  int first = 0;
  {
    auto dna = start_dna(table);
    std::vector<std::unique_ptr<Allocatee>> a;
    a.push_back(std::make_unique<Allocatee>(iface_, dc::AllocateeConfig{uid_of(3), 0, 30, 3}));
    ASSERT_TRUE(drive(a, 15s));
    first = a[0]->allocatee.node_id();
    dna->signal(SIGINT);
    ASSERT_EQ(dna->wait(5s), 0);
  }
  // Power cycle of the allocator: the node now prefers 10, but its unique ID is in the table.
  {
    auto dna = start_dna(table);
    std::vector<std::unique_ptr<Allocatee>> a;
    a.push_back(std::make_unique<Allocatee>(iface_, dc::AllocateeConfig{uid_of(3), 10, 30, 33}));
    ASSERT_TRUE(drive(a, 15s));
    EXPECT_EQ(a[0]->allocatee.node_id(), first);
    const auto ev = wait_for_line(*dna, "\"allocated\"", 5s);
    ASSERT_TRUE(ev);
    EXPECT_FALSE(Json::parse(*ev)["new_entry"].get<bool>());
    dna->signal(SIGINT);
    ASSERT_EQ(dna->wait(5s), 0);
  }
  // A truncated table is refused, naming the file and the problem, and left untouched.
  std::string text;
  {
    std::ifstream in(table);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  std::ofstream(table) << text.substr(0, text.find("end"));
  const auto r = adrc::test::run_process(hil_can("dna " + iface_ + " --table " + table));
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("corrupt"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(table), std::string::npos) << r.out;
}

TEST_F(HilCanDronecanVcan, NodesParamSaveAndRestartAgainstTwoAllocatedTestNodes) {
  // Given the allocation server and two ESC-like nodes that start anonymous
  auto dna = start_dna(dir_ + "/dna.table");
  auto a = start_node(1, "--preferred 30");
  auto b = start_node(2);
  const auto id_a = allocated_id(*a, 15s);
  const auto id_b = allocated_id(*b, 15s);
  ASSERT_TRUE(id_a && id_b) << "the test nodes were not allocated";
  EXPECT_EQ(*id_a, 30);
  EXPECT_EQ(*id_b, 125);
  ASSERT_TRUE(wait_node_status(static_cast<std::uint8_t>(*id_b), 3s));

  // When the node list is asked for
  auto r = adrc::test::run_process(hil_can_stdout("nodes " + iface_ + " --json"));
  ASSERT_EQ(r.status, 0) << r.out;
  const Json nodes = Json::parse(r.out);
  // Then it has both, with what their GetNodeInfo says (the server, node 126, too)
  std::map<int, Json> by_id;
  for (const auto& n : nodes) by_id[n["node_id"].get<int>()] = n;
  ASSERT_TRUE(by_id.count(*id_a) && by_id.count(*id_b) && by_id.count(126)) << r.out;
  EXPECT_EQ(by_id[*id_a]["name"], "org.adrc-hil.test-esc");
  EXPECT_EQ(by_id[*id_a]["unique_id"], uid_hex(uid_of(1)));
  EXPECT_EQ(by_id[*id_b]["unique_id"], uid_hex(uid_of(2)));
  EXPECT_EQ(by_id[*id_a]["software_version"]["major"], 1);
  EXPECT_EQ(by_id[*id_a]["software_version"]["vcs_commit"], 0x00c0ffee);
  EXPECT_EQ(by_id[*id_a]["hardware_version"]["minor"], 3);
  EXPECT_EQ(by_id[*id_a]["vendor_specific_status_code"], 1234);
  EXPECT_EQ(by_id[*id_a]["mode"], "OPERATIONAL");
  EXPECT_EQ(by_id[*id_a]["health"], "OK");
  EXPECT_EQ(by_id[126]["name"], "org.adrc-hil.hil-can.dna");
  // And as a table
  r = adrc::test::run_process(hil_can("nodes " + iface_));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("NID"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("org.adrc-hil.test-esc"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(uid_hex(uid_of(2))), std::string::npos) << r.out;

  const std::string node = std::to_string(*id_a);
  // The parameters listed by index
  r = adrc::test::run_process(hil_can_stdout("param " + iface_ + " " + node + " --json"));
  ASSERT_EQ(r.status, 0) << r.out;
  const Json params = Json::parse(r.out);
  ASSERT_EQ(params.size(), 5u) << r.out;
  EXPECT_EQ(params[0]["name"], "ESC_INDEX");
  EXPECT_EQ(params[0]["type"], "integer");
  EXPECT_EQ(params[0]["max"], 19);
  EXPECT_EQ(params[2]["type"], "real");
  EXPECT_EQ(params[3]["type"], "boolean");
  EXPECT_EQ(params[4]["value"], "test-esc");
  // Read, write (typed as the parameter is), refuse what does not fit
  r = adrc::test::run_process(hil_can("param " + iface_ + " " + node + " ESC_INDEX"));
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("ESC_INDEX = 0 (integer, default 0, range 0..19)"), std::string::npos) << r.out;
  r = adrc::test::run_process(hil_can("param " + iface_ + " " + node + " ESC_INDEX 2"));
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("ESC_INDEX = 2"), std::string::npos) << r.out;
  r = adrc::test::run_process(hil_can("param " + iface_ + " " + node + " ESC_INDEX two"));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("not an integer"), std::string::npos) << r.out;
  r = adrc::test::run_process(hil_can("param " + iface_ + " " + node + " ESC_INDEX 25"));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("range 0..19"), std::string::npos) << r.out;
  r = adrc::test::run_process(hil_can("param " + iface_ + " " + node + " MOTOR_KV 1800.5"));
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("MOTOR_KV = 1800.5"), std::string::npos) << r.out;
  r = adrc::test::run_process(hil_can("param " + iface_ + " " + node + " REVERSE on"));
  EXPECT_NE(r.out.find("REVERSE = true"), std::string::npos) << r.out;
  r = adrc::test::run_process(hil_can("param " + iface_ + " " + node + " LABEL front-left"));
  EXPECT_NE(r.out.find("LABEL = front-left"), std::string::npos) << r.out;
  r = adrc::test::run_process(hil_can("param " + iface_ + " " + node + " NO_SUCH"));
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("has no parameter 'NO_SUCH'"), std::string::npos) << r.out;
  r = adrc::test::run_process(hil_can("param " + iface_ + " 99 ESC_INDEX --timeout-ms 100"));
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("no answer from node 99"), std::string::npos) << r.out;

  // Save, restart, and read it back after the restart
  r = adrc::test::run_process(hil_can("param " + iface_ + " " + node + " --save"));
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(wait_for_line(*a, "saved", 3s));
  r = adrc::test::run_process(hil_can("restart " + iface_ + " " + node + " --wait 15"));
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("accepted the restart"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("is back after"), std::string::npos) << r.out;
  const auto again = allocated_id(*a, 15s);  // it came back anonymous and was allocated again
  ASSERT_TRUE(again);
  EXPECT_EQ(*again, *id_a);
  r = adrc::test::run_process(hil_can_stdout("param " + iface_ + " " + node + " ESC_INDEX --json"));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(Json::parse(r.out.substr(0, r.out.find('\n')))["value"], 2) << r.out;
  // Erase: the defaults again
  r = adrc::test::run_process(hil_can("param " + iface_ + " " + node + " --erase"));
  EXPECT_EQ(r.status, 0) << r.out;
  r = adrc::test::run_process(hil_can("param " + iface_ + " " + node + " ESC_INDEX"));
  EXPECT_NE(r.out.find("ESC_INDEX = 0"), std::string::npos) << r.out;
  r = adrc::test::run_process(hil_can("param " + iface_ + " " + node + " --save --erase"));
  EXPECT_EQ(r.status, 2) << r.out;
}

TEST_F(HilCanDronecanVcan, EscTestSpinsTheIndexedEscThenStopsAndDisarms) {
  // Given an ESC-like node with a static ID and ESC_INDEX 0
  auto esc = start_node(5, "--node-id 33");
  ASSERT_TRUE(wait_for_line(*esc, "ready 33", 5s));
  ASSERT_TRUE(wait_node_status(33, 3s));
  // When the motor test runs index 0 at 20 % for 2 s
  auto r = adrc::test::run_process(hil_can("esc-test " + iface_ + " 0 0.2 2"));
  // Then it ran, warned about propellers, and saw the ESC spin (rpm 10000 * 0.2)
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("REMOVE THE PROPELLERS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ESC 0 (node 33): rpm 2000"), std::string::npos) << r.out;
  // And afterwards the ESC is stopped
  auto s = adrc::can::Socket::open(iface_);
  dc::Reassembler rx(dc::ReassemblerConfig{dc::accept_node_types, 2'000'000, 0});
  std::optional<dc::EscStatus> status;
  const std::uint64_t end = now_us() + 2'000'000;
  while (now_us() < end && !status) {
    Frame f;
    if (s.receive(f, 50'000'000).status != adrc::can::RecvStatus::frame) continue;
    dc::RxTransfer t;
    dc::EscStatus st;
    if (rx.accept(f, now_us(), t) == dc::RxStatus::complete &&
        t.data_type_id == dc::EscStatus::kDataTypeId && dc::decode(t.payload, st) == dc::DecodeStatus::ok) {
      status = st;
    }
  }
  ASSERT_TRUE(status);
  EXPECT_EQ(status->rpm, 0);
  // Refusals: above the throttle cap, not a CAN interface
  r = adrc::test::run_process(hil_can("esc-test " + iface_ + " 0 0.5 1"));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--max-throttle"), std::string::npos) << r.out;
  r = adrc::test::run_process(hil_can("esc-test lo 0 0.1 1"));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("not a CAN interface"), std::string::npos) << r.out;
}

TEST_F(HilCanDronecanVcan, IndependentPythonAllocateesAreServedOnTheWire) {
  // Given the server, and three allocatees written from the specification with python-can
  // (their own CRC, reassembly and timing; random discriminators)
  auto dna = start_dna(dir_ + "/dna.table");
  std::vector<std::unique_ptr<ChildProcess>> py;
  for (std::uint8_t i = 1; i <= 3; ++i) {
    py.push_back(std::make_unique<ChildProcess>(std::vector<std::string>{
        ADRC_PYTHON3, PYTHON_ALLOCATEE, iface_, uid_hex(uid_of(static_cast<std::uint8_t>(40 + i))),
        i == 1 ? "77" : "0", "30"}));
  }
  // Then each is allocated, 77 to the one that asked for it, the others from 125 down
  std::set<int> ids;
  for (auto& p : py) {
    const auto line = wait_for_line(*p, "allocated ", 35s);
    ASSERT_TRUE(line) << "a python allocatee was not allocated";
    ids.insert(std::stoi(line->substr(10)));
    EXPECT_EQ(p->wait(5s), 0);
  }
  EXPECT_EQ(ids, (std::set<int>{77, 124, 125}));
}

TEST_F(HilCanDronecanVcan, ASecondNodeWithTheSameIdIsAClearError) {
  // Given one allocation server as node 126
  auto first = start_dna("");
  // When a second one starts with the same node ID
  const auto r = adrc::test::run_process(hil_can("dna " + iface_ + " --duration 5"));
  // Then it stops with an error naming the conflict (it listens before it announces itself, and
  // hears the first one's NodeStatus), and the first one goes on
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("another node on " + iface_ + " uses node ID 126"), std::string::npos)
      << r.out;
  EXPECT_FALSE(first->wait(0ms)) << "the server already running stopped";
  // And with another node ID it runs
  const auto ok = adrc::test::run_process(hil_can("dna " + iface_ + " --node-id 100 --duration 1.5"));
  EXPECT_EQ(ok.status, 0) << ok.out;
}
