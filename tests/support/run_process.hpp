// For process tests: runs a shell command and returns its exit status and its output (stdout and
// stderr together).
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace adrc::test {

struct ProcessResult {
  int status = -1;  // the exit status; -1 if it could not run or did not exit normally
  std::string out;  // stdout and stderr
};

inline ProcessResult run_process(const std::string& command) {
  ProcessResult r;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = fread(buf, 1, sizeof(buf), p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace adrc::test
