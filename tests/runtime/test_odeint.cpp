// tfem::odeint_stepper (tfem/odeint.hpp) driven by Boost.Odeint's own loops, on the committed
// cG(2) + gauss:2 pendulum (generated/pendulum_k2_gauss_2.hpp). The reference is always a
// plain loop of cg_stepper::do_step with the step sizes odeint is documented to take: the
// adaptor adds no arithmetic, so states agree bit for bit unless a test says otherwise.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <tfem/integrate.hpp>
#include <tfem/odeint.hpp>
#include <type_traits>
#include <vector>

#include "pendulum_exact.hpp"
#include "pendulum_k2_gauss_2.hpp"

namespace {

namespace odeint = boost::numeric::odeint;
using scheme = tfem_generated::pendulum_k2_gauss_2::scheme;
using adaptor = tfem::odeint_stepper<scheme>;
using stepper = tfem::cg_stepper<scheme>;
using state = adaptor::state_type;

state initial() {
  state z;
  scheme::initial_state(scheme::parameters{}, z.data());
  return z;
}

// Bit-for-bit equality of two states (EXPECT_EQ on Eigen matrices would compare with
// operator== into a matrix of bools).
::testing::AssertionResult same_bits(const state& a, const state& b) {
  for (int i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i]))
      return ::testing::AssertionFailure() << "component " << i << ": " << a[i] << " vs " << b[i] << " (diff "
                                           << a[i] - b[i] << ")";
  return ::testing::AssertionSuccess();
}

struct recorder {
  std::vector<double>* times;
  std::vector<state>* states;
  void operator()(const state& z, double t) const {
    times->push_back(t);
    states->push_back(z);
  }
};

// The reference: do_step with h at t0 + i h, states at every node.
std::vector<state> reference_loop(stepper& s, state& z, double t0, double h, int n) {
  std::vector<state> nodes{z};
  for (int i = 0; i < n; ++i) {
    const tfem::step_report r = s.do_step(z, t0 + double(i) * h, h);
    EXPECT_EQ(r.status, tfem::newton_status::converged) << "reference step " << i;
    nodes.push_back(z);
  }
  return nodes;
}

TEST(OdeintAdaptor, HasTheStepperConceptsTypes) {
  static_assert(std::is_same_v<adaptor::stepper_category, odeint::stepper_tag>);
  static_assert(std::is_same_v<adaptor::state_type, stepper::state_type>);
  static_assert(std::is_same_v<adaptor::deriv_type, stepper::state_type>);
  static_assert(std::is_same_v<adaptor::value_type, double>);
  static_assert(std::is_same_v<adaptor::time_type, double>);
  static_assert(std::is_same_v<odeint::base_tag<adaptor::stepper_category>::type, odeint::stepper_tag>);
  static_assert(adaptor::degree == 2);
  adaptor a;
  EXPECT_TRUE(same_bits(a.initial_state(), initial()));
  EXPECT_EQ(a.stepper().options().iteration, stepper::default_options().iteration);
}

// T = 8, dt = 0.05: odeint steps while t + dt <= T + 2.2e-16 with t = i dt, which holds
// for i = 0..159 (159 * 0.05 + 0.05 rounds to 8): 160 steps of exactly dt, observer at the
// 161 nodes i * dt, computed as 0 + i * dt like the reference.
TEST(OdeintAdaptor, IntegrateConstEqualsADoStepLoopBitForBit) {
  const double T = 8.0, dt = 0.05;
  const int n = 160;
  std::vector<double> times;
  std::vector<state> states;
  adaptor a;
  state z = a.initial_state();
  const std::size_t steps = odeint::integrate_const(a, tfem::no_system{}, z, 0.0, T, dt, recorder{&times, &states});
  EXPECT_EQ(steps, std::size_t(n));

  stepper s;
  state y = initial();
  const std::vector<state> nodes = reference_loop(s, y, 0.0, dt, n);
  ASSERT_EQ(times.size(), std::size_t(n + 1));
  for (int i = 0; i <= n; ++i) {
    EXPECT_EQ(times[i], 0.0 + double(i) * dt) << "node " << i;
    EXPECT_TRUE(same_bits(states[i], nodes[i])) << "node " << i;
  }
  EXPECT_EQ(times.back(), T);
  EXPECT_TRUE(same_bits(z, y));
  EXPECT_TRUE(same_bits(z, nodes.back()));

  // tfem::integrate_const takes the same steps except the last, t1 - t_159 instead of dt:
  // those differ by at most an ulp of 8 (1.8e-15), which moves the end state by at most
  // |f| * 1.8e-15 < 1.8e-14 (|dp/dt| = g |sin q| <= 9.81, |dq/dt| = |p| <= 4.5); measured 4.4e-16.
  stepper s2;
  state w = initial();
  const auto r = tfem::integrate_const(s2, w, 0.0, T, dt, [](const state&, double) {});
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r.steps, std::size_t(n));
  EXPECT_LE((w - z).cwiseAbs().maxCoeff(), 1.8e-14);
}

