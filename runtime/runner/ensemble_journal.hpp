// DIR/ensemble.journal: the rows of an ensemble appended as they are finished, so that a
// run that is stopped (a killed process or MPI rank, a signal, a full queue's time limit)
// keeps what it computed, and the same command with --resume runs only the members that are
// missing. Its header is the identity of the ensemble, so that a resume of a different
// command is an error rather than a mixed ensemble.csv.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "ensemble_rows.hpp"

namespace tfem::runner {

// What makes two commands the same ensemble: the same members (their number and values),
// the same scheme (model, k, quadrature, runtime) and the same options (all but those that
// cannot change a row: --threads, --out, --quiet, --resume).
struct ensemble_identity {
  std::size_t members = 0;
  std::string values;   // a hash of the member's names and values, hex
  std::string scheme;   // the scheme's identity as tfem computed it (or model, k, quadrature)
  std::string options;  // the runner's command line without the options above
};

class ensemble_journal {
 public:
  // A new journal at path (replacing any) with the identity as its header.
  ensemble_journal(const std::string& path, const ensemble_identity& id);
  // --resume: reads the journal at path into rows (indexed by member), after checking that
  // it is of this ensemble (std::runtime_error naming the file and what differs); a last
  // record cut short (the process died writing it) is dropped. Appends after it.
  ensemble_journal(const std::string& path, const ensemble_identity& id, std::vector<std::optional<member_row>>& rows);
  ~ensemble_journal();
  ensemble_journal(const ensemble_journal&) = delete;
  ensemble_journal& operator=(const ensemble_journal&) = delete;

  // One write(2) per row: a process killed at any moment leaves whole records and at most
  // one cut short. Not fsync'ed: the rows survive the process, not the machine.
  void append(const member_row& row);
  // The ensemble is complete (ensemble.csv written): the journal goes.
  void remove();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace tfem::runner
