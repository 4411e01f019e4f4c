// The generated-header contract of the iterations (docs/generated-interface.md):
//  1. fixed_point_map agrees with x - S R(x), S the constant matrix of each form (identity
//     for the stage form, (26) and (47); A^-1 (x) Id for the nodal form; h (E^-1 (x) M^-1)
//     for the eliminated form), on random x, for every committed header and the headers
//     write_headers generates for the fixed-point and simplified-Newton iterations;
//     S is formed here independently (Eigen on the header's A, E and mass_matrix), not
//     from the header's Ainv / Einv / mass_matrix_inverse;
//  2. headers for the fixed-point iteration have no gradient_hessian / force_jacobian /
//     residual_tangent (detected at compile time), simplified Newton drops residual_tangent
//     in the stage form only, and the residual and map of a reduced header are those of the
//     full one, bit for bit;
//  3. the loop-based tangent assembly (large systems) gives the unrolled K, bit for bit;
//  4. the fixed-point iteration converges to the root of the residual for a small h.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string_view>
#include <type_traits>
#include <vector>

// Committed headers (generated/, iteration automatic).
#include "central_force_k1_discrete_gradient.hpp"
#include "central_force_k1_gauss_2.hpp"
#include "double_pendulum_k1_discrete_gradient.hpp"
#include "double_pendulum_k1_gauss_3.hpp"
#include "double_pendulum_k1_midpoint.hpp"
#include "fpu_k1_exact.hpp"
#include "fpu_k2_gauss_2.hpp"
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
// Written by write_headers at build time.
#include "coupled_masses_k2_gauss_2.hpp"
#include "fp_coupled_masses_k2_gauss_2.hpp"
#include "fp_double_pendulum_k1_discrete_gradient.hpp"
#include "fp_double_pendulum_k1_midpoint.hpp"
#include "fp_fpu_k2_gauss_2.hpp"
#include "fp_henon_heiles_k3_exact.hpp"
#include "fp_pendulum_k1_exact.hpp"
#include "fp_pendulum_k1_trapezoidal.hpp"
#include "fp_pendulum_k2_gauss_2.hpp"
#include "loop_double_pendulum_k1_gauss_3.hpp"
#include "loop_henon_heiles_k3_exact.hpp"
#include "loop_kepler_k2_gauss_2.hpp"
#include "sn_henon_heiles_k3_exact.hpp"
#include "sn_kepler_k2_gauss_2.hpp"

