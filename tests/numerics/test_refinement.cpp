// The extended-precision refinement of the energy-conserving rules (26) and (47) in
// cg_stepper and the generated difference kernel they rest on: that they are used (the tests
// can fail), how accurate the kernel is, and what both cost per step.
//   build/tests/numerics/test_numerics --gtest_filter='ExtendedRefinement.*:EnergyDifference.*' --gtest_also_run_disabled_tests
// runs the timing as well (disabled by default: timings are no test, and it takes seconds).
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <tfem/cg_stepper.hpp>

#include "double_pendulum_k1_discrete_gradient.hpp"
#include "double_pendulum_k1_gauss_3.hpp"
#include "kepler_k1_discrete_gradient.hpp"
#include "pendulum_k1_discrete_gradient.hpp"
#include "energy_run.hpp"
#include "pendulum_k1_exact.hpp"

namespace {

using S = tfem_generated::double_pendulum_k1_discrete_gradient::scheme;

static_assert(tfem::cg_stepper<S>::supports_extended_refinement, "(47) has residual<long double>");
static_assert(tfem::cg_stepper<tfem_generated::pendulum_k1_exact::scheme>::supports_extended_refinement,
              "(26) has residual<long double>");
static_assert(!tfem::cg_stepper<tfem_generated::double_pendulum_k1_gauss_3::scheme>::supports_extended_refinement,
              "standard rules do not");

// Per step, the tracked state's H (in long double) changes by the long double rounding only
// with the refinement, and by ~eps |grad H| |d| without: the random walk of the latter is the
// 1.5e-13 of 1e5 steps (test_conservation.cpp).
TEST(ExtendedRefinement, IsUsedAndPerStepEnergyChangeIsLongDoubleRoundOff) {
  auto max_step_change = [](bool on) {
    tfem::cg_stepper<S> st;
    st.set_extended_refinement(on);
    tfem::cg_stepper<S>::state_type z;
    S::initial_state(st.parameters(), z.data());
    auto tracked_H = [&] {
      long double zl[S::n_state];
      for (int i = 0; i < S::n_state; ++i) zl[i] = static_cast<long double>(z[i]) - st.compensation()[i];
      return S::hamiltonian(st.parameters(), zl);
    };
    long double H = tracked_H();
    double worst = 0;
    for (int n = 0; n < 2000; ++n) {
      EXPECT_EQ(st.do_step(z, 0.01 * n, 0.01).status, tfem::newton_status::converged);
      const long double Hn = tracked_H();
      worst = std::fmax(worst, static_cast<double>(std::fabs(Hn - H)));
      H = Hn;
    }
    return worst;
  };
  const double on = max_step_change(true), off = max_step_change(false);
  std::printf("  max per-step |H_{n+1} - H_n| (h = 0.01, 2000 steps): refined %.3e, without %.3e\n", on, off);
  EXPECT_LE(on, 1e-16);
  EXPECT_GE(off, 10 * on) << "the refinement should be measurably better";
}

// The refinement's residual is tested on a fixed input as well: residual<double> must be
// residual() (the Newton iteration is unchanged), and the long double one agrees with it to
// double rounding.
TEST(ExtendedRefinement, LongDoubleResidualIsTheSameRule) {
  const S::parameters P;
  const double z1[4] = {1.3, -0.4, 2.0, -7.5}, h = 0.01;
  // A long and a short step (the difference kernel serves both).
  for (double scale : {1.0, 0.01}) {
    const double d[4] = {0.012 * scale, -0.03 * scale, 0.2 * scale, 0.05 * scale};
    double R[4], Rt[4], K[16];
    ASSERT_EQ(S::residual(P, z1, d, h, R), 0);
    ASSERT_EQ(S::residual_tangent(P, z1, d, h, Rt, K), 0);
    long double z1l[4], dl[4], Rl[4];
    for (int i = 0; i < 4; ++i) {
      z1l[i] = z1[i];
      dl[i] = d[i];
    }
    ASSERT_EQ(S::residual<long double>(P, z1l, dl, h, Rl), 0);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(R[i], Rt[i]);
      EXPECT_NEAR(static_cast<double>(Rl[i]), R[i], 1e-14) << "scale " << scale << ", i = " << i;
    }
  }
}