// The difference documented at tfem::integrate_const: odeint's integrate_const tests
// t + dt <= t1 to an absolute 2.2e-16 and never shortens a step. T = 3, dt = 0.1:
// 29 * 0.1 = 2.9000000000000004 and + 0.1 gives 3.0000000000000004 > 3 + eps, so it stops
// after 29 steps, short of T; so does its overload without an observer (the same loop).
// tfem's takes (3 - 0) / 0.1 as the integer 30 (to 1e-9) and ends on 3.
TEST(OdeintAdaptor, IntegrateConstMayStopAStepBeforeT1) {
  const double T = 3.0, dt = 0.1;
  std::vector<double> times;
  std::vector<state> states;
  adaptor a;
  state z = a.initial_state();
  EXPECT_EQ(odeint::integrate_const(a, tfem::no_system{}, z, 0.0, T, dt, recorder{&times, &states}), 29u);
  ASSERT_EQ(times.size(), 30u);
  EXPECT_EQ(times.back(), 29 * dt);
  EXPECT_EQ(times.back(), 2.9000000000000004);

  adaptor b;
  state x = b.initial_state();
  EXPECT_EQ(odeint::integrate_const(b, tfem::no_system{}, x, 0.0, T, dt), 29u);
  EXPECT_TRUE(same_bits(x, z));

  std::vector<double> tfem_times;
  stepper s;
  state w = initial();
  const auto r = tfem::integrate_const(s, w, 0.0, T, dt, [&](const state&, double t) { tfem_times.push_back(t); });
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r.steps, 30u);
  ASSERT_EQ(tfem_times.size(), 31u);
  EXPECT_EQ(tfem_times.back(), T);
  // The first 29 steps are the same (h = dt at the same nodes).
  for (std::size_t i = 0; i < times.size(); ++i) EXPECT_EQ(tfem_times[i], times[i]) << "node " << i;
  EXPECT_FALSE(same_bits(z, w));
}

// The one integrate_const of Boost 1.74 that lands on t1: with a max_step_checker and no
// observer it hands over to integrate_adaptive, which adds a last step of t1 - 29 dt: exactly
// tfem's last step (t1 - t_29, t_29 = 0 + 29 dt), so with std::ref (one history) the two agree
// bit for bit.
TEST(OdeintAdaptor, CheckedIntegrateConstWithoutObserverLandsOnT1) {
  const double T = 3.0, dt = 0.1;
  adaptor a;
  state z = a.initial_state();
  EXPECT_EQ(odeint::integrate_const(std::ref(a), tfem::no_system{}, z, 0.0, T, dt, odeint::null_observer(),
                                    odeint::max_step_checker()),
            30u);
  stepper s;
  state w = initial();
  const auto r = tfem::integrate_const(s, w, 0.0, T, dt, [](const state&, double) {});
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_TRUE(same_bits(z, w));
}

