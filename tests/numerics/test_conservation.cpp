// The conservation laws of paper section 3.2, each shown by the generated steppers:
//  - energy (20) with `exact` and `discrete-gradient` quadrature, on uniform and random grids;
//  - momenta of cyclic coordinates (22) for every standard quadrature;
//  - angular momentum of Kepler (a quadratic invariant) kept by Gauss rules;
// and the eliminated form (Tables II-IV) giving the trajectory of the full form.
// Bound used for energy: |H_n - H_0| <= 1e-13 max(1, |H_0|). Where a coordinate
// grows large (a pendulum that spins), merely rounding the state to doubles moves H by up
// to eps |z| |grad H|; that floor is added and said so, and the energy of the state the
// stepper tracks (z minus its summation compensation, in long double) is checked as well.
// The energy-conserving rules (26) and (47) are refined in long double by the stepper
// (cg_stepper::set_extended_refinement); the runs without it are measured alongside.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>
#include <vector>

#include "central_force_k1_discrete_gradient.hpp"
#include "energy_run.hpp"
#include "central_force_k1_gauss_2.hpp"
#include "double_pendulum_k1_discrete_gradient.hpp"
#include "double_pendulum_k1_gauss_3.hpp"
#include "double_pendulum_k1_midpoint.hpp"
#include "fpu_k1_exact.hpp"
#include "fpu_k2_gauss_2.hpp"
#include "fpu_k2_gauss_2_full.hpp"
#include "henon_heiles_k1_exact.hpp"
#include "henon_heiles_k3_exact.hpp"
#include "kepler_k2_gauss_2.hpp"
#include "pendulum_k1_discrete_gradient.hpp"
#include "pendulum_k1_exact.hpp"

