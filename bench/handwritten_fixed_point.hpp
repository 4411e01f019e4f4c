// A hand-written fixed-point Gauss collocation stepper for second-order systems
// q'' = f(q) with constant mass (the q-only form), after the algorithm of Hairer's GNI_IRK2
// (Hairer, Lubich & Wanner, Geometric Numerical Integration, 2nd ed., VIII.5-6), written
// from the method's description in plain C++ (arrays and loops, no Eigen):
//
//   stages   Q_i = q_0 + Z_i,  Z_i = c_i h v_0 + h^2 sum_j abar_ij f(Q_j),  abar = A^2,
//   update   q_1 = q_0 + h v_0 + h^2 sum_i bbar_i f(Q_i),  v_1 = v_0 + h sum_i b_i f(Q_i),
//            bbar = b^T A,
//
// (the s-stage Gauss Runge-Kutta method applied to q' = v, v' = f(q), with the velocity
// stages eliminated). The stage increments Z are found by fixed-point sweeps
// Z <- c h v_0 + h^2 abar F(Z), starting from the previous step's collocation polynomial
// (the polynomial of degree s through (0, q_0), (c_i, Q_i), continued to the new stages;
// explicit Euler c_i h v_0 on the first step), until the increment of a sweep is at
// round-off or stops decreasing (below a small bound), at most max_sweeps sweeps. q and v are summed with
// compensation (Kahan), as GNI_IRK2 does.
//
// The tableau of any s is computed once (Gauss nodes by Newton on the Legendre polynomial,
// A and b by integrating the Lagrange basis exactly), in long double.
//
// Problem: static constexpr int ndof; void acceleration(const double* q, double* a) const.
#pragma once
#include <cfloat>
#include <cmath>

namespace bench {

template <int S>
struct gauss_tableau {
  double c[S], b[S], A[S][S], abar[S][S], bbar[S];

  gauss_tableau() {
    long double cl[S];
    // Roots of the Legendre polynomial P_S on [-1, 1], mapped to [0, 1].
    for (int i = 0; i < S; ++i) {
      long double x = std::cos(3.14159265358979323846264338327950288L * (i + 0.75L) / (S + 0.5L));
      for (int it = 0; it < 100; ++it) {
        long double p0 = 1.0L, p1 = x;  // P_0, P_1
        for (int n = 2; n <= S; ++n) {
          const long double p2 = ((2 * n - 1) * x * p1 - (n - 1) * p0) / n;
          p0 = p1, p1 = p2;
        }
        const long double dp = S * (x * p1 - p0) / (x * x - 1.0L);
        const long double dx = p1 / dp;
        x -= dx;
        if (std::fabs(dx) < 1e-19L) break;
      }
      cl[S - 1 - i] = (1.0L + x) / 2.0L;  // ascending
    }
    // Lagrange basis l_j on the nodes as monomial coefficients, then integrals.
    long double Al[S][S], bl[S];
    for (int j = 0; j < S; ++j) {
      long double poly[S] = {};
      poly[0] = 1.0L;
      int deg = 0;
      for (int m = 0; m < S; ++m) {
        if (m == j) continue;
        const long double den = cl[j] - cl[m];
        for (int d = deg + 1; d >= 0; --d)
          poly[d] = ((d > 0 ? poly[d - 1] : 0.0L) - cl[m] * (d <= deg ? poly[d] : 0.0L)) / den;
        ++deg;
      }
      auto integral = [&](long double x) {  // int_0^x l_j
        long double s = 0.0L, xp = x;
        for (int d = 0; d < S; ++d, xp *= x) s += poly[d] * xp / (d + 1);
        return s;
      };
      bl[j] = integral(1.0L);
      for (int i = 0; i < S; ++i) Al[i][j] = integral(cl[i]);
    }
    for (int i = 0; i < S; ++i) {
      c[i] = double(cl[i]);
      b[i] = double(bl[i]);
      long double bb = 0.0L;
      for (int m = 0; m < S; ++m) bb += bl[m] * Al[m][i];
      bbar[i] = double(bb);
      for (int j = 0; j < S; ++j) {
        A[i][j] = double(Al[i][j]);
        long double s = 0.0L;
        for (int m = 0; m < S; ++m) s += Al[i][m] * Al[m][j];
        abar[i][j] = double(s);
      }
    }
  }
};

struct fixed_point_report {
  bool converged = true;
  int sweeps = 0;          // fixed-point sweeps (S evaluations of f each)
  double increment = 0.0;  // scaled max-norm of the last sweep's change of Z
};

template <class Problem, int S>
class hand_fixed_point_gauss {
 public:
  static constexpr int n = Problem::ndof;
  static constexpr int stages = S;
  int max_sweeps = 100;
  // An increment that stops decreasing ends the iteration only below stall_limit * max(1, |q|)
  // (the runtime's Newton increment tolerance).
  double stall_limit = 1e-10;
  // false: GNI_IRK2's floor eps max(1, |q_0|). true: the tfem runtime's rule instead
  // (detail::reached_roundoff): the floor 4 eps |Z| and a stall judged after three sweeps,
  // so that both legs of `tfem bench --only fixed-point` can run equal sweeps.
  bool runtime_rule = false;

