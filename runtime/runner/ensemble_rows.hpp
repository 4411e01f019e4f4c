// One member of an ensemble run and turned into its text: its line of ensemble.csv and its
// lines of events.csv. The text is what is kept in the journal and sent between MPI ranks,
// so every process writes a member's numbers with the same printf and ensemble.csv is the
// same bytes however the members were spread (docs/ensemble.md has the columns).
#pragma once
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "ensemble_members.hpp"
#include "lyapunov.hpp"
#include "scheme_runner.hpp"

namespace tfem::runner {

struct member_row {
  std::size_t member = 0;  // from 0, in member order
  bool failed = false;     // status is not "ok"
  std::string row;         // its line of ensemble.csv, the newline included
  std::string events;      // its lines of events.csv (with events asked for), each ending in a newline
};

// Runs member m (base: the request every member starts from; initial: --initial, applied
// before the member's own values). Never throws: whatever goes wrong is the member's status.
member_row run_member_row(const scheme_runner& scheme, const scheme_description& d, const run_request& base,
                          const ensemble_members& members, std::size_t m,
                          const std::vector<std::pair<std::size_t, double>>& initial,
                          const lyapunov_settings& lyapunov, bool events);

// The header lines (newline included) of ensemble.csv and of events.csv.
std::string ensemble_csv_header(const scheme_description& d, const ensemble_members& members);
std::string events_csv_header(const scheme_description& d, const ensemble_members& members);

// header, then every row's `row` (or `events`) in member order, into path: written beside it
// and renamed, so that path is either the old file or the whole new one.
void write_rows(const std::string& path, const std::string& header, const std::vector<member_row>& rows,
                std::string member_row::*part);

}  // namespace tfem::runner