// The same rule with none of the round-off treatment: H(z + d) - H(z) as two values of H in
// double, no refinement. The baseline of the cost below (docs/energy-exact.md).
template <class Scheme>
struct untreated : Scheme {
  template <class T = double>
  static T hamiltonian_difference(const typename Scheme::parameters& P, const T* z, const T* d) {
    T z2[Scheme::n_state];
    for (int i = 0; i < Scheme::n_state; ++i) z2[i] = z[i] + d[i];
    return Scheme::hamiltonian(P, z2) - Scheme::hamiltonian(P, z);
  }
};

// H(z + d) - H(z) from the generated kernel in double against the same in long double: the
// kernel carries the rounding of its terms, each ~|grad H| |d|, so a few eps |grad H| |d|;
// the difference of two values of H in double carries eps |H| instead, 1e6 times more at
// |d| = 1e-6 here.
template <class Scheme>
void expect_difference_rounding(const char* name, const double* z, int n) {
  const typename Scheme::parameters P;
  for (double size : {1e-1, 1e-3, 1e-6, 1e-9}) {
    double d[Scheme::n_state], g[Scheme::n_state], z2[Scheme::n_state];
    long double zl[Scheme::n_state], dl[Scheme::n_state];
    for (int i = 0; i < n; ++i) {
      d[i] = size * (0.3 + 0.17 * i) * (i % 2 ? -1 : 1);
      zl[i] = z[i];
      dl[i] = d[i];
      z2[i] = z[i] + d[i];
    }
    ASSERT_EQ(Scheme::gradient(P, z, g), 0);
    double gd = 0;
    for (int i = 0; i < n; ++i) gd += std::fabs(g[i] * d[i]);
    const long double reference = Scheme::template hamiltonian_difference<long double>(P, zl, dl);
    const double kernel = Scheme::hamiltonian_difference(P, z, d);
    const double naive = Scheme::hamiltonian(P, z2) - Scheme::hamiltonian(P, z);
    const double err = std::fabs(static_cast<double>(kernel - reference)) / (DBL_EPSILON * gd);
    const double err_naive = std::fabs(static_cast<double>(naive - reference)) / (DBL_EPSILON * gd);
    std::printf("  %s, |d| ~ %g: kernel %.2f eps |g.d|, two values of H %.3g eps |g.d|\n", name, size, err, err_naive);
    EXPECT_LE(err, 8.0) << name << ", |d| ~ " << size;
  }
}

TEST(EnergyDifference, KernelCarriesOnlyTheRoundingOfTheGradient) {
  const double pendulum[2] = {1.3, -0.7}, kepler[4] = {0.4, -0.9, 1.1, 0.35}, dp[4] = {1.3, -0.4, 2.0, -7.5};
  expect_difference_rounding<tfem_generated::pendulum_k1_exact::scheme>("pendulum", pendulum, 2);
  expect_difference_rounding<tfem_generated::kepler_k1_discrete_gradient::scheme>("Kepler", kepler, 4);
  expect_difference_rounding<S>("double pendulum (natural form)", dp, 4);
}

// Cost of the round-off treatment: 1e5 steps with none of it (untreated), with the difference
// kernel only (refinement off) and with both (the default), best of 5 each.
template <class Scheme>
void cost_per_step(const char* name, double h) {
  // Seconds for 1e5 steps.
  auto seconds = [h](auto stepper_tag, bool refine) {
    return 1e5 * tfem_test::seconds_per_step<typename decltype(stepper_tag)::type>(h, 100000, refine);
  };
  double none = 1e30, kernel = 1e30, both = 1e30;
  for (int r = 0; r < 5; ++r) {
    none = std::min(none, seconds(std::common_type<untreated<Scheme>>{}, false));
    kernel = std::min(kernel, seconds(std::common_type<Scheme>{}, false));
    both = std::min(both, seconds(std::common_type<Scheme>{}, true));
  }
  ASSERT_GT(none, 0.0);
  ASSERT_GT(kernel, 0.0);
  ASSERT_GT(both, 0.0);
  std::printf("  %s, h = %g, us per step: untreated %.3f, difference kernel %.3f, kernel + refinement %.3f: "
              "x%.2f of untreated\n", name, h, none * 10, kernel * 10, both * 10, both / none);
}

TEST(ExtendedRefinement, DISABLED_CostPerStep) {
  cost_per_step<tfem_generated::pendulum_k1_exact::scheme>("pendulum exact (26)", 0.01);
  cost_per_step<tfem_generated::pendulum_k1_discrete_gradient::scheme>("pendulum (47)", 0.01);
  cost_per_step<tfem_generated::kepler_k1_discrete_gradient::scheme>("Kepler (47)", 0.01);
  cost_per_step<S>("double pendulum (47)", 0.001);
}

}  // namespace
