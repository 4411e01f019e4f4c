// The members of an ensemble: which model values each member sets (parameters and initial
// values, named as in the model file) and the values, from a cartesian grid (--grid) or a
// CSV file with one member per row (--samples). Errors are std::runtime_error with one
// line naming the option or file, the name or line, and the reason.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "scheme_runner.hpp"
#include "swept_value.hpp"

namespace tfem::runner {

struct ensemble_members {
  std::vector<value_slot> columns;
  std::vector<double> values;  // member m's value of column c at m * columns.size() + c
  std::size_t size() const { return columns.empty() ? 0 : values.size() / columns.size(); }
  double value(std::size_t member, std::size_t column) const { return values[member * columns.size() + column]; }
};

// More members than this is a mistake (a COUNT with a zero too many), not a run.
constexpr std::size_t max_ensemble_members = 10000000;

// "NAME=FROM:TO:COUNT,NAME=FROM:TO:COUNT,...": every combination, the first name varying
// slowest (as nested loops in the order given).
ensemble_members members_from_grid(const std::string& text, const scheme_description& d);

// A header row of names, then one member per row of numbers (nan and inf are read as
// such: a member with them fails alone). Blank lines and lines starting with # are skipped.
ensemble_members members_from_samples(const std::string& path, const scheme_description& d);

}  // namespace tfem::runner
