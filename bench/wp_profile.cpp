// One run of the work-precision study per process, for a profiler:
//   valgrind --tool=callgrind build/bench/bench_wp_profile kepler k6 1000
//   valgrind --tool=callgrind build/bench/bench_wp_profile kepler rkf78 1e-12
// PROBLEM is pendulum, double_pendulum, kepler or solar_system, with the end time of its
// test case in `tfem bench` (8, 1.5, 20 pi, 1e5 days); SCHEME is kK (cG(K) gauss:K, the
// default form), kK-full (the solar system's full form) with N steps, or rkf78 (Boost.Odeint,
// abs = rel = TOL, the best peer of the study) with a tolerance. A third argument R repeats the
// run R times (for perf). It prints the steps and the evaluations of the vector field
// (gradient of H at a stage for tfem, rhs for rkf78), the quantity both methods pay for.
// Built with -g so that callgrind_annotate can split the cost by source file (generated
// header, runtime, Eigen): docs/bench/profile_work_precision.md.
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>

#include "problems.hpp"
#include "wp_double_pendulum_k4_gauss_4.hpp"
#include "wp_double_pendulum_k5_gauss_5.hpp"
#include "wp_kepler_k4_gauss_4.hpp"
#include "wp_kepler_k5_gauss_5.hpp"
#include "wp_kepler_k6_gauss_6.hpp"
#include "wp_pendulum_k5_gauss_5.hpp"
#include "wp_pendulum_k6_gauss_6.hpp"
#include "wp_solar_system_k4_gauss_4_full.hpp"
#include "wp_solar_system_k5_gauss_5_full.hpp"
#include "wp_solar_system_k6_gauss_6_full.hpp"

namespace {

namespace g = tfem_generated;

template <class Scheme>
int run_tfem(double T, long n, int repeat) {
  tfem::integrate_result r;
  double z_end0 = 0.0;
  for (int i = 0; i < repeat; ++i) {
    tfem::cg_stepper<Scheme> stepper;
    typename tfem::cg_stepper<Scheme>::state_type z;
    Scheme::initial_state(stepper.parameters(), z.data());
    r = tfem::integrate_const(stepper, z, 0.0, T, T / double(n), [](const auto&, double) {});
    z_end0 = z[0];
  }
  // One sweep or one Newton residual evaluates grad H at the k stages.
  const double gradients = double(Scheme::n_quad) * double(r.fixed_point_sweeps + r.newton_iterations);
  std::printf("%s: %zu steps, %zu sweeps, %zu linear solves, %zu jacobians, ~%.0f stage gradients (%.1f per step); "
              "steps by fixed point %zu, simplified Newton %zu, Newton %zu; z0(T) = %.17g\n",
              r.ok() ? "ok" : r.message().c_str(), r.steps, r.fixed_point_sweeps, r.newton_iterations, r.jacobians,
              gradients, gradients / double(r.steps), r.steps_by_kind[int(tfem::iteration_kind::fixed_point)],
              r.steps_by_kind[int(tfem::iteration_kind::simplified_newton)],
              r.steps_by_kind[int(tfem::iteration_kind::newton)], z_end0);
  return r.ok() ? 0 : 1;
}

template <class Problem>
int run_rkf78(const Problem& p, double T, double tol, int repeat) {
  namespace odeint = boost::numeric::odeint;
  using state = std::array<double, Problem::n_state>;
  long rhs_calls = 0;
  std::size_t steps = 0;
  state z;
  for (int i = 0; i < repeat; ++i) {
    z = p.initial_state();
    rhs_calls = 0;
    auto system = [&](const state& x, state& dx, double) {
      ++rhs_calls;
      p.rhs(x.data(), dx.data());
    };
    auto stepper = odeint::make_controlled(tol, tol, odeint::runge_kutta_fehlberg78<state>());
    steps = odeint::integrate_adaptive(stepper, system, z, 0.0, T, 1e-3);
  }
  std::printf("ok: %zu steps, %ld rhs evaluations (%.1f per step); z0(T) = %.17g\n", steps, rhs_calls,
              double(rhs_calls) / double(steps), z[0]);
  return 0;
}

int usage() {
  std::fprintf(stderr, "usage: bench_wp_profile pendulum|double_pendulum|kepler|solar_system kK|kK-full N | rkf78 TOL [R]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) return usage();
  const std::string problem = argv[1], scheme = argv[2];
  const double value = std::atof(argv[3]);
  const int repeat = argc > 4 ? std::atoi(argv[4]) : 1;
  const long n = std::lround(value);
  if (problem == "pendulum") {
    const double T = 8.0;
    if (scheme == "rkf78") return run_rkf78(bench::pendulum{}, T, value, repeat);
    if (scheme == "k5") return run_tfem<g::pendulum_k5_gauss_5::scheme>(T, n, repeat);
    if (scheme == "k6") return run_tfem<g::pendulum_k6_gauss_6::scheme>(T, n, repeat);
  } else if (problem == "double_pendulum") {
    const double T = 1.5;
    if (scheme == "rkf78") return run_rkf78(bench::double_pendulum{}, T, value, repeat);
    if (scheme == "k4") return run_tfem<g::double_pendulum_k4_gauss_4::scheme>(T, n, repeat);
    if (scheme == "k5") return run_tfem<g::double_pendulum_k5_gauss_5::scheme>(T, n, repeat);
  } else if (problem == "kepler") {
    const double T = 20 * M_PI;
    if (scheme == "rkf78") return run_rkf78(bench::kepler{}, T, value, repeat);
    if (scheme == "k4") return run_tfem<g::kepler_k4_gauss_4::scheme>(T, n, repeat);
    if (scheme == "k5") return run_tfem<g::kepler_k5_gauss_5::scheme>(T, n, repeat);
    if (scheme == "k6") return run_tfem<g::kepler_k6_gauss_6::scheme>(T, n, repeat);
  } else if (problem == "solar_system") {
    const double T = 1e5;
    if (scheme == "rkf78") return run_rkf78(bench::solar_system{}, T, value, repeat);
    if (scheme == "k4-full") return run_tfem<g::solar_system_k4_gauss_4_full::scheme>(T, n, repeat);
    if (scheme == "k5-full") return run_tfem<g::solar_system_k5_gauss_5_full::scheme>(T, n, repeat);
    if (scheme == "k6-full") return run_tfem<g::solar_system_k6_gauss_6_full::scheme>(T, n, repeat);
  }
  return usage();
}
