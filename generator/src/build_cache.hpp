// `tfem run` compiles each generated stepper once, into a cache keyed by the
// content of everything that goes into the compilation (header, runner,
// runtime headers, compiler command), so that a second run of the same scheme
// does not compile again.
#pragma once
#include <string>

namespace tfem {

struct compiled_runner {
  std::string executable;
  bool cached = false;  // true if no compilation was needed
};

// Directory with runtime/tfem/*.hpp and runtime/runner/runner.cpp: $TFEM_RUNTIME_DIR,
// else the source tree this binary was built from.
std::string runtime_dir();

// Cache root: $TFEM_CACHE_DIR, else $XDG_CACHE_HOME/tfem, else ~/.cache/tfem.
std::string cache_dir();

// Compiles (or finds) the runner for a header. Throws std::runtime_error with
// the compiler's output if the compilation fails.
compiled_runner build_runner(const std::string& header_text, const std::string& namespace_name, bool verbose);

// 64-bit FNV-1a: a stable content hash (std::hash is not stable across builds).
std::uint64_t fnv1a(const std::string& data, std::uint64_t seed = 14695981039346656037ull);

}  // namespace tfem
