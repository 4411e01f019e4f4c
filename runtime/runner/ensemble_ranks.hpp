// The ranks of an ensemble run under MPI (mpirun -np P tfem ensemble ...): rank 0 keeps the
// members to run, hands them out in chunks to the other ranks when they ask, and receives
// their rows (it also runs members on its own threads); the other ranks ask for a chunk
// whenever they hold fewer queued members than threads, and send their rows back as they
// finish. Members are sent as their indices (every rank builds the same member list from
// the same command), rows as their text (ensemble_rows.hpp). Only the main thread of each
// rank calls MPI (MPI_THREAD_FUNNELED).
#pragma once
#include <cstddef>
#include <memory>
#include <vector>

#include "ensemble_queue.hpp"
#include "ensemble_rows.hpp"

namespace tfem::runner {

class ensemble_ranks {
 public:
  virtual ~ensemble_ranks() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual int size_on_this_node() const = 0;
  // Every rank's ok, combined (a collective call): true if all are.
  virtual bool all_ok(bool ok) = 0;
  // Rank 0, in its loop, never waiting: answers requests for members from `queue` and
  // appends the rows received to `received`. True once every other rank is done (was told
  // that no members are left and has sent all its rows). Throws std::runtime_error if a
  // rank is lost.
  virtual bool serve(member_queue& queue, std::vector<member_row>& received) = 0;
  // The other ranks, in their loop, never waiting: asks rank 0 for members while `queue`
  // holds fewer than `low`, queues those it sends (closing the queue when none are left),
  // and sends `rows` (then emptied). True once the queue is drained and every row is sent.
  virtual bool work(member_queue& queue, std::size_t low, std::vector<member_row>& rows) = 0;
};

// This process's MPI job (MPI_Init_thread here, MPI_Finalize when the object goes). Throws
// std::runtime_error if the runner library was built without MPI (ensemble_no_mpi.cpp).
std::unique_ptr<ensemble_ranks> join_mpi_job();

}  // namespace tfem::runner
