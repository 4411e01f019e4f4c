// tfem's schemes on the outer solar system (models/solar_system.toml, natural form with the
// constant diagonal mass matrix): cG(k) + gauss:k for k = 2..6 (order 2k) in the default,
// eliminated form (Newton / fixed point on the q increments, momenta updated from them), and
// for k = 3..6 also in the full form (stage increments of (q, p)), k = 4..6 also with SIMD
// stages. Why both: in the
// eliminated form the final error stops decreasing near 1e-9 and then grows in proportion to
// the number of steps, ~1.5e-12 AU per step for every k >= 3 (measured with the fixed point
// and with Newton alike: 1.4e-9 at 1000 steps, 6.7e-9 at 4000, cG(6)), while the full form
// gets to 1e-12 .. 2e-13. The likely cause is rounding in the momentum update
// p_J - p_1 = (1/h) M sum_L G_JL Dq_L, whose coefficients reach |G_JL| = 80 at k = 6: a
// per-step relative error of some 100 eps in p (generator/runtime, not changed here).
// Time in days: step sizes from 400 days (a tenth of Jupiter's period) down to where the
// error stops decreasing.
#include "problems.hpp"
#include "tfem_runs.hpp"
#include "wp_solar_system_k2_gauss_2.hpp"
#include "wp_solar_system_k3_gauss_3.hpp"
#include "wp_solar_system_k3_gauss_3_full.hpp"
#include "wp_solar_system_k4_gauss_4.hpp"
#include "wp_solar_system_k4_gauss_4_full.hpp"
#include "wp_solar_system_k5_gauss_5.hpp"
#include "wp_solar_system_k5_gauss_5_full.hpp"
#include "wp_solar_system_k6_gauss_6.hpp"
#include "wp_solar_system_k6_gauss_6_full.hpp"
#if TFEM_BENCH_SIMD_STAGES
#include "wp_solar_system_k4_gauss_4_simd.hpp"
#include "wp_solar_system_k5_gauss_5_simd.hpp"
#include "wp_solar_system_k6_gauss_6_simd.hpp"
#endif

namespace bench {

void add_tfem_solar_system_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out) {
  namespace g = tfem_generated;
  const solar_system p;
  const double r = opt.quick ? 4.0 : 2.0;
  // Step counts from the largest and the smallest step size in days.
  auto counts = [&](double h_max, double h_min) {
    return step_counts(std::lround(c.T / h_max), std::lround(c.T / h_min), r);
  };
  add_tfem_tasks<g::solar_system_k2_gauss_2::scheme>(p, c.T, counts(100, 0.8), out);
  add_tfem_tasks<g::solar_system_k3_gauss_3::scheme>(p, c.T, counts(200, 3), out);
  add_tfem_tasks<g::solar_system_k4_gauss_4::scheme>(p, c.T, counts(400, 12), out);
  add_tfem_tasks<g::solar_system_k5_gauss_5::scheme>(p, c.T, counts(400, 25), out);
  add_tfem_tasks<g::solar_system_k6_gauss_6::scheme>(p, c.T, counts(400, 25), out);
  add_tfem_tasks<g::solar_system_k3_gauss_3_full::scheme>(p, c.T, counts(200, 3), out, "full form");
  add_tfem_tasks<g::solar_system_k4_gauss_4_full::scheme>(p, c.T, counts(400, 6), out, "full form");
  add_tfem_tasks<g::solar_system_k5_gauss_5_full::scheme>(p, c.T, counts(400, 12), out, "full form");
  add_tfem_tasks<g::solar_system_k6_gauss_6_full::scheme>(p, c.T, counts(400, 12), out, "full form");
#if TFEM_BENCH_SIMD_STAGES
  // The full form with the k stage gradients of each sweep in SIMD lanes (docs/iterations.md).
  add_tfem_tasks<g::solar_system_k4_gauss_4_full_fixed_point_simd_stages::scheme>(p, c.T, counts(400, 6), out,
                                                                                  "full form, SIMD stages");
  add_tfem_tasks<g::solar_system_k5_gauss_5_full_fixed_point_simd_stages::scheme>(p, c.T, counts(400, 12), out,
                                                                                  "full form, SIMD stages");
  add_tfem_tasks<g::solar_system_k6_gauss_6_full_fixed_point_simd_stages::scheme>(p, c.T, counts(400, 12), out,
                                                                                  "full form, SIMD stages");
#endif
}

}  // namespace bench
