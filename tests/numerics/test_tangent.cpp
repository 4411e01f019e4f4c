// Consistency of every committed generated stepper (generated/manifest.txt):
//  1. residual_tangent returns the same R as residual (same code path, so exactly);
//  2. its K is the Jacobian dR/dd, against central finite differences of residual;
//  3. gradient_hessian's Hessian entries match central differences of gradient, and the
//     entries left out of hessian_pattern are zero by finite differences too, i.e.
//     dropping those blocks from the assembly of K loses nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "double_pendulum_k1_gauss_3.hpp"
#include "double_pendulum_k1_midpoint.hpp"
#include "pendulum_k1_gauss_1.hpp"
#include "pendulum_k1_midpoint.hpp"
#include "pendulum_k1_trapezoidal.hpp"
#include "pendulum_k2_gauss_2.hpp"
#include "pendulum_k3_gauss_3.hpp"

namespace {

// Tolerances. Central differences with step e = 1e-6 * max(1, |x|) have a truncation
// error ~ e^2 |f'''| / 6 ~ 1e-12 * |f'''| and a rounding error ~ eps_mach |f| / e
// ~ 2e-16 * |f| / 1e-6 = 2e-10 |f|. Here |z| <= ~2.1, so |f| (R, or grad H) is at most
// a few tens (g = 9.81, p^2 terms), and third derivatives are of the same order: the
// expected FD error is ~1e-8 in the worst case and typically ~1e-10. A tolerance of
// 1e-7 relative to max(1, max|K|) is thus comfortably above FD noise but far below the
// size of any real error (a wrong sign, weight, factor h or misplaced block is O(h * |Hess H|)
// >= ~1e-2 * O(1)).
constexpr double kRelStep = 1e-6;
constexpr double kJacobianTol = 1e-7;
// An entry that is identically zero gives an FD of pure rounding noise, ~2e-10 |g| <~ 1e-8
// at worst; a structurally nonzero entry is O(1) (e.g. cos q * g l m or 1/(l^2 m)) at
// generic points, so 1e-8 separates the two cases.
constexpr double kZeroTol = 1e-8;
constexpr int kPoints = 20;

double step_for(double x) { return kRelStep * std::max(1.0, std::fabs(x)); }

template <class S>
void check_scheme(unsigned seed) {
  constexpr int ns = S::n_state;
  constexpr int nu = S::n_unknowns;
  static_assert(nu == S::k * ns, "n_unknowns must be k * n_state");
  const typename S::parameters P{};

  // The pattern itself: in range, no duplicates.
  std::array<std::array<int, ns>, ns> in_pattern{};
  for (int e = 0; e < S::n_hessian; ++e) {
    const int a = S::hessian_pattern[e][0], b = S::hessian_pattern[e][1];
    ASSERT_TRUE(a >= 0 && a < ns && b >= 0 && b < ns) << "pattern entry " << e << " out of range";
    ASSERT_EQ(in_pattern[a][b], 0) << "duplicate pattern entry (" << a << ", " << b << ")";
    in_pattern[a][b] = 1 + e;  // 1-based index into hs
  }

  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> Uz(-2.0, 2.0), Ud(-0.1, 0.1);
  const double hs_choices[3] = {0.01, 0.1, 0.5};

  for (int trial = 0; trial < kPoints; ++trial) {
    double z1[ns], d[nu];
    for (double& x : z1) x = Uz(rng);
    for (double& x : d) x = Ud(rng);
    const double h = hs_choices[trial % 3];
    SCOPED_TRACE(::testing::Message() << "trial " << trial << ", h = " << h << ", z1[0] = " << z1[0]);

    // 1. R from residual and residual_tangent.
    double R[nu]{}, Rt[nu]{};
    std::vector<double> K(nu * nu, std::nan(""));
    ASSERT_EQ(S::residual(P, z1, d, h, R), 0);
    ASSERT_EQ(S::residual_tangent(P, z1, d, h, Rt, K.data()), 0);
    for (int i = 0; i < nu; ++i)
      EXPECT_NEAR(Rt[i], R[i], 1e-15 * std::max(1.0, std::fabs(R[i]))) << "R component " << i;

    // 2. K against central differences of residual w.r.t. d (column-major).
    std::vector<double> Kfd(nu * nu);
    for (int j = 0; j < nu; ++j) {
      double dp[nu], dm[nu], Rp[nu]{}, Rm[nu]{};
      std::copy(d, d + nu, dp);
      std::copy(d, d + nu, dm);
      const double e = step_for(d[j]);
      dp[j] += e;
      dm[j] -= e;
      const double twoe = dp[j] - dm[j];  // the step actually taken
      ASSERT_EQ(S::residual(P, z1, dp, h, Rp), 0);
      ASSERT_EQ(S::residual(P, z1, dm, h, Rm), 0);
      for (int i = 0; i < nu; ++i) Kfd[j * nu + i] = (Rp[i] - Rm[i]) / twoe;
    }
    double kmax = 0.0;
    for (double v : K) kmax = std::max(kmax, std::fabs(v));
    const double ktol = kJacobianTol * std::max(1.0, kmax);
    for (int j = 0; j < nu; ++j)
      for (int i = 0; i < nu; ++i)
        EXPECT_NEAR(K[j * nu + i], Kfd[j * nu + i], ktol) << "K(" << i << ", " << j << ")";

    // 3. Hessian of H at z1 and at the end value z1 + d_{k+1}.
    for (int which = 0; which < 2; ++which) {
      double z[ns];
      for (int i = 0; i < ns; ++i) z[i] = z1[i] + (which ? d[(S::k - 1) * ns + i] : 0.0);
      double g[ns]{}, g2[ns]{}, hs[S::n_hessian > 0 ? S::n_hessian : 1];
      ASSERT_EQ(S::gradient(P, z, g), 0);
      ASSERT_EQ(S::gradient_hessian(P, z, g2, hs), 0);
      for (int i = 0; i < ns; ++i)
        EXPECT_NEAR(g2[i], g[i], 1e-15 * std::max(1.0, std::fabs(g[i]))) << "gradient component " << i;
      // Hfd(a, b) = d g_a / d z_b.
      double Hfd[ns][ns];
      for (int b = 0; b < ns; ++b) {
        double zp[ns], zm[ns], gp[ns]{}, gm[ns]{};  // {}: silences -Wmaybe-uninitialized (fault paths)
        std::copy(z, z + ns, zp);
        std::copy(z, z + ns, zm);
        const double e = step_for(z[b]);
        zp[b] += e;
        zm[b] -= e;
        const double twoe = zp[b] - zm[b];
        ASSERT_EQ(S::gradient(P, zp, gp), 0);
        ASSERT_EQ(S::gradient(P, zm, gm), 0);
        for (int a = 0; a < ns; ++a) Hfd[a][b] = (gp[a] - gm[a]) / twoe;
      }
      double hmax = 0.0;
      for (int e = 0; e < S::n_hessian; ++e) hmax = std::max(hmax, std::fabs(hs[e]));
      const double htol = kJacobianTol * std::max(1.0, hmax);
      for (int a = 0; a < ns; ++a)
        for (int b = 0; b < ns; ++b) {
          if (in_pattern[a][b])
            EXPECT_NEAR(hs[in_pattern[a][b] - 1], Hfd[a][b], htol)
                << "Hessian (" << a << ", " << b << ") at " << (which ? "z1 + d_{k+1}" : "z1");
          else
            EXPECT_LT(std::fabs(Hfd[a][b]), kZeroTol)
                << "Hessian (" << a << ", " << b << ") is not in hessian_pattern but FD gives " << Hfd[a][b]
                << " at " << (which ? "z1 + d_{k+1}" : "z1");
        }
    }
  }
}

#define TFEM_TANGENT_TEST(stem, seed) \
  TEST(Tangent, stem) { check_scheme<tfem_generated::stem::scheme>(seed); }

TFEM_TANGENT_TEST(pendulum_k1_gauss_1, 101)
TFEM_TANGENT_TEST(pendulum_k2_gauss_2, 102)
TFEM_TANGENT_TEST(pendulum_k3_gauss_3, 103)
TFEM_TANGENT_TEST(pendulum_k1_midpoint, 104)
TFEM_TANGENT_TEST(pendulum_k1_trapezoidal, 105)
TFEM_TANGENT_TEST(double_pendulum_k1_midpoint, 106)
TFEM_TANGENT_TEST(double_pendulum_k1_gauss_3, 107)

#undef TFEM_TANGENT_TEST

}  // namespace
