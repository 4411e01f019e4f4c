// summary.md: for each problem, the CPU time the best tfem scheme and the best peer need
// for final errors 1e-7, 1e-10, 1e-12. On each method's curve (points ordered by CPU
// time) the first segment whose error falls through the target is interpolated linearly
// in (log time, log error); a curve that never gets there does not count.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>

#include "output.hpp"

namespace bench {
namespace {

std::optional<double> time_to_reach(std::vector<const record*> curve, double target) {
  std::sort(curve.begin(), curve.end(), [](auto a, auto b) { return a->cpu_seconds < b->cpu_seconds; });
  for (std::size_t i = 0; i < curve.size(); ++i) {
    const record& b = *curve[i];
    if (!(b.error <= target)) continue;
    if (i == 0) return b.cpu_seconds;  // already the cheapest run is good enough
    const record& a = *curve[i - 1];
    if (!(a.error > target)) return b.cpu_seconds;
    const double s = (std::log(target) - std::log(a.error)) / (std::log(b.error) - std::log(a.error));
    return std::exp(std::log(a.cpu_seconds) + s * (std::log(b.cpu_seconds) - std::log(a.cpu_seconds)));
  }
  return std::nullopt;
}

struct best {
  std::string method;
  double seconds = INFINITY;
};

std::string seconds_text(double s) {
  char t[32];
  if (!std::isfinite(s)) return "not reached";
  std::snprintf(t, sizeof t, "%.3g s", s);
  return t;
}

// For each target error, the fastest tfem method and the fastest peer.
void write_target_table(std::ofstream& md, const std::map<std::string, std::vector<const record*>>& curves,
                        const std::map<std::string, bool>& is_tfem) {
  const double targets[] = {1e-7, 1e-10, 1e-12};
  md << "| target error | best tfem | time | best peer | time | tfem / peer |\n"
     << "| --- | --- | --- | --- | --- | --- |\n";
  for (const double target : targets) {
    best t, p;
    for (const auto& [method, curve] : curves) {
      const auto s = time_to_reach(curve, target);
      if (!s) continue;
      best& b = is_tfem.at(method) ? t : p;
      if (*s < b.seconds) b = {method, *s};
    }
    char row[512];
    const double ratio = t.seconds / p.seconds;
    std::string verdict = "-";
    if (std::isfinite(t.seconds) && std::isfinite(p.seconds)) {
      char v[64];
      std::snprintf(v, sizeof v, "%.2f (%s)", ratio, ratio < 1 ? "tfem wins" : "tfem loses");
      verdict = v;
    } else if (std::isfinite(t.seconds)) {
      verdict = "only tfem reaches it";
    } else if (std::isfinite(p.seconds)) {
      verdict = "only peers reach it";
    }
    std::snprintf(row, sizeof row, "| %.0e | %s | %s | %s | %s | %s |\n", target,
                  t.method.empty() ? "-" : t.method.c_str(), seconds_text(t.seconds).c_str(),
                  p.method.empty() ? "-" : p.method.c_str(), seconds_text(p.seconds).c_str(), verdict.c_str());
    md << row;
  }
}

}  // namespace

void write_summary(const std::vector<record>& records, const std::vector<reference_note>& refs,
                   const std::vector<handwritten_row>& hand, const std::string& path) {
  std::ofstream md(path);
  md << "# tfem work-precision summary\n\n"
     << "Final-state error (max norm against a quad-precision reference) against CPU time per run\n"
     << "(best of several repetitions, each >= 0.2 s). CPU times to reach a target error are\n"
     << "interpolated log-log on each method's curve; \"best\" is the fastest method of its group.\n"
     << "Raw data: work_precision.csv; figures: <problem>.png.\n\n";
  for (const auto& note : refs) {
    const std::string& problem = note.problem;
    std::map<std::string, std::vector<const record*>> curves;
    std::map<std::string, bool> is_tfem;
    for (const auto& r : records)
      if (r.problem == problem) curves[r.method].push_back(&r), is_tfem[r.method] = r.is_tfem;

    char ref_line[256];
    std::snprintf(ref_line, sizeof ref_line,
                  "Reference: rkf78 in cpp_bin_float_quad, tol %.0e, %ld steps; refinement gap (tol x 1000) %.1e.\n\n",
                  note.ref.tolerance, note.ref.steps, note.ref.refinement_gap);
    md << "## " << problem << "\n\n" << ref_line;
    write_target_table(md, curves, is_tfem);
    // Energy: the smallest max |H_n - H_0| each group achieves at a run whose final error
    // is at most 1e-7, i.e. what conservation costs at a useful accuracy.
    md << "\nEnergy error max |H_n - H_0| of the cheapest run with final error <= 1e-7, per method:\n\n"
       << "| method | cpu | final error | energy error |\n| --- | --- | --- | --- |\n";
    for (const auto& [method, curve] : curves) {
      const record* cheapest = nullptr;
      for (const record* r : curve)
        if (r->error <= 1e-7 && (!cheapest || r->cpu_seconds < cheapest->cpu_seconds)) cheapest = r;
      if (!cheapest) continue;
      char row[256];
      std::snprintf(row, sizeof row, "| %s | %.3g s | %.1e | %.1e |\n", method.c_str(), cheapest->cpu_seconds,
                    cheapest->error, cheapest->energy_error);
      md << row;
    }
    md << "\n";
  }
  if (!hand.empty()) {
    md << "## Generated vs hand-written (double pendulum)\n\n"
       << "| scheme | h | steps | generated ns/step | hand-written ns/step | ratio | Newton/step gen, hand |\n"
       << "| --- | --- | --- | --- | --- | --- | --- |\n";
    for (const auto& r : hand) {
      char row[256];
      std::snprintf(row, sizeof row, "| %s | %g | %ld | %.0f | %.0f | %.2f | %.2f, %.2f |\n", r.scheme.c_str(), r.h,
                    r.steps, r.generated_ns_per_step, r.hand_ns_per_step,
                    r.generated_ns_per_step / r.hand_ns_per_step, r.generated_newton_per_step, r.hand_newton_per_step);
      md << row;
    }
    md << "\n(handwritten.csv)\n";
  }
}

}  // namespace bench