namespace {

constexpr double eps = 2.220446049250313e-16;

using tfem_test::energy_run;
using tfem_test::random_steps;
using tfem_test::run_energy;
double bound(const energy_run& r) { return tfem_test::energy_bound(r); }

std::vector<double> uniform(std::size_t n, double h) { return std::vector<double>(n, h); }

#define EXPECT_ENERGY_CONSERVED(r)                                                                      \
  do {                                                                                                  \
    ASSERT_TRUE((r).ok) << "Newton failed after " << (r).steps << " steps";                           \
    std::printf("  max |H_n - H_0| = %.3e (tracked state %.3e, rounding floor %.3e) over %zu steps\n", \
                (r).max_dH, (r).max_dH_tracked, (r).max_floor, (r).steps);                              \
    EXPECT_LE((r).max_dH_tracked, bound(r));                                                            \
    EXPECT_LE((r).max_dH, bound(r) + (r).max_floor);                                                    \
  } while (0)

TEST(EnergyConservation, PendulumExactDividedDifference1e5Steps) {
  using S = tfem_generated::pendulum_k1_exact::scheme;
  for (double h : {0.001, 0.01}) {
    const auto r = run_energy<S>(uniform(100000, h));
    EXPECT_ENERGY_CONSERVED(r);
    EXPECT_LE(r.max_dH, bound(r)) << "the pendulum stays bounded: no rounding floor needed, h = " << h;
  }
}

TEST(EnergyConservation, PendulumDiscreteGradient1e5Steps) {
  using S = tfem_generated::pendulum_k1_discrete_gradient::scheme;
  for (double h : {0.001, 0.01}) {
    const auto r = run_energy<S>(uniform(100000, h));
    EXPECT_ENERGY_CONSERVED(r);
    EXPECT_LE(r.max_dH, bound(r)) << "h = " << h;
  }
}

TEST(EnergyConservation, PendulumOnRandomSteps) {
  const auto steps = random_steps(20000, 0.001, 0.05, 2026);
  const auto a = run_energy<tfem_generated::pendulum_k1_exact::scheme>(steps);
  EXPECT_ENERGY_CONSERVED(a);
  const auto b = run_energy<tfem_generated::pendulum_k1_discrete_gradient::scheme>(steps);
  EXPECT_ENERGY_CONSERVED(b);
}

TEST(EnergyConservation, DoublePendulumFig14DiscreteGradientVersusMidpointAndGauss3) {
  // h = 0.05 up to t = 15: the midpoint rule's energy error grows to O(1) (Fig. 14), three
  // Gauss points keep it small, the discrete gradient (47) keeps it at round-off.
  const auto steps = uniform(300, 0.05);
  const auto dg = run_energy<tfem_generated::double_pendulum_k1_discrete_gradient::scheme>(steps);
  EXPECT_ENERGY_CONSERVED(dg);
  const auto mid = run_energy<tfem_generated::double_pendulum_k1_midpoint::scheme>(steps);
  const auto g3 = run_energy<tfem_generated::double_pendulum_k1_gauss_3::scheme>(steps);
  std::printf("  midpoint max |dH| = %.3e, gauss:3 max |dH| = %.3e\n", mid.max_dH, g3.max_dH);
  EXPECT_GT(mid.max_dH, 1.0);
  EXPECT_LT(g3.max_dH, 0.1);
}

TEST(EnergyConservation, DoublePendulumDiscreteGradient1e5StepsAndRandomSteps) {
  using S = tfem_generated::double_pendulum_k1_discrete_gradient::scheme;
  // Over 1e5 steps (t = 100) the double pendulum is chaotic and spins (|p| up to ~30). Solved
  // in double only, the residual's own rounding, eps |d| per component, moves H by
  // ~eps |grad H| |d| per step, a random walk (measured 2.9e-14..1.5e-13 depending on the
  // build). The stepper's long double refinement of (47) removes it; both are printed.
  const auto r = run_energy<S>(uniform(100000, 0.001));
  EXPECT_ENERGY_CONSERVED(r);
  const auto plain = run_energy<S>(uniform(100000, 0.001), false);
  ASSERT_TRUE(plain.ok);
  std::printf("  1e5 steps, tracked max |H_n - H_0|: refined %.3e, without refinement %.3e\n", r.max_dH_tracked,
              plain.max_dH_tracked);
  const auto q = run_energy<S>(random_steps(20000, 0.001, 0.005, 7));
  EXPECT_ENERGY_CONSERVED(q);
  // Steps up to 0.02: without the refinement this random walk reached 1.7e-13.
  const auto w = run_energy<S>(random_steps(20000, 0.001, 0.02, 7));
  EXPECT_ENERGY_CONSERVED(w);
  const auto w_plain = run_energy<S>(random_steps(20000, 0.001, 0.02, 7), false);
  std::printf("  steps in [0.001, 0.02]: tracked max |dH| refined %.3e, without refinement %.3e\n", w.max_dH_tracked,
              w_plain.max_dH_tracked);
}

TEST(EnergyConservation, PolynomialHamiltoniansWithExactGauss) {
  const auto a = run_energy<tfem_generated::henon_heiles_k1_exact::scheme>(uniform(10000, 0.1));
  EXPECT_ENERGY_CONSERVED(a);
  const auto b = run_energy<tfem_generated::henon_heiles_k3_exact::scheme>(uniform(10000, 0.1));
  EXPECT_ENERGY_CONSERVED(b);
  // FPU, stiff springs omega = 50, h omega = 0.5; eliminated form.
  const auto c = run_energy<tfem_generated::fpu_k1_exact::scheme>(uniform(10000, 0.01));
  EXPECT_ENERGY_CONSERVED(c);
}

template <class S>
double max_invariant_drift(int which, double h, std::size_t n) {
  tfem::cg_stepper<S> st;
  typename tfem::cg_stepper<S>::state_type z;
  S::initial_state(st.parameters(), z.data());
  double inv0[S::n_invariants > 0 ? S::n_invariants : 1], inv[S::n_invariants > 0 ? S::n_invariants : 1];
  S::invariants(st.parameters(), z.data(), inv0);
  double drift = 0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(st.do_step(z, i * h, h).status, tfem::newton_status::converged);
    S::invariants(st.parameters(), z.data(), inv);
    drift = std::fmax(drift, std::fabs(inv[which] - inv0[which]));
  }
  return drift;
}

TEST(CyclicCoordinate, CentralForceMomentumIsConstantForStandardQuadrature) {
  // theta is cyclic: dH/dtheta = 0 at every quadrature point, so (22) gives p_theta(t_n) =
  // p_theta(t_{n-1}) exactly (the residual's p_theta row is d_p_theta alone).
  using S = tfem_generated::central_force_k1_gauss_2::scheme;
  EXPECT_EQ(max_invariant_drift<S>(0, 0.01, 5000), 0.0);
}

