// tfem's schemes on the double pendulum (natural form): cG(k) + gauss:k for k = 1..8 and
// the k = 1 variants midpoint and discrete-gradient (no `exact` rule: H is not separable).
// With xsimd, k = 4..8 also with SIMD stages.
// Step densities are higher than for the pendulum: the lower link whips round fast.
#include "problems.hpp"
#include "tfem_runs.hpp"
#include "wp_double_pendulum_k1_discrete_gradient.hpp"
#include "wp_double_pendulum_k1_gauss_1.hpp"
#include "wp_double_pendulum_k1_midpoint.hpp"
#include "wp_double_pendulum_k2_gauss_2.hpp"
#include "wp_double_pendulum_k3_gauss_3.hpp"
#include "wp_double_pendulum_k4_gauss_4.hpp"
#include "wp_double_pendulum_k5_gauss_5.hpp"
#include "wp_double_pendulum_k6_gauss_6.hpp"
#include "wp_double_pendulum_k7_gauss_7.hpp"
#include "wp_double_pendulum_k8_gauss_8.hpp"
#if TFEM_BENCH_SIMD_STAGES
#include "wp_double_pendulum_k4_gauss_4_simd.hpp"
#include "wp_double_pendulum_k5_gauss_5_simd.hpp"
#include "wp_double_pendulum_k6_gauss_6_simd.hpp"
#include "wp_double_pendulum_k7_gauss_7_simd.hpp"
#include "wp_double_pendulum_k8_gauss_8_simd.hpp"
#endif

namespace bench {

void add_tfem_double_pendulum_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out) {
  namespace g = tfem_generated;
  const double_pendulum p;
  const double r = opt.quick ? 4.0 : 2.0;
  auto counts = [&](double per_unit_min, double per_unit_max, double ratio) {
    return step_counts(std::lround(per_unit_min * c.T), std::lround(per_unit_max * c.T), ratio);
  };
  const auto order2 = counts(20, 81920, r * r);
  add_tfem_tasks<g::double_pendulum_k1_gauss_1::scheme>(p, c.T, order2, out);
  add_tfem_tasks<g::double_pendulum_k1_midpoint::scheme>(p, c.T, order2, out);
  add_tfem_tasks<g::double_pendulum_k1_discrete_gradient::scheme>(p, c.T, order2, out);
  add_tfem_tasks<g::double_pendulum_k2_gauss_2::scheme>(p, c.T, counts(10, 2560, r), out);
  add_tfem_tasks<g::double_pendulum_k3_gauss_3::scheme>(p, c.T, counts(5, 1280, r), out);
  add_tfem_tasks<g::double_pendulum_k4_gauss_4::scheme>(p, c.T, counts(4, 512, r), out);
  add_tfem_tasks<g::double_pendulum_k5_gauss_5::scheme>(p, c.T, counts(4, 256, r), out);
  add_tfem_tasks<g::double_pendulum_k6_gauss_6::scheme>(p, c.T, counts(4, 256, r), out);
  add_tfem_tasks<g::double_pendulum_k7_gauss_7::scheme>(p, c.T, counts(4, 256, r), out);
  add_tfem_tasks<g::double_pendulum_k8_gauss_8::scheme>(p, c.T, counts(4, 256, r), out);
#if TFEM_BENCH_SIMD_STAGES
  // The k stage gradients of each fixed-point sweep in SIMD lanes (docs/iterations.md).
  add_tfem_tasks<g::double_pendulum_k4_gauss_4_full_fixed_point_simd_stages::scheme>(p, c.T, counts(4, 512, r), out, "SIMD stages");
  add_tfem_tasks<g::double_pendulum_k5_gauss_5_full_fixed_point_simd_stages::scheme>(p, c.T, counts(4, 256, r), out, "SIMD stages");
  add_tfem_tasks<g::double_pendulum_k6_gauss_6_full_fixed_point_simd_stages::scheme>(p, c.T, counts(4, 256, r), out, "SIMD stages");
  add_tfem_tasks<g::double_pendulum_k7_gauss_7_full_fixed_point_simd_stages::scheme>(p, c.T, counts(4, 256, r), out, "SIMD stages");
  add_tfem_tasks<g::double_pendulum_k8_gauss_8_full_fixed_point_simd_stages::scheme>(p, c.T, counts(4, 256, r), out, "SIMD stages");
#endif
}

}  // namespace bench
