// Work-precision tasks for a generated cG(k) stepper: one task per step count, each a
// full integrate_const over [0, T] with a fresh stepper (so every timed repetition does
// the same work, first-step predictor included).
#pragma once
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>
#include <tfem/integrate_adaptive.hpp>
#include <tfem/integrate_reversible.hpp>

#include "iterations.hpp"
#include "study.hpp"

namespace bench {

// "tfem cG(3) gauss:3" from the scheme's own constants, and a variant (e.g. "full form")
// where one model is benchmarked in two forms.
template <class Scheme>
std::string tfem_method_name(const std::string& variant = "") {
  return "tfem cG(" + std::to_string(Scheme::k) + ") " + Scheme::quadrature_name + (variant.empty() ? "" : " " + variant);
}

// The generated stepper starts from the model's [initial], the peers and the reference from
// the hand-written problem's initial_state(): they must be the same doubles, or every error
// would include their difference.
template <class Scheme, class Problem>
void require_same_initial_state(const Problem& problem) {
  static_assert(2 * Scheme::ndof == Problem::n_state, "scheme and problem differ in size");
  typename tfem::cg_stepper<Scheme>::state_type z;
  Scheme::initial_state(typename Scheme::parameters{}, z.data());
  const auto z0 = problem.initial_state();
  for (int i = 0; i < Problem::n_state; ++i)
    if (z[i] != z0[i]) {
      char text[256];
      std::snprintf(text, sizeof text, "%s: initial state entry %d is %.17g in the generated stepper, %.17g in problems.hpp",
                    tfem_method_name<Scheme>().c_str(), i, double(z[i]), z0[i]);
      throw std::runtime_error(text);
    }
}

// The counts every tfem task reports, from an integrate_* result.
inline void record_counts(const tfem::integrate_result& r, run_outcome& o) {
  o.ok = r.ok();
  if (!o.ok) o.failure = r.message();
  o.steps = long(r.steps);
  o.newton_iterations = long(r.newton_iterations);
  o.fixed_point_sweeps = long(result_sweeps(r));
  double by_kind[4];
  result_steps_by_kind(r, by_kind);
  o.steps_fixed_point = long(by_kind[int(iteration::fixed_point)]);
  o.steps_simplified_newton = long(by_kind[int(iteration::simplified_newton)]);
  o.steps_newton = long(by_kind[int(iteration::newton)]);
}

// One run from the hand-written problem's initial state (the peers' and the reference's
// starting point) with a fresh stepper of parameters P: integrate(stepper, z, observe) steps
// it and returns the integrate_result; the outcome gets the counts, the end state, the step
// size range and, if monitor, max |H_n - H_0|.
template <class Scheme, class Problem, class Integrate>
run_outcome run_from_problem(const Problem& problem, const typename Scheme::parameters& P, bool monitor,
                             Integrate&& integrate) {
  tfem::cg_stepper<Scheme> stepper(P);
  typename tfem::cg_stepper<Scheme>::state_type z;
  const auto z0 = problem.initial_state();
  for (int i = 0; i < Problem::n_state; ++i) z[i] = z0[i];
  run_outcome o;
  const double H0 = problem.energy(z.data());
  auto observe = [&](const auto& x, double) {
    if (monitor) o.energy_error = std::fmax(o.energy_error, std::fabs(problem.energy(x.data()) - H0));
  };
  const tfem::integrate_result r = integrate(stepper, z, observe);
  record_counts(r, o);
  o.z_end.assign(z.data(), z.data() + z.size());
  o.rejected = long(r.rejected);
  o.h_min = r.h_min_used;
  o.h_max = r.h_max_used;
  return o;
}

template <class Scheme, class Problem>
void add_tfem_tasks(const Problem& problem, double T, const std::vector<long>& counts, std::vector<task>& out,
                    const std::string& variant = "") {
  require_same_initial_state<Scheme>(problem);
  for (const long n : counts) {
    const double h = T / double(n);
    char setting[32];
    std::snprintf(setting, sizeof setting, "h=%.4g", h);
    task t;
    t.method = tfem_method_name<Scheme>(variant);
    t.setting = setting;
    t.is_tfem = true;
    t.run = [problem, T, h](bool monitor) {
      tfem::cg_stepper<Scheme> stepper;
      typename tfem::cg_stepper<Scheme>::state_type z;
      Scheme::initial_state(stepper.parameters(), z.data());
      run_outcome o;
      const double H0 = problem.energy(z.data());
      auto observe = [&](const auto& x, double) {
        if (monitor) o.energy_error = std::fmax(o.energy_error, std::fabs(problem.energy(x.data()) - H0));
      };
      const auto r = tfem::integrate_const(stepper, z, 0.0, T, h, observe);
      record_counts(r, o);
      o.z_end.assign(z.data(), z.data() + z.size());
      return o;
    };
    out.push_back(std::move(t));
  }
}

// Time-symmetric steps (integrate_reversible.hpp): h proportional to the model's
// [step_control] time_scale, one task per first step h0 (which fixes the constant of
// proportionality, so the sweep over h0 is a sweep over step counts). Nothing is rejected and
// no error is estimated: the steps cost what a fixed step costs, but they are small only
// where the time scale is (Kepler: at the pericentre).
template <class Scheme, class Problem>
void add_tfem_reversible_tasks(const Problem& problem, const typename Scheme::parameters& P, double T,
                               const std::vector<double>& first_steps, std::vector<task>& out,
                               const std::string& variant = "") {
  static_assert(2 * Scheme::ndof == Problem::n_state, "scheme and problem differ in size");
  for (const double h0 : first_steps) {
    char setting[32];
    std::snprintf(setting, sizeof setting, "h0=%.4g", h0);
    task t;
    t.method = tfem_method_name<Scheme>(variant.empty() ? "reversible steps" : variant + " / reversible steps");
    t.setting = setting;
    t.is_tfem = true;
    t.run = [problem, P, T, h0](bool monitor) {
      return run_from_problem<Scheme>(problem, P, monitor, [&](auto& stepper, auto& z, auto& observe) {
        return tfem::integrate_reversible(stepper, z, 0.0, T, h0, observe);
      });
    };
    out.push_back(std::move(t));
  }
}

// Adaptive runs (the `adaptive` group): one task per tolerance, rtol = atol = tol as for the
// odeint peers, first step 1e-3 as theirs, a fresh stepper with parameters P from the
// problem's own initial state (the peers' and the reference's starting point).
template <class Scheme, class Problem>
void add_tfem_adaptive_tasks(const Problem& problem, const typename Scheme::parameters& P, double T,
                             const std::vector<double>& tols, std::vector<task>& out, const std::string& variant = "") {
  static_assert(2 * Scheme::ndof == Problem::n_state, "scheme and problem differ in size");
  for (const double tol : tols) {
    char setting[32];
    std::snprintf(setting, sizeof setting, "tol=%.4g", tol);
    task t;
    t.method = tfem_method_name<Scheme>(variant);
    t.setting = setting;
    t.is_tfem = true;
    t.run = [problem, P, T, tol](bool monitor) {
      return run_from_problem<Scheme>(problem, P, monitor, [&](auto& stepper, auto& z, auto& observe) {
        return tfem::integrate_adaptive(stepper, z, 0.0, T, 1e-3, tfem::step_tolerances{tol, tol}, observe);
      });
    };
    out.push_back(std::move(t));
  }
}

// The tfem tasks of each problem, one translation unit each (they are the slow ones to compile).
void add_tfem_pendulum_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out);
void add_tfem_double_pendulum_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out);
void add_tfem_kepler_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out);
void add_tfem_solar_system_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out);
void add_tfem_adaptive_kepler_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out);
void add_tfem_adaptive_pleiades_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out);
// The energy-exact group: pendulum and double pendulum (tfem_energy_exact.cpp).
void add_tfem_energy_exact_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out);

}  // namespace bench
