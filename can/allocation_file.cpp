#include "can/allocation_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

namespace adrc::can {
namespace {

namespace dc = dronecan;

constexpr std::string_view kHeader = "adrc-hil-dna-table 1";

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

std::optional<unsigned> parse_uint(std::string_view s) {
  unsigned v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<dc::AllocationEntry::Origin> parse_origin(std::string_view s) {
  for (auto o : {dc::AllocationEntry::Origin::allocated, dc::AllocationEntry::Origin::identified,
                 dc::AllocationEntry::Origin::mock}) {
    if (s == dc::to_string(o)) return o;
  }
  return std::nullopt;
}

[[noreturn]] void fail(std::string_view name, std::size_t line, const std::string& what) {
  throw AllocationFileError(std::string(name) + ":" + std::to_string(line) + ": " + what +
                            ". The allocation table is corrupt; fix the line, or move the file "
                            "away to start an empty table (nodes may then get other IDs)");
}

}  // namespace

FileAllocationStore::FileAllocationStore(std::string path) : path_(std::move(path)) {}

FileAllocationStore::~FileAllocationStore() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock
}

void FileAllocationStore::lock() {
  if (lock_fd_ >= 0) return;
  const std::string lock_path = path_ + ".lock";
  const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw AllocationFileError("cannot create the lock file " + lock_path + ": " +
                              std::strerror(errno));
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EWOULDBLOCK) {
      throw AllocationFileError("the allocation table " + path_ +
                                " is in use by another allocation server (" + lock_path +
                                " is locked); two allocators must not share a table");
    }
    throw AllocationFileError("cannot lock " + lock_path + ": " + std::strerror(err));
  }
  lock_fd_ = fd;
}

std::string FileAllocationStore::format(const dc::AllocationTable& table) {
  std::string text =
      "# adrc-hil DroneCAN node-ID allocation table (hil-can dna, docs/protocol.md).\n"
      "# node_id unique_id origin (allocated | identified | mock)\n";
  text += kHeader;
  text += '\n';
  for (const dc::AllocationEntry& e : table.entries()) {
    char uid[33];
    dc::format_unique_id(e.unique_id, uid);
    text += std::to_string(e.node_id) + " " + uid + " " + dc::to_string(e.origin) + "\n";
  }
  text += "end " + std::to_string(table.size()) + "\n";
  return text;
}

dc::AllocationTable FileAllocationStore::parse(std::string_view text, std::string_view name) {
  dc::AllocationTable table;
  bool header = false;
  bool ended = false;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view line = text.substr(pos, nl == std::string_view::npos ? text.size() - pos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() : nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::vector<std::string_view> w = split_words(line);
    if (w.empty() || w[0].front() == '#') continue;
    if (ended) fail(name, line_no, "text after the 'end' line");
    if (!header) {
      if (w.size() != 2 || w[0] != "adrc-hil-dna-table") {
        fail(name, line_no, "expected the header '" + std::string(kHeader) + "'");
      }
      if (w[1] != "1") fail(name, line_no, "unsupported table version " + std::string(w[1]));
      header = true;
      continue;
    }
    if (w[0] == "end") {
      const auto n = w.size() == 2 ? parse_uint(w[1]) : std::nullopt;
      if (!n) fail(name, line_no, "expected 'end N'");
      if (*n != table.size()) {
        fail(name, line_no,
             "'end " + std::to_string(*n) + "' but " + std::to_string(table.size()) +
                 " entries were read (a truncated or hand-edited file?)");
      }
      ended = true;
      continue;
    }
    if (w.size() != 3) fail(name, line_no, "expected 'NODE_ID UNIQUE_ID ORIGIN'");
    const auto id = parse_uint(w[0]);
    if (!id || *id < 1 || *id > dc::kMaxNodeId) {
      fail(name, line_no, "node ID '" + std::string(w[0]) + "' outside 1..127");
    }
    const auto uid = w[1].size() == 32 ? dc::parse_unique_id(w[1]) : std::nullopt;
    if (!uid) fail(name, line_no, "unique ID '" + std::string(w[1]) + "' is not 32 hex digits");
    const auto origin = parse_origin(w[2]);
    if (!origin) {
      fail(name, line_no,
           "origin '" + std::string(w[2]) + "' is not allocated, identified or mock");
    }
    const auto status = table.add({*uid, static_cast<std::uint8_t>(*id), *origin});
    if (status != dc::AllocationTable::AddStatus::ok) {
      fail(name, line_no, std::string(dc::to_string(status)) + " (node " + std::string(w[0]) + ")");
    }
  }
  if (!header) fail(name, line_no, "no header '" + std::string(kHeader) + "' (empty file?)");
  if (!ended) fail(name, line_no, "no 'end N' line (a truncated file?)");
  return table;
}

dc::AllocationTable FileAllocationStore::load() const {
  if (::access(path_.c_str(), F_OK) != 0 && errno == ENOENT) return {};
  std::ifstream in(path_, std::ios::binary);
  if (!in) {
    throw AllocationFileError("cannot read the allocation table " + path_ + ": " +
                              std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    throw AllocationFileError("cannot read the allocation table " + path_ + ": " +
                              std::strerror(errno));
  }
  return parse(text.str(), path_);
}

bool FileAllocationStore::save(const dc::AllocationTable& table) noexcept {
  try {
    const std::string text = format(table);
    const std::string tmp = path_ + ".tmp";
    const auto failed = [&](const std::string& what) {
      error_ = "cannot save the allocation table: " + what + ": " + std::strerror(errno);
      ::unlink(tmp.c_str());
      return false;
    };
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) return failed("cannot create " + tmp);
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        ::close(fd);
        return failed("cannot write " + tmp);
      }
      done += static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0) {
      ::close(fd);
      return failed("cannot fsync " + tmp);
    }
    if (::close(fd) != 0) return failed("cannot close " + tmp);
    if (::rename(tmp.c_str(), path_.c_str()) != 0) {
      return failed("cannot rename " + tmp + " to " + path_);
    }
    const std::size_t slash = path_.rfind('/');
    const std::string dir = slash == std::string::npos ? "." : path_.substr(0, slash + 1);
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
      (void)::fsync(dfd);  // the rename itself is durable once the directory is
      ::close(dfd);
    }
    error_.clear();
    return true;
  } catch (const std::exception& e) {
    error_ = std::string("cannot save the allocation table: ") + e.what();
    return false;
  }
}

}  // namespace adrc::can
