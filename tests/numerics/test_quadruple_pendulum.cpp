// The natural form for more than three degrees of freedom with a q-dependent mass matrix,
// on models/quadruple_pendulum.toml (4 point masses on massless rods, absolute angles).
// For n > 3 the generator does not write M(q)^-1 in closed form (adjugate / determinant, the
// n <= 3 path) but emits Eigen kernels: M(q), dM/dq_i, d2M/dq_i dq_j as matrices, an LLT
// factorisation, v = M^-1 p and w_j = M^-1 (dM_j v) by solves (emit_kernels.cpp,
// natural_function). No committed header uses that path; these tests do, for every form it
// feeds (stage form gauss:1..3, discrete gradient (47)):
//  1. H, dH/dq, dH/dp against a reference computed in Cartesian coordinates (velocities of
//     the masses, T = 1/2 sum m |v|^2), independent of the model file's M(q);
//     grad H against central differences of H, the Hessian against central differences of
//     grad H;
//  2. end-point convergence orders of cG(1) gauss:1 (2) and cG(2) gauss:2 (4), cG(3)
//     gauss:3 (6) as well, against a cG(3) reference at a much finer step;
//  3. energy to round-off with the discrete gradient (47) on uniform and random steps, and
//     the midpoint rule on the same run far outside that bound (the bound discriminates);
//  4. residual_tangent against central differences of residual, in both branches of the
//     round-off guard of (47).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string_view>
#include <tfem/cg_stepper.hpp>
#include <type_traits>
#include <vector>

#include "energy_run.hpp"
#include "quadruple_pendulum_k1_discrete_gradient.hpp"
#include "quadruple_pendulum_k1_gauss_1.hpp"
#include "quadruple_pendulum_k2_gauss_2.hpp"
#include "quadruple_pendulum_k3_gauss_3.hpp"

namespace {

using DG = tfem_generated::quadruple_pendulum_k1_discrete_gradient::scheme;
using G1 = tfem_generated::quadruple_pendulum_k1_gauss_1::scheme;
using G2 = tfem_generated::quadruple_pendulum_k2_gauss_2::scheme;
using G3 = tfem_generated::quadruple_pendulum_k3_gauss_3::scheme;
static_assert(G2::ndof == 4 && G2::n_state == 8, "four degrees of freedom: the n > 3 natural path");
static_assert(std::string_view(G2::form) == "full", "q-dependent M: the full form");

constexpr int n = 4;
constexpr double kEps = std::numeric_limits<double>::epsilon();

double max_abs(const double* v, int m) {
  double r = 0;
  for (int i = 0; i < m; ++i) r = std::max(r, std::fabs(v[i]));
  return r;
}

// Worst error / tolerance of a category, printed so that a run shows the margins.
struct Worst {
  const char* what;
  double ratio = 0, err = 0, tol = 0;
  long count = 0;
  void add(double e, double t) {
    if (count++ == 0 || e / t > ratio) ratio = e / t, err = e, tol = t;
  }
  void print(const char* stem) const {
    std::printf("[   STAT   ] %-40s %-34s max err/tol = %-9.3g (err %.3g, tol %.3g; %ld entries)\n", stem, what,
                ratio, err, tol, count);
  }
};

// ---------------------------------------------------------------------------------------
// 1. The kernels against Cartesian mechanics.
// Mass k (0-based) sits at x_k = sum_{i<=k} l_i sin q_i, y_k = -sum_{i<=k} l_i cos q_i, so
// with the angular velocities u = qdot its velocity is sum_{i<=k} l_i u_i (cos q_i, sin q_i).
// Then T = 1/2 sum_k m_k |v_k|^2, V = g sum_k m_k y_k, p = dT/du, dH/dp = u and
// dH/dq = -dL/dq at fixed u = dV/dq - dT/dq (Legendre). Nothing here uses the model file's
// M_ij: a wrong entry there (or a wrong solve in the generated code) shows up.
struct cartesian {
  double m[n], l[n], g;
  cartesian(double m1, double m2, double m3, double m4, double l1, double l2, double l3, double l4, double g_)
      : m{m1, m2, m3, m4}, l{l1, l2, l3, l4}, g(g_) {}

