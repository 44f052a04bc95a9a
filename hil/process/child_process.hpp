// A program started by the launcher (hil-run): its stdout and stderr appended to a file, its
// signal mask and dispositions reset (the launcher itself blocks SIGINT / SIGTERM, see
// rt/stop_signals.hpp), waited for with a timeout, signalled by pid. Move-only; the destructor
// kills (SIGKILL) and reaps a child that still runs. Not RT-safe.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace adrc::hil {

class ChildProcess {
 public:
  // argv[0] is a path. Throws std::runtime_error naming the program when it cannot start.
  ChildProcess(const std::vector<std::string>& argv, const std::string& output_path);
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();

  pid_t pid() const noexcept { return pid_; }
  // Exit code, or 128 + signal number, once it has ended; nullopt while it runs (after waiting up
  // to `timeout`).
  std::optional<int> wait_for(std::chrono::milliseconds timeout);
  std::optional<int> exit_code() const noexcept { return status_; }
  void signal(int signo) noexcept;

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
};

// The last `n` lines of a text file (for error messages); empty if it cannot be read.
std::string tail_lines(const std::string& path, std::size_t n);

}  // namespace adrc::hil
