// A child process for the interoperability tests (candump, cansend, cangen, python-can): its
// stdout on a pipe that is read line by line with a timeout, its stderr shared with the test.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace adrc::test {

class ChildProcess {
 public:
  // Starts argv (argv[0] looked up in PATH). Throws std::runtime_error when it cannot.
  explicit ChildProcess(const std::vector<std::string>& argv);
  ~ChildProcess();  // kills (SIGKILL) and reaps the child if it still runs
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // The next line of the child's stdout without its '\n'; nullopt on timeout or end of output.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);
  // Exit code (or 128 + signal) once the child has ended; nullopt if it still runs at timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  void signal(int signo);

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string buffer_;
  std::optional<int> status_;
};

// Reads the child's lines until one contains `needle` (returns it), its output ends or the
// timeout; each line read goes to `seen` when given.
std::optional<std::string> wait_for_line(ChildProcess& p, const std::string& needle,
                                         std::chrono::milliseconds timeout,
                                         std::vector<std::string>* seen = nullptr);

// Runs argv to completion (at most `timeout`, then killed) and returns its exit code.
int run_command(const std::vector<std::string>& argv,
                std::chrono::milliseconds timeout = std::chrono::seconds(20));

}  // namespace adrc::test
