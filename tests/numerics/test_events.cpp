// Events (tfem/events.hpp): sign changes of the model's [events] functions located on the
// element polynomial (43). The pendulum released from the horizontal passes its lowest point
// q = 0 at T/4, 3T/4, 5T/4, ... with T = 4 K(k) / omega, k = sin(q0 / 2) (paper section 4);
// the Henon-Heiles section q1 = 0, p1 > 0 (models/henon_heiles.toml) is a rising event.
#include <gtest/gtest.h>

#include <array>
#include <boost/math/special_functions/ellint_1.hpp>
#include <cmath>
#include <cstdio>
#include <tfem/cg_stepper.hpp>
#include <tfem/events.hpp>
#include <tfem/integrate.hpp>
#include <tfem/integrate_adaptive.hpp>
#include <vector>

#include "henon_heiles_k3_exact.hpp"
#include "pendulum_k3_gauss_3.hpp"

namespace {

using pendulum = tfem_generated::pendulum_k3_gauss_3::scheme;
using stepper_type = tfem::cg_stepper<pendulum>;
using hit_type = tfem::event_detector<pendulum>::hit_type;

double exact_period() {
  const double k = std::sin(M_PI / 4), omega = std::sqrt(9.81);
  return 4.0 * boost::math::ellint_1(k) / omega;
}

// The pendulum's events over one integrate loop: loop(stepper, z, observer) runs it.
template <class Loop>
std::vector<hit_type> pendulum_events(Loop&& loop, tfem::integrate_result& result) {
  stepper_type stepper;
  stepper_type::state_type z;
  pendulum::initial_state(stepper.parameters(), z.data());
  tfem::event_detector<pendulum> events(stepper.parameters());
  std::vector<hit_type> hits;
  auto on_hit = [&](const hit_type& hit) { hits.push_back(hit); };
  result = loop(stepper, z, tfem::observe_events(events, stepper, on_hit, [](const auto&, double) {}));
  EXPECT_TRUE(result.ok()) << result.message();
  EXPECT_FALSE(result.stopped);
  return hits;
}

// Over [0, t1] with steps h (integrate_const).
std::vector<hit_type> pendulum_events(double h, double t1) {
  tfem::integrate_result result;
  return pendulum_events(
      [&](stepper_type& s, stepper_type::state_type& z, auto observer) {
        return tfem::integrate_const(s, z, 0.0, t1, h, observer);
      },
      result);
}

// cG(3) gauss:3, h = 0.01: between the nodes the element polynomial is O(h^4) accurate, but
// at q = 0 the acceleration -g sin q vanishes, and the crossing times come out within 1e-11
// (measured 6e-12 for the period); the bound is 1e-10.
TEST(Events, PendulumPeriodFromTheLowestPointCrossings) {
  const double T = exact_period();
  const auto hits = pendulum_events(0.01, 2.6 * T);
  ASSERT_EQ(hits.size(), 5u);  // T/4, 3T/4, 5T/4, 7T/4, 9T/4
  double worst_time = 0.0, worst_period = 0.0;
  for (std::size_t i = 0; i < hits.size(); ++i) {
    worst_time = std::fmax(worst_time, std::fabs(hits[i].t - (0.25 + 0.5 * double(i)) * T));
    if (i >= 2) worst_period = std::fmax(worst_period, std::fabs(hits[i].t - hits[i - 2].t - T));
    EXPECT_NEAR(hits[i].t, (0.25 + 0.5 * double(i)) * T, 1e-10) << i;
    // Alternating directions: p < 0 on the way down from pi/2, then p > 0, ...
    EXPECT_EQ(hits[i].z(1) < 0, i % 2 == 0) << i;
    // The state is the polynomial's at the located time: q = 0 up to the bracket's width
    // (4 ulps of t) times |dq/dt| <= sqrt(2 g) = 4.43.
    EXPECT_LE(std::fabs(hits[i].z(0)), 4.0 * 4.43 * 8.9e-16) << i;
  }
  std::printf("pendulum cG(3) gauss:3 h = 0.01: max crossing-time error %.2e, max period error %.2e\n",
              worst_time, worst_period);
  EXPECT_NEAR(hits[2].t - hits[0].t, T, 1e-10);
  EXPECT_NEAR(hits[3].t - hits[1].t, T, 1e-10);
  EXPECT_NEAR(hits[4].t - hits[2].t, T, 1e-10);
}

// The same crossings, whatever the steps: with step size control (tol 1e-12) within 1e-11
// of the exact times (measured 7e-15: the controller takes 12 000 steps, far below h = 0.01).
TEST(Events, AdaptiveStepsFindTheSameCrossings) {
  const double T = exact_period();
  tfem::integrate_result result;
  const auto hits = pendulum_events(
      [&](stepper_type& s, stepper_type::state_type& z, auto observer) {
        return tfem::integrate_adaptive(s, z, 0.0, 2.1 * T, 0.01, {1e-12, 1e-12}, observer);
      },
      result);
  ASSERT_TRUE(result.ok()) << result.message();
  ASSERT_EQ(hits.size(), 4u);
  double worst = 0.0;
  for (std::size_t i = 0; i < hits.size(); ++i) {
    EXPECT_NEAR(hits[i].t, (0.25 + 0.5 * double(i)) * T, 1e-11) << i;
    worst = std::fmax(worst, std::fabs(hits[i].t - (0.25 + 0.5 * double(i)) * T));
  }
  std::printf("pendulum cG(3) gauss:3 tol 1e-12: %zu steps, max crossing-time error %.2e\n", result.steps, worst);
}

// A scheme like the pendulum's whose one event counts rising crossings only and ends the run:
// the same generated kernels, other [events] attributes.
struct rising_terminal_pendulum : pendulum {
  static constexpr std::array<int, 1> event_directions{+1};
  static constexpr std::array<bool, 1> event_terminal{true};
};

TEST(Events, TerminalRisingEventStopsTheLoopOnTheEvent) {
  const double T = exact_period();
  using stepper2 = tfem::cg_stepper<rising_terminal_pendulum>;
  stepper2 stepper;
  stepper2::state_type z;
  rising_terminal_pendulum::initial_state(stepper.parameters(), z.data());
  tfem::event_detector<rising_terminal_pendulum> events(stepper.parameters());
  std::vector<hit_type> hits;
  std::vector<double> observed;
  auto on_hit = [&](const hit_type& hit) { hits.push_back(hit); };
  auto observer = [&](const stepper2::state_type&, double t) { observed.push_back(t); };
  const auto result = tfem::integrate_const(stepper, z, 0.0, 3.0 * T, 0.01,
                                            tfem::observe_events(events, stepper, on_hit, observer));
  ASSERT_TRUE(result.ok()) << result.message();
  EXPECT_TRUE(result.stopped);
  ASSERT_TRUE(events.stopped());
  // The falling crossing at T/4 is not counted; the rising one at 3T/4 ends the run.
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].t, 0.75 * T, 1e-10);
  EXPECT_GT(hits[0].z(1), 0.0);
  EXPECT_EQ(events.terminal_hit().t, hits[0].t);
  // The observer's last node is the event, and no step beyond the one that holds it was taken.
  EXPECT_EQ(observed.back(), hits[0].t);
  EXPECT_EQ(result.steps, std::size_t(std::ceil(0.75 * T / 0.01)));
}

