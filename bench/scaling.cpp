// Cost against system size (scaling.hpp).
#include "scaling.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "iterations.hpp"
#include "scaling_models.hpp"

#ifndef TFEM_BENCH_TFEM
#define TFEM_BENCH_TFEM "tfem"
#endif
#ifndef TFEM_BENCH_SOURCE_DIR
#define TFEM_BENCH_SOURCE_DIR "."
#endif
#ifndef TFEM_BENCH_EIGEN_INCLUDE
#define TFEM_BENCH_EIGEN_INCLUDE "/usr/include/eigen3"
#endif

namespace fs = std::filesystem;

namespace bench {
namespace {

struct process_result {
  int status = -1;
  double wall_seconds = 0.0, cpu_seconds = 0.0;  // cpu: user + system of the child
  std::string output;                            // stdout (stderr too if merged)
};

// Runs argv without a shell; stdout captured, stderr captured too when merge_stderr.
process_result run_process(const std::vector<std::string>& argv, bool merge_stderr) {
  int pipefd[2];
  if (pipe(pipefd) != 0) throw std::runtime_error("pipe failed");
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    dup2(pipefd[1], 1);
    if (merge_stderr) dup2(pipefd[1], 2);
    close(pipefd[0]);
    close(pipefd[1]);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    std::perror(("cannot run " + argv[0]).c_str());
    _exit(127);
  }
  close(pipefd[1]);
  process_result r;
  char buf[4096];
  ssize_t n;
  while ((n = read(pipefd[0], buf, sizeof buf)) > 0) r.output.append(buf, static_cast<std::size_t>(n));
  close(pipefd[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.cpu_seconds = double(usage.ru_utime.tv_sec) + 1e-6 * double(usage.ru_utime.tv_usec) + double(usage.ru_stime.tv_sec) +
                  1e-6 * double(usage.ru_stime.tv_usec);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  return r;
}

struct iteration_row {
  std::string iteration;
  bool available = false, ok = false;
  std::string message, why_not;
  double ns_per_step = NAN, iterations_per_step = NAN, sweeps_per_step = NAN, evaluations_per_step = NAN;
  double steps_by_kind[4] = {0, 0, 0, 0};
};

struct model_row {
  scaling_model model;
  int k = 2;
  long steps = 0;
  std::string form;
  int n_unknowns = 0;
  double gen_wall = NAN, gen_cpu = NAN, compile_wall = NAN, compile_cpu = NAN;
  double gradient_ns = NAN;
  bool built = false;
  std::string failure;
  std::vector<iteration_row> runs;
};

std::string cxx() {
  const char* e = std::getenv("CXX");
  return e && *e ? e : "c++";
}

// The optimisation flags of the runner cache (generator/cli/build_cache.cpp), so that the
// scaling measures what `tfem run` runs.
std::vector<std::string> runner_optimisation_flags() {
  const char* portable = std::getenv("TFEM_PORTABLE");
  if (portable && *portable && std::string(portable) != "0") return {"-O2"};
  return {"-O3", "-march=native", "-ffp-contract=off"};
}

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : " ") + w;
  return out;
}

// Steps per timed integration: about the same work for every size.
long steps_for(int n_state, bool quick) {
  if (quick) return 200;
  if (n_state >= 240) return 100;
  if (n_state >= 100) return 300;
  return 1000;
}

model_row measure(const scaling_model& m, int k, const std::string& form, const sweep_options& opt, const fs::path& root) {
  model_row row;
  row.model = m;
  row.k = k;
  row.steps = steps_for(m.n_state, opt.quick);
  const std::string id = m.name + "_k" + std::to_string(k) + (form == "auto" ? "" : "_" + form);
  const fs::path dir = root / id;
  fs::create_directories(dir);
  const fs::path toml = dir / (m.name + ".toml"), header = dir / (id + ".hpp"), driver = dir / "driver";
  {
    std::ofstream out(toml);
    out << m.toml;
  }
  std::printf("  %-10s k = %d, n = %3d: generating", m.name.c_str(), k, m.n_state);
  std::fflush(stdout);
  const std::string quadrature = "gauss:" + std::to_string(k);
  // --iteration auto: the header holds what every iteration needs; the driver selects one
  // at run time.
  const process_result gen = run_process(
      {TFEM_BENCH_TFEM, "gen", toml.string(), "--k", std::to_string(k), "--quadrature", quadrature, "--form", form,
       "--iteration", "auto", "-o", header.string()},
      true);
  row.gen_wall = gen.wall_seconds, row.gen_cpu = gen.cpu_seconds;
  if (gen.status != 0) {
    row.failure = "tfem gen failed: " + gen.output;
    std::printf(" FAILED\n%s\n", gen.output.c_str());
    return row;
  }
  std::printf(" %.1f s, compiling", gen.wall_seconds);
  std::fflush(stdout);
  const std::string src = TFEM_BENCH_SOURCE_DIR;
  const std::string ns = "tfem_generated::" + m.name + "_k" + std::to_string(k) + "_gauss_" + std::to_string(k) +
                         (form == "auto" ? "" : "_" + form);
  // The runner cache's flags (generator/cli/build_cache.cpp: -O3 -march=native
  // -ffp-contract=off, or -O2 with TFEM_PORTABLE=1), plus bench/ for iterations.hpp.
  std::vector<std::string> compile = {cxx(), "-std=c++17"};
  for (const auto& f : runner_optimisation_flags()) compile.push_back(f);
  compile.insert(compile.end(), {"-DNDEBUG", "-I", src + "/runtime", "-I", TFEM_BENCH_EIGEN_INCLUDE, "-I", src + "/bench",
                                 "-I", dir.string(), "-DTFEM_SCHEME_HEADER=\"" + id + ".hpp\"", "-DTFEM_SCHEME=" + ns + "::scheme",
                                 src + "/bench/scaling_driver.cpp", "-o", driver.string()});
  const process_result cc = run_process(compile, true);
  row.compile_wall = cc.wall_seconds, row.compile_cpu = cc.cpu_seconds;
  if (cc.status != 0) {
    row.failure = "compiling the driver failed";
    std::printf(" FAILED\n%s\n", cc.output.substr(0, 4000).c_str());
    return row;
  }
  row.built = true;
  std::printf(" %.1f s, running", cc.wall_seconds);
  std::fflush(stdout);
  char h[32], min_seconds[32];
  std::snprintf(h, sizeof h, "%.17g", m.h);
  std::snprintf(min_seconds, sizeof min_seconds, "%g", opt.min_seconds);
  std::vector<std::string> args = {driver.string(), h, std::to_string(row.steps), min_seconds,
                                   std::to_string(opt.repetitions)};
  for (const auto i : all_iterations) args.push_back(iteration_name(i));
  const process_result run = run_process(args, false);
  if (run.status != 0) {
    row.failure = "driver failed (status " + std::to_string(run.status) + ")";
    std::printf(" FAILED: %s\n", run.output.c_str());
    return row;
  }
  try {
    const auto j = nlohmann::json::parse(run.output);
    row.form = j.at("form").get<std::string>();
    row.n_unknowns = j.at("n_unknowns").get<int>();
    row.gradient_ns = j.at("gradient_ns").get<double>();
    for (const auto& r : j.at("runs")) {
      iteration_row ir;
      ir.iteration = r.at("iteration").get<std::string>();
      ir.available = r.at("available").get<bool>();
      ir.why_not = r.at("why_not").get<std::string>();
      if (ir.available) {
        ir.ok = r.at("ok").get<bool>();
        ir.message = r.at("message").get<std::string>();
        ir.iterations_per_step = r.at("iterations_per_step").get<double>();
        ir.sweeps_per_step = r.at("sweeps_per_step").get<double>();
        ir.evaluations_per_step = r.at("evaluations_per_step").get<double>();
        for (int i = 0; i < 4; ++i) ir.steps_by_kind[i] = r.at("steps_by_kind").at(i).get<double>();
        if (r.contains("ns_per_step")) ir.ns_per_step = r.at("ns_per_step").get<double>();
      }
      row.runs.push_back(ir);
    }
  } catch (const std::exception& e) {
    row.failure = std::string("cannot read the driver's output: ") + e.what();
    std::printf(" FAILED: %s\n", row.failure.c_str());
    return row;
  }
  std::printf(" %.1f s:", run.wall_seconds);
  for (const auto& r : row.runs) {
    if (!r.available) std::printf("  %s n/a", r.iteration.c_str());
    else if (!r.ok) std::printf("  %s FAILED", r.iteration.c_str());
    else std::printf("  %s %.0f ns", r.iteration.c_str(), r.ns_per_step);
  }
  std::printf("\n");
  std::fflush(stdout);
  return row;
}

// Least-squares slope of log y against log x.
double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 2) return NAN;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += std::log(x[i]), my += std::log(y[i]);
  mx /= double(n), my /= double(n);
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = std::log(x[i]) - mx;
    sxy += dx * (std::log(y[i]) - my);
    sxx += dx * dx;
  }
  return sxx > 0 ? sxy / sxx : NAN;
}

