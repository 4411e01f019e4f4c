// The classical fixed-point iteration for the implicit equations of one time element, as
// an alternative to Newton, for schemes in the eliminated form (constant mass matrix M).
//
// The eliminated residual (Tables II-IV) in the q increments x = (Dq_2, ..., Dq_{k+1}) is
//   R(x) = L x + r(x),   L = (1/h) E (x) M   (constant),   r(x) = e p_1 + h W f(q(xi)),
// i.e. "linear inertia = forces". The fixed-point form solves the linear part for x with the
// forces frozen at the current iterate:
//   x <- -L^{-1} r(x) = x - L^{-1} R(x)
// (for k = 1: Dq <- h p_1 - h^2/2 M^{-1} sum_l w_l f(q(xi_l)), the familiar
// "q1 = q0 + h p0 - h^2/2 F" form). It costs one force evaluation per iteration and no
// tangent, but it contracts only if h^2 times the largest stiffness (|d2V/dq2| / m, here
// omega^2) times a factor of the tables stays below 1: for the cG(1) element with the
// quadratic FPU spring, the contraction factor is (h omega)^2 / 4, so it diverges from
// h omega = 2 on, whatever the accuracy wanted. Newton has no such limit.
#pragma once
#include <Eigen/Dense>
#include <cfloat>
#include <cmath>

#include <tfem/cg_stepper.hpp>

namespace tfem_stress {

struct fixed_point_report {
  bool converged = false;
  int iterations = 0;
  double first_increment = 0.0, last_increment = 0.0;  // ||dx||_inf: growing = diverging
  double residual_norm = 0.0;                          // of the last residual evaluated
  // Not converged and the iteration got no closer: divergence, not a stall at round-off.
  bool diverged() const { return !converged && !(last_increment < first_increment); }
};

template <class Scheme>
class fixed_point_stepper {
 public:
  static constexpr int n = Scheme::n_unknowns, ndof = Scheme::ndof, k = Scheme::k;
  using state_type = typename tfem::cg_stepper<Scheme>::state_type;
  using vector = Eigen::Matrix<double, n, 1>;

  // Same stopping rule as tfem::newton_options (increment, then residual), but with many
  // more iterations allowed: a fixed-point iteration converges linearly.
  fixed_point_stepper(typename Scheme::parameters P, tfem::newton_options tolerances = {},
                      int max_iterations = 500)
      : P_(P), tol_(tolerances), max_iterations_(max_iterations) {}

  fixed_point_report do_step(state_type& z, double h) {
    if (h != h_) factor(h);
    // Start: explicit Euler to the nodes (the first-step predictor of cg_stepper).
    Eigen::Matrix<double, Scheme::n_state * k, 1> dz;
    state_type f;
    Scheme::vector_field(P_, z.data(), f.data());
    for (int J = 1; J <= k; ++J) dz.template segment<Scheme::n_state>((J - 1) * Scheme::n_state) = (Scheme::nodes[J] * h) * f;
    vector x, R;
    Scheme::unknowns_from_nodes(dz.data(), x.data());

    const double scale = z.template lpNorm<Eigen::Infinity>();
    fixed_point_report report;
    for (int it = 1; it <= max_iterations_; ++it) {
      report.iterations = it;
      Scheme::residual(P_, z.data(), x.data(), h, R.data());
      const vector dx = lu_.solve(R);
      x -= dx;
      report.residual_norm = R.template lpNorm<Eigen::Infinity>();
      report.last_increment = dx.template lpNorm<Eigen::Infinity>();
      if (it == 1) report.first_increment = report.last_increment;
      if (!x.allFinite()) return report;
      if (report.last_increment <= tol_.increment_tol * std::fmax(1.0, scale)) {
        Scheme::residual(P_, z.data(), x.data(), h, R.data());
        report.residual_norm = R.template lpNorm<Eigen::Infinity>();
        // Newton's residual test (newton.hpp) with the iteration matrix L in the place of the
        // tangent: the residual of the eliminated form has the scale of L x (M / h), and its
        // rounding grows with ||L||. Without that factor (as here before) converged steps at
        // omega = 1000 were rejected as stalled at residuals of 5e-14.
        const double xn = x.template lpNorm<Eigen::Infinity>();
        if (report.residual_norm <= l_norm_ * (tol_.residual_tol * xn + 64 * DBL_EPSILON * (xn + scale))) {
          Scheme::nodes_from_unknowns(P_, z.data(), x.data(), h, dz.data());
          z += dz.template tail<Scheme::n_state>();
          report.converged = true;
          return report;
        }
      }
    }
    return report;
  }

 private:
  // L = (1/h) E (x) M, block (I, J) = E_IJ M / h, factorised once per step size.
  void factor(double h) {
    double Mc[ndof][ndof];
    Scheme::mass_matrix(P_, Mc);
    Eigen::Matrix<double, n, n> L;
    for (int I = 0; I < k; ++I)
      for (int J = 0; J < k; ++J)
        for (int i = 0; i < ndof; ++i)
          for (int j = 0; j < ndof; ++j) L(I * ndof + i, J * ndof + j) = Scheme::E[I][J] * Mc[i][j] / h;
    lu_.compute(L);
    l_norm_ = L.cwiseAbs().rowwise().sum().maxCoeff();
    h_ = h;
  }

  typename Scheme::parameters P_;
  tfem::newton_options tol_;  // only the two tolerances are used
  int max_iterations_;
  double h_ = 0.0, l_norm_ = 1.0;  // l_norm_ = ||L||_inf
  Eigen::PartialPivLU<Eigen::Matrix<double, n, n>> lu_;
};

}  // namespace tfem_stress