namespace {

namespace g = tfem_generated;

template <class S, class = void>
struct has_gradient_hessian : std::false_type {};
template <class S>
struct has_gradient_hessian<S, std::void_t<decltype(&S::template gradient_hessian<double>)>> : std::true_type {};
template <class S, class = void>
struct has_residual_tangent : std::false_type {};
template <class S>
struct has_residual_tangent<S, std::void_t<decltype(&S::residual_tangent)>> : std::true_type {};
template <class S, class = void>
struct has_force_jacobian : std::false_type {};
template <class S>
struct has_force_jacobian<S, std::void_t<decltype(&S::force_jacobian)>> : std::true_type {};
template <class S, class = void>
struct has_A : std::false_type {};
template <class S>
struct has_A<S, std::void_t<decltype(S::A)>> : std::true_type {};
template <class S, class = void>
struct has_E : std::false_type {};
template <class S>
struct has_E<S, std::void_t<decltype(S::E)>> : std::true_type {};
template <class S, class = void>
struct has_guard : std::false_type {};
template <class S>
struct has_guard<S, std::void_t<decltype(S::guard_fraction)>> : std::true_type {};

using vec = std::vector<double>;

double inf_norm(const vec& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

// S R for the header's form, from its A, E and mass_matrix (Eigen, not the header's inverses).
template <class S>
vec s_times_r(const typename S::parameters& P, const vec& R, double h) {
  constexpr int k = S::k;
  vec out(R.size());
  if constexpr (has_E<S>::value) {
    constexpr int n = S::ndof;
    Eigen::Matrix<double, k, k> E;
    for (int I = 0; I < k; ++I)
      for (int J = 0; J < k; ++J) E(I, J) = S::E[I][J];
    double Mc[n][n];
    S::mass_matrix(P, Mc);
    Eigen::Matrix<double, n, n> M;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) M(i, j) = Mc[i][j];
    const Eigen::Matrix<double, k, k> Ei = E.inverse();
    const Eigen::Matrix<double, n, n> Mi = M.inverse();
    Eigen::Matrix<double, k * n, k * n> Sm;
    for (int I = 0; I < k; ++I)
      for (int J = 0; J < k; ++J) Sm.template block<n, n>(I * n, J * n) = h * Ei(I, J) * Mi;
    const Eigen::Map<const Eigen::Matrix<double, k * n, 1>> r(R.data());
    Eigen::Map<Eigen::Matrix<double, k * n, 1>>(out.data()) = Sm * r;
  } else if constexpr (has_A<S>::value) {
    constexpr int ns = S::n_state;
    Eigen::Matrix<double, k, k> A;
    for (int I = 0; I < k; ++I)
      for (int J = 0; J < k; ++J) A(I, J) = S::A[I][J];
    const Eigen::Matrix<double, k, k> Ai = A.inverse();
    for (int I = 0; I < k; ++I)
      for (int i = 0; i < ns; ++i) {
        double s = 0;
        for (int J = 0; J < k; ++J) s += Ai(I, J) * R[J * ns + i];
        out[I * ns + i] = s;
      }
  } else {
    out = R;  // stage form, (26), (47): S = identity
  }
  return out;
}

template <class S>
vec start_state(std::mt19937& rng) {
  typename S::parameters P;
  vec z(S::n_state);
  S::initial_state(P, z.data());
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (auto& v : z) v += u(rng);
  return z;
}

// 1. Phi(x) = x - S R(x) on random x, at two scales (both branches of the guards of (26), (47)).
template <class S>
void check_map(const char* name) {
  SCOPED_TRACE(name);
  std::mt19937 rng(12345);
  const typename S::parameters P;
  const double h = 0.05;
  double worst = 0;
  for (double scale : {0.05, 1e-5}) {
    std::uniform_real_distribution<double> u(-scale, scale);
    for (int trial = 0; trial < 20; ++trial) {
      const vec z1 = start_state<S>(rng);
      vec x(S::n_unknowns), R(S::n_unknowns), phi(S::n_unknowns);
      for (auto& v : x) v = u(rng);
      ASSERT_EQ(S::residual(P, z1.data(), x.data(), h, R.data()), 0);
      ASSERT_EQ(S::fixed_point_map(P, z1.data(), x.data(), h, phi.data()), 0);
      const vec sr = s_times_r<S>(P, R, h);
      vec diff(x.size());
      for (std::size_t i = 0; i < x.size(); ++i) diff[i] = phi[i] - (x[i] - sr[i]);
      const double err = inf_norm(diff), ref = inf_norm(x) + inf_norm(phi);
      EXPECT_LE(err, 1e-14 * ref) << "scale " << scale << ", trial " << trial;
      worst = std::max(worst, err / ref);
    }
  }
  std::printf("  %-42s worst |Phi - (x - S R)| / (|x| + |Phi|) = %.2e\n", name, worst);
}

TEST(FixedPointMap, IsXMinusSRForEveryCommittedHeader) {
  check_map<g::central_force_k1_discrete_gradient::scheme>("central_force_k1_discrete_gradient");
  check_map<g::central_force_k1_gauss_2::scheme>("central_force_k1_gauss_2");
  check_map<g::double_pendulum_k1_discrete_gradient::scheme>("double_pendulum_k1_discrete_gradient");
  check_map<g::double_pendulum_k1_gauss_3::scheme>("double_pendulum_k1_gauss_3");
  check_map<g::double_pendulum_k1_midpoint::scheme>("double_pendulum_k1_midpoint");
  check_map<g::fpu_k1_exact::scheme>("fpu_k1_exact");
  check_map<g::fpu_k2_gauss_2::scheme>("fpu_k2_gauss_2");
  check_map<g::henon_heiles_k1_exact::scheme>("henon_heiles_k1_exact");
  check_map<g::henon_heiles_k3_exact::scheme>("henon_heiles_k3_exact");
  check_map<g::kepler_k1_discrete_gradient::scheme>("kepler_k1_discrete_gradient");
  check_map<g::kepler_k2_gauss_2::scheme>("kepler_k2_gauss_2");
  check_map<g::pendulum_k1_discrete_gradient::scheme>("pendulum_k1_discrete_gradient");
  check_map<g::pendulum_k1_exact::scheme>("pendulum_k1_exact");
  check_map<g::pendulum_k1_gauss_1::scheme>("pendulum_k1_gauss_1");
  check_map<g::pendulum_k1_midpoint::scheme>("pendulum_k1_midpoint");
  check_map<g::pendulum_k1_trapezoidal::scheme>("pendulum_k1_trapezoidal");
  check_map<g::pendulum_k2_gauss_2::scheme>("pendulum_k2_gauss_2");
  check_map<g::pendulum_k3_gauss_3::scheme>("pendulum_k3_gauss_3");
}

// The Gauss-Seidel sweep of a separable H (forms/stage_form.hpp) is the fixed-point map
// applied in two halves: its p stages are those of Phi(x), its q stages those of Phi at
// (x_q, its own p stages). Both sides are evaluated independently (the header's combined
// gradient kernel against its split ones, whose CSE differs), so they agree to rounding.
template <class S>
void check_gauss_seidel(const char* name) {
  SCOPED_TRACE(name);
  static_assert(tfem::has_gauss_seidel_map<S>::value, "a separable stage-form header sweeps Gauss-Seidel style");
  constexpr int n = S::ndof, ns = S::n_state;
  std::mt19937 rng(2024);
  const typename S::parameters P;
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const vec z1 = start_state<S>(rng);
    vec x(S::n_unknowns), gs(S::n_unknowns), jac(S::n_unknowns);
    for (auto& v : x) v = u(rng);
    ASSERT_EQ(S::gauss_seidel_map(P, z1.data(), x.data(), 0.05, gs.data()), 0);
    ASSERT_EQ(S::fixed_point_map(P, z1.data(), x.data(), 0.05, jac.data()), 0);
    vec mixed = x;  // (x_q, p stages of the sweep)
    for (int l = 0; l < S::n_quad; ++l)
      for (int i = 0; i < n; ++i) mixed[l * ns + n + i] = gs[l * ns + n + i];
    vec jac2(S::n_unknowns);
    ASSERT_EQ(S::fixed_point_map(P, z1.data(), mixed.data(), 0.05, jac2.data()), 0);
    vec expected(S::n_unknowns);
    for (int l = 0; l < S::n_quad; ++l)
      for (int i = 0; i < n; ++i) {
        expected[l * ns + n + i] = jac[l * ns + n + i];
        expected[l * ns + i] = jac2[l * ns + i];
      }
    vec diff(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) diff[i] = gs[i] - expected[i];
    const double err = inf_norm(diff) / inf_norm(expected);
    EXPECT_LE(err, 1e-15) << "trial " << trial;
    worst = std::max(worst, err);
  }
  std::printf("  %-42s worst |GS - two half Jacobi sweeps| / |GS| = %.2e\n", name, worst);
}

