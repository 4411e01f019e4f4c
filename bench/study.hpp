// The vocabulary of the work-precision study: a test case (problem + end time), one run
// of a method, the row it becomes in work_precision.csv, and the sweep settings.
#pragma once
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace bench {

enum class problem_kind { pendulum, double_pendulum, kepler, solar_system, pleiades };

// How the reference end state is obtained: rkf78 in quad precision (reference.cpp), or, for
// Kepler, the exact solution through Kepler's equation in quad precision (which needs no
// integration: e = 0.99 over 100 periods would take rkf78 millions of quad steps).
enum class reference_method { rkf78_quad, kepler_equation };

struct test_case {
  std::string name;  // e.g. "double_pendulum_T15", the `problem` column and the PNG name
  problem_kind kind;
  double T;
  // Tolerance of the quad-precision reference run kept (reference.cpp checks it against a
  // run at 1000x that): 1e-27 is cheap on the small problems; the solar system over 1e5
  // days needs a looser one to stay within minutes.
  double reference_tolerance = 1e-27;
  reference_method reference = reference_method::rkf78_quad;
  double eccentricity = 0.6;  // Kepler only: the orbit's e (the model's parameter e)
  // The group of extreme cases for step size control (`--only adaptive`): tfem runs with
  // integrate_adaptive over a tolerance sweep, the peers are odeint's controlled steppers.
  bool adaptive = false;
  // The energy-exact group (`--only energy-exact`): only tfem's schemes that keep H to
  // round-off, against the odeint peers.
  bool energy_exact = false;
};

// What one integration produced; energy_error is only filled when asked for (it costs an
// evaluation of H per step, which the timed runs must not pay).
struct run_outcome {
  bool ok = true;
  std::string failure;  // why not ok
  std::vector<double> z_end;
  double energy_error = 0.0;  // max_n |H_n - H_0| over the steps taken
  long steps = 0;
  long newton_iterations = 0;  // Newton iterations of implicit methods, 0 for explicit ones
  // tfem only: fixed-point sweeps, and the steps each iteration solved (the default
  // iteration `auto` picks per step: fixed point, simplified Newton or Newton).
  long fixed_point_sweeps = 0;
  long steps_fixed_point = 0, steps_simplified_newton = 0, steps_newton = 0;
  // Step size control (tfem's integrate_adaptive): steps rejected, smallest and largest
  // accepted step; NaN where a method does not report them.
  long rejected = 0;
  double h_min = NAN, h_max = NAN;
};

// One point of a method's work-precision curve, not yet run: `run(monitor_energy)`.
struct task {
  std::string method;   // curve name, e.g. "tfem cG(3) gauss:3", "odeint dopri5"
  std::string setting;  // e.g. "h=0.01" or "tol=1e-08"
  bool is_tfem = false;
  std::function<run_outcome(bool monitor_energy)> run;
};

struct record {
  std::string problem, method, setting;
  bool is_tfem = false;
  double error = 0.0, energy_error = 0.0, cpu_seconds = 0.0;
  long steps = 0, newton_iterations = 0;
  long fixed_point_sweeps = 0, steps_fixed_point = 0, steps_simplified_newton = 0, steps_newton = 0;
  long rejected = 0;
  double h_min = NAN, h_max = NAN;
};

struct sweep_options {
  bool quick = false;
  int repetitions = 3;        // best of this many timings
  double min_seconds = 0.2;   // each timing repeats the integration for at least this long
};

// Geometric sequence of step counts n_min * ratio^i up to n_max, as step sizes T / n
// (whole steps, so every fixed-step method ends exactly on T).
std::vector<long> step_counts(long n_min, long n_max, double ratio);

// Geometric sequence of step sizes from `largest` down to `smallest`, divided by `ratio` each
// time (first steps of time-symmetric runs).
std::vector<double> geometric(double largest, double smallest, double ratio);

// Tolerances 10^-from .. 10^-to, every `stride`-th exponent.
std::vector<double> tolerances(int from, int to, int stride);

}  // namespace bench
