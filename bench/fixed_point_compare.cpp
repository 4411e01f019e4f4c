// Generated fixed point vs hand-written fixed point (fixed_point_compare.hpp). Both legs
// start from the model's initial state, take the same number of steps of the same h, and
// are timed alternately (best of the repetitions, timing.hpp), so that a busy moment of the
// shared machine hits both. Sweeps per step are counted by both; the final states must
// agree to the iteration's round-off (times the steps taken).
#include "fixed_point_compare.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <tfem/cg_stepper.hpp>

#include "handwritten_fixed_point.hpp"
#include "iterations.hpp"
#include "timing.hpp"
#include "wp_pendulum_k2_gauss_2.hpp"
#include "wp_pendulum_k2_gauss_2_eliminated.hpp"
#include "wp_pendulum_natural_k2_gauss_2.hpp"
#include "wp_solar_system_k2_gauss_2.hpp"
#include "wp_solar_system_k2_gauss_2_full.hpp"

namespace bench {
namespace {

// The step size as a value the optimiser cannot see through (as in handwritten_compare.cpp).
inline double opaque(double x) {
  asm volatile("" : "+x"(x));
  return x;
}

struct leg {
  double seconds = INFINITY;
  long sweeps = 0, iterations = 0;
  std::vector<double> q, p;
  bool ok = true;
};

template <class Scheme>
void run_generated(double h_known, long n, const tfem::newton_options& options, leg& out) {
  const double h = opaque(h_known);
  tfem::cg_stepper<Scheme> stepper(typename Scheme::parameters{}, options);
  typename tfem::cg_stepper<Scheme>::state_type z;
  Scheme::initial_state(stepper.parameters(), z.data());
  long sweeps = 0, iterations = 0;
  bool ok = true;
  for (long i = 0; i < n; ++i) {
    const auto r = stepper.do_step(z, double(i) * h, h);
    ok = ok && r.status == tfem::newton_status::converged;
    sweeps += sweeps_of(r);
    iterations += r.iterations;
  }
  out.ok = ok, out.sweeps = sweeps, out.iterations = iterations;
  out.q.assign(z.data(), z.data() + Scheme::ndof);
  out.p.assign(z.data() + Scheme::ndof, z.data() + 2 * Scheme::ndof);
}

template <class Problem>
void run_hand(double h_known, long n, bool runtime_rule, leg& out) {
  const double h = opaque(h_known);
  hand_fixed_point_gauss<Problem, 2> stepper;
  stepper.runtime_rule = runtime_rule;
  constexpr int nd = Problem::ndof;
  double q[nd], v[nd];
  stepper.problem().initial(q, v);
  long sweeps = 0;
  bool ok = true;
  for (long i = 0; i < n; ++i) {
    const auto r = stepper.do_step(q, v, h);
    ok = ok && r.converged;
    sweeps += r.sweeps;
  }
  out.ok = ok, out.sweeps = sweeps;
  out.q.assign(q, q + nd);
  out.p.resize(nd);
  for (int a = 0; a < nd; ++a) out.p[a] = stepper.problem().mass(a) * v[a];
}

double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::fmax(m, std::fabs(a[i] - b[i]));
  return std::isfinite(m) ? m : INFINITY;
}

template <class Scheme, class Problem>
fixed_point_row compare(const char* problem, double h, long n, const sweep_options& opt, bool runtime_rule = false) {
  tfem::newton_options options;
  fixed_point_row row;
  row.problem = problem;
  row.generated = std::string("cG(2) gauss:2, ") + Scheme::form;
  row.h = h;
  row.steps = n;
  row.hand_rule = runtime_rule ? "tfem's" : "GNI_IRK2's";
  if (!select_iteration(options, iteration::fixed_point)) {
    row.iteration = "newton (no fixed point in this runtime)";
  } else if (!stepper_supports<tfem::cg_stepper<Scheme>>(iteration::fixed_point)) {
    select_iteration(options, iteration::newton);
    row.iteration = "newton (no fixed point for this header)";
  } else {
    row.iteration = "fixed-point";
  }
  leg gen, hand;
  // A first, untimed run of each gives the counts and the final states; then the timings,
  // alternating.
  run_generated<Scheme>(h, n, options, gen);
  run_hand<Problem>(h, n, runtime_rule, hand);
  for (int r = 0; r < opt.repetitions; ++r) {
    leg scratch;
    gen.seconds = std::fmin(gen.seconds, cpu_seconds_per_run([&] { run_generated<Scheme>(h, n, options, scratch); }, 1,
                                                             opt.min_seconds));
    hand.seconds =
        std::fmin(hand.seconds, cpu_seconds_per_run([&] { run_hand<Problem>(h, n, runtime_rule, scratch); }, 1, opt.min_seconds));
  }
  row.generated_ns_per_step = 1e9 * gen.seconds / double(n);
  row.hand_ns_per_step = 1e9 * hand.seconds / double(n);
  row.generated_sweeps_per_step = double(gen.sweeps) / double(n);
  row.generated_iterations_per_step = double(gen.iterations) / double(n);
  row.hand_sweeps_per_step = double(hand.sweeps) / double(n);
  row.max_q_difference = max_abs_difference(gen.q, hand.q);
  row.max_p_difference = max_abs_difference(gen.p, hand.p);
  row.generated_ok = gen.ok;
  row.hand_ok = hand.ok;
  return row;
}

void write_markdown(const std::vector<fixed_point_row>& rows, const sweep_options& opt, const std::string& path) {
  std::ofstream md(path);
  md << "# Fixed point: generated against hand-written\n\n"
        "Command (from the repository root, after `cmake --build build --target tfem_bench`):\n\n"
        "```sh\nbuild/generator/tfem bench --only fixed-point"
     << (opt.quick ? " --quick" : "")
     << " --out docs/bench\n```\n\n"
        "Both legs integrate the same problem with the 2-stage Gauss method at the same h for the\n"
        "same number of steps, in one program and one run, timed alternately (process CPU time, best of "
     << opt.repetitions
     << "\nrepetitions of at least " << opt.min_seconds
     << " s each). *generated*: `tfem::cg_stepper` on the header that `tfem gen` writes\n"
        "for cG(2) gauss:2 (Runge-Kutta collocation, = Gauss-Legendre), iteration `fixed-point`;\n"
        "*hand-written*: bench/handwritten_fixed_point.hpp, the algorithm of Hairer's GNI_IRK2 for\n"
        "q'' = f(q) (velocity stages eliminated, start from the previous step's collocation\n"
        "polynomial, sweeps until the increment is at round-off or stops decreasing, compensated\n"
        "summation). `pendulum` is models/pendulum.toml (Hamiltonian form, H = T(p) + V(q): the\n"
        "generated fixed point sweeps the stages of (q, p) Gauss-Seidel style, the p stages from the\n"
        "q stages, then the q stages from the new p stages); `pendulum_natural` the same H as a\n"
        "natural system (models/pendulum_natural.toml: the generated stepper eliminates the momenta,\n"
        "as the hand-written one does; its map is prepared once per step); `pendulum --form eliminated`\n"
        "models/pendulum.toml eliminated on request (the generator recognises H = 1/2 p' K p + V(q)\n"
        "with K constant as a natural system, M = K^-1); `solar_system`\n"
        "models/solar_system.toml (18 coordinates), generated in the eliminated form (the default)\n"
        "and with `--form full` (a natural system: Jacobi-style sweeps of (q, p)).\n"
        "ratio = generated / hand-written ns per step; per sweep = the same per fixed-point sweep.\n"
        "|dq|, |dp|: max-norm difference of the final states (p = M v for the hand-written one).\n"
        "*stop*: the hand-written leg's stopping rule, GNI_IRK2's (floor eps max(1, |q_0|)) or\n"
        "tfem's (floor 4 eps |Z|, the runtime's detail::reached_roundoff), for equal sweeps.\n\n"
        "| problem | generated | iteration | h | steps | generated ns/step | sweeps/step | hand-written stop | hand-written ns/step | sweeps/step | ratio | ratio per sweep | \\|dq\\| | \\|dp\\| |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  char line[768];
  for (const auto& r : rows) {
    const double ratio = r.generated_ns_per_step / r.hand_ns_per_step;
    const double per_sweep = r.generated_sweeps_per_step > 0 && r.hand_sweeps_per_step > 0
                                 ? ratio * r.hand_sweeps_per_step / r.generated_sweeps_per_step
                                 : NAN;
    std::snprintf(line, sizeof line, "| %s | %s | %s%s | %g | %ld | %.1f | %.2f | %s | %.1f | %.2f | %.2f | %.2f | %.1e | %.1e |\n",
                  r.problem.c_str(), r.generated.c_str(), r.iteration.c_str(),
                  r.generated_ok && r.hand_ok ? "" : " (a step FAILED)", r.h, r.steps, r.generated_ns_per_step,
                  r.generated_sweeps_per_step, r.hand_rule.c_str(), r.hand_ns_per_step, r.hand_sweeps_per_step, ratio, per_sweep,
                  r.max_q_difference, r.max_p_difference);
    md << line;
  }
}

}  // namespace

