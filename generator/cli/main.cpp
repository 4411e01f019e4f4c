// tfem: model file -> generated cG(k) stepper -> run.
//   tfem run [MODEL] [--k K] [--quadrature Q] [--h H] [--T T] [--out DIR]
//   [mpirun -np P] tfem ensemble MODEL --grid NAME=FROM:TO:COUNT,... | --samples FILE.csv [--threads N] [--resume]
//   tfem gen MODEL [--k K] [--quadrature Q] -o FILE
//   tfem tableau --k K --quadrature Q [--json]
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <map>
#include <optional>

#include <tfem/gen/pipeline.hpp>

#include "build_cache.hpp"
#include "compare.hpp"
#include "ensemble_map.hpp"
#include "ensemble_sections.hpp"
#include "installation.hpp"
#include "plot.hpp"

#ifndef TFEM_BINARY_DIR
#define TFEM_BINARY_DIR "."
#endif
#ifndef TFEM_CMAKE_COMMAND
#define TFEM_CMAKE_COMMAND "cmake"
#endif

namespace {

using namespace tfem::gen;
using namespace tfem::cli;

struct scheme_choice {
  std::optional<int> k;
  std::string quadrature;
  bool quadrature_given = false;  // on the command line (possibly as "")
};

// Command line first, then the model's [scene], then the documented defaults
// (k = 1, quadrature gauss:k).
void resolve(const model& m, scheme_choice& c, int& k, quadrature_spec& q) {
  k = c.k ? *c.k : (m.defaults.k ? *m.defaults.k : 1);
  std::string qt = c.quadrature_given       ? c.quadrature
                   : m.defaults.quadrature ? *m.defaults.quadrature
                                           : "gauss:" + std::to_string(k);
  try {
    q = parse_quadrature(qt);
  } catch (const std::invalid_argument& e) {
    const std::string key = c.quadrature_given ? "--quadrature" : "[scene] quadrature";
    throw std::invalid_argument((c.quadrature_given ? std::string() : m.file + ": ") + key + ": " + e.what());
  }
  if (!c.k && m.defaults.k && (*m.defaults.k < 1 || *m.defaults.k > max_k))
    throw std::invalid_argument(m.file + ": [scene] k: must be between 1 and " + std::to_string(max_k) + " (got " +
                                std::to_string(*m.defaults.k) + ")");
}

// A whole number for --k (CLI11's own message for "1.5" is "Could not convert").
int parse_degree(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  long value = 0;
  try {
    value = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || value < -1000000 || value > 1000000)
    throw std::invalid_argument(option + ": the polynomial degree must be a whole number >= 1 (got '" + text + "')");
  return static_cast<int>(value);
}

// The variable that says this process was started by an MPI launcher (OpenMPI's mpirun,
// MPICH's Hydra, a PMIx launcher such as srun), or "" if none is set.
std::string mpi_launcher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (const char* e = std::getenv(v); e && *e) return v;
  return {};
}

int fail(const std::string& msg) {
  std::fprintf(stderr, "tfem: error: %s\n", msg.c_str());
  return 2;
}

std::string format_exact(const GiNaC::ex& e) {
  std::ostringstream os;
  os << e;
  return os.str();
}

