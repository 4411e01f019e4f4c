// 2. Extreme: the pendulum next to its separatrix, released at rest from q0 = 2 asin(k)
// with modulus k = 0.999 and 0.999999 (q0 = pi - 0.089 and pi - 0.0028). It creeps over
// the top for a long time and then swings through the bottom fast; the period 4 K(k)/w
// grows like log(1/sqrt(1-k^2)), and a small error in the energy changes it a lot.
// Compared with the exact Jacobi-elliptic solution at every node.
#include <cmath>

#include "output.hpp"
#include "pendulum_near_separatrix.hpp"
#include "run.hpp"
#include "stress.hpp"
#include "stress_pendulum_k1_exact.hpp"
#include "stress_pendulum_k2_gauss_2.hpp"

namespace tfem_stress {
namespace {

template <class Scheme>
std::string one_case(const char* label, double modulus, double h, double periods, csv_table& csv) {
  typename Scheme::parameters P;  // m = l = 1, g = 9.81 (models/pendulum.toml)
  const pendulum_near_separatrix exact(modulus, P.m, P.l, P.g);
  typename tfem::cg_stepper<Scheme>::state_type z;
  z << exact.q0, 0.0;
  const auto n = static_cast<std::size_t>(std::llround(periods * exact.period() / h));
  double max_dq = 0.0, max_dp = 0.0;
  auto compare = [&](const auto& zn, double t) {
    double q, p;
    exact.state(t, q, p);
    max_dq = std::fmax(max_dq, std::fabs(zn[0] - q));
    max_dp = std::fmax(max_dp, std::fabs(zn[1] - p));
  };
  tfem::cg_stepper<Scheme> stepper(P);
  const auto s = run_steps(stepper, z, h, n, compare);
  csv.row({label, csv_table::cell(modulus), csv_table::cell(h), s.result.ok() ? "ok" : tfem::to_string(s.result.status),
           csv_table::cell((long long)s.result.steps), csv_table::cell(s.iterations_per_step()),
           csv_table::cell(max_dq), csv_table::cell(max_dp), csv_table::cell(s.max_abs_dH),
           csv_table::cell(s.seconds)});
  std::string what = format("k = %g (q0 = pi - %.3g, period %.4g), %s, h = %g (%zu steps, %g periods): ", modulus,
                            M_PI - exact.q0, exact.period(), label, h, n, periods);
  if (!s.result.ok()) return what + "FAILED: " + s.result.message();
  return what + format("max|q - q_exact| = %.2e, max|p - p_exact| = %.2e, max|H-H0| = %.1e, %s, "
                       "%.2f s",
                       max_dq, max_dp, s.max_abs_dH, per_step_text(s.result).c_str(), s.seconds);
}

}  // namespace

section separatrix(const settings& s) {
  section out;
  out.title = "2b. Extreme: pendulum next to its separatrix (models/pendulum.toml, initial value set at run time)";
  out.setup =
      "q(0) = 2 asin(k), p(0) = 0, m = l = 1, g = 9.81, 10 periods; errors are maxima over all nodes against "
      "the exact solution (stress/pendulum_near_separatrix.hpp). Data: separatrix.csv.";
  csv_table csv(s.out + "/separatrix.csv", {"scheme", "modulus", "h", "status", "steps", "iterations_per_step",
                                            "max_abs_dq", "max_abs_dp", "max_abs_dH", "seconds"});
  using exact_k1 = tfem_generated::pendulum_k1_exact::scheme;
  using gauss_k2 = tfem_generated::pendulum_k2_gauss_2::scheme;
  for (double modulus : {0.999, 0.999999})
    for (double h : {0.01, 0.001}) {
      out.lines.push_back(one_case<exact_k1>("cG(1) exact", modulus, h, 10.0, csv));
      out.lines.push_back(one_case<gauss_k2>("cG(2) gauss:2", modulus, h, 10.0, csv));
    }
  return out;
}

}  // namespace tfem_stress
