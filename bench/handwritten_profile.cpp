// One leg of the generated / hand-written comparison (handwritten_compare.cpp) per
// process, 1500 steps of h = 0.01 of the double pendulum, for an instruction count that
// does not depend on the machine's load:
//   valgrind --tool=callgrind build/bench/bench_handwritten_profile gauss2-generated
// (tools/profile-handwritten.sh runs all six legs and prints the ratios).
#include <cstdio>
#include <cstring>
#include <tfem/cg_stepper.hpp>

#include "handwritten.hpp"
#include "wp_double_pendulum_k1_midpoint.hpp"
#include "wp_double_pendulum_k2_gauss_2.hpp"

namespace {

constexpr int kSteps = 1500;
// A run-time value, as in a user's program: with h a known constant GCC specialises the
// hand-written loop for it (handwritten_compare.cpp, opaque()).
volatile double step_size = 0.01;

template <class Scheme>
long generated() {
  const double kH = step_size;
  tfem::cg_stepper<Scheme> stepper;
  bench::dp_state z;
  Scheme::initial_state(stepper.parameters(), z.data());
  long iterations = 0;
  for (int i = 0; i < kSteps; ++i) {
    const auto r = stepper.do_step(z, i * kH, kH);
    if (r.status != tfem::newton_status::converged) return -1;
    iterations += r.iterations;
  }
  return iterations;
}

template <class Hand>
long hand_written() {
  const double kH = step_size;
  Hand stepper;
  const auto z0 = bench::double_pendulum{}.initial_state();
  bench::dp_state z(z0.data());
  long iterations = 0;
  for (int i = 0; i < kSteps; ++i) {
    const int it = stepper.do_step(z, kH);
    if (it < 0) return -1;
    iterations += it;
  }
  return iterations;
}

}  // namespace

int main(int argc, char** argv) {
  const char* leg = argc > 1 ? argv[1] : "";
  long it = -2;
  if (!std::strcmp(leg, "midpoint-generated")) it = generated<tfem_generated::double_pendulum_k1_midpoint::scheme>();
  if (!std::strcmp(leg, "midpoint-handwritten")) it = hand_written<bench::hand_midpoint<>>();
  if (!std::strcmp(leg, "midpoint-handwritten-tfem-lu")) it = hand_written<bench::hand_midpoint<bench::tfem_lu>>();
  if (!std::strcmp(leg, "gauss2-generated")) it = generated<tfem_generated::double_pendulum_k2_gauss_2::scheme>();
  if (!std::strcmp(leg, "gauss2-handwritten")) it = hand_written<bench::hand_gauss2<>>();
  if (!std::strcmp(leg, "gauss2-handwritten-tfem-lu")) it = hand_written<bench::hand_gauss2<bench::tfem_lu>>();
  if (it == -2) {
    std::fprintf(stderr, "usage: bench_handwritten_profile midpoint|gauss2 + -generated|-handwritten|-handwritten-tfem-lu\n");
    return 2;
  }
  if (it < 0) {
    std::fprintf(stderr, "bench_handwritten_profile: Newton failed\n");
    return 1;
  }
  std::printf("%s: %d steps, %ld Newton iterations\n", leg, kSteps, it);
  return 0;
}
