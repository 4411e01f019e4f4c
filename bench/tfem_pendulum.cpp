// tfem's schemes on the pendulum: cG(k) + gauss:k for k = 1..8 (order 2k), and the k = 1
// variants midpoint, discrete-gradient and exact (energy-conserving, order 2). Step counts
// per order run from visibly inaccurate down to round-off; --quick keeps every other one.
#include "problems.hpp"
#include "tfem_runs.hpp"
#include "wp_pendulum_k1_discrete_gradient.hpp"
#include "wp_pendulum_k1_exact.hpp"
#include "wp_pendulum_k1_gauss_1.hpp"
#include "wp_pendulum_k1_midpoint.hpp"
#include "wp_pendulum_k2_gauss_2.hpp"
#include "wp_pendulum_k3_gauss_3.hpp"
#include "wp_pendulum_k4_gauss_4.hpp"
#include "wp_pendulum_k5_gauss_5.hpp"
#include "wp_pendulum_k6_gauss_6.hpp"
#include "wp_pendulum_k7_gauss_7.hpp"
#include "wp_pendulum_k8_gauss_8.hpp"

namespace bench {

void add_tfem_pendulum_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out) {
  namespace g = tfem_generated;
  const pendulum p;
  // Steps per unit time, per order: the ratio between points gives ~1.5 decades of error.
  const double r = opt.quick ? 4.0 : 2.0;
  auto counts = [&](double per_unit_min, double per_unit_max, double ratio) {
    return step_counts(std::lround(per_unit_min * c.T), std::lround(per_unit_max * c.T), ratio);
  };
  const auto order2 = counts(10, 40960, r * r);
  add_tfem_tasks<g::pendulum_k1_gauss_1::scheme>(p, c.T, order2, out);
  add_tfem_tasks<g::pendulum_k1_midpoint::scheme>(p, c.T, order2, out);
  add_tfem_tasks<g::pendulum_k1_discrete_gradient::scheme>(p, c.T, order2, out);
  add_tfem_tasks<g::pendulum_k1_exact::scheme>(p, c.T, order2, out);
  add_tfem_tasks<g::pendulum_k2_gauss_2::scheme>(p, c.T, counts(5, 1280, r), out);
  add_tfem_tasks<g::pendulum_k3_gauss_3::scheme>(p, c.T, counts(2.5, 320, r), out);
  add_tfem_tasks<g::pendulum_k4_gauss_4::scheme>(p, c.T, counts(2, 128, r), out);
  add_tfem_tasks<g::pendulum_k5_gauss_5::scheme>(p, c.T, counts(2, 64, r), out);
  add_tfem_tasks<g::pendulum_k6_gauss_6::scheme>(p, c.T, counts(2, 64, r), out);
  add_tfem_tasks<g::pendulum_k7_gauss_7::scheme>(p, c.T, counts(2, 64, r), out);
  add_tfem_tasks<g::pendulum_k8_gauss_8::scheme>(p, c.T, counts(2, 64, r), out);
}

}  // namespace bench
