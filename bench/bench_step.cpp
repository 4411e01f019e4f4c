// Google Benchmark: the cost of one cG(k) element (a full Newton solve with the
// extrapolating predictor) for every committed generated stepper of
// generated/manifest.txt (the list comes from bench_step_manifest.hpp, written by
// CMake from the manifest), stepping along the scene's trajectory as a real run does.
// Counters: ns per step (the time column) and Newton iterations per step.
//   build/bench/bench_step --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <tfem/cg_stepper.hpp>

#include "bench_step_manifest.hpp"

namespace {

// Step size per model: the scene's h of the model file, except the double pendulum,
// stepped at 0.01 (as the README's numbers are) rather than its scene's 0.05.
double step_size(const char* model) {
  struct entry {
    const char* model;
    double h;
  };
  static constexpr entry table[] = {{"pendulum", 0.1},     {"double_pendulum", 0.01}, {"kepler", 0.01},
                                    {"henon_heiles", 0.1}, {"fpu", 0.001},            {"central_force", 0.01}};
  for (const auto& e : table)
    if (std::strcmp(e.model, model) == 0) return e.h;
  return 0.01;  // a model added to the manifest later: small enough for any of ours
}

template <class Scheme>
void one_step(benchmark::State& state) {
  const double h = step_size(Scheme::model_name);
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
  // For tools/bench_step_callgrind.sh: the steps of every run of this case (Google Benchmark
  // runs a case several times with growing iteration counts), to divide instructions by.
  if (std::getenv("TFEM_BENCH_STEP_COUNT")) std::fprintf(stderr, "tfem_steps %zu\n", steps);
  state.counters["newton_per_step"] = steps ? double(iterations) / double(steps) : 0.0;
  state.counters["h"] = h;
}

}  // namespace

int main(int argc, char** argv) {
#define TFEM_REGISTER(id) benchmark::RegisterBenchmark(#id, one_step<tfem_generated::id::scheme>);
  TFEM_MANIFEST_STEPPERS(TFEM_REGISTER)
#undef TFEM_REGISTER
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
