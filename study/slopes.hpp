// Convergence rates: least-squares slopes on log-log axes over the points above the
// round-off plateau.
#pragma once
#include "figure.hpp"

namespace tfem_study {

// Fewer points than this above the floor: the curve is "at the floor", no slope.
constexpr int min_points_for_slope = 3;

// Fits every curve of f marked `fitted` over its points with y > f.floor.
void fit_slopes(figure& f);

// Least-squares slope of log y over log x (all points used).
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace tfem_study
