// Writing a figure: its data as DIR/<id>.csv and the plot as DIR/<id>.png, drawn by
// gnuplot from a generated script DIR/<id>.gp (kept, so a plot can be restyled by hand).
#pragma once
#include <string>

#include "figure.hpp"

namespace tfem_study {

// Columns: the abscissa, then one per curve (its name); "nan" where a run failed.
void write_csv(const figure& f, const std::string& dir);

// Writes the script and runs gnuplot on it (pngcairo). Returns "" or what went wrong.
std::string plot_png(const figure& f, const std::string& dir);

// Legend text of a curve: its label and, if it was fitted, "slope 2.01" or "floor".
std::string legend(const curve& c);

}  // namespace tfem_study
