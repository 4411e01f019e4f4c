#include "report.hpp"

#include "slopes.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tfem_study {

namespace {

// What the paper reports for one curve: a slope, or that the curve sits at the round-off
// floor / cannot be told from exact quadrature; `why` explains a disagreement we expect.
struct paper_claim {
  const char* fig;
  const char* curve;
  const char* text;               // as the paper says it
  std::optional<double> slope;    // the paper's slope, if it gives one
  bool floor = false;             // the paper puts it at (or indistinguishable from) the floor
  const char* why = "";           // when ours differs, the reason
};

// Sections 4.1.2, 4.1.3, 4.2.2, 4.2.3, 4.3.2, 4.3.3, 5.2.
const paper_claim claims[] = {
    {"fig3", "exact", "2", 2.0},
    {"fig3", "midpoint", "2", 2.0},
    {"fig3", "trapezoidal", "2", 2.0},
    {"fig3", "gauss:2", "2", 2.0},
    {"fig4", "exact", "2", 2.0},
    {"fig4", "midpoint", "2", 2.0},
    {"fig4", "trapezoidal", "2", 2.0},
    {"fig4", "gauss:2", "2", 2.0},
    {"fig5", "midpoint", "2", 2.0},
    {"fig5", "trapezoidal", "2", 2.0},
    {"fig5", "gauss:2", "4", 4.0},
    {"fig5", "gauss:3", "floor (indistinguishable from exact)", std::nullopt, true,
     "the energy error of N-point Gauss is O(h^{2N}), h^6 here, so at the larger steps it is still "
     "above round-off; the paper's floor log e_H ~ -24 (natural log: e_H ~ 4e-11) hid most of it"},
    {"fig5", "exact", "floor", std::nullopt, true},
    {"fig6", "gauss:1", "2", 2.0},
    {"fig6", "gauss:2", "3", 3.0},
    {"fig6", "gauss:3", "no better than gauss:2 (3)", 3.0},
    {"fig7", "gauss:1", "(no number)", std::nullopt},
    {"fig7", "gauss:2", "(no number)", std::nullopt},
    {"fig7", "gauss:3", "(no number)", std::nullopt},
    {"fig7", "gauss:4", "almost indistinguishable from exact", std::nullopt, true,
     "O(h^8) energy error: above the floor at the largest steps only"},
    {"fig7", "gauss:8", "exact (stand-in: gauss:8)", std::nullopt, true},
    {"fig8", "gauss:1", "2", 2.0, false,
     "(36) integrates the cubic between the nodes, and one force sample drives it: z' = h f(z(1/2)) K(alpha, 1/2), "
     "K the reproducing kernel of P2, so z_h is O(h) off inside each element while its nodes are the midpoint "
     "rule's (nodal slope 2, the paper's value)"},
    {"fig8", "gauss:2", "4", 4.0, false,
     "two force samples fix the cubic only up to O(h^3) between the nodes; the nodes are O(h^4) (nodal slope "
     "4, the paper's value), so the paper's 4 is the nodal rate"},
    {"fig8", "gauss:3", "4", 4.0},
    {"fig9", "gauss:1", "(no number)", std::nullopt},
    {"fig9", "gauss:2", "(no number)", std::nullopt},
    {"fig9", "gauss:3", "(no number)", std::nullopt},
    {"fig9", "gauss:4", "(no number)", std::nullopt},
    {"fig9", "gauss:5", "almost indistinguishable from exact", std::nullopt, true,
     "O(h^10) energy error: above the floor at the largest steps only"},
    {"fig9", "gauss:8", "exact (stand-in: gauss:8)", std::nullopt, true},
    {"fig13", "midpoint", "2 (the midpoint's order)", 2.0},
    {"fig13", "discrete-gradient", "same order as the midpoint rule (2)", 2.0},
    {"fig13", "gauss:2", "essentially the same as the midpoint rule (2)", 2.0},
    {"fig13", "gauss:3", "essentially the same as the midpoint rule (2)", 2.0},
};

constexpr double slope_tolerance = 0.25;  // |measured - paper| within this: agrees

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

const curve* find_curve(const std::vector<figure>& figures, const std::string& fig, const std::string& name,
                        const figure** owner = nullptr) {
  for (const figure& f : figures)
    if (f.id == fig)
      for (const curve& c : f.curves)
        if (c.name == name) {
          if (owner) *owner = &f;
          return &c;
        }
  return nullptr;
}

std::string measured_text(const curve& c) {
  if (!c.slope) return "floor";
  return fmt("%.2f", *c.slope) + " (" + std::to_string(c.points_fitted) + " pts)";
}

// The largest h at which the curve is still above the floor, if any.
std::string above_floor_range(const figure& f, const curve& c) {
  double h_max = 0, h_min = INFINITY;
  for (std::size_t i = 0; i < f.x.size(); ++i)
    if (std::isfinite(c.y[i]) && c.y[i] > f.floor) {
      h_max = std::fmax(h_max, f.x[i]);
      h_min = std::fmin(h_min, f.x[i]);
    }
  if (h_max == 0) return "";
  return "above the floor for " + fmt("%.3g", h_min) + " <= h <= " + fmt("%.3g", h_max);
}

std::string verdict(const paper_claim& p, const figure& f, const curve& c) {
  if (p.floor) {
    if (!c.slope) return "agrees";
    std::string s = "differs: " + above_floor_range(f, c);
    if (*p.why) s += std::string("; ") + p.why;
    return s;
  }
  if (!p.slope) return "-";
  if (!c.slope) return "differs: at the floor";
  if (std::fabs(*c.slope - *p.slope) <= slope_tolerance) return "agrees";
  std::string s = "differs by " + fmt("%+.2f", *c.slope - *p.slope);
  if (*p.why) s += std::string(": ") + p.why;
  return s;
}

void write_json(const std::string& dir, const std::vector<figure>& figures, const double_pendulum_results& dp) {
  nlohmann::ordered_json j;
  for (const figure& f : figures)
    for (const curve& c : f.curves) {
      if (!c.fitted) continue;
      if (c.slope) j[f.id][c.name] = std::round(*c.slope * 1000) / 1000;
      else j[f.id][c.name] = "floor";
    }
  for (const figure& f : figures)  // the nodal-sample norms, for comparison (not (36))
    for (const curve& c : f.curves) {
      if (!c.fitted || c.y_nodal.empty()) continue;
      if (c.slope_nodal) j[f.id + "_nodal"][c.name] = std::round(*c.slope_nodal * 1000) / 1000;
      else j[f.id + "_nodal"][c.name] = "floor";
    }
  for (const blowup& b : dp.fig14) {
    auto& e = j["fig14"][b.scheme];
    e["max_abs_dH"] = b.max_abs_dH;
    e["t_exceeds_1"] = b.t_exceeds < 0 ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(b.t_exceeds);
    e["t_end"] = b.t_end;
    e["status"] = b.status;
  }
  std::ofstream out(dir + "/slopes.json");
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error(dir + "/slopes.json: cannot write");
}

void write_markdown(const std::string& dir, const settings& s, const std::vector<figure>& figures,
                    const double_pendulum_results& dp) {
  std::ostringstream md;
  md << "# Fitted slopes of the study (tfem study" << (s.quick ? " --quick" : "") << ")\n\n"
     << "Least-squares slopes on log-log axes over the points above the round-off floor (" << floor_relative
     << " times the size of the measured quantity: ||q_*||, ||p_*||, ||z_*|| in L2(0,T), or m g l T for "
     << "(37)); \"floor\": fewer than " << min_points_for_slope << " points above it. Norms (36), (53) integrate over the "
     << "element polynomials, so they see z_h between the nodes (ERRATA.md). Pendulum: T = 8, "
     << s.pendulum_h.size() << " step sizes " << fmt("%.3g", s.pendulum_h.front()) << " ... "
     << fmt("%.3g", s.pendulum_h.back()) << ", exact Jacobi-elliptic reference. Double pendulum: T = 1.5, "
     << s.double_pendulum_h.size() << " step sizes " << fmt("%.3g", s.double_pendulum_h.front()) << " ... "
     << fmt("%.3g", s.double_pendulum_h.back()) << ", cG(6) gauss:6 reference (reference.md).\n\n"
     << "\"nodal\": the slope of the same norm from the nodal values only, (sum_n h e(t_n)^2)^{1/2}, "
     << "for comparison (it is not (36)).\n\n"
     << "| figure | scheme | measured slope | nodal | paper | agreement |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const paper_claim& p : claims) {
    const figure* f = nullptr;
    const curve* c = find_curve(figures, p.fig, p.curve, &f);
    if (!c) continue;
    const std::string nodal = c->y_nodal.empty() ? "" : c->slope_nodal ? fmt("%.2f", *c->slope_nodal) : "floor";
    md << "| " << p.fig << " | " << p.curve << " | " << measured_text(*c) << " | " << nodal << " | " << p.text << " | "
       << verdict(p, *f, *c) << " |\n";
  }
  for (const blowup& b : dp.fig14) {
    const bool blew = b.t_exceeds >= 0 || b.status != "ok";
    std::string paper = b.scheme == "midpoint"  ? "blows up before t = 15"
                        : b.scheme == "gauss:3" ? "no blow-up up to t = 15"
                        : b.scheme == "discrete-gradient" ? "(not in Fig. 14; (47) conserves H exactly)"
                                                          : "(no statement)";
    std::string measured = "max abs(H - H0) = " + fmt("%.3g", b.max_abs_dH) +
                           (b.t_exceeds >= 0 ? ", exceeds 1 at t = " + fmt("%.2f", b.t_exceeds) : ", never exceeds 1") +
                           (b.status != "ok" ? "; stopped: " + b.status : "");
    std::string agree = "-";
    if (b.scheme == "midpoint") agree = blew ? "agrees" : "differs: no blow-up";
    if (b.scheme == "gauss:3") agree = blew ? "differs: blows up" : "agrees";
    md << "| fig14 (h = 0.05) | " << b.scheme << " | " << measured << " | | " << paper << " | " << agree << " |\n";
  }
  std::ofstream out(dir + "/slopes.md");
  out << md.str();
  if (!out) throw std::runtime_error(dir + "/slopes.md: cannot write");
}

