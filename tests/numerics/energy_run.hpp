// A run of a generated stepper over given step sizes that records its energy error, shared
// by the conservation tests: max |H_n - H_0| on the double states, on the tracked states
// z_n - compensation (H in long double: what the stepper actually carries), and the
// representation floor 8 eps |z_n|_inf |grad H(z_n)|_1 that merely rounding z_n to doubles
// can move H by.
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <ctime>
#include <random>
#include <tfem/cg_stepper.hpp>
#include <vector>

namespace tfem_test {

// Step sizes uniform in [lo, hi] from mt19937_64, mapped by hand (uniform_real_distribution
// is not specified bit for bit across standard libraries).
inline std::vector<double> random_steps(std::size_t n, double lo, double hi, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> h(n);
  for (auto& x : h) x = lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
  return h;
}

struct energy_run {
  double max_dH = 0;          // max_n |H(z_n) - H_0| on the double states
  double max_floor = 0;       // max_n of 8 eps |z_n|_inf |grad H(z_n)|_1: the representation floor
  double max_dH_tracked = 0;  // the same for z_n - compensation, H in long double
  double H0 = 0;
  std::size_t steps = 0;
  bool ok = true;
};

template <class S>
energy_run run_energy(const std::vector<double>& steps, bool extended_refinement = true) {
  constexpr double eps = 2.220446049250313e-16;
  tfem::cg_stepper<S> st;
  st.set_extended_refinement(extended_refinement);
  typename tfem::cg_stepper<S>::state_type z;
  const auto& P = st.parameters();
  S::initial_state(P, z.data());
  energy_run r;
  r.H0 = S::hamiltonian(P, z.data());
  long double z0l[S::n_state];
  for (int i = 0; i < S::n_state; ++i) z0l[i] = z[i];
  const long double H0l = S::hamiltonian(P, z0l);
  double t = 0;
  for (double h : steps) {
    const auto rep = st.do_step(z, t, h);
    if (rep.status != tfem::newton_status::converged) {
      r.ok = false;
      return r;
    }
    t += h;
    ++r.steps;
    double g[S::n_state] = {}, gsum = 0;
    S::gradient(P, z.data(), g);
    for (double x : g) gsum += std::fabs(x);
    r.max_dH = std::fmax(r.max_dH, std::fabs(S::hamiltonian(P, z.data()) - r.H0));
    r.max_floor = std::fmax(r.max_floor, 8 * eps * z.template lpNorm<Eigen::Infinity>() * gsum);
    long double zl[S::n_state];
    for (int i = 0; i < S::n_state; ++i) zl[i] = static_cast<long double>(z[i]) - st.compensation()[i];
    r.max_dH_tracked = std::fmax(r.max_dH_tracked, static_cast<double>(std::fabs(S::hamiltonian(P, zl) - H0l)));
  }
  return r;
}

// CPU seconds per step of n steps of h from the model's initial state, with the extended
// refinement on or off; -1 if a step fails. The cost tests' timing (CPU time: on the shared
// machine the wall time of the same run moved by 2-3x).
template <class S>
double seconds_per_step(double h, int n, bool extended_refinement) {
  tfem::cg_stepper<S> st;
  st.set_extended_refinement(extended_refinement);
  typename tfem::cg_stepper<S>::state_type z;
  S::initial_state(st.parameters(), z.data());
  const std::clock_t t0 = std::clock();
  for (int i = 0; i < n; ++i)
    if (st.do_step(z, h * i, h).status != tfem::newton_status::converged) return -1.0;
  return double(std::clock() - t0) / CLOCKS_PER_SEC / n;
}

// The energy bound of the conservation tests: |H_n - H_0| <= 1e-13 max(1, |H_0|).
inline double energy_bound(const energy_run& r) { return 1e-13 * std::fmax(1.0, std::fabs(r.H0)); }

}  // namespace tfem_test
