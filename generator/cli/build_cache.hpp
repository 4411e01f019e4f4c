// `tfem run` compiles each generated stepper once, into a cache keyed by the
// content of everything that goes into the compilation (header, runner,
// runtime headers, compiler command), so that a second run of the same scheme
// does not compile again.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace tfem::cli {

struct compiled_runner {
  std::string executable;
  bool cached = false;  // true if no compilation was needed
  std::string quadrature_name;  // the header's, for the runner's --quadrature-name
  std::string scheme_identity;  // a hash of the code compiled, the same with and without MPI
};

// Cache root: $TFEM_CACHE_DIR, else $XDG_CACHE_HOME/tfem, else ~/.cache/tfem.
std::string cache_dir();

// Compiles (or finds) the runner for a header; with mpi, linked with the MPI variant of the
// runner library (a cache entry of its own). Processes that ask for the same entry at once
// compile it once (a lock file beside it). Throws std::runtime_error with the compiler's
// output if the compilation fails, or if mpi is asked for and tfem was built without MPI.
compiled_runner build_runner(const std::string& header_text, const std::string& namespace_name, bool verbose,
                             bool mpi = false);

// Builds (or finds) the precompiled runtime headers for the runner flags; returns the
// header to -include, empty if the compiler could not precompile it.
std::string precompile_runtime(bool verbose);

// Where precompiled runtime headers live: $TFEM_PCH_DIR, else runtime-pch/ in the build
// tree tfem was built in (if writable and tfem is not installed), else the cache.
std::string pch_root();

compiled_runner build_runner_impl(const std::string* header_text_or_null, const std::string& namespace_name,
                                  bool verbose, bool mpi = false);

// Runs argv (no shell), stdout and stderr captured together; returns the exit status
// (128 for a signal).
int run_capture(const std::vector<std::string>& argv, std::string& output);

// 64-bit FNV-1a: a stable content hash (std::hash is not stable across builds).
std::uint64_t fnv1a(const std::string& data, std::uint64_t seed = 14695981039346656037ull);

}  // namespace tfem::cli
