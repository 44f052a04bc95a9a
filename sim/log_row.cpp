#include "sim/log_row.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "common/errno_text.hpp"
#include "sim/format_g9.hpp"

namespace adrc::sim {

namespace {

constexpr std::size_t kFlushBytes = 1 << 20;
constexpr std::size_t kMaxIntChars = 11;  // "-2147483648"

std::string build_header() {
  std::string h = "t[s]";
  const auto quat = [&](const char* name) {
    for (const char* c : {"w", "x", "y", "z"}) h += std::string(",") + name + "." + c + "[1]";
  };
  const auto vec = [&](const char* name, const char* unit) {
    for (const char* c : {"x", "y", "z"}) h += std::string(",") + name + "." + c + "[" + unit + "]";
  };
  quat("q_WB");
  quat("q_WD");
  quat("q_DB");
  vec("w_WB_B", "rad/s");
  vec("w_d_D", "rad/s");
  vec("w_e_B", "rad/s");
  vec("gamma_B", "N m");
  vec("gamma_act_B", "N m");
  vec("tau_ext_B", "N m");
  vec("xi_B", "N m");
  vec("xi_hat_B", "N m");
  for (int i = 0; i < 4; ++i) h += ",esc_raw." + std::to_string(i) + "[1]";
  h += ",status[1]\n";
  return h;
}

char* put(char* out, double v) noexcept {
  *out++ = ',';
  return format_g9(out, v);
}

char* put(char* out, int v) noexcept {
  *out++ = ',';
  return std::to_chars(out, out + kMaxIntChars, v).ptr;
}

template <class V>
char* put_all(char* out, const V& v) noexcept {
  for (int i = 0; i < v.size(); ++i) out = put(out, v(i));
  return out;
}

}  // namespace

const std::string& csv_header() {
  static const std::string header = build_header();
  return header;
}

char* format_csv_row(const LogRow& r, char* out) noexcept {
  out = format_g9(out, r.t_s);  // no comma before the first column
  out = put_all(out, r.q_WB);
  out = put_all(out, r.q_WD);
  out = put_all(out, r.q_DB);
  out = put_all(out, r.w_WB_B);
  out = put_all(out, r.w_d_D);
  out = put_all(out, r.w_e_B);
  out = put_all(out, r.gamma_B_Nm);
  out = put_all(out, r.gamma_act_B_Nm);
  out = put_all(out, r.tau_ext_B_Nm);
  out = put_all(out, r.xi_B_Nm);
  out = put_all(out, r.xi_hat_B_Nm);
  for (int raw : r.esc_raw) out = put(out, raw);
  out = put(out, r.status);
  *out++ = '\n';
  return out;
}

void append_csv_row(const LogRow& row, std::string& out) {
  char line[kMaxCsvRowChars];
  out.append(line, format_csv_row(row, line));
}

CsvLogWriter::CsvLogWriter(const std::string& path)
    : path_(path),
      file_(std::fopen(path.c_str(), "wb")),
      buffer_(std::make_unique<char[]>(kFlushBytes + kMaxCsvRowChars)) {
  if (!file_) {
    throw std::runtime_error(path + ": cannot create the log file: " + errno_text(errno));
  }
  const std::string& h = csv_header();
  std::memcpy(buffer_.get(), h.data(), h.size());
  size_ = h.size();
}

CsvLogWriter::~CsvLogWriter() {
  try {
    close();
  } catch (const std::exception&) {
    // A destructor must not throw; close() explicitly to see the error.
  }
}

void CsvLogWriter::write(const LogRow& row) {
  size_ = static_cast<std::size_t>(format_csv_row(row, buffer_.get() + size_) - buffer_.get());
  if (size_ >= kFlushBytes) flush();
}

void CsvLogWriter::flush() {
  if (!file_ || size_ == 0) return;
  if (std::fwrite(buffer_.get(), 1, size_, file_.get()) != size_) {
    throw std::runtime_error(path_ + ": write failed");
  }
  size_ = 0;
}

void CsvLogWriter::close() {
  if (!file_) return;
  flush();
  std::FILE* f = file_.release();
  if (std::fclose(f) != 0) throw std::runtime_error(path_ + ": write failed on close");
}

}  // namespace adrc::sim