  // State of (q, u): H, p, grad H; scale_* are sums of |terms| for the rounding bounds.
  struct result {
    double H, scale_H, p[n], gq[n], scale_gq[n];
    Eigen::Matrix4d M;  // J' diag(m) J, only for the condition number
  };
  result at(const double* q, const double* u) const {
    result r{};
    double vx[n], vy[n];
    for (int k = 0; k < n; ++k) {
      vx[k] = vy[k] = 0;
      for (int i = 0; i <= k; ++i) {
        vx[k] += l[i] * std::cos(q[i]) * u[i];
        vy[k] += l[i] * std::sin(q[i]) * u[i];
      }
    }
    double T = 0, V = 0, Vabs = 0;
    for (int k = 0; k < n; ++k) {
      T += 0.5 * m[k] * (vx[k] * vx[k] + vy[k] * vy[k]);
      double y = 0, yabs = 0;
      for (int i = 0; i <= k; ++i) y -= l[i] * std::cos(q[i]), yabs += l[i];
      V += g * m[k] * y;
      Vabs += g * m[k] * yabs;
    }
    r.H = T + V;
    r.scale_H = T + Vabs;
    for (int i = 0; i < n; ++i) {
      r.p[i] = 0;
      double dT = 0, dTabs = 0, mu = 0;
      for (int k = i; k < n; ++k) {
        r.p[i] += m[k] * l[i] * (vx[k] * std::cos(q[i]) + vy[k] * std::sin(q[i]));
        const double t = m[k] * l[i] * u[i] * (-vx[k] * std::sin(q[i]) + vy[k] * std::cos(q[i]));
        dT += t;
        dTabs += std::fabs(m[k] * l[i] * u[i]) * (std::fabs(vx[k]) + std::fabs(vy[k]));
        mu += m[k];
      }
      r.gq[i] = g * mu * l[i] * std::sin(q[i]) - dT;
      r.scale_gq[i] = g * mu * l[i] + dTabs;
    }
    Eigen::Matrix<double, 2 * n, n> J = Eigen::Matrix<double, 2 * n, n>::Zero();
    Eigen::Matrix<double, 2 * n, 1> w;
    for (int k = 0; k < n; ++k) {
      w(2 * k) = w(2 * k + 1) = m[k];
      for (int i = 0; i <= k; ++i) J(2 * k, i) = l[i] * std::cos(q[i]), J(2 * k + 1, i) = l[i] * std::sin(q[i]);
    }
    r.M = J.transpose() * w.asDiagonal() * J;
    return r;
  }
};

// kappa_2 of a symmetric positive definite 4 x 4 matrix by cyclic Jacobi rotations (the
// eigenvalues to a few ulp of |M|, plenty for a tolerance factor). Not SelfAdjointEigenSolver:
// its tridiagonalisation draws -Wmaybe-uninitialized from Eigen's headers at 4 x 4.
double condition_number(Eigen::Matrix4d A) {
  for (int sweep = 0; sweep < 30; ++sweep) {
    double off = 0;
    for (int p = 0; p < 4; ++p)
      for (int q = p + 1; q < 4; ++q) off += A(p, q) * A(p, q);
    if (off <= 1e-32 * A.squaredNorm()) break;
    for (int p = 0; p < 4; ++p)
      for (int q = p + 1; q < 4; ++q) {
        Eigen::JacobiRotation<double> J;
        if (!J.makeJacobi(A, p, q)) continue;  // already zero
        A.applyOnTheLeft(p, q, J.adjoint());
        A.applyOnTheRight(p, q, J);
      }
  }
  return A.diagonal().maxCoeff() / A.diagonal().minCoeff();
}

// Every header's kernels (each is generated separately) on the same samples.
template <class S>
void check_against_cartesian(const char* stem) {
  // Parameters other than the file's defaults, so that a default baked into the kernels
  // would show.
  typename S::parameters P;
  P.m1 = 1.3, P.m2 = 0.4, P.m3 = 0.9, P.m4 = 0.25, P.l1 = 0.6, P.l2 = 1.2, P.l3 = 0.5, P.l4 = 0.9, P.g = 3.7;
  const cartesian ref(P.m1, P.m2, P.m3, P.m4, P.l1, P.l2, P.l3, P.l4, P.g);
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> Uq(-M_PI, M_PI), Uu(-3.0, 3.0);
  Worst wH{"H vs Cartesian"}, wq{"dH/dq vs Cartesian"}, wp{"dH/dp vs u"};
  double kappa_max = 0;
  for (int trial = 0; trial < 500; ++trial) {
    double q[n], u[n];
    for (double& x : q) x = Uq(rng);
    for (double& x : u) x = Uu(rng);
    const auto c = ref.at(q, u);
    double z[2 * n];
    std::copy(q, q + n, z);
    std::copy(c.p, c.p + n, z + n);
    double g[2 * n];
    ASSERT_EQ(S::gradient(P, z, g), 0);
    const double H = S::hamiltonian(P, z);
    // Rounding: the generated code solves M v = p by Cholesky (backward stable), so v has a
    // relative error <~ c n kappa(M) eps; p itself is rounded here, and kappa amplifies that
    // too. H and dH/dq are sums of such terms (the sums of their |terms| are the scales).
    // 32 kappa eps covers the constant with margin; a wrong entry of M or a wrong sign is an
    // O(1) relative error.
    const double kappa = condition_number(c.M);
    kappa_max = std::max(kappa_max, kappa);
    const double f = 32.0 * kappa * kEps;
    const double tH = f * c.scale_H;
    wH.add(std::fabs(H - c.H), tH);
    EXPECT_NEAR(H, c.H, tH) << stem << ", trial " << trial;
    const double umax = max_abs(u, n);
    for (int i = 0; i < n; ++i) {
      const double tq = f * c.scale_gq[i], tp = f * umax;
      wq.add(std::fabs(g[i] - c.gq[i]), tq);
      wp.add(std::fabs(g[n + i] - u[i]), tp);
      EXPECT_NEAR(g[i], c.gq[i], tq) << stem << ", dH/dq" << i + 1 << ", trial " << trial;
      EXPECT_NEAR(g[n + i], u[i], tp) << stem << ", dH/dp" << i + 1 << ", trial " << trial;
    }
  }
  std::printf("[   STAT   ] %-40s max condition number of M(q) over the samples: %.3g\n", stem, kappa_max);
  wH.print(stem);
  wq.print(stem);
  wp.print(stem);
}

TEST(QuadruplePendulum, KernelsMatchCartesianMechanics) {
  check_against_cartesian<G1>("quadruple_pendulum_k1_gauss_1");
  check_against_cartesian<G2>("quadruple_pendulum_k2_gauss_2");
  check_against_cartesian<G3>("quadruple_pendulum_k3_gauss_3");
  check_against_cartesian<DG>("quadruple_pendulum_k1_discrete_gradient");
}

TEST(QuadruplePendulum, MassMatrixThatIsNotPositiveDefiniteIsAFault) {
  // m4 = 0: the last row of M vanishes, M is singular; the kernels say so instead of
  // returning numbers (LLT fails on the zero pivot).
  G2::parameters P;
  P.m4 = 0.0;
  const double z[2 * n] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8};
  double g[2 * n], hs[G2::n_hessian];
  EXPECT_EQ(G2::gradient(P, z, g), 1);
  EXPECT_EQ(G2::gradient_hessian(P, z, g, hs), 1);
  EXPECT_TRUE(std::isnan(G2::hamiltonian(P, z)));
}

