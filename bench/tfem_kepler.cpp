// tfem's schemes on the Kepler problem, e = 0.6 (models/kepler.toml, Hamiltonian form):
// cG(k) + gauss:k for k = 1..8 (order 2k). With uniform steps the pericentre (speed 2,
// r = 0.4) sets the step the whole orbit pays for; step counts per order run from visibly
// inaccurate down to round-off. For k = 4..6 also time-symmetric steps proportional to the
// model's time scale r^(3/2) (integrate_reversible): 8x longer at the apocentre than at the
// pericentre, at the cost of a fixed step.
#include "problems.hpp"
#include "tfem_runs.hpp"
#include "wp_kepler_k1_gauss_1.hpp"
#include "wp_kepler_k2_gauss_2.hpp"
#include "wp_kepler_k3_gauss_3.hpp"
#include "wp_kepler_k4_gauss_4.hpp"
#include "wp_kepler_k5_gauss_5.hpp"
#include "wp_kepler_k6_gauss_6.hpp"
#include "wp_kepler_k7_gauss_7.hpp"
#include "wp_kepler_k8_gauss_8.hpp"

namespace bench {

void add_tfem_kepler_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out) {
  namespace g = tfem_generated;
  const kepler p;
  const double r = opt.quick ? 4.0 : 2.0;
  auto counts = [&](double per_unit_min, double per_unit_max, double ratio) {
    return step_counts(std::lround(per_unit_min * c.T), std::lround(per_unit_max * c.T), ratio);
  };
  add_tfem_tasks<g::kepler_k1_gauss_1::scheme>(p, c.T, counts(10, 40960, r * r), out);
  add_tfem_tasks<g::kepler_k2_gauss_2::scheme>(p, c.T, counts(10, 2560, r), out);
  add_tfem_tasks<g::kepler_k3_gauss_3::scheme>(p, c.T, counts(5, 640, r), out);
  add_tfem_tasks<g::kepler_k4_gauss_4::scheme>(p, c.T, counts(4, 256, r), out);
  add_tfem_tasks<g::kepler_k5_gauss_5::scheme>(p, c.T, counts(4, 128, r), out);
  add_tfem_tasks<g::kepler_k6_gauss_6::scheme>(p, c.T, counts(4, 128, r), out);
  add_tfem_tasks<g::kepler_k7_gauss_7::scheme>(p, c.T, counts(4, 128, r), out);
  add_tfem_tasks<g::kepler_k8_gauss_8::scheme>(p, c.T, counts(4, 128, r), out);
  // h0 is the step at the pericentre, where the orbit starts: 0.12 there makes about 150
  // steps over 10 periods, 0.005 about 3500.
  const std::vector<double> first_steps = geometric(0.12, 0.005, opt.quick ? 2.0 : std::sqrt(2.0));
  add_tfem_reversible_tasks<g::kepler_k4_gauss_4::scheme>(p, {}, c.T, first_steps, out);
  add_tfem_reversible_tasks<g::kepler_k5_gauss_5::scheme>(p, {}, c.T, first_steps, out);
  add_tfem_reversible_tasks<g::kepler_k6_gauss_6::scheme>(p, {}, c.T, first_steps, out);
}

}  // namespace bench
