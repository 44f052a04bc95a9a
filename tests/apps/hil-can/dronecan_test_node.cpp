// A small ESC-like DroneCAN node for the hil-can vcan tests, built on the project's core as
// the firmware behaves (libcanard's example ESC node, AM32): anonymous at start and allocated by
// an allocator (or a static --node-id), GetNodeInfo, a parameter server (ESC_INDEX and a few of
// every type), ExecuteOpcode SAVE/ERASE to a state file, RestartNode (it re-executes itself, as a
// reboot: same PID, anonymous again), ArmingStatus + RawCommand to esc.Status at 20 Hz.
//
//   dronecan_test_node IFACE --uid HEX32 [--node-id N] [--preferred N] [--state FILE]
//                      [--name NAME] [--seed N]
//
// It prints one line per event on stdout for the tests: "allocated N", "ready N", "set NAME",
// "saved", "erased", "restarting".
//
// Its parameter server is hil-esc's (can/param_server.hpp); hil-esc (hil/esc/) is the full ESC
// emulator. This node stays for the hil-can tests: parameters of every type (real, boolean,
// string), rpm following the command at once (10000 rpm at 8191), a reboot by re-executing.
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "can/dronecan/node_id_allocatee.hpp"
#include "can/dronecan/param.hpp"
#include "can/dronecan_node.hpp"
#include "can/param_server.hpp"

namespace dc = adrc::can::dronecan;
using Value = dc::param::Value;

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) {
  g_stop = 1;
}

struct Options {
  std::string iface;
  std::uint8_t node_id = 0;
  std::uint8_t preferred = 0;
  dc::UniqueId uid{};
  std::string state;
  std::string name = "org.adrc-hil.test-esc";
  std::uint64_t seed = 1;
};

class TestEsc {
 public:
  TestEsc(const Options& o, std::vector<char*> argv)
      : o_(o),
        argv_(std::move(argv)),
        params_(
            {
                {"ESC_INDEX", Value::integer(0), Value::integer(0), 0, 19},
                {"CMD_TIMEOUT_MS", Value::integer(250), Value::integer(250), 50, 5000},
                {"MOTOR_KV", Value::real(2300.0f), Value::real(2300.0f), 100, 10000},
                {"REVERSE", Value::boolean(false), Value::boolean(false), {}, {}},
                {"LABEL", *Value::string("test-esc"), *Value::string("test-esc"), {}, {}},
            },
            o.state) {
    for (const std::string& problem : params_.load()) say("state file: " + problem);
    params_.on_set = [this](const adrc::can::ParamEntry& p) { say("set " + p.name); };
    params_.on_opcode = [this](std::uint8_t opcode, bool ok) {
      if (opcode == dc::ExecuteOpcode::kOpcodeSave) say(ok ? "saved" : "save failed");
      if (opcode == dc::ExecuteOpcode::kOpcodeErase) say("erased");
    };
    adrc::can::DronecanNodeOptions n;
    n.iface = o.iface;
    n.node_id = o.node_id;
    n.name = o.name;
    n.unique_id = o.uid;
    n.software_version = {1, 2, dc::SoftwareVersion::kFlagVcsCommit, 0x00c0ffee, 0};
    n.hardware_version.major = 2;
    n.hardware_version.minor = 3;
    n.vendor_specific_status_code = 1234;
    node_ = std::make_unique<adrc::can::DronecanNode>(n);
    params_.serve(*node_);
    node_->services().add<dc::RestartNode>(&TestEsc::restart, this);
    node_->on_transfer([this](const dc::RxTransfer& t) { on_transfer(t); });
    if (o.node_id == 0) {
      allocatee_.emplace(dc::AllocateeConfig{o.uid, o.preferred, 30, o.seed});
      allocatee_->start(adrc::can::DronecanNode::now_us());
    } else {
      say("ready " + std::to_string(o.node_id));
    }
  }