// Central differences with the truncation error measured instead of guessed: with steps e
// and 2e, D(e) = f' + c e^2 + O(e^4) and D(2e) = f' + 4 c e^2 + O(e^4), so the truncation
// of D(e) is |D(2e) - D(e)| / 3; the tolerance takes 3 times that (|D(2e) - D(e)|). The
// rounding of D(e) is <= ~2 ulp(|f|max) / (2e) per evaluation pair: 16 eps max(1, |f|max) / e
// covers it and the rounding inside D(2e) - D(e). Both are far below any real error (a
// missing term of the Hessian of H is O(|v|^2 |M''|) or O(|M^-1|), i.e. O(0.1..10) here).
template <class F>
void central_columns(F&& f, const double* x, int nx, int nf, double e_rel, std::vector<double>& D,
                     std::vector<double>& tol, double& fmax_out) {
  D.assign(std::size_t(nx) * nf, 0.0);
  tol.assign(std::size_t(nx) * nf, 0.0);
  std::vector<double> xp(x, x + nx), fp(nf), fm(nf), fp2(nf), fm2(nf);
  double fmax = 0;
  for (int j = 0; j < nx; ++j) {
    const double e = e_rel * std::max(1.0, std::fabs(x[j]));
    auto eval = [&](double s, std::vector<double>& out) {
      xp[j] = x[j] + s;
      const double taken = xp[j] - x[j];
      f(xp.data(), out.data());
      fmax = std::max(fmax, max_abs(out.data(), nf));
      return taken;
    };
    const double a = eval(e, fp), b = eval(-e, fm), a2 = eval(2 * e, fp2), b2 = eval(-2 * e, fm2);
    xp[j] = x[j];
    for (int i = 0; i < nf; ++i) {
      const double d1 = (fp[i] - fm[i]) / (a - b), d2 = (fp2[i] - fm2[i]) / (a2 - b2);
      D[std::size_t(j) * nf + i] = d1;
      tol[std::size_t(j) * nf + i] = std::fabs(d2 - d1);
    }
    fmax_out = fmax;
    for (int i = 0; i < nf; ++i) tol[std::size_t(j) * nf + i] += 16.0 * kEps * std::max(1.0, fmax) / e;
  }
}

