// Where tfem's own files are: the source and build trees this binary was built in, or the
// prefix it was installed into (cmake --install). `tfem run` needs the runtime headers, the
// runner sources and the runner library to compile a stepper; the default scene needs the
// example models.
#pragma once
#include <filesystem>

namespace tfem::cli {

struct installation {
  bool installed = false;                      // running from an installed prefix
  std::filesystem::path runtime_include_dir;   // holds tfem/cg_stepper.hpp
  std::filesystem::path runner_source_dir;     // holds runner/scheme_main.cpp
  std::filesystem::path runner_library;        // libtfem_runner.a
  std::filesystem::path runner_mpi_library;    // libtfem_runner_mpi.a; empty if tfem was built without MPI
  std::filesystem::path models_dir;            // the example models
};

// Decided once per process. $TFEM_RUNTIME_DIR (a folder with tfem/ and runner/, like the
// source tree's runtime/) $TFEM_RUNNER_LIBRARY and $TFEM_RUNNER_MPI_LIBRARY override the runtime and the libraries.
const installation& this_installation();

}  // namespace tfem::cli