// Fixed-point cost against sweeps x k gradient evaluations.
double fixed_point_overhead(const model_row& r, const iteration_row& ir) {
  if (ir.iteration != "fixed-point" || !ir.ok || !(ir.sweeps_per_step > 0)) return NAN;
  return ir.ns_per_step / (ir.sweeps_per_step * r.k * r.gradient_ns);
}

const char* colour(const std::string& iteration) {
  if (iteration == "fixed-point") return "#e41a1c";
  if (iteration == "simplified-newton") return "#ff7f00";
  if (iteration == "newton") return "#377eb8";
  return "#4daf4a";
}

void write_plot(const std::vector<model_row>& rows, const std::string& dir, const std::string& base,
                const std::string& form) {
  std::ofstream gp(dir + "/" + base + ".gp");
  // Data blocks: ns/step per (family, iteration), k = 2; build times per family.
  std::vector<std::string> curves, titles, styles;
  int block = 0;
  for (const std::string family : {"fpu", "nbody"}) {
    for (const auto i : all_iterations) {
      std::ostringstream data;
      int points = 0;
      for (const auto& r : rows)
        if (r.model.family == family && r.k == 2)
          for (const auto& ir : r.runs)
            if (ir.iteration == iteration_name(i) && ir.ok && std::isfinite(ir.ns_per_step))
              data << r.model.n_state << " " << ir.ns_per_step << "\n", ++points;
      if (!points) continue;
      gp << "$s" << block << " << EOD\n" << data.str() << "EOD\n";
      curves.push_back("$s" + std::to_string(block++));
      titles.push_back(family + " " + iteration_name(i));
      styles.push_back(std::string("lw 2 pt ") + (family == "fpu" ? "7" : "5") + " dt " + (family == "fpu" ? "1" : "2") +
                       " lc rgb '" + colour(iteration_name(i)) + "'");
    }
  }
  std::vector<std::string> build_curves, build_titles, build_styles;
  for (const std::string family : {"fpu", "nbody"}) {
    std::ostringstream gen, comp;
    for (const auto& r : rows)
      if (r.model.family == family && r.k == 2 && r.built)
        gen << r.model.n_state << " " << r.gen_wall << "\n", comp << r.model.n_state << " " << r.compile_wall << "\n";
    gp << "$g_" << family << " << EOD\n" << gen.str() << "EOD\n$c_" << family << " << EOD\n" << comp.str() << "EOD\n";
    build_curves.push_back("$g_" + family), build_titles.push_back(family + " tfem gen");
    build_styles.push_back(std::string("lw 2 lc rgb '#984ea3' pt ") + (family == "fpu" ? "7 dt 1" : "5 dt 2"));
    build_curves.push_back("$c_" + family), build_titles.push_back(family + " compile (c++ " + joined(runner_optimisation_flags()) + ")");
    build_styles.push_back(std::string("lw 2 lc rgb '#a65628' pt ") + (family == "fpu" ? "7 dt 1" : "5 dt 2"));
  }
  gp << "set terminal pngcairo size 1400,600 font ',11'\n"
     << "set output '" << base << ".png'\n"
     << "set multiplot layout 1,2 title 'tfem bench --only scaling: cG(2) gauss:2, form " << form
     << ", FPU chain (h = 0.01) and N-body (h = 10 d)' noenhanced\n"
     << "set logscale xy\nset grid\nset key bottom right noenhanced\n"
     << "set xlabel 'state size n = 2 x degrees of freedom'\n"
     << "set ylabel 'CPU time per step [ns]'\nset title 'cost per step'\n";
  gp << "plot ";
  for (std::size_t i = 0; i < curves.size(); ++i)
    gp << (i ? ", \\\n     " : "") << curves[i] << " using 1:2 with linespoints title '" << titles[i] << "' " << styles[i];
  gp << "\nset ylabel 'wall time [s]'\nset title 'generation and compilation'\n";
  gp << "plot ";
  for (std::size_t i = 0; i < build_curves.size(); ++i)
    gp << (i ? ", \\\n     " : "") << build_curves[i] << " using 1:2 with linespoints title '" << build_titles[i] << "' "
       << build_styles[i];
  gp << "\nunset multiplot\n";
  gp.close();
  const std::string command = "cd '" + dir + "' && gnuplot " + base + ".gp 2>/dev/null";
  if (std::system(command.c_str()) != 0)
    std::fprintf(stderr, "tfem_bench: gnuplot failed on %s/%s.gp (the script is there)\n", dir.c_str(), base.c_str());
}