namespace bench {

void write_adaptive_summary(const std::vector<record>& records, const std::vector<reference_note>& refs,
                            const std::string& path) {
  std::ofstream md(path);
  md << "# tfem adaptive work-precision summary\n\n"
     << "Written by `tfem bench --only adaptive --out DIR` (bench/main.cpp, bench/tfem_adaptive.cpp,\n"
     << "bench/peers_odeint.cpp). Extreme cases for step size control: tfem's cG(k) with\n"
     << "`tfem::integrate_adaptive` (rtol = atol = tol) against Boost.Odeint's controlled dopri5 and\n"
     << "rkf78 (`make_controlled(tol, tol)`, `integrate_adaptive`), all from the same double initial\n"
     << "state, first step 1e-3. Final-state error: max norm over (q, p) against the reference (Pleiades:\n"
     << "over positions and velocities, the Test Set's variables);\n"
     << "energy error: max |H_n - H_0| over the accepted steps. CPU time per run: best of several\n"
     << "repetitions, each >= 0.2 s; times to reach a target error interpolated log-log on each\n"
     << "method's curve. Raw data: adaptive_work_precision.csv; figures: <problem>.png.\n\n";
  for (const auto& note : refs) {
    const std::string& problem = note.problem;
    std::map<std::string, std::vector<const record*>> curves;
    std::map<std::string, bool> is_tfem;
    for (const auto& r : records)
      if (r.problem == problem) curves[r.method].push_back(&r), is_tfem[r.method] = r.is_tfem;
    char line[512];
    if (note.ref.method.empty())
      std::snprintf(line, sizeof line,
                    "Reference: rkf78 in cpp_bin_float_quad, tol %.0e, %ld steps; refinement gap (tol x 1000) %.1e.",
                    note.ref.tolerance, note.ref.steps, note.ref.refinement_gap);
    else
      std::snprintf(line, sizeof line, "Reference: %s; residual of the equation %.1e.", note.ref.method.c_str(),
                    note.ref.refinement_gap);
    md << "## " << problem << "\n\n" << line << (note.comment.empty() ? "" : " " + note.comment) << "\n\n";
    write_target_table(md, curves, is_tfem);
    // Per method: the cheapest run with final error <= 1e-8 (the accuracy the energy-exact
    // scheme is asked to reach on Pleiades), else its most accurate run.
    md << "\nPer method, the cheapest run with final error <= 1e-8 (else, marked *, the most accurate run):\n\n"
       << "| method | setting | steps | rejected | h min .. max | final error | max \\|H_n - H_0\\| | cpu |\n"
       << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (const auto& [method, curve] : curves) {
      const record* pick = nullptr;
      for (const record* r : curve)
        if (r->error <= 1e-8 && (!pick || r->cpu_seconds < pick->cpu_seconds)) pick = r;
      const bool reached = pick != nullptr;
      if (!pick)
        for (const record* r : curve)
          if (!pick || r->error < pick->error) pick = r;
      if (!pick) continue;
      const std::string h = std::isnan(pick->h_min) ? std::string("-") : [&] {
        char t[64];
        std::snprintf(t, sizeof t, "%.1e .. %.1e", pick->h_min, pick->h_max);
        return std::string(t);
      }();
      const std::string rejected = is_tfem[method] ? std::to_string(pick->rejected) : std::string("-");
      std::snprintf(line, sizeof line, "| %s | %s%s | %ld | %s | %s | %.1e | %.1e | %.3g s |\n", method.c_str(),
                    pick->setting.c_str(), reached ? "" : " *", pick->steps, rejected.c_str(), h.c_str(), pick->error,
                    pick->energy_error, pick->cpu_seconds);
      md << line;
    }
    md << "\n";
  }
}

}  // namespace bench

