// The natural form of the double pendulum (paper (48)-(51)): the generated
// grad H (M(q) solved numerically, never inverted symbolically) against
// closed forms derived by hand, and its Hessian against central differences.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "double_pendulum_k1_midpoint.hpp"

namespace {

using S = tfem_generated::double_pendulum_k1_midpoint::scheme;

// By hand, with c = cos(q1 - q2), s = sin(q1 - q2), D = 2 - c^2,
// N = p1^2 - 2 c p1 p2 + 2 p2^2 (M^-1 = [[1, -c], [-c, 2]] / (M l^2 D)):
//   H = N / (2 M l^2 D) - M g l (2 cos q1 + cos q2)
//   dH/dp1 = (p1 - c p2) / (M l^2 D),   dH/dp2 = (2 p2 - c p1) / (M l^2 D)
//   dH/dq1 = s (p1 p2 D - c N) / (M l^2 D^2) + 2 M g l sin q1
//   dH/dq2 = -s (p1 p2 D - c N) / (M l^2 D^2) + M g l sin q2
struct by_hand {
  double M, l, g;
  double H(const double* z) const {
    const double c = std::cos(z[0] - z[1]), D = 2 - c * c;
    const double N = z[2] * z[2] - 2 * c * z[2] * z[3] + 2 * z[3] * z[3];
    return N / (2 * M * l * l * D) - M * g * l * (2 * std::cos(z[0]) + std::cos(z[1]));
  }
  void grad(const double* z, double* g_) const {
    const double c = std::cos(z[0] - z[1]), s = std::sin(z[0] - z[1]), D = 2 - c * c;
    const double p1 = z[2], p2 = z[3], N = p1 * p1 - 2 * c * p1 * p2 + 2 * p2 * p2;
    const double T1 = s * (p1 * p2 * D - c * N) / (M * l * l * D * D);
    g_[0] = T1 + 2 * M * g * l * std::sin(z[0]);
    g_[1] = -T1 + M * g * l * std::sin(z[1]);
    g_[2] = (p1 - c * p2) / (M * l * l * D);
    g_[3] = (2 * p2 - c * p1) / (M * l * l * D);
  }
};

TEST(NaturalForm, GradientEqualsHandDerivedForm) {
  S::parameters P;
  P.M = 1.3; P.l = 0.7; P.g = 9.81;
  const by_hand ref{P.M, P.l, P.g};
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    double z[4] = {U(rng), U(rng), U(rng), U(rng)}, g[4], gr[4];
    ASSERT_EQ(S::gradient(P, z, g), 0);
    ref.grad(z, gr);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(g[i], gr[i], 1e-13 * (1 + std::fabs(gr[i]))) << "component " << i;
    EXPECT_NEAR(S::hamiltonian(P, z), ref.H(z), 1e-13 * (1 + std::fabs(ref.H(z))));
  }
}

TEST(NaturalForm, HessianMatchesCentralDifferencesOfTheGradient) {
  S::parameters P;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (int trial = 0; trial < 50; ++trial) {
    double z[4] = {U(rng), U(rng), U(rng), U(rng)}, g[4], hs[S::n_hessian] = {};
    ASSERT_EQ(S::gradient_hessian(P, z, g, hs), 0);
    double full[4][4] = {};
    for (int e = 0; e < S::n_hessian; ++e) full[S::hessian_pattern[e][0]][S::hessian_pattern[e][1]] = hs[e];
    for (int b = 0; b < 4; ++b) {
      // Central differences: error O(eps^(2/3)) ~ 1e-10 relative at this step.
      const double d = 1e-5;
      double zp[4], zm[4], gp[4], gm[4];
      std::copy(z, z + 4, zp);
      std::copy(z, z + 4, zm);
      zp[b] += d;
      zm[b] -= d;
      S::gradient(P, zp, gp);
      S::gradient(P, zm, gm);
      for (int a = 0; a < 4; ++a) {
        const double fd = (gp[a] - gm[a]) / (2 * d);
        EXPECT_NEAR(full[a][b], fd, 1e-7 * (1 + std::fabs(fd))) << a << "," << b;
      }
    }
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) EXPECT_NEAR(full[a][b], full[b][a], 1e-13 * (1 + std::fabs(full[a][b])));
  }
}

TEST(NaturalForm, SingularMassMatrixIsReportedNotSilent) {
  S::parameters P;
  P.M = 0.0;  // M(q) = 0: not positive definite
  double z[4] = {0.1, 0.2, 0.3, 0.4}, g[4];
  EXPECT_EQ(S::gradient(P, z, g), 1);
  EXPECT_TRUE(std::isnan(S::hamiltonian(P, z)));
}

}  // namespace
