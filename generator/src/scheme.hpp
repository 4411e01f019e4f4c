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

#include "element.hpp"
#include "quadrature.hpp"

namespace tfem {

struct scheme_tables {
  int k = 0;
  quadrature_rule rule;
  master_element element;
  GiNaC::matrix A;                          // k x k, columns J = 2..k+1
  std::vector<std::vector<GiNaC::ex>> W;    // k x n_quad
  std::vector<std::vector<GiNaC::ex>> N;    // k x n_quad, rows J = 2..k+1
};

scheme_tables assemble(int k, const quadrature_rule& rule);

// The Runge-Kutta method that cG(k) with a standard quadrature amounts to
// ((A.1)-(A.3)): d = A^-1 h W f, so z(xi_i) = z_1 + h sum_j a_ij f_j with
// a = N^T A^-1 W, b = last row of A^-1 W, c = xi. Exact where the rule is.
struct rk_tableau {
  std::vector<GiNaC::ex> c, b;
  std::vector<std::vector<GiNaC::ex>> a;
};
rk_tableau tableau(const scheme_tables& s);

// Correctly rounded double of an exact or long-float expression.
double to_double(const GiNaC::ex& e);

}  // namespace tfem
