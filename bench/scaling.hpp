// `tfem bench --only scaling [--quick]`: cost against system size. For each model of
// scaling_models.hpp it writes the TOML file, runs `tfem gen`, compiles
// bench/scaling_driver.cpp against the header (the runner cache's flags), times both
// (wall and child CPU time), runs the driver for every iteration and collects its JSON.
// Writes DIR/scaling.csv, DIR/scaling.md, DIR/scaling.gp and DIR/scaling.png; the models,
// headers and drivers go to DIR/scaling/ (both for --form, below).
#pragma once
#include <string>

#include "study.hpp"

namespace bench {

// form: "auto" (what `tfem gen` chooses: eliminated for these natural systems), "full" or
// "eliminated", passed to `tfem gen --form`; outputs are DIR/scaling.* for auto and
// DIR/scaling_<form>.* otherwise. The full form doubles the unknowns: its sizes stop at n = 64.
int run_scaling(const sweep_options& opt, const std::string& dir, const std::string& form = "auto");

}  // namespace bench
