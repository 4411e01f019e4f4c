// Integration loops in the style of Boost.Odeint: repeated do_step over a sequence of
// time nodes, an observer called at the first node and after every successful step.
// They stop at the first failed step and say where and why, and where an observer that
// returns bool returns false (a terminal event, tfem/events.hpp).
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <type_traits>
#include <tfem/newton.hpp>

namespace tfem {

// [[nodiscard]]: a loop that ignores a failed integration would go on from a stale state.
struct [[nodiscard]] integrate_result {
  newton_status status = newton_status::converged;
  std::size_t steps = 0;              // successful steps
  std::size_t newton_iterations = 0;  // linear solves over all steps, including a failed last one
  std::size_t fixed_point_sweeps = 0; // Phi evaluations over all steps (iteration.hpp)
  std::size_t jacobians = 0;          // tangent or Jacobian evaluations over all steps
  // Successful steps by the iteration that solved them, indexed by iteration_kind
  // (automatic is never an entry: it always resolves to one of the other three).
  std::size_t steps_by_kind[n_iteration_kinds] = {};
  double t_fail = NAN;                // start of the element that failed
  std::size_t step_fail = 0;          // its number, counting from 1
  step_report last;                   // report of the last step attempted
  std::size_t halvings = 0;           // failed elements retried as two halves
  // Step size control (integrate_adaptive): steps refused by the error estimate or by the
  // iteration and retried from the same state, the step sizes of the accepted steps, and
  // the last scaled error estimate (<= 1 accepted).
  std::size_t rejected = 0;
  double h_min_used = NAN, h_max_used = NAN;
  double last_error_estimate = NAN;
  // The observer returned false at the last node it saw: the loop stopped there, not failed.
  bool stopped = false;

  bool ok() const { return status == newton_status::converged; }

