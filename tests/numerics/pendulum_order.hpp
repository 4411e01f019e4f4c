// End-point order of a generated pendulum stepper against the exact solution
// (pendulum_exact.hpp): the error at T = 8 for a step h, and the slope fitted over the
// steps whose error is above the round-off plateau. Shared by the energy-exact tests.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>
#include <vector>

#include "pendulum_exact.hpp"

namespace tfem_test {

// q0: released at rest from q0 (default: the model file's q0 = pi/2).
template <class S>
double pendulum_end_error(double h, double T = 8.0, double q0 = NAN) {
  tfem::cg_stepper<S> stepper;
  typename tfem::cg_stepper<S>::state_type z;
  S::initial_state(stepper.parameters(), z.data());
  pendulum_exact exact;
  if (!std::isnan(q0)) {
    z[0] = exact.q0 = q0;
    z[1] = 0.0;
  }
  const auto r = tfem::integrate_const(stepper, z, 0.0, T, h, [](const auto&, double) {});
  EXPECT_TRUE(r.ok()) << "h = " << h << ": " << r.message();
  return std::fmax(std::fabs(z[0] - exact.q(T)), std::fabs(z[1] - exact.p(T)));
}

// The fitted slope of the end-point error at T over the steps hs (all of them).
template <class S>
double pendulum_order_at(const std::vector<double>& hs, double T, double q0) {
  std::vector<double> y;
  for (double h : hs) {
    y.push_back(pendulum_end_error<S>(h, T, q0));
    std::printf("  %s k = %d, q0 = %g, T = %g, h = %g: end-point error %.3g\n", S::quadrature_name, S::k, q0, T, h,
                y.back());
  }
  const double s = fitted_slope(hs, y);
  std::printf("%s k = %d, pendulum q0 = %g, T = %g: fitted end-point slope %.3f (h = %g .. %g)\n", S::quadrature_name,
              S::k, q0, T, s, hs.front(), hs.back());
  return s;
}

// The fitted slope over the steps whose error is above `plateau`; at least three of them.
template <class S>
double pendulum_order(const std::vector<double>& hs, double plateau = 1e-11) {
  std::vector<double> x, y;
  for (double h : hs) {
    const double e = pendulum_end_error<S>(h);
    std::printf("  %s k = %d, h = %g: end-point error %.3g\n", S::quadrature_name, S::k, h, e);
    if (e > plateau) {
      x.push_back(h);
      y.push_back(e);
    }
  }
  EXPECT_GE(x.size(), 3u);
  if (x.size() < 2) return NAN;
  const double s = fitted_slope(x, y);
  std::printf("%s k = %d, pendulum T = 8: fitted end-point slope %.3f (h = %g .. %g)\n", S::quadrature_name, S::k, s,
              x.front(), x.back());
  return s;
}

}  // namespace tfem_test
