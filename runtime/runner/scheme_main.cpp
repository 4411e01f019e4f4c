// The translation unit `tfem run` compiles once per generated scheme: the generated header
// and the stepper loop only. Everything else (command line, CSV, summary.json) is the
// prebuilt runner library this is linked with (runner_main.cpp). Both macros come from
// the compiler command line, e.g.
//   -DTFEM_SCHEME_HEADER='"generated/pendulum_k1_midpoint.hpp"'
//   -DTFEM_SCHEME=tfem_generated::pendulum_k1_midpoint::scheme
#if !defined(TFEM_SCHEME_HEADER) || !defined(TFEM_SCHEME)
#error "define TFEM_SCHEME_HEADER (quoted header path) and TFEM_SCHEME (the scheme type)"
#endif
#include TFEM_SCHEME_HEADER
#include <runner/scheme_adapter.hpp>

int main(int argc, char** argv) {
  const tfem::runner::scheme_adapter<TFEM_SCHEME> scheme;
  return tfem::runner::main(argc, argv, scheme);
}
