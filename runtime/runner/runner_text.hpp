// Numbers and names as the runner library reads and writes them: shared by the single run
// (runner_main.cpp) and the ensemble (ensemble*.cpp). Not part of the per-scheme compile.
#pragma once
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <system_error>
#include <vector>

namespace tfem::runner {

// Below this |H0| the energy error is reported in absolute terms only: a relative error
// against an H0 that is zero up to rounding says nothing (the pendulum released from the
// horizontal has H0 = -m g l cos(pi/2), about 6e-16), and no warning can judge it.
constexpr double tiny_energy = 1e-12;

// Whole of `text` as a double (locale-independent); false if it is not exactly one number.
inline bool parse_double(const std::string& text, double& value) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  const auto [end, ec] = std::from_chars(first, last, value);
  return ec == std::errc() && end == last && first != last;
}

// %.17g: round-trips a double.
inline std::string format_g(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

// %g: for messages (any NaN as "nan", not glibc's "-nan" for a negative one).
inline std::string text_g(double x) {
  if (std::isnan(x)) return "nan";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", x);
  return buffer;
}

inline std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

}  // namespace tfem::runner
