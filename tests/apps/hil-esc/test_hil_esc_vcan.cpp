// hil-esc on a real (virtual) bus, as real processes: ESC nodes allocated by `hil-can dna`,
// commanded by the test (ArmingStatus + RawCommand from its own socket, as the controller sends
// them) and reporting uavcan.equipment.esc.Status; `hil-can nodes`, `param`, `--save` and
// `restart` against them; the 250 ms command timeout and disarm.
// Label vcan: scripts/test runs it in the sandbox; without a bus it fails, saying how to get one.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "can/bench_frames.hpp"
#include "can/dronecan/messages.hpp"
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

// scenarios/paper-esc.yaml's motor (the bench vehicle): w_max 2500 rad/s, tau 20 ms.
constexpr double kWMax_rad_s = 2500.0;
constexpr double kRpmPerRadS = 60.0 / (2.0 * 3.14159265358979323846);
const char* const kUidBase = "68696c2d657363000000000000000000";  // hil-esc's default

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double steady_rpm(int raw) {
  return raw / 8191.0 * kWMax_rad_s * kRpmPerRadS;
}

std::string uid_hex(unsigned k) {
  auto id = dc::parse_unique_id(kUidBase);
  (*id)[15] = static_cast<std::uint8_t>((*id)[15] + k);
  char buf[33];
  dc::format_unique_id(*id, buf);
  return buf;
}

// "esc K: allocated node N" -> N.
std::optional<int> allocated_id(ChildProcess& p, std::chrono::milliseconds timeout) {
  const auto line = wait_for_line(p, "allocated node ", timeout);
  if (!line) return std::nullopt;
  return std::stoi(line->substr(line->rfind(' ') + 1));
}

// The test's own node on the bus: the controller's ID, sends ArmingStatus and RawCommand, hears
// esc.Status.
class Commander {
 public:
  explicit Commander(const std::string& iface)
      : socket_(adrc::can::Socket::open(iface)),
        rx_(dc::ReassemblerConfig{dc::accept_node_types, 2'000'000, kNode}) {}

  void arm(bool on) {
    dc::ArmingStatus a;
    a.status = on ? dc::ArmingStatus::kFullyArmed : 0;
    send(a, adrc::can::bench::kArmingStatusPriority);
  }
  void command(const std::vector<int>& raw) {
    dc::RawCommand c;
    c.count = static_cast<std::uint8_t>(raw.size());
    for (std::size_t i = 0; i < raw.size(); ++i) c.cmd[i] = raw[i];
    send(c, adrc::can::bench::kRawCommandPriority);
  }
  // Handles what is queued for up to wait_us; every esc.Status goes to `last` by esc_index.
  void listen(std::uint64_t wait_us) {
    Frame f;
    auto r = socket_.receive(f, static_cast<std::int64_t>(wait_us) * 1000);
    while (r.status == adrc::can::RecvStatus::frame) {
      dc::RxTransfer t;
      dc::EscStatus st;
      if (rx_.accept(f, 0, t) == dc::RxStatus::complete && !t.anonymous &&
          t.data_type_id == dc::EscStatus::kDataTypeId &&
          dc::decode(t.payload, st) == dc::DecodeStatus::ok) {
        last[st.esc_index] = st;
        node_of[st.esc_index] = t.source_node;
        ++statuses;
      }
      r = socket_.receive(f, 0);
    }
  }
  // Sends `raw` at 100 Hz (and ArmingStatus at 10 Hz when `armed` is set) for `seconds`, or until
  // done() holds (true then).
  template <class Done>
  bool drive(const std::vector<int>& raw, std::optional<bool> armed, double seconds, Done done) {
    const auto t0 = std::chrono::steady_clock::now();
    int k = 0;
    while (seconds_since(t0) < seconds) {
      if (armed && k % 10 == 0) arm(*armed);
      if (!raw.empty()) command(raw);
      ++k;
      const auto next = t0 + k * 10ms;
      while (std::chrono::steady_clock::now() < next) {
        listen(static_cast<std::uint64_t>(
            std::max<long>(1, std::chrono::duration_cast<std::chrono::microseconds>(
                                  next - std::chrono::steady_clock::now())
                                  .count())));
        if (done()) return true;
      }
    }
    return done();
  }

