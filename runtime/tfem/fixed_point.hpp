// The fixed-point iteration x <- Phi(x) for the system of one time element, written as
// x = Phi(x) (docs/generated-interface.md: R(x) = S (x - Phi(x)) with a constant S). In the
// Runge-Kutta form Phi(Y)_l = h sum_m a_lm Jmat grad H(z_1 + Y_m), the iteration Hairer's
// GNI_IRK2 uses (Hairer, Lubich & Wanner, GNI, VIII.6): one sweep costs the k gradient
// evaluations of one residual and nothing else, and it contracts with factor ~ h ||a|| L
// (L the Lipschitz constant of the vector field), so for non-stiff problems a good
// predictor (the previous element's polynomial, cg_stepper) leaves a few sweeps.
#pragma once
#include <Eigen/Core>
#include <cfloat>
#include <cmath>
#include <tfem/newton.hpp>

namespace tfem {

struct fixed_point_control {
  // Give up early (status not_contracting) once the observed contraction factor
  // ||dx_m|| / ||dx_{m-1}|| exceeds this after `probe_sweeps` sweeps; automatic iteration
  // sets it (e.g. 0.35: then the sweeps to round-off would cost more than a simplified
  // Newton step), a user's explicit fixed point runs to max_sweeps (limit 1).
  double max_contraction = 1.0;
  int probe_sweeps = 3;
};

// Sweeps x <- Phi(x) from the predictor x until the increment reaches round-off
// (detail::reached_roundoff: at the floor, no longer decreasing, or the remaining error
// estimated from the observed contraction below the floor), at most options.max_sweeps
// times. The last sweep gives r = x_m - Phi(x_m), the residual of the fixed-point form at
// x_m (the preconditioned residual S^-1 R, whose tangent is I - Phi' ~ I); x_{m+1} = Phi(x_m)
// is accepted, closer to the solution than x_m by the contraction factor, only if r passes
// Newton's two tests (newton_options) with ||K|| = 1:
//   ||r|| <= increment_tol max(1, ||z_1||) and ||r|| <= residual_tol ||x|| + 64 eps (||x|| + ||z_1||).
// So no extra residual evaluation is needed and no step is accepted unchecked. A sweep
// that does not decrease the increment above that level counts as a stall; three in a row,
// or growth to 1e3 times the first increment, end the iteration (not_contracting).
// map(x, phi) returns 0 or the scheme's fault code (1 = singular mass matrix).
template <int N, class MapFn>
step_report fixed_point_solve(Eigen::Matrix<double, N, 1>& x, double state_norm, MapFn&& map,
                              const newton_options& options, const fixed_point_control& control = {}) {
  using vector = Eigen::Matrix<double, N, 1>;
  vector phi;
  step_report report;
  report.used = iteration_kind::fixed_point;
  const double increment_limit = options.increment_tol * std::fmax(1.0, state_norm);
  double previous = INFINITY, first = INFINITY;
  int stalls = 0;
  for (int sweep = 1; sweep <= options.max_sweeps; ++sweep) {
    report.sweeps = sweep;
    if (map(x, phi) != 0) {
      report.status = newton_status::singular_mass_matrix;
      return report;
    }
    const double r = (x - phi).template lpNorm<Eigen::Infinity>();
    report.residual_norm = r;
    if (!std::isfinite(r)) {
      report.status = newton_status::non_finite;
      return report;
    }
    const double xn = x.template lpNorm<Eigen::Infinity>();
    const bool small = r <= increment_limit &&
                       r <= options.residual_tol * xn + 64.0 * DBL_EPSILON * (xn + state_norm);
    if (small && detail::reached_roundoff(r, previous, detail::roundoff_floor(xn))) {
      x = phi;
      report.increment_norm = r;
      return report;
    }
    if (sweep == 1) first = r;
    stalls = r >= previous ? stalls + 1 : 0;
    if (stalls >= 3 || r > 1e3 * first) break;
    if (sweep > control.probe_sweeps && control.max_contraction < 1.0 &&
        std::pow(r / first, 1.0 / double(sweep - 1)) > control.max_contraction)
      break;
    previous = r;
    x = phi;
    report.increment_norm = r;
  }
  report.status = newton_status::not_contracting;
  return report;
}

}  // namespace tfem