TEST(QuadruplePendulum, GradientAndHessianMatchCentralDifferences) {
  const G2::parameters P;
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> U(-2.5, 2.5);
  Worst wG{"gradient vs FD(hamiltonian)"}, wHs{"Hessian vs FD(gradient)"}, wS{"Hessian symmetry"};
  for (int trial = 0; trial < 50; ++trial) {
    double z[2 * n];
    for (double& x : z) x = U(rng);
    double g[2 * n], gh[2 * n], hs[G2::n_hessian];
    ASSERT_EQ(G2::gradient(P, z, g), 0);
    ASSERT_EQ(G2::gradient_hessian(P, z, gh, hs), 0);
    for (int i = 0; i < 2 * n; ++i) EXPECT_EQ(gh[i], g[i]) << "gradient_hessian's gradient, component " << i;
    std::vector<double> D, tol;
    double fmax = 0;
    central_columns([&](const double* x, double* out) { out[0] = G2::hamiltonian(P, x); }, z, 2 * n, 1, 1e-4, D,
                    tol, fmax);
    for (int b = 0; b < 2 * n; ++b) {
      wG.add(std::fabs(g[b] - D[b]), tol[b]);
      EXPECT_NEAR(g[b], D[b], tol[b]) << "dH/dz" << b << ", trial " << trial;
    }
    central_columns([&](const double* x, double* out) { ASSERT_EQ(G2::gradient(P, x, out), 0); }, z, 2 * n, 2 * n,
                    1e-4, D, tol, fmax);
    double full[2 * n][2 * n] = {};
    const double hmax = max_abs(hs, G2::n_hessian);
    for (int e = 0; e < G2::n_hessian; ++e) full[G2::hessian_pattern[e][0]][G2::hessian_pattern[e][1]] = hs[e];
    for (int a = 0; a < 2 * n; ++a)
      for (int b = 0; b < 2 * n; ++b) {
        const double fd = D[std::size_t(b) * 2 * n + a], t = tol[std::size_t(b) * 2 * n + a];
        wHs.add(std::fabs(full[a][b] - fd), t);
        EXPECT_NEAR(full[a][b], fd, t) << "Hessian (" << a << ", " << b << "), trial " << trial;
        // Symmetry: H_qq(a, b) and (b, a) come from different sums (dMv_a . w_b against
        // dMv_b . w_a), M^-1 from n separate solves: equal to rounding only, relative to the
        // largest entry (terms of that size cancel in the small ones): 64 eps of it.
        const double ts = 64 * kEps * std::max(1.0, hmax);
        wS.add(std::fabs(full[a][b] - full[b][a]), ts);
        EXPECT_NEAR(full[a][b], full[b][a], ts);
      }
  }
  wG.print("quadruple_pendulum_k2_gauss_2");
  wHs.print("quadruple_pendulum_k2_gauss_2");
  wS.print("quadruple_pendulum_k2_gauss_2");
}

