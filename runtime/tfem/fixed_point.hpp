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
#include <tfem/forms/inline.hpp>
#include <tfem/newton.hpp>

namespace tfem {

struct fixed_point_control {
  // Give up early (status not_contracting) once the mean contraction factor of the
  // increments exceeds this from the fourth sweep on (detail::contracts_too_slowly); the
  // automatic iteration sets it, a user's explicit fixed point runs on (1: never).
  double max_contraction = 1.0;
  // Growth of ||r|| to this times the first sweep's ends the iteration. The EQUIP map
  // (forms/equip.hpp) raises it: a step of its alpha on converged stages moves them, by design,
  // far more than the first increment of a well-predicted element.
  double max_growth = 1e3;
};

// Sweeps x <- Phi(x) from the predictor x until the increment reaches round-off, at most
// options.max_sweeps times. The last sweep gives r = x_m - Phi(x_m), the residual of the
// fixed-point form at x_m (the preconditioned residual S^-1 R, whose tangent is I - Phi' ~ I);
// x_{m+1} = Phi(x_m) is accepted, closer to the solution than x_m by the contraction factor,
// only if r passes Newton's two tests (newton_options) with ||K|| = 1:
//   ||r|| <= increment_tol max(1, ||z_1||) and ||r|| <= residual_tol ||x|| + 64 eps (||x|| + ||z_1||),
// so no extra residual evaluation is needed and no step is accepted unchecked.
// Round-off (detail::reached_roundoff) is judged on the increment c = measure(x_m, Phi(x_m),
// ||r||) (by default c = ||r||): reached at the floor 4 eps ||x||, or when c no longer
// decreases. A map whose output depends on part of its input only (the Gauss-Seidel sweep
// reads the q stages, not the p stages) measures the increment of that part: the rest is a
// function of it, computed from the previous sweep's q stages, and its increment is
// ~ 1 / h times larger without saying anything more about the distance to the solution
// (pendulum, h = 0.01: 3.65 sweeps per step instead of 4.33, docs/iterations.md).
// The looser floor eps max(1, ||z_1||) at which GNI_IRK2 stops was tried and dropped: it
// saves a sweep on the outer solar system, but the energy of `exact` on a polynomial H then
// drifts to 6e-12 over 1e4 steps (tests/numerics/test_conservation.cpp).
// A sweep whose c does not decrease above that level counts as a stall; three in a row,
// or growth of ||r|| to 1e3 times the first, end the iteration (not_contracting).
// map(x, phi) returns 0 or the scheme's fault code (1 = singular mass matrix).
// Forced inline (TFEM_FORMS_INLINE): as a call it cost the pendulum's eliminated-form step
// ~100 of ~1180 instructions (callgrind; the compiler kept it out of line as a clone).
template <int N, class MapFn, class MeasureFn>
TFEM_FORMS_INLINE step_report fixed_point_solve(Eigen::Matrix<double, N, 1>& x, double state_norm, MapFn&& map, MeasureFn&& measure,
                              const newton_options& options, const fixed_point_control& control = {}) {
  using vector = Eigen::Matrix<double, N, 1>;
  vector phi;
  step_report report;
  report.used = iteration_kind::fixed_point;
  const double increment_limit = options.increment_tol * std::fmax(1.0, state_norm);
  double previous = INFINITY, before = INFINITY, first = INFINITY;
  // max_contraction^(sweep - 1), kept from sweep to sweep: the same products as
  // detail::contracts_too_slowly forms, without its loop over the sweeps in every sweep.
  const bool watch_contraction = control.max_contraction < 1.0;
  double contraction_bound = 1.0;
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
    const double c = measure(x, phi, r);
    // ||x|| only once the increment test passes (the residual test and the floor need it).
    if (r <= increment_limit) {
      const double xn = x.template lpNorm<Eigen::Infinity>();
      if (r <= options.residual_tol * xn + 64.0 * DBL_EPSILON * (xn + state_norm) &&
          detail::reached_roundoff(c, previous, before, detail::roundoff_floor(xn))) {
        x = phi;
        report.increment_norm = r;
        return report;
      }
    }
    if (sweep == 1) first = r;
    stalls = c >= previous ? stalls + 1 : 0;
    if (stalls >= 3 || r > control.max_growth * first) break;
    // detail::contracts_too_slowly: from the fourth sweep on, inc / first > max_contraction^(m-1).
    if (watch_contraction) {
      if (sweep >= 2) contraction_bound *= control.max_contraction;
      if (sweep >= 4 && first > 0 && r > contraction_bound * first) break;
    }
    before = previous;
    previous = c;
    x = phi;
    report.increment_norm = r;
  }
  report.status = newton_status::not_contracting;
  return report;
}

// The same, judging round-off on the whole increment ||x_m - Phi(x_m)||.
template <int N, class MapFn>
TFEM_FORMS_INLINE step_report fixed_point_solve(Eigen::Matrix<double, N, 1>& x, double state_norm, MapFn&& map,
                              const newton_options& options, const fixed_point_control& control = {}) {
  using vector = Eigen::Matrix<double, N, 1>;
  auto whole = [](const vector&, const vector&, double r) { return r; };
  return fixed_point_solve<N>(x, state_norm, map, whole, options, control);
}

}  // namespace tfem