// An observer returning bool ends any of the loops where it returns false; void ones never do.
TEST(Events, ObserverReturningFalseStopsTheLoop) {
  stepper_type stepper;
  stepper_type::state_type z;
  pendulum::initial_state(stepper.parameters(), z.data());
  int calls = 0;
  const auto r = tfem::integrate_n_steps(stepper, z, 0.0, 0.01, 100, [&](const auto&, double) { return ++calls < 6; });
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.steps, 5u);  // the initial node and five steps
  pendulum::initial_state(stepper.parameters(), z.data());
  stepper.reset();
  const auto all = tfem::integrate_n_steps(stepper, z, 0.0, 0.01, 100, [&](const auto&, double) {});
  EXPECT_FALSE(all.stopped);
  EXPECT_EQ(all.steps, 100u);
}

// Henon & Heiles' section: every point has q1 = 0 and p1 > 0, and the energy on the section
// is the run's, H = 1/8 (exact scheme: to round-off at the nodes; at an event the polynomial
// between nodes, O(h^4) with k = 3).
TEST(Events, HenonHeilesSectionPointsLieOnTheSection) {
  using hh = tfem_generated::henon_heiles_k3_exact::scheme;
  tfem::cg_stepper<hh> stepper;
  tfem::cg_stepper<hh>::state_type z;
  hh::initial_state(stepper.parameters(), z.data());
  tfem::event_detector<hh> events(stepper.parameters());
  std::vector<tfem::event_detector<hh>::hit_type> hits;
  auto on_hit = [&](const auto& hit) { hits.push_back(hit); };
  const auto result = tfem::integrate_const(stepper, z, 0.0, 200.0, 0.05,
                                            tfem::observe_events(events, stepper, on_hit, [](const auto&, double) {}));
  ASSERT_TRUE(result.ok()) << result.message();
  // The start (q1 = 0, p1 > 0) is on the section but not a crossing; one return per
  // revolution of about 2 pi in q1 (the linear frequency is 1).
  EXPECT_GT(hits.size(), 25u);
  EXPECT_LT(hits.size(), 35u);
  for (const auto& hit : hits) {
    // q1 = 0 to the bracket's width (4 ulps of t <= 8 eps t) times dq1/dt = p1.
    EXPECT_LE(std::fabs(hit.z(0)), 8.0 * 2.23e-16 * std::fmax(1.0, hit.t) * hit.z(2));
    EXPECT_GT(hit.z(2), 0.0);
    EXPECT_NEAR(hh::hamiltonian(stepper.parameters(), hit.z.data()), 0.125, 1e-8);
  }
}

// locate_crossing on a function with a known root, both directions, to the bracket's width.
TEST(Events, LocateCrossingReachesTheRootToAFewUlps) {
  auto f = [](double t) { return std::cos(t) - 0.3; };  // falling through 0 at acos(0.3)
  const double root = std::acos(0.3);
  const double t = tfem::locate_crossing(f, 0.5, 2.0, f(0.5), f(2.0), -1);
  EXPECT_NEAR(t, root, 4 * 2.3e-16);
  EXPECT_LE(f(t), 0.0);  // on the crossed side
  auto g = [](double t) { return t * t * t - 2.0; };  // rising at 2^(1/3)
  const double s = tfem::locate_crossing(g, 0.0, 3.0, g(0.0), g(3.0), 0);
  EXPECT_NEAR(s, std::cbrt(2.0), 4 * 2.3e-16);
  EXPECT_GE(g(s), 0.0);
  EXPECT_TRUE(tfem::crosses(+1, -1.0, 0.0));
  EXPECT_FALSE(tfem::crosses(+1, 0.0, 1.0));  // leaving the surface is not a crossing
  EXPECT_FALSE(tfem::crosses(-1, -1.0, 1.0));
  EXPECT_TRUE(tfem::crosses(0, 1.0, -1.0));
}

}  // namespace
