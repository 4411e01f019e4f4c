// Tests of the runtime (stepper, Newton, integrate loops, observers) against the
// hand-written pendulum scheme (cG(1), implicit midpoint), mock_pendulum_k1_midpoint.hpp.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "mock_pendulum_k1_midpoint.hpp"
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>
#include <tfem/observers.hpp>

// Counting global allocation, to check that do_step never touches the heap.
// (gcc cannot see that these operator delete overloads pair with the malloc above.)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
static std::atomic<long> allocations{0};
void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, std::align_val_t align) {
  ++allocations;
  const std::size_t a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) { return operator new(size, align); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace {

using scheme = tfem_generated::pendulum_k1_midpoint::scheme;
using stepper_type = tfem::cg_stepper<scheme>;
using state = stepper_type::state_type;

state initial_state() {
  state z;
  scheme::initial_state(scheme::parameters{}, z.data());
  return z;
}

auto ignore = [](const state&, double) {};

double energy_error(double h, double T) {
  stepper_type stepper;
  state z = initial_state();
  tfem::energy_monitor<scheme> energy(stepper.parameters());
  const auto result = tfem::integrate_const(stepper, z, 0.0, T, h, energy);
  EXPECT_TRUE(result.ok()) << result.message();
  return energy.e_H();
}

TEST(CgStepper, OneStepSolvesTheMidpointEquations) {
  const scheme::parameters P;
  const double h = 0.1;
  stepper_type stepper(P);
  const state z1 = initial_state();
  state z = z1;
  const tfem::step_report report = stepper.do_step(z, 0.0, h);
  ASSERT_EQ(report.status, tfem::newton_status::converged);
  EXPECT_LE(report.iterations, 5);

  const double q_mid = 0.5 * (z1(0) + z(0)), p_mid = 0.5 * (z1(1) + z(1));
  EXPECT_NEAR(z(0) - z1(0), h * p_mid / (P.m * P.l * P.l), 1e-14);
  EXPECT_NEAR(z(1) - z1(1), -h * P.m * P.g * P.l * std::sin(q_mid), 1e-14);

  const auto& element = stepper.last_element();
  EXPECT_EQ(element.col(0), z1);
  EXPECT_NEAR((element.col(1) - z).lpNorm<Eigen::Infinity>(), 0.0, 1e-15);
}

TEST(CgStepper, PredictorDoesNotChangeTheSolution) {
  stepper_type continued, restarted;
  state a = initial_state(), b = a;
  for (int n = 0; n < 50; ++n) {
    ASSERT_EQ(continued.do_step(a, 0.1 * n, 0.1).status, tfem::newton_status::converged);
    restarted.reset();
    ASSERT_EQ(restarted.do_step(b, 0.1 * n, 0.1).status, tfem::newton_status::converged);
  }
  EXPECT_NEAR((a - b).lpNorm<Eigen::Infinity>(), 0.0, 1e-11);
}

TEST(CgStepper, MidpointEnergyErrorIsSecondOrder) {
  const double coarse = energy_error(0.1, 8.0), fine = energy_error(0.05, 8.0);
  const double exponent = std::log2(coarse / fine);
  EXPECT_NEAR(exponent, 2.0, 0.2) << "e_H(0.1) = " << coarse << ", e_H(0.05) = " << fine;
}

TEST(CgStepper, FailureIsReportedAndLeavesTheStateUnchanged) {
  tfem::newton_options options;
  options.iteration = tfem::iteration_kind::newton;  // one Newton iteration cannot reach round-off
  options.max_iterations = 1;
  stepper_type stepper(scheme::parameters{}, options);
  const state z0 = initial_state();
  state z = z0;
  const tfem::step_report report = stepper.do_step(z, 0.0, 0.1);
  EXPECT_EQ(report.status, tfem::newton_status::max_iterations);
  EXPECT_EQ(report.iterations, 1);
  EXPECT_EQ(z, z0);

  // Converge first with the default options, then fail in the middle of a run.
  stepper_type good;
  ASSERT_TRUE(tfem::integrate_n_steps(good, z, 0.0, 0.05, 25, ignore).ok());
  const state z25 = z;
  stepper_type bad(scheme::parameters{}, options);
  std::size_t calls = 0;
  const auto result = tfem::integrate_n_steps(bad, z, 1.25, 0.05, 10, [&](const state&, double) { ++calls; });
  EXPECT_EQ(result.status, tfem::newton_status::max_iterations);
  EXPECT_EQ(result.steps, 0u);
  EXPECT_EQ(result.step_fail, 1u);
  EXPECT_EQ(result.t_fail, 1.25);
  EXPECT_EQ(calls, 1u);
  EXPECT_EQ(z, z25);
  const std::string message = result.message();
  EXPECT_NE(message.find("t = 1.25"), std::string::npos) << message;
  EXPECT_NE(message.find("step 1"), std::string::npos) << message;
  EXPECT_NE(message.find("after 1 iterations"), std::string::npos) << message;
}

// The same failure through the fixed point (one sweep allowed): reported as such, and the
// state is left as it was.
TEST(CgStepper, FixedPointFailureIsReportedAndLeavesTheStateUnchanged) {
  tfem::newton_options options;
  options.iteration = tfem::iteration_kind::fixed_point;
  options.max_sweeps = 1;
  stepper_type stepper(scheme::parameters{}, options);
  const state z0 = initial_state();
  state z = z0;
  const auto result = tfem::integrate_n_steps(stepper, z, 0.0, 0.1, 3, ignore);
  EXPECT_EQ(result.status, tfem::newton_status::not_contracting);
  EXPECT_EQ(result.last.used, tfem::iteration_kind::fixed_point);
  EXPECT_EQ(result.last.sweeps, 1);
  EXPECT_EQ(z, z0);
  EXPECT_NE(result.message().find("fixed-point iteration did not converge"), std::string::npos) << result.message();
}

// Every iteration solves the mock's midpoint equations to round-off: the same end state as
// Newton to a few ulps, and the kind used is reported.
TEST(CgStepper, EveryIterationGivesNewtonsStep) {
  const state z0 = initial_state();
  state reference = z0;
  tfem::newton_options options;
  options.iteration = tfem::iteration_kind::newton;
  ASSERT_EQ(stepper_type(scheme::parameters{}, options).do_step(reference, 0.0, 0.1).status,
            tfem::newton_status::converged);
  for (const auto kind : {tfem::iteration_kind::fixed_point, tfem::iteration_kind::simplified_newton,
                          tfem::iteration_kind::automatic}) {
    options.iteration = kind;
    stepper_type stepper(scheme::parameters{}, options);
    state z = z0;
    const auto report = stepper.do_step(z, 0.0, 0.1);
    ASSERT_EQ(report.status, tfem::newton_status::converged) << tfem::to_string(kind);
    EXPECT_EQ(report.used, kind == tfem::iteration_kind::automatic ? tfem::iteration_kind::fixed_point : kind);
    EXPECT_LE((z - reference).lpNorm<Eigen::Infinity>(), 8 * 2.2e-16 * reference.lpNorm<Eigen::Infinity>())
        << tfem::to_string(kind);
  }
}

TEST(CgStepper, DoStepDoesNotAllocate) {
  stepper_type stepper;
  state z = initial_state();
  const long before = allocations.load();
  for (int n = 0; n < 100; ++n) ASSERT_EQ(stepper.do_step(z, 0.01 * n, 0.01).status, tfem::newton_status::converged);
  EXPECT_EQ(allocations.load() - before, 0);

  int* volatile probe = new int(1);  // the counter itself works (volatile: no elision)
  delete probe;
  EXPECT_EQ(allocations.load() - before, 1);
}

TEST(Integrate, ConstLandsExactlyOnTheEndTime) {
  for (double h : {0.3, 0.1}) {  // 1 / 0.3 is not whole; 0.3 / 0.1 is, up to round-off
    const double t1 = h == 0.3 ? 1.0 : 0.3;
    stepper_type stepper;
    state z = initial_state();
    std::vector<double> times;
    const auto result = tfem::integrate_const(stepper, z, 0.0, t1, h, [&](const state&, double t) { times.push_back(t); });
    ASSERT_TRUE(result.ok()) << result.message();
    EXPECT_EQ(result.steps, h == 0.3 ? 4u : 3u);
    EXPECT_EQ(times.size(), result.steps + 1);
    EXPECT_EQ(times.front(), 0.0);
    EXPECT_EQ(times.back(), t1);
  }
}

TEST(Integrate, TimesFollowsAGivenMesh) {
  const std::vector<double> mesh{0.0, 0.1, 0.15, 0.3, 0.31, 0.5};
  stepper_type stepper;
  state z = initial_state();
  std::vector<double> times;
  tfem::energy_monitor<scheme> energy(stepper.parameters());
  auto record = [&](const state&, double t) { times.push_back(t); };
  const auto result = tfem::integrate_times(stepper, z, mesh.begin(), mesh.end(), tfem::tee(record, energy));
  ASSERT_TRUE(result.ok()) << result.message();
  EXPECT_EQ(times, mesh);
  EXPECT_EQ(energy.nodes(), mesh.size());
  EXPECT_GT(energy.e_H(), 0.0);
}

TEST(CgStepper, LongRunWithCompensatedSummation) {
  // 1e5 steps of h = 1e-3. The midpoint energy error (~h^2) dominates round-off here, so
  // this only checks that the long compensated run works and agrees with an
  // uncompensated one (reset() before every step drops the compensation).
  const double h = 1e-3;
  const std::size_t n = 100000;
  stepper_type compensated, plain;
  state a = initial_state(), b = a;
  tfem::energy_monitor<scheme> energy_a(compensated.parameters()), energy_b(plain.parameters());
  const auto result = tfem::integrate_n_steps(compensated, a, 0.0, h, n, energy_a);
  ASSERT_TRUE(result.ok()) << result.message();
  EXPECT_EQ(result.steps, n);
  energy_b(b, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    plain.reset();
    ASSERT_EQ(plain.do_step(b, double(i) * h, h).status, tfem::newton_status::converged);
    energy_b(b, double(i + 1) * h);
  }
  EXPECT_LT(energy_a.max_abs_dH(), 1e-3);
  EXPECT_NEAR(energy_a.max_abs_dH(), energy_b.max_abs_dH(), 1e-3 * energy_b.max_abs_dH());
  RecordProperty("max_abs_dH_compensated", std::to_string(energy_a.max_abs_dH()));
  RecordProperty("max_abs_dH_plain", std::to_string(energy_b.max_abs_dH()));
}

}  // namespace