TEST(FixedPointMap, GaussSeidelSweepIsTwoHalfSweepsOfTheMap) {
  check_gauss_seidel<g::kepler_k2_gauss_2::scheme>("kepler_k2_gauss_2");
  check_gauss_seidel<g::pendulum_k1_midpoint::scheme>("pendulum_k1_midpoint");
  check_gauss_seidel<g::pendulum_k2_gauss_2::scheme>("pendulum_k2_gauss_2");
  check_gauss_seidel<g::pendulum_k3_gauss_3::scheme>("pendulum_k3_gauss_3");
  // Natural systems (M(q), or the full form of a constant M): the plain map only.
  static_assert(!tfem::has_gauss_seidel_map<g::double_pendulum_k1_midpoint::scheme>::value);
  static_assert(!tfem::has_gauss_seidel_map<g::fpu_k2_gauss_2::scheme>::value);
}

TEST(FixedPointMap, IsXMinusSRForTheReducedHeaders) {
  check_map<g::coupled_masses_k2_gauss_2::scheme>("coupled_masses_k2_gauss_2");
  check_map<g::coupled_masses_k2_gauss_2_fixed_point::scheme>("fp coupled_masses_k2_gauss_2");
  check_map<g::double_pendulum_k1_discrete_gradient_fixed_point::scheme>("fp double_pendulum_k1_discrete_gradient");
  check_map<g::double_pendulum_k1_midpoint_fixed_point::scheme>("fp double_pendulum_k1_midpoint");
  check_map<g::fpu_k2_gauss_2_fixed_point::scheme>("fp fpu_k2_gauss_2");
  check_map<g::henon_heiles_k3_exact_fixed_point::scheme>("fp henon_heiles_k3_exact");
  check_map<g::pendulum_k1_exact_fixed_point::scheme>("fp pendulum_k1_exact");
  check_map<g::pendulum_k1_trapezoidal_fixed_point::scheme>("fp pendulum_k1_trapezoidal");
  check_map<g::pendulum_k2_gauss_2_fixed_point::scheme>("fp pendulum_k2_gauss_2");
  check_map<g::kepler_k2_gauss_2_simplified_newton::scheme>("sn kepler_k2_gauss_2");
  check_map<g::henon_heiles_k3_exact_simplified_newton::scheme>("sn henon_heiles_k3_exact");
}

