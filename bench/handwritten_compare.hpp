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
  double hand_tfem_lu_ns_per_step = 0.0;  // the hand-written loop with the runtime's LU
  double generated_newton_per_step = 0.0, hand_newton_per_step = 0.0;
  double end_state_difference = 0.0;
  bool ok = true;
};

std::vector<handwritten_row> compare_handwritten(const sweep_options& opt, const std::string& dir);

// The generated residual_tangent alone against the hand-written evaluation at the same
// points (DIR/handwritten_evaluation.csv).
struct evaluation_row {
  std::string scheme;
  long calls = 0;
  double generated_ns_per_call = 0.0, hand_ns_per_call = 0.0;
  double max_K_difference = 0.0;  // the two tangents at the same points
};
std::vector<evaluation_row> compare_evaluations(const sweep_options& opt, const std::string& dir);

}  // namespace bench
