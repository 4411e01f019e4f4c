// The full z = (q, p) system (41) with a rule of exactly k nodes (gauss:k, midpoint
// for k = 1), written in the stage increments Y_l = z(xi_l) - z_1: the Runge-Kutta
// form (A.1)-(A.3) of the element,
//   R_l(Y) = Y_l - h sum_m a_lm Jmat grad H(z_1 + Y_m),   a = N^T A^-1 W,   l = 1..k,
// which is (41) multiplied by the constant matrix N^T A^-1 (so the same roots).
// The scheme supplies n_quad (= k), the tables a[n_quad][n_quad], D[k][n_quad] (= N^-T)
// and N[k][n_quad], and the kernels gradient / gradient_hessian; the unknowns are laid
// out as y[l * n_state + i]. Jmat turns the gradient into the vector field (3):
// dq/dt = dH/dp, dp/dt = -dH/dq.
#pragma once

#include <type_traits>

#include "inline.hpp"

namespace tfem::forms {

// Number of slots of a scheme's Hessian buffers (at least 1: no zero-length arrays).
template <class S>
constexpr int hessian_slots = S::n_hessian > 0 ? S::n_hessian : 1;

// Whether the scheme evaluates its k stage gradients itself: headers made with --simd-stages
// do it in SIMD lanes (stage_lanes.hpp), so every form built on stage_gradients (the energy
// correction's too) gets the lanes without knowing of xsimd.
template <class S, class = void>
struct has_own_stage_gradients : std::false_type {};
template <class S>
struct has_own_stage_gradients<S, std::void_t<decltype(&S::stage_gradients)>> : std::true_type {};

// G[m] = grad H(z_1 + Y_m), m = 1..k. Returns the first fault of gradient.
template <class S>
TFEM_FORMS_INLINE int stage_gradients(const typename S::parameters& P, const double* z1, const double* y,
                           double (*G)[S::n_state]) {
  if constexpr (has_own_stage_gradients<S>::value) return S::stage_gradients(P, z1, y, G);
  for (int m = 0; m < S::n_quad; ++m) {
    double zm[S::n_state];
    for (int i = 0; i < S::n_state; ++i) zm[i] = z1[i] + y[m * S::n_state + i];
    if (const int fault = S::gradient(P, zm, G[m])) return fault;
  }
  return 0;
}

// G[m] and the Hessian entries hs[m] (hessian_pattern) at the stages, for the tangent.
template <class S>
inline int stage_gradients_hessians(const typename S::parameters& P, const double* z1, const double* y,
                                    double (*G)[S::n_state], double (*hs)[hessian_slots<S>]) {
  for (int m = 0; m < S::n_quad; ++m) {
    double zm[S::n_state];
    for (int i = 0; i < S::n_state; ++i) zm[i] = z1[i] + y[m * S::n_state + i];
    if (const int fault = S::gradient_hessian(P, zm, G[m], hs[m])) return fault;
  }
  return 0;
}

// Phi_l = h sum_m a_lm Jmat G_m from the stage gradients G (Jmat G = (dH/dp, -dH/dq)).
template <class S>
inline void stage_map_from_gradients(double h, const double (*G)[S::n_state], double* phi) {
  constexpr int n = S::ndof, ns = S::n_state;
  for (int l = 0; l < S::n_quad; ++l)
    for (int i = 0; i < n; ++i) {
      double sq = 0.0, sp = 0.0;
      for (int m = 0; m < S::n_quad; ++m) {
        sq += S::a[l][m] * G[m][n + i];
        sp += S::a[l][m] * G[m][i];
      }
      phi[l * ns + i] = h * sq;
      phi[l * ns + n + i] = -h * sp;
    }
}

// R_l = Y_l - Phi_l from the stage gradients G.
template <class S>
inline void stage_residual_from_gradients(const double* y, double h, const double (*G)[S::n_state], double* R) {
  stage_map_from_gradients<S>(h, G, R);
  for (int c = 0; c < S::n_unknowns; ++c) R[c] = y[c] - R[c];
}

// The residual R(Y) above.
template <class S>
TFEM_FORMS_INLINE int stage_residual(const typename S::parameters& P, const double* z1, const double* y, double h,
                          double* R) {
  double G[S::n_quad][S::n_state];
  if (const int fault = stage_gradients<S>(P, z1, y, G)) return fault;
  stage_residual_from_gradients<S>(y, h, G, R);
  return 0;
}

// Phi(Y) above: R = Y - Phi(Y), i.e. S = identity. The same gradient evaluations as the
// residual; Lipschitz constant h |a| L for a gradient with Lipschitz constant L.
template <class S>
TFEM_FORMS_INLINE int stage_fixed_point_map(const typename S::parameters& P, const double* z1, const double* y, double h,
                                 double* phi) {
  double G[S::n_quad][S::n_state];
  if (const int fault = stage_gradients<S>(P, z1, y, G)) return fault;
  stage_map_from_gradients<S>(h, G, phi);
  return 0;
}

// Phi swept Gauss-Seidel style, for H = T(p) + V(q) (the scheme's gradient_q reads only q,
// gradient_p only p): first the p stages from the current q stages,
//   Phi_p,l = -h sum_m a_lm dH/dq(q_1 + Yq_m),
// then the q stages from these new p stages,
//   Phi_q,l = h sum_m a_lm dH/dp(p_1 + Phi_p,m).
// The same k gradient evaluations per sweep as Phi, and the same fixed points; but each sweep
// now carries the update of the p stages into the q stages, as the q-only iteration of
// GNI_IRK2 does (Hairer, Lubich & Wanner, GNI, VIII.6), so a sweep contracts like two
// Jacobi sweeps: measured on the pendulum (h = 0.01), 3.6 sweeps per step against 6.3
// (tfem bench --only fixed-point). The input Yp is not read. At a fixed point Y of this
// map, R(Y) = 0; near it, |R(Y)| <= (1 + h |a| L) |Y - Phi(Y)|, so the fixed point's
// residual test (fixed_point.hpp) stays a test of R.
template <class S>
TFEM_FORMS_INLINE int stage_gauss_seidel_map(const typename S::parameters& P, const double* z1, const double* y,
                                             double h, double* phi) {
  constexpr int n = S::ndof, ns = S::n_state;
  double g[S::n_quad][n];
  for (int m = 0; m < S::n_quad; ++m) {
    double zm[ns];
    for (int i = 0; i < n; ++i) zm[i] = z1[i] + y[m * ns + i];
    if (const int fault = S::gradient_q(P, zm, g[m])) return fault;
  }
  for (int l = 0; l < S::n_quad; ++l)
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int m = 0; m < S::n_quad; ++m) s += S::a[l][m] * g[m][i];
      phi[l * ns + n + i] = -h * s;
    }
  for (int m = 0; m < S::n_quad; ++m) {
    double zm[ns];
    for (int i = 0; i < n; ++i) zm[n + i] = z1[n + i] + phi[m * ns + n + i];
    if (const int fault = S::gradient_p(P, zm, g[m])) return fault;
  }
  for (int l = 0; l < S::n_quad; ++l)
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int m = 0; m < S::n_quad; ++m) s += S::a[l][m] * g[m][i];
      phi[l * ns + i] = h * s;
    }
  return 0;
}

