// The iterations of the runtime (fixed point, simplified Newton, Newton, automatic) solve
// the same element equations, so they must end on the same trajectory to rounding, and the
// energy-conserving schemes must keep their energy bounds whichever iteration solves them.
// Tolerances: final states agree with full Newton to 1e-12 relative over a few hundred
// steps (each iteration stops at round-off, ~eps |z| per step; a few hundred steps of
// rounding differences, amplified at most mildly over these short horizons, stay well below
// 1e-12); energy |H_n - H_0| <= 1e-13 max(1, |H_0|) as in test_conservation.cpp.
// TFEM_ITERATION_TEST_FEW_SCHEMES (the sanitized build, tools/test-sanitized.sh): one scheme of
// each form only, since every instantiation of the four iterations costs compile time there.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>
#include <string_view>
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>

#include "central_force_k1_discrete_gradient.hpp"
#include "central_force_k1_gauss_2.hpp"
#include "double_pendulum_k1_discrete_gradient.hpp"
#include "double_pendulum_k1_gauss_3.hpp"
#include "double_pendulum_k1_midpoint.hpp"
#include "double_pendulum_k2_gauss_2.hpp"
#include "double_pendulum_k3_gauss_3.hpp"
#include "fpu_k1_exact.hpp"
#include "fpu_k2_gauss_2.hpp"
#include "fpu_k2_gauss_2_full.hpp"
#include "henon_heiles_k1_exact.hpp"
#include "henon_heiles_k3_exact.hpp"
#include "kepler_k1_discrete_gradient.hpp"
#include "kepler_k2_gauss_2.hpp"
#include "pendulum_k1_discrete_gradient.hpp"
#include "pendulum_k1_exact.hpp"
#include "pendulum_k1_gauss_1.hpp"
#include "pendulum_k1_midpoint.hpp"
#include "pendulum_k1_trapezoidal.hpp"
#include "pendulum_k2_gauss_2.hpp"
#include "pendulum_k3_gauss_3.hpp"
#include "pendulum_k2_gauss_2_eliminated.hpp"
#include "kepler_k2_gauss_2_eliminated.hpp"
#include "henon_heiles_k3_exact_eliminated.hpp"
#ifndef TFEM_ITERATION_TEST_FEW_SCHEMES
#include "solar_system_k2_gauss_2.hpp"
#include "solar_system_k2_gauss_2_full.hpp"
#endif

