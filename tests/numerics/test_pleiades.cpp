// The Pleiades problem (models/pleiades.toml; Hairer, Norsett & Wanner I, II.10, problem PLEI
// of the Test Set for IVP Solvers) with step size control: the model's initial values, the
// Test Set's reference solution at t = 3 reached by cG(4) gauss:4, and the energy-exact
// discrete gradient keeping H to round-off through the close encounters.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate_adaptive.hpp>

#include "pleiades_k1_discrete_gradient.hpp"
#include "pleiades_k4_gauss_4.hpp"

namespace {

// HNW I, II.10 (and the Test Set): x, y, x', y' of stars 1..7, m_i = i.
constexpr double x0[7] = {3, 3, -1, -3, 2, -2, 2}, y0[7] = {3, -3, 2, 0, 0, -4, 4};
constexpr double vx0[7] = {0, 0, 0, 0, 0, 1.75, -1.5}, vy0[7] = {0, 0, 0, -1.25, 1, 0, 0};

// The Test Set's reference at t = 3: x1..x7, y1..y7, x1'..x7', y1'..y7'.
constexpr double reference_t3[28] = {
    0.3706139143970502,  0.3237284092057233e1, -0.3222559032418324e1, 0.6597091455775310,
    0.3425581707156584,  0.1562172101400631e1, -0.7003092922212495,   -0.3943437585517392e1,
    -0.3271380973972550e1, 0.5225081843456543e1, -0.2590612434977470e1, 0.1198213693392275e1,
    -0.2429682344935824, 0.1091449240428980e1, 0.3417003806314313e1,  0.1354584501625501e1,
    -0.2590065597810775e1, 0.2025053734714242e1, -0.1155815100160448e1, -0.8072988170223021,
    0.5952396354208710,  -0.3741244961234010e1, 0.3773459685750630,   0.9386858869551073,
    0.3667922227200571,  -0.3474046353808490,  0.2344915448180937e1,  -0.1947020434263292e1};

template <class Scheme>
struct pleiades_run {
  tfem::integrate_result result;
  double H0 = 0.0, max_dH = 0.0, error = 0.0;  // error: max over positions and velocities at t = 3
};

template <class Scheme>
pleiades_run<Scheme> run(double tol, tfem::step_size_control control = {}) {
  pleiades_run<Scheme> out;
  const typename Scheme::parameters P{};
  tfem::cg_stepper<Scheme> stepper(P);
  typename tfem::cg_stepper<Scheme>::state_type z;
  Scheme::initial_state(P, z.data());
  out.H0 = Scheme::hamiltonian(P, z.data());
  out.result = tfem::integrate_adaptive(stepper, z, 0.0, 3.0, 1e-3, {tol, tol}, [&](const auto& s, double) {
    out.max_dH = std::fmax(out.max_dH, std::fabs(Scheme::hamiltonian(P, s.data()) - out.H0));
  }, control);
  for (int i = 0; i < 28; ++i) {
    const int block = i / 7, b = i % 7, c = 2 * b + block % 2;  // the model's q = (x0, y0, x1, ...)
    const double v = block < 2 ? z[c] : z[14 + c] / double(b + 1);
    out.error = std::fmax(out.error, std::fabs(v - reference_t3[i]));
  }
  return out;
}

TEST(Pleiades, ModelStartsFromTheTestSetsInitialValues) {
  using S = tfem_generated::pleiades_k4_gauss_4::scheme;
  double z[28];
  S::initial_state(S::parameters{}, z);
  for (int b = 0; b < 7; ++b) {
    EXPECT_EQ(z[2 * b], x0[b]) << "x of star " << b + 1;
    EXPECT_EQ(z[2 * b + 1], y0[b]) << "y of star " << b + 1;
    EXPECT_EQ(z[14 + 2 * b], (b + 1) * vx0[b]) << "px of star " << b + 1;
    EXPECT_EQ(z[14 + 2 * b + 1], (b + 1) * vy0[b]) << "py of star " << b + 1;
  }
}

TEST(Pleiades, GaussFourReachesTheTestSetsReference) {
  // Measured: 2757 steps (2 rejected), error 1.3e-10 (the PI controller; the elementary one:
  // 2154 steps, 6 rejected, 9.9e-11).
  constexpr double tol = 1e-8;
  const auto r = run<tfem_generated::pleiades_k4_gauss_4::scheme>(tol);
  ASSERT_TRUE(r.result.ok()) << r.result.message();
  std::printf("pleiades, cG(4) gauss:4, tol %g: %zu steps (%zu rejected), h in [%.3g, %.3g], error %.3g, "
              "max |dH| %.3g\n",
              tol, r.result.steps, r.result.rejected, r.result.h_min_used, r.result.h_max_used, r.error, r.max_dH);
  EXPECT_LE(r.error, 1e-9);
  // The close encounters need steps far below the rest of the interval's.
  EXPECT_GT(r.result.h_max_used / r.result.h_min_used, 100.0);
}

double rejected_fraction(const tfem::integrate_result& r) {
  return double(r.rejected) / double(r.steps + r.rejected);
}

TEST(Pleiades, PiControllerRejectsFewerStepsThanTheElementaryOne) {
  // Measured at tol 1e-2: PI 181 steps, 32 rejected (15%), error 4.9e-6; elementary 142
  // steps, 51 rejected (26%), error 9.4e-6.
  using S = tfem_generated::pleiades_k4_gauss_4::scheme;
  tfem::step_size_control elementary;
  elementary.b1 = 1.0, elementary.b2 = 0.0, elementary.a2 = 0.0;
  const auto pi = run<S>(1e-2);
  const auto el = run<S>(1e-2, elementary);
  ASSERT_TRUE(pi.result.ok()) << pi.result.message();
  ASSERT_TRUE(el.result.ok()) << el.result.message();
  std::printf("pleiades, cG(4) gauss:4, tol 1e-2: PI %zu steps (%zu rejected), error %.3g; elementary %zu (%zu), "
              "error %.3g\n",
              pi.result.steps, pi.result.rejected, pi.error, el.result.steps, el.result.rejected, el.error);
  EXPECT_LT(rejected_fraction(pi.result), 0.2);
  EXPECT_LT(double(pi.result.rejected), 0.8 * double(el.result.rejected));
  EXPECT_LE(pi.error, 1e-4);
}

TEST(Pleiades, ErrorFallsFasterThanTheToleranceAndFewStepsAreRejected) {
  // The estimate (end value minus predictor) is of order k + 1, the error of order 2k:
  // 100x tighter tolerance, error about 100^(2k/(k+1)) = 1.6e3 (k = 4) times smaller, or
  // more (the encounters dominate). Measured: tol 1e-2 error 4.9e-6, tol 1e-4 error 1.2e-10
  // (429 steps, 21 rejected, 4.7%).
  using S = tfem_generated::pleiades_k4_gauss_4::scheme;
  const auto loose = run<S>(1e-2);
  const auto tight = run<S>(1e-4);
  ASSERT_TRUE(loose.result.ok()) << loose.result.message();
  ASSERT_TRUE(tight.result.ok()) << tight.result.message();
  std::printf("pleiades, cG(4) gauss:4: tol 1e-2 error %.3g; tol 1e-4 error %.3g, %zu steps (%zu rejected)\n",
              loose.error, tight.error, tight.result.steps, tight.result.rejected);
  EXPECT_LE(tight.error, 1e-3 * loose.error);
  EXPECT_LT(rejected_fraction(tight.result), 0.1);
}

TEST(Pleiades, DiscreteGradientKeepsEnergyThroughTheEncounters) {
  // Measured: 24 496 steps, error 5.8e-5, max |dH| 2.6e-12 = 5.7e-14 |H0|.
  const auto r = run<tfem_generated::pleiades_k1_discrete_gradient::scheme>(1e-5);
  ASSERT_TRUE(r.result.ok()) << r.result.message();
  std::printf("pleiades, discrete-gradient, tol 1e-5: %zu steps (%zu rejected), error %.3g, max |dH| %.3g (H0 = %.6g)\n",
              r.result.steps, r.result.rejected, r.error, r.max_dH, r.H0);
  EXPECT_LE(r.max_dH, 1e-13 * std::fmax(1.0, std::fabs(r.H0)));
  EXPECT_LE(r.error, 2e-4);
}

}  // namespace
