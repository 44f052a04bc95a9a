// One row of a run log: what the controller and the plant did in one control period, and its CSV
// form. The CSV has a header row naming every column with its unit ("w_e_B.x[rad/s]"); numbers
// are written with 9 significant digits, the text of the C format %.9g without its locale
// (sim/format_g9.hpp: the bytes of std::to_chars(..., general, 9)), so the same run gives the same
// bytes. docs/scenarios.md lists the columns.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "sim/format_g9.hpp"

namespace adrc::sim {

struct LogRow {
  double t_s = 0.0;                                          // controller time k T [s]
  Eigen::Vector4d q_WB = Eigen::Vector4d(1, 0, 0, 0);        // true attitude (plant)
  Eigen::Vector4d q_WD = Eigen::Vector4d(1, 0, 0, 0);        // desired attitude
  Eigen::Vector4d q_DB = Eigen::Vector4d(1, 0, 0, 0);        // q~ of eq (3), as the law used it
  Eigen::Vector3d w_WB_B = Eigen::Vector3d::Zero();          // true body rate [rad/s]
  Eigen::Vector3d w_d_D = Eigen::Vector3d::Zero();           // desired rate [rad/s]
  Eigen::Vector3d w_e_B = Eigen::Vector3d::Zero();           // w_e of eq (5), as the law used it
  Eigen::Vector3d gamma_B_Nm = Eigen::Vector3d::Zero();      // Gamma, law output (eq 10)
  Eigen::Vector3d gamma_act_B_Nm = Eigen::Vector3d::Zero();  // what the actuators apply now
  Eigen::Vector3d tau_ext_B_Nm = Eigen::Vector3d::Zero();    // external: disturbances + gyroscopic
  Eigen::Vector3d xi_B_Nm = Eigen::Vector3d::Zero();         // true lumped disturbance (eq 7)
  Eigen::Vector3d xi_hat_B_Nm = Eigen::Vector3d::Zero();     // ESO estimate J eta1 (eq 8)
  std::array<int, 4> esc_raw{};                              // motor commands (esc mode; else 0)
  int status = 0;                                            // control::StepStatus as a number
};

inline constexpr int kLogRowDoubles = 1 + 3 * 4 + 8 * 3;  // t, three quaternions, eight vectors
inline constexpr int kLogRowInts = 4 + 1;                 // esc_raw, status
// Longest row: every number at its longest, a separator or the newline after each.
inline constexpr std::size_t kMaxCsvRowChars =
    kLogRowDoubles * (kMaxG9Chars + 1) + kLogRowInts * (11 + 1);

// The header line (ends with '\n'). Not RT-safe.
const std::string& csv_header();
// Writes one row (ends with '\n', no NUL) at `out`, which has kMaxCsvRowChars of room; returns
// the end. RT-safe: noexcept, no allocation.
char* format_csv_row(const LogRow& row, char* out) noexcept;
// Appends one row (ends with '\n'). Allocates only if `out` must grow. Not RT-safe.
void append_csv_row(const LogRow& row, std::string& out);

// Writes a CSV log file: the header at construction, then rows, buffered. Move-only.
class CsvLogWriter {
 public:
  // Creates or truncates `path`; throws std::runtime_error naming it if it cannot.
  explicit CsvLogWriter(const std::string& path);
  CsvLogWriter(CsvLogWriter&&) noexcept = default;
  CsvLogWriter& operator=(CsvLogWriter&&) noexcept = default;
  ~CsvLogWriter();

  void write(const LogRow& row);
  // Flushes and closes; throws std::runtime_error on a write error. Called by the destructor
  // (which swallows errors) if not before.
  void close();

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const noexcept { std::fclose(f); }
  };
  void flush();
  std::string path_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::unique_ptr<char[]> buffer_;  // kFlushBytes + one row; rows are formatted in place
  std::size_t size_ = 0;
};

}  // namespace adrc::sim