// ---------------------------------------------------------------------------------------
// 2. Convergence orders at the end point against a reference run.
// T = 3 from the model's initial state (released from rest in a zigzag): a few swings of every
// rod with strong energy exchange, short enough that the sensitivity of the irregular motion
// stays mild (measured: a perturbation of q1 by 1e-8 grows to 6e-8 by t = 3, 9e-5 by t = 30).
// The step sizes are those where the measured error ratios per halving are within 2 % of
// 2^order; coarser steps are pre-asymptotic (cG(2) at h = 0.05 happens to be more accurate
// than at h = 0.04).
constexpr double kT = 3.0;
using state = Eigen::Matrix<double, 2 * n, 1>;

template <class S>
state run_to_T(int steps) {
  // Newton to convergence (increment 1e-10 relative, then quadratic: the iteration error is
  // far below the discretisation errors measured here).
  tfem::newton_options o = tfem::cg_stepper<S>::default_options();
  o.iteration = tfem::iteration_kind::newton;
  tfem::cg_stepper<S> st(typename S::parameters{}, o);
  typename tfem::cg_stepper<S>::state_type z;
  S::initial_state(st.parameters(), z.data());
  const double h = kT / steps;  // every step the same h, ending on T up to rounding of t only
  for (int i = 0; i < steps; ++i) {
    const auto r = st.do_step(z, i * h, h);
    EXPECT_EQ(r.status, tfem::newton_status::converged) << S::quadrature_name << ", step " << i;
    if (r.status != tfem::newton_status::converged) break;
  }
  return z;
}

// Reference: cG(3) gauss:3 (order 6) with h = 1e-3. Its own error is estimated from the run
// with 2h: err(h) ~ |z(2h) - z(h)| / (2^6 - 1), and required to be 100x below the smallest
// error that enters a fit (kFitFloor).
constexpr int kRefSteps = 3000;
// The runs of the fits have at most 2400 steps: their rounding, <~ steps * eps |z| ~ 3e-12
// even if it added up linearly, stays below kFitFloor.
constexpr double kFitFloor = 1e-11;

const state& reference() {
  static const state ref = [] {
    const state fine = run_to_T<G3>(kRefSteps), coarse = run_to_T<G3>(kRefSteps / 2);
    const double est = (coarse - fine).lpNorm<Eigen::Infinity>() / 63.0;
    std::printf("[   STAT   ] reference cG(3) gauss:3, h = %.1e: estimated error %.3g (|z(2h) - z(h)| / 63)\n",
                kT / kRefSteps, est);
    EXPECT_LT(est, kFitFloor / 100) << "the reference is not accurate enough for the fits";
    return fine;
  }();
  return ref;
}

double fitted_slope(const std::vector<double>& h, const std::vector<double>& e) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double m = static_cast<double>(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double a = std::log(h[i]), b = std::log(e[i]);
    sx += a, sy += b, sxx += a * a, sxy += a * b;
  }
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

template <class S>
double end_point_slope(const char* what, const std::vector<int>& steps) {
  const state& ref = reference();
  std::vector<double> hs, es;
  std::printf("[   STAT   ] %s:", what);
  for (int N : steps) {
    const state diff = run_to_T<S>(N) - ref;
    const double e = diff.lpNorm<Eigen::Infinity>();
    std::printf(" h = %.5g: %.3e;", kT / N, e);
    if (e > kFitFloor) hs.push_back(kT / N), es.push_back(e);
  }
  EXPECT_GE(hs.size(), 3u) << "too few step sizes above the fit floor";
  const double s = fitted_slope(hs, es);
  std::printf(" fitted slope %.3f\n", s);
  return s;
}

TEST(QuadruplePendulumConvergence, GaussK1IsOrder2) {
  EXPECT_NEAR(end_point_slope<G1>("cG(1) gauss:1", {300, 600, 1200, 2400}), 2.0, 0.2);
}

TEST(QuadruplePendulumConvergence, GaussK2IsOrder4) {
  EXPECT_NEAR(end_point_slope<G2>("cG(2) gauss:2", {150, 300, 600, 1200}), 4.0, 0.2);
}

