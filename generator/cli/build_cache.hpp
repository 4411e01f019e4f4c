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
};

// Cache root: $TFEM_CACHE_DIR, else $XDG_CACHE_HOME/tfem, else ~/.cache/tfem.
std::string cache_dir();

// Compiles (or finds) the runner for a header. Throws std::runtime_error with
// the compiler's output if the compilation fails.
compiled_runner build_runner(const std::string& header_text, const std::string& namespace_name, bool verbose);

// Builds (or finds) the precompiled runtime headers for the runner flags; returns the
// header to -include, empty if the compiler could not precompile it.
std::string precompile_runtime(bool verbose);

// Where precompiled runtime headers live: $TFEM_PCH_DIR, else runtime-pch/ in the build
// tree tfem was built in (if writable and tfem is not installed), else the cache.
std::string pch_root();

compiled_runner build_runner_impl(const std::string* header_text_or_null, const std::string& namespace_name,
                                  bool verbose);

// Runs argv (no shell), stdout and stderr captured together; returns the exit status
// (128 for a signal).
int run_capture(const std::vector<std::string>& argv, std::string& output);

// 64-bit FNV-1a: a stable content hash (std::hash is not stable across builds).
std::uint64_t fnv1a(const std::string& data, std::uint64_t seed = 14695981039346656037ull);

}  // namespace tfem::cli
