#include "sim/log_row.hpp"

#include <cerrno>
#include <charconv>
#include <stdexcept>
#include <system_error>

#include "common/errno_text.hpp"

namespace adrc::sim {

namespace {

constexpr std::size_t kFlushBytes = 1 << 20;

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

void put(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 9);
  out.push_back(',');
  out.append(buf, r.ptr);
}

void put(std::string& out, int v) {
  char buf[16];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.push_back(',');
  out.append(buf, r.ptr);
}

template <class V>
void put_all(std::string& out, const V& v) {
  for (int i = 0; i < v.size(); ++i) put(out, v(i));
}

}  // namespace

const std::string& csv_header() {
  static const std::string header = build_header();
  return header;
}

void append_csv_row(const LogRow& r, std::string& out) {
  const std::size_t start = out.size();
  put(out, r.t_s);
  out.erase(start, 1);  // no comma before the first column
  put_all(out, r.q_WB);
  put_all(out, r.q_WD);
  put_all(out, r.q_DB);
  put_all(out, r.w_WB_B);
  put_all(out, r.w_d_D);
  put_all(out, r.w_e_B);
  put_all(out, r.gamma_B_Nm);
  put_all(out, r.gamma_act_B_Nm);
  put_all(out, r.tau_ext_B_Nm);
  put_all(out, r.xi_B_Nm);
  put_all(out, r.xi_hat_B_Nm);
  for (int raw : r.esc_raw) put(out, raw);
  put(out, r.status);
  out.push_back('\n');
}

CsvLogWriter::CsvLogWriter(const std::string& path)
    : path_(path), file_(std::fopen(path.c_str(), "wb")) {
  if (!file_) {
    throw std::runtime_error(path + ": cannot create the log file: " + errno_text(errno));
  }
  buffer_.reserve(kFlushBytes + 4096);
  buffer_ = csv_header();
}

CsvLogWriter::~CsvLogWriter() {
  try {
    close();
  } catch (const std::exception&) {
    // A destructor must not throw; close() explicitly to see the error.
  }
}

void CsvLogWriter::write(const LogRow& row) {
  append_csv_row(row, buffer_);
  if (buffer_.size() >= kFlushBytes) flush();
}

void CsvLogWriter::flush() {
  if (!file_ || buffer_.empty()) return;
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_.get()) != buffer_.size()) {
    throw std::runtime_error(path_ + ": write failed");
  }
  buffer_.clear();
}

void CsvLogWriter::close() {
  if (!file_) return;
  flush();
  std::FILE* f = file_.release();
  if (std::fclose(f) != 0) throw std::runtime_error(path_ + ": write failed on close");
}

}  // namespace adrc::sim