TEST(CyclicCoordinate, DiscreteGradientDoesNotKeepIt) {
  // (47) adds c d to the midpoint gradient, and d has a theta component: the theta row of
  // the rule is c d_theta, not 0, so p_theta drifts (slightly). Documented, not a bug.
  using S = tfem_generated::central_force_k1_discrete_gradient::scheme;
  const double drift = max_invariant_drift<S>(0, 0.01, 5000);
  std::printf("  p_theta drift with (47): %.3e\n", drift);
  EXPECT_GT(drift, 1e-12);
  EXPECT_LT(drift, 1e-4);
}

TEST(QuadraticInvariant, KeplerAngularMomentumWithGaussIsRoundOff) {
  // Gauss collocation (cG(k) with gauss:k) conserves quadratic invariants; 10 periods, e = 0.6.
  using S = tfem_generated::kepler_k2_gauss_2::scheme;
  const double drift = max_invariant_drift<S>(2, 0.01, 6283);
  std::printf("  angular momentum drift: %.3e\n", drift);
  EXPECT_LE(drift, 1e-14);
}

TEST(EliminatedForm, GivesTheTrajectoryOfTheFullForm) {
  using E = tfem_generated::fpu_k2_gauss_2::scheme;
  using F = tfem_generated::fpu_k2_gauss_2_full::scheme;
  static_assert(E::n_unknowns == 2 * E::ndof && F::n_unknowns == 2 * F::n_state, "forms as expected");
  tfem::cg_stepper<E> se;
  tfem::cg_stepper<F> sf;
  tfem::cg_stepper<E>::state_type ze;
  tfem::cg_stepper<F>::state_type zf;
  E::initial_state(se.parameters(), ze.data());
  F::initial_state(sf.parameters(), zf.data());
  double diff = 0, scale = 0;
  const double h = 0.002;  // h omega = 0.1
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(se.do_step(ze, i * h, h).status, tfem::newton_status::converged);
    ASSERT_EQ(sf.do_step(zf, i * h, h).status, tfem::newton_status::converged);
    diff = std::fmax(diff, (ze - zf).lpNorm<Eigen::Infinity>());
    scale = std::fmax(scale, ze.lpNorm<Eigen::Infinity>());
  }
  std::printf("  max |z_eliminated - z_full| = %.3e (|z| up to %.3f) over 1000 steps\n", diff, scale);
  EXPECT_LE(diff, 1e-12 * scale);
}

TEST(DividedDifference, ForceIsAccurateToAFewUlpsAtTinyStepsAndTurningPoints) {
  // int_0^1 dV/dq for V = -m g l cos q, from q1 to q1 + delta, in closed form without
  // cancellation: m g l 2 sin((q1 + q2)/2) sin(delta/2) / delta, in long double.
  using S = tfem_generated::pendulum_k1_exact::scheme;
  const S::parameters P;
  const long double mgl = static_cast<long double>(P.m) * P.g * P.l;
  double worst = 0;
  for (double q1 : {M_PI / 2, 1e-3, 0.0, 2.5, -1.2}) {
    for (double delta : {0.3, 1e-2, 1e-4, 1e-6, 1e-9, 1e-12, -1e-7}) {
      const double za[2] = {q1, 0.7};
      double value, slope;
      tfem::forms::divided_difference<S, double, true>(P, za, 0, delta, value, slope);
      const long double a = q1, b = static_cast<long double>(q1) + delta;
      const long double ref = mgl * 2 * std::sin((a + b) / 2) * std::sin((b - a) / 2) / (b - a);
      const double ulps = std::fabs(value - static_cast<double>(ref)) /
                          (eps * std::fmax(std::fabs(static_cast<double>(ref)), 1e-300));
      worst = std::fmax(worst, ref == 0 ? 0 : ulps);
      EXPECT_LE(ulps, 4.0) << "q1 = " << q1 << ", delta = " << delta << ": " << value << " vs "
                           << static_cast<double>(ref);
    }
  }
  std::printf("  worst force error: %.2f ulps\n", worst);
}

}  // namespace
