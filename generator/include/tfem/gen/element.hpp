// The master element of cG(k) (paper section 3.1): Lagrange trial functions
// M_I of degree k on k+1 equally spaced nodes (11), test functions M~_I of
// degree k-1 on k equally spaced nodes (M~_1 = 1 for k = 1), and the exact
// rational integrals that (15), (24) and (A.1) need.
#pragma once
#include <ginac/ginac.h>

#include <vector>

namespace tfem::gen {

struct master_element {
  int k = 0;
  GiNaC::symbol alpha{"alpha"};
  std::vector<GiNaC::ex> trial_nodes;  // alpha_1..alpha_{k+1}
  std::vector<GiNaC::ex> M;            // M_1..M_{k+1}, polynomials in alpha
  std::vector<GiNaC::ex> Mt;           // M~_1..M~_k
  // int_0^1 M~_I M'_J d alpha, k x (k+1): the left-hand sides of (A.4), (A.7).
  GiNaC::matrix test_dtrial;
  // int_0^1 M~_I M~_J, k x k, and int_0^1 M~_I M_J, k x (k+1): (15), (24).
  GiNaC::matrix test_test, test_trial;
  // Table I: q~_I = sum_J qtilde(I, J) q_J, so that q'(alpha) = sum_I M~_I q~_I (13).
  GiNaC::matrix qtilde;
};

// Exact for every k >= 1 (rational arithmetic throughout).
master_element make_master_element(int k);

// int_0^1 f(alpha) d alpha for a polynomial f, exactly.
GiNaC::ex integrate_unit(const GiNaC::ex& f, const GiNaC::symbol& alpha);

// Lagrange basis on the given nodes, as polynomials in alpha.
std::vector<GiNaC::ex> lagrange_basis(const std::vector<GiNaC::ex>& nodes, const GiNaC::symbol& alpha);

}  // namespace tfem::gen
