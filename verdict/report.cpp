#include "verdict/report.hpp"

#include "common/data_files.hpp"
#include "common/errno_text.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

extern char** environ;

namespace adrc::verdict {

CommandResult run_command(const std::vector<std::string>& argv, bool quiet) {
  CommandResult r;
  if (argv.empty()) {
    r.error = "no command";
    return r;
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    r.error = "cannot start " + argv[0] + ": " + errno_text(rc);
    return r;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      r.error = errno_text("waitpid", errno);
      return r;
    }
  }
  if (WIFEXITED(status)) {
    r.status = WEXITSTATUS(status);
    if (r.status != 0) r.error = argv[0] + " exited with status " + std::to_string(r.status);
  } else {
    r.error = argv[0] + " was killed by signal " + std::to_string(WTERMSIG(status));
  }
  return r;
}

std::string python_interpreter() {
  const char* env = std::getenv("ADRC_PYTHON");
  return env != nullptr && *env != '\0' ? env : "/usr/bin/python3";
}

std::string script_path(const std::string& name) {
  if (name == "report.py") {
    const char* env = std::getenv("ADRC_REPORT_SCRIPT");
    if (env != nullptr && *env != '\0') return env;
  }
  return find_data_file("scripts/" + name);
}

std::string write_report(const std::string& dir, const std::vector<std::string>& args,
                         bool quiet) {
  std::vector<std::string> argv{python_interpreter(), script_path("report.py"), dir};
  argv.insert(argv.end(), args.begin(), args.end());
  const CommandResult r = run_command(argv, quiet);
  return r.status == 0 ? std::string() : "report.html not written: " + r.error;
}

}  // namespace adrc::verdict