// Phi swept Gauss-Seidel style for a natural system with q-dependent mass, H = 1/2 p' M(q)^-1 p
// + V(q), whose dH/dp = M(q)^-1 p is linear in p. The scheme's gradient_inverse_mass gives
// dH/dq and M^-1 at the current stages z_1 + Y_m from one set of subexpressions; then
//   Phi_p,l = -h sum_m a_lm dH/dq(z_1 + Y_m),
//   Phi_q,l =  h sum_m a_lm M(q_1 + Yq_m)^-1 (p_1 + Phi_p,m).
// The same k kernel evaluations per sweep as Phi and the same fixed points (at Y = Phi(Y) the
// second line is dH/dp at the stages). The coupling q <- p, the one that makes a Jacobi sweep
// of a stiff-ish oscillation contract slowly, is now taken Gauss-Seidel style; only M^-1 and
// the term -1/2 v' dM/dq v of dH/dq lag a sweep behind. Unlike stage_gauss_seidel_map this map
// reads the p stages, so the fixed point judges the whole increment.
template <class S>
TFEM_FORMS_INLINE int stage_mass_gauss_seidel_map(const typename S::parameters& P, const double* z1,
                                                  const double* y, double h, double* phi) {
  constexpr int n = S::ndof, ns = S::n_state;
  double g[S::n_quad][ns];
  double mi[S::n_quad][n * n];
  for (int m = 0; m < S::n_quad; ++m) {
    double zm[ns];
    for (int i = 0; i < ns; ++i) zm[i] = z1[i] + y[m * ns + i];
    if (const int fault = S::gradient_inverse_mass(P, zm, g[m], mi[m])) return fault;
  }
  for (int l = 0; l < S::n_quad; ++l)
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int m = 0; m < S::n_quad; ++m) s += S::a[l][m] * g[m][i];
      phi[l * ns + n + i] = -h * s;
    }
  double v[S::n_quad][n];
  for (int m = 0; m < S::n_quad; ++m)
    for (int r = 0; r < n; ++r) {
      double s = 0.0;
      for (int c = 0; c < n; ++c) s += mi[m][r * n + c] * (z1[n + c] + phi[m * ns + n + c]);
      v[m][r] = s;
    }
  for (int l = 0; l < S::n_quad; ++l)
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int m = 0; m < S::n_quad; ++m) s += S::a[l][m] * v[m][i];
      phi[l * ns + i] = h * s;
    }
  return 0;
}

