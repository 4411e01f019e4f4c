// Exact solution of the pendulum H = p^2/(2 m l^2) - m g l cos q released at rest from any
// q0 in (0, pi), for amplitudes next to the separatrix (q0 -> pi). With the modulus
// k = sin(q0/2) and w = sqrt(g/l), u = K(k) - w t:
//   sin(q/2) = k sn(u, k),  cos(q/2) = dn(u, k),  p = -2 m l^2 w k cn(u, k),
// period 4 K(k) / w. tests/numerics/pendulum_exact.hpp takes q = 2 asin(k sn) for
// q0 = pi/2; near the separatrix k sn comes within 1 - k of 1 at the turning points, where
// asin amplifies the rounding of its argument by 1/sqrt(1 - k^2 sn^2) (~700 for
// k = 0.999999), so here q = 2 atan2(k sn, dn), which is well conditioned everywhere.
// Boost's dn itself is not accurate there (at u = K, k = 0.999 it returns 0.044395 instead
// of k' = 0.044710), so dn is taken from the identity dn^2 = k'^2 + k^2 cn^2, with
// k'^2 = (1 - k)(1 + k) and cn (small near the turning points) accurate in absolute terms.
#pragma once
#include <boost/math/special_functions/ellint_1.hpp>
#include <boost/math/special_functions/jacobi_elliptic.hpp>
#include <cmath>

namespace tfem_stress {

struct pendulum_near_separatrix {
  double m = 1.0, l = 1.0, g = 9.81;
  double q0;  // initial angle; the modulus is recomputed from it so that the exact
              // solution belongs to the very (rounded) initial value the integrator gets
  double k, K, w;

  pendulum_near_separatrix(double modulus, double m_ = 1.0, double l_ = 1.0, double g_ = 9.81)
      : m(m_), l(l_), g(g_), q0(2.0 * std::asin(modulus)), k(std::sin(q0 / 2)),
        K(boost::math::ellint_1(k)), w(std::sqrt(g / l)) {}

  double period() const { return 4.0 * K / w; }

  // (q, p) at time t.
  void state(double t, double& q, double& p) const {
    double cn, dn_boost;
    const double sn = boost::math::jacobi_elliptic(k, K - w * t, &cn, &dn_boost);
    const double dn = std::sqrt((1.0 - k) * (1.0 + k) + k * k * cn * cn);
    q = 2.0 * std::atan2(k * sn, dn);
    p = -2.0 * m * l * l * w * k * cn;
  }
};

}  // namespace tfem_stress
