// Per-step cost of the generated steppers against the hand-written baselines
// (handwritten.hpp); prints the ratios and writes DIR/handwritten.csv.
#pragma once
#include <string>
#include <vector>

#include "study.hpp"

namespace bench {

struct handwritten_row {
  std::string scheme;
  double h = 0.0;
  long steps = 0;
  double generated_ns_per_step = 0.0, hand_ns_per_step = 0.0;
  double generated_newton_per_step = 0.0, hand_newton_per_step = 0.0;
  double end_state_difference = 0.0;
  bool ok = true;
};

std::vector<handwritten_row> compare_handwritten(const sweep_options& opt, const std::string& dir);

}  // namespace bench
