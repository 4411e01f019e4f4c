// 2. Extreme: highly eccentric Kepler orbits (e = 0.9, 0.99) over 100 periods. At the
// pericentre r = 1 - e the speed is sqrt((1+e)/(1-e)) (14 for e = 0.99) and the time
// scale (1-e)^(3/2): a constant step must resolve that passage or Newton fails there.
#include <cmath>

#include "output.hpp"
#include "run.hpp"
#include "stress.hpp"
#include "stress_kepler_k1_discrete_gradient.hpp"
#include "stress_kepler_k2_gauss_2.hpp"

namespace tfem_stress {
namespace {

// Invariants of models/kepler.toml in the order of the generated invariant_names (by
// name): A1, A2 (the Runge-Lenz vector), angular_momentum.
constexpr int A1 = 0, A2 = 1, L = 2;

template <class Scheme>
std::string one_case(const char* label, double e, double h, double periods, int max_halvings, csv_table& csv) {
  typename Scheme::parameters P;
  P.e = e;
  // Pericentre of the orbit with semi-major axis 1 (mu = 1): H = -1/2, period 2 pi,
  // L = sqrt(1 - e^2), A = (e, 0). Written here, not taken from the model's [initial].
  typename tfem::cg_stepper<Scheme>::state_type z;
  z << 1.0 - e, 0.0, 0.0, std::sqrt(P.mu * (1.0 + e) / (1.0 - e));
  const double T = periods * 2.0 * M_PI;
  const auto n = static_cast<std::size_t>(std::ceil(T / h));
  tfem::cg_stepper<Scheme> stepper(P);
  tfem::integrate_options options;
  options.max_halvings = max_halvings;
  const auto s = run_steps(stepper, z, h, n, options);
  const double dA = std::fmax(s.max_abs_dinv[A1], s.max_abs_dinv[A2]);
  csv.row({label, csv_table::cell(e), csv_table::cell(h), csv_table::cell((long long)max_halvings),
           s.result.ok() ? "ok" : tfem::to_string(s.result.status), csv_table::cell((long long)s.result.steps),
           csv_table::cell((long long)s.result.halvings), csv_table::cell(s.iterations_per_step()),
           csv_table::cell(s.max_abs_dH), csv_table::cell(s.max_abs_dinv[L]), csv_table::cell(dA),
           csv_table::cell(s.seconds)});
  std::string what = format("e = %g, %s, h = %g (%zu steps, %g periods)%s: ", e, label, h, n, periods,
                            max_halvings ? format(", max_halvings = %d", max_halvings).c_str() : "");
  if (!s.result.ok())
    return what + format("FAILED after %zu steps (t = %.4g): %s", s.result.steps, s.result.t_fail,
                         s.result.message().c_str());
  return what + format("max|H-H0| = %.2e, max|L-L0| = %.2e, max|A-A0| = %.2e, %s%s, %.2f s",
                       s.max_abs_dH, s.max_abs_dinv[L], dA, per_step_text(s.result).c_str(),
                       s.result.halvings ? format(", %zu halved elements", s.result.halvings).c_str() : "",
                       s.seconds);
}

template <class Scheme>
void both_step_sizes(section& out, const char* label, double e, double h_fine, double h_coarse, double periods,
                     csv_table& csv) {
  out.lines.push_back(one_case<Scheme>(label, e, h_fine, periods, 0, csv));
  // A step that barely resolves the pericentre: first plainly (a failure is the result);
  // if Newton fails, again with up to 6 nested halvings of a failed element.
  const std::string coarse = one_case<Scheme>(label, e, h_coarse, periods, 0, csv);
  out.lines.push_back(coarse);
  if (coarse.find("FAILED") != std::string::npos) out.lines.push_back(one_case<Scheme>(label, e, h_coarse, periods, 6, csv));
}

}  // namespace

section kepler(const settings& s) {
  section out;
  out.title = "2a. Extreme: Kepler orbits, e = 0.9 and 0.99 (models/kepler.toml, P.e set at run time)";
  out.setup =
      "Start at the pericentre q = (1-e, 0), p = (0, sqrt((1+e)/(1-e))) (a = 1, period 2 pi). Errors are maxima "
      "over all nodes of the energy H, the angular momentum L and the Runge-Lenz vector A (max of both "
      "components). Data: kepler.csv.";
  csv_table csv(s.out + "/kepler.csv", {"scheme", "e", "h", "max_halvings", "status", "steps", "halvings",
                                        "iterations_per_step", "max_abs_dH", "max_abs_dL", "max_abs_dA", "seconds"});
  using gauss = tfem_generated::kepler_k2_gauss_2::scheme;
  using dg = tfem_generated::kepler_k1_discrete_gradient::scheme;
  const double periods_099 = 100.0;  // 6.3e6 steps at h = 1e-4: a few seconds, also in --quick
  both_step_sizes<gauss>(out, "cG(2) gauss:2", 0.9, 1e-3, 1e-2, 100.0, csv);
  both_step_sizes<dg>(out, "cG(1) discrete-gradient", 0.9, 1e-3, 1e-2, 100.0, csv);
  both_step_sizes<gauss>(out, "cG(2) gauss:2", 0.99, 1e-4, 1e-2, periods_099, csv);
  both_step_sizes<dg>(out, "cG(1) discrete-gradient", 0.99, 1e-4, 1e-2, periods_099, csv);
  return out;
}

}  // namespace tfem_stress
