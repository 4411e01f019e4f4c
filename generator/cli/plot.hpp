// `tfem plot DIR`: PNGs of a run's trajectory.csv with gnuplot: the coordinates over time,
// the phase portrait of each degree of freedom, |H - H0| over time and each invariant's
// drift; with the events of a model's [events] (events.csv), their points in a plane of two
// state variables (a Poincare section).
#pragma once
#include <string>

namespace tfem::cli {

// Writes DIR/plot.gp and runs gnuplot in DIR; returns 0, or 2 with a one-line error on
// stderr (no trajectory.csv, or gnuplot missing or failing). section: "X:Y", the state
// variables of the events plot (empty: the last coordinate and its momentum).
int plot_run(const std::string& dir, const std::string& section = "");

}  // namespace tfem::cli
