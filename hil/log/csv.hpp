// CSV form of the records (hil/node/records.hpp): a header row naming every column with its unit
// ("w_e_B.x[rad/s]", as sim/log_row), then one row per record. Doubles are written with
// std::to_chars, 9 significant digits (%.9g, no locale), integers exactly, booleans as 0/1, so
// the same record gives the same bytes. The reader takes the columns by name, so a log with
// extra or reordered columns still reads. Not RT-safe (strings): the log threads and the tools
// use it.
#pragma once

#include <array>
#include <charconv>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "hil/node/records.hpp"

namespace adrc::hil {

namespace csv_detail {

template <class T>
struct is_std_array : std::false_type {};
template <class T, std::size_t N>
struct is_std_array<std::array<T, N>> : std::true_type {};

// Component suffixes of an array column: quaternions w x y z, vectors x y z, else 0 1 2 ...
inline std::string component(std::string_view name, std::size_t n, std::size_t i) {
  static constexpr const char* kQuat[] = {"w", "x", "y", "z"};
  static constexpr const char* kVec[] = {"x", "y", "z"};
  std::string s(name);
  s += '.';
  if (n == 4 && name.substr(0, 2) == "q_") {
    s += kQuat[i];
  } else if (n == 3) {
    s += kVec[i];
  } else {
    s += std::to_string(i);
  }
  return s;
}

inline void put_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 9);
  out.append(buf, r.ptr);
}

template <class T>
requires std::is_integral_v<T>
void put_number(std::string& out, T v) {
  char buf[24];
  if constexpr (std::is_same_v<T, bool>) {
    out.push_back(v ? '1' : '0');
  } else {
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
  }
}

template <class T>
void parse_number(std::string_view cell, T& out, const std::string& column) {
  const char* end = cell.data() + cell.size();
  if constexpr (std::is_same_v<T, bool>) {
    if (cell == "1" || cell == "0") {
      out = cell == "1";
      return;
    }
  } else if constexpr (std::is_floating_point_v<T>) {
    if (cell == "nan" || cell == "-nan") {
      out = std::numeric_limits<T>::quiet_NaN();
      return;
    }
    const auto r = std::from_chars(cell.data(), end, out);
    if (r.ec == std::errc() && r.ptr == end) return;
  } else {
    const auto r = std::from_chars(cell.data(), end, out);
    if (r.ec == std::errc() && r.ptr == end) return;
  }
  throw std::invalid_argument("column " + column + ": '" + std::string(cell) +
                              "' is not a number of the column's type");
}

}  // namespace csv_detail

// The header line of R's CSV (ends with '\n').
template <class R>
std::string csv_header() {
  std::string h;
  R r{};
  visit_fields(r, [&](const char* name, const char* unit, const auto& field) {
    using F = std::remove_cvref_t<decltype(field)>;
    const auto col = [&](const std::string& n) {
      if (!h.empty()) h += ',';
      h += n + "[" + unit + "]";
    };
    if constexpr (csv_detail::is_std_array<F>::value) {
      for (std::size_t i = 0; i < field.size(); ++i)
        col(csv_detail::component(name, field.size(), i));
    } else {
      col(name);
    }
  });
  h += '\n';
  return h;
}

// Appends one row of r (ends with '\n'). Allocates only if `out` must grow.
template <class R>
void append_csv_row(const R& r, std::string& out) {
  bool first = true;
  visit_fields(r, [&](const char*, const char*, const auto& field) {
    using F = std::remove_cvref_t<decltype(field)>;
    const auto put = [&](const auto& v) {
      if (!first) out.push_back(',');
      first = false;
      csv_detail::put_number(out, v);
    };
    if constexpr (csv_detail::is_std_array<F>::value) {
      for (const auto& v : field) put(v);
    } else {
      put(field);
    }
  });
  out.push_back('\n');
}

// A CSV file read into memory: the header's column names (with units) and the rows' cells.
class CsvTable {
 public:
  // Throws std::runtime_error naming the file if it cannot be read or has no header.
  static CsvTable read(const std::string& path);
  // From text; `source` names it in messages.
  static CsvTable parse(std::string text, const std::string& source);

  std::size_t rows() const noexcept { return header_.empty() ? 0 : cells_.size() / header_.size(); }
  // Index of the column `name` (with its unit, as in the header); -1 if absent.
  long column(const std::string& name) const noexcept;
  std::string_view cell(std::size_t row, std::size_t col) const;
  const std::string& source() const noexcept { return source_; }

 private:
  std::string source_;
  std::string text_;
  std::vector<std::string> header_;
  std::unordered_map<std::string, std::size_t> index_;
  std::vector<std::pair<std::size_t, std::size_t>> cells_;  // (offset, length) in text_, by row
};

// Every row of `table` as an R, columns taken by name. Throws std::invalid_argument naming the
// file, the row and the column when a column is missing or a cell is not a number.
template <class R>
std::vector<R> read_records(const CsvTable& table) {
  // Column index of every field component, in visit order.
  std::vector<std::size_t> cols;
  {
    R r{};
    visit_fields(r, [&](const char* name, const char* unit, const auto& field) {
      using F = std::remove_cvref_t<decltype(field)>;
      const auto need = [&](const std::string& n) {
        const std::string key = n + "[" + unit + "]";
        const long c = table.column(key);
        if (c < 0) throw std::invalid_argument(table.source() + ": no column " + key);
        cols.push_back(static_cast<std::size_t>(c));
      };
      if constexpr (csv_detail::is_std_array<F>::value) {
        for (std::size_t i = 0; i < field.size(); ++i)
          need(csv_detail::component(name, field.size(), i));
      } else {
        need(name);
      }
    });
  }
  std::vector<R> out(table.rows());
  for (std::size_t row = 0; row < table.rows(); ++row) {
    std::size_t k = 0;
    visit_fields(out[row], [&](const char* name, const char*, auto& field) {
      using F = std::remove_cvref_t<decltype(field)>;
      const auto take = [&](auto& v) {
        const std::size_t c = cols[k++];
        csv_detail::parse_number(table.cell(row, c), v,
                                 table.source() + " row " + std::to_string(row + 2) + " " + name);
      };
      if constexpr (csv_detail::is_std_array<F>::value) {
        for (auto& v : field) take(v);
      } else {
        take(field);
      }
    });
  }
  return out;
}

}  // namespace adrc::hil
