// Generated vs hand-written, per step: the same scheme, h, number of steps and start,
// timed as the work-precision runs are (timing.hpp). Also checks that both solved the
// same equations (end states agree to the Newton tolerance) with the same number of
// Newton iterations, so the ratio is the cost of the code and not of the algorithm.
#include "handwritten_compare.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <tfem/cg_stepper.hpp>

#include "handwritten.hpp"
#include "timing.hpp"
#include "wp_double_pendulum_k1_midpoint.hpp"
#include "wp_double_pendulum_k2_gauss_2.hpp"

namespace bench {
namespace {

struct leg {
  double seconds = 0.0;
  long iterations = 0;
  dp_state z_end;
  bool ok = true;
};

template <class Scheme>
leg run_generated(double h, long n, const sweep_options& opt) {
  leg out;
  auto once = [&] {
    tfem::cg_stepper<Scheme> stepper;
    dp_state z;
    Scheme::initial_state(stepper.parameters(), z.data());
    out.iterations = 0;
    for (long i = 0; i < n; ++i) {
      const auto r = stepper.do_step(z, double(i) * h, h);
      out.ok = out.ok && r.status == tfem::newton_status::converged;
      out.iterations += r.iterations;
    }
    out.z_end = z;
  };
  out.seconds = cpu_seconds_per_run(once, opt.repetitions, opt.min_seconds);
  return out;
}

template <class Hand>
leg run_hand(double h, long n, const sweep_options& opt) {
  leg out;
  auto once = [&] {
    Hand stepper;
    const auto z0 = double_pendulum{}.initial_state();
    dp_state z(z0.data());
    out.iterations = 0;
    for (long i = 0; i < n; ++i) {
      const int it = stepper.do_step(z, h);
      out.ok = out.ok && it > 0;
      out.iterations += it;
    }
    out.z_end = z;
  };
  out.seconds = cpu_seconds_per_run(once, opt.repetitions, opt.min_seconds);
  return out;
}

// The hand-written Jacobian against central differences of the hand-written f, at a
// generic state: a wrong entry would still converge (slowly), so check it outright.
double jacobian_check() {
  const double_pendulum p;
  const double z[4] = {0.7, -1.3, 0.4, -0.9};
  double f[4], J[16], worst = 0.0;
  p.rhs_jacobian(z, f, J);
  for (int col = 0; col < 4; ++col) {
    double zp[4], zm[4], fp[4], fm[4];
    for (int i = 0; i < 4; ++i) zp[i] = zm[i] = z[i];
    const double e = 1e-6;
    zp[col] += e, zm[col] -= e;
    p.rhs(zp, fp), p.rhs(zm, fm);
    for (int row = 0; row < 4; ++row) worst = std::fmax(worst, std::fabs((fp[row] - fm[row]) / (2 * e) - J[col * 4 + row]));
  }
  return worst;
}

}  // namespace

std::vector<handwritten_row> compare_handwritten(const sweep_options& opt, const std::string& dir) {
  const double h = 0.01;
  const long n = 1500;  // T = 15, the paper's run
  std::printf("hand-written Jacobian vs central differences: max deviation %.2e\n", jacobian_check());
  std::vector<handwritten_row> rows;
  auto add = [&](const char* scheme, const leg& gen, const leg& hand) {
    handwritten_row r;
    r.scheme = scheme;
    r.h = h;
    r.steps = n;
    r.generated_ns_per_step = 1e9 * gen.seconds / double(n);
    r.hand_ns_per_step = 1e9 * hand.seconds / double(n);
    r.generated_newton_per_step = double(gen.iterations) / double(n);
    r.hand_newton_per_step = double(hand.iterations) / double(n);
    r.end_state_difference = (gen.z_end - hand.z_end).lpNorm<Eigen::Infinity>();
    r.ok = gen.ok && hand.ok;
    rows.push_back(r);
  };
  add("midpoint (cG(1) midpoint)", run_generated<tfem_generated::double_pendulum_k1_midpoint::scheme>(h, n, opt),
      run_hand<hand_midpoint>(h, n, opt));
  add("Gauss-Legendre 2 (cG(2) gauss:2)", run_generated<tfem_generated::double_pendulum_k2_gauss_2::scheme>(h, n, opt),
      run_hand<hand_gauss2>(h, n, opt));

  std::ofstream csv(dir + "/handwritten.csv");
  csv << "scheme,h,steps,generated_ns_per_step,handwritten_ns_per_step,ratio,generated_newton_per_step,"
         "handwritten_newton_per_step,end_state_difference\n";
  std::printf("\ngenerated vs hand-written, double pendulum, h = %g, %ld steps:\n", h, n);
  for (const auto& r : rows) {
    const double ratio = r.generated_ns_per_step / r.hand_ns_per_step;
    char line[512];
    std::snprintf(line, sizeof line, "\"%s\",%g,%ld,%.1f,%.1f,%.3f,%.3f,%.3f,%.2e\n", r.scheme.c_str(), r.h, r.steps,
                  r.generated_ns_per_step, r.hand_ns_per_step, ratio, r.generated_newton_per_step,
                  r.hand_newton_per_step, r.end_state_difference);
    csv << line;
    std::printf("  %-34s generated %7.1f ns/step (%.2f Newton/step)  hand-written %7.1f ns/step (%.2f)  ratio %.2f"
                "  |z_gen - z_hand| = %.1e%s\n",
                r.scheme.c_str(), r.generated_ns_per_step, r.generated_newton_per_step, r.hand_ns_per_step,
                r.hand_newton_per_step, ratio, r.end_state_difference, r.ok ? "" : "  (a Newton solve FAILED)");
  }
  return rows;
}

}  // namespace bench
