// `tfem plot DIR --section X:Y` for a tfem ensemble folder (events.csv of `--events`):
// Poincare sections, the located events of every member in the plane of two state
// variables, one panel per value of the ensemble's first input column (e.g. one per
// energy).
#pragma once
#include <string>

namespace tfem::cli {

// Writes DIR/sections.gp and runs gnuplot for DIR/sections.png; returns 0, or 2 with a
// one-line error on stderr. axes: "X:Y" (empty: the last coordinate and its momentum).
int plot_ensemble_sections(const std::string& dir, const std::string& axes);

}  // namespace tfem::cli
