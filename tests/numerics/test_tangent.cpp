// Consistency of every committed generated stepper with a tangent (18 of the 20 headers of
// generated/manifest.txt; the k = 2 discrete-gradient ones have none: their energy correction
// is solved by the fixed point only).
// For every header:
//  1. residual_tangent returns the same R as residual (same code path, so to a few ulp);
//  2. its K is the Jacobian dR/dd (dR/dx for the eliminated form), against central finite
//     differences of residual;
//  3. nodes_from_unknowns followed by unknowns_from_nodes is the identity on the unknowns;
//  4. vector_field is (dH/dp, -dH/dq) of gradient, and gradient is the gradient of
//     hamiltonian (central differences), so the vector field is the Hamiltonian one.
// Full form ("full") in addition:
//  5. gradient_hessian's Hessian entries match central differences of gradient, and the
//     entries left out of hessian_pattern are zero by finite differences too, i.e.
//     dropping those blocks from the assembly of K loses nothing.
// Eliminated form ("eliminated") in addition:
//  5'. force_jacobian's f equals force, its entries match central differences of force,
//      entries outside force_jacobian_pattern are zero by finite differences, and the q / p
//      parts of gradient are force and M^-1 p (constant mass_matrix).
// Headers with the round-off guard of (26) / (47) (member guard_fraction: the exact
// divided-difference and discrete-gradient headers) are tested in both of its branches:
// increments |d| ~ 1e-5 (8-point Gauss) and |d| in [0.1, 0.5] (literal quotient in long
// double), each a factor >= 30 away from the switch, also after the FD perturbation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string_view>
#include <type_traits>
#include <vector>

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

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();  // 2.2e-16

// Tolerances. Central differences with step e = 1e-6 * max(1, |x|) have a truncation
// error ~ e^2 |f'''| / 6 ~ 1e-12 * |f'''| and a rounding error ~ eps_mach |f| / e
// ~ 2e-16 * |f| / 1e-6 = 2e-10 |f|. Here |z| <= ~2.1, so |f| (R, or grad H) is at most
// a few tens for the O(1)-parameter models (g = 9.81, p^2 terms, mu / r^2 with r >= 0.5),
// and third derivatives are of the same order (kepler / central force: <= ~1e3 at r = 0.5,
// giving 1e-12 * 1e3 / 6 ~ 2e-10): the expected FD error is ~1e-8 in the worst case and
// typically ~1e-10. A tolerance of 1e-7 relative to max(1, max|K|) is thus comfortably
// above FD noise but far below the size of any real error (a wrong sign, weight, factor h
// or misplaced block is O(h * |Hess H|) >= ~1e-2 * O(1)).
// For the stiff FPU (omega = 50, |f| up to ~1e4, |K| up to ~1e3) the rounding term is
// ~2e-16 * 1e4 / 1e-6 = 2e-6 while the tolerance is 1e-7 * 1e3 = 1e-4: still a margin of 50.
// To keep the bound honest wherever |R| is large relative to |K| (and for the small steps
// below), the tolerance of column j also gets the rounding term explicitly:
//   tol_j = 1e-7 max(1, max|K|) + 16 eps max(1, max|R|) / e_j,
// 16 ulp covering the few roundings of the largest terms in R(d + e) and R(d - e).
constexpr double kRelStep = 1e-6;
constexpr double kJacobianTol = 1e-7;
constexpr double kNoiseUlps = 16.0;
// Small-increment branch of the guarded headers (|d_j| in [0.5e-5, 2e-5]): step
// e_j = 1e-2 |d_j| (5e-8 .. 2e-7). Reason: the discrete gradient gbar = grad H(z_m) + c d
// with c = num / |d|^2 is homogeneous of degree 1 in d at leading order, so its third
// derivatives grow like |Hess'(H)| / |d|: truncation ~ e^2/6 * h |H'''| / |d|
// = 1.7e-5 h |H'''| |d| <~ 1.7e-5 * 5 * 2e-5 ~ 2e-9 (h |H'''| <~ 5 here), while the
// rounding term 16 eps |R| / e <~ 16 * 2.2e-16 * |R| / 5e-8 = 7e-8 |R| is covered by the
// explicit noise term of tol_j. (A fixed e = 1e-6 would give a truncation ~1e-7, not safe.)
// The divided differences (26) are smooth in d, so the same step is harmless there.
constexpr double kSmallStepRel = 1e-2;
// An entry that is identically zero gives an FD of pure rounding noise, ~2e-10 |g| (zero
// in practice: such a component does not read the perturbed coordinate); a structurally
// nonzero entry is O(1) (e.g. cos q * g l m or 1/(l^2 m)) at generic points, so
// 1e-8 max(1, max|g|) separates the two cases (for FPU, 1e-8 * 1e4 = 1e-4 against
// entries of size omega^2 / 2 = 1250).
constexpr double kZeroTol = 1e-8;
constexpr int kPoints = 20;