std::vector<fixed_point_row> compare_fixed_point(const sweep_options& opt, const std::string& dir) {
  using pendulum_full = tfem_generated::pendulum_k2_gauss_2::scheme;
  using pendulum_eliminated = tfem_generated::pendulum_natural_k2_gauss_2::scheme;
  using pendulum_hamiltonian_eliminated = tfem_generated::pendulum_k2_gauss_2_eliminated::scheme;
  using solar = tfem_generated::solar_system_k2_gauss_2::scheme;
  using solar_full = tfem_generated::solar_system_k2_gauss_2_full::scheme;
  static_assert(solar::ndof == solar_system_q::ndof, "same solar system");
  const long pendulum_steps = opt.quick ? 500 : 2000;
  const long solar_steps = opt.quick ? 2000 : 20000;  // h = 10 days: 548 years
  std::vector<fixed_point_row> rows;
  for (const double h : {0.01, 0.1, 0.4}) {
    rows.push_back(compare<pendulum_full, pendulum_q>("pendulum", h, pendulum_steps, opt));
    rows.push_back(compare<pendulum_eliminated, pendulum_q>("pendulum_natural", h, pendulum_steps, opt));
    rows.push_back(compare<pendulum_hamiltonian_eliminated, pendulum_q>("pendulum --form eliminated", h, pendulum_steps, opt));
  }
  // At equal sweeps: the hand-written leg with the runtime's stopping rule.
  for (const double h : {0.01, 0.1, 0.4}) {
    rows.push_back(compare<pendulum_full, pendulum_q>("pendulum", h, pendulum_steps, opt, true));
    rows.push_back(compare<pendulum_hamiltonian_eliminated, pendulum_q>("pendulum --form eliminated", h, pendulum_steps, opt, true));
  }
  rows.push_back(compare<solar, solar_system_q>("solar_system", 10.0, solar_steps, opt));
  rows.push_back(compare<solar_full, solar_system_q>("solar_system", 10.0, solar_steps, opt));
  // The same at equal sweeps: the hand-written leg with the runtime's stopping rule.
  rows.push_back(compare<solar, solar_system_q>("solar_system", 10.0, solar_steps, opt, true));
  rows.push_back(compare<solar_full, solar_system_q>("solar_system", 10.0, solar_steps, opt, true));

  std::ofstream csv(dir + "/fixed_point.csv");
  csv << "problem,generated,iteration,h,steps,generated_ns_per_step,generated_sweeps_per_step,"
         "generated_iterations_per_step,handwritten_rule,handwritten_ns_per_step,handwritten_sweeps_per_step,ratio,"
         "max_q_difference,max_p_difference,ok\n";
  std::printf("\nfixed point: generated cG(2) gauss:2 vs hand-written GNI_IRK2-style Gauss 2, equal h:\n");
  for (const auto& r : rows) {
    const double ratio = r.generated_ns_per_step / r.hand_ns_per_step;
    const bool ok = r.generated_ok && r.hand_ok;
    char line[768];
    std::snprintf(line, sizeof line, "%s,\"%s\",%s,%g,%ld,%.1f,%.3f,%.3f,%s,%.1f,%.3f,%.3f,%.2e,%.2e,%d\n", r.problem.c_str(),
                  r.generated.c_str(), r.iteration.c_str(), r.h, r.steps, r.generated_ns_per_step,
                  r.generated_sweeps_per_step, r.generated_iterations_per_step, r.hand_rule.c_str(), r.hand_ns_per_step,
                  r.hand_sweeps_per_step, ratio, r.max_q_difference, r.max_p_difference, ok ? 1 : 0);
    csv << line;
    std::printf("  %-16s %-24s h %-5g %6ld steps  generated %8.1f ns/step (%5.2f sweeps, %4.2f solves)  "
                "hand-written (%s stop) %8.1f ns/step (%5.2f sweeps)  ratio %.2f  |dq| %.1e |dp| %.1e%s\n",
                r.problem.c_str(), r.generated.c_str(), r.h, r.steps, r.generated_ns_per_step,
                r.generated_sweeps_per_step, r.generated_iterations_per_step, r.hand_rule.c_str(), r.hand_ns_per_step,
                r.hand_sweeps_per_step, ratio, r.max_q_difference, r.max_p_difference, ok ? "" : "  (a step FAILED)");
    std::fflush(stdout);
  }
  write_markdown(rows, opt, dir + "/fixed_point.md");
  return rows;
}

}  // namespace bench
