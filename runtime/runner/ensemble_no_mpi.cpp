// The runner library without MPI (CMake found none): an ensemble runs in one process.
#include <stdexcept>

#include "ensemble_ranks.hpp"

namespace tfem::runner {

std::unique_ptr<ensemble_ranks> join_mpi_job() {
  throw std::runtime_error(
      "--mpi: this runner was built without MPI (CMake found no MPI when tfem was configured: install "
      "libopenmpi-dev and configure again)");
}

}  // namespace tfem::runner
