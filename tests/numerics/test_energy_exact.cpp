// `discrete-gradient` for k > 1: k-point Gauss collocation with the scalar energy
// correction of the stage gradients (runtime/tfem/forms/energy_correction.hpp), and
// `discrete-gradient:N`, the same correction on cG(k) with N > k Gauss points. H is kept
// to round-off for non-polynomial H, over 1e5 steps and random step sequences, and the
// end-point order stays 2k (pendulum against its exact solution), k = 1..6.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>
#include <vector>

#include "dg_double_pendulum_k2.hpp"
#include "dg_double_pendulum_k3.hpp"
#include "double_pendulum_k2_gauss_2.hpp"
#include "double_pendulum_k3_gauss_3.hpp"
#include "kepler_k2_gauss_2.hpp"
#include "dg_kepler_k2.hpp"
#include "dg_pendulum_k2.hpp"
#include "dg_pendulum_k3.hpp"
#include "dg_pendulum_k4.hpp"
#include "dg_pendulum_k1_discrete_gradient_2.hpp"
#include "dg_pendulum_k2_discrete_gradient_3.hpp"
#include "dg_pendulum_k5_discrete_gradient.hpp"
#include "dg_pendulum_k6_discrete_gradient.hpp"
#include "dg_pendulum_k5_gauss_5.hpp"
#include "pendulum_k1_discrete_gradient.hpp"
#include "pendulum_k2_gauss_2.hpp"
#include "dg_solar_system_k2.hpp"
#include "energy_run.hpp"
#include "pendulum_order.hpp"

