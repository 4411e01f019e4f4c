// Work-precision tasks for a generated cG(k) stepper: one task per step count, each a
// full integrate_const over [0, T] with a fresh stepper (so every timed repetition does
// the same work, first-step predictor included).
#pragma once
#include <cmath>
#include <cstdio>
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>

#include "study.hpp"

namespace bench {

// "tfem cG(3) gauss:3" from the scheme's own constants.
template <class Scheme>
std::string tfem_method_name() {
  return "tfem cG(" + std::to_string(Scheme::k) + ") " + Scheme::quadrature_name;
}

template <class Scheme, class Problem>
void add_tfem_tasks(const Problem& problem, double T, const std::vector<long>& counts, std::vector<task>& out) {
  for (const long n : counts) {
    const double h = T / double(n);
    char setting[32];
    std::snprintf(setting, sizeof setting, "h=%.4g", h);
    task t;
    t.method = tfem_method_name<Scheme>();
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
      o.ok = r.ok();
      if (!o.ok) o.failure = r.message();
      o.z_end.assign(z.data(), z.data() + z.size());
      o.steps = long(r.steps);
      o.newton_iterations = long(r.newton_iterations);
      return o;
    };
    out.push_back(std::move(t));
  }
}

// The tfem tasks of each problem, one translation unit each (they are the slow ones to compile).
void add_tfem_pendulum_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out);
void add_tfem_double_pendulum_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out);

}  // namespace bench