// Not a multiple: odeint's integrate_adaptive (stepper_tag) = integrate_const + one step of
// t1 - n dt to land on t1, observed at t1; tfem's integrate_const takes the same steps at the
// same nodes (t0 + i h, last t1 - t_{n-1}). With std::ref the two agree bit for bit. Given the
// stepper by value, odeint's integrate_adaptive hands a copy to its integrate_const and takes
// the last step with its own copy, which has no history (explicit Euler predictor, no
// compensation): the last node is then only equal to within round-off (measured 1 ulp of p).
TEST(OdeintAdaptor, IntegrateAdaptiveLandsOnT1LikeTfemsIntegrateConst) {
  const double T = 1.0, dt = 0.3;
  std::vector<double> times;
  std::vector<state> states;
  adaptor a;
  state z = a.initial_state();
  EXPECT_EQ(odeint::integrate_adaptive(std::ref(a), tfem::no_system{}, z, 0.0, T, dt, recorder{&times, &states}), 4u);

  std::vector<double> tfem_times;
  std::vector<state> tfem_states;
  stepper s;
  state w = initial();
  const auto r = tfem::integrate_const(s, w, 0.0, T, dt, recorder{&tfem_times, &tfem_states});
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r.steps, 4u);
  ASSERT_EQ(times.size(), 5u);
  ASSERT_EQ(tfem_times.size(), 5u);
  for (std::size_t i = 0; i < times.size(); ++i) {
    EXPECT_EQ(times[i], tfem_times[i]) << "node " << i;
    EXPECT_TRUE(same_bits(states[i], tfem_states[i])) << "node " << i;
  }
  EXPECT_EQ(times.back(), T);
  EXPECT_TRUE(same_bits(z, w));

  adaptor b;
  state x = b.initial_state();
  EXPECT_EQ(odeint::integrate_adaptive(b, tfem::no_system{}, x, 0.0, T, dt), 4u);
  // Both solve the last element to round-off (increments of ~0.5): a few eps apart at most.
  EXPECT_LE((x - w).cwiseAbs().maxCoeff(), 8 * std::numeric_limits<double>::epsilon());
}

// Odeint copies the stepper it is given; std::ref keeps the predictor history and the Kahan
// compensation in the caller's object, so two calls over [0, 1] and [1, 2] are one history:
// the same as 40 do_steps of one cg_stepper, compensation included. By value, the caller's
// adaptor is never stepped.
TEST(OdeintAdaptor, StdRefKeepsTheHistoryAcrossCalls) {
  const double dt = 0.05;  // 20 steps per unit interval: 19 * 0.05 + 0.05 rounds to 1, and
                           // 1 + 19 * 0.05 + 0.05 to 2
  adaptor a;
  state z = a.initial_state();
  EXPECT_EQ(odeint::integrate_const(std::ref(a), tfem::no_system{}, z, 0.0, 1.0, dt, [](const state&, double) {}),
            20u);
  EXPECT_EQ(odeint::integrate_const(std::ref(a), tfem::no_system{}, z, 1.0, 2.0, dt, [](const state&, double) {}),
            20u);

  stepper s;
  state y = initial();
  reference_loop(s, y, 0.0, dt, 40);
  EXPECT_TRUE(same_bits(z, y));
  EXPECT_TRUE(same_bits(a.stepper().compensation(), s.compensation()));
  EXPECT_TRUE(same_bits(a.stepper().last_element().col(adaptor::degree), z));
  EXPECT_EQ(a.last_report().status, tfem::newton_status::converged);
  EXPECT_GT(a.last_report().iterations + a.last_report().sweeps, 0);

  adaptor by_value;
  state x = by_value.initial_state();
  EXPECT_EQ(odeint::integrate_const(by_value, tfem::no_system{}, x, 0.0, 1.0, dt, [](const state&, double) {}), 20u);
  EXPECT_EQ(by_value.last_report().iterations + by_value.last_report().sweeps, 0);  // default report: no step
  EXPECT_TRUE(same_bits(by_value.stepper().compensation(), state::Zero()));
}

// With a max_step_checker odeint wraps the stepper in its checked_stepper (which needs the
// concept's typedefs, deriv_type included); the steps are the same.
TEST(OdeintAdaptor, CheckedIntegrateConstAndIntegrateNSteps) {
  const double dt = 0.1;
  adaptor a;
  state z = a.initial_state();
  std::vector<double> times;
  std::vector<state> states;
  EXPECT_EQ(odeint::integrate_const(a, tfem::no_system{}, z, 0.0, 1.0, dt, recorder{&times, &states},
                                    odeint::max_step_checker(10)),
            10u);
  EXPECT_EQ(times.size(), 11u);

  adaptor b;
  state x = b.initial_state();
  const double t_end = odeint::integrate_n_steps(b, tfem::no_system{}, x, 0.0, dt, 10, [](const state&, double) {});
  EXPECT_EQ(t_end, 0.0 + 10.0 * dt);

  stepper s;
  state y = initial();
  reference_loop(s, y, 0.0, dt, 10);
  EXPECT_TRUE(same_bits(z, y));
  EXPECT_TRUE(same_bits(x, y));
}