  // "ok", or a one-line reason fit for an error message and for summary.json.
  std::string message() const {
    if (ok()) return "ok";
    char where[96];
    std::snprintf(where, sizeof where, "at t = %.10g (step %zu)", t_fail, step_fail);
    char text[320];
    switch (status) {
      case newton_status::max_iterations:
        std::snprintf(text, sizeof text, "%s did not converge %s after %d iterations, residual norm %.2g",
                      last.used == iteration_kind::simplified_newton ? "simplified Newton" : "Newton", where,
                      last.iterations, last.residual_norm);
        break;
      case newton_status::not_contracting:
        if (last.used == iteration_kind::fixed_point)
          std::snprintf(text, sizeof text,
                        "fixed-point iteration did not converge %s (%d sweeps, residual norm %.2g): the step is "
                        "too large for it (stiff); use --iteration auto or newton, or a smaller step",
                        where, last.sweeps, last.residual_norm);
        else
          std::snprintf(text, sizeof text, "%s diverged %s after %d iterations, residual norm %.2g",
                        last.used == iteration_kind::simplified_newton ? "simplified Newton" : "Newton", where,
                        last.iterations, last.residual_norm);
        break;
      case newton_status::non_finite:
        std::snprintf(text, sizeof text,
                      "non-finite value (NaN or Inf) in H's derivatives, the residual or the increment %s, "
                      "Newton iteration %d, residual norm %.2g",
                      where, last.iterations, last.residual_norm);
        break;
      case newton_status::step_size_too_small:
        std::snprintf(text, sizeof text,
                      "the step size control needs a step below h_min %s (last error estimate %.2g of the "
                      "tolerance): lower --h-min or loosen --tol",
                      where, last_error_estimate);
        break;
      case newton_status::bad_step_density:
        std::snprintf(text, sizeof text,
                      "the reversible step control's step density is not positive and finite %s (the time scale "
                      "changes too much over one step): use a smaller initial --h",
                      where);
        break;
      case newton_status::singular_tangent:
        std::snprintf(text, sizeof text, "singular Newton tangent %s in iteration %d, residual norm %.2g", where,
                      last.iterations, last.residual_norm);
        break;
      default:
        std::snprintf(text, sizeof text,
                      "singular mass matrix (not positive definite) %s in Newton iteration %d, residual norm %.2g",
                      where, last.iterations, last.residual_norm);
        break;
    }
    return text;
  }
};

// Off by default: a failed element is an error. With max_halvings = m, it is retried as
// two halves, up to m times nested (h / 2^m at the finest); result.halvings counts them.
struct integrate_options {
  int max_halvings = 0;
};

namespace detail {
// Observers return void, or bool: false asks the loop to stop after this node. Only a
// plain bool counts, so that an observer returning anything else is never read as "stop".
template <class Observer, class State>
bool notify(Observer& observer, const State& z, double t) {
  if constexpr (std::is_same_v<std::invoke_result_t<Observer&, const State&, double>, bool>) {
    return observer(z, t);
  } else {
    observer(z, t);
    return true;
  }
}

// notify(), recording a stop in result.
template <class Observer, class State>
bool keep_going(Observer& observer, const State& z, double t, integrate_result& result) {
  if (notify(observer, z, t)) return true;
  result.stopped = true;
  return false;
}

// One element from t to t + h. If it fails and halvings remain, the element is retried as
// two of h/2 (recursively); the observer sees the node in the middle of each split. Returns
// false, with the failure recorded in result, if the step could not be completed (or the
// observer stopped the loop at the node in the middle: result.stopped).
template <class Stepper, class Observer>
bool advance(Stepper& stepper, typename Stepper::state_type& z, double t, double h, int halvings,
             integrate_result& result, Observer& observer) {
  result.last = stepper.do_step(z, t, h);
  result.newton_iterations += static_cast<std::size_t>(result.last.iterations);
  result.fixed_point_sweeps += static_cast<std::size_t>(result.last.sweeps);
  result.jacobians += static_cast<std::size_t>(result.last.jacobians);
  if (result.last.status == newton_status::converged) {
    ++result.steps;
    ++result.steps_by_kind[static_cast<int>(result.last.used)];
    return true;
  }
  if (halvings > 0) {
    ++result.halvings;
    if (!advance(stepper, z, t, 0.5 * h, halvings - 1, result, observer)) return false;
    if (!keep_going(observer, static_cast<const typename Stepper::state_type&>(z), t + 0.5 * h, result))
      return false;
    return advance(stepper, z, t + 0.5 * h, 0.5 * h, halvings - 1, result, observer);
  }
  result.status = result.last.status;
  result.t_fail = t;
  result.step_fail = result.steps + 1;
  return false;
}
}  // namespace detail

// n steps of size h from t0; node times t_i = t0 + i h (not summed, so no drift in t).
template <class Stepper, class Observer>
integrate_result integrate_n_steps(Stepper& stepper, typename Stepper::state_type& z, double t0, double h,
                                   std::size_t n, Observer&& observer, integrate_options options = {}) {
  integrate_result result;
  if (!detail::keep_going(observer, static_cast<const typename Stepper::state_type&>(z), t0, result)) return result;
  for (std::size_t i = 0; i < n; ++i) {
    if (!detail::advance(stepper, z, t0 + double(i) * h, h, options.max_halvings, result, observer)) break;
    if (!detail::keep_going(observer, static_cast<const typename Stepper::state_type&>(z), t0 + double(i + 1) * h,
                            result))
      break;
  }
  return result;
}

// Steps of size h from t0 to exactly t1. If (t1 - t0) / h is an integer to within 1e-9
// (relative), that many steps; otherwise the whole steps that fit, then a shorter one.
// Either way the last step is t1 - t_{n-1}, so the last element ends exactly on t1.
// Unlike Boost.Odeint's integrate_const (also through tfem/odeint.hpp), which never shortens
// a step: it stops at the last t0 + n dt from which another dt would pass t1 by more than an
// absolute 2.2e-16, so it can end before t1, and a whole step early when (t1 - t0) / h is an
// integer only up to rounding (t1 = 3, h = 0.1: odeint 29 steps to 2.9000000000000004, here
// 30 to 3). Odeint's integrate_adaptive with a plain stepper does what this one does for a
// non-integer ratio (same nodes t0 + i h, last step t1 - t_{n-1}). docs/architecture.md.
template <class Stepper, class Observer>
integrate_result integrate_const(Stepper& stepper, typename Stepper::state_type& z, double t0, double t1,
                                 double h, Observer&& observer, integrate_options options = {}) {
  integrate_result result;
  if (!detail::keep_going(observer, static_cast<const typename Stepper::state_type&>(z), t0, result)) return result;
  const double ratio = (t1 - t0) / h;
  if (!(ratio > 0.0)) return result;
  const double nearest = std::round(ratio);
  const bool whole = std::fabs(ratio - nearest) <= 1e-9 * std::fmax(1.0, ratio);
  const auto uniform = static_cast<std::size_t>(whole ? nearest : std::floor(ratio));
  const std::size_t n = whole ? uniform : uniform + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = t0 + double(i) * h;
    const double t_next = i + 1 == n ? t1 : t0 + double(i + 1) * h;
    const double step = i + 1 == n ? t1 - t : h;  // the last element ends exactly on t1
    if (!detail::advance(stepper, z, t, step, options.max_halvings, result, observer)) break;
    if (!detail::keep_going(observer, static_cast<const typename Stepper::state_type&>(z), t_next, result)) break;
  }
  return result;
}

// Steps between consecutive given time nodes (non-uniform meshes), h_n = t_n - t_{n-1}.
template <class Stepper, class TimeIterator, class Observer>
integrate_result integrate_times(Stepper& stepper, typename Stepper::state_type& z, TimeIterator times_begin,
                                 TimeIterator times_end, Observer&& observer, integrate_options options = {}) {
  integrate_result result;
  if (times_begin == times_end) return result;
  double t = *times_begin;
  if (!detail::keep_going(observer, static_cast<const typename Stepper::state_type&>(z), t, result)) return result;
  for (auto it = ++times_begin; it != times_end; ++it) {
    const double t_next = *it;
    if (!detail::advance(stepper, z, t, t_next - t, options.max_halvings, result, observer)) break;
    if (!detail::keep_going(observer, static_cast<const typename Stepper::state_type&>(z), t_next, result)) break;
    t = t_next;
  }
  return result;
}

}  // namespace tfem
