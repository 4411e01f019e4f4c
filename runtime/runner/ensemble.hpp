// An ensemble: many members (initial values and parameters from --grid or --samples) run
// with the one compiled scheme on all local cores, or over the ranks of an MPI job, one row
// per member in DIR/ensemble.csv (docs/ensemble.md has its columns), the finished rows kept
// in DIR/ensemble.journal until the ensemble is complete (--resume reads it).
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
  unsigned threads = 0;       // 0: all cores (under MPI: shared by the ranks on this machine)
  lyapunov_settings lyapunov;
  bool events = false;        // also DIR/events.csv: every member's located [events]
  std::vector<std::pair<std::size_t, double>> initial;  // --initial: before each member's own values
  std::string out;
  bool quiet = false;
  bool mpi = false;     // one rank of an MPI job (ensemble_ranks.hpp)
  bool resume = false;  // run only the members DIR/ensemble.journal does not hold
  std::string scheme_identity;  // for the journal: what tfem says identifies the scheme
  std::string options;          // for the journal: the command line, less what cannot change a row
};

// Exit status of an ensemble whose rows are all written but some members failed (2 is bad
// input: nothing run).
constexpr int some_members_failed = 3;
// Exit status of an ensemble stopped before every member was computed (a signal, a lost MPI
// rank): the missing members are named on stderr, the finished ones kept in the journal.
constexpr int ensemble_incomplete = 4;

// Runs every member (base: the request every member starts from, its parameters those of
// --set; d: the scheme's description as the command line completed it) and writes
// DIR/ensemble.csv (and with `events` DIR/events.csv). Returns 0, some_members_failed, or
// (an MPI rank whose job went wrong elsewhere) 2 without a message; throws std::runtime_error
// on bad input (before anything runs) or a file it cannot write.
int run_ensemble(const scheme_runner& scheme, const scheme_description& d, const run_request& base,
                 const ensemble_settings& settings);

}  // namespace tfem::runner
