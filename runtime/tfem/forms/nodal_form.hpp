// The full z = (q, p) system of Table V generalised to any k: residual (41) in the
// nodal increments d_J = z_J - z_1, J = 2..k+1,
//   R_I(d) = sum_J A_IJ d_J - h sum_l W_Il Jmat grad H(z(xi_l)),   z(xi_l) = z_1 + sum_J N_Jl d_J,
// with A_IJ = int M~_I M'_J, W_Il = w_l M~_I(xi_l), N_Jl = M_J(xi_l) ((41), (43)).
// The scheme supplies n_quad, the tables A[k][k], Ainv[k][k] (A^-1, exact rationals
// rounded once), W[k][n_quad], N[k][n_quad], and the kernels gradient /
// gradient_hessian; unknowns and residual are laid out as d[(J-2) * n_state + i].
#pragma once

#include "inline.hpp"

#include "stage_form.hpp"  // hessian_slots

namespace tfem::forms {

// z(xi_l) = z_1 + sum_J N_Jl d_J.
template <class S>
TFEM_FORMS_INLINE void nodal_stage_value(int l, const double* z1, const double* d, double* zl) {
  for (int i = 0; i < S::n_state; ++i) {
    double s = 0.0;
    for (int J = 0; J < S::k; ++J) s += S::N[J][l] * d[J * S::n_state + i];
    zl[i] = z1[i] + s;
  }
}

// R_I = sum_J A_IJ d_J, the derivative term of (41).
template <class S>
TFEM_FORMS_INLINE void nodal_residual_start(const double* d, double* R) {
  for (int I = 0; I < S::k; ++I)
    for (int i = 0; i < S::n_state; ++i) {
      double s = 0.0;
      for (int J = 0; J < S::k; ++J) s += S::A[I][J] * d[J * S::n_state + i];
      R[I * S::n_state + i] = s;
    }
}

// R_I -= h W_Il Jmat g: dq/dt = dH/dp, dp/dt = -dH/dq (3).
template <class S>
TFEM_FORMS_INLINE void nodal_residual_add_force(int l, double h, const double* g, double* R) {
  constexpr int n = S::ndof, ns = S::n_state;
  for (int I = 0; I < S::k; ++I) {
    const double c = h * S::W[I][l];
    for (int i = 0; i < n; ++i) {
      R[I * ns + i] -= c * g[n + i];
      R[I * ns + n + i] += c * g[i];
    }
  }
}

// The residual (41).
template <class S>
TFEM_FORMS_INLINE int nodal_residual(const typename S::parameters& P, const double* z1, const double* d, double h,
                          double* R) {
  nodal_residual_start<S>(d, R);
  for (int l = 0; l < S::n_quad; ++l) {
    double zl[S::n_state], g[S::n_state];
    nodal_stage_value<S>(l, z1, d, zl);
    if (const int fault = S::gradient(P, zl, g)) return fault;
    nodal_residual_add_force<S>(l, h, g, R);
  }
  return 0;
}

// Phi(d) = (A^-1 (x) Id) h sum_l W_Il Jmat grad H(z(xi_l)): R = (A (x) Id)(d - Phi(d)),
// i.e. d - Phi(d) = S R(d) with S = A^-1 (x) Id. The same gradient evaluations as the
// residual.
template <class S>
TFEM_FORMS_INLINE int nodal_fixed_point_map(const typename S::parameters& P, const double* z1, const double* d, double h,
                                 double* phi) {
  constexpr int n = S::ndof, ns = S::n_state;
  double F[S::k][S::n_state] = {};  // h sum_l W_Il Jmat grad H(z(xi_l))
  for (int l = 0; l < S::n_quad; ++l) {
    double zl[S::n_state], g[S::n_state];
    nodal_stage_value<S>(l, z1, d, zl);
    if (const int fault = S::gradient(P, zl, g)) return fault;
    for (int I = 0; I < S::k; ++I) {
      const double c = h * S::W[I][l];
      for (int i = 0; i < n; ++i) {
        F[I][i] += c * g[n + i];
        F[I][n + i] -= c * g[i];
      }
    }
  }
  for (int I = 0; I < S::k; ++I)
    for (int i = 0; i < ns; ++i) {
      double s = 0.0;
      for (int J = 0; J < S::k; ++J) s += S::Ainv[I][J] * F[J][i];
      phi[I * ns + i] = s;
    }
  return 0;
}

// The residual, and v[l] = h Hess H(z(xi_l)) (hessian_pattern entries) for the tangent.
template <class S>
TFEM_FORMS_INLINE int nodal_residual_hessians(const typename S::parameters& P, const double* z1, const double* d, double h,
                                   double* R, double (*v)[hessian_slots<S>]) {
  nodal_residual_start<S>(d, R);
  for (int l = 0; l < S::n_quad; ++l) {
    double zl[S::n_state], g[S::n_state];
    nodal_stage_value<S>(l, z1, d, zl);
    if (const int fault = S::gradient_hessian(P, zl, g, v[l])) return fault;
    nodal_residual_add_force<S>(l, h, g, R);
    for (int e = 0; e < S::n_hessian; ++e) v[l][e] *= h;
  }
  return 0;
}

// The tangent dR/dd = A (x) Id - h sum_l W_Il N_Jl Jmat Hess H(z(xi_l)) (column-major) as
// loops, from v of nodal_residual_hessians and the scheme's table WN[I][J][l] = W_Il N_Jl
// (the exact products rounded once, as the generator's unrolled assembly folds them). For
// large systems, where one assignment per entry would not compile in reasonable time.
template <class S>
TFEM_FORMS_INLINE void nodal_tangent_loops(const double (*v)[hessian_slots<S>], double* K) {
  constexpr int n = S::ndof, ns = S::n_state, nu = S::n_unknowns;
  for (int c = 0; c < nu * nu; ++c) K[c] = 0.0;
  for (int J = 0; J < S::k; ++J)
    for (int I = 0; I < S::k; ++I)
      for (int b = 0; b < ns; ++b) K[(J * ns + b) * nu + I * ns + b] = S::A[I][J];
  for (int J = 0; J < S::k; ++J)
    for (int I = 0; I < S::k; ++I)
      for (int l = 0; l < S::n_quad; ++l) {
        const double c = S::WN[I][J][l];
        if (c == 0.0) continue;
        for (int e = 0; e < S::n_hessian; ++e) {
          // Row a of Hess H lands in row a + n (a < n, sign +) or a - n (a >= n, sign -).
          const int a = S::hessian_pattern[e][0], b = S::hessian_pattern[e][1];
          const int row = a >= n ? a - n : a + n;
          K[(J * ns + b) * nu + I * ns + row] += (a >= n ? -c : c) * v[l][e];
        }
      }
}

// The unknowns are the nodal increments themselves.
template <class S>
TFEM_FORMS_INLINE int nodal_nodes_from_unknowns(const double* x, double* dz) {
  for (int i = 0; i < S::n_unknowns; ++i) dz[i] = x[i];
  return 0;
}

template <class S>
TFEM_FORMS_INLINE void nodal_unknowns_from_nodes(const double* dz, double* x) {
  for (int i = 0; i < S::n_unknowns; ++i) x[i] = dz[i];
}

}  // namespace tfem::forms
