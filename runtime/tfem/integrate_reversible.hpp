// Time-reversible step size control (Hairer & Soderlind, "Explicit, time reversible,
// adaptive step size control", SIAM J. Sci. Comput. 26 (2005)). Standard control chooses
// each step from an error estimate of the step just taken, a rule that is not symmetric:
// run backwards, it picks other steps, and a symmetric method loses what symmetry gives
// it on reversible problems, the bounded error of the first integrals and the linear
// (not quadratic) growth of the phase error (Hairer, Lubich & Wanner, GNI, VIII.1-VIII.3).
//
// Here the steps follow a time scale sigma(z) of the solution given by the model
// ([step_control] time_scale: h proportional to sigma). A step density rho ~ 1/sigma is
// carried along as an extra variable and advanced by a leapfrog rule that is symmetric
// in (z, rho):
//   rho_{1/2} = 1/sigma(z_0) + eps/2 G(z_0),
//   h_{n+1/2} = eps / rho_{n+1/2},   z_{n+1} = Phi_{h_{n+1/2}}(z_n),
//   rho_{n+3/2} = rho_{n+1/2} + eps G(z_{n+1}),
// with G = d rho / d tau = -(grad sigma . f)/sigma, f the vector field and tau the step
// counter (dt/dtau = h): then eps/rho_n tracks eps sigma(z(t_n)). eps = h0 sigma(z_0)^-1,
// so h0 is the first step. Nothing is ever rejected (a rejection would break the symmetry):
// a step the iteration cannot solve ends the integration, and eps is then too large.
#pragma once
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <tfem/integrate.hpp>
#include <tfem/newton.hpp>

