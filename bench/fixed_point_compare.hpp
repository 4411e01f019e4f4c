// `tfem bench --only fixed-point`: the generated cG(2) gauss:2 stepper with the runtime's
// fixed-point iteration against the hand-written fixed-point Gauss stepper of
// handwritten_fixed_point.hpp (GNI_IRK2's algorithm), at equal h, in one program and one
// run. Writes DIR/fixed_point.csv and DIR/fixed_point.md.
#pragma once
#include <string>
#include <vector>

#include "study.hpp"

namespace bench {

struct fixed_point_row {
  std::string problem;    // e.g. "solar_system"
  std::string generated;  // the generated scheme and its form, e.g. "cG(2) gauss:2, eliminated"
  std::string iteration;  // the iteration the generated stepper ran
  std::string hand_rule;  // the hand-written leg's stopping rule: "GNI_IRK2's" or "tfem's"
  double h = 0.0;
  long steps = 0;
  double generated_ns_per_step = 0.0, hand_ns_per_step = 0.0;
  double generated_sweeps_per_step = 0.0, hand_sweeps_per_step = 0.0;
  double generated_iterations_per_step = 0.0;  // linear solves (0 for a pure fixed point)
  double max_q_difference = 0.0, max_p_difference = 0.0;  // final states, p = M v for the hand-written one
  bool generated_ok = true, hand_ok = true;
};

std::vector<fixed_point_row> compare_fixed_point(const sweep_options& opt, const std::string& dir);

}  // namespace bench
