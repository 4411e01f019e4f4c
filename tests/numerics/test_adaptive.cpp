// Step size control (integrate_adaptive): energy kept to round-off by the energy-exact
// schemes under the adaptive step sequence, small steps only where the orbit needs them,
// error that follows the tolerance, a last step that lands on t1, and a clear failure when
// the tolerance asks for steps below h_min.
// Kepler problem (GNI I.2.3, a = 1, period 2 pi): after whole periods the exact solution is
// back at its initial state, which is then the reference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>
#include <tfem/integrate_adaptive.hpp>
#include <tfem/observers.hpp>

#include "double_pendulum_k1_discrete_gradient.hpp"
#include "kepler_k1_discrete_gradient.hpp"
#include "kepler_k2_gauss_2.hpp"
#include "pendulum_k1_exact.hpp"

namespace {

constexpr double period = 2.0 * M_PI;

template <class Scheme>
typename Scheme::parameters kepler_parameters(double e) {
  typename Scheme::parameters P;
  P.e = e;
  return P;
}

template <class Scheme>
struct adaptive_run {
  tfem::integrate_result result;
  double max_dH = 0.0, H0 = 0.0, final_error = 0.0, t_last = 0.0;
  std::size_t observed = 0;
};

// max |H_n - H_0| over the accepted nodes, and the final error against the initial state
// (the exact solution after whole periods of Kepler).
template <class Scheme>
adaptive_run<Scheme> run_adaptive(typename Scheme::parameters P, double T, double h0, tfem::step_tolerances tol,
                                  tfem::step_size_control control = {}) {
  adaptive_run<Scheme> out;
  tfem::cg_stepper<Scheme> stepper(P);
  typename tfem::cg_stepper<Scheme>::state_type z, z0;
  Scheme::initial_state(P, z.data());
  z0 = z;
  out.H0 = Scheme::hamiltonian(P, z.data());
  out.result = tfem::integrate_adaptive(
      stepper, z, 0.0, T, h0, tol,
      [&](const auto& s, double t) {
        out.max_dH = std::fmax(out.max_dH, std::fabs(Scheme::hamiltonian(P, s.data()) - out.H0));
        out.t_last = t;
        ++out.observed;
      },
      control);
  out.final_error = (z - z0).template lpNorm<Eigen::Infinity>();
  return out;
}

// The energy bound of the conservation tests: |H_n - H_0| <= 1e-13 max(1, |H_0|).
double energy_bound(double H0) { return 1e-13 * std::fmax(1.0, std::fabs(H0)); }

TEST(Adaptive, DiscreteGradientKeepsEnergyOnKeplerE09) {
  using S = tfem_generated::kepler_k1_discrete_gradient::scheme;
  const auto r = run_adaptive<S>(kepler_parameters<S>(0.9), 10 * period, 0.01, {1e-6, 1e-6});
  ASSERT_TRUE(r.result.ok()) << r.result.message();
  std::printf("kepler e = 0.9, discrete-gradient, tol 1e-6: %zu steps, %zu rejected, h in [%.3g, %.3g], "
              "max |dH| = %.3g\n",
              r.result.steps, r.result.rejected, r.result.h_min_used, r.result.h_max_used, r.max_dH);
  EXPECT_LE(r.max_dH, energy_bound(r.H0));
  // The pericentre (r = 0.1) needs steps far below the apocentre's (r = 1.9).
  EXPECT_GT(r.result.h_max_used / r.result.h_min_used, 20.0);
}

TEST(Adaptive, DiscreteGradientKeepsEnergyOnTheDoublePendulum) {
  using S = tfem_generated::double_pendulum_k1_discrete_gradient::scheme;
  const auto r = run_adaptive<S>(S::parameters{}, 15.0, 0.05, {1e-5, 1e-5});
  ASSERT_TRUE(r.result.ok()) << r.result.message();
  std::printf("double pendulum, discrete-gradient, tol 1e-5: %zu steps, %zu rejected, max |dH| = %.3g\n",
              r.result.steps, r.result.rejected, r.max_dH);
  EXPECT_LE(r.max_dH, energy_bound(r.H0));
}

TEST(Adaptive, ExactQuadratureKeepsEnergyOnThePendulum) {
  using S = tfem_generated::pendulum_k1_exact::scheme;
  const auto r = run_adaptive<S>(S::parameters{}, 20.0, 0.5, {1e-7, 1e-7});
  ASSERT_TRUE(r.result.ok()) << r.result.message();
  EXPECT_GT(r.result.rejected, 0u) << "h0 = 0.5 is too large for 1e-7: the first step must be retried";
  EXPECT_LE(r.max_dH, energy_bound(r.H0));
}

// The error follows the tolerance, and at equal numbers of steps the adaptive sequence beats
// uniform steps on an eccentric orbit (the point of step size control).
TEST(Adaptive, ErrorFollowsTheToleranceAndBeatsUniformSteps) {
  using S = tfem_generated::kepler_k2_gauss_2::scheme;
  const auto P = kepler_parameters<S>(0.9);
  const auto loose = run_adaptive<S>(P, 4 * period, 0.01, {1e-6, 1e-6});
  const auto tight = run_adaptive<S>(P, 4 * period, 0.01, {1e-9, 1e-9});
  ASSERT_TRUE(loose.result.ok() && tight.result.ok());
  // Step sizes scale as tol^(1/3) (the estimate's order k + 1 = 3), the error as h^4:
  // 1000x in tol is about 10^4 in error; asked here: at least 100x.
  EXPECT_LT(tight.final_error, loose.final_error / 100.0)
      << "loose " << loose.final_error << " tight " << tight.final_error;
  EXPECT_GT(tight.result.steps, loose.result.steps);

  tfem::cg_stepper<S> stepper(P);
  tfem::cg_stepper<S>::state_type z, z0;
  S::initial_state(P, z.data());
  z0 = z;
  const auto uniform = tfem::integrate_n_steps(stepper, z, 0.0, 4 * period / double(tight.result.steps),
                                               tight.result.steps, [](const auto&, double) {});
  ASSERT_TRUE(uniform.ok()) << uniform.message();
  const double uniform_error = (z - z0).lpNorm<Eigen::Infinity>();
  std::printf("kepler e = 0.9, cG(2) gauss:2, 4 periods: %zu adaptive steps (%zu rejected): error %.3g; "
              "the same number of uniform steps: %.3g\n",
              tight.result.steps, tight.result.rejected, tight.final_error, uniform_error);
  EXPECT_LT(tight.final_error, uniform_error / 10.0);
}

TEST(Adaptive, LastStepLandsOnT1AndEveryAcceptedStepIsObserved) {
  using S = tfem_generated::kepler_k2_gauss_2::scheme;
  const double T = 1.2345;
  const auto r = run_adaptive<S>(kepler_parameters<S>(0.6), T, 0.01, {1e-8, 1e-8});
  ASSERT_TRUE(r.result.ok());
  EXPECT_EQ(r.t_last, T);
  EXPECT_EQ(r.observed, r.result.steps + 1);  // the first node and every accepted step
}

TEST(Adaptive, StepBelowHMinIsAnErrorThatSaysSo) {
  using S = tfem_generated::kepler_k2_gauss_2::scheme;
  tfem::step_size_control control;
  control.h_min = 1e-2;  // the pericentre of e = 0.9 needs far less at 1e-12
  const auto r = run_adaptive<S>(kepler_parameters<S>(0.9), period, 0.05, {1e-12, 1e-12}, control);
  EXPECT_EQ(r.result.status, tfem::newton_status::step_size_too_small);
  EXPECT_NE(r.result.message().find("h_min"), std::string::npos) << r.result.message();
  EXPECT_GE(r.result.step_fail, 1u);
}

TEST(Adaptive, MeaninglessArgumentsAreRefusedBeforeStepping) {
  using S = tfem_generated::kepler_k2_gauss_2::scheme;
  tfem::cg_stepper<S> stepper;
  tfem::cg_stepper<S>::state_type z;
  S::initial_state(stepper.parameters(), z.data());
  int observed = 0;
  auto count = [&](const auto&, double) { ++observed; };
  EXPECT_THROW((void)tfem::integrate_adaptive(stepper, z, 0.0, 1.0, 0.0, {}, count), std::invalid_argument);
  EXPECT_THROW((void)tfem::integrate_adaptive(stepper, z, 0.0, 1.0, NAN, {}, count), std::invalid_argument);
  EXPECT_THROW((void)tfem::integrate_adaptive(stepper, z, 0.0, 1.0, 0.1, {0.0, 0.0}, count), std::invalid_argument);
  EXPECT_THROW((void)tfem::integrate_adaptive(stepper, z, 0.0, 1.0, 0.1, {-1e-8, 1e-8}, count), std::invalid_argument);
  tfem::step_size_control control;
  control.h_min = 0.1;
  control.h_max = 0.01;
  EXPECT_THROW((void)tfem::integrate_adaptive(stepper, z, 0.0, 1.0, 0.05, {}, count, control), std::invalid_argument);
  EXPECT_EQ(observed, 0);
}

// A stepper whose error estimate stays at 0.95 of the tolerance whatever the step (as an
// estimate dominated by rounding does at tiny steps): every step is accepted, and each asks
// for a smaller one. Once h reaches h_min the run must end, not creep on at h_min (1e6
// steps here; 1e12 for the default floor, which is how the Pleiades with cG(6), tol 1e-11,
// ran for minutes). With the PI controller h falls by 0.907 per step: from 0.01 it reaches
// 1e-6 after about 95 steps, at t ~ 0.1.
struct constant_estimate_stepper {
  using state_type = Eigen::Vector2d;
  template <class Accept>
  tfem::step_report try_step(state_type& z, double, double, Accept&& accept) {
    const state_type z_end = z, estimate = state_type::Constant(0.95 * 1e-8 * (1.0 + 1.0));
    tfem::step_report r;
    r.committed = accept(z, z_end, estimate, 2);
    return r;
  }
};

TEST(Adaptive, AcceptedStepsPinnedAtTheFloorEndTheRun) {
  constant_estimate_stepper stepper;
  constant_estimate_stepper::state_type z(1.0, 1.0);
  tfem::step_size_control control;
  control.h_min = 1e-6;
  const auto r = tfem::integrate_adaptive(stepper, z, 0.0, 1.0, 0.01, tfem::step_tolerances{1e-8, 1e-8},
                                          [](const auto&, double) {}, control);
  EXPECT_EQ(r.status, tfem::newton_status::step_size_too_small);
  EXPECT_LT(r.steps, 200u);
  EXPECT_GT(r.t_fail, 0.0);
  std::printf("pinned at h_min: ended after %zu accepted steps at t = %.3g: %s\n", r.steps, r.t_fail,
              r.message().c_str());
}

TEST(Adaptive, RejectedStepLeavesStateAndStepperAsTheyWere) {
  using S = tfem_generated::kepler_k2_gauss_2::scheme;
  tfem::cg_stepper<S> a, b;
  tfem::cg_stepper<S>::state_type za, zb;
  S::initial_state(a.parameters(), za.data());
  zb = za;
  // Two identical steppers; one is offered a step that its acceptance test refuses first.
  ASSERT_EQ(a.do_step(za, 0.0, 0.01).status, tfem::newton_status::converged);
  ASSERT_EQ(b.do_step(zb, 0.0, 0.01).status, tfem::newton_status::converged);
  const auto before = zb;
  const auto refused = b.try_step(zb, 0.01, 0.5, [](const auto&, const auto&, const auto&, int) { return false; });
  EXPECT_EQ(refused.status, tfem::newton_status::converged);
  EXPECT_FALSE(refused.committed);
  EXPECT_TRUE((zb.array() == before.array()).all());
  // The next step continues the same history: bit-identical to the stepper never refused.
  ASSERT_EQ(a.do_step(za, 0.01, 0.01).status, tfem::newton_status::converged);
  ASSERT_EQ(b.do_step(zb, 0.01, 0.01).status, tfem::newton_status::converged);
  EXPECT_TRUE((za.array() == zb.array()).all());
}

// do_step leaves out what only an acceptance test needs (cg_stepper::accept_every_element);
// it must stay the same step as try_step with a test that takes every element, to the bit:
// state, iteration counts and the next step's predictor (the element it keeps).
template <class S>
void expect_do_step_is_try_step_accepting_everything(double h, int steps) {
  tfem::cg_stepper<S> a, b;
  typename tfem::cg_stepper<S>::state_type za, zb;
  S::initial_state(a.parameters(), za.data());
  zb = za;
  double t = 0.0;
  for (int n = 0; n < steps; ++n, t += h) {
    const auto ra = a.do_step(za, t, h);
    const auto rb = b.try_step(zb, t, h, [](const auto&, const auto&, const auto&, int) { return true; });
    ASSERT_EQ(ra.status, tfem::newton_status::converged);
    ASSERT_EQ(rb.status, tfem::newton_status::converged);
    EXPECT_TRUE(rb.committed);
    EXPECT_EQ(ra.sweeps, rb.sweeps);
    EXPECT_EQ(ra.iterations, rb.iterations);
    ASSERT_TRUE((za.array() == zb.array()).all()) << "step " << n;
    ASSERT_TRUE((a.compensation().array() == b.compensation().array()).all()) << "step " << n;
  }
}

TEST(Adaptive, DoStepIsTryStepThatAcceptsEverything) {
  expect_do_step_is_try_step_accepting_everything<tfem_generated::kepler_k2_gauss_2::scheme>(0.01, 500);
  // (26) with the extended refinement: the other path through the step.
  expect_do_step_is_try_step_accepting_everything<tfem_generated::pendulum_k1_exact::scheme>(0.1, 500);
}

}  // namespace
