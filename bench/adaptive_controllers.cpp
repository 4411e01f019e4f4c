// Step size controllers of integrate_adaptive compared on the Pleiades problem to t = 3 by
// what they cost: accepted and rejected steps, fixed-point sweeps per attempt and gradient
// evaluations (k per sweep), and the final error against the Test Set's reference. The
// counts are deterministic (no timing), so the table reproduces exactly; CPU time follows
// the evaluations (docs/adaptive.md, "The controller"). Run: build/bench/bench_adaptive_controllers
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate_adaptive.hpp>

#include "problems.hpp"
#include "wp_pleiades_k4_gauss_4.hpp"
#include "wp_pleiades_k6_gauss_6.hpp"
#include "wp_pleiades_k6_gauss_6_full.hpp"

namespace {

struct controller {
  const char* name;
  tfem::step_size_control control;
};

struct point {
  double error, evaluations;
};

template <class Scheme>
point run(const controller& c, double tol, bool print) {
  const bench::pleiades problem;
  tfem::cg_stepper<Scheme> stepper;
  typename tfem::cg_stepper<Scheme>::state_type z;
  const auto z0 = problem.initial_state();
  for (int i = 0; i < bench::pleiades::n_state; ++i) z[i] = z0[i];
  // A run that creeps towards h_min (H211b at tight tolerances in the eliminated form) is
  // stopped after 2e5 steps and counted as not reaching anything.
  std::size_t nodes = 0;
  const auto r = tfem::integrate_adaptive(
      stepper, z, 0.0, 3.0, 1e-3, {tol, tol}, [&](const auto&, double) { return ++nodes <= 200000; }, c.control);
  double error = 0.0;
  for (int i = 0; i < bench::pleiades::n_state; ++i)
    error = std::fmax(error, std::fabs(bench::pleiades::test_set_component(z.data(), i) - bench::pleiades::test_set_t3[i]));
  const double attempts = double(r.steps + r.rejected);
  const double evaluations = double(r.fixed_point_sweeps) * Scheme::k;
  if (print)
    std::printf("| cG(%d) %s | %s | %.0e | %zu | %zu (%.0f%%) | %.2f | %.0f | %.1e |\n", Scheme::k,
                Scheme::form, c.name, tol, r.steps, r.rejected, 100.0 * double(r.rejected) / attempts,
                double(r.fixed_point_sweeps) / attempts, evaluations, r.ok() && !r.stopped ? error : NAN);
  return {r.ok() && !r.stopped ? error : NAN, evaluations};
}

// Evaluations to reach `target`, log-log between consecutive tolerances whose errors bracket
// it (the cheapest such crossing), as bench/adaptive_targets.py does for CPU time.
double evaluations_at(const std::vector<point>& curve, double target) {
  double best = NAN;
  for (std::size_t i = 0; i + 1 < curve.size(); ++i) {
    point a = curve[i], b = curve[i + 1];
    if (!(a.error > 0.0 && b.error > 0.0)) continue;
    if (a.error > b.error) std::swap(a, b);
    if (!(a.error <= target && target <= b.error)) continue;
    const double w = a.error == b.error ? 0.0 : std::log(target / a.error) / std::log(b.error / a.error);
    const double e = std::exp((1.0 - w) * std::log(a.evaluations) + w * std::log(b.evaluations));
    if (!(e >= best)) best = e;
  }
  return best;
}

template <class Scheme>
void compare(const std::vector<controller>& controllers, const std::vector<double>& tols,
             std::vector<std::string>& summary) {
  for (const auto& c : controllers) {
    std::vector<point> curve;
    for (const double tol : tols) curve.push_back(run<Scheme>(c, tol, true));
    std::string line = "| cG(" + std::to_string(Scheme::k) + ") " + Scheme::form + " | " + c.name + " |";
    for (const double target : {1e-7, 1e-10, 1e-12}) {
      const double e = evaluations_at(curve, target);
      line += std::isnan(e) ? std::string(" - |") : " " + std::to_string(long(std::lround(e))) + " |";
    }
    summary.push_back(line);
  }
}

}  // namespace

int main() {
  std::vector<controller> controllers;
  auto add = [&](const char* name, double b1, double b2, double a2, double safety) {
    tfem::step_size_control c;
    c.b1 = b1, c.b2 = b2, c.a2 = a2, c.safety = safety;
    controllers.push_back({name, c});
  };
  add("elementary (b1 = 1)", 1.0, 0.0, 0.0, 0.9);
  add("PI 0.7, -0.4 (default)", 0.7, -0.4, 0.0, 0.9);
  add("PI 0.7, -0.4, safety 0.8", 0.7, -0.4, 0.0, 0.8);
  add("H211b (1/4, 1/4, 1/4)", 0.25, 0.25, 0.25, 0.9);
  const std::vector<double> tols = {3e-1, 1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8};
  std::vector<std::string> summary;
  std::printf("| scheme | controller | tol | steps | rejected | sweeps / attempt | evaluations | final error |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
  compare<tfem_generated::pleiades_k4_gauss_4::scheme>(controllers, tols, summary);
  compare<tfem_generated::pleiades_k6_gauss_6::scheme>(controllers, tols, summary);
  compare<tfem_generated::pleiades_k6_gauss_6_full::scheme>(controllers, tols, summary);
  std::printf("\nGradient evaluations to reach a final error (log-log interpolation; - not reached):\n\n");
  std::printf("| scheme | controller | 1e-7 | 1e-10 | 1e-12 |\n| --- | --- | --- | --- | --- |\n");
  for (const auto& line : summary) std::printf("%s\n", line.c_str());
}
