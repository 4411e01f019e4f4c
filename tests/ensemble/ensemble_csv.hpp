// ensemble.csv as the tests read it: lines into fields (RFC 4180 quoting), rows as maps
// from the header's names to the cells.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../support/command.hpp"

namespace tfem_test {

// One CSV line into fields; a field in double quotes may hold commas ("" is a quote).
inline std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      out.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

using row = std::map<std::string, std::string>;
inline std::vector<row> read_rows(const std::string& path) {
  std::istringstream in(read_file(path));
  std::string line;
  std::getline(in, line);
  const auto header = fields(line);
  std::vector<row> rows;
  while (std::getline(in, line)) {
    const auto cells = fields(line);
    EXPECT_EQ(cells.size(), header.size()) << line;
    row r;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) r[header[i]] = cells[i];
    rows.push_back(r);
  }
  return rows;
}

inline double number(const row& r, const std::string& column) {
  const auto it = r.find(column);
  if (it == r.end() || it->second.empty()) return NAN;
  return std::stod(it->second);
}

}  // namespace tfem_test
