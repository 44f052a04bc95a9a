// A small ESC-like DroneCAN node for the hil-can vcan tests, built on the project's core as
// the firmware behaves (libcanard's example ESC node, AM32): anonymous at start and allocated by
// an allocator (or a static --node-id), GetNodeInfo, a parameter server (ESC_INDEX and a few of
// every type), ExecuteOpcode SAVE/ERASE to a state file, RestartNode (it re-executes itself, as a
// reboot: same PID, anonymous again), ArmingStatus + RawCommand to esc.Status at 20 Hz.
//
//   dronecan_test_node IFACE --uid HEX32 [--node-id N] [--preferred N] [--state FILE]
//                      [--name NAME] [--seed N]
//
// It prints one line per event on stdout for the tests: "allocated N", "ready N", "set NAME=V",
// "saved", "erased", "restarting".
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "can/dronecan/node_id_allocatee.hpp"
#include "can/dronecan/param.hpp"
#include "can/dronecan_node.hpp"

namespace dc = adrc::can::dronecan;
using Value = dc::param::Value;

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) {
  g_stop = 1;
}

struct Param {
  std::string name;
  Value value;
  Value default_value;
  std::optional<double> min, max;
};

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
  TestEsc(const Options& o, std::vector<char*> argv) : o_(o), argv_(std::move(argv)) {
    params_ = {
        {"ESC_INDEX", Value::integer(0), Value::integer(0), 0, 19},
        {"CMD_TIMEOUT_MS", Value::integer(250), Value::integer(250), 50, 5000},
        {"MOTOR_KV", Value::real(2300.0f), Value::real(2300.0f), 100, 10000},
        {"REVERSE", Value::boolean(false), Value::boolean(false), {}, {}},
        {"LABEL", *Value::string("test-esc"), *Value::string("test-esc"), {}, {}},
    };
    load();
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
    node_->services().add<dc::GetSet>(&TestEsc::get_set, this);
    node_->services().add<dc::ExecuteOpcode>(&TestEsc::execute_opcode, this);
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
      if (dc::decode(t.payload, a) == dc::DecodeStatus::ok) armed_ = a.status == dc::ArmingStatus::kFullyArmed;
    } else if (!t.anonymous && t.data_type_id == dc::RawCommand::kDataTypeId) {
      dc::RawCommand c;
      const auto index = static_cast<std::size_t>(param("ESC_INDEX").value.integer_value);
      if (dc::decode(t.payload, c) == dc::DecodeStatus::ok && index < c.count) {
        command_ = c.cmd[index];
        command_at_ = t.timestamp_us;
      }
    }
  }

  void send_status(std::uint64_t now) {
    const auto timeout_us = static_cast<std::uint64_t>(param("CMD_TIMEOUT_MS").value.integer_value) * 1000;
    const bool fresh = now < command_at_ + timeout_us;
    const int cmd = armed_ && fresh ? std::max(command_, 0) : 0;
    dc::EscStatus s;
    s.voltage = 16.8f;
    s.current = 20.0f * static_cast<float>(cmd) / 8191.0f;
    s.temperature = 298.15f;
    s.rpm = static_cast<std::int32_t>(std::lround(10000.0 * cmd / 8191.0));
    s.power_rating_pct = static_cast<std::uint8_t>(100 * cmd / 8191);
    s.esc_index = static_cast<std::uint8_t>(param("ESC_INDEX").value.integer_value);
    node_->broadcast(s, 16);
  }

  Param& param(const std::string& name) {
    for (Param& p : params_) {
      if (p.name == name) return p;
    }
    return params_[0];
  }

  static bool get_set(void* self, const dc::GetSet::Request& req, const dc::RxTransfer&,
                      dc::GetSet::Response& resp) noexcept {
    auto* esc = static_cast<TestEsc*>(self);
    Param* p = nullptr;
    if (req.name.len > 0) {
      for (Param& q : esc->params_) {
        if (q.name == req.name.str()) p = &q;
      }
    } else if (req.index < esc->params_.size()) {
      p = &esc->params_[req.index];
    }
    if (p == nullptr) return true;  // empty response: no such parameter
    if (req.value.tag == p->value.tag) {
      const double x = req.value.tag == Value::Tag::integer ? static_cast<double>(req.value.integer_value)
                                                             : static_cast<double>(req.value.real_value);
      const bool numeric = req.value.tag == Value::Tag::integer || req.value.tag == Value::Tag::real;
      if (!numeric || ((!p->min || x >= *p->min) && (!p->max || x <= *p->max))) {
        p->value = req.value;
        esc->say("set " + p->name);
      }
    }
    resp.value = p->value;
    resp.default_value = p->default_value;
    const auto bound = [&](std::optional<double> b) {
      dc::param::NumericValue n;
      if (!b) return n;
      if (p->value.tag == Value::Tag::integer) {
        n.tag = dc::param::NumericValue::Tag::integer;
        n.integer_value = static_cast<std::int64_t>(*b);
      } else {
        n.tag = dc::param::NumericValue::Tag::real;
        n.real_value = static_cast<float>(*b);
      }
      return n;
    };
    resp.min_value = bound(p->min);
    resp.max_value = bound(p->max);
    resp.name.assign(p->name);
    return true;
  }

  static bool execute_opcode(void* self, const dc::ExecuteOpcode::Request& req,
                             const dc::RxTransfer&, dc::ExecuteOpcode::Response& resp) noexcept {
    auto* esc = static_cast<TestEsc*>(self);
    if (req.opcode == dc::ExecuteOpcode::kOpcodeSave) {
      resp.ok = esc->save();
      esc->say(resp.ok ? "saved" : "save failed");
    } else if (req.opcode == dc::ExecuteOpcode::kOpcodeErase) {
      for (Param& p : esc->params_) p.value = p.default_value;
      resp.ok = esc->save();
      esc->say("erased");
    }
    return true;
  }

  static bool restart(void* self, const dc::RestartNode::Request& req, const dc::RxTransfer&,
                      dc::RestartNode::Response& resp) noexcept {
    auto* esc = static_cast<TestEsc*>(self);
    resp.ok = req.magic_number == dc::RestartNode::kMagicNumber;
    if (resp.ok) esc->restart_at_ = adrc::can::DronecanNode::now_us() + 50'000;
    return true;
  }

  // The state file: one "NAME VALUE" line per parameter (integers, reals, 0/1, text).
  bool save() noexcept {
    if (o_.state.empty()) return false;
    try {
      std::ofstream f(o_.state + ".tmp");
      for (const Param& p : params_) {
        f << p.name << ' ';
        switch (p.value.tag) {
          case Value::Tag::integer: f << p.value.integer_value; break;
          case Value::Tag::real: f << p.value.real_value; break;
          case Value::Tag::boolean: f << int{p.value.boolean_value}; break;
          case Value::Tag::string: f << p.value.string_value.str(); break;
          case Value::Tag::empty: break;
        }
        f << '\n';
      }
      f.close();
      return f.good() && std::rename((o_.state + ".tmp").c_str(), o_.state.c_str()) == 0;
    } catch (...) {
      return false;
    }
  }

  void load() {
    if (o_.state.empty()) return;
    std::ifstream f(o_.state);
    std::string name, rest;
    while (f >> name && std::getline(f >> std::ws, rest)) {
      Param& p = param(name);
      if (p.name != name) continue;
      switch (p.value.tag) {
        case Value::Tag::integer: p.value.integer_value = std::stoll(rest); break;
        case Value::Tag::real: p.value.real_value = std::stof(rest); break;
        case Value::Tag::boolean: p.value.boolean_value = static_cast<std::uint8_t>(std::stoi(rest)); break;
        case Value::Tag::string: p.value.string_value.assign(rest); break;
        case Value::Tag::empty: break;
      }
    }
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
  std::vector<Param> params_;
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