TEST(QuadruplePendulumConvergence, GaussK3IsOrder6) {
  // h = 0.015 .. 0.0075 (error 1e-8 .. 1.6e-10): at h = 0.02 the ratio per step is still
  // 2 % short of the asymptotic one, at h = 0.005 the error (1.4e-11) nears the floor.
  EXPECT_NEAR(end_point_slope<G3>("cG(3) gauss:3", {200, 250, 300, 400}), 6.0, 0.2);
}

// ---------------------------------------------------------------------------------------
// 3. Energy with the discrete gradient (47): |H_n - H_0| <= 1e-13 max(1, |H_0|) (the bound of
// test_conservation.cpp). Checked on the double states z_n and on the tracked states
// z_n - compensation (long double), see cg_stepper::set_extended_refinement. The
// representation floor 8 eps |z|_inf |grad H|_1 (rounding z to doubles) is printed: here
// |z|_inf <= 5.3 (p1) along the run and the floor is measured <= 1.8e-13, far below the bound
// 1e-13 |H_0| = 5.1e-12, so the double states are held to the bound itself.
using tfem_test::energy_bound;
using tfem_test::energy_run;
using tfem_test::random_steps;
using tfem_test::run_energy;

void expect_energy_conserved(const energy_run& r, const char* what) {
  ASSERT_TRUE(r.ok) << what << ": the iteration failed after " << r.steps << " steps";
  std::printf("[   STAT   ] %-44s H0 = %.6f, max |H_n - H_0| = %.3e (tracked %.3e, floor %.3e, bound %.3e)\n",
              what, r.H0, r.max_dH, r.max_dH_tracked, r.max_floor, energy_bound(r));
  EXPECT_LE(r.max_dH_tracked, energy_bound(r)) << what;
  EXPECT_LE(r.max_dH, energy_bound(r)) << what;
}

TEST(QuadruplePendulumEnergy, DiscreteGradientUniform1e4Steps) {
  // h = 0.01 up to t = 100: hundreds of swings.
  const auto r = run_energy<DG>(std::vector<double>(10000, 0.01));
  expect_energy_conserved(r, "discrete gradient, 1e4 x h = 0.01");
}

TEST(QuadruplePendulumEnergy, DiscreteGradientRandomSteps) {
  const auto r = run_energy<DG>(random_steps(10000, 0.001, 0.02, 4444));
  expect_energy_conserved(r, "discrete gradient, 1e4 steps in [1e-3, 2e-2]");
}

TEST(QuadruplePendulumEnergy, MidpointOnTheSameGridIsFarOutsideTheBound) {
  // The same second-order element with the standard one-point rule: its energy error is
  // O(h^2), not round-off, so the bound above would catch a discrete gradient that is
  // merely a midpoint rule.
  const auto r = run_energy<G1>(std::vector<double>(2000, 0.01));
  ASSERT_TRUE(r.ok);
  std::printf("[   STAT   ] midpoint, 2000 x h = 0.01: max |H_n - H_0| = %.3e\n", r.max_dH);
  EXPECT_GT(r.max_dH, 1e4 * energy_bound(r));
}

// ---------------------------------------------------------------------------------------
// 4. residual_tangent against central differences of residual (the unknowns are stage
// increments for gauss:k, nodal increments for (47)). Random z1 in [-2, 2]^8 (|p| <= 2: the
// rods move at O(1) rad/s), unknowns in [-0.1, 0.1], h in {0.01, 0.1, 0.5}. FD as in
// central_columns: step 1e-5 max(1, |x|) (the rounding term 16 eps |R| / e ~ 3.5e-10 |R| is
// then comparable to the truncation), the truncation measured by the 2e difference.
// The discrete gradient has a round-off guard (guard_fraction): for |d|_inf below
// guard_fraction (1 + |z1|_inf) it integrates grad H along the segment by 8-point Gauss,
// above it uses the literal quotient in long double. Both branches are tested, each a factor
// >= 30 from the switch also at x +- 2e: small d with |d_j| in [0.5e-5, 2e-5] and FD step
// 1e-2 |d_j| (the rule's third derivatives grow like 1/|d|; the measured truncation covers
// it), large d with |d_j| in [0.1, 0.5].
template <class S, class = void>
struct has_guard : std::false_type {};
template <class S>
struct has_guard<S, std::void_t<decltype(S::guard_fraction)>> : std::true_type {};