  explicit hand_fixed_point_gauss(Problem problem = {}) : problem_(problem) {}

  // Advances (q, v) by h. On failure (no convergence within max_sweeps) q and v are
  // left unchanged.
  fixed_point_report do_step(double* q, double* v, double h) {
    const tableau_type& T = tableau();
    double Z[S][n], F[S][n];
    if (has_history_) {
      // u(x) = q_prev + sum_j L_j(x) Z_prev_j, Lagrange on {0, c_1..c_S}; new stage i at
      // x = 1 + (h / h_prev) c_i, minus the new start q.
      if (h != last_h_ || !have_weights_) set_extrapolation_weights(h / last_h_);
      for (int i = 0; i < S; ++i)
        for (int a = 0; a < n; ++a) {
          double s = last_q0_[a] - q[a];
          for (int j = 0; j < S; ++j) s += L_[i][j] * last_Z_[j][a];
          Z[i][a] = s;
        }
    } else {
      for (int i = 0; i < S; ++i)
        for (int a = 0; a < n; ++a) Z[i][a] = T.c[i] * h * v[a];
    }

    double scale = 1.0;
    for (int a = 0; a < n; ++a) scale = std::fmax(scale, std::fabs(q[a]));
    const double roundoff = DBL_EPSILON * scale;
    const double h2 = h * h;
    double cv[S][n];
    for (int i = 0; i < S; ++i)
      for (int a = 0; a < n; ++a) cv[i][a] = T.c[i] * h * v[a];

    fixed_point_report report;
    double previous = INFINITY;
    for (;;) {
      for (int j = 0; j < S; ++j) {
        double Q[n];
        for (int a = 0; a < n; ++a) Q[a] = q[a] + Z[j][a];
        problem_.acceleration(Q, F[j]);
      }
      double delta = 0.0, size = 0.0;
      for (int i = 0; i < S; ++i)
        for (int a = 0; a < n; ++a) {
          double s = 0.0;
          for (int j = 0; j < S; ++j) s += T.abar[i][j] * F[j][a];
          const double z = cv[i][a] + h2 * s;
          delta = std::fmax(delta, std::fabs(z - Z[i][a]));
          size = std::fmax(size, std::fabs(Z[i][a]));
          Z[i][a] = z;
        }
      ++report.sweeps;
      if (runtime_rule) {
        if (!(delta == delta)) {
          report.converged = false;
          return report;
        }
        if (delta <= 4.0 * DBL_EPSILON * size || (report.sweeps > 2 && !(delta < previous))) break;
        if (report.sweeps >= max_sweeps) {
          report.converged = false;
          return report;
        }
        previous = delta;
        continue;
      }
      report.increment = delta / scale;
      if (!(delta == delta)) {
        report.converged = false;
        return report;
      }
      // Round-off reached, or no longer decreasing although small (the rounding of F takes
      // over); a growing increment above that is divergence: sweep on, up to max_sweeps.
      if (delta <= roundoff || (report.sweeps > 1 && delta >= previous && delta <= stall_limit * scale)) break;
      if (report.sweeps >= max_sweeps) {
        report.converged = false;
        return report;
      }
      previous = delta;
    }

    // Keep this step's polynomial for the next start, then the compensated update with the
    // F of the last sweep.
    for (int a = 0; a < n; ++a) last_q0_[a] = q[a];
    for (int i = 0; i < S; ++i)
      for (int a = 0; a < n; ++a) last_Z_[i][a] = Z[i][a];
    last_h_ = h;
    has_history_ = true;
    for (int a = 0; a < n; ++a) {
      double sq = 0.0, sv = 0.0;
      for (int i = 0; i < S; ++i) {
        sq += T.bbar[i] * F[i][a];
        sv += T.b[i] * F[i][a];
      }
      add_compensated(q[a], h * v[a] + h2 * sq, eq_[a]);
      add_compensated(v[a], h * sv, ev_[a]);
    }
    return report;
  }

