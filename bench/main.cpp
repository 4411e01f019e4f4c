// tfem_bench: the work-precision study (`tfem bench [--quick] [--out DIR]`).
// For each test case: a quad-precision reference, then every method at every setting
// (tfem's generated schemes, Boost.Odeint, CVODE), timed and compared; then the
// hand-written baselines; then CSV, plots and summary.md in DIR.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "fixed_point_compare.hpp"
#include "handwritten_compare.hpp"
#include "output.hpp"
#include "peers.hpp"
#include "problems.hpp"
#include "reference.hpp"
#include "scaling.hpp"
#include "tfem_runs.hpp"
#include "timing.hpp"

namespace {

using namespace bench;

int usage() {
  std::fprintf(stderr,
               "usage: tfem bench [--quick] [--out DIR]\n"
               "                  [--only work-precision|adaptive|energy-exact|handwritten|fixed-point|scaling]\n"
               "                  [--form F]\n"
               "                  [--problem NAME]...\n"
               "  --quick  fewer settings and one timing repetition (a few minutes at most);\n"
               "           for scaling: the smallest sizes only (a smoke test)\n"
               "  --out    output directory (default tfem-out/bench)\n"
               "  --only   one part: work-precision, adaptive (extreme cases with step size control, tfem\n"
               "           against odeint's dopri5 and rkf78: adaptive.md, adaptive_work_precision.csv),\n"
               "           energy-exact (tfem's energy-exact schemes against the peers on the\n"
               "           pendulum and the double pendulum: energy_exact.md, energy_exact_work_precision.csv),\n"
               "           handwritten, fixed-point (generated vs hand-written\n"
               "           fixed-point Gauss), scaling (cost against system size; not part of the default run)\n"
               "  --form   scaling only: auto (default), full or eliminated, passed to tfem gen\n"
               "  --problem  work-precision or adaptive only on this test case (repeatable): pendulum_T8,\n"
               "           double_pendulum_T1.5, double_pendulum_T15, kepler_e0.6_T20pi, solar_system_T1e5;\n"
               "           adaptive: kepler_e0.99_T200pi, pleiades_T3;\n"
               "           energy-exact: energy_exact_pendulum_T8, energy_exact_double_pendulum_T1.5\n");
  return 2;
}

std::vector<task> tasks_for(const test_case& c, const sweep_options& opt) {
  std::vector<task> tasks;
  if (c.adaptive) {
    if (c.kind == problem_kind::kepler) add_tfem_adaptive_kepler_tasks(c, opt, tasks);
    if (c.kind == problem_kind::pleiades) add_tfem_adaptive_pleiades_tasks(c, opt, tasks);
    add_odeint_tasks(c, opt, tasks);
    return tasks;
  }
  if (c.energy_exact) {
    add_tfem_energy_exact_tasks(c, opt, tasks);
  } else {
    switch (c.kind) {
      case problem_kind::pendulum: add_tfem_pendulum_tasks(c, opt, tasks); break;
      case problem_kind::double_pendulum: add_tfem_double_pendulum_tasks(c, opt, tasks); break;
      case problem_kind::kepler: add_tfem_kepler_tasks(c, opt, tasks); break;
      case problem_kind::solar_system: add_tfem_solar_system_tasks(c, opt, tasks); break;
      case problem_kind::pleiades: break;  // only in the adaptive group
    }
  }
  add_odeint_tasks(c, opt, tasks);
  add_cvode_tasks(c, opt, tasks);
  return tasks;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::fmax(m, std::fabs(a[i] - b[i]));
  return std::isfinite(m) ? m : INFINITY;
}

// The final error of a run: max norm of z_end - reference over (q, p); for Pleiades over the
// Test Set's variables, positions and velocities p / m (its reference is given in them).
double final_error(const test_case& c, const std::vector<double>& z, const std::vector<double>& ref) {
  if (c.kind != problem_kind::pleiades) return max_difference(z, ref);
  double m = 0.0;
  for (int i = 0; i < pleiades::n_state; ++i)
    m = std::fmax(m, std::fabs(pleiades::test_set_component(z.data(), i) - pleiades::test_set_component(ref.data(), i)));
  return std::isfinite(m) ? m : INFINITY;
}

// One test case: its reference, every task timed and compared, the CSV rewritten (partial
// results survive an interrupted run) and the case's plot.
void run_case(const test_case& c, const sweep_options& opt, const std::string& dir, const std::string& csv,
              std::vector<record>& records, std::vector<reference_note>& refs) {
  const reference_solution ref = compute_reference(c);
  if (ref.method.empty())
    std::printf("== %s: reference (rkf78, quad precision, tol %.0e): %ld steps, %.2f s; refinement gap %.1e\n",
                c.name.c_str(), ref.tolerance, ref.steps, ref.cpu_seconds, ref.refinement_gap);
  else
    std::printf("== %s: reference (%s): %.2f s; residual %.1e\n", c.name.c_str(), ref.method.c_str(), ref.cpu_seconds,
                ref.refinement_gap);
  reference_note note{c.name, ref, ""};
  char text[256];
  if (c.kind == problem_kind::pleiades) {
    // The Test Set's published solution (16 digits) against ours.
    double d = 0.0;
    for (int i = 0; i < pleiades::n_state; ++i)
      d = std::fmax(d, std::fabs(pleiades::test_set_component(ref.z_end.data(), i) - pleiades::test_set_t3[i]));
    std::snprintf(text, sizeof text,
                  "Against the Test Set's published reference at t = 3 (PLEI, 16 digits; positions and velocities): "
                  "max difference %.1e. H_0 = %.17g.", d, pleiades{}.energy(pleiades{}.initial_state().data()));
    note.comment = text;
  } else if (c.reference == reference_method::kepler_equation) {
    const auto z0 = kepler{1.0, c.eccentricity}.initial_state();
    double d = 0.0;
    for (int i = 0; i < kepler::n_state; ++i) d = std::fmax(d, std::fabs(ref.z_end[i] - z0[i]));
    std::snprintf(text, sizeof text,
                  "The exact end state differs from the initial state by %.1e (max norm): the double initial "
                  "values' orbit has a period slightly off 2 pi.", d);
    note.comment = text;
  }
  if (!note.comment.empty()) std::printf("   %s\n", note.comment.c_str());
  refs.push_back(note);
  std::string last_method;
  for (const auto& t : tasks_for(c, opt)) {
    const run_outcome o = t.run(true);
    if (!o.ok) {
      std::printf("   %-28s %-12s FAILED: %s\n", t.method.c_str(), t.setting.c_str(), o.failure.c_str());
      continue;
    }
    record r{c.name, t.method, t.setting, t.is_tfem};
    r.error = final_error(c, o.z_end, ref.z_end);
    r.energy_error = o.energy_error;
    r.steps = o.steps;
    r.newton_iterations = o.newton_iterations;
    r.fixed_point_sweeps = o.fixed_point_sweeps;
    r.steps_fixed_point = o.steps_fixed_point;
    r.steps_simplified_newton = o.steps_simplified_newton;
    r.steps_newton = o.steps_newton;
    r.rejected = o.rejected;
    r.h_min = o.h_min;
    r.h_max = o.h_max;
    r.cpu_seconds = cpu_seconds_per_run([&] { t.run(false); }, opt.repetitions, opt.min_seconds);
    std::printf("   %-28s %-12s error %9.2e  energy %9.2e  cpu %9.3e s  steps %8ld  newton %9ld  sweeps %9ld\n",
                t.method.c_str(), t.setting.c_str(), r.error, r.energy_error, r.cpu_seconds, r.steps,
                r.newton_iterations, r.fixed_point_sweeps);
    std::fflush(stdout);
    records.push_back(r);
  }
  write_csv(records, dir + "/" + csv, c.adaptive);
  plot_problem(c.name, records, dir);
}

}  // namespace

