// Members of an ensemble from --grid or --samples (ensemble_members.hpp).
#include "ensemble_members.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "runner_text.hpp"

namespace tfem::runner {

namespace {

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const auto at = text.find(separator, start);
    parts.push_back(text.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return parts;
    start = at + 1;
  }
}

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\v\f");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r\v\f") - first + 1);
}

void check_unique(const std::vector<value_slot>& columns, const std::string& where) {
  for (std::size_t i = 0; i < columns.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (columns[i].name == columns[j].name) throw std::runtime_error(where + ": " + columns[i].name + " is given twice");
}

}  // namespace

ensemble_members members_from_grid(const std::string& text, const scheme_description& d) {
  const std::string example = (d.state_names.empty() ? std::string("q") : d.state_names[0]) + "=-1:1:20";
  std::vector<swept_value> axes;
  std::size_t count = 1;
  for (const auto& part : split(text, ',')) {
    axes.push_back(parse_swept_value("--grid", trimmed(part), d, example));
    count *= axes.back().values.size();  // each factor <= 1e6: checked before it can overflow
    if (count > max_ensemble_members)
      throw std::runtime_error("--grid: more than " + std::to_string(max_ensemble_members) +
                               " members (the product of the COUNTs) in '" + text + "'");
  }
  ensemble_members m;
  for (const auto& a : axes) m.columns.push_back(a);
  check_unique(m.columns, "--grid");
  m.values.reserve(count * axes.size());
  std::vector<std::size_t> at(axes.size(), 0);  // an odometer, the last axis fastest
  for (std::size_t member = 0; member < count; ++member) {
    for (std::size_t c = 0; c < axes.size(); ++c) m.values.push_back(axes[c].values[at[c]]);
    for (std::size_t c = axes.size(); c-- > 0;) {
      if (++at[c] < axes[c].values.size()) break;
      at[c] = 0;
    }
  }
  return m;
}

ensemble_members members_from_samples(const std::string& path, const scheme_description& d) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("--samples " + path + ": cannot open: " + std::strerror(errno));
  ensemble_members m;
  bool header = true;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string text = trimmed(line);
    if (text.empty() || text[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(number);
    const auto cells = split(text, ',');
    if (header) {
      for (const auto& cell : cells) {
        const std::string name = trimmed(cell);
        if (name.empty()) throw std::runtime_error(where + ": an empty column name in the header");
        m.columns.push_back(find_value_slot(name, d, where + ": column"));
      }
      check_unique(m.columns, where);
      header = false;
      continue;
    }
    if (cells.size() != m.columns.size())
      throw std::runtime_error(where + ": expected " + std::to_string(m.columns.size()) + " values (" +
                               std::to_string(m.columns.size()) + " columns in the header), got " +
                               std::to_string(cells.size()));
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string cell = trimmed(cells[c]);
      double value = 0.0;
      if (!parse_double(cell, value))
        throw std::runtime_error(where + ": column " + m.columns[c].name + ": not a number: '" + cell + "'");
      m.values.push_back(value);
    }
    if (m.size() > max_ensemble_members)
      throw std::runtime_error(where + ": more than " + std::to_string(max_ensemble_members) + " members");
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  if (header) throw std::runtime_error("--samples " + path + ": no header row (the names of the columns)");
  if (m.size() == 0) throw std::runtime_error("--samples " + path + ": no members (a header but no rows)");
  return m;
}

}  // namespace tfem::runner