  std::map<int, dc::EscStatus> last;
  std::map<int, int> node_of;
  std::uint64_t statuses = 0;

 private:
  static constexpr std::uint8_t kNode = adrc::can::bench::kControllerNodeId;
  template <class M>
  void send(const M& m, std::uint8_t priority) {
    dc::TxFrames tx;
    ASSERT_EQ(dc::encode_message(m, priority, kNode, tids_, tx), dc::TxStatus::ok);
    for (const Frame& f : tx.view()) socket_.send(f);
  }
  adrc::can::Socket socket_;
  dc::Reassembler rx_;
  dc::TransferIdTable tids_;
};

class HilEscVcan : public adrc::test::VcanTest {
 protected:
  void SetUp() override {
    VcanTest::SetUp();
    dir_ = (std::filesystem::temp_directory_path() /
            ("hil_esc_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::unique_ptr<ChildProcess> start_dna() {
    return std::make_unique<ChildProcess>(std::vector<std::string>{
        HIL_CAN_EXE, "dna", iface_, "--json", "--table", dir_ + "/dna.table"});
  }
  std::unique_ptr<ChildProcess> start_escs(const std::string& args) {
    std::vector<std::string> argv = {HIL_ESC_EXE, iface_, "--state", dir_};
    std::istringstream more(args);
    for (std::string w; more >> w;) argv.push_back(w);
    return std::make_unique<ChildProcess>(argv);
  }
  std::string hil_can(const std::string& args) { return std::string(HIL_CAN_EXE) + " " + args; }
  std::string hil_can_stdout(const std::string& args) {
    return "(" + hil_can(args) + " 2>/dev/null)";
  }

  std::string dir_;
};

// Commands four ESCs (indices 0..3) and waits until each reports its steady speed; prints and
// returns the time it took.
double command_four_until_steady(Commander& bus, const std::vector<int>& raw, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool ok = bus.drive(raw, true, timeout_s, [&] {
    for (int i = 0; i < 4; ++i) {
      if (!bus.last.count(i) ||
          std::abs(bus.last[i].rpm - steady_rpm(raw[static_cast<std::size_t>(i)])) > 1.0) {
        return false;
      }
    }
    return true;
  });
  const double s = seconds_since(t0);
  EXPECT_TRUE(ok) << "not every ESC reached its commanded speed within " << timeout_s << " s";
  return s;
}

}  // namespace

TEST_F(HilEscVcan, FourEscsInOneProcessAreAllocatedCommandedAndReport) {
  // Given the allocation server and one hil-esc process with four ESC nodes, all anonymous
  auto dna = start_dna();
  std::this_thread::sleep_for(300ms);
  const auto t0 = std::chrono::steady_clock::now();
  auto escs = start_escs("--count 4");
  // When they ask for node IDs: all four get distinct ones
  std::set<int> ids;
  for (int k = 0; k < 4; ++k) {
    const auto id = allocated_id(*escs, 20s);
    ASSERT_TRUE(id) << "only " << k << " of 4 ESCs allocated within 20 s";
    ids.insert(*id);
  }
  const double allocated_s = seconds_since(t0);
  EXPECT_EQ(ids.size(), 4u);
  EXPECT_LT(allocated_s, 10.0) << "bound: 10 s for four allocatees at once";
  // And commanded (ArmingStatus + RawCommand), each reports its own index at the steady speed of
  // its command through the plant's motor (u w_max, in whole rpm)
  Commander bus(iface_);
  const std::vector<int> raw = {1000, 2000, 3000, 4000};
  const double steady_s = command_four_until_steady(bus, raw, 5.0);
  std::set<int> reporting;
  for (const auto& [index, node] : bus.node_of) reporting.insert(node);
  EXPECT_EQ(reporting, ids);
  for (int i = 0; i < 4; ++i) {
    const dc::EscStatus& s = bus.last[i];
    EXPECT_NEAR(s.rpm, steady_rpm(raw[static_cast<std::size_t>(i)]), 1.0) << "ESC " << i;
    EXPECT_FLOAT_EQ(s.voltage, 4.0f);
    EXPECT_GT(s.current, 0.0f);
    EXPECT_EQ(s.power_rating_pct, std::lround(100.0 * raw[static_cast<std::size_t>(i)] / 8191.0));
    EXPECT_EQ(s.error_count, 0u);
  }
  std::printf(
      "hil-esc --count 4: all allocated after %.2f s (bound 10 s), commanded and at "
      "their steady speed %.2f s later (bound 5 s), %.2f s in all\n",
      allocated_s, steady_s, seconds_since(t0));
  // And SIGTERM ends it cleanly, with a summary per ESC
  escs->signal(SIGTERM);
  EXPECT_EQ(escs->wait(5s), 0);
}

TEST_F(HilEscVcan, FourEscProcessesAreAllocatedCommandedAndReport) {
  // Given the allocation server and four hil-esc processes, one ESC each (--first-index k)
  auto dna = start_dna();
  std::this_thread::sleep_for(300ms);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<ChildProcess>> escs;
  for (int k = 0; k < 4; ++k) escs.push_back(start_escs("--first-index " + std::to_string(k)));
  std::set<int> ids;
  for (int k = 0; k < 4; ++k) {
    const auto id = allocated_id(*escs[static_cast<std::size_t>(k)], 20s);
    ASSERT_TRUE(id) << "ESC " << k << " not allocated within 20 s";
    ids.insert(*id);
  }
  const double allocated_s = seconds_since(t0);
  EXPECT_EQ(ids.size(), 4u);
  EXPECT_LT(allocated_s, 10.0) << "bound: 10 s for four allocatees at once";
  Commander bus(iface_);
  const double steady_s = command_four_until_steady(bus, {4000, 3000, 2000, 1000}, 5.0);
  std::printf(
      "4 hil-esc processes: all allocated after %.2f s (bound 10 s), at their steady "
      "speed %.2f s later (bound 5 s)\n",
      allocated_s, steady_s);
  for (auto& e : escs) e->signal(SIGINT);
  for (auto& e : escs) EXPECT_EQ(e->wait(5s), 0);
}

TEST_F(HilEscVcan, NodesParamSaveAndRestartAgainstHilEsc) {
  // Given the allocation server and two hil-esc nodes (ESC_INDEX 0 and 1), allocated
  auto dna = start_dna();
  std::this_thread::sleep_for(300ms);
  auto escs = start_escs("--count 2 --preferred-node-id 40");
  const auto a = allocated_id(*escs, 20s);
  const auto b = allocated_id(*escs, 20s);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(std::set<int>({*a, *b}), std::set<int>({40, 41}));
  std::this_thread::sleep_for(1500ms);  // a NodeStatus from each

  // When the node list is asked for: both, with hil-esc's name and distinct unique IDs
  auto r = adrc::test::run_process(hil_can_stdout("nodes " + iface_ + " --json"));
  ASSERT_EQ(r.status, 0) << r.out;
  std::map<int, Json> by_id;
  for (const auto& n : Json::parse(r.out)) by_id[n["node_id"].get<int>()] = n;
  ASSERT_TRUE(by_id.count(40) && by_id.count(41)) << r.out;
  EXPECT_EQ(by_id[40]["name"], "org.adrc-hil.hil-esc");
  EXPECT_EQ(by_id[41]["name"], "org.adrc-hil.hil-esc");
  const std::set<std::string> uids = {by_id[40]["unique_id"], by_id[41]["unique_id"]};
  EXPECT_EQ(uids, std::set<std::string>({uid_hex(0), uid_hex(1)}));
  EXPECT_EQ(by_id[40]["mode"], "OPERATIONAL");

  // The parameters of node 40 (listed by index)
  r = adrc::test::run_process(hil_can_stdout("param " + iface_ + " 40 --json"));
  ASSERT_EQ(r.status, 0) << r.out;
  const Json params = Json::parse(r.out);
  std::vector<std::string> names;
  for (const auto& p : params) names.push_back(p["name"]);
  EXPECT_EQ(names,
            (std::vector<std::string>{"ESC_INDEX", "CMD_TIMEOUT_MS", "TELEM_RATE_HZ", "MOTOR_W_MAX",
                                      "MOTOR_TAU_MS", "MOTOR_KM", "BATTERY_V"}))
      << r.out;
  const int index_40 = params[0]["value"];
  EXPECT_EQ(params[1]["value"], 250);
  EXPECT_EQ(params[3]["value"], 2500.0);
  EXPECT_EQ(params[4]["value"], 20.0);

  // Set ESC_INDEX to 7, refuse 25, save, restart, read it back after the restart
  r = adrc::test::run_process(hil_can("param " + iface_ + " 40 ESC_INDEX 7"));
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("ESC_INDEX = 7"), std::string::npos) << r.out;
  EXPECT_TRUE(wait_for_line(*escs, "set ESC_INDEX = 7", 3s));
  r = adrc::test::run_process(hil_can("param " + iface_ + " 40 ESC_INDEX 25"));
  EXPECT_EQ(r.status, 2) << r.out;
  r = adrc::test::run_process(hil_can("param " + iface_ + " 40 --save"));
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(wait_for_line(*escs, "saved", 3s));
  // An unsaved change, lost at the restart
  r = adrc::test::run_process(hil_can("param " + iface_ + " 40 CMD_TIMEOUT_MS 500"));
  EXPECT_EQ(r.status, 0) << r.out;
  const auto t_restart = std::chrono::steady_clock::now();
  r = adrc::test::run_process(hil_can("restart " + iface_ + " 40 --wait 20"));
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("accepted the restart"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("is back after"), std::string::npos) << r.out;
  const auto again = allocated_id(*escs, 20s);  // anonymous again, and the same ID from the table
  ASSERT_TRUE(again);
  EXPECT_EQ(*again, 40);
  std::printf("restart of node 40: back with its ID after %.2f s\n", seconds_since(t_restart));
  r = adrc::test::run_process(hil_can_stdout("param " + iface_ + " 40 ESC_INDEX --json"));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(Json::parse(r.out.substr(0, r.out.find('\n')))["value"], 7) << r.out;
  r = adrc::test::run_process(hil_can("param " + iface_ + " 40 CMD_TIMEOUT_MS"));
  EXPECT_NE(r.out.find("CMD_TIMEOUT_MS = 250"), std::string::npos) << r.out;
  // The state file is per unique ID
  const std::string uid40 = by_id[40]["unique_id"];
  std::ifstream state(dir_ + "/" + uid40 + ".params");
  std::stringstream text;
  text << state.rdbuf();
  EXPECT_NE(text.str().find("ESC_INDEX 7\n"), std::string::npos) << text.str();
  // And node 40 now reports and takes commands as ESC 7; node 41 is unchanged
  Commander bus(iface_);
  std::vector<int> raw(8, 0);
  raw[7] = 2000;
  const bool seen = bus.drive(raw, true, 3.0, [&] {
    return bus.last.count(7) && std::abs(bus.last[7].rpm - steady_rpm(2000)) <= 2.0;
  });
  EXPECT_TRUE(seen);
  EXPECT_EQ(bus.node_of[7], 40);
  EXPECT_EQ(bus.node_of[index_40 == 0 ? 1 : 0], 41);
  // Erase: the defaults (ESC_INDEX of its slot) again
  r = adrc::test::run_process(hil_can("param " + iface_ + " 40 --erase"));
  EXPECT_EQ(r.status, 0) << r.out;
  r = adrc::test::run_process(hil_can("param " + iface_ + " 40 ESC_INDEX"));
  EXPECT_NE(r.out.find("ESC_INDEX = " + std::to_string(index_40)), std::string::npos) << r.out;
}

