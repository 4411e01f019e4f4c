// Section 5.2: the planar double pendulum, linear elements.
//  - Fig. 13: error (53) in z over [0, 1.5] against a dense reference, for the midpoint
//    rule, the modified quadrature (47) (discrete gradient) and 2 and 3 Gauss points;
//  - Fig. 14: H(t_n) at h = 0.05 up to t = 15 for 1 (= midpoint), 2 and 3 Gauss points,
//    and (47), which conserves H exactly;
//  - Fig. 15: y1 = -l cos q1 over time.
// The reference is cG(6) gauss:6 (12th order at the nodes, 7th between them) instead of
// the paper's cG(1) with h = 1e-4; its own error is measured against a run at half its
// step (reference.md).
#include <cmath>
#include <cstdio>

#include "error_norms.hpp"
#include "reference.hpp"
#include "study.hpp"
#include "study_double_pendulum_k1_discrete_gradient.hpp"
#include "study_double_pendulum_k1_gauss_2.hpp"
#include "study_double_pendulum_k1_gauss_3.hpp"
#include "study_double_pendulum_k1_midpoint.hpp"
#include "study_double_pendulum_k6_gauss_6.hpp"

namespace tfem_study {

namespace {

namespace g = tfem_generated;
using reference_scheme = g::double_pendulum_k6_gauss_6::scheme;
using reference_solution = dense_solution<reference_scheme>;

constexpr double fig13_T = 1.5;   // paper, after (53)
constexpr double long_T = 15.0;   // Figs. 14, 15
constexpr double fig14_h = 0.05;

// Fig. 13 for one scheme: (53) for every step size.
template <class Scheme>
curve error_curve(const std::string& name, const std::string& label, const settings& s,
                  const reference_solution& ref) {
  curve c;
  c.name = name;
  c.label = label;
  c.fitted = true;
  for (double h : s.double_pendulum_h) {
    const run_errors r = measure_run<Scheme>(fig13_T, h, ref, s.rule);
    if (!r.ok) {
      std::fprintf(stderr, "tfem study: double pendulum %s, h = %g: %s\n", name.c_str(), h, r.message.c_str());
      c.note = "h = " + std::to_string(h) + ": " + r.message;
    }
    c.y.push_back(r.l2_z);
    c.y_nodal.push_back(r.l2_z_nodes);
  }
  return c;
}

struct series {
  std::vector<double> H, y1;  // at t_n = n h; NaN after a failed step
  blowup info;
};

// Figs. 14, 15 for one scheme: H and y1 at the nodes of a run with h = 0.05 up to t = 15.
template <class Scheme>
series time_series(const std::string& name, std::size_t steps) {
  const typename Scheme::parameters P;
  tfem::cg_stepper<Scheme> stepper(P);
  typename tfem::cg_stepper<Scheme>::state_type z;
  Scheme::initial_state(P, z.data());
  series out;
  out.info.scheme = name;
  const double H0 = Scheme::hamiltonian(P, z.data());
  const auto r = tfem::integrate_n_steps(stepper, z, 0.0, fig14_h, steps, [&](const auto& zn, double t) {
    const double H = Scheme::hamiltonian(P, zn.data());
    out.H.push_back(H);
    out.y1.push_back(-P.l * std::cos(zn[0]));
    const double dH = std::fabs(H - H0);
    out.info.max_abs_dH = std::fmax(out.info.max_abs_dH, dH);
    if (dH > blowup_threshold && out.info.t_exceeds < 0) out.info.t_exceeds = t;
    out.info.t_end = t;
  });
  out.info.status = r.message();
  out.H.resize(steps + 1, NAN);
  out.y1.resize(steps + 1, NAN);
  return out;
}

curve time_curve(const std::string& name, const std::string& label, const std::vector<double>& y) {
  curve c;
  c.name = name;
  c.label = label;
  c.y = y;
  return c;
}

// Half the reference step: how far the reference itself is from the truth.
void measure_reference(const settings& s, const reference_solution& ref, double_pendulum_results& res) {
  const reference_solution half(long_T, ref.h() / 2);
  if (!half.ok()) throw std::runtime_error("reference at h/2: " + half.message());
  res.reference_self_error_53 = measure_run<reference_scheme>(fig13_T, ref.h(), half, s.rule).l2_z;
  const reference_scheme::parameters P;
  double z0[reference_scheme::n_state], za[reference_scheme::n_state], zb[reference_scheme::n_state];
  reference_scheme::initial_state(P, z0);
  const double H0 = reference_scheme::hamiltonian(P, z0);
  const int samples = 150000;  // every 1e-4 over [0, 15]: between the nodes as well
  for (int i = 0; i <= samples; ++i) {
    const double t = long_T * i / samples;
    ref(t, za);
    half(t, zb);
    res.reference_self_error_y1 =
        std::fmax(res.reference_self_error_y1, P.l * std::fabs(std::cos(za[0]) - std::cos(zb[0])));
    res.reference_energy_drift = std::fmax(res.reference_energy_drift, std::fabs(reference_scheme::hamiltonian(P, za) - H0));
  }
}

}  // namespace

double_pendulum_results double_pendulum(const settings& s) {
  double_pendulum_results res;
  const reference_solution ref(long_T, s.reference_h);
  if (!ref.ok()) throw std::runtime_error("double pendulum reference: " + ref.message());
  res.reference_h = ref.h();
  measure_reference(s, ref, res);

  // Floor of Fig. 13: relative to ||z_*||_{L2(0, 1.5)}.
  double norm2 = 0;
  for (int n = 0; n < 1500; ++n)
    for (std::size_t q = 0; q < s.rule.nodes.size(); ++q) {
      double z[reference_scheme::n_state];
      ref((n + s.rule.nodes[q]) * 1e-3, z);
      for (double zi : z) norm2 += s.rule.weights[q] * 1e-3 * zi * zi;
    }

  figure f13;
  f13.id = "fig13";
  f13.title = "Fig. 13: double pendulum, cG(1), error (53) in z over [0, 1.5]";
  f13.x_name = "h";
  f13.x_label = "time step h";
  f13.y_name = "||z_h - z_*||_{L2(0,1.5)}";
  f13.x = s.double_pendulum_h;
  f13.floor = floor_relative * std::sqrt(norm2);
  f13.curves.push_back(error_curve<g::double_pendulum_k1_midpoint::scheme>("midpoint", "midpoint (1 Gauss point)", s, ref));
  f13.curves.push_back(error_curve<g::double_pendulum_k1_discrete_gradient::scheme>(
      "discrete-gradient", "modified quadrature (47)", s, ref));
  f13.curves.push_back(error_curve<g::double_pendulum_k1_gauss_2::scheme>("gauss:2", "2 Gauss points", s, ref));
  f13.curves.push_back(error_curve<g::double_pendulum_k1_gauss_3::scheme>("gauss:3", "3 Gauss points", s, ref));
  res.smallest_plotted_error = INFINITY;
  for (const curve& c : f13.curves)
    for (double y : c.y)
      if (std::isfinite(y)) res.smallest_plotted_error = std::fmin(res.smallest_plotted_error, y);

  const auto steps = static_cast<std::size_t>(std::llround(long_T / fig14_h));
  const series mid = time_series<g::double_pendulum_k1_midpoint::scheme>("midpoint", steps);
  const series g2 = time_series<g::double_pendulum_k1_gauss_2::scheme>("gauss:2", steps);
  const series g3 = time_series<g::double_pendulum_k1_gauss_3::scheme>("gauss:3", steps);
  const series dg = time_series<g::double_pendulum_k1_discrete_gradient::scheme>("discrete-gradient", steps);
  res.fig14 = {mid.info, g2.info, g3.info, dg.info};

  figure f14;
  f14.id = "fig14";
  f14.title = "Fig. 14: double pendulum, cG(1), h = 0.05: total energy H(t_n)";
  f14.x_name = "t";
  f14.x_label = "time t";
  f14.y_name = "H";
  f14.log_log = false;
  for (std::size_t n = 0; n <= steps; ++n) f14.x.push_back(double(n) * fig14_h);
  f14.curves.push_back(time_curve("midpoint", "1 Gauss point (midpoint)", mid.H));
  f14.curves.push_back(time_curve("gauss:2", "2 Gauss points", g2.H));
  f14.curves.push_back(time_curve("gauss:3", "3 Gauss points", g3.H));
  f14.curves.push_back(time_curve("discrete-gradient", "modified quadrature (47)", dg.H));

  figure f15;
  f15.id = "fig15";
  f15.title = "Fig. 15: double pendulum, y_1 = -l cos q_1 (cG(1), h = 0.05, and the reference)";
  f15.x_name = "t";
  f15.x_label = "time t";
  f15.y_name = "y_1";
  f15.log_log = false;
  f15.x = f14.x;
  std::vector<double> y_ref;
  for (double t : f15.x) {
    double z[reference_scheme::n_state];
    ref(t, z);
    y_ref.push_back(-reference_scheme::parameters{}.l * std::cos(z[0]));
  }
  f15.curves.push_back(time_curve("reference", "reference cG(6) gauss:6", y_ref));
  f15.curves.push_back(time_curve("gauss:3", "3 Gauss points", g3.y1));
  f15.curves.push_back(time_curve("midpoint", "1 Gauss point (midpoint)", mid.y1));
  f15.gnuplot_extra = "set yrange [-1.1:1.1]\n";

  res.figures = {f13, f14, f15};
  return res;
}

}  // namespace tfem_study
