// Stage 3 of the generator: a scheme is a master element plus a quadrature
// (cf. GeometricIntegrators.jl). Written in the increments d_J = z_J - z_1,
// J = 2..k+1, residual (41) on the element reads
//   R_I = sum_J A_IJ d_J - h sum_l W_Il Jmat grad H(z(xi_l)),    I = 1..k,
//   z(xi_l) = z_1 + sum_J N_Jl d_J,
// with A_IJ = int M~_I M'_J (the z_1 column drops out since sum_J M'_J = 0),
// W_Il = w_l M~_I(xi_l) and N_Jl = M_J(xi_l). Its exact tangent is
//   dR_I/dd_J = A_IJ Id - h sum_l W_Il N_Jl Jmat Hess H(z(xi_l)).
#pragma once
#include <ginac/ginac.h>

#include <vector>

#include <tfem/gen/element.hpp>
#include <tfem/gen/quadrature.hpp>

namespace tfem::gen {

struct scheme_tables {
  int k = 0;
  quadrature_rule rule;
  master_element element;
  GiNaC::matrix A;                          // k x k, columns J = 2..k+1
  std::vector<std::vector<GiNaC::ex>> W;    // k x n_quad
  std::vector<std::vector<GiNaC::ex>> N;    // k x n_quad, rows J = 2..k+1
};

scheme_tables assemble(int k, const quadrature_rule& rule);

// Eliminating the momenta of a natural system with constant mass matrix M
// (paper section 4, Tables II-IV, for any k and n). With C = int M~_I M_J
// (k x (k+1)), C^ = its columns J >= 2, c_1 its first column, A = int M~_I M'_J:
//   momenta  p_J = (1/h) M sum_L G_JL q_L + g_J p_1,  J = 2..k+1,  G = C^-1 A, g = -C^-1 c_1
//   residual R_I = (1/h) M sum_L E_IL q_L + e_I p_1 + h int M~_I dV/dq,  E = A^ G, e = A_:1 - A^ C^-1 c_1
// (A^ = columns J >= 2 of A). Exact rationals; q-coefficients in units of M/h.
struct eliminated_tables {
  GiNaC::matrix E;  // k x (k+1): R1 (column 1, the q_1 coefficients) and K1 (columns 2..k+1)
  std::vector<GiNaC::ex> e;  // k: p_1 coefficients of R1
  GiNaC::matrix G;  // k x (k+1): momentum updates, q coefficients
  std::vector<GiNaC::ex> g;  // k: momentum updates, p_1 coefficients
  // The k x k block of E acting on the increments Dq_J = q_J - q_1 (columns 2..k+1).
  GiNaC::matrix E_increments() const;
};
eliminated_tables eliminate(const master_element& e);

// The Runge-Kutta method that cG(k) with a standard quadrature amounts to
// ((A.1)-(A.3)): d = A^-1 h W f, so z(xi_i) = z_1 + h sum_j a_ij f_j with
// a = N^T A^-1 W, b = last row of A^-1 W, c = xi. Exact where the rule is.
struct rk_tableau {
  std::vector<GiNaC::ex> c, b;
  std::vector<std::vector<GiNaC::ex>> a;
};
rk_tableau tableau(const scheme_tables& s);

// The exact inverse of a square matrix of rationals (the fixed-point maps' A^-1 and
// E^-1). Throws std::invalid_argument if an entry is not rational or the matrix is singular.
GiNaC::matrix exact_inverse(const GiNaC::matrix& m);

// Correctly rounded double of an exact or long-float expression.
double to_double(const GiNaC::ex& e);

}  // namespace tfem::gen