TEST_F(HilEscVcan, CommandTimeoutStopsTheMotorAndArmingIsHonoured) {
  // Given one hil-esc node with a static ID (ESC_INDEX 0)
  auto esc = start_escs("--node-id 50");
  ASSERT_TRUE(wait_for_line(*esc, "ready node 50", 5s));
  Commander bus(iface_);
  // When commanded without ArmingStatus: ignored, it stays at 0
  bus.drive({4000}, std::nullopt, 0.5, [] { return false; });
  ASSERT_TRUE(bus.last.count(0)) << "no esc.Status from hil-esc";
  EXPECT_EQ(bus.last[0].rpm, 0);
  EXPECT_EQ(bus.last[0].power_rating_pct, 0);
  // When armed and commanded: the steady speed
  ASSERT_TRUE(bus.drive({4000}, true, 3.0,
                        [&] { return std::abs(bus.last[0].rpm - steady_rpm(4000)) <= 2.0; }));
  // When the commands stop: the speed holds for CMD_TIMEOUT_MS (250 ms), then decays to 0
  const auto t_last = std::chrono::steady_clock::now();
  double held_until_s = 0.0;
  std::optional<double> stopped_s;
  while (seconds_since(t_last) < 1.5 && !stopped_s) {
    bus.listen(5'000);
    if (bus.last[0].rpm >= 0.99 * steady_rpm(4000)) held_until_s = seconds_since(t_last);
    if (bus.last[0].rpm == 0) stopped_s = seconds_since(t_last);
  }
  ASSERT_TRUE(stopped_s) << "rpm still " << bus.last[0].rpm << " 1.5 s after the last command";
  std::printf(
      "command timeout: full speed held %.3f s after the last RawCommand, 0 rpm after "
      "%.3f s (250 ms + the motor's decay, ~0.19 s to below 1 rpm)\n",
      held_until_s, *stopped_s);
  EXPECT_GT(held_until_s, 0.2);
  EXPECT_LT(held_until_s, 0.32);
  EXPECT_GT(*stopped_s, 0.25 + 0.15);
  EXPECT_LT(*stopped_s, 0.25 + 0.40);
  // When commanded again (still armed): it spins up again
  ASSERT_TRUE(bus.drive({4000}, std::nullopt, 3.0,
                        [&] { return std::abs(bus.last[0].rpm - steady_rpm(4000)) <= 2.0; }));
  // When disarmed while the commands go on: it stops, and the commands are ignored
  const auto t_disarm = std::chrono::steady_clock::now();
  bus.arm(false);
  const bool stopped = bus.drive({4000}, std::nullopt, 2.0, [&] { return bus.last[0].rpm == 0; });
  EXPECT_TRUE(stopped) << "rpm " << bus.last[0].rpm << " after disarm";
  std::printf("disarm: 0 rpm %.3f s after ArmingStatus 0 with commands going on\n",
              seconds_since(t_disarm));
  bus.drive({4000}, std::nullopt, 0.5, [] { return false; });
  EXPECT_EQ(bus.last[0].rpm, 0);
  EXPECT_EQ(bus.last[0].power_rating_pct, 0);
  esc->signal(SIGTERM);
  const auto summary = wait_for_line(*esc, "stopped:", 5s);
  ASSERT_TRUE(summary);
  EXPECT_NE(summary->find("while disarmed"), std::string::npos) << *summary;
  EXPECT_EQ(esc->wait(5s), 0);
}

TEST_F(HilEscVcan, ClearErrors) {
  auto r = adrc::test::run_process(std::string(HIL_ESC_EXE) + " no-such-can0");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("hil-esc: error:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no-such-can0"), std::string::npos) << r.out;
  r = adrc::test::run_process(std::string(HIL_ESC_EXE) + " " + iface_ +
                              " --count 3 --first-index 18");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--first-index + --count - 1"), std::string::npos) << r.out;
  r = adrc::test::run_process(std::string(HIL_ESC_EXE) + " " + iface_ + " --scenario no-such.yaml");
  EXPECT_EQ(r.status, 2) << r.out;
  r = adrc::test::run_process(std::string(HIL_ESC_EXE) + " --help");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("--preferred-node-id"), std::string::npos) << r.out;
}
