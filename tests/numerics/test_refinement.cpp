// The extended-precision refinement of the energy-conserving rules (26) and (47) in
// cg_stepper: that it is used (the test can fail), and what it costs per step.
//   build/tests/numerics/test_numerics --gtest_filter='ExtendedRefinement.*' --gtest_also_run_disabled_tests
// runs the timing as well (disabled by default: timings are no test, and it takes seconds).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <tfem/cg_stepper.hpp>

#include "double_pendulum_k1_discrete_gradient.hpp"
#include "double_pendulum_k1_gauss_3.hpp"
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
  // The long step takes the quotient of (47), the short one the Gauss guard.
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

// Cost of the refinement: 1e5 steps of h = 0.001 with and without it, best of 5 each.
TEST(ExtendedRefinement, DISABLED_CostPerStepDoublePendulum) {
  auto seconds = [](bool on) {
    tfem::cg_stepper<S> st;
    st.set_extended_refinement(on);
    tfem::cg_stepper<S>::state_type z;
    S::initial_state(st.parameters(), z.data());
    const auto t0 = std::chrono::steady_clock::now();
    for (int n = 0; n < 100000; ++n)
      if (st.do_step(z, 0.001 * n, 0.001).status != tfem::newton_status::converged) return -1.0;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  double off = 1e30, on = 1e30;
  for (int r = 0; r < 5; ++r) {
    off = std::min(off, seconds(false));
    on = std::min(on, seconds(true));
  }
  ASSERT_GT(off, 0.0);
  ASSERT_GT(on, 0.0);
  std::printf("  1e5 steps, best of 5: without refinement %.3f s (%.2f us/step), with %.3f s (%.2f us/step): x%.2f\n",
              off, off * 10, on, on * 10, on / off);
}

}  // namespace
