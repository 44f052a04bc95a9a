#include "process_support.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <ctime>
#include <fstream>
#include <sstream>
#include <thread>

#include "can/candump_parse.hpp"
#include "hil/log/csv.hpp"

#ifndef ADRC_SOURCE_DIR
#error "ADRC_SOURCE_DIR must name the source tree"
#endif

namespace adrc::hil::test {

std::string source_dir() {
  return ADRC_SOURCE_DIR;
}

std::string scenario_file(const std::string& name) {
  return source_dir() + "/scenarios/" + name + ".yaml";
}

ScratchDir::ScratchDir(const std::string& name)
    : path_(std::filesystem::temp_directory_path() /
            ("adrc-hil-test-" + std::to_string(::getpid()) + "-" + name)) {
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(path_, ec);
}

std::vector<std::string> rate_overrides(double rate_hz) {
  const std::string r = std::to_string(static_cast<int>(rate_hz));
  return {"rates.control_rate_hz=" + r, "rates.imu_rate_hz=" + r};
}

std::vector<std::string> program_args(const std::string& exe, const std::string& scenario,
                                      const std::string& iface, const std::filesystem::path& log,
                                      const std::vector<std::string>& more) {
  std::vector<std::string> a = {exe, scenario, "--can", iface, "--log", log.string()};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

std::vector<std::string> with_sets(std::vector<std::string> argv,
                                   const std::vector<std::string>& overrides) {
  for (const std::string& s : overrides) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  return argv;
}

BusLog::BusLog(const std::string& iface, const std::filesystem::path& file) : file_(file) {
  // candump as found on PATH (can-utils), through /usr/bin/env since posix_spawn takes a path.
  // A large receive buffer: candump runs SCHED_OTHER next to SCHED_FIFO processes and may be
  // kept off the CPU for a while; it must not lose frames meanwhile.
  candump_.emplace(
      std::vector<std::string>{"/usr/bin/env", "candump", "-L", "-r", "8388608", iface},
      file.string());
  // Give it time to open its socket before the test starts sending.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
}

BusLog::~BusLog() {
  stop();
}

void BusLog::stop() {
  if (!candump_) return;
  candump_->signal(SIGINT);
  if (!candump_->wait_for(std::chrono::seconds(5))) candump_->signal(SIGKILL);
  candump_->wait_for(std::chrono::seconds(5));
  candump_.reset();
}

std::vector<BusLog::Entry> BusLog::frames() const {
  std::ifstream in(file_);
  RxDispatcher rx;
  std::vector<Entry> out;
  for (std::string line; std::getline(in, line);) {
    can::LoggedFrame f;
    if (can::parse_candump_line(line, f) != can::LineStatus::frame || f.error_frame) continue;
    Entry e;
    e.t_us = f.timestamp_us;
    e.event = rx.dispatch(f.frame, f.timestamp_us);
    if (e.event.kind == RxEvent::Kind::bench || e.event.kind == RxEvent::Kind::dronecan) {
      out.push_back(e);
    }
  }
  return out;
}

bool BusLog::wait_for(const std::function<bool(const std::vector<Entry>&)>& done,
                      std::chrono::milliseconds timeout) const {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (done(frames())) return true;
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

std::size_t count_after(const std::vector<BusLog::Entry>& frames, std::uint64_t t_us,
                        const std::function<bool(const RxEvent&)>& pred) {
  std::size_t n = 0;
  for (const BusLog::Entry& f : frames) n += f.t_us > t_us && pred(f.event);
  return n;
}

bool is_imu_frame(const RxEvent& e) {
  return e.kind == RxEvent::Kind::bench && (std::holds_alternative<can::bench::ImuRate>(e.bench) ||
                                            std::holds_alternative<can::bench::ImuFd>(e.bench));
}

bool is_arming(const RxEvent& e, std::uint8_t status) {
  if (e.kind != RxEvent::Kind::dronecan || e.source_node != can::bench::kControllerNodeId)
    return false;
  const auto* a = std::get_if<can::dronecan::ArmingStatus>(&e.dronecan);
  return a != nullptr && a->status == status;
}

bool wait_armed_and_running(const BusLog& bus, std::uint64_t t_us, std::size_t samples,
                            std::chrono::milliseconds timeout) {
  return bus.wait_for(
      [&](const std::vector<BusLog::Entry>& frames) {
        std::uint64_t armed_us = 0;
        for (const BusLog::Entry& f : frames) {
          if (f.t_us > t_us && is_arming(f.event, 255)) {
            armed_us = f.t_us;
            break;
          }
        }
        return armed_us != 0 && count_after(frames, armed_us, is_imu_frame) >= samples;
      },
      timeout);
}

bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

std::vector<ControllerRecord> read_controller_log(const std::filesystem::path& dir) {
  return read_records<ControllerRecord>(CsvTable::read((dir / "controller.csv").string()));
}

std::vector<PlantRecord> read_plant_log(const std::filesystem::path& dir) {
  return read_records<PlantRecord>(CsvTable::read((dir / "plant.csv").string()));
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json read_json(const std::filesystem::path& file) {
  return nlohmann::json::parse(read_text(file));
}

int run_to_exit(const std::vector<std::string>& argv, const std::filesystem::path& log,
                std::chrono::seconds timeout) {
  ChildProcess p(argv, log.string());
  const std::optional<int> code = p.wait_for(timeout);
  if (!code) {
    p.signal(SIGKILL);
    p.wait_for(std::chrono::seconds(5));
    ADD_FAILURE() << argv[0] << " did not finish within " << timeout.count() << " s";
    return -1;
  }
  return *code;
}

std::uint64_t realtime_now_us() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000u +
         static_cast<std::uint64_t>(ts.tv_nsec / 1000);
}

}  // namespace adrc::hil::test
