// 3. Round-off: Brouwer's law. The energy-exact cG(1) scheme conserves the pendulum's H
// exactly in exact arithmetic, so over 1e7 steps all that is left of |H_n - H_0| is
// accumulated rounding. Rounding errors that are independent and unbiased add up like a
// random walk, |H_n - H_0| ~ sqrt(n) (Brouwer 1937); a systematic part grows like n.
// The state update z + d rounds at eps |z| per step, far above the rounding of d itself
// (eps |d|, d = O(h)); the compensation (cg_stepper's default) removes that part. For (26)
// the stepper also refines d in long double, which removes the eps |d| part as well (with
// set_compensated_summation(false) only the refined end value's rounding to z is left).
// H is evaluated in long double at z - compensation(), the state the stepper actually
// tracks, so that the evaluation itself (and the double z) adds no floor of its own.
#include <cmath>
#include <cstdio>
#include <fstream>

#include "output.hpp"
#include "run.hpp"
#include "stress.hpp"
#include "stress_pendulum_k1_exact.hpp"
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>

namespace tfem_stress {
namespace {

using scheme = tfem_generated::pendulum_k1_exact::scheme;
using stepper_type = tfem::cg_stepper<scheme>;

struct growth {
  std::vector<double> abs_dH;       // |H_n - H_0| at the sample n
  std::vector<double> running_max;  // max over m <= n of |H_m - H_0|
  tfem::integrate_result result;
  double seconds = 0.0;
};

// Log-spaced step counts, 10 per decade, 1 .. n_max (distinct integers).
std::vector<std::size_t> sample_points(std::size_t n_max) {
  std::vector<std::size_t> n;
  for (int i = 0;; ++i) {
    const auto m = static_cast<std::size_t>(std::llround(std::pow(10.0, i / 10.0)));
    if (m > n_max) break;
    if (n.empty() || m > n.back()) n.push_back(m);
  }
  if (n.back() != n_max) n.push_back(n_max);
  return n;
}

growth run(bool compensated, double h, const std::vector<std::size_t>& samples) {
  stepper_type stepper;
  stepper.set_compensated_summation(compensated);
  stepper_type::state_type z;
  scheme::initial_state(stepper.parameters(), z.data());
  long double z0[2] = {z[0], z[1]};
  const long double H0 = scheme::hamiltonian<long double>(stepper.parameters(), z0);
  growth g;
  std::size_t n = 0, next = 0;
  double running = 0.0;
  auto observe = [&](const stepper_type::state_type& zn, double) {
    long double zl[2];
    for (int i = 0; i < 2; ++i) zl[i] = (long double)zn[i] - (long double)stepper.compensation()[i];
    const double dH = double(std::fabs(scheme::hamiltonian<long double>(stepper.parameters(), zl) - H0));
    running = std::fmax(running, dH);
    if (next < samples.size() && n == samples[next]) {
      g.abs_dH.push_back(dH);
      g.running_max.push_back(running);
      ++next;
    }
    ++n;
  };
  const double start = now_seconds();
  g.result = tfem::integrate_n_steps(stepper, z, 0.0, h, samples.back(), observe);
  g.seconds = seconds_since(start);
  return g;
}

// Fit of the running maximum over n >= 100 (before that the error is a few roundings,
// not yet a walk).
double exponent(const std::vector<std::size_t>& samples, const std::vector<double>& y) {
  std::vector<double> x, v;
  for (std::size_t i = 0; i < samples.size() && i < y.size(); ++i)
    if (samples[i] >= 100) {
      x.push_back(double(samples[i]));
      v.push_back(y[i]);
    }
  return loglog_slope(x, v);
}

}  // namespace

section brouwer(const settings& s) {
  const double h = 0.01;
  const std::size_t n_max = s.quick ? 1000000 : 10000000;
  const auto samples = sample_points(n_max);
  const growth with = run(true, h, samples);
  const growth without = run(false, h, samples);

  {
    csv_table csv(s.out + "/brouwer.csv", {"n", "abs_dH_compensated", "running_max_compensated", "abs_dH_plain",
                                           "running_max_plain"});
    for (std::size_t i = 0; i < with.abs_dH.size() && i < without.abs_dH.size(); ++i)
      csv.row({csv_table::cell((long long)samples[i]), csv_table::cell(with.abs_dH[i]),
               csv_table::cell(with.running_max[i]), csv_table::cell(without.abs_dH[i]),
               csv_table::cell(without.running_max[i])});
  }
  const double p_with = exponent(samples, with.running_max), p_without = exponent(samples, without.running_max);
  const double p_with_raw = exponent(samples, with.abs_dH), p_without_raw = exponent(samples, without.abs_dH);

  // Both curves on log-log axes, with a sqrt(n) line through the compensated end point.
  const std::string gp = s.out + "/brouwer.gp";
  {
    std::ofstream out(gp);
    out << "set terminal pngcairo size 900,600\n"
        << "set output '" << s.out << "/brouwer.png'\n"
        << "set datafile separator ','\n"
        << "set logscale xy\nset format y '10^{%L}'\nset format x '10^{%L}'\n"
        << "set xlabel 'steps n'\nset ylabel '|H_n - H_0|'\nset key top left\nset grid\n"
        << "set title \"Brouwer's law: pendulum, cG(1) exact, h = " << h << "\"\n"
        << format("plot '%s/brouwer.csv' using 1:($2 > 0 ? $2 : NaN) with linespoints pt 7 ps 0.5 "
                  "title 'compensated (fit %.2f)', \\\n",
                  s.out.c_str(), p_with)
        << format("     '' using 1:($4 > 0 ? $4 : NaN) with linespoints pt 5 ps 0.5 title 'plain summation (fit %.2f)', \\\n",
                  p_without)
        << format("     %.6g*sqrt(x) with lines dt 2 lc rgb 'gray' title 'sqrt(n)'\n",
                  with.running_max.back() / std::sqrt(double(n_max)));
  }
  const bool plotted = run_gnuplot(gp);

  section out;
  out.title = "3. Round-off: Brouwer's law (pendulum, cG(1) exact, h = 0.01)";
  out.setup = format(
      "%zu steps, |H_n - H_0| (H in long double at z - compensation) at %zu log-spaced n; exponents fitted by "
      "least squares in log-log over n >= 100 on the running maximum (and, in brackets, on the raw samples). "
      "Data: brouwer.csv, plot: brouwer.png%s.",
      n_max, samples.size(), plotted ? "" : " (gnuplot FAILED)");
  auto line = [&](const char* what, const growth& g, double p, double p_raw) {
    if (!g.result.ok()) return format("%s: FAILED: %s", what, g.result.message().c_str());
    return format("%s: |H_n - H_0| = %.2e at n = %zu (max %.2e), growth exponent %.3f (%.3f), %s, "
                  "%.1f s",
                  what, g.abs_dH.back(), n_max, g.running_max.back(), p, p_raw,
                  per_step_text(g.result).c_str(), g.seconds);
  };
  out.lines.push_back(line("compensated summation (default)", with, p_with, p_with_raw));
  out.lines.push_back(line("plain summation (set_compensated_summation(false))", without, p_without, p_without_raw));
  return out;
}

}  // namespace tfem_stress
