#include "hil/log/csv.hpp"

#include <fstream>
#include <sstream>

namespace adrc::hil {

namespace {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      cells.push_back(line.substr(start));
      return cells;
    }
    cells.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

}  // namespace

CsvTable CsvTable::read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read the log");
  std::ostringstream s;
  s << in.rdbuf();
  return parse(s.str(), path);
}

CsvTable CsvTable::parse(std::string text, const std::string& source) {
  CsvTable t;
  t.source_ = source;
  t.text_ = std::move(text);
  std::string_view all(t.text_);
  std::size_t pos = 0;
  bool header = true;
  while (pos < all.size()) {
    std::size_t eol = all.find('\n', pos);
    if (eol == std::string_view::npos) eol = all.size();
    std::string_view line = all.substr(pos, eol - pos);
    pos = eol + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    if (header) {
      for (std::string_view c : split(line)) {
        t.index_.emplace(std::string(c), t.header_.size());
        t.header_.emplace_back(c);
      }
      header = false;
      continue;
    }
    const std::vector<std::string_view> cells = split(line);
    if (cells.size() != t.header_.size()) {
      throw std::invalid_argument(source + " row " + std::to_string(t.rows() + 2) + ": " +
                                  std::to_string(cells.size()) + " cells, the header has " +
                                  std::to_string(t.header_.size()));
    }
    for (std::string_view c : cells) {
      t.cells_.emplace_back(static_cast<std::size_t>(c.data() - all.data()), c.size());
    }
  }
  if (header) throw std::runtime_error(source + ": empty log (no header row)");
  return t;
}

long CsvTable::column(const std::string& name) const noexcept {
  const auto it = index_.find(name);
  return it == index_.end() ? -1 : static_cast<long>(it->second);
}

std::string_view CsvTable::cell(std::size_t row, std::size_t col) const {
  if (col >= header_.size() || row >= rows()) throw std::out_of_range(source_ + ": no such cell");
  const auto [offset, length] = cells_[row * header_.size() + col];
  return std::string_view(text_).substr(offset, length);
}

}  // namespace adrc::hil
