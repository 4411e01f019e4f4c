// The eliminated form for natural systems with a constant mass matrix M (paper section
// 4, Tables II-IV generalised to any k and n): Newton on the q increments
// Dq_J = q_J - q_1, J = 2..k+1, only,
//   R_I(Dq) = (1/h) M sum_J E_IJ Dq_J + e_I p_1 + h sum_l W_Il dV/dq(q(xi_l))   (R1, K1)
//   p_J - p_1 = (1/h) M sum_L G_JL Dq_L + g1_J p_1                           (momentum updates)
// with q(xi_l) = q_1 + sum_J N_Jl Dq_J. The scheme supplies n_quad, the tables E[k][k],
// Einv[k][k] (E^-1, exact rationals rounded once), e[k], G[k][k], g1[k], W[k][n_quad],
// N[k][n_quad], and the kernels mass_matrix, mass_matrix_inverse (or, for a diagonal M,
// mass_matrix_diagonal_entries and mass_matrix_inverse_diagonal_entries), force and
// force_jacobian (with n_force_jacobian, force_jacobian_pattern); unknowns and residual
// are laid out as x[(J-2) * ndof + i].
#pragma once

#include "../scheme_traits.hpp"
#include "inline.hpp"

namespace tfem::forms {

// q(xi_l) = q_1 + sum_J N_Jl Dq_J.
template <class S>
inline void eliminated_stage_value(int l, const double* z1, const double* x, double* ql) {
  for (int i = 0; i < S::ndof; ++i) {
    double s = 0.0;
    for (int J = 0; J < S::k; ++J) s += S::N[J][l] * x[J * S::ndof + i];
    ql[i] = z1[i] + s;
  }
}

// The scheme's constant M (or M^-1) as the eliminated form applies it. A diagonal M
// (mass_matrix_is_diagonal) is held by its diagonal (mass_matrix_diagonal_entries): a
// product costs n multiplications and no n x n array is written per evaluation (the FPU
// chain with 64 masses wrote 16384 doubles of M^-1 per fixed-point sweep). The products
// give the same doubles as the dense ones, whose other terms are exact zeros.
template <class S, bool diagonal = mass_matrix_is_diagonal<S>()>
struct constant_mass {
  static constexpr int n = S::ndof;
  double m[n][n];
  void load(const typename S::parameters& P) { S::mass_matrix(P, m); }
  int load_inverse(const typename S::parameters& P) { return S::mass_matrix_inverse(P, m); }
  double operator()(int i, int j) const { return m[i][j]; }
  void apply(const double* v, double* out) const {
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int j = 0; j < n; ++j) s += m[i][j] * v[j];
      out[i] = s;
    }
  }
};
template <class S>
struct constant_mass<S, true> {
  static constexpr int n = S::ndof;
  double d[n];
  void load(const typename S::parameters& P) { S::mass_matrix_diagonal_entries(P, d); }
  int load_inverse(const typename S::parameters& P) { return S::mass_matrix_inverse_diagonal_entries(P, d); }
  double operator()(int i, int j) const { return i == j ? d[i] : 0.0; }
  void apply(const double* v, double* out) const {
    for (int i = 0; i < n; ++i) out[i] = d[i] * v[i];
  }
};

// R_I = (1/h) M sum_J E_IJ Dq_J + e_I p_1: the linear part (R1 + K1 q^ of Tables II-IV).
template <class S>
inline void eliminated_residual_start(const typename S::parameters& P, const double* z1, const double* x, double h,
                                      double* R, constant_mass<S>& Mc) {
  constexpr int n = S::ndof;
  Mc.load(P);
  double Mx[S::k][n];  // M Dq_J
  for (int J = 0; J < S::k; ++J) Mc.apply(x + J * n, Mx[J]);
  for (int I = 0; I < S::k; ++I)
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int J = 0; J < S::k; ++J) s += S::E[I][J] * Mx[J][i];
      R[I * n + i] = s / h + S::e[I] * z1[n + i];
    }
}

// The residual (Tables II-IV, (a)).
template <class S>
inline int eliminated_residual(const typename S::parameters& P, const double* z1, const double* x, double h,
                               double* R) {
  constexpr int n = S::ndof;
  constant_mass<S> Mc;
  eliminated_residual_start<S>(P, z1, x, h, R, Mc);
  for (int l = 0; l < S::n_quad; ++l) {
    double ql[n], f[n];
    eliminated_stage_value<S>(l, z1, x, ql);
    S::force(P, ql, f);
    for (int I = 0; I < S::k; ++I)
      for (int i = 0; i < n; ++i) R[I * n + i] += h * S::W[I][l] * f[i];
  }
  return 0;
}

// Phi(Dq) = -h (E^-1 (x) M^-1) (e_I p_1 + h sum_l W_Il dV/dq(q(xi_l))): since
// R = (1/h) (E (x) M) Dq + b, Dq - Phi(Dq) = S R(Dq) with S = h (E^-1 (x) M^-1). The same
// force evaluations as the residual. Returns 1 if M is not positive definite
// (mass_matrix_inverse).
template <class S>
inline int eliminated_fixed_point_map(const typename S::parameters& P, const double* z1, const double* x, double h,
                                      double* phi) {
  constexpr int n = S::ndof;
  constant_mass<S> Mi;
  if (const int fault = Mi.load_inverse(P)) return fault;
  double b[S::k][n];
  for (int I = 0; I < S::k; ++I)
    for (int i = 0; i < n; ++i) b[I][i] = S::e[I] * z1[n + i];
  for (int l = 0; l < S::n_quad; ++l) {
    double ql[n], f[n];
    eliminated_stage_value<S>(l, z1, x, ql);
    S::force(P, ql, f);
    for (int I = 0; I < S::k; ++I)
      for (int i = 0; i < n; ++i) b[I][i] += h * S::W[I][l] * f[i];
  }
  double mb[S::k][n];  // M^-1 b_J
  for (int J = 0; J < S::k; ++J) Mi.apply(b[J], mb[J]);
  for (int I = 0; I < S::k; ++I)
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int J = 0; J < S::k; ++J) s += S::Einv[I][J] * mb[J][i];
      phi[I * n + i] = -h * s;
    }
  return 0;
}

