// The written results of the study: DIR/slopes.json (every fitted slope), DIR/slopes.md
// (each slope beside what the paper reports, and where they differ, why) and
// DIR/reference.md (the reference solutions and their measured error).
#pragma once
#include <vector>

#include "figure.hpp"
#include "study.hpp"

namespace tfem_study {

void write_reports(const settings& s, const std::vector<figure>& figures, const double_pendulum_results& dp);

}  // namespace tfem_study