// 2. What each iteration's header contains.
template <class S>
constexpr bool fixed_point_only() {
  return !has_gradient_hessian<S>::value && !has_residual_tangent<S>::value && !has_force_jacobian<S>::value;
}
static_assert(fixed_point_only<g::coupled_masses_k2_gauss_2_fixed_point::scheme>());
static_assert(fixed_point_only<g::double_pendulum_k1_discrete_gradient_fixed_point::scheme>());
static_assert(fixed_point_only<g::double_pendulum_k1_midpoint_fixed_point::scheme>());
static_assert(fixed_point_only<g::fpu_k2_gauss_2_fixed_point::scheme>());
static_assert(fixed_point_only<g::henon_heiles_k3_exact_fixed_point::scheme>());
static_assert(fixed_point_only<g::pendulum_k1_exact_fixed_point::scheme>());
static_assert(fixed_point_only<g::pendulum_k1_trapezoidal_fixed_point::scheme>());
static_assert(fixed_point_only<g::pendulum_k2_gauss_2_fixed_point::scheme>());
static_assert(has_gradient_hessian<g::kepler_k2_gauss_2_simplified_newton::scheme>::value &&
              !has_residual_tangent<g::kepler_k2_gauss_2_simplified_newton::scheme>::value);
static_assert(has_gradient_hessian<g::henon_heiles_k3_exact_simplified_newton::scheme>::value &&
              has_residual_tangent<g::henon_heiles_k3_exact_simplified_newton::scheme>::value);
static_assert(has_force_jacobian<g::coupled_masses_k2_gauss_2::scheme>::value &&
              has_residual_tangent<g::coupled_masses_k2_gauss_2::scheme>::value);

TEST(Iteration, HeadersNameWhatTheyWereGeneratedFor) {
  EXPECT_EQ(std::string_view(g::pendulum_k2_gauss_2::scheme::iteration), "automatic");
  EXPECT_EQ(std::string_view(g::pendulum_k2_gauss_2_fixed_point::scheme::iteration), "fixed-point");
  EXPECT_EQ(std::string_view(g::kepler_k2_gauss_2_simplified_newton::scheme::iteration), "simplified-newton");
  EXPECT_EQ(std::string_view(g::kepler_k2_gauss_2_newton::scheme::iteration), "newton");
}

// The reduced header's residual and map are the full header's, bit for bit.
template <class Full, class Reduced>
void same_functions(const char* name) {
  SCOPED_TRACE(name);
  static_assert(Full::n_unknowns == Reduced::n_unknowns);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  const typename Full::parameters P;
  const typename Reduced::parameters Q;
  for (int trial = 0; trial < 10; ++trial) {
    const vec z1 = start_state<Full>(rng);
    vec x(Full::n_unknowns), r1(x.size()), r2(x.size()), p1(x.size()), p2(x.size());
    for (auto& v : x) v = u(rng);
    Full::residual(P, z1.data(), x.data(), 0.05, r1.data());
    Reduced::residual(Q, z1.data(), x.data(), 0.05, r2.data());
    Full::fixed_point_map(P, z1.data(), x.data(), 0.05, p1.data());
    Reduced::fixed_point_map(Q, z1.data(), x.data(), 0.05, p2.data());
    EXPECT_EQ(r1, r2);
    EXPECT_EQ(p1, p2);
  }
}