template <class S>
void check_tangent(const char* stem, unsigned seed) {
  constexpr int nu = S::n_unknowns;
  constexpr bool guarded = has_guard<S>::value;
  const typename S::parameters P{};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> Uz(-2.0, 2.0), Ud(-0.1, 0.1), Usmall(0.5e-5, 2e-5), Ularge(0.1, 0.5);
  std::bernoulli_distribution coin(0.5);
  const double h_choices[3] = {0.01, 0.1, 0.5};
  Worst wK[3] = {{"K vs FD(residual)"}, {"K vs FD(residual), small d"}, {"K vs FD(residual), large d"}};
  Worst wR{"R of residual_tangent vs residual"};
  const int trials = guarded ? 40 : 20;
  for (int trial = 0; trial < trials; ++trial) {
    const int regime = guarded ? 1 + trial % 2 : 0;  // 0 standard, 1 small d, 2 large d
    const double h = h_choices[trial % 3];
    double z1[S::n_state], x[nu];
    for (double& v : z1) v = Uz(rng);
    for (double& v : x)
      v = regime == 0 ? Ud(rng) : (coin(rng) ? 1.0 : -1.0) * (regime == 1 ? Usmall(rng) : Ularge(rng));
    SCOPED_TRACE(::testing::Message() << stem << ", trial " << trial << ", h = " << h);
    double e_rel = 1e-5;
    if constexpr (guarded) {
      const double switch_at = S::guard_fraction * (1.0 + max_abs(z1, S::n_state));
      if (regime == 1) {
        e_rel = 1e-2 * 0.5e-5;  // relative to max(1, |x_j|) = 1: 5e-8 <= 1e-2 |x_j|
        ASSERT_LT(30.0 * (max_abs(x, nu) + 2 * e_rel), switch_at) << "small d too close to the guard switch";
      } else {
        double lo = 1e300;
        for (double v : x) lo = std::min(lo, std::fabs(v));
        ASSERT_GT(lo - 2 * e_rel, 30.0 * switch_at) << "large d too close to the guard switch";
      }
    }
    double R[nu], Rt[nu];
    std::vector<double> K(std::size_t(nu) * nu, std::nan(""));
    ASSERT_EQ(S::residual(P, z1, x, h, R), 0);
    ASSERT_EQ(S::residual_tangent(P, z1, x, h, Rt, K.data()), 0);
    // Same gradient evaluations, same sums: equal to a few ulp of the largest term.
    for (int i = 0; i < nu; ++i) {
      const double t = 4 * kEps * std::max(1.0, max_abs(R, nu));
      wR.add(std::fabs(Rt[i] - R[i]), t);
      EXPECT_NEAR(Rt[i], R[i], t) << "R component " << i;
    }
    std::vector<double> D, tol;
    double fmax = 0;
    central_columns([&](const double* xx, double* out) { ASSERT_EQ(S::residual(P, z1, xx, h, out), 0); }, x, nu, nu,
                    e_rel, D, tol, fmax);
    for (int j = 0; j < nu; ++j)
      for (int i = 0; i < nu; ++i) {
        const std::size_t c = std::size_t(j) * nu + i;
        wK[regime].add(std::fabs(K[c] - D[c]), tol[c]);
        EXPECT_NEAR(K[c], D[c], tol[c]) << "K(" << i << ", " << j << ")";
      }
  }
  for (int r = 0; r < 3; ++r)
    if (wK[r].count) wK[r].print(stem);
  wR.print(stem);
}

TEST(QuadruplePendulumTangent, GaussK1) { check_tangent<G1>("quadruple_pendulum_k1_gauss_1", 901); }
TEST(QuadruplePendulumTangent, GaussK2) { check_tangent<G2>("quadruple_pendulum_k2_gauss_2", 902); }
TEST(QuadruplePendulumTangent, GaussK3) { check_tangent<G3>("quadruple_pendulum_k3_gauss_3", 903); }
TEST(QuadruplePendulumTangent, DiscreteGradient) {
  check_tangent<DG>("quadruple_pendulum_k1_discrete_gradient", 904);
}

}  // namespace