// The tangent dR/dY (column-major, n_unknowns^2) as loops over the blocks and the
// Hessian pattern: delta_lm Id - h a_lm Jmat Hess H(z_1 + Y_m). For large systems, where
// the generator's one-assignment-per-entry assembly would not compile in reasonable time;
// the entries are the same doubles.
template <class S>
inline void stage_tangent_loops(double h, const double (*hs)[hessian_slots<S>], double* K) {
  constexpr int n = S::ndof, ns = S::n_state, nu = S::n_unknowns;
  for (int c = 0; c < nu * nu; ++c) K[c] = 0.0;
  for (int c = 0; c < nu; ++c) K[c * nu + c] = 1.0;
  for (int m = 0; m < S::n_quad; ++m)
    for (int l = 0; l < S::n_quad; ++l) {
      const double ha = h * S::a[l][m];
      if (ha == 0.0) continue;
      for (int e = 0; e < S::n_hessian; ++e) {
        // Hessian row a is the derivative of dH/dz_a, which enters R_q (a >= n, sign -)
        // or R_p (a < n, sign +).
        const int a = S::hessian_pattern[e][0], b = S::hessian_pattern[e][1];
        const int row = a >= n ? a - n : a + n;
        K[(m * ns + b) * nu + l * ns + row] += (a >= n ? -ha : ha) * hs[m][e];
      }
    }
}

// Nodal increments d_J = sum_l D_Jl Y_l.
template <class S>
TFEM_FORMS_INLINE int stage_nodes_from_unknowns(const double* y, double* dz) {
  for (int J = 0; J < S::k; ++J)
    for (int i = 0; i < S::n_state; ++i) {
      double s = 0.0;
      for (int l = 0; l < S::n_quad; ++l) s += S::D[J][l] * y[l * S::n_state + i];
      dz[J * S::n_state + i] = s;
    }
  return 0;
}

// Y_l = sum_J N_Jl d_J, e.g. of a predictor's nodal increments.
template <class S>
TFEM_FORMS_INLINE void stage_unknowns_from_nodes(const double* dz, double* y) {
  for (int l = 0; l < S::n_quad; ++l)
    for (int i = 0; i < S::n_state; ++i) {
      double s = 0.0;
      for (int J = 0; J < S::k; ++J) s += S::N[J][l] * dz[J * S::n_state + i];
      y[l * S::n_state + i] = s;
    }
}

}  // namespace tfem::forms