// dt larger than every interval: one step per interval, h = t_{i+1} - t_i (exact here by
// Sterbenz, each t_{i+1} / t_i <= 2), observed at exactly the given times: the steps and
// states of tfem::integrate_times.
TEST(OdeintAdaptor, IntegrateTimesObservesTheGivenTimes) {
  const std::vector<double> mesh{0.0, 0.1, 0.15, 0.3, 0.31, 0.5};
  std::vector<double> times;
  std::vector<state> states;
  adaptor a;
  state z = a.initial_state();
  EXPECT_EQ(odeint::integrate_times(a, tfem::no_system{}, z, mesh.begin(), mesh.end(), 1.0, recorder{&times, &states}),
            5u);
  EXPECT_EQ(times, mesh);

  std::vector<double> tfem_times;
  std::vector<state> tfem_states;
  stepper s;
  state w = initial();
  const auto r = tfem::integrate_times(s, w, mesh.begin(), mesh.end(), recorder{&tfem_times, &tfem_states});
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(tfem_times, mesh);
  ASSERT_EQ(states.size(), tfem_states.size());
  for (std::size_t i = 0; i < states.size(); ++i) EXPECT_TRUE(same_bits(states[i], tfem_states[i])) << "node " << i;
}

// dt smaller than the intervals: odeint subdivides each into steps of dt and a shorter last
// one (0.2, 0.2, 0.1 twice), observing only the given times. The reference repeats odeint's
// arithmetic (h = min(dt, t_next - t), t += h, restart at every given time).
TEST(OdeintAdaptor, IntegrateTimesSubdividesLongIntervals) {
  const std::vector<double> mesh{0.0, 0.5, 1.0};
  const double dt = 0.2;
  std::vector<double> times;
  std::vector<state> states;
  adaptor a;
  state z = a.initial_state();
  EXPECT_EQ(odeint::integrate_times(a, tfem::no_system{}, z, mesh.begin(), mesh.end(), dt, recorder{&times, &states}),
            6u);
  EXPECT_EQ(times, mesh);

  stepper s;
  state y = initial();
  std::vector<double> hs;
  for (std::size_t i = 0; i + 1 < mesh.size(); ++i) {
    double t = mesh[i];
    while (mesh[i + 1] - t > std::numeric_limits<double>::epsilon()) {
      const double h = std::fmin(dt, mesh[i + 1] - t);
      const tfem::step_report rep = s.do_step(y, t, h);
      EXPECT_EQ(rep.status, tfem::newton_status::converged);
      hs.push_back(h);
      t += h;
    }
    EXPECT_TRUE(same_bits(states[i + 1], y)) << "at t = " << mesh[i + 1];
  }
  ASSERT_EQ(hs.size(), 6u);
  EXPECT_NEAR(hs[2], 0.1, 1e-15);
  EXPECT_NEAR(hs[5], 0.1, 1e-15);
  EXPECT_TRUE(same_bits(z, y));
}

// cG(2) with gauss:2 is 2-stage Gauss (order 4 at the nodes). Over T = 8 from q0 = pi/2,
// with dt = 0.04 and 0.02 (200 and 400 steps, both ending on 8: 199 * 0.04 + 0.04 and
// 399 * 0.02 + 0.02 round to 8), the error must fall by 2^4: the observed order is within
// 0.05 of 4 (measured 3.998), and the error at 0.02 is below the h^4 extrapolation of the one
// at 0.04, e(0.04) / 16, by no more than 5% (the next term is O(h^6): 4x smaller relative
// at half the step; measured +0.3%), and so below 6e-7 (measured 5.58e-7).
TEST(OdeintAdaptor, EndErrorIsFourthOrder) {
  const tfem_test::pendulum_exact exact;
  const double T = 8.0;
  auto end_error = [&](double dt, std::size_t expected_steps) {
    adaptor a;
    state z = a.initial_state();
    EXPECT_EQ(odeint::integrate_const(a, tfem::no_system{}, z, 0.0, T, dt, [](const state&, double) {}),
              expected_steps);
    return std::fmax(std::fabs(z[0] - exact.q(T)), std::fabs(z[1] - exact.p(T)));
  };
  const double e_coarse = end_error(0.04, 200), e_fine = end_error(0.02, 400);
  const double order = std::log2(e_coarse / e_fine);
  std::printf("end error at T = 8: %.4e (dt = 0.04), %.4e (dt = 0.02), observed order %.4f\n", e_coarse, e_fine,
              order);
  EXPECT_NEAR(order, 4.0, 0.05);
  EXPECT_LE(e_fine, 1.05 * e_coarse / 16.0);
  EXPECT_LT(e_fine, 6e-7);
}

