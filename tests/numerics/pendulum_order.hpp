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

template <class S>
double pendulum_end_error(double h) {
  tfem::cg_stepper<S> stepper;
  typename tfem::cg_stepper<S>::state_type z;
  S::initial_state(stepper.parameters(), z.data());
  const auto r = tfem::integrate_const(stepper, z, 0.0, 8.0, h, [](const auto&, double) {});
  EXPECT_TRUE(r.ok()) << "h = " << h << ": " << r.message();
  const pendulum_exact exact;
  return std::fmax(std::fabs(z[0] - exact.q(8.0)), std::fabs(z[1] - exact.p(8.0)));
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