double step_for(double x) { return kRelStep * std::max(1.0, std::fabs(x)); }
double max_abs(const double* v, int n) {
  double m = 0.0;
  for (int i = 0; i < n; ++i) m = std::max(m, std::fabs(v[i]));
  return m;
}

template <class S, class = void>
struct has_guard : std::false_type {};
template <class S>
struct has_guard<S, std::void_t<decltype(S::guard_fraction)>> : std::true_type {};

template <class S>
constexpr bool is_eliminated() {
  return std::string_view(S::form) == "eliminated";
}

// Worst error / tolerance ratio of a category, printed at the end of each test.
struct Worst {
  const char* what;
  double ratio = 0.0, err = 0.0, tol = 0.0;
  long n = 0;
  void add(double e, double t) {
    if (n++ == 0 || e / t > ratio) {
      ratio = e / t;
      err = e;
      tol = t;
    }
  }
  void print(const char* stem) const {
    std::printf("[   STAT   ] %-36s %-30s max err/tol = %-9.3g (err %.3g, tol %.3g; %ld entries)\n", stem, what, ratio,
                err, tol, n);
  }
};

// Nodal increments dz (k blocks of n_state) of the unknowns x.
template <class S>
void nodes_of(const typename S::parameters& P, const double* z1, const double* x, double h, double* dz) {
  ASSERT_EQ(S::nodes_from_unknowns(P, z1, x, h, dz), 0);
}

// Model domains: stay away from the singularity at the origin (kepler: |q| = 0; central
// force: r = 0, where M(q) = diag(m, m r^2) is singular) along the whole trial function.
template <class S>
bool admissible(const typename S::parameters& P, const double* z1, const double* x, double h) {
  constexpr int ns = S::n_state;
  const std::string_view model = S::model_name;
  if (model != "kepler" && model != "central_force") return true;
  double dz[S::k * ns];
  if (S::nodes_from_unknowns(P, z1, x, h, dz) != 0) return false;
  for (int s = 0; s <= 64; ++s) {
    double M[S::k + 1];
    S::shape(s / 64.0, M);
    double z[ns];
    for (int i = 0; i < ns; ++i) {
      z[i] = z1[i];
      for (int J = 0; J < S::k; ++J) z[i] += M[J + 1] * dz[J * ns + i];
    }
    if (model == "kepler" && std::hypot(z[0], z[1]) < 0.5) return false;
    if (model == "central_force" && z[0] < 0.5) return false;
  }
  return true;
}

enum class Regime { standard, guard_small, guard_large };
const char* regime_name(Regime r) {
  return r == Regime::standard ? "standard" : r == Regime::guard_small ? "guard: small d" : "guard: large d";
}

