// cG(k) with a quadrature is a Runge-Kutta method ((A.1)-(A.3)). Golden tests:
// with k-point Gauss it is the k-stage Gauss-Legendre method, exactly for
// k = 2, 3 ((A.6), (A.10)) and to 50 digits for k = 1..6 against the
// collocation form a_ij = int_0^{c_i} l_j, b_j = int_0^1 l_j, which is derived
// independently of the finite element tables.
#include <gtest/gtest.h>

#include <cmath>

#include <tfem/gen/element.hpp>
#include <tfem/gen/quadrature.hpp>
#include <tfem/gen/scheme.hpp>

using GiNaC::ex;
using GiNaC::numeric;

namespace {

tfem::gen::rk_tableau cg_tableau(int k, const std::string& q) {
  return tfem::gen::tableau(tfem::gen::assemble(k, tfem::gen::make_rule(tfem::gen::parse_quadrature(q))));
}

bool exactly(const ex& a, const ex& b) { return (a - b).expand().is_zero(); }

double abs_diff(const ex& a, const ex& b) {
  GiNaC::Digits = tfem::gen::quadrature_digits;
  return std::fabs(GiNaC::ex_to<numeric>(GiNaC::evalf(GiNaC::abs(a - b))).to_double());
}

TEST(Tableau, Gauss2IsA6Exactly) {
  const auto t = cg_tableau(2, "gauss:2");
  const ex s3 = GiNaC::sqrt(ex(3));
  const ex A[2][2] = {{numeric(1, 4), numeric(1, 4) - s3 / 6}, {numeric(1, 4) + s3 / 6, numeric(1, 4)}};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_TRUE(exactly(t.a[i][j], A[i][j])) << i << j << ": " << t.a[i][j];
  EXPECT_TRUE(exactly(t.b[0], numeric(1, 2)));
  EXPECT_TRUE(exactly(t.b[1], numeric(1, 2)));
  EXPECT_TRUE(exactly(t.c[0], numeric(1, 2) - s3 / 6));
}

TEST(Tableau, Gauss3IsA10Exactly) {
  const auto t = cg_tableau(3, "gauss:3");
  const ex s = GiNaC::sqrt(ex(15));
  const ex A[3][3] = {{numeric(5, 36), numeric(2, 9) - s / 15, numeric(5, 36) - s / 30},
                      {numeric(5, 36) + s / 24, numeric(2, 9), numeric(5, 36) - s / 24},
                      {numeric(5, 36) + s / 30, numeric(2, 9) + s / 15, numeric(5, 36)}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_TRUE(exactly(t.a[i][j], A[i][j])) << i << j << ": " << t.a[i][j];
  const ex b[3] = {numeric(5, 18), numeric(4, 9), numeric(5, 18)};  // (A.9)
  for (int j = 0; j < 3; ++j) EXPECT_TRUE(exactly(t.b[j], b[j]));
}

TEST(Tableau, LinearWithMidpointIsImplicitMidpointRule) {
  const auto t = cg_tableau(1, "midpoint");
  ASSERT_EQ(t.c.size(), 1u);
  EXPECT_TRUE(exactly(t.a[0][0], numeric(1, 2)));
  EXPECT_TRUE(exactly(t.b[0], 1));
  EXPECT_TRUE(exactly(t.c[0], numeric(1, 2)));
}

TEST(Tableau, LinearWithTrapezoidalIsLobattoIIIA2) {
  const auto t = cg_tableau(1, "trapezoidal");
  EXPECT_TRUE(exactly(t.a[0][0], 0));
  EXPECT_TRUE(exactly(t.a[0][1], 0));
  EXPECT_TRUE(exactly(t.a[1][0], numeric(1, 2)));
  EXPECT_TRUE(exactly(t.a[1][1], numeric(1, 2)));
}

TEST(Tableau, GaussKIsGaussLegendreCollocationForKUpTo6) {
  for (int k = 1; k <= 6; ++k) {
    const auto t = cg_tableau(k, "gauss:" + std::to_string(k));
    // Collocation tableau on the same nodes, computed in 60-digit floats.
    const auto rule = tfem::gen::gauss_legendre(k, /*force_float=*/true);
    const GiNaC::symbol x("x");
    const auto l = tfem::gen::lagrange_basis(rule.nodes, x);
    for (int i = 0; i < k; ++i) {
      EXPECT_LT(abs_diff(t.c[i], rule.nodes[i]), 1e-50) << "k = " << k;
      for (int j = 0; j < k; ++j) {
        const ex pj = l[j].expand();
        ex aij = 0;
        for (int m = 0; m <= pj.degree(x); ++m) aij += pj.coeff(x, m) * GiNaC::pow(rule.nodes[i], m + 1) / (m + 1);
        EXPECT_LT(abs_diff(t.a[i][j], aij), 1e-45) << "k = " << k << " a" << i << j;
      }
      EXPECT_LT(abs_diff(t.b[i], tfem::gen::integrate_unit(l[i], x)), 1e-45) << "k = " << k;
    }
  }
}

TEST(Quadrature, FloatGaussMatchesClosedFormsAndIntegratesDegree2NMinus1) {
  for (int N = 1; N <= 3; ++N) {
    const auto exact = tfem::gen::gauss_legendre(N), fl = tfem::gen::gauss_legendre(N, true);
    ASSERT_TRUE(exact.closed_form);
    for (int i = 0; i < N; ++i) {
      EXPECT_LT(abs_diff(exact.nodes[i], fl.nodes[i]), 1e-55);
      EXPECT_LT(abs_diff(exact.weights[i], fl.weights[i]), 1e-55);
    }
  }
  for (int N = 1; N <= 12; ++N) {
    const auto r = tfem::gen::gauss_legendre(N, true);
    for (int m = 0; m <= 2 * N; ++m) {
      ex s = 0;
      for (int i = 0; i < N; ++i) s += r.weights[i] * GiNaC::pow(r.nodes[i], m);
      const double err = abs_diff(s, numeric(1, m + 1));
      if (m <= 2 * N - 1) EXPECT_LT(err, 1e-55) << "N = " << N << " moment " << m;
      else EXPECT_GT(err, 1e-40) << "N = " << N << " is not exact for degree 2N";
    }
  }
}

TEST(Quadrature, ParsesNamesAndRejectsBadOnes) {
  EXPECT_EQ(tfem::gen::parse_quadrature("gauss:7").points, 7);
  EXPECT_EQ(tfem::gen::parse_quadrature("midpoint").name(), "midpoint");
  EXPECT_EQ(tfem::gen::parse_quadrature("discrete-gradient").points, 0);  // k points, the default
  EXPECT_EQ(tfem::gen::parse_quadrature("discrete-gradient").name(), "discrete-gradient");
  EXPECT_EQ(tfem::gen::parse_quadrature("discrete-gradient:4").points, 4);
  EXPECT_EQ(tfem::gen::parse_quadrature("discrete-gradient:4").name(), "discrete-gradient:4");
  EXPECT_EQ(tfem::gen::parse_quadrature("discrete-gradient:4").identifier(), "discrete_gradient_4");
  for (const char* bad : {"gauss:0", "gauss:", "gauss:-1", "gauss:x", "Gauss:2", "simpson", "", "discrete-gradient:0",
                          "discrete-gradient:", "discrete-gradient:x", "discrete-gradient:-2", "discrete-gradient:2.5"})
    EXPECT_THROW(tfem::gen::parse_quadrature(bad), std::invalid_argument) << bad;
}

TEST(Quadrature, DoublesAreCorrectlyRounded) {
  // xi_1 of 2-point Gauss: 1/2 - sqrt(3)/6 = 0.21132486540518711774542560974902...
  EXPECT_EQ(tfem::gen::to_double(GiNaC::numeric(1, 2) - GiNaC::sqrt(ex(3)) / 6), 0.21132486540518711774542560974902);
  EXPECT_EQ(tfem::gen::to_double(GiNaC::numeric(1, 10)), 0.1);
  EXPECT_EQ(tfem::gen::to_double(GiNaC::numeric(-175, 54)), -175.0 / 54.0);
}

}  // namespace