  int run() {
    std::uint64_t next_status = adrc::can::DronecanNode::now_us();
    while (g_stop == 0) {
      node_->spin_once(10'000);
      const std::uint64_t now = adrc::can::DronecanNode::now_us();
      if (allocatee_ && !allocatee_->allocated()) {
        if (auto f = allocatee_->poll(now)) node_->send(*f);
      }
      if (restart_at_ && now >= *restart_at_) return reboot();
      if (node_->node_id() != 0 && now >= next_status) {
        send_status(now);
        next_status += 50'000;
        if (next_status <= now) next_status = now + 50'000;
      }
    }
    return 0;
  }

 private:
  void say(const std::string& line) { std::cout << line << std::endl; }

  void on_transfer(const dc::RxTransfer& t) {
    if (t.kind != dc::TransferKind::message) return;
    if (t.data_type_id == dc::Allocation::kDataTypeId && allocatee_ && !allocatee_->allocated()) {
      dc::Allocation msg;
      if (dc::decode(t.payload, msg) != dc::DecodeStatus::ok) return;
      allocatee_->on_allocation(msg, t.anonymous, t.timestamp_us);
      if (allocatee_->allocated()) {
        node_->set_node_id(allocatee_->node_id());
        say("allocated " + std::to_string(allocatee_->node_id()));
      }
    } else if (!t.anonymous && t.data_type_id == dc::ArmingStatus::kDataTypeId) {
      dc::ArmingStatus a;
      if (dc::decode(t.payload, a) == dc::DecodeStatus::ok)
        armed_ = a.status == dc::ArmingStatus::kFullyArmed;
    } else if (!t.anonymous && t.data_type_id == dc::RawCommand::kDataTypeId) {
      dc::RawCommand c;
      const auto index = static_cast<std::size_t>(params_.integer("ESC_INDEX"));
      if (dc::decode(t.payload, c) == dc::DecodeStatus::ok && index < c.count) {
        command_ = c.cmd[index];
        command_at_ = t.timestamp_us;
      }
    }
  }

  void send_status(std::uint64_t now) {
    const auto timeout_us = static_cast<std::uint64_t>(params_.integer("CMD_TIMEOUT_MS")) * 1000;
    const bool fresh = now < command_at_ + timeout_us;
    const int cmd = armed_ && fresh ? std::max(command_, 0) : 0;
    dc::EscStatus s;
    s.voltage = 16.8f;
    s.current = 20.0f * static_cast<float>(cmd) / 8191.0f;
    s.temperature = 298.15f;
    s.rpm = static_cast<std::int32_t>(std::lround(10000.0 * cmd / 8191.0));
    s.power_rating_pct = static_cast<std::uint8_t>(100 * cmd / 8191);
    s.esc_index = static_cast<std::uint8_t>(params_.integer("ESC_INDEX"));
    node_->broadcast(s, 16);
  }

  static bool restart(void* self, const dc::RestartNode::Request& req, const dc::RxTransfer&,
                      dc::RestartNode::Response& resp) noexcept {
    auto* esc = static_cast<TestEsc*>(self);
    resp.ok = req.magic_number == dc::RestartNode::kMagicNumber;
    if (resp.ok) esc->restart_at_ = adrc::can::DronecanNode::now_us() + 50'000;
    return true;
  }

  int reboot() {
    say("restarting");
    node_.reset();  // closes the socket
    ::execv("/proc/self/exe", argv_.data());
    std::perror("execv");
    return 1;
  }

  Options o_;
  std::vector<char*> argv_;
  adrc::can::ParamServer params_;
  std::unique_ptr<adrc::can::DronecanNode> node_;
  std::optional<dc::NodeIdAllocatee> allocatee_;
  std::optional<std::uint64_t> restart_at_;
  bool armed_ = false;
  int command_ = 0;
  std::uint64_t command_at_ = 0;
};

std::uint64_t number(const char* s) {
  return std::stoull(s);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  bool have_uid = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "--node-id" && more) {
      o.node_id = static_cast<std::uint8_t>(number(argv[++i]));
    } else if (a == "--preferred" && more) {
      o.preferred = static_cast<std::uint8_t>(number(argv[++i]));
    } else if (a == "--uid" && more) {
      const auto uid = dc::parse_unique_id(argv[++i]);
      if (!uid) {
        std::cerr << "dronecan_test_node: --uid needs 32 hex digits\n";
        return 2;
      }
      o.uid = *uid;
      have_uid = true;
    } else if (a == "--state" && more) {
      o.state = argv[++i];
    } else if (a == "--name" && more) {
      o.name = argv[++i];
    } else if (a == "--seed" && more) {
      o.seed = number(argv[++i]);
    } else if (o.iface.empty() && a[0] != '-') {
      o.iface = a;
    } else {
      std::cerr << "usage: dronecan_test_node IFACE --uid HEX32 [--node-id N] [--preferred N] "
                   "[--state FILE] [--name NAME] [--seed N]\n";
      return 2;
    }
  }
  if (o.iface.empty() || !have_uid) {
    std::cerr << "dronecan_test_node: IFACE and --uid are required\n";
    return 2;
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  try {
    TestEsc esc(o, std::vector<char*>(argv, argv + argc + 1));
    return esc.run();
  } catch (const std::exception& e) {
    std::cerr << "dronecan_test_node: " << e.what() << "\n";
    return 1;
  }
}
