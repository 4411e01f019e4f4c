// The `energy-exact` group: tfem's schemes that keep H to round-off for non-polynomial H,
// on the pendulum and the double pendulum. k = 1: the rule (47) (`discrete-gradient`) and,
// pendulum only (H = T(p) + V(q), one degree of freedom), the divided differences (26)
// (`exact`); k = 2..6: k-point Gauss with the scalar energy correction (`discrete-gradient`).
// Step counts per order as in the work-precision group (tfem_pendulum.cpp,
// tfem_double_pendulum.cpp), so that the curves cross 1e-7 .. 1e-12.
#include "problems.hpp"
#include "tfem_runs.hpp"
#include "wp_double_pendulum_k1_discrete_gradient.hpp"
#include "wp_double_pendulum_k2_discrete_gradient.hpp"
#include "wp_double_pendulum_k3_discrete_gradient.hpp"
#include "wp_double_pendulum_k4_discrete_gradient.hpp"
#include "wp_double_pendulum_k5_discrete_gradient.hpp"
#include "wp_double_pendulum_k6_discrete_gradient.hpp"
#if TFEM_BENCH_SIMD_STAGES
#include "wp_double_pendulum_k4_discrete_gradient_simd.hpp"
#include "wp_double_pendulum_k5_discrete_gradient_simd.hpp"
#include "wp_double_pendulum_k6_discrete_gradient_simd.hpp"
#endif
#include "wp_pendulum_k1_discrete_gradient.hpp"
#include "wp_pendulum_k1_exact.hpp"
#include "wp_pendulum_k2_discrete_gradient.hpp"
#include "wp_pendulum_k3_discrete_gradient.hpp"
#include "wp_pendulum_k4_discrete_gradient.hpp"
#include "wp_pendulum_k5_discrete_gradient.hpp"
#include "wp_pendulum_k6_discrete_gradient.hpp"

namespace bench {

void add_tfem_energy_exact_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out) {
  namespace g = tfem_generated;
  const double r = opt.quick ? 4.0 : 2.0;
  auto counts = [&](double per_unit_min, double per_unit_max, double ratio) {
    return step_counts(std::lround(per_unit_min * c.T), std::lround(per_unit_max * c.T), ratio);
  };
  if (c.kind == problem_kind::pendulum) {
    const pendulum p;
    const auto order2 = counts(10, 40960, r * r);
    add_tfem_tasks<g::pendulum_k1_discrete_gradient::scheme>(p, c.T, order2, out);
    add_tfem_tasks<g::pendulum_k1_exact::scheme>(p, c.T, order2, out);
    add_tfem_tasks<g::pendulum_k2_discrete_gradient_fixed_point::scheme>(p, c.T, counts(5, 1280, r), out);
    add_tfem_tasks<g::pendulum_k3_discrete_gradient_fixed_point::scheme>(p, c.T, counts(2.5, 320, r), out);
    add_tfem_tasks<g::pendulum_k4_discrete_gradient_fixed_point::scheme>(p, c.T, counts(2, 128, r), out);
    add_tfem_tasks<g::pendulum_k5_discrete_gradient_fixed_point::scheme>(p, c.T, counts(2, 64, r), out);
    add_tfem_tasks<g::pendulum_k6_discrete_gradient_fixed_point::scheme>(p, c.T, counts(2, 64, r), out);
  } else if (c.kind == problem_kind::double_pendulum) {
    const double_pendulum p;
    add_tfem_tasks<g::double_pendulum_k1_discrete_gradient::scheme>(p, c.T, counts(20, 81920, r * r), out);
    add_tfem_tasks<g::double_pendulum_k2_discrete_gradient_fixed_point::scheme>(p, c.T, counts(10, 2560, r), out);
    add_tfem_tasks<g::double_pendulum_k3_discrete_gradient_fixed_point::scheme>(p, c.T, counts(5, 1280, r), out);
    add_tfem_tasks<g::double_pendulum_k4_discrete_gradient_fixed_point::scheme>(p, c.T, counts(4, 512, r), out);
    add_tfem_tasks<g::double_pendulum_k5_discrete_gradient_fixed_point::scheme>(p, c.T, counts(4, 256, r), out);
    add_tfem_tasks<g::double_pendulum_k6_discrete_gradient_fixed_point::scheme>(p, c.T, counts(4, 256, r), out);
#if TFEM_BENCH_SIMD_STAGES
    // The same corrected sweeps with the k stage gradients in SIMD lanes (docs/iterations.md).
    add_tfem_tasks<g::double_pendulum_k4_discrete_gradient_full_fixed_point_simd_stages::scheme>(p, c.T, counts(4, 512, r), out,
                                                                                          "SIMD stages");
    add_tfem_tasks<g::double_pendulum_k5_discrete_gradient_full_fixed_point_simd_stages::scheme>(p, c.T, counts(4, 256, r), out,
                                                                                          "SIMD stages");
    add_tfem_tasks<g::double_pendulum_k6_discrete_gradient_full_fixed_point_simd_stages::scheme>(p, c.T, counts(4, 256, r), out,
                                                                                          "SIMD stages");
#endif
  }
}

}  // namespace bench
