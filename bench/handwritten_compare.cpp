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

// The step size as a run-time value the optimiser cannot see through: with h a known
// constant GCC specialises the hand-written loop for it (a constprop clone, 2-5% fewer
// instructions measured), which no user's program gets. Applied to every leg alike.
inline double opaque(double x) {
  asm volatile("" : "+x"(x));
  return x;
}

template <class Scheme>
leg run_generated(double h_known, long n, const sweep_options& opt) {
  const double h = opaque(h_known);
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
leg run_hand(double h_known, long n, const sweep_options& opt) {
  const double h = opaque(h_known);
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

// The generated code alone, without the runtime around it: one residual_tangent call of
// the generated scheme against the hand-written evaluation (f, its Jacobian, the tangent
// blocks) at the same points: the states of a hand-written run, unknowns from an explicit
// Euler guess. The unknowns coincide: Gauss2's stage increments Z_i are the generated stage
// increments; the midpoint's generated unknown is the stage increment d/2, whose residual
// is R_d / 2 and whose tangent is the same matrix K. So K must agree to rounding.
struct evaluation_leg {
  double seconds = 0.0, checksum = 0.0;
};

// Keeps the compiler from dropping the parts of R and K that the checksum does not read
// (the same trick as benchmark::DoNotOptimize, for GCC and Clang).
inline void escape(const void* p) { asm volatile("" : : "g"(p) : "memory"); }

template <class Hand>
std::vector<dp_state> states_along(double h, long n) {
  Hand stepper;
  const auto z0 = double_pendulum{}.initial_state();
  dp_state z(z0.data());
  std::vector<dp_state> zs;
  for (long i = 0; i < n; ++i) {
    zs.push_back(z);
    stepper.do_step(z, h);
  }
  return zs;
}

template <class Scheme, class Hand, int Stages>
evaluation_row compare_evaluation(const char* name, const double (&c)[Stages], double d_scale, double h, long n,
                                  const sweep_options& opt) {
  constexpr int nu = 4 * Stages;
  using vec = Eigen::Matrix<double, nu, 1>;
  using mat = Eigen::Matrix<double, nu, nu>;
  static_assert(Scheme::n_unknowns == nu, "same number of unknowns");
  const auto zs = states_along<Hand>(h, n);
  std::vector<vec> xs(zs.size());
  const double_pendulum problem;
  for (std::size_t s = 0; s < zs.size(); ++s) {
    dp_state f;
    problem.rhs(zs[s].data(), f.data());
    for (int i = 0; i < Stages; ++i) xs[s].template segment<4>(4 * i) = (c[i] * h) * f;
  }
  const typename Scheme::parameters P;
  const Hand hand;
  evaluation_row row;
  row.scheme = name;
  row.calls = static_cast<long>(zs.size());
  // Agreement first (outside the timing).
  for (std::size_t s = 0; s < zs.size(); ++s) {
    vec Rg, Rh, x = xs[s] * d_scale;
    mat Kg, Kh;
    Scheme::residual_tangent(P, zs[s].data(), x.data(), h, Rg.data(), Kg.data());
    hand.residual_tangent(zs[s], xs[s], h, Rh, Kh);
    row.max_K_difference = std::fmax(row.max_K_difference, (Kg - Kh).template lpNorm<Eigen::Infinity>());
  }
  evaluation_leg gen, hw;
  gen.seconds = cpu_seconds_per_run(
      [&] {
        vec R;
        mat K;
        for (std::size_t s = 0; s < zs.size(); ++s) {
          const vec x = xs[s] * d_scale;
          Scheme::residual_tangent(P, zs[s].data(), x.data(), h, R.data(), K.data());
          escape(R.data());
          escape(K.data());
          gen.checksum += K(0, 0) + R(0);
        }
      },
      opt.repetitions, opt.min_seconds);
  hw.seconds = cpu_seconds_per_run(
      [&] {
        vec R;
        mat K;
        for (std::size_t s = 0; s < zs.size(); ++s) {
          const vec x = xs[s];
          hand.residual_tangent(zs[s], x, h, R, K);
          escape(R.data());
          escape(K.data());
          hw.checksum += K(0, 0) + R(0);
        }
      },
      opt.repetitions, opt.min_seconds);
  row.generated_ns_per_call = 1e9 * gen.seconds / double(row.calls);
  row.hand_ns_per_call = 1e9 * hw.seconds / double(row.calls);
  if (!(gen.checksum == gen.checksum && hw.checksum == hw.checksum)) row.max_K_difference = NAN;
  return row;
}

}  // namespace

std::vector<evaluation_row> compare_evaluations(const sweep_options& opt, const std::string& dir) {
  const double h = 0.01;
  const long n = 1500;
  const double midpoint_c[1] = {1.0};
  std::vector<evaluation_row> rows;
  rows.push_back(compare_evaluation<tfem_generated::double_pendulum_k1_midpoint::scheme, hand_midpoint<>, 1>(
      "midpoint (cG(1) midpoint)", midpoint_c, 0.5, h, n, opt));
  rows.push_back(compare_evaluation<tfem_generated::double_pendulum_k2_gauss_2::scheme, hand_gauss2<>, 2>(
      "Gauss-Legendre 2 (cG(2) gauss:2)", hand_gauss2<>::c, 1.0, h, n, opt));
  std::ofstream csv(dir + "/handwritten_evaluation.csv");
  csv << "scheme,calls,generated_ns_per_call,handwritten_ns_per_call,ratio,max_K_difference\n";
  std::printf("\nthe generated code alone: one residual_tangent call against the hand-written evaluation, same points:\n");
  for (const auto& r : rows) {
    const double ratio = r.generated_ns_per_call / r.hand_ns_per_call;
    char line[512];
    std::snprintf(line, sizeof line, "\"%s\",%ld,%.1f,%.1f,%.3f,%.2e\n", r.scheme.c_str(), r.calls,
                  r.generated_ns_per_call, r.hand_ns_per_call, ratio, r.max_K_difference);
    csv << line;
    std::printf("  %-34s generated %7.1f ns/call  hand-written %7.1f ns/call  ratio %.2f  max |K_gen - K_hand| = %.1e\n",
                r.scheme.c_str(), r.generated_ns_per_call, r.hand_ns_per_call, ratio, r.max_K_difference);
  }
  return rows;
}

std::vector<handwritten_row> compare_handwritten(const sweep_options& opt, const std::string& dir) {
  const double h = 0.01;
  const long n = 1500;  // T = 15, the paper's run
  std::printf("hand-written Jacobian vs central differences: max deviation %.2e\n", jacobian_check());
  std::vector<handwritten_row> rows;
  auto add = [&](const char* scheme, const leg& gen, const leg& hand, const leg& hand_tfem_lu) {
    handwritten_row r;
    r.scheme = scheme;
    r.h = h;
    r.steps = n;
    r.generated_ns_per_step = 1e9 * gen.seconds / double(n);
    r.hand_ns_per_step = 1e9 * hand.seconds / double(n);
    r.hand_tfem_lu_ns_per_step = 1e9 * hand_tfem_lu.seconds / double(n);
    r.generated_newton_per_step = double(gen.iterations) / double(n);
    r.hand_newton_per_step = double(hand.iterations) / double(n);
    r.end_state_difference = (gen.z_end - hand.z_end).lpNorm<Eigen::Infinity>();
    r.end_state_difference = std::fmax(r.end_state_difference, (gen.z_end - hand_tfem_lu.z_end).lpNorm<Eigen::Infinity>());
    r.ok = gen.ok && hand.ok && hand_tfem_lu.ok;
    rows.push_back(r);
  };
  add("midpoint (cG(1) midpoint)", run_generated<tfem_generated::double_pendulum_k1_midpoint::scheme>(h, n, opt),
      run_hand<hand_midpoint<>>(h, n, opt), run_hand<hand_midpoint<tfem_lu>>(h, n, opt));
  add("Gauss-Legendre 2 (cG(2) gauss:2)", run_generated<tfem_generated::double_pendulum_k2_gauss_2::scheme>(h, n, opt),
      run_hand<hand_gauss2<>>(h, n, opt), run_hand<hand_gauss2<tfem_lu>>(h, n, opt));

  std::ofstream csv(dir + "/handwritten.csv");
  csv << "scheme,h,steps,generated_ns_per_step,handwritten_ns_per_step,ratio,generated_newton_per_step,"
         "handwritten_newton_per_step,end_state_difference,handwritten_tfem_lu_ns_per_step,ratio_tfem_lu\n";
  std::printf("\ngenerated vs hand-written, double pendulum, h = %g, %ld steps:\n", h, n);
  for (const auto& r : rows) {
    const double ratio = r.generated_ns_per_step / r.hand_ns_per_step;
    const double ratio_tfem_lu = r.generated_ns_per_step / r.hand_tfem_lu_ns_per_step;
    char line[512];
    std::snprintf(line, sizeof line, "\"%s\",%g,%ld,%.1f,%.1f,%.3f,%.3f,%.3f,%.2e,%.1f,%.3f\n", r.scheme.c_str(), r.h,
                  r.steps, r.generated_ns_per_step, r.hand_ns_per_step, ratio, r.generated_newton_per_step,
                  r.hand_newton_per_step, r.end_state_difference, r.hand_tfem_lu_ns_per_step, ratio_tfem_lu);
    csv << line;
    std::printf("  %-34s generated %7.1f ns/step (%.2f Newton/step)  hand-written %7.1f ns/step (%.2f)  ratio %.2f"
                "  |z_gen - z_hand| = %.1e%s\n",
                r.scheme.c_str(), r.generated_ns_per_step, r.generated_newton_per_step, r.hand_ns_per_step,
                r.hand_newton_per_step, ratio, r.end_state_difference, r.ok ? "" : "  (a Newton solve FAILED)");
    std::printf("  %-34s hand-written with tfem's fixed_size_lu %7.1f ns/step  ratio %.2f\n", "", r.hand_tfem_lu_ns_per_step,
                ratio_tfem_lu);
  }
  return rows;
}

}  // namespace bench