// The same map for one element, prepared once per step: z_1, h and M^-1 stay fixed while
// the fixed point sweeps, so with the scheme's products Einv_e = E^-1 e and
// Einv_W = E^-1 W (each rounded once by the generator),
//   Phi_I(Dq) = c_I + sum_l B_Il M^-1 dV/dq(q(xi_l)),   c_I = -h Einv_e_I M^-1 p_1,
//   B_Il = -h^2 Einv_W_Il,
// a sweep costs the forces, one M^-1 product per stage and k n_quad n multiply-adds; the
// p_1 term and M^-1 are not rebuilt in every sweep, as eliminated_fixed_point_map does.
// Its doubles differ from that map's by rounding only (tests/forms).
template <class S>
class eliminated_prepared_map {
  static constexpr int n = S::ndof, k = S::k, nq = S::n_quad;

 public:
  eliminated_prepared_map(const typename S::parameters& P, const double* z1, double h) : P_(P), z1_(z1) {
    fault_ = Mi_.load_inverse(P);
    if (fault_) return;  // M^-1 is not there; operator() reports the fault
    double v1[n];
    Mi_.apply(z1 + n, v1);
    for (int I = 0; I < k; ++I) {
      for (int i = 0; i < n; ++i) c_[I][i] = -h * S::Einv_e[I] * v1[i];
      for (int l = 0; l < nq; ++l) B_[I][l] = -h * h * S::Einv_W[I][l];
    }
  }
  // phi = Phi(x); returns the fault of mass_matrix_inverse (1: M not positive definite).
  int operator()(const double* x, double* phi) const {
    if (fault_) return fault_;
    for (int I = 0; I < k; ++I)
      for (int i = 0; i < n; ++i) phi[I * n + i] = c_[I][i];
    for (int l = 0; l < nq; ++l) {
      double ql[n], f[n], g[n];
      eliminated_stage_value<S>(l, z1_, x, ql);
      S::force(P_, ql, f);
      Mi_.apply(f, g);
      for (int I = 0; I < k; ++I)
        for (int i = 0; i < n; ++i) phi[I * n + i] += B_[I][l] * g[i];
    }
    return 0;
  }

 private:
  const typename S::parameters& P_;
  const double* z1_;
  constant_mass<S> Mi_;
  double c_[k][n];
  double B_[k][nq];
  int fault_ = 0;
};

// Residual and exact tangent (Tables II-IV, (b)): K = K1 + h sum_l W_Il N_Jl d2V/dq2
// (column-major).
template <class S>
inline int eliminated_residual_tangent(const typename S::parameters& P, const double* z1, const double* x,
                                       double h, double* R, double* K) {
  constexpr int n = S::ndof, nu = S::n_unknowns;
  constant_mass<S> Mc;
  eliminated_residual_start<S>(P, z1, x, h, R, Mc);
  for (int I = 0; I < S::k; ++I)
    for (int J = 0; J < S::k; ++J)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) K[(J * n + j) * nu + I * n + i] = S::E[I][J] * Mc(i, j) / h;
  for (int l = 0; l < S::n_quad; ++l) {
    double ql[n], f[n], hv[S::n_force_jacobian > 0 ? S::n_force_jacobian : 1];
    eliminated_stage_value<S>(l, z1, x, ql);
    S::force_jacobian(P, ql, f, hv);
    for (int I = 0; I < S::k; ++I)
      for (int i = 0; i < n; ++i) R[I * n + i] += h * S::W[I][l] * f[i];
    for (int e = 0; e < S::n_force_jacobian; ++e) {
      const int a = S::force_jacobian_pattern[e][0], b = S::force_jacobian_pattern[e][1];
      for (int I = 0; I < S::k; ++I)
        for (int J = 0; J < S::k; ++J) K[(J * n + b) * nu + I * n + a] += h * S::W[I][l] * S::N[J][l] * hv[e];
    }
  }
  return 0;
}

// Nodal increments dz_J = z_J - z_1 (layout dz[(J-2) * n_state + i]) from the unknowns:
// the momentum updates of Tables II-IV, (c).
template <class S>
inline int eliminated_nodes_from_unknowns(const typename S::parameters& P, const double* z1, const double* x,
                                          double h, double* dz) {
  constexpr int n = S::ndof, ns = S::n_state;
  constant_mass<S> Mc;
  Mc.load(P);
  double Mx[S::k][n];
  for (int L = 0; L < S::k; ++L) Mc.apply(x + L * n, Mx[L]);
  for (int J = 0; J < S::k; ++J)
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int L = 0; L < S::k; ++L) s += S::G[J][L] * Mx[L][i];
      dz[J * ns + i] = x[J * n + i];
      dz[J * ns + n + i] = s / h + S::g1[J] * z1[n + i];
    }
  return 0;
}

// The unknowns (the q increments) of given nodal increments, e.g. a predictor's.
template <class S>
inline void eliminated_unknowns_from_nodes(const double* dz, double* x) {
  for (int J = 0; J < S::k; ++J)
    for (int i = 0; i < S::ndof; ++i) x[J * S::ndof + i] = dz[J * S::n_state + i];
}

}  // namespace tfem::forms
