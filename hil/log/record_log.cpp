#include "hil/log/record_log.hpp"

#include <cerrno>
#include <cstring>

#include "common/errno_text.hpp"

namespace adrc::hil {

TextFile::TextFile(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "wb")) {
  if (file_ == nullptr) {
    throw std::runtime_error(path + ": cannot create: " + errno_text(errno));
  }
}

TextFile::~TextFile() {
  if (file_ != nullptr) std::fclose(file_);
}

void TextFile::write(const std::string& text) {
  if (file_ == nullptr) throw std::runtime_error(path_ + ": write after close");
  if (!text.empty() && std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
    throw std::runtime_error(path_ + ": write failed: " + errno_text(errno));
  }
}

void TextFile::flush() {
  if (file_ != nullptr && std::fflush(file_) != 0) {
    throw std::runtime_error(path_ + ": write failed: " + errno_text(errno));
  }
}

void TextFile::close() {
  if (file_ == nullptr) return;
  std::FILE* f = file_;
  file_ = nullptr;
  if (std::fclose(f) != 0) throw std::runtime_error(path_ + ": write failed on close");
}

}  // namespace adrc::hil
