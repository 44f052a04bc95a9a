// Where the project's data files are (scenarios, DDS configurations, the DBC, the IDL, the plot
// and report scripts), so that the programs find them both in a build tree and installed:
//
//   $ADRC_HIL_DATA_DIR                    when set (a folder laid out like the source tree's)
//   <program>/../share/adrc-hil           the installed layout (cmake --install, the .deb)
//   the source tree this build came from  programs of the build tree only (compiled in)
//
// Construction and start-up only (allocates, reads the file system; not RT-safe).
#pragma once

#include <string>
#include <vector>

namespace adrc {

// The folders searched for data files, best first (only those that exist).
std::vector<std::string> data_dirs();

// `given` itself when it names an existing file (relative to the working directory, or absolute);
// otherwise the first of <dir>/<given>, <dir>/<subdir>/<given>, <dir>/<subdir>/<given><ext> that
// exists for a relative `given`, over data_dirs(). So `hil-sim paper`, `hil-sim paper.yaml` and
// `hil-sim scenarios/paper.yaml` work from any folder once the project is installed. When nothing
// matches, `given` unchanged (the caller's own "cannot open" error then names what was asked).
std::string find_data_file(const std::string& given, const std::string& subdir = "",
                           const std::string& ext = "");

// A program installed next to this one (same folder), else `fallback` (a build tree's path).
std::string sibling_program(const std::string& name, const std::string& fallback);

}  // namespace adrc