TEST(Iteration, ReducedHeadersComputeTheSameResidualAndMap) {
  same_functions<g::pendulum_k2_gauss_2::scheme, g::pendulum_k2_gauss_2_fixed_point::scheme>("stage");
  same_functions<g::pendulum_k1_trapezoidal::scheme, g::pendulum_k1_trapezoidal_fixed_point::scheme>("nodal");
  same_functions<g::henon_heiles_k3_exact::scheme, g::henon_heiles_k3_exact_fixed_point::scheme>("nodal k = 3");
  same_functions<g::fpu_k2_gauss_2::scheme, g::fpu_k2_gauss_2_fixed_point::scheme>("eliminated");
  same_functions<g::coupled_masses_k2_gauss_2::scheme, g::coupled_masses_k2_gauss_2_fixed_point::scheme>(
      "eliminated, non-diagonal M");
  same_functions<g::pendulum_k1_exact::scheme, g::pendulum_k1_exact_fixed_point::scheme>("(26)");
  same_functions<g::double_pendulum_k1_discrete_gradient::scheme,
                 g::double_pendulum_k1_discrete_gradient_fixed_point::scheme>("(47)");
  same_functions<g::double_pendulum_k1_midpoint::scheme, g::double_pendulum_k1_midpoint_fixed_point::scheme>(
      "stage, natural");
  same_functions<g::kepler_k2_gauss_2::scheme, g::kepler_k2_gauss_2_simplified_newton::scheme>("simplified");
}

// 3. Loop-based tangent assembly against the unrolled one.
template <class Unrolled, class Loops>
void same_tangent(const char* name) {
  SCOPED_TRACE(name);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  const typename Unrolled::parameters P;
  const typename Loops::parameters Q;
  constexpr int nu = Unrolled::n_unknowns;
  for (int trial = 0; trial < 10; ++trial) {
    const vec z1 = start_state<Unrolled>(rng);
    vec x(nu), r1(nu), r2(nu), k1(nu * nu), k2(nu * nu);
    for (auto& v : x) v = u(rng);
    ASSERT_EQ(Unrolled::residual_tangent(P, z1.data(), x.data(), 0.05, r1.data(), k1.data()), 0);
    ASSERT_EQ(Loops::residual_tangent(Q, z1.data(), x.data(), 0.05, r2.data(), k2.data()), 0);
    EXPECT_EQ(r1, r2);
    EXPECT_EQ(k1, k2);
  }
}

TEST(LoopTangent, IsTheUnrolledTangentBitForBit) {
  same_tangent<g::kepler_k2_gauss_2::scheme, g::kepler_k2_gauss_2_newton::scheme>("stage");
  same_tangent<g::henon_heiles_k3_exact::scheme, g::henon_heiles_k3_exact_newton::scheme>("nodal");
  same_tangent<g::double_pendulum_k1_gauss_3::scheme, g::double_pendulum_k1_gauss_3_newton::scheme>(
      "nodal, natural");
}

// 4. x = Phi(x) converges (contraction for small h) to a root of the residual.
template <class S>
void fixed_point_converges(const char* name, double h) {
  SCOPED_TRACE(name);
  const typename S::parameters P;
  vec z1(S::n_state), x(S::n_unknowns, 0.0), phi(x.size()), R(x.size());
  S::initial_state(P, z1.data());
  int it = 0;
  for (; it < 200; ++it) {
    ASSERT_EQ(S::fixed_point_map(P, z1.data(), x.data(), h, phi.data()), 0);
    double change = 0;
    for (std::size_t i = 0; i < x.size(); ++i) change = std::max(change, std::fabs(phi[i] - x[i]));
    x = phi;
    if (change <= 1e-15 * (1 + inf_norm(x))) break;
  }
  EXPECT_LT(it, 200);
  S::residual(P, z1.data(), x.data(), h, R.data());
  const vec sr = s_times_r<S>(P, R, h);
  EXPECT_LE(inf_norm(sr), 1e-14 * (1 + inf_norm(x)));
}

