// The two test problems of the work-precision study, written by hand from the model files
// (models/pendulum.toml, models/double_pendulum.toml), independently of the generator:
// the peers, the reference solution and the hand-written baselines all integrate these.
// Templated on the scalar so the reference can run in quadruple precision; parameters
// and initial values are the doubles the generated steppers use, converted exactly, so
// every method starts from the same point.
#pragma once
#include <array>
#include <cmath>

namespace bench {

// H = p^2 / (2 m l^2) - m g l cos q.
struct pendulum {
  static constexpr int n_state = 2;
  static constexpr const char* name = "pendulum";
  double m = 1.0, l = 1.0, g = 9.81;

  std::array<double, n_state> initial_state() const { return {M_PI / 2, 0.0}; }

  template <class S>
  void rhs(const S* z, S* dz) const {
    using std::sin;
    dz[0] = z[1] / (S(m) * S(l) * S(l));
    dz[1] = -S(m) * S(g) * S(l) * sin(z[0]);
  }
  // Separable parts for the symplectic RKN peer: dq/dt = p / (m l^2), dp/dt = -V'(q).
  double inverse_inertia() const { return 1.0 / (m * l * l); }
  double force(double q) const { return -m * g * l * std::sin(q); }

  double energy(const double* z) const { return z[1] * z[1] / (2 * m * l * l) - m * g * l * std::cos(z[0]); }

  // Column-major 2 x 2 Jacobian of rhs (for CVODE's Newton).
  void jacobian(const double* z, double* J) const {
    J[0] = 0.0;
    J[1] = -m * g * l * std::cos(z[0]);
    J[2] = 1.0 / (m * l * l);
    J[3] = 0.0;
  }
};

// Natural form: H = 1/2 p' M(q)^-1 p + V(q), M(q) = M l^2 [[2, c], [c, 1]], c = cos(q1 - q2),
// V = -M g l (2 cos q1 + cos q2). With mu = M l^2, s = sin(q1 - q2), the closed-form inverse
// M^-1 = a [[1, -c], [-c, 2]], a = 1 / (mu (2 - c^2)), gives the velocities v = M^-1 p, and
//   dq/dt = v,  dp1/dt = -2 M g l sin q1 - w,  dp2/dt = -M g l sin q2 + w,  w = mu s v1 v2
// (w = -1/2 v' dM/dq1 v; dM/dq2 = -dM/dq1).
struct double_pendulum {
  static constexpr int n_state = 4;
  static constexpr const char* name = "double_pendulum";
  double M = 1.0, l = 1.0, g = 9.81;

  std::array<double, n_state> initial_state() const { return {M_PI / 2, M_PI / 2, 0.0, 0.0}; }

  template <class S>
  void rhs(const S* z, S* dz) const {
    using std::cos;
    using std::sin;
    const S mu = S(M) * S(l) * S(l), mgl = S(M) * S(g) * S(l);
    const S c = cos(z[0] - z[1]), s = sin(z[0] - z[1]);
    const S a = 1 / (mu * (2 - c * c));
    const S v1 = a * (z[2] - c * z[3]), v2 = a * (2 * z[3] - c * z[2]);
    const S w = mu * s * v1 * v2;
    dz[0] = v1;
    dz[1] = v2;
    dz[2] = -2 * mgl * sin(z[0]) - w;
    dz[3] = -mgl * sin(z[1]) + w;
  }

  double energy(const double* z) const {
    const double mu = M * l * l, c = std::cos(z[0] - z[1]);
    const double a = 1 / (mu * (2 - c * c));
    const double v1 = a * (z[2] - c * z[3]), v2 = a * (2 * z[3] - c * z[2]);
    return 0.5 * (z[2] * v1 + z[3] * v2) - M * g * l * (2 * std::cos(z[0]) + std::cos(z[1]));
  }

  // f(z) and its Jacobian J = df/dz (column-major 4 x 4) in one pass, sharing the
  // trigonometry. By the chain rule through phi = q1 - q2 (d/dq2 = -d/dphi on the
  // mass-matrix terms): da/dphi = -2 mu c s a^2, so
  //   dv1/dphi = s a (p2 - 2 mu c v1),  dv2/dphi = s a (p1 - 2 mu c v2),
  //   dw/dphi = mu (c v1 v2 + s (v1' v2 + v1 v2')),  dw/dp_j = mu s (dv1/dp_j v2 + v1 dv2/dp_j).
  void rhs_jacobian(const double* z, double* f, double* J) const {
    const double mu = M * l * l, mgl = M * g * l;
    const double c = std::cos(z[0] - z[1]), s = std::sin(z[0] - z[1]);
    const double a = 1 / (mu * (2 - c * c));
    const double p1 = z[2], p2 = z[3];
    const double v1 = a * (p1 - c * p2), v2 = a * (2 * p2 - c * p1);
    const double w = mu * s * v1 * v2;
    f[0] = v1;
    f[1] = v2;
    f[2] = -2 * mgl * std::sin(z[0]) - w;
    f[3] = -mgl * std::sin(z[1]) + w;

    const double dv1 = s * a * (p2 - 2 * mu * c * v1), dv2 = s * a * (p1 - 2 * mu * c * v2);
    const double dw = mu * (c * v1 * v2 + s * (dv1 * v2 + v1 * dv2));
    // dv/dp = a [[1, -c], [-c, 2]]
    const double dw_dp1 = mu * s * a * (v2 - c * v1), dw_dp2 = mu * s * a * (-c * v2 + 2 * v1);
    auto at = [J](int row, int col) -> double& { return J[col * 4 + row]; };
    at(0, 0) = dv1;  at(0, 1) = -dv1;  at(0, 2) = a;       at(0, 3) = -a * c;
    at(1, 0) = dv2;  at(1, 1) = -dv2;  at(1, 2) = -a * c;  at(1, 3) = 2 * a;
    at(2, 0) = -2 * mgl * std::cos(z[0]) - dw;  at(2, 1) = dw;  at(2, 2) = -dw_dp1;  at(2, 3) = -dw_dp2;
    at(3, 0) = dw;   at(3, 1) = -mgl * std::cos(z[1]) - dw;     at(3, 2) = dw_dp1;   at(3, 3) = dw_dp2;
  }
  void jacobian(const double* z, double* J) const {
    double f[4];
    rhs_jacobian(z, f, J);
  }
};

}  // namespace bench
