// Google Benchmark: the cost of one cG(k) element (a full Newton solve with the
// extrapolating predictor) for the committed generated steppers, stepping along
// the scene's trajectory as a real run does. Counters: ns per step (the time
// column) and Newton iterations per step.
//   build/bench/bench_step --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <tfem/cg_stepper.hpp>

#include "double_pendulum_k1_gauss_3.hpp"
#include "double_pendulum_k1_midpoint.hpp"
#include "pendulum_k1_midpoint.hpp"
#include "pendulum_k2_gauss_2.hpp"
#include "pendulum_k3_gauss_3.hpp"

namespace {

template <class Scheme>
void one_step(benchmark::State& state, double h) {
  tfem::cg_stepper<Scheme> stepper;
  typename tfem::cg_stepper<Scheme>::state_type z;
  Scheme::initial_state(stepper.parameters(), z.data());
  std::size_t iterations = 0, steps = 0;
  double t = 0.0;
  for (auto _ : state) {
    const auto r = stepper.do_step(z, t, h);
    if (r.status != tfem::newton_status::converged) {
      state.SkipWithError("Newton did not converge");
      break;
    }
    t += h;
    iterations += static_cast<std::size_t>(r.iterations);
    ++steps;
    benchmark::DoNotOptimize(z.data());
  }
  state.counters["newton_per_step"] = steps ? double(iterations) / double(steps) : 0.0;
}

void pendulum_k1_midpoint(benchmark::State& s) { one_step<tfem_generated::pendulum_k1_midpoint::scheme>(s, 0.1); }
void pendulum_k2_gauss_2(benchmark::State& s) { one_step<tfem_generated::pendulum_k2_gauss_2::scheme>(s, 0.1); }
void pendulum_k3_gauss_3(benchmark::State& s) { one_step<tfem_generated::pendulum_k3_gauss_3::scheme>(s, 0.1); }
void double_pendulum_k1_midpoint(benchmark::State& s) {
  one_step<tfem_generated::double_pendulum_k1_midpoint::scheme>(s, 0.01);
}
void double_pendulum_k1_gauss_3(benchmark::State& s) {
  one_step<tfem_generated::double_pendulum_k1_gauss_3::scheme>(s, 0.01);
}

BENCHMARK(pendulum_k1_midpoint);
BENCHMARK(pendulum_k2_gauss_2);
BENCHMARK(pendulum_k3_gauss_3);
BENCHMARK(double_pendulum_k1_midpoint);
BENCHMARK(double_pendulum_k1_gauss_3);

}  // namespace

BENCHMARK_MAIN();