namespace bench {

void write_energy_exact_summary(const std::vector<record>& records, const std::vector<reference_note>& refs,
                                const std::string& path) {
  std::ofstream md(path);
  md << "# tfem energy-exact work-precision summary\n\n"
     << "Written by `tfem bench --only energy-exact --out DIR` (bench/main.cpp, bench/tfem_energy_exact.cpp,\n"
     << "bench/peers_odeint.cpp, bench/peers_cvode.cpp). tfem's energy-exact schemes only: cG(1)\n"
     << "`discrete-gradient` (the rule (47)) and, on the pendulum, cG(1) `exact` (the divided differences\n"
     << "(26)); cG(k) `discrete-gradient` for\n"
     << "k = 2..6 (k-point Gauss with the scalar energy correction, fixed-point iteration;\n"
     << "docs/energy-exact.md), on the double pendulum k = 4..6 also with SIMD stages\n"
     << "(docs/iterations.md). The peers, which do not conserve H, are those of the work-precision group:\n"
     << "Boost.Odeint (rk4, dopri5, rkf78; symplectic sb3a on the pendulum) and CVODE (Adams, BDF).\n"
     << "Fixed steps h = T / n for tfem, as in the work-precision group; final-state error:\n"
     << "max norm over (q, p) against the quad-precision reference; CPU time per run: best of several\n"
     << "repetitions, each >= 0.2 s; times to reach a target error interpolated log-log on each method's\n"
     << "curve. A tfem run is on its curve only if its max |H_n - H_0| <= 1e-13 max(1, |H_0|); the\n"
     << "others (the largest steps, where the fixed point stalls above round-off) are listed. Raw data:\n"
     << "energy_exact_work_precision.csv (every run); figures: <problem>.png (every run).\n\n";
  for (const auto& note : refs) {
    const std::string& problem = note.problem;
    // A tfem run counts as energy-exact if its max |H_n - H_0| <= 1e-13 max(1, |H_0|); |H_0| < 1 on
    // both problems (pendulum -6.0e-16, double pendulum -1.8e-15), so the bound is 1e-13. Runs above
    // it (the largest steps, where the sweeps stall above round-off) are left off the curves.
    constexpr double energy_bound = 1e-13;
    std::map<std::string, std::vector<const record*>> curves;
    std::map<std::string, bool> is_tfem;
    std::vector<const record*> left_out;
    for (const auto& r : records) {
      if (r.problem != problem) continue;
      if (r.is_tfem && !(r.energy_error <= energy_bound)) {
        left_out.push_back(&r);
        continue;
      }
      curves[r.method].push_back(&r), is_tfem[r.method] = r.is_tfem;
    }
    char line[512];
    std::snprintf(line, sizeof line,
                  "Reference: rkf78 in cpp_bin_float_quad, tol %.0e, %ld steps; refinement gap (tol x 1000) %.1e.",
                  note.ref.tolerance, note.ref.steps, note.ref.refinement_gap);
    md << "## " << problem << "\n\n" << line << "\n\n";
    if (!left_out.empty()) {
      md << "tfem runs left out, max |H_n - H_0| above 1e-13:";
      for (const record* r : left_out) {
        std::snprintf(line, sizeof line, " %s %s (%.1e, final error %.1e);", r->method.c_str(), r->setting.c_str(),
                      r->energy_error, r->error);
        md << line;
      }
      md << "\n\n";
    }
    write_target_table(md, curves, is_tfem);
    // Per method: the cheapest run at final error <= 1e-10 (the target's accuracy), and the
    // largest energy error over all its runs (for tfem: whether it is energy-exact at every h).
    md << "\nPer method, the cheapest run with final error <= 1e-10 (else, marked *, the most accurate run), and\n"
       << "the largest max |H_n - H_0| over all of the method's runs on the curve:\n\n"
       << "| method | setting | steps | final error | max \\|H_n - H_0\\| | cpu | max \\|H_n - H_0\\|, all runs |\n"
       << "| --- | --- | --- | --- | --- | --- | --- |\n";
    for (const auto& [method, curve] : curves) {
      const record* pick = nullptr;
      double worst_energy = 0.0;
      for (const record* r : curve) {
        worst_energy = std::fmax(worst_energy, r->energy_error);
        if (r->error <= 1e-10 && (!pick || r->cpu_seconds < pick->cpu_seconds)) pick = r;
      }
      const bool reached = pick != nullptr;
      if (!pick)
        for (const record* r : curve)
          if (!pick || r->error < pick->error) pick = r;
      if (!pick) continue;
      std::snprintf(line, sizeof line, "| %s | %s%s | %ld | %.1e | %.1e | %.3g s | %.1e |\n", method.c_str(),
                    pick->setting.c_str(), reached ? "" : " *", pick->steps, pick->error, pick->energy_error,
                    pick->cpu_seconds, worst_energy);
      md << line;
    }
    md << "\n";
  }
}

}  // namespace bench