namespace {

using tfem::iteration_kind;

template <class S>
struct run_outcome {
  typename tfem::cg_stepper<S>::state_type z;
  tfem::integrate_result result;
  double max_dH = 0, H0 = 0;
};

template <class S>
run_outcome<S> run(iteration_kind kind, double h, std::size_t n, typename S::parameters P = {}) {
  tfem::newton_options o;
  o.iteration = kind;
  tfem::cg_stepper<S> stepper(P, o);
  run_outcome<S> out;
  S::initial_state(P, out.z.data());
  out.H0 = S::hamiltonian(P, out.z.data());
  out.result = tfem::integrate_n_steps(stepper, out.z, 0.0, h, n, [&](const auto& z, double) {
    out.max_dH = std::fmax(out.max_dH, std::fabs(S::hamiltonian(P, z.data()) - out.H0));
  });
  return out;
}

constexpr iteration_kind all_kinds[] = {iteration_kind::fixed_point, iteration_kind::simplified_newton,
                                        iteration_kind::automatic};

template <class S>
void expect_same_answer(const char* name, double h, std::size_t n, double tolerance = 1e-12) {
  const auto reference = run<S>(iteration_kind::newton, h, n);
  ASSERT_TRUE(reference.result.ok()) << name << ": " << reference.result.message();
  for (const iteration_kind kind : all_kinds) {
    if (!tfem::cg_stepper<S>::supports(kind)) {
      ADD_FAILURE() << name << ": " << tfem::to_string(kind) << " not supported";
      continue;
    }
    const auto r = run<S>(kind, h, n);
    ASSERT_TRUE(r.result.ok()) << name << " " << tfem::to_string(kind) << ": " << r.result.message();
    const double scale = reference.z.template lpNorm<Eigen::Infinity>();
    const double diff = (r.z - reference.z).template lpNorm<Eigen::Infinity>() / scale;
    EXPECT_LE(diff, tolerance) << name << " " << tfem::to_string(kind);
    std::printf("%-36s %-18s rel. difference to Newton %.2e, per step: %.2f sweeps, %.2f solves, %.2f Jacobians\n",
                name, tfem::to_string(kind), diff, double(r.result.fixed_point_sweeps) / double(n),
                double(r.result.newton_iterations) / double(n), double(r.result.jacobians) / double(n));
  }
}

// The eliminated form of a Hamiltonian model (derive recognises H = 1/2 p' K p + V(q) with K
// constant as a natural system, M = K^-1) is the same scheme as its (q, p) form: the same end
// state to round-off (1e-12 relative, as the iterations' agreement).
template <class Eliminated, class Full>
void expect_same_scheme(const char* name, double h, std::size_t n) {
  static_assert(std::string_view(Eliminated::form) == "eliminated" && std::string_view(Full::form) != "eliminated");
  for (const iteration_kind kind : {iteration_kind::newton, iteration_kind::fixed_point}) {
    const auto e = run<Eliminated>(kind, h, n);
    const auto f = run<Full>(kind, h, n);
    ASSERT_TRUE(e.result.ok() && f.result.ok()) << name;
    const double diff = (e.z - f.z).template lpNorm<Eigen::Infinity>() / f.z.template lpNorm<Eigen::Infinity>();
    EXPECT_LE(diff, 1e-12) << name << " " << tfem::to_string(kind);
    std::printf("%-36s %-12s eliminated against (q, p) form: rel. difference %.2e\n", name, tfem::to_string(kind),
                diff);
  }
}

TEST(Iterations, EliminatedHamiltonianModelIsTheSameScheme) {
  expect_same_scheme<tfem_generated::pendulum_k2_gauss_2_eliminated::scheme, tfem_generated::pendulum_k2_gauss_2::scheme>(
      "pendulum cG(2) gauss:2", 0.05, 400);
  expect_same_scheme<tfem_generated::kepler_k2_gauss_2_eliminated::scheme, tfem_generated::kepler_k2_gauss_2::scheme>(
      "Kepler e = 0.6 cG(2) gauss:2", 0.01, 700);
}

// Why `auto` keeps the (q, p) form for these models: with the fixed point, the eliminated
// form's energy of Henon-Heiles cG(3) exact (polynomial H, conserved exactly by the scheme)
// stays at a higher round-off level. Measured, 1e4 steps of h = 0.1: max |H_n - H_0| =
// 4.6e-13 eliminated against 5.7e-16 in the (q, p) form (printed). Asserted: the (q, p) form
// keeps the energy-exact bound 1e-13, and the eliminated one stays within 1e-11 (a lost
// conservation would be O(h^6) ~ 1e-6).
TEST(Iterations, EliminatedHamiltonianModelRoundOff) {
  const auto e = run<tfem_generated::henon_heiles_k3_exact_eliminated::scheme>(iteration_kind::fixed_point, 0.1, 10000);
  const auto f = run<tfem_generated::henon_heiles_k3_exact::scheme>(iteration_kind::fixed_point, 0.1, 10000);
  ASSERT_TRUE(e.result.ok() && f.result.ok());
  std::printf("Henon-Heiles cG(3) exact, fixed point, 1e4 steps of h = 0.1: max |H_n - H_0| = %.2e eliminated, %.2e "
              "(q, p) form\n",
              e.max_dH, f.max_dH);
  EXPECT_LE(f.max_dH, 1e-13 * std::fmax(1.0, std::fabs(f.H0)));
  EXPECT_LE(e.max_dH, 1e-11 * std::fmax(1.0, std::fabs(e.H0)));
}

// The same for a quadratic invariant: Kepler e = 0.6, cG(2) gauss:2, fixed point, 1e5 steps
// of h = 0.02, max |L_n - L_0| / |L_0| of L = q1 p2 - q2 p1. Measured 2.3e-13 eliminated
// against 5.6e-15 in the (q, p) form (printed); asserted: 1e-13 and 1e-11 as above.
TEST(Iterations, EliminatedHamiltonianModelAngularMomentum) {
  auto drift = [](auto stepper, double& out) {
    using S = typename decltype(stepper)::scheme_type;
    typename decltype(stepper)::state_type z;
    S::initial_state(stepper.parameters(), z.data());
    const double L0 = z[0] * z[3] - z[1] * z[2];
    double worst = 0;
    const auto r = tfem::integrate_n_steps(stepper, z, 0.0, 0.02, 100000, [&](const auto& y, double) {
      worst = std::fmax(worst, std::fabs(y[0] * y[3] - y[1] * y[2] - L0) / std::fabs(L0));
    });
    out = worst;
    return r.ok();
  };
  tfem::newton_options o;
  o.iteration = iteration_kind::fixed_point;
  double eliminated = 0, full = 0;
  ASSERT_TRUE(drift(tfem::cg_stepper<tfem_generated::kepler_k2_gauss_2_eliminated::scheme>(tfem_generated::kepler_k2_gauss_2_eliminated::scheme::parameters{}, o), eliminated));
  ASSERT_TRUE(drift(tfem::cg_stepper<tfem_generated::kepler_k2_gauss_2::scheme>(tfem_generated::kepler_k2_gauss_2::scheme::parameters{}, o), full));
  std::printf("Kepler e = 0.6 cG(2) gauss:2, fixed point, 1e5 steps of h = 0.02: max |L_n - L_0| / |L_0| = %.2e "
              "eliminated, %.2e (q, p) form\n",
              eliminated, full);
  EXPECT_LE(full, 1e-13);
  EXPECT_LE(eliminated, 1e-11);
}

TEST(Iterations, SameAnswerAsNewtonOnEveryShippedModel) {
  namespace g = tfem_generated;
#ifndef TFEM_ITERATION_TEST_FEW_SCHEMES
  expect_same_answer<g::pendulum_k1_gauss_1::scheme>("pendulum cG(1) gauss:1", 0.05, 400);
  expect_same_answer<g::pendulum_k1_midpoint::scheme>("pendulum cG(1) midpoint", 0.05, 400);
#endif
  expect_same_answer<g::pendulum_k1_trapezoidal::scheme>("pendulum cG(1) trapezoidal", 0.05, 400);
  expect_same_answer<g::pendulum_k2_gauss_2::scheme>("pendulum cG(2) gauss:2", 0.05, 400);
#ifndef TFEM_ITERATION_TEST_FEW_SCHEMES
  expect_same_answer<g::pendulum_k3_gauss_3::scheme>("pendulum cG(3) gauss:3", 0.05, 400);
#endif
  expect_same_answer<g::pendulum_k1_exact::scheme>("pendulum cG(1) exact (26)", 0.05, 400);
#ifndef TFEM_ITERATION_TEST_FEW_SCHEMES
  expect_same_answer<g::pendulum_k1_discrete_gradient::scheme>("pendulum cG(1) (47)", 0.05, 400);
  expect_same_answer<g::double_pendulum_k1_midpoint::scheme>("double pendulum midpoint", 0.01, 300);
  expect_same_answer<g::double_pendulum_k1_gauss_3::scheme>("double pendulum cG(1) gauss:3", 0.01, 300);
#endif
  expect_same_answer<g::double_pendulum_k1_discrete_gradient::scheme>("double pendulum (47)", 0.01, 300);
#ifndef TFEM_ITERATION_TEST_FEW_SCHEMES
  expect_same_answer<g::kepler_k2_gauss_2::scheme>("Kepler e = 0.6 cG(2) gauss:2", 0.01, 700);
  // --form eliminated on a Hamiltonian model (M = (d2H/dp2)^-1): the same root as Newton.
  expect_same_answer<g::kepler_k2_gauss_2_eliminated::scheme>("Kepler e = 0.6 cG(2) gauss:2 eliminated", 0.01, 700);
  expect_same_answer<g::pendulum_k2_gauss_2_eliminated::scheme>("pendulum cG(2) gauss:2 eliminated", 0.05, 400);
  expect_same_answer<g::kepler_k1_discrete_gradient::scheme>("Kepler e = 0.6 (47)", 0.01, 700);
  expect_same_answer<g::henon_heiles_k1_exact::scheme>("Henon-Heiles cG(1) exact", 0.1, 300);
#endif
  expect_same_answer<g::henon_heiles_k3_exact::scheme>("Henon-Heiles cG(3) exact", 0.1, 300);
#ifndef TFEM_ITERATION_TEST_FEW_SCHEMES
  expect_same_answer<g::central_force_k1_gauss_2::scheme>("central force cG(1) gauss:2", 0.01, 500);
  expect_same_answer<g::central_force_k1_discrete_gradient::scheme>("central force (47)", 0.01, 500);
  expect_same_answer<g::fpu_k1_exact::scheme>("FPU cG(1) exact (eliminated)", 0.001, 500);
#endif
  expect_same_answer<g::fpu_k2_gauss_2::scheme>("FPU cG(2) gauss:2 (eliminated)", 0.001, 500);
  expect_same_answer<g::fpu_k2_gauss_2_full::scheme>("FPU cG(2) gauss:2 (full)", 0.001, 500);
#ifndef TFEM_ITERATION_TEST_FEW_SCHEMES
  expect_same_answer<g::solar_system_k2_gauss_2::scheme>("outer solar system cG(2) gauss:2", 10.0, 2000);
#endif
}

// The same header with its Gauss-Seidel sweep hidden: the runtime falls back to the
// Jacobi-style fixed_point_map (a member of another signature hides the base's).
template <class S>
struct jacobi_only : S {
  static void gauss_seidel_map() = delete;
  static void mass_gauss_seidel_map() = delete;
};

template <class S>
constexpr bool has_any_gauss_seidel = tfem::has_gauss_seidel_map<S>::value || tfem::has_mass_gauss_seidel_map<S>::value;

// The Gauss-Seidel sweep against the Jacobi-style map of the same header: the same root
// (Newton's, to round-off) in fewer sweeps. Returns the ratio of the sweeps.
template <class S>
double gauss_seidel_against_jacobi(double h, std::size_t n) {
  static_assert(has_any_gauss_seidel<S> && !has_any_gauss_seidel<jacobi_only<S>>);
  const auto newton = run<S>(iteration_kind::newton, h, n);
  const auto gs = run<S>(iteration_kind::fixed_point, h, n);
  const auto jacobi = run<jacobi_only<S>>(iteration_kind::fixed_point, h, n);
  EXPECT_TRUE(newton.result.ok() && gs.result.ok() && jacobi.result.ok());
  const double scale = newton.z.template lpNorm<Eigen::Infinity>();
  const double to_newton_gs = (gs.z - newton.z).template lpNorm<Eigen::Infinity>() / scale;
  const double to_newton_jacobi = (jacobi.z - newton.z).template lpNorm<Eigen::Infinity>() / scale;
  EXPECT_LE(to_newton_gs, 1e-12) << S::model_name << ", h = " << h;
  EXPECT_LE(to_newton_jacobi, 1e-12) << S::model_name << ", h = " << h;
  const double ratio = double(gs.result.fixed_point_sweeps) / double(jacobi.result.fixed_point_sweeps);
  std::printf("%s, h = %g: sweeps per step Gauss-Seidel %.2f, Jacobi %.2f (ratio %.2f); to Newton %.1e and %.1e\n",
              S::model_name, h, gs.result.fixed_point_sweeps / double(n), jacobi.result.fixed_point_sweeps / double(n),
              ratio, to_newton_gs, to_newton_jacobi);
  return ratio;
}

// H = T(p) + V(q): measured on the pendulum, cG(2) gauss:2, 2000 steps, 3.65 against 6.28
// sweeps per step at h = 0.01 and 6.34 against 11.86 at h = 0.1 (printed). The bound 0.75
// leaves room for a different machine's rounding; a sweep that were Jacobi again would give 1.
TEST(Iterations, GaussSeidelSweepNeedsFewerSweepsForTheSameRoot) {
  for (const double h : {0.01, 0.1})
    EXPECT_LE(gauss_seidel_against_jacobi<tfem_generated::pendulum_k2_gauss_2::scheme>(h, 2000), 0.75) << "h = " << h;
}

// A natural system with a constant diagonal M is separable too (the header's gradient_q is
// dV/dq, gradient_p is M^-1 p): the outer solar system in the full form, cG(2) gauss:2,
// h = 10 days, 2000 steps, measured 4.00 against 6.00 sweeps per step.
#ifndef TFEM_ITERATION_TEST_FEW_SCHEMES
TEST(Iterations, GaussSeidelSweepOfANaturalSystemWithConstantMass) {
  EXPECT_LE(gauss_seidel_against_jacobi<tfem_generated::solar_system_k2_gauss_2_full::scheme>(10.0, 2000), 0.75);
}
#endif

// A q-dependent M (the double pendulum to T = 1.5, a time over which the chaotic motion
// still lets two iterations' rounding stay at round-off): the p stages from dH/dq at the
// current stages, the q stages from M(q)^-1 of those stages times the new p stages
// (forms::stage_mass_gauss_seidel_map). Measured (printed): cG(2) gauss:2 7.52 against 9.82
// sweeps per step at h = 0.025 and 8.97 against 12.43 at h = 0.05; cG(3) gauss:3 6.63
// against 8.68 and 8.07 against 11.03, i.e. ratios 0.72-0.77 (at h = 0.001 it is 0.91: few
// sweeps to save). The bound 0.85 leaves room for another machine's rounding; a Jacobi sweep
// again would give 1.
TEST(Iterations, GaussSeidelSweepOfANaturalSystemWithVaryingMass) {
  for (const double h : {0.025, 0.05}) {
    const auto steps = std::size_t(1.5 / h + 0.5);
    EXPECT_LE(gauss_seidel_against_jacobi<tfem_generated::double_pendulum_k2_gauss_2::scheme>(h, steps), 0.85)
        << "h = " << h;
    EXPECT_LE(gauss_seidel_against_jacobi<tfem_generated::double_pendulum_k3_gauss_3::scheme>(h, steps), 0.85)
        << "h = " << h;
  }
}

template <class S>
void expect_energy_kept(const char* name, double h, std::size_t n) {
  for (const iteration_kind kind : {iteration_kind::newton, iteration_kind::fixed_point,
                                    iteration_kind::simplified_newton, iteration_kind::automatic}) {
    const auto r = run<S>(kind, h, n);
    ASSERT_TRUE(r.result.ok()) << name << " " << tfem::to_string(kind) << ": " << r.result.message();
    EXPECT_LE(r.max_dH, 1e-13 * std::fmax(1.0, std::fabs(r.H0))) << name << " " << tfem::to_string(kind);
    std::printf("%-30s %-18s %zu steps of h = %g: max |H_n - H_0| = %.2e\n", name, tfem::to_string(kind), n, h,
                r.max_dH);
  }
}

TEST(Iterations, EnergyConservingSchemesKeepTheirBoundWithEveryIteration) {
  namespace g = tfem_generated;
  expect_energy_kept<g::pendulum_k1_exact::scheme>("pendulum exact (26)", 0.01, 10000);
#ifndef TFEM_ITERATION_TEST_FEW_SCHEMES
  expect_energy_kept<g::pendulum_k1_discrete_gradient::scheme>("pendulum (47)", 0.01, 10000);
#endif
  expect_energy_kept<g::double_pendulum_k1_discrete_gradient::scheme>("double pendulum (47)", 0.001, 10000);
#ifndef TFEM_ITERATION_TEST_FEW_SCHEMES
  expect_energy_kept<g::kepler_k1_discrete_gradient::scheme>("Kepler e = 0.6 (47)", 0.01, 10000);
#endif
  expect_energy_kept<g::henon_heiles_k3_exact::scheme>("Henon-Heiles cG(3) exact", 0.1, 10000);
#ifndef TFEM_ITERATION_TEST_FEW_SCHEMES
  expect_energy_kept<g::fpu_k1_exact::scheme>("FPU cG(1) exact", 0.001, 10000);
#endif
}

// The eigenstructure behind simplified Newton in the stage form: a = T diag(lambda) T^-1, with
// floor(k/2) complex blocks and (k mod 2) real ones.
template <class S>
void expect_eigenstructure(int k) {
  const auto& E = tfem::stage_simplified_newton<S>::eigen();
  ASSERT_TRUE(E.ok);
  Eigen::Matrix<std::complex<double>, S::n_quad, S::n_quad> L = decltype(L)::Zero();
  int complex_blocks = 0, real_blocks = 0;
  for (int j = 0; j < S::n_quad; ++j) {
    L(j, j) = E.lambda[j];
    complex_blocks += E.kind[j] == 1;
    real_blocks += E.kind[j] == 0;
  }
  const auto A = (E.T * L * E.T_inv).eval();
  for (int l = 0; l < S::n_quad; ++l)
    for (int m = 0; m < S::n_quad; ++m) {
      EXPECT_NEAR(A(l, m).real(), S::a[l][m], 1e-14) << "k = " << k;
      EXPECT_NEAR(A(l, m).imag(), 0.0, 1e-14) << "k = " << k;
    }
  EXPECT_EQ(complex_blocks, k / 2);
  EXPECT_EQ(real_blocks, k % 2);
}

TEST(Iterations, StageEigenstructureReconstructsTheGaussMatrix) {
  expect_eigenstructure<tfem_generated::pendulum_k1_gauss_1::scheme>(1);
  expect_eigenstructure<tfem_generated::pendulum_k2_gauss_2::scheme>(2);
  expect_eigenstructure<tfem_generated::pendulum_k3_gauss_3::scheme>(3);
}

// Stiff FPU (omega = 50, h omega = 5): the fixed point cannot converge (its contraction factor
// grows like (h omega)^2), is reported as such and leaves the state unchanged; automatic falls
// back to simplified Newton and counts it.
TEST(Iterations, StiffStepIsReportedByTheFixedPointAndSolvedByAutomatic) {
  using S = tfem_generated::fpu_k2_gauss_2_full::scheme;
  const double h = 0.1;
  tfem::newton_options o;
  o.iteration = iteration_kind::fixed_point;
  tfem::cg_stepper<S> fixed({}, o);
  tfem::cg_stepper<S>::state_type z, z0;
  S::initial_state(fixed.parameters(), z.data());
  z0 = z;
  const auto report = fixed.do_step(z, 0.0, h);
  EXPECT_EQ(report.status, tfem::newton_status::not_contracting);
  EXPECT_EQ(report.used, iteration_kind::fixed_point);
  EXPECT_TRUE((z.array() == z0.array()).all());

  const auto automatic = run<S>(iteration_kind::automatic, h, 200);
  ASSERT_TRUE(automatic.result.ok()) << automatic.result.message();
  EXPECT_EQ(automatic.result.steps_by_kind[int(iteration_kind::fixed_point)], 0u);
  EXPECT_GT(automatic.result.steps_by_kind[int(iteration_kind::simplified_newton)] +
                automatic.result.steps_by_kind[int(iteration_kind::newton)],
            0u);
  EXPECT_EQ(automatic.result.steps, 200u);
  const auto newton = run<S>(iteration_kind::newton, h, 200);
  EXPECT_LE((automatic.z - newton.z).template lpNorm<Eigen::Infinity>(), 1e-12 * newton.z.template lpNorm<Eigen::Infinity>());
}

// Non-stiff steps: automatic uses the fixed point for every step and no Jacobian at all.
TEST(Iterations, AutomaticUsesTheFixedPointOnNonStiffSteps) {
  const auto r = run<tfem_generated::kepler_k2_gauss_2::scheme>(iteration_kind::automatic, 0.01, 1000);
  ASSERT_TRUE(r.result.ok());
  EXPECT_EQ(r.result.steps_by_kind[int(iteration_kind::fixed_point)], 1000u);
  EXPECT_EQ(r.result.jacobians, 0u);
  EXPECT_EQ(r.result.newton_iterations, 0u);
}

}  // namespace
