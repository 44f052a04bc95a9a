// CSV of the records (hil/log/csv.hpp): the header names every column with its unit, a row reads back
// to the same record (9 significant digits for doubles, integers exact), columns are taken by
// name, and malformed logs are rejected naming the file, row and column.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hil/log/csv.hpp"

namespace adrc::hil {
namespace {

double round9(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return std::strtod(buf, nullptr);
}

// Fills every field of a record with a random value of its type.
template <class R>
R random_record(std::mt19937_64& rng) {
  R r{};
  std::uniform_real_distribution<double> real(-1e3, 1e3);
  visit_fields(r, [&](const char*, const char*, auto& field) {
    const auto fill = [&](auto& v) {
      using T = std::remove_cvref_t<decltype(v)>;
      if constexpr (std::is_same_v<T, bool>) {
        v = (rng() & 1) != 0;
      } else if constexpr (std::is_floating_point_v<T>) {
        v = real(rng) * std::pow(10.0, static_cast<int>(rng() % 12) - 8);
      } else {
        v = static_cast<T>(rng());
      }
    };
    if constexpr (csv_detail::is_std_array<std::remove_cvref_t<decltype(field)>>::value) {
      for (auto& v : field) fill(v);
    } else {
      fill(field);
    }
  });
  return r;
}

template <class R>
void expect_round_trip() {
  std::mt19937_64 rng(3);
  std::vector<R> in;
  std::string text = csv_header<R>();
  for (int i = 0; i < 200; ++i) {
    in.push_back(random_record<R>(rng));
    append_csv_row(in.back(), text);
  }
  const std::vector<R> out = read_records<R>(CsvTable::parse(text, "mem"));
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    // Compare field by field through the same visitor.
    std::vector<double> a, b;
    std::vector<long double> ia, ib;
    const auto collect = [](const R& r, std::vector<double>& d, std::vector<long double>& n) {
      visit_fields(r, [&](const char*, const char*, const auto& field) {
        const auto put = [&](const auto& v) {
          using T = std::remove_cvref_t<decltype(v)>;
          if constexpr (std::is_floating_point_v<T>) {
            d.push_back(v);
          } else {
            n.push_back(static_cast<long double>(v));
          }
        };
        if constexpr (csv_detail::is_std_array<std::remove_cvref_t<decltype(field)>>::value) {
          for (const auto& v : field) put(v);
        } else {
          put(field);
        }
      });
    };
    collect(in[i], a, ia);
    collect(out[i], b, ib);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(round9(a[k]), b[k]) << i << " " << k;
    ASSERT_EQ(ia, ib) << i;  // integers (incl. 64-bit time stamps) exact
  }
}

TEST(Csv, ControllerRecordsRoundTrip) {
  expect_round_trip<ControllerRecord>();
}
TEST(Csv, PlantRecordsRoundTrip) {
  expect_round_trip<PlantRecord>();
}

TEST(Csv, HeaderNamesColumnsWithUnitsLikeTheSimulationLog) {
  const std::string h = csv_header<ControllerRecord>();
  for (const char* col :
       {"q_DB.w[1]", "q_DB.z[1]", "w_e_B.x[rad/s]", "xi_hat_B.z[N m]", "gamma_B.y[N m]",
        "esc_raw.3[1]", "rx_kernel_realtime[ns]", "sent[ns]", "failsafe[1]"}) {
    EXPECT_NE(h.find(std::string(",") + col), std::string::npos) << col;
  }
  const std::string p = csv_header<PlantRecord>();
  for (const char* col : {"q_WB.w[1]", "dw_WB_B.z[rad/s^2]", "tau_ext_B.x[N m]", "xi_B.y[N m]",
                          "motor_speed.0[rad/s]", "esc_applied.2[1]"}) {
    EXPECT_NE(p.find(col), std::string::npos) << col;
  }
  EXPECT_EQ(h.back(), '\n');
}

TEST(Csv, ColumnsAreTakenByNameWhateverTheirOrder) {
  std::string text = csv_header<PlantRecord>();
  PlantRecord r{};
  r.step = 42;
  r.xi_B = {1.5, -2.5, 3.5};
  append_csv_row(r, text);
  // Move the first column to the end.
  std::string header = text.substr(0, text.find('\n'));
  std::string row = text.substr(text.find('\n') + 1);
  row.pop_back();
  const auto rotate = [](const std::string& line) {
    const std::size_t c = line.find(',');
    return line.substr(c + 1) + "," + line.substr(0, c);
  };
  const std::string moved = rotate(header) + ",extra[1]\n" + rotate(row) + ",7\n";
  const auto out = read_records<PlantRecord>(CsvTable::parse(moved, "mem"));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].step, 42u);
  EXPECT_EQ(out[0].xi_B[1], -2.5);
}

TEST(Csv, RejectsMissingColumnsWrongCellCountsAndNonNumbers) {
  const std::string good = csv_header<PlantRecord>();
  PlantRecord r{};
  std::string row;
  append_csv_row(r, row);
  // A missing column.
  std::string no_xi = good;
  no_xi.replace(no_xi.find("xi_B.y[N m]"), 11, "xi_B.q[N m]");
  try {
    read_records<PlantRecord>(CsvTable::parse(no_xi + row, "a.csv"));
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("a.csv: no column xi_B.y[N m]"), std::string::npos)
        << e.what();
  }
  // A short row.
  EXPECT_THROW(CsvTable::parse(good + "1,2,3\n", "b.csv"), std::invalid_argument);
  // Not a number.
  std::string bad = row;
  bad.replace(0, 1, "x");
  try {
    read_records<PlantRecord>(CsvTable::parse(good + bad, "c.csv"));
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("c.csv row 2 step"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CsvTable::parse("", "d.csv"), std::runtime_error);
  EXPECT_THROW(CsvTable::read("/nonexistent/e.csv"), std::runtime_error);
}

}  // namespace
}  // namespace adrc::hil
