#include "hil/process/program.hpp"

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace adrc::hil {

rt::RtThreadConfig rt_thread_config(const std::string& name, int priority, std::optional<int> cpu) {
  rt::RtThreadConfig c;
  c.name = name;
  c.priority = priority;
  c.cpu = cpu;
  return c;
}

std::string wait_for_end(rt::RtThread& thread, rt::StopSignals& signals, double duration_s) {
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    if (thread.finished()) return "finished";
    if (const std::optional<int> s = signals.wait(std::chrono::milliseconds(20))) {
      thread.request_stop();
      return rt::StopSignals::name(*s);
    }
    if (duration_s > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >=
            duration_s) {
      thread.request_stop();
      return "duration";
    }
  }
}

void make_log_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw std::runtime_error(dir + ": cannot create the log folder: " + ec.message());
  }
}

}  // namespace adrc::hil
