// report.html of a run folder (or a campaign folder), made by scripts/report.py (matplotlib:
// /usr/bin/python3), and the small process runner the programs share for such tools. Not RT-safe.
//
// The script and the interpreter are found at build time (the source tree's scripts/ and
// /usr/bin/python3); ADRC_REPORT_SCRIPT and ADRC_PYTHON override them.
#pragma once

#include <string>
#include <vector>

namespace adrc::verdict {

struct CommandResult {
  int status = -1;     // exit status; -1 if it did not start or did not exit normally
  std::string error;   // why, when status != 0 ("cannot start ...", "killed by signal 9")
};

// Runs argv (argv[0] looked up in PATH), waits for it. Its stdout goes to /dev/null when
// `quiet`; its stderr is passed through. Not RT-safe.
CommandResult run_command(const std::vector<std::string>& argv, bool quiet);

std::string python_interpreter();
// A script of the scripts/ folder ("report.py") of the data files (common/data_files.hpp: the
// installed share/adrc-hil or the source tree), or $ADRC_REPORT_SCRIPT for report.py.
std::string script_path(const std::string& name);

// Runs `python scripts/report.py DIR ARGS...`; returns "" on success, else what went wrong.
std::string write_report(const std::string& dir, const std::vector<std::string>& args,
                         bool quiet);

}  // namespace adrc::verdict