void write_reference(const std::string& dir, const double_pendulum_results& dp) {
  std::ofstream md(dir + "/reference.md");
  md << "# Reference solutions of the study\n\n"
     << "## Pendulum (section 4, Figs. 3-9)\n\n"
     << "The exact solution of q'' + (g/l) sin q = 0 released at rest from q0 = pi/2: sin(q/2) = k sn(K(k) - "
        "omega t, k), p = -2 m l^2 omega k cn(K(k) - omega t, k), k = sin(q0/2), omega = sqrt(g/l) "
        "(tests/numerics/pendulum_exact.hpp, Boost.Math Jacobi elliptic functions, accurate to a few ulp). "
        "The paper used cG(1) with exact quadrature and h = 1e-4 instead, a second-order reference whose own "
        "error (about 1e-8) capped what Figs. 6 and 8 could resolve (ERRATA.md).\n\n"
     << "## Double pendulum (section 5.2, Figs. 13-15)\n\n"
     << "No closed form. The reference is cG(6) with 6-point Gauss quadrature (the 6-stage Gauss "
        "Runge-Kutta method, nodal order 12) with h = "
     << fmt("%.4g", dp.reference_h)
     << " over [0, 15]; between the nodes z_*(t) is its element polynomial (43) of degree 6, so the "
        "norm (53) compares polynomials with polynomials, not samples. The paper used cG(1) with h = 1e-4.\n\n"
     << "Its error, measured as the difference to the same reference run with h/2 (the error of the h run "
        "dominates, so this is its error to leading order):\n\n"
     << "| measure | value |\n| --- | --- |\n"
     << "| (53) over [0, 1.5], h vs h/2 | " << fmt("%.3g", dp.reference_self_error_53) << " |\n"
     << "| smallest error plotted in Fig. 13 | " << fmt("%.3g", dp.smallest_plotted_error) << " |\n"
     << "| ratio | " << fmt("%.2g", dp.reference_self_error_53 / dp.smallest_plotted_error) << " |\n"
     << "| max over [0, 15] of abs(y1(h) - y1(h/2)), every 1e-4 | " << fmt("%.3g", dp.reference_self_error_y1)
     << " |\n"
     << "| max over [0, 15] of abs(H - H0) of the reference, every 1e-4 | " << fmt("%.3g", dp.reference_energy_drift)
     << " |\n";
  if (!md) throw std::runtime_error(dir + "/reference.md: cannot write");
}

}  // namespace

void write_reports(const settings& s, const std::vector<figure>& figures, const double_pendulum_results& dp) {
  write_json(s.out, figures, dp);
  write_markdown(s.out, s, figures, dp);
  write_reference(s.out, dp);
}

}  // namespace tfem_study
