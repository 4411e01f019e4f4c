// A fixed number of steps of a few committed steppers (generated/), for counting
// instructions under callgrind (tools/step-instructions.sh). Unlike bench_step, whose
// Google Benchmark runs last as long as the time they take, every build takes the same
// steps along the same trajectory, so two builds' counts compare step for step.
//   step_instructions CASE    (pendulum, kepler, fpu, double_pendulum)
#include <cstdio>
#include <cstring>
#include <tfem/cg_stepper.hpp>

#include "double_pendulum_k1_gauss_3.hpp"
#include "fpu_k2_gauss_2.hpp"
#include "kepler_k2_gauss_2.hpp"
#include "pendulum_k2_gauss_2.hpp"

namespace {

// The step size as a value the optimiser cannot see through.
double opaque(double x) {
  asm volatile("" : "+x"(x));
  return x;
}

template <class S>
__attribute__((noinline)) int run(double h, long n) {
  tfem::cg_stepper<S> stepper;
  typename tfem::cg_stepper<S>::state_type z;
  S::initial_state(stepper.parameters(), z.data());
  long updates = 0;
  for (long i = 0; i < n; ++i) {
    const auto r = stepper.do_step(z, double(i) * h, h);
    if (r.status != tfem::newton_status::converged) {
      std::fprintf(stderr, "step %ld did not converge\n", i);
      return 1;
    }
    updates += r.sweeps + r.iterations;
  }
  std::printf("%ld steps, %ld updates (sweeps + Newton iterations), z_0 = %.17g\n", n, updates, z[0]);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const char* c = argc > 1 ? argv[1] : "";
  if (!std::strcmp(c, "pendulum")) return run<tfem_generated::pendulum_k2_gauss_2::scheme>(opaque(0.1), 20000);
  if (!std::strcmp(c, "kepler")) return run<tfem_generated::kepler_k2_gauss_2::scheme>(opaque(0.01), 20000);
  if (!std::strcmp(c, "fpu")) return run<tfem_generated::fpu_k2_gauss_2::scheme>(opaque(0.001), 20000);
  if (!std::strcmp(c, "double_pendulum"))
    return run<tfem_generated::double_pendulum_k1_gauss_3::scheme>(opaque(0.01), 5000);
  std::fprintf(stderr, "usage: step_instructions pendulum|kepler|fpu|double_pendulum\n");
  return 2;
}
