// tfem_bench: the work-precision study of issue 4 (`tfem bench [--quick] [--out DIR]`).
// For each test case: a quad-precision reference, then every method at every setting
// (tfem's generated schemes, Boost.Odeint, CVODE), timed and compared; then the
// hand-written baselines; then CSV, plots and summary.md in DIR.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "fixed_point_compare.hpp"
#include "handwritten_compare.hpp"
#include "output.hpp"
#include "peers.hpp"
#include "reference.hpp"
#include "scaling.hpp"
#include "tfem_runs.hpp"
#include "timing.hpp"

namespace {

using namespace bench;

int usage() {
  std::fprintf(stderr,
               "usage: tfem bench [--quick] [--out DIR] [--only work-precision|handwritten|fixed-point|scaling] [--form F]\n"
               "  --quick  fewer settings and one timing repetition (a few minutes at most);\n"
               "           for scaling: the smallest sizes only (a smoke test)\n"
               "  --out    output directory (default tfem-out/bench)\n"
               "  --only   one part: work-precision, handwritten, fixed-point (generated vs hand-written\n"
               "           fixed-point Gauss), scaling (cost against system size; not part of the default run)\n"
               "  --form   scaling only: auto (default), full or eliminated, passed to tfem gen\n");
  return 2;
}

std::vector<task> tasks_for(const test_case& c, const sweep_options& opt) {
  std::vector<task> tasks;
  if (c.kind == problem_kind::pendulum)
    add_tfem_pendulum_tasks(c, opt, tasks);
  else
    add_tfem_double_pendulum_tasks(c, opt, tasks);
  add_odeint_tasks(c, opt, tasks);
  add_cvode_tasks(c, opt, tasks);
  return tasks;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::fmax(m, std::fabs(a[i] - b[i]));
  return std::isfinite(m) ? m : INFINITY;
}

}  // namespace

int main(int argc, char** argv) {
  sweep_options opt;
  std::string dir = "tfem-out/bench", only, form = "auto";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      opt.quick = true;
    } else if (a == "--out" && i + 1 < argc) {
      dir = argv[++i];
    } else if (a == "--form" && i + 1 < argc) {
      form = argv[++i];
      if (form != "auto" && form != "full" && form != "eliminated") return usage();
    } else if (a == "--only" && i + 1 < argc) {
      only = argv[++i];
      if (only != "work-precision" && only != "handwritten" && only != "fixed-point" && only != "scaling")
        return usage();
    } else {
      return usage();
    }
  }
  // Quick: every other setting, one repetition; each repetition still lasts >= 0.2 s.
  if (opt.quick) opt.repetitions = 1;
  std::filesystem::create_directories(dir);
  const double start = cpu_now();

  std::vector<record> records;
  std::vector<reference_note> refs;
  if (only.empty() || only == "work-precision") {
    const std::vector<test_case> cases = {{"pendulum_T8", problem_kind::pendulum, 8.0},
                                          {"double_pendulum_T1.5", problem_kind::double_pendulum, 1.5},
                                          {"double_pendulum_T15", problem_kind::double_pendulum, 15.0}};
    for (const auto& c : cases) {
      const reference_solution ref = compute_reference(c);
      std::printf("== %s: reference (rkf78, quad precision, tol %.0e): %ld steps, %.2f s; refinement gap %.1e\n",
                  c.name.c_str(), ref.tolerance, ref.steps, ref.cpu_seconds, ref.refinement_gap);
      refs.push_back({c.name, ref});
      std::string last_method;
      for (const auto& t : tasks_for(c, opt)) {
        const run_outcome o = t.run(true);
        if (!o.ok) {
          std::printf("   %-28s %-12s FAILED: %s\n", t.method.c_str(), t.setting.c_str(), o.failure.c_str());
          continue;
        }
        record r{c.name, t.method, t.setting, t.is_tfem};
        r.error = max_difference(o.z_end, ref.z_end);
        r.energy_error = o.energy_error;
        r.steps = o.steps;
        r.newton_iterations = o.newton_iterations;
        r.cpu_seconds = cpu_seconds_per_run([&] { t.run(false); }, opt.repetitions, opt.min_seconds);
        std::printf("   %-28s %-12s error %9.2e  energy %9.2e  cpu %9.3e s  steps %8ld  newton %9ld\n",
                    t.method.c_str(), t.setting.c_str(), r.error, r.energy_error, r.cpu_seconds, r.steps,
                    r.newton_iterations);
        std::fflush(stdout);
        records.push_back(r);
      }
      write_csv(records, dir + "/work_precision.csv");  // after every case: partial results survive
      plot_problem(c.name, records, dir);
    }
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

  if (only.empty()) write_summary(records, refs, hand, dir + "/summary.md");
  std::printf("\ntfem_bench: %.0f s CPU; results in %s\n", cpu_now() - start, dir.c_str());
  return scaling_status;
}
