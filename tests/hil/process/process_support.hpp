// Shared by the process tests of hil-controller, hil-plant and hil-run (tests/apps/hil-*): the
// programs' paths, scratch folders, candump as an independent observer of the bus, the logs.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hil/process/child_process.hpp"
#include "hil/node/frame_io.hpp"
#include "hil/node/records.hpp"

namespace adrc::hil::test {

std::string source_dir();
std::string scenario_file(const std::string& name);  // scenarios/<name>.yaml
// A fresh folder under the temporary directory, unique to this process and `name`, removed at
// the end of the test if it passed (kept for a look if it failed).
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const noexcept { return path_; }
  std::filesystem::path operator/(const std::string& child) const { return path_ / child; }

 private:
  std::filesystem::path path_;
};

// The rate the realtime tests run at, and the overrides that set it.
inline constexpr double kRealtimeRateHz = 250.0;
std::vector<std::string> rate_overrides(double rate_hz = kRealtimeRateHz);

// argv for a program: {exe, scenario, --can, iface, --log, dir, more...}.
std::vector<std::string> program_args(const std::string& exe, const std::string& scenario,
                                      const std::string& iface, const std::filesystem::path& log,
                                      const std::vector<std::string>& more);
std::vector<std::string> with_sets(std::vector<std::string> argv,
                                   const std::vector<std::string>& overrides);

// candump -L on the bus into a file, started at construction, stopped by stop() (SIGINT) or the
// destructor. frames() parses the file and decodes every frame (bench and DroneCAN).
class BusLog {
 public:
  BusLog(const std::string& iface, const std::filesystem::path& file);
  ~BusLog();
  void stop();
  struct Entry {
    std::uint64_t t_us = 0;  // candump's time stamp: kernel receive time, CLOCK_REALTIME [us]
    RxEvent event;
  };
  std::vector<Entry> frames() const;
  // Re-reads the log every 100 ms until `done(frames())` holds or `timeout` passes (candump
  // writes its file in blocks: what it shows lags the bus by up to a few kB of text).
  bool wait_for(const std::function<bool(const std::vector<Entry>&)>& done,
                std::chrono::milliseconds timeout) const;

 private:
  std::filesystem::path file_;
  std::optional<ChildProcess> candump_;
};

// Frames of the log after t_us that satisfy `pred`.
std::size_t count_after(const std::vector<BusLog::Entry>& frames, std::uint64_t t_us,
                        const std::function<bool(const RxEvent&)>& pred);
bool is_imu_frame(const RxEvent& e);                    // ImuRate (one per classic sample) or ImuFd
bool is_arming(const RxEvent& e, std::uint8_t status);  // the controller's ArmingStatus
// Waits until the controller has armed after t_us and `samples` IMU samples have gone by since.
bool wait_armed_and_running(const BusLog& bus, std::uint64_t t_us, std::size_t samples,
                            std::chrono::milliseconds timeout);

// Polls `done` every 20 ms for up to `timeout`; true once it holds.
bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds timeout);

std::vector<ControllerRecord> read_controller_log(const std::filesystem::path& dir);
std::vector<PlantRecord> read_plant_log(const std::filesystem::path& dir);
std::string read_text(const std::filesystem::path& file);
// A JSON file (a summary, metrics.json) parsed; throws nlohmann::json::parse_error if it is not.
nlohmann::json read_json(const std::filesystem::path& file);

// Runs argv, its stdout and stderr into `log`, to its end: its exit status. A program still
// running after `timeout` is killed, the test fails naming it, and the result is -1.
int run_to_exit(const std::vector<std::string>& argv, const std::filesystem::path& log,
                std::chrono::seconds timeout);

// CLOCK_REALTIME now [us], and CLOCK_REALTIME minus CLOCK_MONOTONIC [ns].
std::uint64_t realtime_now_us();

}  // namespace adrc::hil::test
