// The program `tfem run` compiles once per generated scheme. Both macros come from the
// compiler command line, e.g.
//   -DTFEM_SCHEME_HEADER='"generated/pendulum_k1_midpoint.hpp"'
//   -DTFEM_SCHEME=tfem_generated::pendulum_k1_midpoint::scheme
#if !defined(TFEM_SCHEME_HEADER) || !defined(TFEM_SCHEME)
#error "define TFEM_SCHEME_HEADER (quoted header path) and TFEM_SCHEME (the scheme type)"
#endif
#include TFEM_SCHEME_HEADER
#include <tfem/run_main.hpp>

int main(int argc, char** argv) { return tfem::run_main<TFEM_SCHEME>(argc, argv); }