// A NaN initial state: the first element fails (non_finite), the exception carries the
// report cg_stepper gives for the same step, t = 0 and h = dt, and the state is unchanged;
// the observer saw only t = 0.
TEST(OdeintAdaptor, NonFiniteInitialStateThrowsStepFailed) {
  const state z0(std::numeric_limits<double>::quiet_NaN(), 0.0);
  stepper s;
  state y = z0;
  const tfem::step_report direct = s.do_step(y, 0.0, 0.1);
  ASSERT_EQ(direct.status, tfem::newton_status::non_finite);

  std::vector<double> times;
  std::vector<state> states;
  adaptor a;
  state z = z0;
  try {
    (void)odeint::integrate_const(std::ref(a), tfem::no_system{}, z, 0.0, 1.0, 0.1, recorder{&times, &states});
    FAIL() << "no exception";
  } catch (const tfem::step_failed& e) {
    EXPECT_EQ(e.status(), tfem::newton_status::non_finite);
    EXPECT_EQ(e.report().used, direct.used);
    EXPECT_EQ(e.report().iterations, direct.iterations);
    EXPECT_EQ(e.t(), 0.0);
    EXPECT_EQ(e.h(), 0.1);
    EXPECT_NE(std::string(e.what()).find("non_finite"), std::string::npos) << e.what();
  }
  EXPECT_EQ(a.last_report().status, tfem::newton_status::non_finite);
  EXPECT_TRUE(std::isnan(z[0]));
  EXPECT_EQ(z[1], 0.0);
  EXPECT_EQ(times, std::vector<double>{0.0});
}

// Two steps of 0.1, then an element of length 20 (8.4 periods of 2.37 s at q0 = pi/2):
// Newton does not converge (max_iterations, after the automatic fixed point and simplified
// Newton gave up). Not every huge step fails: from the same history h = 10 or 50 "converge"
// to spurious far-away solutions, which no step report can tell (the energy would); h = 20 is
// one that fails, and the test first checks that directly. The exception says where (t = 0.2,
// the given time, from which odeint starts the element) and carries the report of the same
// step taken directly after the same history; odeint's state is left at t = 0.2, as the last
// observer call saw it.
TEST(OdeintAdaptor, HugeStepThrowsStepFailedWithTheReport) {
  const std::vector<double> mesh{0.0, 0.1, 0.2, 20.2};
  stepper s;
  state y = initial();
  reference_loop(s, y, 0.0, 0.1, 2);
  const state before = y;
  const double h_huge = 20.2 - 0.2;
  const tfem::step_report direct = s.do_step(y, 0.2, h_huge);
  ASSERT_EQ(direct.status, tfem::newton_status::max_iterations);
  EXPECT_TRUE(same_bits(y, before));  // cg_stepper leaves z unchanged on failure

  std::vector<double> times;
  std::vector<state> states;
  adaptor a;
  state z = a.initial_state();
  bool thrown = false;
  try {
    (void)odeint::integrate_times(a, tfem::no_system{}, z, mesh.begin(), mesh.end(), 100.0,
                                  recorder{&times, &states});
  } catch (const tfem::step_failed& e) {
    thrown = true;
    EXPECT_EQ(e.status(), tfem::newton_status::max_iterations);
    EXPECT_EQ(e.t(), 0.2);
    EXPECT_EQ(e.h(), h_huge);
    EXPECT_EQ(e.report().used, direct.used);
    EXPECT_EQ(e.report().iterations, direct.iterations);
    EXPECT_EQ(e.report().sweeps, direct.sweeps);
    EXPECT_EQ(e.report().residual_norm, direct.residual_norm);
  }
  EXPECT_TRUE(thrown);
  EXPECT_EQ(times, (std::vector<double>{0.0, 0.1, 0.2}));
  EXPECT_TRUE(same_bits(z, before));
  EXPECT_TRUE(same_bits(states.back(), before));
}

}  // namespace