void write_outputs(const std::vector<model_row>& rows, const sweep_options& opt, const std::string& dir,
                   const std::string& base, const std::string& form, bool print) {
  std::ofstream csv(dir + "/" + base + ".csv");
  csv << "family,model,size,n_state,k,form,n_unknowns,h,steps,gen_wall_s,gen_cpu_s,compile_wall_s,compile_cpu_s,"
         "gradient_ns,iteration,available,ok,ns_per_step,sweeps_per_step,iterations_per_step,evaluations_per_step,"
         "steps_fixed_point,steps_simplified_newton,steps_newton,fixed_point_over_sweeps_k_gradient\n";
  char line[1024];
  for (const auto& r : rows) {
    if (!r.built) {
      std::snprintf(line, sizeof line, "%s,%s,%d,%d,%d,,,%g,%ld,%.3f,%.3f,%.3f,%.3f,,,0,0,,,,,,,,\n", r.model.family.c_str(),
                    r.model.name.c_str(), r.model.size, r.model.n_state, r.k, r.model.h, r.steps, r.gen_wall, r.gen_cpu,
                    r.compile_wall, r.compile_cpu);
      csv << line;
      continue;
    }
    for (const auto& ir : r.runs) {
      std::snprintf(line, sizeof line,
                    "%s,%s,%d,%d,%d,%s,%d,%g,%ld,%.3f,%.3f,%.3f,%.3f,%.2f,%s,%d,%d,%.1f,%.3f,%.3f,%.3f,%g,%g,%g,%.3f\n",
                    r.model.family.c_str(), r.model.name.c_str(), r.model.size, r.model.n_state, r.k, r.form.c_str(),
                    r.n_unknowns, r.model.h, r.steps, r.gen_wall, r.gen_cpu, r.compile_wall, r.compile_cpu, r.gradient_ns,
                    ir.iteration.c_str(), ir.available ? 1 : 0, ir.ok ? 1 : 0, ir.ns_per_step, ir.sweeps_per_step,
                    ir.iterations_per_step, ir.evaluations_per_step, ir.steps_by_kind[1], ir.steps_by_kind[2],
                    ir.steps_by_kind[3], fixed_point_overhead(r, ir));
      csv << line;
    }
  }

  std::ofstream md(dir + "/" + base + ".md");
  md << "# Cost against system size" << (form == "auto" ? "" : " (" + form + " form)") << "\n\n"
        "Command (from the repository root, after `cmake --build build --target tfem tfem_bench`):\n\n"
        "```sh\nbuild/generator/tfem bench --only scaling"
     << (opt.quick ? " --quick" : "") << (form == "auto" ? "" : " --form " + form)
     << " --out docs/bench\n```\n\n"
        "For each model the benchmark writes the TOML file (bench/scaling_models.cpp), runs\n"
        "`tfem gen --k K --quadrature gauss:K --form "
     << form
     << " --iteration auto`, compiles bench/scaling_driver.cpp against the header\n"
        "with the runner cache's flags (`c++ -std=c++17 " << joined(runner_optimisation_flags()) << " -DNDEBUG`, "
     << cxx()
     << "), and runs it: for each iteration\n"
        "`integrate_n_steps` with an empty observer from the model's initial state, process CPU time, best\n"
        "of "
     << opt.repetitions << " repetitions of at least " << opt.min_seconds
     << " s. FPU: the chain of models/fpu.toml with m stiff springs\n"
        "(omega = 50, 2m masses), h = 0.01. N-body: 3D gravitation, h = 10 days; 6 bodies are the outer\n"
        "solar system of models/solar_system.toml, 3 its Sun, Jupiter and Saturn, 10 and 20 a unit central\n"
        "mass with near-circular planets (bench/scaling_models.hpp). n is the state size 2 x degrees of\n"
        "freedom. gen and compile are wall times of the two child processes on the shared 2-core machine.\n"
        "grad: one gradient evaluation (dV/dq) alone; fp / (sweeps k grad): fixed-point time per step over\n"
        "sweeps x k x grad (target <= 1.3).\n\n";
  md << "| model | k | n | unknowns | steps | gen [s] (CPU) | compile [s] (CPU) | grad [ns] |";
  for (const auto i : all_iterations) md << " " << iteration_name(i) << " ns/step (sweeps, solves) |";
  md << " fp / (sweeps k grad) |\n| --- | --- | --- | --- | --- | --- | --- | --- |";
  for (std::size_t i = 0; i < std::size(all_iterations); ++i) md << " --- |";
  md << " --- |\n";
  for (const auto& r : rows) {
    std::snprintf(line, sizeof line, "| %s | %d | %d | %d | %ld | %.1f (%.1f) | %.1f (%.1f) | %.1f |", r.model.name.c_str(),
                  r.k, r.model.n_state, r.n_unknowns, r.steps, r.gen_wall, r.gen_cpu, r.compile_wall, r.compile_cpu,
                  r.gradient_ns);
    md << line;
    if (!r.built) {
      md << " " << r.failure.substr(0, 120) << " |";
      for (std::size_t i = 1; i < std::size(all_iterations); ++i) md << " |";
      md << " |\n";
      continue;
    }
    double overhead = NAN;
    for (const auto i : all_iterations) {
      const iteration_row* ir = nullptr;
      for (const auto& x : r.runs)
        if (x.iteration == iteration_name(i)) ir = &x;
      if (!ir || !ir->available) md << " n/a" << (ir && ir->why_not == "not supported by this header" ? " (header)" : "") << " |";
      else if (!ir->ok) md << " FAILED: " << ir->message << " |";
      else {
        std::snprintf(line, sizeof line, " %.0f (%.2f, %.2f) |", ir->ns_per_step, ir->sweeps_per_step,
                      ir->iterations_per_step);
        md << line;
        if (i == iteration::fixed_point) overhead = fixed_point_overhead(r, *ir);
      }
    }
    if (std::isfinite(overhead)) std::snprintf(line, sizeof line, " %.2f |\n", overhead);
    else std::snprintf(line, sizeof line, " |\n");
    md << line;
  }
  md << "\nn/a: the runtime measured has no such iteration; n/a (header): the generated header does not\n"
        "support it (the fixed point of the eliminated form needs the header's fixed_point_map).\n"
        "The iteration counts are per step: "
        "fixed-point sweeps and linear solves (Newton or simplified-Newton iterations).\n";

  // Exponents: ns/step ~ n^p per family and iteration (k = 2), and of gen + compile.
  md << "\n## Fitted exponents (least squares on log-log, k = 2)\n\n"
        "| family | quantity | exponent p (cost ~ n^p) | sizes n |\n| --- | --- | --- | --- |\n";
  if (print) std::printf("\nexponents (cost ~ n^p, k = 2):\n");
  for (const std::string family : {"fpu", "nbody"}) {
    auto emit = [&](const std::string& what, const std::vector<double>& x, const std::vector<double>& y) {
      std::string sizes;
      for (double v : x) sizes += (sizes.empty() ? "" : ", ") + std::to_string(int(v));
      const double p = loglog_slope(x, y);
      std::snprintf(line, sizeof line, "| %s | %s | %.2f | %s |\n", family.c_str(), what.c_str(), p, sizes.c_str());
      md << line;
      if (print) std::printf("  %-6s %-32s p = %5.2f  (n = %s)\n", family.c_str(), what.c_str(), p, sizes.c_str());
    };
    for (const auto i : all_iterations) {
      std::vector<double> x, y;
      for (const auto& r : rows)
        if (r.model.family == family && r.k == 2)
          for (const auto& ir : r.runs)
            if (ir.iteration == iteration_name(i) && ir.ok && std::isfinite(ir.ns_per_step))
              x.push_back(r.model.n_state), y.push_back(ir.ns_per_step);
      if (x.size() >= 2) emit(std::string("ns/step, ") + iteration_name(i), x, y);
    }
    std::vector<double> x, y, yg, xg;
    for (const auto& r : rows)
      if (r.model.family == family && r.k == 2 && r.built) {
        x.push_back(r.model.n_state), y.push_back(r.gen_wall + r.compile_wall);
        xg.push_back(r.model.n_state), yg.push_back(r.gradient_ns);
      }
    if (x.size() >= 2) emit("gen + compile wall time", x, y);
    if (xg.size() >= 2) emit("one gradient evaluation", xg, yg);
  }

  // Targets.
  md << "\n## Targets\n\n";
  for (const auto& r : rows) {
    if (r.model.name == "nbody_6" && r.k == 3)
      md << "- outer solar system, k = 3: generation + compilation " << r.gen_wall + r.compile_wall
         << " s (target < 30 s): " << (r.gen_wall + r.compile_wall < 30 ? "met" : "NOT met") << "\n";
    if (r.model.name == "nbody_20" && r.k == 2)
      md << "- 20 bodies, k = 2: generation + compilation " << r.gen_wall + r.compile_wall
         << " s (target < 60 s): " << (r.gen_wall + r.compile_wall < 60 ? "met" : "NOT met") << "\n";
  }
  int within = 0, checked = 0;
  double worst = 0.0;
  for (const auto& r : rows)
    for (const auto& ir : r.runs) {
      const double o = fixed_point_overhead(r, ir);
      if (!std::isfinite(o)) continue;
      ++checked, within += o <= 1.3;
      worst = std::fmax(worst, o);
    }
  if (checked)
    md << "- fixed point within 1.3 x (sweeps x k x one gradient evaluation): " << within << " of " << checked
       << " models (largest ratio " << worst << ")\n";
  else
    md << "- fixed point within 1.3 x (sweeps x k x one gradient evaluation): not measured (no fixed point in this "
          "runtime)\n";
  md << "\n![cost per step and build time against n](" << base << ".png)\n";
}

}  // namespace

