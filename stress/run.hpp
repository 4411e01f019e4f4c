// One run of a cg_stepper over n uniform steps, with what every case reports: whether
// Newton converged, iterations per step, the largest energy and invariant errors, run time.
#pragma once
#include <array>
#include <cmath>
#include <cstddef>

#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>

#include "output.hpp"

namespace tfem_stress {

template <class Scheme>
struct run_stats {
  tfem::integrate_result result;
  double H0 = 0.0;
  double max_abs_dH = 0.0;                                 // max_n |H_n - H_0|
  std::array<double, Scheme::n_invariants> max_abs_dinv{};  // max_n |I_n - I_0| per invariant
  double seconds = 0.0;

  double iterations_per_step() const {
    return result.steps ? double(result.newton_iterations) / double(result.steps) : NAN;
  }
};

// extra(z, t) is called at every node as well (e.g. a comparison with an exact solution).
template <class Scheme, class Extra>
run_stats<Scheme> run_steps(tfem::cg_stepper<Scheme>& stepper, typename tfem::cg_stepper<Scheme>::state_type z,
                            double h, std::size_t n, Extra&& extra, tfem::integrate_options options = {}) {
  run_stats<Scheme> stats;
  const auto& P = stepper.parameters();
  stats.H0 = Scheme::hamiltonian(P, z.data());
  std::array<double, Scheme::n_invariants> inv0{}, inv{};
  Scheme::invariants(P, z.data(), inv0.data());
  auto observe = [&](const auto& zn, double t) {
    stats.max_abs_dH = std::fmax(stats.max_abs_dH, std::fabs(Scheme::hamiltonian(P, zn.data()) - stats.H0));
    Scheme::invariants(P, zn.data(), inv.data());
    for (int i = 0; i < Scheme::n_invariants; ++i)
      stats.max_abs_dinv[i] = std::fmax(stats.max_abs_dinv[i], std::fabs(inv[i] - inv0[i]));
    extra(zn, t);
  };
  const double start = now_seconds();
  stats.result = tfem::integrate_n_steps(stepper, z, 0.0, h, n, observe, options);
  stats.seconds = seconds_since(start);
  return stats;
}

template <class Scheme>
run_stats<Scheme> run_steps(tfem::cg_stepper<Scheme>& stepper, typename tfem::cg_stepper<Scheme>::state_type z,
                            double h, std::size_t n, tfem::integrate_options options = {}) {
  return run_steps(stepper, z, h, n, [](const auto&, double) {}, options);
}

// What the iteration did per step, for stress.md: linear solves (Newton, simplified
// Newton) and fixed-point sweeps (the automatic iteration takes either, per step).
inline std::string per_step_text(const tfem::integrate_result& r) {
  if (r.steps == 0) return "no steps";
  const double n = double(r.steps);
  return format("%.2f solves + %.2f sweeps per step", double(r.newton_iterations) / n,
                double(r.fixed_point_sweeps) / n);
}

// "ok" or the failure in one line, for stress.md.
inline std::string status_text(const tfem::integrate_result& r) {
  return r.ok() ? std::string("Newton converged in every step") : "FAILED: " + r.message();
}

}  // namespace tfem_stress
