// tfem's adaptive runs for the `adaptive` group: Kepler e = 0.99 over 100 periods and the
// Pleiades problem to t = 3 (HNW I, II.10), with integrate_adaptive over a sweep of
// tolerances, for cG(k) gauss:k (order 2k at the nodes) and the energy-exact cG(1)
// discrete-gradient (order 2). The predictor's error estimate is of order k + 1 while the
// error made is of order 2k (docs/adaptive.md): the sweeps of the higher k stop at looser
// tolerances, where their final error is already at round-off level; the discrete
// gradient's at the tolerance whose run takes tens of seconds. On Kepler also the
// time-symmetric steps of integrate_reversible (Pleiades: with the model's encounter time scale).
#include "problems.hpp"
#include "tfem_runs.hpp"
#include "wp_kepler_k1_discrete_gradient.hpp"
#include "wp_kepler_k2_gauss_2.hpp"
#include "wp_kepler_k3_gauss_3.hpp"
#include "wp_kepler_k4_gauss_4.hpp"
#include "wp_kepler_k6_gauss_6.hpp"
#include "wp_pleiades_k1_discrete_gradient.hpp"
#include "wp_pleiades_k2_gauss_2.hpp"
#include "wp_pleiades_k2_gauss_2_full.hpp"
#include "wp_pleiades_k4_gauss_4.hpp"
#include "wp_pleiades_k4_gauss_4_full.hpp"
#include "wp_pleiades_k6_gauss_6.hpp"
#include "wp_pleiades_k6_gauss_6_full.hpp"

namespace bench {

namespace {
// Tolerances 10^-from .. 10^-to; --quick takes every other one.
std::vector<double> sweep(int from, int to, const sweep_options& opt) { return tolerances(from, to, opt.quick ? 2 : 1); }
}  // namespace

void add_tfem_adaptive_kepler_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out) {
  namespace g = tfem_generated;
  const kepler p{1.0, c.eccentricity};
  auto params = [&](auto scheme) {
    typename decltype(scheme)::parameters P;
    P.e = c.eccentricity;
    return P;
  };
  using k1dg = g::kepler_k1_discrete_gradient::scheme;
  using k2 = g::kepler_k2_gauss_2::scheme;
  using k3 = g::kepler_k3_gauss_3::scheme;
  using k4 = g::kepler_k4_gauss_4::scheme;
  using k6 = g::kepler_k6_gauss_6::scheme;
  add_tfem_adaptive_tasks<k2>(p, params(k2{}), c.T, sweep(4, 10, opt), out);
  add_tfem_adaptive_tasks<k3>(p, params(k3{}), c.T, sweep(4, 12, opt), out);
  add_tfem_adaptive_tasks<k4>(p, params(k4{}), c.T, sweep(4, 13, opt), out);
  add_tfem_adaptive_tasks<k6>(p, params(k6{}), c.T, sweep(4, 13, opt), out);
  // Time-symmetric steps proportional to r^(3/2) (integrate_reversible, the model's
  // [step_control] time_scale): no estimate and no rejection. h0 is the step at the
  // pericentre, r = 0.01, where the orbit starts.
  const std::vector<double> first_steps = geometric(2e-3, 2e-5, opt.quick ? 4.0 : 2.0);
  add_tfem_reversible_tasks<k4>(p, params(k4{}), c.T, first_steps, out);
  add_tfem_reversible_tasks<k6>(p, params(k6{}), c.T, first_steps, out);
  // Its error follows the tolerance and stays at the percent level (7.7e-3 at tol 1e-8, 16
  // million steps, `tfem stress --only adaptive`): the sweep stops at 1e-7.
  add_tfem_adaptive_tasks<k1dg>(p, params(k1dg{}), c.T, sweep(4, 7, opt), out);
}

void add_tfem_adaptive_pleiades_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out) {
  namespace g = tfem_generated;
  const pleiades p;
  using k1dg = g::pleiades_k1_discrete_gradient::scheme;
  using k2 = g::pleiades_k2_gauss_2::scheme;
  using k4 = g::pleiades_k4_gauss_4::scheme;
  using k6 = g::pleiades_k6_gauss_6::scheme;
  using k2_full = g::pleiades_k2_gauss_2_full::scheme;
  using k4_full = g::pleiades_k4_gauss_4_full::scheme;
  using k6_full = g::pleiades_k6_gauss_6_full::scheme;
  // The model file and problems.hpp must start from the same doubles.
  require_same_initial_state<k2>(p);
  // The eliminated form (the default for M constant) iterates on the q stages only, and its
  // fixed point contracts like h^2 (the full form's like h): at the large steps between the
  // encounters cG(6) needs 4.7 sweeps per attempt where the full form needs 8.2 (tol 1e-4).
  // It forms p_J - p_1 from the q increments divided by h, whose rounding, ~eps |q| / h,
  // grows at the small steps of the encounters: the likely reason why its error stops
  // falling at ~5e-11 and cG(4) ends at h_min for tol 1e-12 (`tfem stress --only
  // adaptive`). The full form has no such division and reaches 1e-13.
  // Tolerances from 0.1 for k >= 4: the estimate is of order k + 1, the error of order 2k, so
  // tol 1e-2 already gives about 1e-8 (docs/adaptive.md); the tightest ones stop where the
  // error is at its floor (eliminated form: ~5e-11).
  add_tfem_adaptive_tasks<k2>(p, {}, c.T, sweep(4, 11, opt), out);
  add_tfem_adaptive_tasks<k4>(p, {}, c.T, sweep(1, 9, opt), out);
  add_tfem_adaptive_tasks<k6>(p, {}, c.T, sweep(1, 7, opt), out);
  add_tfem_adaptive_tasks<k2_full>(p, {}, c.T, sweep(4, 12, opt), out, "full form");
  add_tfem_adaptive_tasks<k4_full>(p, {}, c.T, sweep(1, 14, opt), out, "full form");
  add_tfem_adaptive_tasks<k6_full>(p, {}, c.T, sweep(1, 12, opt), out, "full form");
  // Time-symmetric steps proportional to the model's time scale of the closest encounter
  // (integrate_reversible): h0 is the first step, the largest of the run (the stars start
  // far apart); the smallest is about 1/230 of it.
  const std::vector<double> first_steps = geometric(0.24, 0.01, opt.quick ? 2.0 : std::sqrt(2.0));
  add_tfem_reversible_tasks<k4>(p, {}, c.T, first_steps, out);
  add_tfem_reversible_tasks<k6>(p, {}, c.T, first_steps, out);
  add_tfem_reversible_tasks<k6_full>(p, {}, c.T, first_steps, out, "full form");
  // The discrete gradient's error follows the tolerance (both O(h^2)): 1e-9 is the first to
  // reach 1e-8, 1.9 million steps.
  add_tfem_adaptive_tasks<k1dg>(p, {}, c.T, sweep(4, 9, opt), out);
}

}  // namespace bench
