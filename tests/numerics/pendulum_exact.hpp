// Exact solution of the pendulum of paper section 4 (H = p^2/(2 m l^2) - m g l cos q),
// released at rest from q0 in (0, pi): with modulus k = sin(q0/2) and omega = sqrt(g/l),
//   sin(q/2) = k sn(K(k) - omega t, k),   p = m l^2 dq/dt = -2 m l^2 omega k cn(.) ,
// (sn, cn, dn Jacobi elliptic functions, K the complete elliptic integral). Boost.Math.
#pragma once
#include <boost/math/special_functions/ellint_1.hpp>
#include <boost/math/special_functions/jacobi_elliptic.hpp>
#include <cmath>

namespace tfem_test {

struct pendulum_exact {
  double m = 1.0, l = 1.0, g = 9.81, q0 = M_PI / 2;
  double q(double t) const {
    const double k = std::sin(q0 / 2), w = std::sqrt(g / l);
    const double u = boost::math::ellint_1(k) - w * t;
    return 2.0 * std::asin(k * boost::math::jacobi_sn(k, u));
  }
  double p(double t) const {
    // dq/dt = 2 k cn(u) dn(u) (-w) / cos(q/2), and cos(q/2) = dn(u).
    const double k = std::sin(q0 / 2), w = std::sqrt(g / l);
    const double u = boost::math::ellint_1(k) - w * t;
    return -2.0 * m * l * l * w * k * boost::math::jacobi_cn(k, u);
  }
};

// Least-squares slope of log(y) against log(x).
inline double fitted_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double a = std::log(x[i]), b = std::log(y[i]);
    sx += a; sy += b; sxx += a * a; sxy += a * b;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace tfem_test
