// 2. Extreme: the outer solar system of GNI section I.2.4 (models/solar_system.toml) over
// 200 000 days (about 17 orbits of Jupiter, 0.8 of Pluto) with steps of 10 and 100 days:
// 18 degrees of freedom, masses spanning 8 orders of magnitude, a long integration.
#include <cmath>

#include "output.hpp"
#include "run.hpp"
#include "stress.hpp"
#include "stress_solar_system_k1_discrete_gradient.hpp"
#include "stress_solar_system_k2_gauss_2.hpp"

namespace tfem_stress {
namespace {

template <class Scheme>
std::string one_case(const char* label, double h, double T, int max_halvings, csv_table& csv) {
  typename Scheme::parameters P;
  typename tfem::cg_stepper<Scheme>::state_type z;
  Scheme::initial_state(P, z.data());
  const auto n = static_cast<std::size_t>(std::llround(T / h));
  tfem::cg_stepper<Scheme> stepper(P);
  tfem::integrate_options options;
  options.max_halvings = max_halvings;
  const auto s = run_steps(stepper, z, h, n, options);
  const double relative = s.max_abs_dH / std::fabs(s.H0);
  csv.row({label, Scheme::form, csv_table::cell(h), csv_table::cell((long long)max_halvings), s.result.ok() ? "ok" : tfem::to_string(s.result.status),
           csv_table::cell((long long)s.result.steps), csv_table::cell(s.iterations_per_step()),
           csv_table::cell(s.H0), csv_table::cell(s.max_abs_dH), csv_table::cell(relative),
           csv_table::cell(s.seconds)});
  std::string what = format("%s (%s form), h = %g days (%zu steps)%s: ", label, Scheme::form, h, n,
                            max_halvings ? format(", max_halvings = %d", max_halvings).c_str() : "");
  if (!s.result.ok()) return what + "FAILED: " + s.result.message();
  return what + format("max|H-H0|/|H0| = %.2e (H0 = %.6e), %s%s, %.2f s", relative, s.H0,
                       per_step_text(s.result).c_str(),
                       s.result.halvings ? format(", %zu halved elements", s.result.halvings).c_str() : "", s.seconds);
}

}  // namespace

section solar_system(const settings& s) {
  const double T = 200000.0;
  section out;
  out.title = "2c. Extreme: outer solar system over 200 000 days (models/solar_system.toml, GNI I.2.4)";
  out.setup = "Sun + Jupiter, Saturn, Uranus, Neptune, Pluto, G = 2.95912208286e-4, data of GNI Table 2.1 "
              "(from memory, see the model file). Data: solar_system.csv.";
  csv_table csv(s.out + "/solar_system.csv", {"scheme", "form", "h", "max_halvings", "status", "steps", "iterations_per_step", "H0",
                                              "max_abs_dH", "max_rel_dH", "seconds"});
  using gauss_k2 = tfem_generated::solar_system_k2_gauss_2::scheme;
  using dg_k1 = tfem_generated::solar_system_k1_discrete_gradient::scheme;
  (void)s.quick;  // 2 000 to 20 000 steps: cheap enough for --quick as it is
  // A failed run is reported, then repeated with up to 4 nested halvings of a failed element.
  auto with_retry = [&](auto run) {
    const std::string plain = run(0);
    out.lines.push_back(plain);
    if (plain.find("FAILED") != std::string::npos) out.lines.push_back(run(4));
  };
  for (double h : {100.0, 10.0}) {
    with_retry([&](int m) { return one_case<gauss_k2>("cG(2) gauss:2", h, T, m, csv); });
    with_retry([&](int m) { return one_case<dg_k1>("cG(1) discrete-gradient", h, T, m, csv); });
  }
  return out;
}

}  // namespace tfem_stress
