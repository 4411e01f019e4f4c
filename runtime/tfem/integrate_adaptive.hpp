// Step size control for a cg_stepper, in the style of Boost.Odeint's integrate_adaptive:
// each element is taken with try_step, whose error estimate is the difference between the
// element's end value and the predictor's (cg_stepper.hpp: no extra solve); a step whose
// scaled estimate exceeds 1, or whose iteration fails, is retried from the same state with
// a smaller step. The energy-exact schemes (exact, discrete-gradient) keep H to round-off
// under any step sequence, since (20) holds element by element.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <tfem/integrate.hpp>
#include <tfem/newton.hpp>

namespace tfem {

// The scaled error of a step is max_i |e_i| / (atol + rtol max(|z_1,i|, |z_end,i|)); a step
// is accepted when it is at most 1. With the predictor's estimate (order k + 1, while the
// nodes are accurate to order 2k with gauss:k) the error actually made is far below the
// tolerance for k > 1: tolerances are a knob, as with every controller, not a guarantee.
struct step_tolerances {
  double rtol = 1e-8;
  double atol = 1e-8;
};

// The controller: h_new = h fac, fac = safety err_n^(-b1/q) err_{n-1}^(-b2/q)
// (h_n / h_{n-1})^(-a2) clamped to [fac_min, fac_max], q the estimate's order, err_{n-1}
// and h_{n-1} those of the previous accepted step. The default b1 = 0.7, b2 = -0.4 is the
// PI controller of Gustafsson (Hairer & Wanner II, IV.2; 0.7/q and 0.4/q): on Pleiades it
// rejects about half as many steps as the elementary controller b1 = 1, b2 = a2 = 0 of
// Hairer, Norsett & Wanner I, II.4, at about the same evaluations for equal final error
// (docs/adaptive.md, "The controller"). b1 = b2 = a2 = 1/4 is Soderlind's H211b filter
// (ACM TOMS 29 (2003)).
// The first step, and the first after a rejection, use the elementary rule; no growth
// right after a rejection; a failed iteration retries with h fac_failed. h stays in
// [h_min, h_max]; a step that would need less than h_min ends the integration with
// step_size_too_small, and so does an accepted step at h_min after which the controller
// asks for less.
struct step_size_control {
  double h_min = 0.0;  // 0: 1e-12 of the interval
  double h_max = std::numeric_limits<double>::infinity();
  double safety = 0.9;
  double fac_min = 0.2;
  double fac_max = 5.0;
  double fac_failed = 0.25;
  double b1 = 0.7, b2 = -0.4, a2 = 0.0;
};

namespace detail {
template <class State>
double scaled_error(const State& z1, const State& z_end, const State& estimate, const step_tolerances& tol) {
  double e = 0.0;
  for (int i = 0; i < estimate.size(); ++i) {
    const double scale = tol.atol + tol.rtol * std::fmax(std::fabs(z1[i]), std::fabs(z_end[i]));
    e = std::fmax(e, std::fabs(estimate[i]) / scale);
  }
  return std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
}
}  // namespace detail

// From t0 to exactly t1 (the last step is shortened to end there), starting with step h0.
// Throws std::invalid_argument for h0 <= 0, tolerances < 0 (or both 0), h_min > h_max.
// The observer sees the first node and every accepted step's end. result.steps counts the
// accepted steps, result.rejected the retried ones, result.h_min_used / h_max_used the
// extremes of the accepted steps (a last step shortened to land on t1 not among them).
template <class Stepper, class Observer>
integrate_result integrate_adaptive(Stepper& stepper, typename Stepper::state_type& z, double t0, double t1,
                                    double h0, const step_tolerances& tol, Observer&& observer,
                                    step_size_control control = {}) {
  using state_type = typename Stepper::state_type;
  // Arguments that would make the loop meaningless (or endless: a NaN step never shrinks
  // below h_min) are refused before anything is stepped.
  if (!(h0 > 0.0) || !std::isfinite(h0)) throw std::invalid_argument("integrate_adaptive: h0 must be positive and finite");
  if (!(tol.rtol >= 0.0 && tol.atol >= 0.0) || !std::isfinite(tol.rtol) || !std::isfinite(tol.atol) ||
      (tol.rtol == 0.0 && tol.atol == 0.0))
    throw std::invalid_argument("integrate_adaptive: tolerances must be finite, >= 0 and not both 0");
  if (!std::isfinite(t0) || !std::isfinite(t1)) throw std::invalid_argument("integrate_adaptive: t0 and t1 must be finite");
  const double h_min = control.h_min > 0.0 ? control.h_min : 1e-12 * std::fabs(t1 - t0);
  if (!(h_min <= control.h_max)) throw std::invalid_argument("integrate_adaptive: h_min exceeds h_max");
  integrate_result result;
  if (!detail::keep_going(observer, static_cast<const state_type&>(z), t0, result)) return result;
  if (!(t1 > t0)) return result;
  double h = std::clamp(h0, h_min, control.h_max);
  double t = t0;
  bool after_rejection = false;
  // The previous accepted step's scaled error and size (NaN: none, or a rejection since).
  double err_prev = NAN, h_prev = NAN;
  while (t < t1) {
    // Land on t1: a step that would end within 1e-12 of the interval short of it, or beyond it, ends on it.
    const bool last = t + h >= t1 - 1e-12 * (t1 - t0);
    const double step = last ? t1 - t : h;
    double err = 0.0;
    int order = 2;
    auto accept = [&](const state_type& z1, const state_type& z_end, const state_type& estimate, int q) {
      err = detail::scaled_error(z1, z_end, estimate, tol);
      order = q;
      return err <= 1.0;
    };
    result.last = stepper.try_step(z, t, step, accept);
    result.newton_iterations += static_cast<std::size_t>(result.last.iterations);
    result.fixed_point_sweeps += static_cast<std::size_t>(result.last.sweeps);
    result.jacobians += static_cast<std::size_t>(result.last.jacobians);
    const bool solved = result.last.status == newton_status::converged;
    result.last_error_estimate = solved ? err : NAN;
    double factor;
    if (!solved) {
      factor = control.fac_failed;  // the iteration could not solve the element: a step too large for it
    } else {
      // A zero estimate (a step the predictor already got to round-off) counts as 1e-10,
      // so the filter's history stays finite.
      const double e = std::fmax(err, 1e-10);
      if (std::isnan(err_prev) || after_rejection) {
        factor = control.safety * std::pow(e, -1.0 / order);
      } else {
        factor = control.safety * std::pow(e, -control.b1 / order) * std::pow(err_prev, -control.b2 / order) *
                 std::pow(step / h_prev, -control.a2);
      }
      factor = std::clamp(factor, control.fac_min, after_rejection ? 1.0 : control.fac_max);
    }
    if (!solved || !result.last.committed) {
      ++result.rejected;
      after_rejection = true;
      err_prev = NAN;
      if (step <= h_min) {
        result.status = solved ? newton_status::step_size_too_small : result.last.status;
        result.t_fail = t;
        result.step_fail = result.steps + 1;
        return result;
      }
      h = std::max(step * std::min(factor, 0.9), h_min);
      continue;
    }
    after_rejection = false;
    ++result.steps;
    ++result.steps_by_kind[static_cast<int>(result.last.used)];
    if (!last || std::isnan(result.h_min_used)) {
      result.h_min_used = std::isnan(result.h_min_used) ? step : std::fmin(result.h_min_used, step);
      result.h_max_used = std::isnan(result.h_max_used) ? step : std::fmax(result.h_max_used, step);
    }
    t = last ? t1 : t + step;
    if (!detail::keep_going(observer, static_cast<const state_type&>(z), t, result)) return result;
    // The shortened last step says nothing about the step size the solution wants.
    if (!last) {
      // An accepted step at h_min after which the controller asks for a smaller one: at the
      // floor the estimate no longer falls with h (its rounding grows like eps |z| / h), so
      // the run would creep on at h_min, 1e12 steps for the default floor (Pleiades, cG(6),
      // tol 1e-11: steps of 3e-12 from t = 6.6e-5 on). It ends as a rejection at h_min does.
      if (step <= h_min && step * factor < h_min) {
        result.status = newton_status::step_size_too_small;
        result.t_fail = t;
        result.step_fail = result.steps + 1;
        return result;
      }
      h = std::clamp(step * factor, h_min, control.h_max);
      err_prev = std::fmax(err, 1e-10);
      h_prev = step;
    }
  }
  return result;
}

}  // namespace tfem
