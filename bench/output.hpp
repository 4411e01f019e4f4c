// Results on disk: work_precision.csv, one gnuplot script and PNG per problem, summary.md.
#pragma once
#include <string>
#include <vector>

#include "handwritten_compare.hpp"
#include "reference.hpp"
#include "study.hpp"

namespace bench {

// With `adaptive`, also the columns rejected, h_min, h_max (adaptive_work_precision.csv).
void write_csv(const std::vector<record>& records, const std::string& path, bool adaptive = false);

// DIR/<problem>.gp and, if gnuplot runs, DIR/<problem>.png: log-log error vs CPU time.
bool plot_problem(const std::string& problem, const std::vector<record>& records, const std::string& dir);

struct reference_note {
  std::string problem;
  reference_solution ref;
  std::string comment;  // a sentence about the reference for summary.md, or empty
};

// CPU time each method needs for the target errors (log-log interpolation on its curve),
// the best tfem scheme against the best peer.
void write_summary(const std::vector<record>& records, const std::vector<reference_note>& refs,
                   const std::vector<handwritten_row>& hand, const std::string& path);

// adaptive.md: the adaptive group (Kepler e = 0.99, Pleiades), with steps, rejections and
// step sizes of the runs.
void write_adaptive_summary(const std::vector<record>& records, const std::vector<reference_note>& refs,
                            const std::string& path);

// energy_exact.md: the energy-exact group, the time each problem takes to reach final
// errors 1e-7, 1e-10, 1e-12 with an energy-exact scheme against the best peer, and each
// scheme's energy error.
void write_energy_exact_summary(const std::vector<record>& records, const std::vector<reference_note>& refs,
                                const std::string& path);

}  // namespace bench
