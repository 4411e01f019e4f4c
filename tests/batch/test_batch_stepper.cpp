// tfem::batch_stepper against cg_stepper (iteration fixed_point), lane by lane, on the
// pendulum, the double pendulum and the outer solar system (k = 2, gauss:2), all generated
// with BATCH 8 (tests/batch/CMakeLists.txt). Each lane does the scalar stepper's operations
// in the same order, so:
//   - W = 1 (lane type double) is bit for bit cg_stepper, on all three models;
//   - the solar system (sqrt, +, *, /: IEEE in SIMD and scalar alike) is bit for bit
//     cg_stepper for W = 4 and 8, with the same sweeps per lane, when both are compiled with
//     -ffp-contract=off (TFEM_TEST_BITWISE = 1); with GCC's default contraction into FMAs,
//     which differs between the scalar and the SIMD code, each step agrees to 1e-15 relative;
//   - the pendulums call sin and cos, whose xsimd versions differ from glibc's in the last bit
//     for some arguments: one step from the same state agrees to 1e-15 relative.
// And a lane that fails (a close encounter the fixed point cannot solve at this h, a NaN) is
// reported alone, with cg_stepper's status, unchanged, while the others step on unaltered.
#include <gtest/gtest.h>

#include <tfem/batch_stepper.hpp>
#include <tfem/cg_stepper.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "batch_double_pendulum.hpp"
#include "batch_pendulum.hpp"
#include "batch_solar_system.hpp"
#include "pendulum_k2_gauss_2.hpp"  // generated/, without --batch