template <class S>
void check_scheme(const char* stem, unsigned seed) {
  constexpr int ns = S::n_state;
  constexpr int n = S::ndof;
  constexpr int nu = S::n_unknowns;
  constexpr bool elim = is_eliminated<S>();
  static_assert(ns == 2 * n, "n_state must be 2 ndof");
  static_assert(nu == S::k * (elim ? n : ns), "n_unknowns must be k * n_state (full) or k * ndof (eliminated)");
  static_assert(elim || std::string_view(S::form) == "full", "unknown form");
  const typename S::parameters P{};

  // The Hessian (full) or force Jacobian (eliminated) pattern: in range, no duplicates.
  constexpr int nh = [] {
    if constexpr (elim) return S::n_force_jacobian;
    else return S::n_hessian;
  }();
  constexpr int nrow = elim ? n : ns;
  std::array<std::array<int, nrow>, nrow> in_pattern{};
  for (int e = 0; e < nh; ++e) {
    int a, b;
    if constexpr (elim) {
      a = S::force_jacobian_pattern[e][0];
      b = S::force_jacobian_pattern[e][1];
    } else {
      a = S::hessian_pattern[e][0];
      b = S::hessian_pattern[e][1];
    }
    ASSERT_TRUE(a >= 0 && a < nrow && b >= 0 && b < nrow) << "pattern entry " << e << " out of range";
    ASSERT_EQ(in_pattern[a][b], 0) << "duplicate pattern entry (" << a << ", " << b << ")";
    in_pattern[a][b] = 1 + e;  // 1-based index into hs / hv
  }

  // Pattern entries whose assembled value and FD were exactly zero at every test point
  // (structurally zero after all: harmless, only wasted work; reported, not a failure).
  std::array<std::array<bool, nrow>, nrow> always_zero;
  for (auto& row : always_zero) row.fill(true);

  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> Uz(-2.0, 2.0), Ud(-0.1, 0.1), Usmall(0.5e-5, 2e-5), Ularge(0.1, 0.5);
  std::bernoulli_distribution coin(0.5);
  const double hs_choices[3] = {0.01, 0.1, 0.5};
  constexpr bool guarded = has_guard<S>::value;
  const int n_trials = guarded ? 2 * kPoints : kPoints;

  Worst wK[3] = {{"K vs FD(residual)"}, {"K vs FD(residual), small d"}, {"K vs FD(residual), large d"}}, wH{elim ? "force_jacobian vs FD(force)" : "Hessian vs FD(gradient)"},
      wZ{"outside pattern: |FD|"}, wG{"gradient vs FD(hamiltonian)"};

  for (int trial = 0; trial < n_trials; ++trial) {
    const Regime regime = !guarded ? Regime::standard : (trial % 2 ? Regime::guard_large : Regime::guard_small);
    const double h = hs_choices[trial % 3];
    double z1[ns], d[nu];
    for (int attempt = 0;; ++attempt) {
      ASSERT_LT(attempt, 10000) << "no admissible point found";
      for (double& x : z1) x = Uz(rng);
      for (double& x : d) {
        if (regime == Regime::standard) x = Ud(rng);
        else x = (coin(rng) ? 1.0 : -1.0) * (regime == Regime::guard_small ? Usmall(rng) : Ularge(rng));
      }
      if (admissible<S>(P, z1, d, h)) break;
    }
    SCOPED_TRACE(::testing::Message() << stem << ", trial " << trial << " (" << regime_name(regime) << "), h = " << h
                                      << ", z1[0] = " << z1[0] << ", d[0] = " << d[0]);

    // FD steps for the unknowns.
    double steps[nu];
    for (int j = 0; j < nu; ++j)
      steps[j] = regime == Regime::guard_small ? kSmallStepRel * std::fabs(d[j]) : step_for(d[j]);
    if constexpr (guarded) {
      // Both branches a factor >= 30 from the switch |d| = guard_fraction (1 + |z|) (per
      // component for (26), |d|_inf against 1 + |z1|_inf for (47)), also at d +- e.
      const double zmax = max_abs(z1, ns);
      for (int j = 0; j < nu; ++j) {
        const double lo = std::fabs(d[j]) - steps[j], hi = std::fabs(d[j]) + steps[j];
        if (regime == Regime::guard_small)
          ASSERT_LT(30.0 * hi, S::guard_fraction) << "small-d point too close to the guard switch";
        else
          ASSERT_GT(lo, 30.0 * S::guard_fraction * (1.0 + zmax)) << "large-d point too close to the guard switch";
      }
    }

    // 1. R from residual and residual_tangent.
    double R[nu]{}, Rt[nu]{};
    std::vector<double> K(nu * nu, std::nan(""));
    ASSERT_EQ(S::residual(P, z1, d, h, R), 0);
    ASSERT_EQ(S::residual_tangent(P, z1, d, h, Rt, K.data()), 0);
    for (int i = 0; i < nu; ++i)
      EXPECT_NEAR(Rt[i], R[i], 1e-15 * std::max(1.0, std::fabs(R[i]))) << "R component " << i;

    // 2. K against central differences of residual w.r.t. the unknowns (column-major).
    std::vector<double> Kfd(nu * nu);
    double rmax = max_abs(R, nu), twoes[nu];
    for (int j = 0; j < nu; ++j) {
      double dp[nu], dm[nu], Rp[nu]{}, Rm[nu]{};
      std::copy(d, d + nu, dp);
      std::copy(d, d + nu, dm);
      dp[j] += steps[j];
      dm[j] -= steps[j];
      twoes[j] = dp[j] - dm[j];  // the step actually taken
      ASSERT_EQ(S::residual(P, z1, dp, h, Rp), 0);
      ASSERT_EQ(S::residual(P, z1, dm, h, Rm), 0);
      rmax = std::max({rmax, max_abs(Rp, nu), max_abs(Rm, nu)});
      for (int i = 0; i < nu; ++i) Kfd[j * nu + i] = (Rp[i] - Rm[i]) / twoes[j];
    }
    const double kmax = max_abs(K.data(), nu * nu);
    for (int j = 0; j < nu; ++j) {
      const double ktol = kJacobianTol * std::max(1.0, kmax) + kNoiseUlps * kEps * std::max(1.0, rmax) / (0.5 * twoes[j]);
      for (int i = 0; i < nu; ++i) {
        const double err = std::fabs(K[j * nu + i] - Kfd[j * nu + i]);
        wK[static_cast<int>(regime)].add(err, ktol);
        EXPECT_LE(err, ktol) << "K(" << i << ", " << j << ") = " << K[j * nu + i] << ", FD " << Kfd[j * nu + i];
      }
    }

    // 3. Unknowns -> nodal increments -> unknowns is the identity; in the full form the
    // nodal increments are the unknowns, in the eliminated form their q blocks are.
    double dz[S::k * ns], x2[nu];
    nodes_of<S>(P, z1, d, h, dz);
    if (::testing::Test::HasFatalFailure()) return;
    std::fill(x2, x2 + nu, std::nan(""));
    S::unknowns_from_nodes(dz, x2);
    if (std::string_view(S::unknowns) == "stage increments") {
      // x_l = sum_J N_Jl dz_J and dz_J = sum_l D_Jl x_l with D = N^-T: the round trip is the
      // identity up to the rounding of two k-term sums, |D| |N| k eps |x| (|D| <= 2 for gauss:1..3).
      const double xmax = max_abs(d, nu);
      for (int i = 0; i < nu; ++i)
        EXPECT_NEAR(x2[i], d[i], 16.0 * S::k * kEps * xmax) << "unknowns_from_nodes(nodes_from_unknowns(x)) component " << i;
    } else {
      for (int i = 0; i < nu; ++i) EXPECT_EQ(x2[i], d[i]) << "unknowns_from_nodes(nodes_from_unknowns(x)) component " << i;
      for (int J = 0; J < S::k; ++J)
        for (int i = 0; i < (elim ? n : ns); ++i)
          EXPECT_EQ(dz[J * ns + i], d[J * (elim ? n : ns) + i]) << "node block " << J + 2 << " component " << i;
    }

    // 4./5. At z1 and at the end value z1 + dz_{k+1}.
    for (int which = 0; which < 2; ++which) {
      const char* at = which ? "z1 + dz_{k+1}" : "z1";
      double z[ns];
      for (int i = 0; i < ns; ++i) z[i] = z1[i] + (which ? dz[(S::k - 1) * ns + i] : 0.0);
      double g[ns]{}, f[ns]{};
      ASSERT_EQ(S::gradient(P, z, g), 0);
      ASSERT_EQ(S::vector_field(P, z, f), 0);
      const double gmax = max_abs(g, ns);
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(f[i], g[n + i], 1e-15 * std::max(1.0, std::fabs(g[n + i]))) << "vector_field " << i << " at " << at;
        EXPECT_NEAR(f[n + i], -g[i], 1e-15 * std::max(1.0, std::fabs(g[i]))) << "vector_field " << n + i << " at " << at;
      }
      // gradient against central differences of hamiltonian (|H| <~ 1e4 for FPU: rounding
      // term 16 eps |H| / e added as for K).
      {
        const double H0 = S::hamiltonian(P, z);
        ASSERT_TRUE(std::isfinite(H0));
        for (int b = 0; b < ns; ++b) {
          double zp[ns], zm[ns];
          std::copy(z, z + ns, zp);
          std::copy(z, z + ns, zm);
          const double e = step_for(z[b]);
          zp[b] += e;
          zm[b] -= e;
          const double Hp = S::hamiltonian(P, zp), Hm = S::hamiltonian(P, zm);
          const double gfd = (Hp - Hm) / (zp[b] - zm[b]);
          const double tol = kJacobianTol * std::max(1.0, gmax) +
                             kNoiseUlps * kEps * std::max({1.0, std::fabs(Hp), std::fabs(Hm)}) / e;
          wG.add(std::fabs(g[b] - gfd), tol);
          EXPECT_NEAR(g[b], gfd, tol) << "gradient " << b << " at " << at;
        }
      }
      // The Jacobian of the row quantity u (grad H, or the force dV/dq) by FD, and the
      // assembled entries.
      double u[nrow]{}, hs[nh > 0 ? nh : 1];
      if constexpr (elim) {
        double fv[n];
        S::force(P, z, fv);
        S::force_jacobian(P, z, u, hs);
        for (int i = 0; i < n; ++i) {
          EXPECT_NEAR(u[i], fv[i], 1e-15 * std::max(1.0, std::fabs(fv[i]))) << "force_jacobian f " << i << " at " << at;
          EXPECT_NEAR(g[i], fv[i], 1e-15 * std::max(1.0, std::fabs(fv[i]))) << "dH/dq vs force " << i << " at " << at;
        }
        // dH/dp = M^-1 p with the constant mass matrix.
        double Mc[n][n];
        S::mass_matrix(P, Mc);
        for (int i = 0; i < n; ++i) {
          double s = 0.0, sa = 0.0;
          for (int j = 0; j < n; ++j) {
            s += Mc[i][j] * g[n + j];
            sa += std::fabs(Mc[i][j] * g[n + j]);
          }
          EXPECT_NEAR(s, z[n + i], 1e-14 * std::max(1.0, sa)) << "M dH/dp vs p " << i << " at " << at;
        }
      } else {
        ASSERT_EQ(S::gradient_hessian(P, z, u, hs), 0);
        for (int i = 0; i < ns; ++i)
          EXPECT_NEAR(u[i], g[i], 1e-15 * std::max(1.0, std::fabs(g[i]))) << "gradient component " << i;
      }
      // Ufd(a, b) = d u_a / d z_b.
      double Ufd[nrow][nrow];
      double umax = max_abs(u, nrow);
      for (int b = 0; b < nrow; ++b) {
        double zp[ns], zm[ns], up[nrow]{}, um[nrow]{};  // {}: silences -Wmaybe-uninitialized (fault paths)
        std::copy(z, z + ns, zp);
        std::copy(z, z + ns, zm);
        const double e = step_for(z[b]);
        zp[b] += e;
        zm[b] -= e;
        const double twoe = zp[b] - zm[b];
        if constexpr (elim) {
          S::force(P, zp, up);
          S::force(P, zm, um);
        } else {
          ASSERT_EQ(S::gradient(P, zp, up), 0);
          ASSERT_EQ(S::gradient(P, zm, um), 0);
        }
        umax = std::max({umax, max_abs(up, nrow), max_abs(um, nrow)});
        for (int a = 0; a < nrow; ++a) Ufd[a][b] = (up[a] - um[a]) / twoe;
      }
      const double hmax = max_abs(hs, nh);
      for (int a = 0; a < nrow; ++a)
        for (int b = 0; b < nrow; ++b) {
          const double e = step_for(z[b]);
          if (in_pattern[a][b]) {
            const double htol = kJacobianTol * std::max(1.0, hmax) + kNoiseUlps * kEps * std::max(1.0, umax) / e;
            const double err = std::fabs(hs[in_pattern[a][b] - 1] - Ufd[a][b]);
            wH.add(err, htol);
            if (hs[in_pattern[a][b] - 1] != 0.0 || Ufd[a][b] != 0.0) always_zero[a][b] = false;
            EXPECT_LE(err, htol) << (elim ? "force Jacobian" : "Hessian") << " (" << a << ", " << b << ") = "
                                 << hs[in_pattern[a][b] - 1] << ", FD " << Ufd[a][b] << " at " << at;
          } else {
            const double ztol = kZeroTol * std::max(1.0, umax);
            wZ.add(std::fabs(Ufd[a][b]), ztol);
            EXPECT_LT(std::fabs(Ufd[a][b]), ztol)
                << (elim ? "force Jacobian" : "Hessian") << " (" << a << ", " << b
                << ") is not in the pattern but FD gives " << Ufd[a][b] << " at " << at;
          }
        }
    }
  }
  if (guarded) {
    wK[1].print(stem);
    wK[2].print(stem);
  } else {
    wK[0].print(stem);
  }
  wH.print(stem);
  wZ.print(stem);
  std::printf("[   STAT   ] %-36s pattern entries zero at all points:", stem);
  int n_zero = 0;
  for (int a = 0; a < nrow; ++a)
    for (int b = 0; b < nrow; ++b)
      if (in_pattern[a][b] && always_zero[a][b]) std::printf(" (%d, %d)", a, b), ++n_zero;
  std::printf(n_zero ? "\n" : " none\n");
  wG.print(stem);
}