int cmd_tableau(int k, const std::string& quad, bool json) {
  quadrature_spec q;
  try {
    q = parse_quadrature(quad);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--quadrature: ") + e.what());
  }
  check_scheme_request(k, q);
  const scheme_tables s = assemble(k, make_rule(q));
  const rk_tableau t = tableau(s);
  const std::size_t n = t.c.size();
  if (json) {
    nlohmann::json j;
    j["k"] = k;
    j["quadrature"] = q.name();
    for (std::size_t i = 0; i < n; ++i) {
      j["c"].push_back(to_double(t.c[i]));
      j["b"].push_back(to_double(t.b[i]));
      std::vector<double> row;
      for (std::size_t jj = 0; jj < n; ++jj) row.push_back(to_double(t.a[i][jj]));
      j["A"].push_back(row);
    }
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("Runge-Kutta tableau of cG(%d) with %s quadrature (%zu stages), eqs. (A.1)-(A.3):\n", k, q.name().c_str(), n);
  const bool exact = s.rule.closed_form;
  for (int pass = exact ? 0 : 1; pass < 2; ++pass) {
    std::printf("\n%s:\n", pass == 0 ? "exact" : "double");
    auto cell = [&](const GiNaC::ex& e) {
      if (pass == 0) return format_exact(e);
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", to_double(e));
      return std::string(buf);
    };
    for (std::size_t i = 0; i < n; ++i) {
      std::string line = cell(t.c[i]) + " |";
      for (std::size_t j = 0; j < n; ++j) line += " " + cell(t.a[i][j]);
      std::printf("  %s\n", line.c_str());
    }
    std::string line = "  b:";
    for (std::size_t j = 0; j < n; ++j) line += " " + cell(t.b[j]);
    std::printf("%s\n", line.c_str());
  }
  return 0;
}

std::string exact_text(const GiNaC::ex& e) {
  std::ostringstream os;
  os << e;
  return os.str();
}

// Table I (shape functions and q~ combinations) and the eliminated-form
// coefficients of Tables II-IV, for any k, as exact rationals.
int cmd_tables(int k, bool json) {
  if (k < 1 || k > max_k) throw std::invalid_argument("--k: must be between 1 and " + std::to_string(max_k));
  const master_element e = make_master_element(k);
  const eliminated_tables t = eliminate(e);
  auto row = [](const GiNaC::matrix& m, int r, int from) {
    std::vector<std::string> v;
    for (unsigned c = from; c < m.cols(); ++c) v.push_back(exact_text(m(r, c)));
    return v;
  };
  nlohmann::json j;
  j["k"] = k;
  for (int I = 0; I <= k; ++I) j["table_I"]["M"].push_back(exact_text(e.M[I].expand()));
  for (int I = 0; I < k; ++I) {
    j["table_I"]["M_tilde"].push_back(exact_text(e.Mt[I].expand()));
    j["table_I"]["q_tilde"].push_back(row(e.qtilde, I, 0));
    j["eliminated"]["R1_q1"].push_back(exact_text(t.E(I, 0)));
    j["eliminated"]["R1_p1"].push_back(exact_text(t.e[I]));
    j["eliminated"]["K1"].push_back(row(t.E, I, 1));
    j["eliminated"]["momentum_q"].push_back(row(t.G, I, 0));
    j["eliminated"]["momentum_p1"].push_back(exact_text(t.g[I]));
  }
  if (json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  auto list = [](const nlohmann::json& a) {
    std::string s;
    for (const auto& x : a) s += (s.empty() ? "" : ", ") + x.get<std::string>();
    return s;
  };
  std::printf("cG(%d): Table I (alpha in [0, 1])\n", k);
  for (int I = 0; I <= k; ++I) std::printf("  M_%d = %s\n", I + 1, j["table_I"]["M"][I].get<std::string>().c_str());
  for (int I = 0; I < k; ++I)
    std::printf("  M~_%d = %-28s q~_%d = [%s] . (q_1 .. q_%d)\n", I + 1, j["table_I"]["M_tilde"][I].get<std::string>().c_str(),
                I + 1, list(j["table_I"]["q_tilde"][I]).c_str(), k + 1);
  std::printf("\nEliminated form (Tables II-IV), M the mass matrix (m l^2 for the pendulum):\n");
  std::printf("  R = R1 + K1 q^ + h int M~_I dV/dq,  R1_I = (M/h) a_I q_1 + b_I p_1\n");
  for (int I = 0; I < k; ++I)
    std::printf("  row %d: a = %-8s b = %-6s K1 (units M/h) = [%s]\n", I + 1, j["eliminated"]["R1_q1"][I].get<std::string>().c_str(),
                j["eliminated"]["R1_p1"][I].get<std::string>().c_str(), list(j["eliminated"]["K1"][I]).c_str());
  std::printf("  momentum updates: p_J = (M/h) sum_L c_JL q_L + d_J p_1\n");
  for (int I = 0; I < k; ++I)
    std::printf("  p_%d: c = [%s], d = %s\n", I + 2, list(j["eliminated"]["momentum_q"][I]).c_str(),
                j["eliminated"]["momentum_p1"][I].get<std::string>().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tfem: energy-conserving cG(k) time finite element steppers from a model file"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", std::string("tfem ") + generator_version);

  std::string model_path;
  scheme_choice choice;
  std::string k_text;
  std::string out_file, label;
  // Every rule the generator knows, for the help of every subcommand.
  const std::string quadrature_help =
      "gauss:N (N = 1.." + std::to_string(max_gauss_points) +
      "), midpoint, trapezoidal, exact (exact time integrals, (26)) or discrete-gradient (energy to round-off for any H: rule (47) for k = 1, "
      "corrected k-point Gauss for k > 1; discrete-gradient:N: corrected N-point Gauss, N >= k) or equip (k >= 2: "
      "k-point Gauss with the EQUIP perturbation, H and the quadratic invariants together)";
  auto* gen = app.add_subcommand("gen", "write the generated stepper header for a model");
  gen->add_option("model", model_path, "model file (TOML)")->required();
  gen->add_option("--k", k_text, "polynomial degree k >= 1 (default: [scene] k, else 1)");
  gen->add_option("--quadrature", choice.quadrature, quadrature_help + " (default: [scene], else gauss:k)");
  gen->add_option("-o,--output", out_file, "header file to write")->required();
  gen->add_option("--source-label", label, "how the banner names the model file (default: the path as given)");
  std::string form_text = "auto";
  gen->add_option("--form", form_text, "auto (default), full (Table V) or eliminated (Tables II-IV)")
      ->check(CLI::IsMember({"auto", "full", "eliminated"}));
  // One variable for both subcommands: only one of them runs.
  std::string iteration_text = "auto";
  const std::string iteration_help =
      "fixed-point, simplified-newton, newton or auto (default: fixed point while it contracts fast, then "
      "simplified Newton, then Newton, per step); the header holds only what the iteration uses";
  gen->add_option("--iteration", iteration_text, iteration_help)
      ->check(CLI::IsMember({"auto", "fixed-point", "simplified-newton", "newton"}));
  int batch = 0;
  gen->add_option("--batch", batch,
                  "W = 1, 2, 4 or 8: also for tfem::batch_stepper, W trajectories in SIMD lanes (the full stage form of gauss:k; "
                  "docs/batch.md)");
  bool simd_stages = false;
  gen->add_flag("--simd-stages", simd_stages,
                "evaluate the k stage gradients of each sweep side by side in SIMD lanes (the full stage form of gauss:k; "
                "needs xsimd and pays off with -march=native; docs/iterations.md)");

  double h = NAN, T = NAN;
  std::string out_dir = "tfem-out";
  int max_iter = 0;
  bool quiet = false;
  std::string steps_file, random_steps;
  std::vector<std::string> sets, initials;
  std::string tol_text, h_min_text, h_max_text, step_control_text;
  bool no_refinement = false;
  int halvings = 0;
  // The options of a scheme and its scene, the same for `tfem run` and `tfem ensemble`
  // (only one of them runs, so they share the variables).
  auto add_scheme_options = [&](CLI::App* sub) {
    sub->add_option("--k", k_text, "polynomial degree k >= 1 (default: [scene] k, else 1)");
    sub->add_option("--quadrature", choice.quadrature, quadrature_help + " (default: [scene], else gauss:k)");
    sub->add_option("--h", h, "time step");
    sub->add_option("--T", T, "end time");
    sub->add_option("--set", sets, "NAME=VALUE: set a model parameter for this run, no recompiling (repeatable)");
    sub->add_option("--initial", initials,
                    "NAME=VALUE[,NAME=VALUE...]: initial values of state variables (default: the model's [initial])");
    sub->add_option("--max-iterations", max_iter, "Newton iterations allowed per step (default 25)");
    sub->add_option("--iteration", iteration_text, iteration_help)
        ->check(CLI::IsMember({"auto", "fixed-point", "simplified-newton", "newton"}));
    sub->add_flag("--quiet", quiet, "print only errors");
    sub->add_flag("--no-refinement", no_refinement,
                  "exact (26) and discrete-gradient (47): skip the long-double refinement of each step");
    sub->add_option("--tol", tol_text,
                    "RTOL[:ATOL]: step size control (--h is the first step; ATOL default RTOL); "
                    "energy-exact schemes keep H to round-off with it");
    sub->add_option("--h-min", h_min_text, "with --tol: the smallest step allowed (default 1e-12 of the interval)");
    sub->add_option("--h-max", h_max_text, "with --tol: the largest step allowed (default none)");
    sub->add_option("--step-control", step_control_text,
                    "fixed (default), standard (needs --tol) or reversible: steps proportional to the model's "
                    "[step_control] time_scale, the first one --h, chosen by a time-symmetric rule");
    sub->add_option("--retry-halvings", halvings,
                    "retry a failed element as two halves, up to N times nested (default 0: off; counted in "
                    "summary.json)");
  };
  auto* run = app.add_subcommand("run", "generate, compile (cached) and run a model's scene");
  run->add_option("model", model_path, "model file (default: the double pendulum of paper section 5.2)");
  run->add_option("--out", out_dir, "output directory for trajectory.csv and summary.json (default: tfem-out/MODEL)");
  add_scheme_options(run);
  std::string scan;
  run->add_option("--scan", scan,
                  "NAME=FROM:TO:COUNT: run COUNT values of a parameter or an initial value with one compiled "
                  "stepper; one row per value in DIR/scan.csv");
  double dt_out = 0.0;
  run->add_option("--dt-out", dt_out,
                  "write the state at t0, t0 + DT, ... from each element's polynomial (no extra steps)");
  std::size_t every = 1;
  run->add_option("--every", every, "write every N-th time node to trajectory.csv (the last one always; default 1)");
  run->add_option("--steps", steps_file, "file of step sizes, one per line, instead of --h (T = their sum)");
  run->add_option("--random-steps", random_steps, "HMIN:HMAX:SEED: random step sizes instead of --h (needs T)");

  // ensemble: many members (initial values, parameters) with one compiled stepper on all cores.
  auto* ens = app.add_subcommand(
      "ensemble", "run many initial values and parameters with one compiled stepper on all cores (docs/ensemble.md)");
  ens->add_option("model", model_path, "model file")->required();
  ens->add_option("--out", out_dir, "output directory for ensemble.csv (default: tfem-out/MODEL-ensemble)");
  add_scheme_options(ens);
  std::string grid_text, samples_path, threads_text;
  double lyapunov_tau = NAN, lyapunov_d0 = NAN;
  ens->add_option("--grid", grid_text,
                  "NAME=FROM:TO:COUNT[,NAME=FROM:TO:COUNT...]: every combination of these parameters and "
                  "initial values (names as in the model file), the first varying slowest");
  ens->add_option("--samples", samples_path,
                  "FILE.csv: one member per row, a header row of parameter and state variable names");
  ens->add_option("--threads", threads_text, "threads (default: all cores)");
  ens->add_option("--lyapunov-tau", lyapunov_tau,
                  "segment length of the finite-time Lyapunov indicator (default 100 h; 0: none, half the work)");
  ens->add_option("--lyapunov-d0", lyapunov_d0, "distance of the Lyapunov neighbour (default 1e-8)");
  bool ensemble_resume = false, ensemble_mpi = false;
  ens->add_flag("--resume", ensemble_resume,
                "run only the members DIR/ensemble.journal lacks (an ensemble stopped early; the same command "
                "and --out)");
  ens->add_flag("--mpi", ensemble_mpi,
                "run as one rank of an MPI job (the default when started by mpirun: OMPI_COMM_WORLD_SIZE, "
                "PMI_SIZE or PMIX_RANK is set)");
  bool ensemble_events = false;
  ens->add_flag("--events", ensemble_events,
                "also events.csv: every member's [events] (e.g. Poincare sections; tfem plot DIR --section X:Y)");

  // compare: several schemes on one scene. The default (and `tfem run` without a model):
  // the paper's section 5.2 point, the double pendulum with the midpoint rule, 3-point
  // Gauss and the energy-conserving rule (47) side by side.
  std::string compare_schemes_text = "midpoint,gauss:3,discrete-gradient", compare_reference, compare_out;
  std::string compare_model;
  double compare_h = NAN, compare_T = NAN;
  auto* cmp = app.add_subcommand("compare", "run several schemes on one scene: a table and a plot of |H - H0|");
  cmp->add_option("model", compare_model, "model file (default: the double pendulum of paper section 5.2)");
  cmp->add_option("--schemes", compare_schemes_text,
                  "comma-separated QUADRATURE or k=K:QUADRATURE, QUADRATURE one of " + quadrature_help +
                      " (default: midpoint,gauss:3,discrete-gradient)");
  cmp->add_option("--h", compare_h, "time step (default: the model's [scene] h)");
  cmp->add_option("--T", compare_T, "end time (default: the model's [scene] T)");
  cmp->add_option("--reference", compare_reference,
                  "a scheme (e.g. k=6:gauss:6) run with h/16: adds the final error of each scheme against it");
  cmp->add_option("--out", compare_out, "output directory (default: tfem-out/MODEL-compare)");
  std::vector<std::string> compare_sets;
  cmp->add_option("--set", compare_sets, "NAME=VALUE: a model parameter for every run (repeatable)");
  bool compare_quiet = false;
  cmp->add_flag("--quiet", compare_quiet, "print only errors");

  std::string plot_dir;
  auto* plt = app.add_subcommand("plot", "PNGs of a run (coordinates, phase portrait, |H - H0|, invariants) with gnuplot");
  plt->add_option("dir", plot_dir, "the output folder of a tfem run (trajectory.csv), with --map of a tfem ensemble")
      ->required();
  std::string plot_section, plot_map;
  plt->add_option("--map", plot_map,
                  "X:Y: map.png of a tfem ensemble folder: each member at its values of the input columns X and "
                  "Y, coloured by its Lyapunov indicator (a chaos map)");
  plt->add_option("--section", plot_section,
                  "X:Y: the state variables of section.png, the points of events.csv (default: the last "
                  "coordinate and its momentum)");

  int tk = 1;
  std::string tquad;
  bool json = false;
  auto* tab = app.add_subcommand("tableau", "print the Runge-Kutta tableau that cG(k) with a quadrature amounts to");
  tab->add_option("--k", tk, "polynomial degree k >= 1")->required();
  tab->add_option("--quadrature", tquad, "gauss:N (N = 1.." + std::to_string(max_gauss_points) +
                                           "), midpoint or trapezoidal (rules with fixed nodes)")->required();
  tab->add_flag("--json", json, "print {\"c\": [...], \"A\": [[...]], \"b\": [...]} as doubles");

  int tables_k = 1;
  auto* tabs = app.add_subcommand("tables", "print Table I and the eliminated-form coefficients (Tables II-IV) for any k");
  tabs->add_option("--k", tables_k, "polynomial degree k >= 1")->required();
  tabs->add_flag("--json", json, "exact rationals as JSON strings");

  // Hidden: the build runs it once (generator/CMakeLists.txt) so that the first tfem run
  // finds the runtime headers precompiled.
  auto* precompile = app.add_subcommand("precompile-runtime", "");
  precompile->group("");

  // Studies and benchmarks are programs of their own (built with tfem, linked with the
  // generated steppers they compare); `tfem study|bench|stress ARGS` runs them.
  std::map<std::string, CLI::App*> tools;
  for (const auto& [name, what] : std::vector<std::pair<std::string, std::string>>{
           {"study", "rerun the paper's numerical study (sections 4 and 5): plots, CSV, fitted slopes"},
           {"bench", "work-precision benchmark against Boost.Odeint and SUNDIALS"},
           {"stress", "stiff and extreme cases, round-off studies"}}) {
    auto* sub = app.add_subcommand(name, what + " (options: tfem " + name + " --help)");
    sub->allow_extras();
    sub->set_help_flag();
    tools[name] = sub;
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    // One line, like every other error (CLI11's own printer adds a second line).
    return fail(e.what());
  }
  if (gen->count("--quadrature") + run->count("--quadrature") + ens->count("--quadrature") > 0)
    choice.quadrature_given = true;
  if (gen->count("--k") + run->count("--k") + ens->count("--k") > 0) {
    try {
      choice.k = parse_degree("--k", k_text);
    } catch (const std::invalid_argument& e) {
      return fail(e.what());
    }
  }

  for (const auto& [name, sub] : tools) {
    if (!*sub) continue;
    if (this_installation().installed)
      return fail("tfem " + name + " runs from a build tree of tfem (it builds its program there), not from an "
                  "installed tfem");
    const std::string exe = std::string(TFEM_BINARY_DIR) + "/" + name + "/tfem_" + name;
    // The tools are not in the default build: build (or bring up to date) this one first,
    // so that a measurement never runs a stale program.
    std::fprintf(stderr, "tfem: building tfem_%s (the first time takes minutes)\n", name.c_str());
    const std::string build = std::string("'") + TFEM_CMAKE_COMMAND + "' --build '" + TFEM_BINARY_DIR +
                              "' --target tfem_" + name + " -- -j" + std::to_string(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN))) +
                              " >&2";
    if (std::system(build.c_str()) != 0) return fail("building tfem_" + name + " failed (" + build + ")");
    std::vector<std::string> args = {exe};
    for (const auto& a : sub->remaining()) args.push_back(a);
    std::vector<char*> cargs;
    for (auto& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    execv(cargs[0], cargs.data());
    return fail("cannot run " + exe + ": " + std::strerror(errno) + " (is it built? cmake --build build)");
  }

  try {
    if (*precompile) {
      const std::string header = precompile_runtime(false);
      if (header.empty()) return fail("precompiling the runtime headers failed (the runner compiles without them)");
      std::printf("%s\n", header.c_str());
      return 0;
    }
    if (*tab) return cmd_tableau(tk, tquad, json);
    if (*plt) {
      if (!plot_map.empty() && !plot_section.empty()) return fail("--map and --section are mutually exclusive");
      if (!plot_map.empty()) return plot_ensemble_map(plot_dir, plot_map);
      // A tfem ensemble folder: the sections of its members' events.
      const std::filesystem::path folder(plot_dir);
      if (std::filesystem::exists(folder / "ensemble.csv") && !std::filesystem::exists(folder / "trajectory.csv"))
        return plot_ensemble_sections(plot_dir, plot_section);
      return plot_run(plot_dir, plot_section);
    }
    // `tfem run` with no model at all: the default comparison (into tfem-out/double_pendulum).
    const bool default_scene = (*run || app.get_subcommands().empty()) && model_path.empty();
    if (*cmp || default_scene) {
      const std::string path =
          !compare_model.empty() ? compare_model : (this_installation().models_dir / "double_pendulum.toml").string();
      const model cm = read_model_file(path);
      compare_request req;
      req.schemes = parse_scheme_list(compare_schemes_text);
      req.reference = compare_reference;
      req.sets = *cmp ? compare_sets : sets;
      req.quiet = *cmp ? compare_quiet : quiet;
      const double given_h = *cmp ? compare_h : (run->count("--h") ? h : NAN);
      const double given_T = *cmp ? compare_T : (run->count("--T") ? T : NAN);
      if (std::isnan(given_h) && !cm.defaults.h) return fail(cm.file + ": [scene] h: missing; give --h");
      if (std::isnan(given_T) && !cm.defaults.T) return fail(cm.file + ": [scene] T: missing; give --T");
      req.h = std::isnan(given_h) ? *cm.defaults.h : given_h;
      req.T = std::isnan(given_T) ? *cm.defaults.T : given_T;
      if (!(req.h > 0) || !std::isfinite(req.h)) return fail("--h: the time step must be a positive finite number");
      if (!(req.T >= 0) || !std::isfinite(req.T)) return fail("--T: the end time must be a finite number >= 0");
      const std::string stem = std::filesystem::path(path).stem().string();
      req.out_dir = *cmp ? (compare_out.empty() ? "tfem-out/" + stem + "-compare" : compare_out)
                         : (run->count("--out") ? out_dir : "tfem-out/" + stem);
      return compare_schemes(cm, *cmp && !compare_model.empty() ? compare_model : path, req);
    }
    if (*tabs) return cmd_tables(tables_k, json);
    if (model_path.empty()) {
      std::cout << app.help();
      return 2;
    }
    const model m = read_model_file(model_path);
    int k;
    quadrature_spec q;
    resolve(m, choice, k, q);
    // The header holds only what the iteration uses (emit.hpp); "auto" is all of it.
    const emitted_iteration iteration =
        iteration_text == "auto" ? emitted_iteration::automatic : parse_iteration(iteration_text);
    const form_request form = form_text == "full"         ? form_request::full
                              : form_text == "eliminated" ? form_request::eliminated
                                                          : form_request::automatic;
    // Errors about k or the quadrature name the option; when the value came from the
    // model's [scene], name the file and the key instead.
    auto generate_named = [&]() {
      try {
        return generate(m, k, q, label.empty() ? model_path : label, form, iteration, batch, simd_stages);
      } catch (const std::invalid_argument& e) {
        std::string msg = e.what();
        auto from_scene = [&](const std::string& opt, const std::string& key, bool given) {
          if (!given && msg.rfind(opt, 0) == 0) msg = m.file + ": " + key + msg.substr(opt.size());
        };
        from_scene("--quadrature", "[scene] quadrature", choice.quadrature_given);
        from_scene("--k", "[scene] k", choice.k.has_value());
        throw std::invalid_argument(msg);
      }
    };
    const generated_scheme g = generate_named();

    if (*gen) {
      const std::filesystem::path folder = std::filesystem::path(out_file).parent_path();
      if (!folder.empty() && !std::filesystem::is_directory(folder))
        return fail(out_file + ": cannot write the header: the folder " + folder.string() + " does not exist");
      std::ofstream out(out_file, std::ios::binary);
      out << g.header;
      out.close();
      if (!out) return fail(out_file + ": cannot write the header");
      std::fprintf(stderr, "tfem: wrote %s (%s; cG(%d), %s; %s)\n", out_file.c_str(), g.namespace_name.c_str(), k,
                   g.plan.explanation.c_str(),
                   g.plan.form == system_form::eliminated
                       ? "eliminated form: Newton on q only, momenta updated as in Tables II-IV"
                   : g.plan.stage_unknowns ? "full form: Newton on z = (q, p), Table V, in stage increments"
                                           : "full form: Newton on z = (q, p), Table V");
      return 0;
    }

    // run or ensemble: the same scheme options, passed to the compiled runner
    CLI::App* const sub = *ens ? ens : run;
    // What the command line gave, not the value: `--h nan` is an error, not "use the scene".
    const bool variable_steps = run->count("--steps") + run->count("--random-steps") > 0;
    bool has_h = sub->count("--h") > 0, has_T = sub->count("--T") > 0;
    if (!has_h && !variable_steps) {
      if (!m.defaults.h) return fail(m.file + ": [scene] h: missing; give --h");
      h = *m.defaults.h;
      has_h = true;
    }
    if (!has_T && run->count("--steps") == 0) {
      if (!m.defaults.T) return fail(m.file + ": [scene] T: missing; give --T");
      T = *m.defaults.T;
      has_T = true;
    }
    if (has_h && (!(h > 0) || !std::isfinite(h))) return fail("--h: the time step must be a positive finite number");
    if (has_T && (!(T >= 0) || !std::isfinite(T))) return fail("--T: the end time must be a finite number >= 0");
    if (has_h && has_T && T / h > 1e10) return fail("--h/--T: more than 1e10 steps requested");
    if (max_iter < 0) return fail("--max-iterations: must be >= 1");
    if (every < 1) return fail("--every: must be >= 1");
    // Each model its own default output folder (tfem-out/<model file name>).
    if (sub->count("--out") == 0)
      out_dir = "tfem-out/" + std::filesystem::path(model_path).stem().string() + (*ens ? "-ensemble" : "");
    if (*ens && grid_text.empty() == samples_path.empty())
      return fail(grid_text.empty() ? "tfem ensemble: give the members, --grid NAME=FROM:TO:COUNT,... or --samples FILE.csv"
                                    : "tfem ensemble: --grid and --samples are mutually exclusive");
    if (*ens && sub->count("--threads")) {
      std::size_t used = 0;
      long n = 0;
      try {
        n = std::stol(threads_text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != threads_text.size() || n < 1 || n > 4096)
        return fail("--threads: expected a whole number from 1 to 4096, got '" + threads_text + "'");
    }
    const std::string launcher = *ens ? mpi_launcher() : std::string();
    const bool mpi = *ens && (ensemble_mpi || !launcher.empty());
    if (mpi && this_installation().runner_mpi_library.empty())
      return fail("tfem ensemble: " + (launcher.empty() ? std::string("--mpi") : "started by mpirun (" + launcher + " is set)") +
                  ", but this tfem was built without MPI (CMake found none when it was configured): install "
                  "libopenmpi-dev and openmpi-bin, configure and build again, or run without mpirun");
    // Under mpirun every rank gets here at once; build_runner compiles once for all of them
    // (a lock on the cache entry), then each execs the runner, the MPI program.
    const compiled_runner r = build_runner(g.header, g.namespace_name, !quiet, mpi);
    std::vector<std::string> args = {r.executable, "--h", std::to_string(0), "--T", "0", "--out", out_dir};
    args.insert(args.end(), {"--quadrature-name", r.quadrature_name});
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", h);
    args[2] = buf;
    std::snprintf(buf, sizeof buf, "%.17g", T);
    args[4] = buf;
    // With --steps / --random-steps, h (and with --steps, T) from the scene are not passed;
    // given explicitly, they are, and the runner says they are not allowed.
    if (!has_T) args.erase(args.begin() + 3, args.begin() + 5);
    if (!has_h) args.erase(args.begin() + 1, args.begin() + 3);
    if (run->count("--steps")) args.insert(args.end(), {"--steps", steps_file});
    if (run->count("--random-steps")) args.insert(args.end(), {"--random-steps", random_steps});
    if (max_iter > 0) args.insert(args.end(), {"--max-iterations", std::to_string(max_iter)});
    args.insert(args.end(), {"--iteration", iteration_text});
    if (halvings != 0) args.insert(args.end(), {"--retry-halvings", std::to_string(halvings)});
    if (sub->count("--tol")) args.insert(args.end(), {"--tol", tol_text});
    if (sub->count("--h-min")) args.insert(args.end(), {"--h-min", h_min_text});
    if (sub->count("--h-max")) args.insert(args.end(), {"--h-max", h_max_text});
    if (sub->count("--step-control")) args.insert(args.end(), {"--step-control", step_control_text});
    if (no_refinement) args.push_back("--no-refinement");
    for (const auto& a : sets) args.insert(args.end(), {"--set", a});
    for (const auto& a : initials) args.insert(args.end(), {"--initial", a});
    if (every != 1) args.insert(args.end(), {"--every", std::to_string(every)});
    if (!scan.empty()) args.insert(args.end(), {"--scan", scan});
    if (run->count("--dt-out")) {
      char dt_text[40];
      std::snprintf(dt_text, sizeof dt_text, "%.17g", dt_out);
      args.insert(args.end(), {"--dt-out", dt_text});
    }
    if (*ens) {
      if (!grid_text.empty()) args.insert(args.end(), {"--grid", grid_text});
      if (!samples_path.empty()) args.insert(args.end(), {"--samples", samples_path});
      if (ens->count("--threads")) args.insert(args.end(), {"--threads", threads_text});
      if (ensemble_events) args.push_back("--events");
      if (ensemble_resume) args.push_back("--resume");
      if (mpi) args.push_back("--mpi");
      args.insert(args.end(), {"--scheme-id", r.scheme_identity});
      char number[40];
      if (ens->count("--lyapunov-tau")) {
        std::snprintf(number, sizeof number, "%.17g", lyapunov_tau);
        args.insert(args.end(), {"--lyapunov-tau", number});
      }
      if (ens->count("--lyapunov-d0")) {
        std::snprintf(number, sizeof number, "%.17g", lyapunov_d0);
        args.insert(args.end(), {"--lyapunov-d0", number});
      }
    }
    if (quiet) args.push_back("--quiet");
    std::vector<char*> cargs;
    for (auto& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    std::fflush(stdout);
    std::fflush(stderr);
    execv(cargs[0], cargs.data());
    return fail("cannot run " + r.executable + ": " + std::strerror(errno));
  } catch (const input_error& e) {
    return fail(e.what());
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  } catch (const std::exception& e) {
    return fail(e.what());
  }
}