int main(int argc, char** argv) {
  sweep_options opt;
  std::string dir = "tfem-out/bench", only, form = "auto";
  std::vector<std::string> problems;  // empty: all test cases
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      opt.quick = true;
    } else if (a == "--out" && i + 1 < argc) {
      dir = argv[++i];
    } else if (a == "--form" && i + 1 < argc) {
      form = argv[++i];
      if (form != "auto" && form != "full" && form != "eliminated") return usage();
    } else if (a == "--problem" && i + 1 < argc) {
      problems.push_back(argv[++i]);
    } else if (a == "--only" && i + 1 < argc) {
      only = argv[++i];
      if (only != "work-precision" && only != "adaptive" && only != "energy-exact" && only != "handwritten" &&
          only != "fixed-point" && only != "scaling")
        return usage();
    } else {
      return usage();
    }
  }
  // Quick: every other setting, one repetition; each repetition still lasts >= 0.2 s.
  if (opt.quick) opt.repetitions = 1;
  std::filesystem::create_directories(dir);
  const double start = cpu_now();

  // Kepler: 10 periods (2 pi each) of the e = 0.6 orbit. Solar system: 1e5 days (274
  // years, 23 Jupiter orbits, 1.1 of Pluto's), reference at tol 1e-23 (checked against
  // 1e-20): about a minute in quad precision, refinement gap ~1e-17 AU; 1e-27 would take
  // several minutes for nothing the plots could show.
  const std::vector<test_case> cases = {{"pendulum_T8", problem_kind::pendulum, 8.0},
                                        {"double_pendulum_T1.5", problem_kind::double_pendulum, 1.5},
                                        {"double_pendulum_T15", problem_kind::double_pendulum, 15.0},
                                        {"kepler_e0.6_T20pi", problem_kind::kepler, 20 * M_PI},
                                        {"solar_system_T1e5", problem_kind::solar_system, 1e5, 1e-23}};
  // The adaptive group: Kepler e = 0.99 over 100 periods from the pericentre (speed 14 there,
  // time scale (1 - e)^(3/2) = 1e-3 against the period 2 pi), its reference the exact
  // solution; the Pleiades problem to t = 3 (HNW I, II.10), reference rkf78 in quad.
  test_case kepler_099{"kepler_e0.99_T200pi", problem_kind::kepler, 200 * M_PI};
  kepler_099.reference = reference_method::kepler_equation;
  kepler_099.eccentricity = 0.99;
  kepler_099.adaptive = true;
  test_case pleiades_t3{"pleiades_T3", problem_kind::pleiades, 3.0};
  pleiades_t3.adaptive = true;
  const std::vector<test_case> adaptive_cases = {kepler_099, pleiades_t3};
  // The energy-exact group: the work-precision group's pendulum and short double pendulum
  // (the same references), under their own names so that their plots do not overwrite those.
  test_case ee_pendulum{"energy_exact_pendulum_T8", problem_kind::pendulum, 8.0};
  test_case ee_double_pendulum{"energy_exact_double_pendulum_T1.5", problem_kind::double_pendulum, 1.5};
  ee_pendulum.energy_exact = ee_double_pendulum.energy_exact = true;
  const std::vector<test_case> energy_exact_cases = {ee_pendulum, ee_double_pendulum};
  for (const auto& name : problems) {
    bool known = false;
    for (const auto& c : cases) known = known || c.name == name;
    for (const auto& c : adaptive_cases) known = known || c.name == name;
    for (const auto& c : energy_exact_cases) known = known || c.name == name;
    if (!known) return usage();
  }
  auto selected = [&](const test_case& c) {
    return problems.empty() || std::find(problems.begin(), problems.end(), c.name) != problems.end();
  };

  std::vector<record> records;
  std::vector<reference_note> refs;
  if (only.empty() || only == "work-precision")
    for (const auto& c : cases)
      if (selected(c)) run_case(c, opt, dir, "work_precision.csv", records, refs);

  // Its own files (adaptive.md, adaptive_work_precision.csv): running it alone leaves the
  // work-precision results as they are.
  if (only.empty() || only == "adaptive") {
    std::vector<record> adaptive_records;
    std::vector<reference_note> adaptive_refs;
    for (const auto& c : adaptive_cases)
      if (selected(c)) run_case(c, opt, dir, "adaptive_work_precision.csv", adaptive_records, adaptive_refs);
    if (!adaptive_refs.empty()) write_adaptive_summary(adaptive_records, adaptive_refs, dir + "/adaptive.md");
  }

  // Its own files too (energy_exact.md, energy_exact_work_precision.csv).
  if (only.empty() || only == "energy-exact") {
    std::vector<record> ee_records;
    std::vector<reference_note> ee_refs;
    for (const auto& c : energy_exact_cases)
      if (selected(c)) run_case(c, opt, dir, "energy_exact_work_precision.csv", ee_records, ee_refs);
    if (!ee_refs.empty()) write_energy_exact_summary(ee_records, ee_refs, dir + "/energy_exact.md");
  }

  std::vector<handwritten_row> hand;
  if (only.empty() || only == "handwritten") {
    hand = compare_handwritten(opt, dir);
    compare_evaluations(opt, dir);
  }

  if (only.empty() || only == "fixed-point") compare_fixed_point(opt, dir);

  // Scaling generates and compiles a dozen steppers (minutes): only when asked for.
  int scaling_status = 0;
  if (only == "scaling") {
    if (opt.quick) opt.min_seconds = 0.05;
    scaling_status = run_scaling(opt, dir, form);
  }

  if ((only.empty() || only == "work-precision") && !refs.empty()) write_summary(records, refs, hand, dir + "/summary.md");
  std::printf("\ntfem_bench: %.0f s CPU; results in %s\n", cpu_now() - start, dir.c_str());
  return scaling_status;
}
