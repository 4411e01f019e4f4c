// A value a run can vary without recompiling, named as in the model file: a parameter, else
// a state variable's initial value; and NAME=FROM:TO:COUNT, COUNT equally spaced values of
// one (--scan, and each axis of the ensemble's --grid).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "runner_text.hpp"
#include "scheme_runner.hpp"

namespace tfem::runner {

struct value_slot {
  std::string name;
  bool parameter = true;  // else a state variable's initial value
  std::size_t index = 0;  // in parameter_names or state_names
};

// `where` starts the error message (an option, or a file and its column).
inline value_slot find_value_slot(const std::string& name, const scheme_description& d, const std::string& where) {
  value_slot s;
  s.name = name;
  auto in = [&](const std::vector<std::string>& names) { return std::find(names.begin(), names.end(), name); };
  if (const auto it = in(d.parameter_names); it != d.parameter_names.end()) {
    s.index = std::size_t(it - d.parameter_names.begin());
  } else if (const auto st = in(d.state_names); st != d.state_names.end()) {
    s.parameter = false;
    s.index = std::size_t(st - d.state_names.begin());
  } else {
    throw std::runtime_error(where + ": '" + name + "' is neither a parameter (" + join_names(d.parameter_names) +
                             ") nor a state variable (" + join_names(d.state_names) + ")");
  }
  return s;
}

struct swept_value : value_slot {
  std::vector<double> values;
};

// NAME=FROM:TO:COUNT: COUNT values from FROM to TO (both included, TO exactly), 1 <= COUNT <= 1e6.
inline swept_value parse_swept_value(const std::string& option, const std::string& text, const scheme_description& d,
                                     const std::string& example) {
  const std::string usage = option + ": expected NAME=FROM:TO:COUNT (e.g. " + example + "), got '" + text + "'";
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw std::runtime_error(usage);
  const std::string range = text.substr(eq + 1);
  const auto a = range.find(':');
  const auto b = a == std::string::npos ? a : range.find(':', a + 1);
  if (b == std::string::npos || range.find(':', b + 1) != std::string::npos) throw std::runtime_error(usage);
  double from = NAN, to = NAN, count = NAN;
  if (!parse_double(range.substr(0, a), from) || !parse_double(range.substr(a + 1, b - a - 1), to) ||
      !parse_double(range.substr(b + 1), count) || !std::isfinite(from) || !std::isfinite(to))
    throw std::runtime_error(usage);
  if (!(count >= 1 && count <= 1e6 && count == std::floor(count)))
    throw std::runtime_error(option + ": COUNT must be a whole number from 1 to 1000000, got '" + range.substr(b + 1) +
                             "' in '" + text + "'");
  swept_value s;
  static_cast<value_slot&>(s) = find_value_slot(text.substr(0, eq), d, option);
  const auto n = static_cast<std::size_t>(count);
  for (std::size_t i = 0; i < n; ++i)
    s.values.push_back(n == 1 ? from : from + (to - from) * double(i) / double(n - 1));
  if (n > 1) s.values.back() = to;
  return s;
}

}  // namespace tfem::runner
