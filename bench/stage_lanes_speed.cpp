// Cost per step of the stage gradients in SIMD lanes (tfem gen --simd-stages,
// tfem/forms/stage_lanes.hpp) against the plain header of the same scheme, both driven by
// cg_stepper's fixed point and compiled alike (-O3 -march=native), measured side by side in
// one run: the double pendulum to T = 1.5 (cG(5) and cG(7), k-point Gauss, 24 and 48 steps)
// and the outer solar system (cG(4) full form, h = 100 days, 1000 steps). CPU time per step,
// best of 5 repetitions (bench/timing.cpp); sweeps per step; how far apart the end states
// are (relative), which also guards the comparison against a broken build.
//   build/bench/bench_stage_lanes [--markdown]
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>

#include <cstdio>
#include <cstring>

#include "lanes_speed_double_pendulum_k5.hpp"
#include "lanes_speed_double_pendulum_k7.hpp"
#include "lanes_speed_solar_system_k4.hpp"
#include "plain_speed_double_pendulum_k5.hpp"
#include "plain_speed_double_pendulum_k7.hpp"
#include "plain_speed_solar_system_k4.hpp"
#include "timing.hpp"

namespace {

// The plain double pendulum header also has the Gauss-Seidel sweep of a q-dependent M, which a
// header with stage lanes does not: the speed-up compares the same sweep (Jacobi for the double
// pendulum; for the solar system both have the Gauss-Seidel sweep of a constant M), and the
// plain header's default sweep is a column of its own.
template <class S>
struct jacobi_only : S {
  static void mass_gauss_seidel_map() = delete;
};

struct leg {
  double us_per_step = 0.0, sweeps = 0.0;
  Eigen::VectorXd z;
};

volatile double sink = 0.0;

// The initial state in its own function: GCC 12 with AVX-512 was seen to miscompile a copy of
// the state made right after the generated initial_state in a function that also steps
// (docs/iterations.md, "SIMD stages").
template <class S>
[[gnu::noinline]] typename tfem::cg_stepper<S>::state_type start() {
  typename tfem::cg_stepper<S>::state_type z;
  S::initial_state(typename S::parameters{}, z.data());
  return z;
}

template <class S>
leg measure(double h, std::size_t steps) {
  tfem::newton_options o;
  o.iteration = tfem::iteration_kind::fixed_point;
  leg out;
  long sweeps = 0;
  auto run = [&] {
    tfem::cg_stepper<S> stepper({}, o);
    auto z = start<S>();
    const auto r = tfem::integrate_n_steps(stepper, z, 0.0, h, steps, [](const auto&, double) {});
    if (!r.ok()) std::fprintf(stderr, "%s: %s\n", S::model_name, r.message().c_str());
    sweeps = long(r.fixed_point_sweeps);
    out.z = z;
    sink = sink + z[0];
  };
  const double seconds = bench::cpu_seconds_per_run(run, 5, 0.2);
  out.us_per_step = 1e6 * seconds / double(steps);
  out.sweeps = double(sweeps) / double(steps);
  return out;
}

double apart(const leg& a, const leg& b) {
  return (a.z - b.z).lpNorm<Eigen::Infinity>() / b.z.lpNorm<Eigen::Infinity>();
}

template <class Lanes, class Plain>
void row(const char* name, double h, std::size_t steps, bool markdown) {
  const leg lanes = measure<Lanes>(h, steps);
  const leg jacobi = measure<jacobi_only<Plain>>(h, steps);
  const leg plain = measure<Plain>(h, steps);
  if (markdown)
    std::printf("| %s | %zu | %.2f us, %.2f | %.2f us, %.2f | %.2f us, %.2f | %.2f | %.1e |\n", name, steps,
                jacobi.us_per_step, jacobi.sweeps, plain.us_per_step, plain.sweeps, lanes.us_per_step, lanes.sweeps,
                jacobi.us_per_step / lanes.us_per_step, apart(lanes, jacobi));
  else
    std::printf("%-34s %5zu steps: plain, same sweep %8.2f us (%.2f sweeps), plain default %8.2f us (%.2f), "
                "SIMD stages %8.2f us (%.2f); speed-up %.2f, end states %.1e apart\n",
                name, steps, jacobi.us_per_step, jacobi.sweeps, plain.us_per_step, plain.sweeps, lanes.us_per_step,
                lanes.sweeps, jacobi.us_per_step / lanes.us_per_step, apart(lanes, jacobi));
}

}  // namespace

int main(int argc, char** argv) {
  const bool markdown = argc > 1 && std::strcmp(argv[1], "--markdown") == 0;
  namespace g = tfem_generated;
  if (markdown)
    std::printf("| scheme | steps | plain header, the lanes' sweep: CPU per step, sweeps per step | plain header, its default sweep | "
                "SIMD stages | speed-up at the same sweep | end states apart |\n| --- | --- | --- | --- | --- | --- | --- |\n");
  row<g::double_pendulum_k5_gauss_5_full_fixed_point_simd_stages::scheme, g::double_pendulum_k5_gauss_5_full_fixed_point::scheme>(
      "double pendulum cG(5) gauss:5", 1.5 / 24, 24, markdown);
  row<g::double_pendulum_k5_gauss_5_full_fixed_point_simd_stages::scheme, g::double_pendulum_k5_gauss_5_full_fixed_point::scheme>(
      "double pendulum cG(5) gauss:5", 1.5 / 48, 48, markdown);
  row<g::double_pendulum_k7_gauss_7_full_fixed_point_simd_stages::scheme, g::double_pendulum_k7_gauss_7_full_fixed_point::scheme>(
      "double pendulum cG(7) gauss:7", 1.5 / 24, 24, markdown);
  row<g::double_pendulum_k7_gauss_7_full_fixed_point_simd_stages::scheme, g::double_pendulum_k7_gauss_7_full_fixed_point::scheme>(
      "double pendulum cG(7) gauss:7", 1.5 / 48, 48, markdown);
  row<g::solar_system_k4_gauss_4_full_fixed_point_simd_stages::scheme, g::solar_system_k4_gauss_4_full_fixed_point::scheme>(
      "outer solar system cG(4) full form", 100.0, 1000, markdown);
  return 0;
}
