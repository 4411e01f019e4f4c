// Stage gradients in SIMD lanes (tfem gen --simd-stages, tfem/forms/stage_lanes.hpp) against
// the plain header of the same scheme, both driven by cg_stepper's fixed point: the same
// sweeps and the same end state up to the last-bit differences of xsimd's sin and cos, and
// a fault in a stage lane stops the step as the scalar kernel's fault does.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>

#include "../numerics/energy_run.hpp"
#include "lanes_dg_double_pendulum_k3.hpp"
#include "lanes_double_pendulum_k5.hpp"
#include "lanes_pendulum_k3.hpp"
#include "lanes_solar_system_k2.hpp"
#include "plain_dg_double_pendulum_k3.hpp"
#include "plain_double_pendulum_k5.hpp"
#include "plain_pendulum_k3.hpp"
#include "plain_solar_system_k2.hpp"

namespace {

// The plain double pendulum header also has the Gauss-Seidel sweep of a q-dependent M, which a
// header with stage lanes does not (generator/src/emit.cpp, mass_gauss_seidel): compare the
// same Jacobi sweep.
template <class S>
struct jacobi_only : S {
  static void mass_gauss_seidel_map() = delete;
};

template <class S>
struct outcome {
  typename tfem::cg_stepper<S>::state_type z;
  tfem::integrate_result result;
};

template <class S>
outcome<S> run(double h, std::size_t n, typename S::parameters P = {}) {
  tfem::newton_options o;
  o.iteration = tfem::iteration_kind::fixed_point;
  tfem::cg_stepper<S> stepper(P, o);
  outcome<S> out;
  S::initial_state(P, out.z.data());
  out.result = tfem::integrate_n_steps(stepper, out.z, 0.0, h, n, [](const auto&, double) {});
  return out;
}

// Each step's rounding differences are ~eps relative; they grow with the problem's own
// sensitivity (the double pendulum's is largest: 2e-13 relative after 1.5 time units measured
// between two compilations of the same scalar code with and without FMA contraction). The
// sweep counts may differ where a rounding decides a stop: at most 1% of the sweeps.
template <class Lanes, class Plain>
void expect_same_run(const char* name, double h, std::size_t n, double tolerance) {
  static_assert(Lanes::n_quad == Plain::n_quad && Lanes::k == Plain::k);
  const auto lanes = run<Lanes>(h, n);
  const auto plain = run<Plain>(h, n);
  ASSERT_TRUE(lanes.result.ok()) << name << ": " << lanes.result.message();
  ASSERT_TRUE(plain.result.ok()) << name << ": " << plain.result.message();
  const double scale = plain.z.template lpNorm<Eigen::Infinity>();
  const double apart = (lanes.z - plain.z).template lpNorm<Eigen::Infinity>() / scale;
  const double sweeps_lanes = double(lanes.result.fixed_point_sweeps), sweeps_plain = double(plain.result.fixed_point_sweeps);
  std::printf("%s: %zu steps of h = %g, sweeps per step %.3f (lanes) / %.3f (plain), end states %.1e apart (relative)\n",
              name, n, h, sweeps_lanes / double(n), sweeps_plain / double(n), apart);
  EXPECT_LE(apart, tolerance) << name;
  EXPECT_LE(std::fabs(sweeps_lanes - sweeps_plain), 0.01 * sweeps_plain) << name;
}

TEST(StageLanes, DoublePendulumGauss5FollowsThePlainHeader) {
  namespace g = tfem_generated;
  expect_same_run<g::double_pendulum_k5_gauss_5_full_fixed_point_simd_stages::scheme, jacobi_only<g::double_pendulum_k5_gauss_5_full_fixed_point::scheme>>(
      "double pendulum cG(5) gauss:5", 1.5 / 48, 48, 1e-12);
}

TEST(StageLanes, PendulumGauss3FollowsThePlainHeader) {
  namespace g = tfem_generated;
  expect_same_run<g::pendulum_k3_gauss_3_full_fixed_point_simd_stages::scheme, g::pendulum_k3_gauss_3_full_fixed_point::scheme>("pendulum cG(3) gauss:3", 0.1, 800,
                                                                             1e-13);
}

// H = T(p) + V(q): the Gauss-Seidel sweep, both halves of the gradient in lanes.
TEST(StageLanes, SolarSystemGaussSeidelSweepFollowsThePlainHeader) {
  namespace g = tfem_generated;
  static_assert(tfem::has_gauss_seidel_map<g::solar_system_k2_gauss_2_full_fixed_point_simd_stages::scheme>::value);
  expect_same_run<g::solar_system_k2_gauss_2_full_fixed_point_simd_stages::scheme, g::solar_system_k2_gauss_2_full_fixed_point::scheme>(
      "outer solar system cG(2) gauss:2", 10.0, 2000, 1e-13);
}

// discrete-gradient with k points: the energy correction's sweeps take their stage gradients
// from the lanes too (forms::stage_gradients). The same sweeps and end states as the plain
// header, and the bound of tests/numerics/test_energy_exact.cpp on the tracked energy,
// 1e-13 max(1, |H_0|), over 1e4 random steps.
TEST(StageLanes, DiscreteGradientKeepsTheEnergyInLanes) {
  namespace g = tfem_generated;
  using Lanes = g::double_pendulum_k3_discrete_gradient_full_fixed_point_simd_stages::scheme;
  using Plain = g::double_pendulum_k3_discrete_gradient_full_fixed_point::scheme;
  static_assert(tfem::forms::has_own_stage_gradients<Lanes>::value && !tfem::forms::has_own_stage_gradients<Plain>::value);
  expect_same_run<Lanes, Plain>("double pendulum cG(3) discrete-gradient", 0.01, 150, 1e-12);
  const auto steps = tfem_test::random_steps(10000, 0.002, 0.02, 11);
  const auto r = tfem_test::run_energy<Lanes>(steps);
  ASSERT_TRUE(r.ok);
  const double bound = 1e-13 * std::fmax(1.0, std::fabs(r.H0));
  std::printf("double pendulum cG(3) discrete-gradient, SIMD stages, %zu random steps: max |H_n - H_0| = %.3g, "
              "tracked %.3g, rounding floor %.3g (H0 = %.6g)\n", r.steps, r.max_dH, r.max_dH_tracked, r.max_floor, r.H0);
  EXPECT_LE(r.max_dH_tracked, bound);
  EXPECT_LE(r.max_dH, bound + r.max_floor);
}

// A mass matrix that is not positive definite in every stage lane (m00 = 2 M l^2 < 0): the
// step fails on its first sweep, as with the plain header, and leaves the state as it was.
TEST(StageLanes, AFaultInTheLanesFailsTheStep) {
  namespace g = tfem_generated;
  using S = g::double_pendulum_k5_gauss_5_full_fixed_point_simd_stages::scheme;
  S::parameters P;
  P.M = -1.0;
  tfem::newton_options o;
  o.iteration = tfem::iteration_kind::fixed_point;
  tfem::cg_stepper<S> stepper(P, o);
  // z0 from its own initial_state call, not as a copy of z: GCC 12.2 at -O2 with AVX-512
  // (-march=x86-64-v4) miscompiles that copy here (its SLP vectorizer broadcasts q into the
  // copy's p entries; -fno-tree-slp-vectorize or AVX2 give the right copy).
  tfem::cg_stepper<S>::state_type z, z0;
  S::initial_state(P, z.data());
  S::initial_state(P, z0.data());
  const auto report = stepper.do_step(z, 0.0, 0.01);
  EXPECT_NE(report.status, tfem::newton_status::converged);
  EXPECT_EQ((z - z0).template lpNorm<Eigen::Infinity>(), 0.0);
  using Plain = g::double_pendulum_k5_gauss_5_full_fixed_point::scheme;
  Plain::parameters Q;
  Q.M = -1.0;
  tfem::cg_stepper<Plain> plain(Q, o);
  auto y = z0;
  EXPECT_EQ(plain.do_step(y, 0.0, 0.01).status, report.status);
}

}  // namespace
