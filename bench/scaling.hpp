// `tfem bench --only scaling [--quick]`: cost against system size. For each model of
// scaling_models.hpp it writes the TOML file, runs `tfem gen`, compiles
// bench/scaling_driver.cpp against the header (the runner cache's flags), times both
// (wall and child CPU time), runs the driver for every iteration and collects its JSON.
// Writes DIR/scaling.csv, DIR/scaling.md, DIR/scaling.gp and DIR/scaling.png; the models,
// headers and drivers go to DIR/scaling/.
#pragma once
#include <string>

#include "study.hpp"

namespace bench {

int run_scaling(const sweep_options& opt, const std::string& dir);

}  // namespace bench