namespace {

using pendulum = tfem_generated::pendulum_k2_gauss_2_full_fixed_point::scheme;
using double_pendulum = tfem_generated::double_pendulum_k2_gauss_2_full_fixed_point::scheme;
using solar_system = tfem_generated::solar_system_k2_gauss_2_full_fixed_point::scheme;

template <class S>
using state = std::array<double, S::n_state>;

tfem::newton_options fixed_point_options() {
  tfem::newton_options o;
  o.iteration = tfem::iteration_kind::fixed_point;
  return o;
}

// The model's initial state, with lane j's perturbation: q_i scaled by 1 + spread j.
template <class S>
state<S> initial(int j, double spread) {
  typename S::parameters P;
  state<S> z;
  S::initial_state(P, z.data());
  for (int i = 0; i < S::ndof; ++i) z[i] *= 1.0 + spread * j;
  return z;
}

// What the scalar stepper does from z0: the states after each step and each step's report.
template <class S>
struct scalar_run {
  std::vector<state<S>> z;
  std::vector<tfem::step_report> reports;
};
template <class S>
scalar_run<S> run_scalar(const state<S>& z0, double h, int steps) {
  tfem::cg_stepper<S> stepper({}, fixed_point_options());
  typename tfem::cg_stepper<S>::state_type z = Eigen::Map<const Eigen::Matrix<double, S::n_state, 1>>(z0.data());
  scalar_run<S> out;
  for (int n = 0; n < steps; ++n) {
    out.reports.push_back(stepper.do_step(z, n * h, h));
    state<S> s;
    for (int i = 0; i < S::n_state; ++i) s[i] = z[i];
    out.z.push_back(s);
  }
  return out;
}

// The largest relative difference max_i |a_i - b_i| / max_i |b_i| (0: bit for bit, as ==
// compares doubles).
template <class S>
double relative_difference(const state<S>& a, const state<S>& b) {
  double d = 0.0, s = 0.0;
  for (int i = 0; i < S::n_state; ++i) {
    d = std::max(d, std::fabs(a[i] - b[i]));
    s = std::max(s, std::fabs(b[i]));
  }
  return d / s;
}

struct comparison {
  double max_relative = 0.0;  // over all lanes and steps
  bool identical = true;      // every lane, every step: the same doubles and the same sweeps
  bool sweeps_differ = false; // some step had lanes converging on different sweeps (masking used)
};

// W lanes from initial(j) for `steps` steps against cg_stepper from the same states.
template <class S, int W>
comparison compare(double h, int steps, double spread, const std::vector<state<S>>* starts = nullptr) {
  std::array<state<S>, W> z0;
  for (int j = 0; j < W; ++j) z0[j] = starts ? (*starts)[j] : initial<S>(j, spread);
  tfem::batch_stepper<S, W> batch;
  typename tfem::batch_stepper<S, W>::state_type z;
  for (int j = 0; j < W; ++j) batch.set_lane(z, j, z0[j].data());
  std::array<scalar_run<S>, W> scalar;
  for (int j = 0; j < W; ++j) scalar[j] = run_scalar<S>(z0[j], h, steps);
  comparison c;
  for (int n = 0; n < steps; ++n) {
    const auto report = batch.do_step(z, n * h, h);
    EXPECT_TRUE(report.ok()) << "step " << n;
    for (int j = 0; j < W; ++j) {
      state<S> lane;
      batch.get_lane(z, j, lane.data());
      const double r = relative_difference<S>(lane, scalar[j].z[n]);
      c.max_relative = std::max(c.max_relative, r);
      if (r != 0.0 || report.lane[j].sweeps != scalar[j].reports[n].sweeps) c.identical = false;
      if (report.lane[j].sweeps != report.lane[0].sweeps) c.sweeps_differ = true;
    }
  }
  return c;
}

template <class S, int W>
double along_trajectory(double h, int steps, double spread);

// Lane type double: the batch code is cg_stepper's, bit for bit, on all three models over long
// runs. With contraction GCC fuses Eigen's and the batch loops' products differently (the
// pendulum's runs drift apart by 7.4e-16 relative over 400 steps): each step to 1e-15 instead.
TEST(BatchStepper, OneLaneIsTheScalarStepperBitForBit) {
#if TFEM_TEST_BITWISE
  EXPECT_TRUE((compare<pendulum, 1>(0.05, 400, 0.0).identical));
  EXPECT_TRUE((compare<double_pendulum, 1>(0.05, 300, 0.0).identical));
  EXPECT_TRUE((compare<solar_system, 1>(10.0, 200, 0.0).identical));
#else
  EXPECT_LE((along_trajectory<pendulum, 1>(0.05, 200, 0.0)), 1e-15);
  EXPECT_LE((along_trajectory<double_pendulum, 1>(0.05, 200, 0.0)), 1e-15);
  EXPECT_LE((along_trajectory<solar_system, 1>(10.0, 50, 0.0)), 1e-15);
#endif
}

// sqrt, +, -, *, / are correctly rounded in SIMD as in scalar code: bit for bit, and every
// lane converges on the same sweep as cg_stepper, although the lanes converge on different
// sweeps (the masked update is used). With contraction: 1e-15 relative over the run (the
// per-step differences, ~1e-16, add up over 200 steps of this non-chaotic stretch; measured
// 1.3e-16). The lanes' initial states are 3% apart: with the Gauss-Seidel sweep a spread of
// 1e-3 or 1e-2 left every lane converging on the same sweep.
TEST(BatchStepper, SolarSystemLanesAreTheScalarStepperBitForBit) {
  const comparison c4 = compare<solar_system, 4>(10.0, 200, 0.03);
  const comparison c8 = compare<solar_system, 8>(10.0, 200, 0.03);
  std::printf("solar system, 200 steps: max relative difference W = 4 %.3g, W = 8 %.3g\n", c4.max_relative,
              c8.max_relative);
#if TFEM_TEST_BITWISE
  EXPECT_TRUE(c4.identical) << "max relative difference " << c4.max_relative;
  EXPECT_TRUE(c8.identical) << "max relative difference " << c8.max_relative;
#else
  EXPECT_LE(c4.max_relative, 1e-15);
  EXPECT_LE(c8.max_relative, 1e-15);
#endif
  EXPECT_TRUE(c4.sweeps_differ || c8.sweeps_differ) << "no step with lanes converging on different sweeps";
}

// One step from the same states (explicit Euler predictor, fixed point to round-off): xsimd's
// sin and cos against glibc's leave the step within 1e-15 relative.
template <class S, int W>
double one_step_difference(double h, double spread) {
  const comparison c = compare<S, W>(h, 1, spread);
  std::printf("%s, W = %d, one step: max relative difference %.3g\n", S::model_name, W, c.max_relative);
  return c.max_relative;
}

TEST(BatchStepper, PendulumLanesAgreeWithTheScalarStepperTo1e15) {
  EXPECT_LE((one_step_difference<pendulum, 4>(0.05, 0.1)), 1e-15);
  EXPECT_LE((one_step_difference<pendulum, 8>(0.05, 0.1)), 1e-15);
  EXPECT_LE((one_step_difference<double_pendulum, 4>(0.05, 0.1)), 1e-15);
  EXPECT_LE((one_step_difference<double_pendulum, 8>(0.05, 0.1)), 1e-15);
}

// Many steps from many states, one step each: from states along a batch trajectory, each lane's
// next step against cg_stepper's step from the same state (its own history: the first step).
template <class S, int W>
double along_trajectory(double h, int steps, double spread) {
  using batch_type = tfem::batch_stepper<S, W>;
  batch_type walker;
  typename batch_type::state_type z;
  for (int j = 0; j < W; ++j) {
    const state<S> s = initial<S>(j, spread);
    batch_type::set_lane(z, j, s.data());
  }
  double worst = 0.0;
  for (int n = 0; n < steps; ++n) {
    EXPECT_TRUE(walker.do_step(z, 0.0, 1.3 * h).ok());
    std::vector<state<S>> starts(W);
    for (int j = 0; j < W; ++j) batch_type::get_lane(z, j, starts[j].data());
    worst = std::max(worst, compare<S, W>(h, 1, 0.0, &starts).max_relative);
  }
  std::printf("%s, W = %d, %d single steps: max relative difference %.3g\n", S::model_name, W, W * steps, worst);
  return worst;
}

TEST(BatchStepper, StepsAlongTrajectoriesAgreeTo1e15) {
  EXPECT_LE((along_trajectory<pendulum, 8>(0.05, 100, 0.12)), 1e-15);
  EXPECT_LE((along_trajectory<pendulum, 4>(0.05, 100, 0.12)), 1e-15);
  EXPECT_LE((along_trajectory<double_pendulum, 8>(0.05, 100, 0.1)), 1e-15);
  EXPECT_LE((along_trajectory<double_pendulum, 4>(0.05, 100, 0.1)), 1e-15);
#if TFEM_TEST_BITWISE
  EXPECT_EQ((along_trajectory<solar_system, 8>(10.0, 50, 1e-3)), 0.0);
#else
  EXPECT_LE((along_trajectory<solar_system, 8>(10.0, 50, 1e-3)), 1e-15);
#endif
}

// The batch header's kernels (lane templates, unqualified sin) are the plain header's for
// double: cg_stepper gives the same doubles with either. With contraction GCC's FMAs follow
// the inlining of each instance, which the two headers' different members change: one step
// from each state of the run to 1e-15 instead.
TEST(BatchStepper, ABatchHeaderIsThePlainHeaderForTheScalarStepper) {
  using plain = tfem_generated::pendulum_k2_gauss_2::scheme;
  const state<pendulum> z0 = initial<pendulum>(1, 0.2);
  const auto a = run_scalar<pendulum>(z0, 0.05, 400);
#if TFEM_TEST_BITWISE
  const auto b = run_scalar<plain>(z0, 0.05, 400);
  for (int n = 0; n < 400; ++n)
    for (int i = 0; i < pendulum::n_state; ++i) ASSERT_EQ(a.z[n][i], b.z[n][i]) << "step " << n;
#else
  double worst = 0.0;
  for (int n = 0; n < 400; ++n) {
    const auto one_a = run_scalar<pendulum>(a.z[n], 0.05, 1);
    const auto one_b = run_scalar<plain>(a.z[n], 0.05, 1);
    worst = std::max(worst, relative_difference<pendulum>(one_a.z[0], one_b.z[0]));
  }
  std::printf("pendulum, plain and batch header in cg_stepper, 400 single steps: %.3g\n", worst);
  EXPECT_LE(worst, 1e-15);
#endif
}

// Varying step sizes (each lane's predictor uses its own ratio h / h_prev) and a lane whose
// state the caller replaces mid-run (it starts afresh: explicit Euler, no compensation, while
// the others continue their polynomials): each lane is cg_stepper's, run on the same steps
// and given the same replacement.
TEST(BatchStepper, VaryingStepsAndARestartedLaneFollowTheScalarStepper) {
  constexpr int W = 4;
  using S = solar_system;
  const double hs[] = {10.0, 7.0, 12.5, 12.5, 3.0};
  constexpr int steps = 60, restart = 25, restarted = 2;
  std::array<state<S>, W> z0;
  for (int j = 0; j < W; ++j) z0[j] = initial<S>(j, 1e-3);
  const state<S> fresh = initial<S>(7, 1e-3);
  tfem::batch_stepper<S, W> batch;
  tfem::batch_stepper<S, W>::state_type z;
  for (int j = 0; j < W; ++j) batch.set_lane(z, j, z0[j].data());
  std::array<tfem::cg_stepper<S>, W> scalar{tfem::cg_stepper<S>({}, fixed_point_options()),
                                           tfem::cg_stepper<S>({}, fixed_point_options()),
                                           tfem::cg_stepper<S>({}, fixed_point_options()),
                                           tfem::cg_stepper<S>({}, fixed_point_options())};
  std::array<typename tfem::cg_stepper<S>::state_type, W> zs;
  for (int j = 0; j < W; ++j) zs[j] = Eigen::Map<const Eigen::Matrix<double, S::n_state, 1>>(z0[j].data());
  double t = 0.0, worst = 0.0;
  for (int n = 0; n < steps; ++n) {
    if (n == restart) {
      batch.set_lane(z, restarted, fresh.data());
      zs[restarted] = Eigen::Map<const Eigen::Matrix<double, S::n_state, 1>>(fresh.data());
    }
    const double h = hs[n % 5];
    const auto report = batch.do_step(z, t, h);
    ASSERT_TRUE(report.ok()) << "step " << n;
    for (int j = 0; j < W; ++j) {
      const auto r = scalar[j].do_step(zs[j], t, h);
      ASSERT_EQ(r.status, tfem::newton_status::converged);
      state<S> lane, ref;
      batch.get_lane(z, j, lane.data());
      for (int i = 0; i < S::n_state; ++i) ref[i] = zs[j][i];
      worst = std::max(worst, relative_difference<S>(lane, ref));
#if TFEM_TEST_BITWISE
      EXPECT_EQ(report.lane[j].sweeps, r.sweeps) << "lane " << j << ", step " << n;
      for (int i = 0; i < S::n_state; ++i) EXPECT_EQ(lane[i], ref[i]) << "lane " << j << ", step " << n;
#endif
    }
    t += h;
  }
  std::printf("solar system, varying steps and a restart: max relative difference %.3g\n", worst);
  EXPECT_LE(worst, 1e-15);
}

// One lane with Jupiter 1e-4 AU from the Sun (the fixed point does not contract at h = 10 days),
// one with a NaN coordinate: each is reported with cg_stepper's status and left unchanged; the
// other lanes are cg_stepper's, bit for bit (with contraction: to 1e-15 relative, as above).
TEST(BatchStepper, AFailingLaneIsReportedAloneAndTheOthersStepOn) {
  constexpr int W = 4;
  using S = solar_system;
  std::array<state<S>, W> z0;
  for (int j = 0; j < W; ++j) z0[j] = initial<S>(j, 1e-3);
  for (int i = 0; i < 3; ++i) z0[1][3 + i] = z0[1][i] + (i == 0 ? 1e-4 : 0.0);
  z0[2][7] = NAN;
  tfem::batch_stepper<S, W> batch;
  tfem::batch_stepper<S, W>::state_type z;
  for (int j = 0; j < W; ++j) batch.set_lane(z, j, z0[j].data());
  constexpr int steps = 20;
  std::array<scalar_run<S>, W> scalar;
  for (int j = 0; j < W; ++j) scalar[j] = run_scalar<S>(z0[j], 10.0, steps);
  ASSERT_NE(scalar[1].reports[0].status, tfem::newton_status::converged);
  ASSERT_NE(scalar[2].reports[0].status, tfem::newton_status::converged);
  for (int n = 0; n < steps; ++n) {
    const auto report = batch.do_step(z, n * 10.0, 10.0);
    EXPECT_EQ(report.failed, 0b0110) << "step " << n;
    for (int j = 0; j < W; ++j) {
      EXPECT_EQ(report.lane[j].status, scalar[j].reports[n].status) << "lane " << j << ", step " << n;
      state<S> lane;
      batch.get_lane(z, j, lane.data());
      for (int i = 0; i < S::n_state; ++i) {
        if (j == 1 || j == 2) {
          // Unchanged (as cg_stepper leaves z on failure), NaN included.
          EXPECT_TRUE(lane[i] == z0[j][i] || (std::isnan(lane[i]) && std::isnan(z0[j][i])));
        } else {
#if TFEM_TEST_BITWISE
          EXPECT_EQ(lane[i], scalar[j].z[n][i]) << "lane " << j << ", step " << n << ", component " << i;
#endif
        }
      }
      if (j == 0 || j == 3) {
        EXPECT_LE(relative_difference<S>(lane, scalar[j].z[n]), 1e-15);
      }
    }
  }
}

}  // namespace