TEST(FixedPointMap, IterationConvergesToTheRoot) {
  fixed_point_converges<g::pendulum_k2_gauss_2_fixed_point::scheme>("stage", 0.05);
  fixed_point_converges<g::henon_heiles_k3_exact_fixed_point::scheme>("nodal", 0.05);
  fixed_point_converges<g::coupled_masses_k2_gauss_2_fixed_point::scheme>("eliminated", 0.05);
  fixed_point_converges<g::pendulum_k1_exact_fixed_point::scheme>("(26)", 0.05);
  fixed_point_converges<g::double_pendulum_k1_discrete_gradient_fixed_point::scheme>("(47)", 0.01);
}

TEST(FixedPointMap, MassMatrixInverseAndItsFault) {
  using S = g::coupled_masses_k2_gauss_2_fixed_point::scheme;
  S::parameters P;
  double Mc[2][2], Mi[2][2];
  S::mass_matrix(P, Mc);
  ASSERT_EQ(S::mass_matrix_inverse(P, Mi), 0);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      double s = 0;
      for (int l = 0; l < 2; ++l) s += Mi[i][l] * Mc[l][j];
      EXPECT_NEAR(s, i == j ? 1.0 : 0.0, 4e-16);
    }
  P.m2 = -1.0;  // M = [[1, -1], [-1, -1]]: not positive definite
  vec z1(S::n_state), x(S::n_unknowns, 0.01), phi(x.size());
  S::initial_state(P, z1.data());
  EXPECT_EQ(S::mass_matrix_inverse(P, Mi), 1);
  EXPECT_EQ(S::fixed_point_map(P, z1.data(), x.data(), 0.05, phi.data()), 1);
  const tfem::forms::eliminated_prepared_map<S> prepared(P, z1.data(), 0.05);
  EXPECT_EQ(prepared(x.data(), phi.data()), 1);
}

// The eliminated form's map prepared once per step (forms/eliminated_form.hpp) is the
// header's fixed_point_map multiplied out: E^-1 e and E^-1 W are rounded once by the
// generator instead of being applied in two roundings, so the two agree to a few ulps of
// the larger term, on random x and at two step sizes; for a dense and a diagonal M.
template <class S>
void check_prepared_map(const char* name) {
  SCOPED_TRACE(name);
  static_assert(tfem::has_eliminated_products<S>::value, "an eliminated-form header has Einv_e and Einv_W");
  std::mt19937 rng(7);
  const typename S::parameters P;
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  double worst = 0;
  for (const double h : {0.05, 0.5})
    for (int trial = 0; trial < 20; ++trial) {
      const vec z1 = start_state<S>(rng);
      vec x(S::n_unknowns), phi(S::n_unknowns), prepared_phi(S::n_unknowns);
      for (auto& v : x) v = u(rng);
      ASSERT_EQ(S::fixed_point_map(P, z1.data(), x.data(), h, phi.data()), 0);
      const tfem::forms::eliminated_prepared_map<S> prepared(P, z1.data(), h);
      ASSERT_EQ(prepared(x.data(), prepared_phi.data()), 0);
      vec diff(x.size());
      for (std::size_t i = 0; i < x.size(); ++i) diff[i] = prepared_phi[i] - phi[i];
      const double err = inf_norm(diff) / inf_norm(phi);
      EXPECT_LE(err, 2e-15) << "h = " << h << ", trial " << trial;  // measured <= 2.9e-16
      worst = std::max(worst, err);
    }
  std::printf("  %-42s worst |prepared - fixed_point_map| / |Phi| = %.2e\n", name, worst);
}

TEST(FixedPointMap, PreparedEliminatedMapIsTheHeadersMap) {
  check_prepared_map<g::coupled_masses_k2_gauss_2::scheme>("coupled_masses_k2_gauss_2 (dense M)");
  check_prepared_map<g::fpu_k1_exact::scheme>("fpu_k1_exact");
  check_prepared_map<g::fpu_k2_gauss_2::scheme>("fpu_k2_gauss_2");
  check_prepared_map<g::coupled_masses_k2_gauss_2_fixed_point::scheme>("fp coupled_masses_k2_gauss_2");
}

}  // namespace
