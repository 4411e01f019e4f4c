// One scheme on the pendulum of section 4 over a list of step sizes, against the exact
// solution: the values of Figs. 3-9 for that scheme.
#pragma once
#include <cstdio>
#include <vector>

#include "error_norms.hpp"
#include "reference.hpp"
#include "study.hpp"

namespace tfem_study {

constexpr double pendulum_T = 8.0;  // paper section 4.1.2

template <class Scheme>
std::vector<run_errors> pendulum_sweep(const settings& s) {
  const typename Scheme::parameters P;
  double z0[Scheme::n_state];
  Scheme::initial_state(P, z0);  // released at rest (p0 = 0), as pendulum_exact assumes
  const pendulum_reference<typename Scheme::parameters> reference(P, z0[0]);
  std::vector<run_errors> runs;
  for (double h : s.pendulum_h) {
    runs.push_back(measure_run<Scheme>(pendulum_T, h, reference, s.rule, P));
    if (!runs.back().ok)
      std::fprintf(stderr, "tfem study: pendulum cG(%d) %s, h = %g: %s\n", Scheme::k, Scheme::quadrature_name, h,
                   runs.back().message.c_str());
  }
  return runs;
}

// Sizes the round-off floors are relative to: ||q_*||_{L2(0,T)} or ||p_*||_{L2(0,T)}
// (component 0 or 1), and m g l T (the pendulum's energy unit times the length of the
// interval in (37)).
template <class Scheme>
double pendulum_reference_norm(const settings& s, int component) {
  const typename Scheme::parameters P;
  double z0[Scheme::n_state];
  Scheme::initial_state(P, z0);
  const pendulum_reference<typename Scheme::parameters> reference(P, z0[0]);
  const int elements = 800;
  const double h = pendulum_T / elements;
  double sum = 0;
  for (int n = 0; n < elements; ++n)
    for (std::size_t g = 0; g < s.rule.nodes.size(); ++g) {
      double z[2];
      reference((n + s.rule.nodes[g]) * h, z);
      sum += s.rule.weights[g] * h * z[component] * z[component];
    }
  return std::sqrt(sum);
}

template <class Scheme>
double pendulum_energy_scale() {
  const typename Scheme::parameters P;
  return P.m * P.g * P.l * pendulum_T;
}

// Picks one measure out of a sweep as a curve of a figure.
// With `nodal`, also the nodal-sample version of the norm (not plotted).
inline curve make_curve(const std::string& name, const std::string& label, const std::vector<run_errors>& runs,
                        double run_errors::*field, double run_errors::*nodal = nullptr) {
  curve c;
  c.name = name;
  c.label = label;
  c.fitted = true;
  for (const run_errors& r : runs) {
    c.y.push_back(r.ok ? r.*field : NAN);
    if (nodal) c.y_nodal.push_back(r.ok ? r.*nodal : NAN);
  }
  return c;
}

inline figure convergence_figure(const std::string& id, const std::string& title, const std::string& y_name,
                                 const std::vector<double>& h, double floor) {
  figure f;
  f.id = id;
  f.title = title;
  f.x_name = "h";
  f.x_label = "time step h";
  f.y_name = y_name;
  f.x = h;
  f.floor = floor;
  return f;
}

}  // namespace tfem_study
