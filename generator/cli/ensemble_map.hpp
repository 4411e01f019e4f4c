// `tfem plot DIR --map X:Y`: a map of an ensemble (DIR/ensemble.csv of tfem ensemble) in
// the plane of two of its input columns, each member a pixel coloured by its finite-time
// Lyapunov indicator (a chaos map); failed members are left blank.
#pragma once
#include <string>

namespace tfem::cli {

// Writes DIR/map.dat (x, y, ftli, the rows of one y together) and DIR/map.gp, and runs
// gnuplot for DIR/map.png; returns 0, or 2 with a one-line error on stderr (no ensemble.csv,
// X or Y not an input column, the members not a grid of X and Y, gnuplot missing).
int plot_ensemble_map(const std::string& dir, const std::string& axes);

}  // namespace tfem::cli
