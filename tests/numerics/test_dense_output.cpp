// Dense output, cg_stepper::value_at: the element polynomial (43) between the nodes, on the
// pendulum of paper section 4 against its exact (Jacobi elliptic) solution. Between the
// nodes the degree-k polynomial is O(h^(k+1)) accurate (for gauss:k, cG(k) is k-stage Gauss
// collocation, and the collocation polynomial's uniform error is O(h^(s+1)), Hairer, Norsett
// & Wanner I, Thm. II.7.10); so the maximum error over points inside the elements has slope
// k + 1, not the nodes' 2k.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <tfem/cg_stepper.hpp>
#include <vector>

#include "pendulum_exact.hpp"
#include "pendulum_k1_gauss_1.hpp"
#include "pendulum_k2_gauss_2.hpp"
#include "pendulum_k3_gauss_3.hpp"

namespace {

constexpr double T = 2.0;  // about a third of a period of the pendulum released at pi/2
// Points inside each element, as fractions of its length: none is a node of k = 1, 2, 3
// (0, 1/3, 1/2, 2/3, 1), where the error would be the nodes' instead.
constexpr double inside[] = {0.13, 0.29, 0.41, 0.58, 0.77, 0.92};

// max over the elements and the points inside of max(|q - q*|, |p - p*|).
template <class Scheme>
double max_dense_error(double h) {
  tfem::cg_stepper<Scheme> stepper;
  typename tfem::cg_stepper<Scheme>::state_type z;
  Scheme::initial_state(stepper.parameters(), z.data());
  const tfem_test::pendulum_exact exact;
  const int n = static_cast<int>(std::lround(T / h));
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t0 = i * h;
    const auto start = z;
    const auto report = stepper.do_step(z, t0, h);
    EXPECT_EQ(report.status, tfem::newton_status::converged);
    // At the element's start the polynomial is its first node, exactly (M_I(0) = delta_1I).
    EXPECT_TRUE((stepper.value_at(t0).array() == start.array()).all()) << "step " << i;
    EXPECT_EQ(stepper.last_start(), t0);
    EXPECT_EQ(stepper.last_step(), h);
    for (double a : inside) {
      const double t = t0 + a * h;
      const auto v = stepper.value_at(t);
      worst = std::fmax(worst, std::fmax(std::fabs(v[0] - exact.q(t)), std::fabs(v[1] - exact.p(t))));
    }
  }
  return worst;
}

template <class Scheme>
double dense_slope(const std::vector<double>& hs) {
  std::vector<double> errors;
  for (double h : hs) errors.push_back(max_dense_error<Scheme>(h));
  const double s = tfem_test::fitted_slope(hs, errors);
  std::printf("dense output, cG(%d): max errors", Scheme::k);
  for (double e : errors) std::printf(" %.3e", e);
  std::printf(" for h = %g..%g; fitted slope %.3f\n", hs.front(), hs.back(), s);
  return s;
}

const std::vector<double> steps = {0.1, 0.05, 0.025, 0.0125};

TEST(DenseOutput, OrderBetweenTheNodesIsKPlusOneForK1) {
  EXPECT_NEAR(dense_slope<tfem_generated::pendulum_k1_gauss_1::scheme>(steps), 2.0, 0.2);
}
TEST(DenseOutput, OrderBetweenTheNodesIsKPlusOneForK2) {
  EXPECT_NEAR(dense_slope<tfem_generated::pendulum_k2_gauss_2::scheme>(steps), 3.0, 0.2);
}
TEST(DenseOutput, OrderBetweenTheNodesIsKPlusOneForK3) {
  EXPECT_NEAR(dense_slope<tfem_generated::pendulum_k3_gauss_3::scheme>(steps), 4.0, 0.2);
}

}  // namespace