  void reset() {
    has_history_ = false;
    for (int a = 0; a < n; ++a) eq_[a] = ev_[a] = 0.0;
  }

  const Problem& problem() const { return problem_; }

 private:
  using tableau_type = gauss_tableau<S>;
  static const tableau_type& tableau() {
    static const tableau_type t;
    return t;
  }

  static void add_compensated(double& x, double dx, double& e) {
    const double y = dx - e;
    const double s = x + y;
    e = (s - x) - y;
    x = s;
  }

  void set_extrapolation_weights(double ratio) {
    const tableau_type& T = tableau();
    double nodes[S + 1];
    nodes[0] = 0.0;
    for (int j = 0; j < S; ++j) nodes[j + 1] = T.c[j];
    for (int i = 0; i < S; ++i) {
      const double x = 1.0 + ratio * T.c[i];
      for (int j = 1; j <= S; ++j) {
        double w = 1.0;
        for (int m = 0; m <= S; ++m)
          if (m != j) w *= (x - nodes[m]) / (nodes[j] - nodes[m]);
        L_[i][j - 1] = w;
      }
    }
    have_weights_ = true;
  }

  Problem problem_;
  double last_q0_[n] = {}, last_Z_[S][n] = {}, L_[S][S] = {};
  double eq_[n] = {}, ev_[n] = {};
  double last_h_ = 0.0;
  bool has_history_ = false, have_weights_ = false;
};

// q'' = -(g / l) sin q: models/pendulum.toml (H = p^2 / (2 m l^2) - m g l cos q), v = p / (m l^2).
struct pendulum_q {
  static constexpr int ndof = 1;
  double m = 1.0, l = 1.0, g = 9.81;
  void initial(double* q, double* v) const { q[0] = M_PI / 2, v[0] = 0.0; }
  double mass(int) const { return m * l * l; }
  void acceleration(const double* q, double* a) const { a[0] = -(g / l) * std::sin(q[0]); }
};

// The outer solar system of models/solar_system.toml (GNI I.2.4, Table 2.1): six bodies in
// 3D, q_i'' = G sum_{j != i} m_j (q_j - q_i) / |q_j - q_i|^3, each pair evaluated once.
struct solar_system_q {
  static constexpr int bodies = 6;
  static constexpr int ndof = 3 * bodies;
  double G = 2.95912208286e-4;
  double m[bodies] = {1.00000597682, 0.000954786104043, 0.000285583733151, 0.0000437273164546,
                      0.0000517759138449, 7.692307692307692e-9};
  void initial(double* q, double* v) const {
    static const double q0[ndof] = {0, 0, 0, -3.5023653, -3.8169847, -1.5507963, 9.0755314, -3.0458353, -1.6483708,
                                    8.310142, -16.2901086, -7.2521278, 11.4707666, -25.7294829, -10.8169456,
                                    -15.5387357, -25.2225594, -3.1902382};
    static const double v0[ndof] = {0, 0, 0, 0.00565429, -0.0041249, -0.00190589, 0.00168318, 0.00483525, 0.00192462,
                                    0.00354178, 0.00137102, 0.00055029, 0.0028893, 0.00114527, 0.00039677,
                                    0.00276725, -0.00170702, -0.00136504};
    for (int a = 0; a < ndof; ++a) q[a] = q0[a], v[a] = v0[a];
  }
  double mass(int a) const { return m[a / 3]; }
  void acceleration(const double* q, double* acc) const {
    for (int a = 0; a < ndof; ++a) acc[a] = 0.0;
    for (int i = 0; i < bodies; ++i)
      for (int j = i + 1; j < bodies; ++j) {
        const double dx = q[3 * j] - q[3 * i], dy = q[3 * j + 1] - q[3 * i + 1], dz = q[3 * j + 2] - q[3 * i + 2];
        const double r2 = dx * dx + dy * dy + dz * dz;
        const double g3 = G / (r2 * std::sqrt(r2));
        const double wi = g3 * m[j], wj = g3 * m[i];
        acc[3 * i] += wi * dx, acc[3 * i + 1] += wi * dy, acc[3 * i + 2] += wi * dz;
        acc[3 * j] -= wj * dx, acc[3 * j + 1] -= wj * dy, acc[3 * j + 2] -= wj * dz;
      }
  }
};

}  // namespace bench
