// The CSV log: one header column per value with its unit, %.9g numbers whatever the locale,
// rows that read back, the writer's errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <clocale>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <sstream>

#include "sim/log_row.hpp"
#include "sim_test_support.hpp"

namespace adrc::sim {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) out.push_back(cell);
  return out;
}

LogRow sample_row(double x) {
  LogRow r;
  r.t_s = 12.345;
  r.q_WB = Eigen::Vector4d(0.9, x, -x, 1e-12);
  r.q_DB = Eigen::Vector4d(1.0, -0.0, 3e-300, -2.5e-7);
  r.w_WB_B = Eigen::Vector3d(x * 1e3, -x, 1.0 / 3.0);
  r.gamma_B_Nm = Eigen::Vector3d(9.6e-3, -4.6e-3, 123456789.123);
  r.xi_hat_B_Nm = Eigen::Vector3d(std::nan(""), INFINITY, -INFINITY);
  r.esc_raw = {0, 8191, 4096, 17};
  r.status = 2;
  return r;
}

TEST(LogRow, HeaderNamesEveryColumnWithAUnit) {
  const std::string& h = csv_header();
  ASSERT_EQ(h.back(), '\n');
  const std::vector<std::string> cols = split(h.substr(0, h.size() - 1));
  EXPECT_EQ(cols.size(), 1u + 3 * 4 + 8 * 3 + 4 + 1);
  std::set<std::string> names;
  for (const std::string& c : cols) {
    EXPECT_THAT(c, ::testing::MatchesRegex(R"([A-Za-z_]+(\.[a-z0-9])?\[[^]]+\])")) << c;
    names.insert(c);
  }
  EXPECT_EQ(names.size(), cols.size());  // no name twice
  EXPECT_EQ(cols.front(), "t[s]");
  EXPECT_THAT(cols, ::testing::Contains("w_e_B.z[rad/s]"));
  EXPECT_THAT(cols, ::testing::Contains("xi_hat_B.x[N m]"));
  EXPECT_THAT(cols, ::testing::Contains("q_DB.w[1]"));
}

TEST(LogRow, NumbersArePrintfG9InEveryLocaleAndReadBack) {
  for (const char* locale : {"C", "de_DE.UTF-8", "fr_FR.UTF-8"}) {
    // A comma-decimal locale (where installed) must not change a byte.
    std::setlocale(LC_ALL, locale);
    for (double x : {0.0, 1.0, -2.5, 1e-5, 0.1234567891234, -7.77e22, 5e-324}) {
      std::string line;
      append_csv_row(sample_row(x), line);
      ASSERT_EQ(line.back(), '\n');
      const std::vector<std::string> cells = split(line.substr(0, line.size() - 1));
      ASSERT_EQ(cells.size(), split(csv_header()).size()) << line;
      std::setlocale(LC_ALL, "C");
      char expect[64];
      std::snprintf(expect, sizeof expect, "%.9g", x);
      EXPECT_EQ(cells[2], expect) << locale;  // q_WB.x
      EXPECT_EQ(cells[0], "12.345");
      EXPECT_EQ(cells[10], "-0");
      EXPECT_EQ(cells[11], "3e-300");
      // Reads back to 9 significant digits.
      EXPECT_NEAR(std::strtod(cells[14].c_str(), nullptr), -x, 1e-8 * std::abs(x));
      EXPECT_EQ(cells[15], "0.333333333");
      EXPECT_EQ(cells[24], "123456789");  // gamma_B.z
      EXPECT_EQ(cells[34], "nan");
      EXPECT_EQ(cells[35], "inf");
      EXPECT_EQ(cells[36], "-inf");
      EXPECT_EQ(cells[37], "0");
      EXPECT_EQ(cells[38], "8191");
      EXPECT_EQ(cells[41], "2");
      std::setlocale(LC_ALL, locale);
    }
  }
  std::setlocale(LC_ALL, "C");
}

TEST(LogRow, TheLongestRowFitsItsBoundExactly) {
  // Every number at its longest: "-2.22507386e-308" and "-2147483648".
  LogRow r;
  const double d = -std::numeric_limits<double>::min();
  r.t_s = d;
  for (Eigen::Vector4d* q : {&r.q_WB, &r.q_WD, &r.q_DB}) q->setConstant(d);
  for (Eigen::Vector3d* v : {&r.w_WB_B, &r.w_d_D, &r.w_e_B, &r.gamma_B_Nm, &r.gamma_act_B_Nm,
                             &r.tau_ext_B_Nm, &r.xi_B_Nm, &r.xi_hat_B_Nm}) {
    v->setConstant(d);
  }
  r.esc_raw.fill(std::numeric_limits<int>::min());
  r.status = std::numeric_limits<int>::min();
  std::string line;
  append_csv_row(r, line);
  EXPECT_EQ(line.size(), kMaxCsvRowChars);
  EXPECT_EQ(line.substr(0, 17), "-2.22507386e-308,");
  EXPECT_EQ(split(line).size(), static_cast<std::size_t>(kLogRowDoubles + kLogRowInts));
}

TEST(LogRow, WriterWritesTheHeaderAndEveryRow) {
  const test::ScratchDir dir("log");
  const std::string path = (dir / "log.csv").string();
  {
    CsvLogWriter w(path);
    for (int k = 0; k < 20000; ++k) w.write(sample_row(k));  // past the 1 MiB buffer
    w.close();
  }
  const std::string text = test::read_file(path);
  EXPECT_EQ(text.rfind(csv_header(), 0), 0u);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 20001);
  std::string first;
  append_csv_row(sample_row(0), first);
  EXPECT_EQ(text.substr(csv_header().size(), first.size()), first);
}

TEST(LogRow, WriterNamesAPathItCannotCreate) {
  try {
    CsvLogWriter w("/nonexistent-dir/log.csv");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("/nonexistent-dir/log.csv: cannot create"));
  }
}

}  // namespace
}  // namespace adrc::sim
