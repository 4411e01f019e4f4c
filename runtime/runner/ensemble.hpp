// An ensemble: many members (initial values and parameters from --grid or --samples) run
// with the one compiled scheme on all local cores, one row per member in DIR/ensemble.csv
// (docs/ensemble.md has its columns).
#pragma once
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "lyapunov.hpp"
#include "scheme_runner.hpp"

namespace tfem::runner {

struct ensemble_settings {
  std::string grid, samples;  // exactly one of them: the members
  unsigned threads = 0;       // 0: all cores
  lyapunov_settings lyapunov;
  bool events = false;        // also DIR/events.csv: every member's located [events]
  std::vector<std::pair<std::size_t, double>> initial;  // --initial: before each member's own values
  std::string out;
  bool quiet = false;
};

// Exit status of an ensemble whose rows are all written but some members failed (2 is bad
// input: nothing run).
constexpr int some_members_failed = 3;

// Runs every member (base: the request every member starts from, its parameters those of
// --set; d: the scheme's description as the command line completed it) and writes
// DIR/ensemble.csv (and with `events` DIR/events.csv). Returns 0, or some_members_failed; throws
// std::runtime_error on bad input (before anything runs) or a file it cannot write.
int run_ensemble(const scheme_runner& scheme, const scheme_description& d, const run_request& base,
                 const ensemble_settings& settings);

}  // namespace tfem::runner
