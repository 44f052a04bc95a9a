#include "common/data_files.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#ifndef ADRC_SOURCE_DIR
#error "ADRC_SOURCE_DIR must name the source tree (set by common/CMakeLists.txt)"
#endif
#ifndef ADRC_BINARY_DIR
#error "ADRC_BINARY_DIR must name the build tree (set by common/CMakeLists.txt)"
#endif
#ifndef ADRC_INSTALL_DATA_SUBDIR
#error "ADRC_INSTALL_DATA_SUBDIR must name the data folder below the prefix (share/adrc-hil)"
#endif

namespace adrc {
namespace {

namespace fs = std::filesystem;

fs::path this_program_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// A program of the build tree (not an installed copy): only those use the source tree's files.
bool in_build_tree(const fs::path& exe_dir) {
  const std::string build = std::string(ADRC_BINARY_DIR) + "/";
  return (exe_dir.string() + "/").compare(0, build.size(), build) == 0;
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec) && !fs::is_directory(p, ec);
}

}  // namespace

std::vector<std::string> data_dirs() {
  std::vector<std::string> dirs;
  const char* env = std::getenv("ADRC_HIL_DATA_DIR");
  if (env != nullptr && *env != '\0' && is_dir(env)) dirs.emplace_back(env);
  const fs::path exe_dir = this_program_dir();
  if (!exe_dir.empty()) {
    const fs::path installed = exe_dir.parent_path() / ADRC_INSTALL_DATA_SUBDIR;
    if (is_dir(installed)) dirs.push_back(installed.string());
  }
  if ((exe_dir.empty() || in_build_tree(exe_dir)) && is_dir(ADRC_SOURCE_DIR)) {
    dirs.emplace_back(ADRC_SOURCE_DIR);
  }
  return dirs;
}

std::string find_data_file(const std::string& given, const std::string& subdir,
                           const std::string& ext) {
  if (given.empty() || is_file(given) || fs::path(given).is_absolute()) return given;
  for (const std::string& dir : data_dirs()) {
    std::vector<fs::path> candidates{fs::path(dir) / given};
    if (!subdir.empty()) {
      candidates.push_back(fs::path(dir) / subdir / given);
      if (!ext.empty()) candidates.push_back(fs::path(dir) / subdir / (given + ext));
    }
    for (const fs::path& c : candidates) {
      if (is_file(c)) return c.string();
    }
  }
  return given;
}

std::string sibling_program(const std::string& name, const std::string& fallback) {
  const fs::path exe_dir = this_program_dir();
  if (!exe_dir.empty() && is_file(exe_dir / name)) return (exe_dir / name).string();
  return fallback;
}

}  // namespace adrc