int run_scaling(const sweep_options& opt, const std::string& dir, const std::string& form) {
  const fs::path root = fs::path(dir) / "scaling";
  fs::create_directories(root);
  const std::string base = form == "auto" ? "scaling" : "scaling_" + form;
  std::vector<std::pair<scaling_model, int>> plan;
  const std::vector<int> fpu_sizes = opt.quick ? std::vector<int>{1, 2, 4} : std::vector<int>{1, 2, 4, 8, 16, 32, 64};
  const std::vector<int> nbody_sizes = opt.quick ? std::vector<int>{3, 6} : std::vector<int>{3, 6, 10, 20};
  const int max_n = form == "full" ? 64 : 1 << 30;
  for (int m : fpu_sizes)
    if (fpu_model(m).n_state <= max_n) plan.emplace_back(fpu_model(m), 2);
  for (int n : nbody_sizes)
    if (nbody_model(n).n_state <= max_n) plan.emplace_back(nbody_model(n), 2);
  if (!opt.quick) plan.emplace_back(nbody_model(6), 3);  // the outer solar system at k = 3: the build-time target
  std::printf("== scaling (form %s): %zu models, iterations%s\n", form.c_str(), plan.size(),
              runtime_has_iterations ? " fixed-point, simplified-newton, newton, auto"
                                     : ": newton only (this runtime has no iteration_kind)");
  std::vector<model_row> rows;
  for (const auto& [model, k] : plan) {
    rows.push_back(measure(model, k, form, opt, root));
    write_outputs(rows, opt, dir, base, form, false);  // partial results survive
  }
  write_outputs(rows, opt, dir, base, form, true);
  write_plot(rows, dir, base, form);
  bool all = true;
  for (const auto& r : rows) all = all && r.built;
  return all ? 0 : 1;
}

}  // namespace bench
