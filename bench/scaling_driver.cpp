// The driver of `tfem bench --only scaling` (scaling.cpp): compiled at run time against one
// generated header, like the runner cache compiles scheme_main.cpp (-DTFEM_SCHEME_HEADER,
// -DTFEM_SCHEME). For each iteration asked for it runs integrate_n_steps with an empty
// observer from the model's initial state, timed in process CPU time (best of the
// repetitions, each repeating the integration for at least MIN_SECONDS), and it times one
// gradient evaluation alone (dV/dq in the eliminated form, grad H in the full form) at the
// states of the trajectory. Prints one JSON object on stdout.
//
//   driver H STEPS MIN_SECONDS REPETITIONS ITERATION...   (fixed-point, simplified-newton, newton, auto)
#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>
#include <type_traits>
#include <utility>
#include <vector>

#include "iterations.hpp"
#include TFEM_SCHEME_HEADER

using scheme = TFEM_SCHEME;
using stepper_type = tfem::cg_stepper<scheme>;
using state_type = stepper_type::state_type;

namespace {

double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// Best over the repetitions of (time / count) of `run` repeated for at least min_seconds;
// the repetitions stop early once 3 s are spent (the largest systems).
template <class Run>
double seconds_per_run(Run&& run, int repetitions, double min_seconds) {
  double best = INFINITY;
  const double start_all = cpu_now();
  for (int r = 0; r < repetitions; ++r) {
    const double start = cpu_now();
    long count = 0;
    double elapsed = 0.0;
    do {
      run();
      ++count;
      elapsed = cpu_now() - start;
    } while (elapsed < min_seconds);
    best = std::fmin(best, elapsed / double(count));
    if (cpu_now() - start_all > 3.0) break;
  }
  return best;
}

inline void escape(const void* p) { asm volatile("" : : "g"(p) : "memory"); }

template <class S, class = void>
struct has_force : std::false_type {};
template <class S>
struct has_force<S, std::void_t<decltype(S::force(std::declval<const typename S::parameters&>(),
                                                  static_cast<const double*>(nullptr),
                                                  static_cast<double*>(nullptr)))>> : std::true_type {};

// One gradient evaluation: what one stage of one fixed-point sweep evaluates.
void gradient(const scheme::parameters& P, const double* z, double* g) {
  if constexpr (has_force<scheme>::value) scheme::force(P, z, g);
  else scheme::gradient(P, z, g);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 6) {
    std::fprintf(stderr, "usage: %s H STEPS MIN_SECONDS REPETITIONS ITERATION...\n", argv[0]);
    return 2;
  }
  const double h = std::atof(argv[1]);
  const long steps = std::atol(argv[2]);
  const double min_seconds = std::atof(argv[3]);
  const int repetitions = std::atoi(argv[4]);
  const scheme::parameters P{};
  state_type z0;
  scheme::initial_state(P, z0.data());

  std::printf("{\"model\": \"%s\", \"form\": \"%s\", \"k\": %d, \"n_state\": %d, \"n_unknowns\": %d, \"h\": %.17g, "
              "\"steps\": %ld, \"runs\": [",
              scheme::model_name, scheme::form, scheme::k, scheme::n_state, scheme::n_unknowns, h, steps);
  std::vector<state_type> states;  // along the first run, for the gradient timing
  for (int a = 5; a < argc; ++a) {
    bench::iteration kind{};
    bool known = false;
    for (const auto i : bench::all_iterations)
      if (std::strcmp(argv[a], bench::iteration_name(i)) == 0) kind = i, known = true;
    if (!known) {
      std::fprintf(stderr, "unknown iteration %s\n", argv[a]);
      return 2;
    }
    tfem::newton_options options;
    const bool in_runtime = bench::select_iteration(options, kind);
    const bool available = in_runtime && bench::stepper_supports<stepper_type>(kind);
    std::printf("%s{\"iteration\": \"%s\", \"available\": %s, \"why_not\": \"%s\"", a > 5 ? ", " : "", argv[a],
                available ? "true" : "false",
                available ? "" : in_runtime ? "not supported by this header" : "not in this runtime");
    if (!available) {
      std::printf("}");
      continue;
    }
    // Counting run (keeps the states once).
    tfem::integrate_result result;
    {
      stepper_type stepper(P, options);
      state_type z = z0;
      const bool keep = states.empty();
      result = tfem::integrate_n_steps(stepper, z, 0.0, h, static_cast<std::size_t>(steps), [&](const state_type& s, double) {
        if (keep && states.size() < 512) states.push_back(s);
      });
    }
    double by_kind[4];
    bench::result_steps_by_kind(result, by_kind);
    const double n = double(steps);
    std::printf(", \"ok\": %s, \"message\": \"%s\", \"iterations_per_step\": %.6g, \"sweeps_per_step\": %.6g, "
                "\"evaluations_per_step\": %.6g, \"steps_by_kind\": [%g, %g, %g, %g]",
                result.ok() ? "true" : "false", result.message().c_str(), double(result.newton_iterations) / n,
                bench::result_sweeps(result) / n, bench::result_evaluations(result) / n, by_kind[0], by_kind[1],
                by_kind[2], by_kind[3]);
    if (result.ok()) {
      const double seconds = seconds_per_run(
          [&] {
            stepper_type stepper(P, options);
            state_type z = z0;
            // Checked on the run above (result.ok()); the timed repeats do the same work.
            (void)tfem::integrate_n_steps(stepper, z, 0.0, h, static_cast<std::size_t>(steps), [](const state_type&, double) {});
            escape(z.data());
          },
          repetitions, min_seconds);
      std::printf(", \"ns_per_step\": %.6g", 1e9 * seconds / n);
    }
    std::printf("}");
    std::fflush(stdout);
  }
  if (states.empty()) states.push_back(z0);
  double g[scheme::n_state], checksum = 0.0;
  const double seconds = seconds_per_run(
      [&] {
        for (const auto& s : states) {
          gradient(P, s.data(), g);
          escape(g);
          checksum += g[0];
        }
      },
      repetitions, min_seconds);
  std::printf("], \"gradient_ns\": %.6g, \"gradient_checksum_finite\": %s}\n", 1e9 * seconds / double(states.size()),
              std::isfinite(checksum) ? "true" : "false");
  return 0;
}
