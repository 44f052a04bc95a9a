// The node-ID allocation table in a file (an adapter of dronecan::AllocationStore), so that a
// node gets the same ID after a power cycle of the allocator.
//
// Text, one entry per line, checked strictly on loading:
//
//   # comments and blank lines anywhere
//   adrc-hil-dna-table 1
//   125 44c08b635e05f4bc1096df11a8ba5447 allocated
//   20 00000000000000000000000000000000 mock
//   end 2
//
// Fields: node ID (1..127), unique ID (32 hex digits), origin (allocated, identified, mock).
// The `end N` line (N entries) makes a truncated file an error. Saving writes FILE.tmp in the
// same directory, fsyncs it, renames it over FILE and fsyncs the directory: FILE is always
// either the old or the new table. A file that does not parse is never silently replaced:
// load() throws and the allocator does not start.
//
// Not RT-safe (files). Not thread safe; one owner.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include "can/dronecan/node_id_allocator.hpp"

namespace adrc::can {

// A table file that cannot be read or does not parse: the message names the file, the line and
// what is wrong, and what to do.
class AllocationFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class FileAllocationStore final : public dronecan::AllocationStore {
 public:
  explicit FileAllocationStore(std::string path);
  ~FileAllocationStore() override;
  FileAllocationStore(const FileAllocationStore&) = delete;
  FileAllocationStore& operator=(const FileAllocationStore&) = delete;

  // Takes an exclusive lock (flock on FILE.lock) for as long as the store lives, so that two
  // allocation servers never write one table. Throws AllocationFileError when another process
  // holds it, or the lock file cannot be created.
  void lock();

  // The table in the file; empty when the file does not exist. Throws AllocationFileError.
  dronecan::AllocationTable load() const;

  bool save(const dronecan::AllocationTable& table) noexcept override;
  std::string_view error() const noexcept override { return error_; }
  const std::string& path() const noexcept { return path_; }

  // The file's text for a table, and its parser (`name` is used in error messages). Pure.
  static std::string format(const dronecan::AllocationTable& table);
  static dronecan::AllocationTable parse(std::string_view text, std::string_view name);

 private:
  std::string path_;
  std::string error_;
  int lock_fd_ = -1;
};

}  // namespace adrc::can