namespace {

using pendulum2 = tfem_generated::pendulum_k2_discrete_gradient::scheme;
using pendulum3 = tfem_generated::pendulum_k3_discrete_gradient::scheme;
using pendulum4 = tfem_generated::pendulum_k4_discrete_gradient::scheme;
using pendulum5 = tfem_generated::pendulum_k5_discrete_gradient_fixed_point::scheme;
using pendulum6 = tfem_generated::pendulum_k6_discrete_gradient_fixed_point::scheme;
// k = 1: the rule (47) (the committed header of generated/).
using pendulum1 = tfem_generated::pendulum_k1_discrete_gradient::scheme;
// N = k + 1 Gauss points.
using pendulum1_n2 = tfem_generated::pendulum_k1_discrete_gradient_2_fixed_point::scheme;
using pendulum2_n3 = tfem_generated::pendulum_k2_discrete_gradient_3_fixed_point::scheme;

// The conservation tests' bound: |H_n - H_0| <= 1e-13 max(1, |H_0|).
double bound(double H0) { return 1e-13 * std::fmax(1.0, std::fabs(H0)); }


TEST(EnergyExact, EndPointOrderIs2k) {
  EXPECT_NEAR(tfem_test::pendulum_order<pendulum2>({0.16, 0.08, 0.04, 0.02}), 4.0, 0.2);
  EXPECT_NEAR(tfem_test::pendulum_order<pendulum3>({0.08, 0.06, 0.04, 0.03}), 6.0, 0.2);
  EXPECT_NEAR(tfem_test::pendulum_order<pendulum4>({0.16, 0.12, 0.1, 0.08}), 8.0, 0.2);
}

// k = 1 (the rule (47)) and k = 5, 6: with them every k = 1..6. For k = 5, 6 the steps run
// from the largest at which the sweeps still bring H to round-off (h = 0.25; at 0.32 they
// stall at 5e-11 .. 2e-10, docs/energy-exact.md) down to the plateau, which is 1e-15 .. 1e-14 here (k = 6,
// h <= 0.1), so errors above 1e-13 count. Measured: 10.59 (k = 5, h = 0.25 .. 0.089) and
// 11.46 (k = 6, h = 0.25 .. 0.125), not within 0.2 of 2k: over this range the error is not
// yet a clean power of h (k = 5: larger at h = 0.222 than at 0.25), and below it the
// plateau comes first.
// Asserted: within 0.8 of 2k, which still catches a lost order (2k - 2).
TEST(EnergyExact, EndPointOrderIs2kForK1K5K6) {
  EXPECT_NEAR(tfem_test::pendulum_order<pendulum1>({0.1, 0.05, 0.02, 0.01, 0.005}), 2.0, 0.2);
  std::vector<double> hs;
  for (const int n : {32, 36, 40, 44, 50, 56, 64, 72, 80, 90, 100}) hs.push_back(8.0 / n);
  EXPECT_NEAR(tfem_test::pendulum_order<pendulum5>(hs, 1e-13), 10.0, 0.8);
  EXPECT_NEAR(tfem_test::pendulum_order<pendulum6>(hs, 1e-13), 12.0, 0.8);
}

// k = 5 in a setting where gauss:5 shows its order cleanly: a smaller swing (q0 = 0.5) over
// a longer time (T = 80), h = 0.25 .. 0.1, every error above 3e-13. Measured: gauss:5 9.88,
// discrete-gradient k = 5 9.20 (its error 0.54x gauss:5's at h = 0.25, 1.03x at h = 0.1: the
// correction's share still grows as h falls); so the corrected rule is not yet in its
// asymptotic range where gauss:5 is, and the fits above (10.59 at T = 8) say no more than
// this. Asserted: gauss:5 within 0.2 of 10 (the setting is sound), the corrected rule within
// 0.9 of 10 (a lost order would give about 8).
TEST(EnergyExact, OrderK5BesideGaussInASmallerSwing) {
  const std::vector<double> hs = {0.25, 0.2, 0.16, 0.125, 0.1};
  EXPECT_NEAR(tfem_test::pendulum_order_at<tfem_generated::pendulum_k5_gauss_5_fixed_point::scheme>(hs, 80.0, 0.5), 10.0,
              0.2);
  EXPECT_NEAR(tfem_test::pendulum_order_at<pendulum5>(hs, 80.0, 0.5), 10.0, 0.9);
}

// discrete-gradient:N with N = k + 1 (cG(k) with N Gauss points, HBVM(k, N), corrected): the
// order stays 2k.
TEST(EnergyExact, MorePointsKeepTheOrder2k) {
  EXPECT_NEAR(tfem_test::pendulum_order<pendulum1_n2>({0.1, 0.05, 0.02, 0.01, 0.005}), 2.0, 0.2);
  EXPECT_NEAR(tfem_test::pendulum_order<pendulum2_n3>({0.16, 0.08, 0.04, 0.02}), 4.0, 0.2);
}

template <class S>
void expect_energy_kept(const char* what, const std::vector<double>& steps, double relative_bound = 1e-13) {
  const auto r = tfem_test::run_energy<S>(steps);
  ASSERT_TRUE(r.ok) << what;
  std::printf("%s k = %d, %s: %zu steps, max |H_n - H_0| = %.3g (H0 = %.6g)\n", S::quadrature_name, S::k, what, r.steps,
              r.max_dH, r.H0);
  EXPECT_LE(r.max_dH, relative_bound / 1e-13 * bound(r.H0)) << what;
}

TEST(EnergyExact, PendulumOver1e5Steps) {
  expect_energy_kept<pendulum3>("pendulum, h = 0.05", std::vector<double>(100000, 0.05));
}

TEST(EnergyExact, PendulumOverRandomSteps) {
  expect_energy_kept<pendulum2>("pendulum, random h in [0.005, 0.08]", tfem_test::random_steps(20000, 0.005, 0.08, 7));
}

TEST(EnergyExact, MorePointsPendulumOver1e5Steps) {
  expect_energy_kept<pendulum2_n3>("pendulum, N = 3, h = 0.05", std::vector<double>(100000, 0.05));
}

TEST(EnergyExact, MorePointsPendulumOverRandomSteps) {
  expect_energy_kept<pendulum1_n2>("pendulum, N = 2, random h in [0.005, 0.08]",
                                   tfem_test::random_steps(20000, 0.005, 0.08, 7));
  expect_energy_kept<pendulum2_n3>("pendulum, N = 3, random h in [0.005, 0.08]",
                                   tfem_test::random_steps(20000, 0.005, 0.08, 7));
}

TEST(EnergyExact, KeplerE06Over1e5Steps) {
  // models/kepler.toml: e = 0.6, H0 = -1/2.
  expect_energy_kept<tfem_generated::kepler_k2_discrete_gradient::scheme>("Kepler e = 0.6, h = 0.02",
                                                                          std::vector<double>(100000, 0.02));
}

// The double pendulum spins (|q| grows to ~200 over these runs, H0 = -1.8e-15), so rounding
// the state to doubles alone moves H by up to eps |q| |dH/dq| per component, ~1e-13: the
// double states' |H_n - H_0| is bounded by the representation floor of energy_run.hpp (as
// for the rule (47), test_conservation.cpp), and the 1e-13 is asserted on the tracked states
// z_n - compensation, whose end values cg_stepper::refine moves onto the tracked energy with
// the generated hamiltonian_difference in long double. Measured (k = 2 / k = 3): tracked
// 1.4e-15 / 1.7e-15 over the random steps, 1.4e-14 / 1.9e-14 over 1e5 steps of h = 0.01;
// without the refinement 2.7e-13 / 3.5e-13 and 6.6e-13 / 6.3e-13 (mu holds H = H_0 only in
// double values of H at the double-rounded end value).
template <class S>
void expect_tracked_energy_kept(const char* what, const std::vector<double>& steps) {
  static_assert(tfem::cg_stepper<S>::supports_extended_refinement, "hamiltonian_difference is emitted for k > 1");
  const auto r = tfem_test::run_energy<S>(steps);
  ASSERT_TRUE(r.ok) << what;
  std::printf("%s k = %d, %s: %zu steps, max |H_n - H_0| = %.3g, tracked %.3g, rounding floor %.3g (H0 = %.6g)\n",
              S::quadrature_name, S::k, what, r.steps, r.max_dH, r.max_dH_tracked, r.max_floor, r.H0);
  EXPECT_LE(r.max_dH_tracked, bound(r.H0)) << what;
  EXPECT_LE(r.max_dH, bound(r.H0) + r.max_floor) << what;
}

TEST(EnergyExact, DoublePendulumOverRandomSteps) {
  const auto steps = tfem_test::random_steps(20000, 0.002, 0.02, 11);
  expect_tracked_energy_kept<tfem_generated::double_pendulum_k2_discrete_gradient::scheme>(
      "double pendulum, random h in [0.002, 0.02]", steps);
  expect_tracked_energy_kept<tfem_generated::double_pendulum_k3_discrete_gradient::scheme>(
      "double pendulum, random h in [0.002, 0.02]", steps);
}

TEST(EnergyExact, DoublePendulumOver1e5Steps) {
  const std::vector<double> steps(100000, 0.01);
  expect_tracked_energy_kept<tfem_generated::double_pendulum_k2_discrete_gradient::scheme>(
      "double pendulum, h = 0.01", steps);
  expect_tracked_energy_kept<tfem_generated::double_pendulum_k3_discrete_gradient::scheme>(
      "double pendulum, h = 0.01", steps);
}

// The cost of discrete-gradient:k against gauss:k per step, with the end-value refinement
// (the default) and without it (set_extended_refinement(false)): 20 000 steps of the
// scene's h (double pendulum 0.01), best of 5, the three runs interleaved.
template <class Gauss, class Corrected>
void cost_against_gauss(const char* name, double h) {
  double gauss = 1e30, plain = 1e30, refined = 1e30;
  for (int r = 0; r < 5; ++r) {
    gauss = std::min(gauss, tfem_test::seconds_per_step<Gauss>(h, 20000, true));
    plain = std::min(plain, tfem_test::seconds_per_step<Corrected>(h, 20000, false));
    refined = std::min(refined, tfem_test::seconds_per_step<Corrected>(h, 20000, true));
  }
  ASSERT_GT(gauss, 0.0);
  ASSERT_GT(plain, 0.0);
  ASSERT_GT(refined, 0.0);
  std::printf("  %s, h = %g, ns per step: gauss:%d %.0f, discrete-gradient:%d without refinement %.0f (x%.2f), "
              "refined %.0f (x%.2f)\n", name, h, Gauss::k, gauss * 1e9, Corrected::k, plain * 1e9, plain / gauss,
              refined * 1e9, refined / gauss);
}

TEST(EnergyExact, DISABLED_CostPerStepAgainstGauss) {
  cost_against_gauss<tfem_generated::pendulum_k2_gauss_2::scheme, pendulum2>("pendulum", 0.1);
  cost_against_gauss<tfem_generated::kepler_k2_gauss_2::scheme, tfem_generated::kepler_k2_discrete_gradient::scheme>(
      "Kepler", 0.01);
  cost_against_gauss<tfem_generated::double_pendulum_k2_gauss_2::scheme,
                     tfem_generated::double_pendulum_k2_discrete_gradient::scheme>("double pendulum", 0.01);
  cost_against_gauss<tfem_generated::double_pendulum_k3_gauss_3::scheme,
                     tfem_generated::double_pendulum_k3_discrete_gradient::scheme>("double pendulum", 0.01);
}

TEST(EnergyExact, OuterSolarSystemOver1e5Steps) {
  expect_energy_kept<tfem_generated::solar_system_k2_discrete_gradient::scheme>("outer solar system, h = 10 days",
                                                                                std::vector<double>(100000, 10.0));
}

// The correction is solved inside the fixed point only: the tangent-based iterations are
// not offered for it.
TEST(EnergyExact, OnlyTheFixedPointIsOffered) {
  EXPECT_TRUE(tfem::cg_stepper<pendulum2>::supports(tfem::iteration_kind::fixed_point));
  EXPECT_FALSE(tfem::cg_stepper<pendulum2>::supports(tfem::iteration_kind::newton));
  EXPECT_FALSE(tfem::cg_stepper<pendulum2>::supports(tfem::iteration_kind::simplified_newton));
}

// The same header with its split gradient hidden: the runtime falls back to the Jacobi-style
// corrected map (a member of another signature hides the base's).
template <class S>
struct jacobi_corrected : S {
  static void gradient_q() = delete;
};

struct sweep_run {
  Eigen::Matrix<double, 2, 1> z;
  long sweeps = 0;
  double max_dH = 0, H0 = 0;
  bool ok = true;
};

template <class S>
sweep_run run_sweeps(double h, int n) {
  tfem::cg_stepper<S> stepper;
  typename tfem::cg_stepper<S>::state_type z;
  S::initial_state(stepper.parameters(), z.data());
  const double H0 = S::hamiltonian(stepper.parameters(), z.data());
  sweep_run r;
  r.H0 = H0;
  for (int i = 0; i < n; ++i) {
    const auto rep = stepper.do_step(z, i * h, h);
    r.ok = r.ok && rep.status == tfem::newton_status::converged;
    r.sweeps += rep.sweeps;
    r.max_dH = std::fmax(r.max_dH, std::fabs(S::hamiltonian(stepper.parameters(), z.data()) - H0));
  }
  r.z = z;
  return r;
}

// H = T(p) + V(q): the corrected map swept Gauss-Seidel style
// (forms::corrected_stage_gauss_seidel_map) solves the same equations as the Jacobi-style
// one, so both end on the same state (to the iteration's round-off: the bound 1e-12 of the
// iterations' tests, tests/numerics/test_iterations.cpp) with the energy kept, in fewer
// sweeps: measured 0.63 (h = 0.01) and 0.59 (h = 0.05); the bound 0.75 leaves room for another
// machine's rounding; Jacobi sweeps again would give 1.
TEST(EnergyExact, GaussSeidelCorrectedSweepSameStateFewerSweeps) {
  static_assert(tfem::has_split_gradient<pendulum2>::value && !tfem::has_split_gradient<jacobi_corrected<pendulum2>>::value);
  for (const double h : {0.01, 0.05}) {
    const auto gs = run_sweeps<pendulum2>(h, 2000);
    const auto jacobi = run_sweeps<jacobi_corrected<pendulum2>>(h, 2000);
    ASSERT_TRUE(gs.ok && jacobi.ok) << "h = " << h;
    const double distance = (gs.z - jacobi.z).lpNorm<Eigen::Infinity>() / jacobi.z.lpNorm<Eigen::Infinity>();
    const double ratio = double(gs.sweeps) / double(jacobi.sweeps);
    std::printf("h = %g: corrected sweeps per step Gauss-Seidel %.2f, Jacobi %.2f (ratio %.2f); states %.1e apart; "
                "max |dH| %.1e and %.1e\n",
                h, gs.sweeps / 2000.0, jacobi.sweeps / 2000.0, ratio, distance, gs.max_dH, jacobi.max_dH);
    EXPECT_LE(distance, 1e-12) << "h = " << h;
    EXPECT_LE(ratio, 0.75) << "h = " << h;
    EXPECT_LE(gs.max_dH, bound(gs.H0)) << "h = " << h;
    EXPECT_LE(jacobi.max_dH, bound(jacobi.H0)) << "h = " << h;
  }
}

// The scalar mu follows the energy identity of the stages (forms::energy_identity_mu), so it
// does not slow the sweeps' contraction: the corrected Gauss-Seidel sweep needs about as many
// sweeps per step as plain gauss:2 (the same fixed-point form without mu) on the same
// trajectory. Measured 0.96, 0.99, 1.00 at h = 0.01, 0.05, 0.1 (before increments below the
// jitter that mu's rounding gives the stages counted as round-off, stage_slopes::floor: 1.22,
// 1.04, 1.04; with a Newton step on H(z_end) per sweep instead, 10.23 against 6.34 sweeps at
// h = 0.1: 1.61); bound 1.2.
TEST(EnergyExact, CorrectionCostsFewSweepsMoreThanGauss) {
  using gauss2 = tfem_generated::pendulum_k2_gauss_2::scheme;
  for (const double h : {0.01, 0.05, 0.1}) {
    const auto corrected = run_sweeps<pendulum2>(h, 2000);
    const auto plain = run_sweeps<gauss2>(h, 2000);
    ASSERT_TRUE(corrected.ok && plain.ok) << "h = " << h;
    const double ratio = double(corrected.sweeps) / double(plain.sweeps);
    std::printf("h = %g: sweeps per step, discrete-gradient %.2f, gauss:2 %.2f (ratio %.2f)\n", h,
                corrected.sweeps / 2000.0, plain.sweeps / 2000.0, ratio);
    EXPECT_LE(ratio, 1.2) << "h = " << h;
  }
}

}  // namespace