namespace tfem {

template <class S, class = void>
struct has_time_scale : std::false_type {};
template <class S>
struct has_time_scale<S, std::void_t<decltype(S::time_scale(std::declval<const typename S::parameters&>(),
                                                           std::declval<const double*>(),
                                                           std::declval<double*>()))>> : std::true_type {};

namespace detail {
// G(z) = -(grad sigma(z) . f(z)) / sigma(z) and sigma(z); false if either is not finite
// or sigma <= 0.
template <class Scheme, class State>
bool step_density_rate(const typename Scheme::parameters& P, const State& z, double& sigma, double& G) {
  constexpr int n = Scheme::n_state;
  double s[n + 1];
  double f[n];
  Scheme::time_scale(P, z.data(), s);
  if (Scheme::vector_field(P, z.data(), f) != 0) return false;
  double rate = 0.0;
  for (int i = 0; i < n; ++i) rate += s[1 + i] * f[i];
  sigma = s[0];
  G = -rate / sigma;
  return sigma > 0.0 && std::isfinite(sigma) && std::isfinite(G);
}
}  // namespace detail

// The controller's state between steps: eps, and the step density rho at the current node
// (rho_n = rho_{n-1/2} + eps/2 G(z_n), the midpoint of the leapfrog). Handing the state of
// a run's last node, with the momenta reversed, to a new run retraces the steps backwards.
struct step_density {
  double eps = 0.0;
  double rho = 0.0;
};

namespace detail {
// n steps (or until a step would reach t1: that one is shortened to land on t1); the loop
// of both integrate_reversible functions.
template <class Stepper, class Observer>
integrate_result reversible_steps(Stepper& stepper, typename Stepper::state_type& z, double t0, double t1,
                                  std::size_t n, step_density& density, Observer& observer, double h_min) {
  using scheme = typename Stepper::scheme_type;
  using state_type = typename Stepper::state_type;
  static_assert(has_time_scale<scheme>::value,
                "integrate_reversible needs the model's [step_control] time_scale (docs/model-format.md)");
  integrate_result result;
  if (!detail::keep_going(observer, static_cast<const state_type&>(z), t0, result)) return result;
  auto fail = [&](newton_status why, double t) {
    result.status = why;
    result.t_fail = t;
    result.step_fail = result.steps + 1;
    return result;
  };
  double sigma = 0.0, G = 0.0;
  if (!step_density_rate<scheme>(stepper.parameters(), z, sigma, G)) return fail(newton_status::bad_step_density, t0);
  double t = t0;
  while (result.steps < n && t < t1) {
    const double rho_half = density.rho + 0.5 * density.eps * G;
    if (!(rho_half > 0.0) || !std::isfinite(rho_half)) return fail(newton_status::bad_step_density, t);
    const double h = density.eps / rho_half;
    if (h < h_min) return fail(newton_status::step_size_too_small, t);
    const bool last = std::isfinite(t1) && t + h >= t1 - 1e-12 * (t1 - t0);
    const double step = last ? t1 - t : h;
    result.last = stepper.do_step(z, t, step);
    result.newton_iterations += static_cast<std::size_t>(result.last.iterations);
    result.fixed_point_sweeps += static_cast<std::size_t>(result.last.sweeps);
    result.jacobians += static_cast<std::size_t>(result.last.jacobians);
    if (result.last.status != newton_status::converged) return fail(result.last.status, t);
    ++result.steps;
    ++result.steps_by_kind[static_cast<int>(result.last.used)];
    if (!last || std::isnan(result.h_min_used)) {
      result.h_min_used = std::isnan(result.h_min_used) ? step : std::fmin(result.h_min_used, step);
      result.h_max_used = std::isnan(result.h_max_used) ? step : std::fmax(result.h_max_used, step);
    }
    t = last ? t1 : t + step;
    if (!step_density_rate<scheme>(stepper.parameters(), z, sigma, G)) return fail(newton_status::bad_step_density, t);
    density.rho = rho_half + 0.5 * density.eps * G;
    if (!detail::keep_going(observer, static_cast<const state_type&>(z), t, result)) return result;
  }
  return result;
}

template <class Stepper>
step_density initial_density(const Stepper& stepper, const typename Stepper::state_type& z, double h0) {
  double sigma = 0.0, G = 0.0;
  if (!step_density_rate<typename Stepper::scheme_type>(stepper.parameters(), z, sigma, G)) return {NAN, NAN};
  return {h0 / sigma, 1.0 / sigma};
}

inline void check_reversible_arguments(double h0, double t0, double h_min) {
  if (!(h0 > 0.0) || !std::isfinite(h0))
    throw std::invalid_argument("integrate_reversible: h0 must be positive and finite");
  if (!std::isfinite(t0)) throw std::invalid_argument("integrate_reversible: t0 must be finite");
  if (!(h_min >= 0.0) || !std::isfinite(h_min))
    throw std::invalid_argument("integrate_reversible: h_min must be finite and >= 0");
}
}  // namespace detail

// From t0 to exactly t1 (the last step is shortened to land there, the one place where the
// symmetry is given up), first step h0: eps = h0 / sigma(z_0), rho_0 = 1 / sigma(z_0).
// h_min (0: 1e-12 of the interval) ends the integration with step_size_too_small instead
// of taking ever shorter steps. Throws std::invalid_argument for h0 <= 0 or non-finite
// arguments. The observer sees the first node and every step's end; result.h_min_used /
// h_max_used as in integrate_adaptive.
template <class Stepper, class Observer>
integrate_result integrate_reversible(Stepper& stepper, typename Stepper::state_type& z, double t0, double t1,
                                      double h0, Observer&& observer, double h_min = 0.0) {
  detail::check_reversible_arguments(h0, t0, h_min);
  if (!std::isfinite(t1)) throw std::invalid_argument("integrate_reversible: t1 must be finite");
  if (!(t1 > t0)) {
    integrate_result none;
    detail::keep_going(observer, static_cast<const typename Stepper::state_type&>(z), t0, none);
    return none;
  }
  step_density density = detail::initial_density(stepper, z, h0);
  return detail::reversible_steps(stepper, z, t0, t1, std::numeric_limits<std::size_t>::max(), density, observer,
                                  h_min > 0.0 ? h_min : 1e-12 * (t1 - t0));
}

// Exactly n steps from t0 with the controller state `density` (updated: on return it holds
// the state at the last node). Start it with reversible_start(stepper, z, h0).
template <class Stepper, class Observer>
integrate_result integrate_reversible_n_steps(Stepper& stepper, typename Stepper::state_type& z, double t0,
                                              std::size_t n, step_density& density, Observer&& observer) {
  if (!std::isfinite(t0)) throw std::invalid_argument("integrate_reversible_n_steps: t0 must be finite");
  return detail::reversible_steps(stepper, z, t0, std::numeric_limits<double>::infinity(), n, density, observer,
                                  0.0);
}

// The controller state at z for a first step of about h0.
template <class Stepper>
step_density reversible_start(const Stepper& stepper, const typename Stepper::state_type& z, double h0) {
  detail::check_reversible_arguments(h0, 0.0, 0.0);
  return detail::initial_density(stepper, z, h0);
}

}  // namespace tfem
