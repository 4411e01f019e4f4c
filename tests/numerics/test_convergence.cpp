// Orders of the generated steppers on the pendulum of paper section 4, against
// its exact (Jacobi elliptic) solution:
//  - end-point error of cG(k) with gauss:k is O(h^2k) (it is k-stage Gauss, (A.3));
//  - energy error (37) of cG(1) with gauss:2 is O(h^4) (paper Fig. 5),
//    with midpoint and trapezoidal O(h^2).
// Slopes are least-squares fits over step sizes above the round-off plateau.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>
#include <tfem/observers.hpp>
#include <vector>

#include "pendulum_exact.hpp"
#include "pendulum_k1_gauss_1.hpp"
#include "pendulum_k1_gauss_2.hpp"
#include "pendulum_k1_midpoint.hpp"
#include "pendulum_k1_trapezoidal.hpp"
#include "pendulum_k2_gauss_2.hpp"
#include "pendulum_k3_gauss_3.hpp"

namespace {

// Printed so that `ctest -R Convergence -V` (and the README) show the measured slope.
void report_slope(double s) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::printf("fitted slope %s.%s: %.3f\n", info->test_suite_name(), info->name(), s);
  ::testing::Test::RecordProperty("slope", std::to_string(s));
}

constexpr double T = 8.0;  // paper section 4

struct run_result {
  double end_error;  // max(|q - q*|, |p - p*|) at t = T
  double e_H;        // (37) with H* = H0 (exact, since H0 is the initial energy)
};

template <class Scheme>
run_result run(double h) {
  tfem::cg_stepper<Scheme> stepper;
  typename tfem::cg_stepper<Scheme>::state_type z;
  Scheme::initial_state(stepper.parameters(), z.data());
  tfem::energy_monitor<Scheme> energy(stepper.parameters());
  const auto r = tfem::integrate_const(stepper, z, 0.0, T, h, energy);
  EXPECT_TRUE(r.ok()) << r.message();
  const tfem_test::pendulum_exact exact;
  return {std::fmax(std::fabs(z[0] - exact.q(T)), std::fabs(z[1] - exact.p(T))), energy.e_H()};
}

template <class Scheme>
double end_point_slope(const std::vector<double>& hs, double floor) {
  std::vector<double> x, y;
  for (double h : hs) {
    const double e = run<Scheme>(h).end_error;
    if (e > floor) { x.push_back(h); y.push_back(e); }
  }
  EXPECT_GE(x.size(), 3u) << "too few points above the round-off plateau";
  return tfem_test::fitted_slope(x, y);
}

template <class Scheme>
double energy_slope(const std::vector<double>& hs) {
  std::vector<double> x, y;
  for (double h : hs) { x.push_back(h); y.push_back(run<Scheme>(h).e_H); }
  return tfem_test::fitted_slope(x, y);
}

TEST(ExactSolution, MatchesInitialValuesAndEnergy) {
  const tfem_test::pendulum_exact e;
  EXPECT_NEAR(e.q(0.0), M_PI / 2, 1e-14);
  EXPECT_NEAR(e.p(0.0), 0.0, 1e-14);
  for (double t : {0.3, 1.7, 5.2, 8.0}) {
    const double H = e.p(t) * e.p(t) / 2 - 9.81 * std::cos(e.q(t));
    EXPECT_NEAR(H, 0.0, 1e-12) << t;
  }
}

TEST(Convergence, GaussK1IsOrder2AtTheEndPoint) {
  const double s = end_point_slope<tfem_generated::pendulum_k1_gauss_1::scheme>({0.08, 0.04, 0.02, 0.01}, 1e-11);
  report_slope(s);
  EXPECT_NEAR(s, 2.0, 0.15);
}

TEST(Convergence, GaussK2IsOrder4AtTheEndPoint) {
  const double s = end_point_slope<tfem_generated::pendulum_k2_gauss_2::scheme>({0.16, 0.08, 0.04, 0.02}, 1e-11);
  report_slope(s);
  EXPECT_NEAR(s, 4.0, 0.15);
}

TEST(Convergence, GaussK3IsOrder6AtTheEndPoint) {
  const double s = end_point_slope<tfem_generated::pendulum_k3_gauss_3::scheme>({0.16, 0.08, 0.04, 0.02}, 1e-11);
  report_slope(s);
  EXPECT_NEAR(s, 6.0, 0.15);
}

TEST(EnergyError, LinearWithTwoGaussPointsIsSlope4Fig5) {
  const double s = energy_slope<tfem_generated::pendulum_k1_gauss_2::scheme>({0.1, 0.05, 0.025, 0.0125});
  report_slope(s);
  EXPECT_NEAR(s, 4.0, 0.15);
}

TEST(EnergyError, LinearWithMidpointAndTrapezoidalIsSlope2Fig5) {
  const std::vector<double> hs = {0.1, 0.05, 0.025, 0.0125};
  const double mid = energy_slope<tfem_generated::pendulum_k1_midpoint::scheme>(hs);
  const double trap = energy_slope<tfem_generated::pendulum_k1_trapezoidal::scheme>(hs);
  std::printf("fitted slope EnergyError midpoint: %.3f, trapezoidal: %.3f\n", mid, trap);
  EXPECT_NEAR(mid, 2.0, 0.15);
  EXPECT_NEAR(trap, 2.0, 0.15);
}

TEST(Equivalence, MidpointQuadratureEqualsOnePointGauss) {
  // Same node and weight, so the same trajectory bit for bit.
  const auto a = run<tfem_generated::pendulum_k1_midpoint::scheme>(0.1);
  const auto b = run<tfem_generated::pendulum_k1_gauss_1::scheme>(0.1);
  EXPECT_EQ(a.end_error, b.end_error);
}

}  // namespace