#define TFEM_TANGENT_TEST(stem, seed) \
  TEST(Tangent, stem) { check_scheme<tfem_generated::stem::scheme>(#stem, seed); }

TFEM_TANGENT_TEST(pendulum_k1_gauss_1, 101)
TFEM_TANGENT_TEST(pendulum_k2_gauss_2, 102)
TFEM_TANGENT_TEST(pendulum_k3_gauss_3, 103)
TFEM_TANGENT_TEST(pendulum_k1_midpoint, 104)
TFEM_TANGENT_TEST(pendulum_k1_trapezoidal, 105)
TFEM_TANGENT_TEST(double_pendulum_k1_midpoint, 106)
TFEM_TANGENT_TEST(double_pendulum_k1_gauss_3, 107)
TFEM_TANGENT_TEST(pendulum_k1_exact, 108)
TFEM_TANGENT_TEST(pendulum_k1_discrete_gradient, 109)
TFEM_TANGENT_TEST(double_pendulum_k1_discrete_gradient, 110)
TFEM_TANGENT_TEST(kepler_k2_gauss_2, 111)
TFEM_TANGENT_TEST(kepler_k1_discrete_gradient, 112)
TFEM_TANGENT_TEST(henon_heiles_k1_exact, 113)
TFEM_TANGENT_TEST(henon_heiles_k3_exact, 114)
TFEM_TANGENT_TEST(fpu_k1_exact, 115)
TFEM_TANGENT_TEST(fpu_k2_gauss_2, 116)
TFEM_TANGENT_TEST(central_force_k1_gauss_2, 117)
TFEM_TANGENT_TEST(central_force_k1_discrete_gradient, 118)

#undef TFEM_TANGENT_TEST

}  // namespace
