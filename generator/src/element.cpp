#include <tfem/gen/element.hpp>

namespace tfem::gen {

using GiNaC::ex;

std::vector<ex> lagrange_basis(const std::vector<ex>& nodes, const GiNaC::symbol& alpha) {
  std::vector<ex> basis;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    ex l = 1;
    for (std::size_t j = 0; j < nodes.size(); ++j)
      if (j != i) l *= (alpha - nodes[j]) / (nodes[i] - nodes[j]);
    basis.push_back(l.expand());
  }
  return basis;
}

ex integrate_unit(const ex& f, const GiNaC::symbol& alpha) {
  const ex p = f.expand();
  ex sum = 0;
  for (int i = p.ldegree(alpha); i <= p.degree(alpha); ++i) sum += p.coeff(alpha, i) / (i + 1);
  return sum;
}

master_element make_master_element(int k) {
  master_element e;
  e.k = k;
  for (int i = 0; i <= k; ++i) e.trial_nodes.push_back(GiNaC::numeric(i, k));
  e.M = lagrange_basis(e.trial_nodes, e.alpha);
  std::vector<ex> test_nodes;
  if (k == 1) {
    e.Mt = {ex(1)};
    test_nodes = {GiNaC::numeric(1, 2)};  // any point: M~_1 = 1
  } else {
    for (int i = 0; i < k; ++i) test_nodes.push_back(GiNaC::numeric(i, k - 1));
    e.Mt = lagrange_basis(test_nodes, e.alpha);
  }
  e.test_dtrial = GiNaC::matrix(k, k + 1);
  e.test_trial = GiNaC::matrix(k, k + 1);
  e.test_test = GiNaC::matrix(k, k);
  e.qtilde = GiNaC::matrix(k, k + 1);
  for (int I = 0; I < k; ++I) {
    for (int J = 0; J <= k; ++J) {
      const ex dMJ = e.M[J].diff(e.alpha);
      e.test_dtrial(I, J) = integrate_unit(e.Mt[I] * dMJ, e.alpha);
      e.test_trial(I, J) = integrate_unit(e.Mt[I] * e.M[J], e.alpha);
      // M'_J has degree k-1, so it equals its interpolant in the M~: the
      // coefficient of M~_I is M'_J at the I-th test node.
      e.qtilde(I, J) = dMJ.subs(e.alpha == test_nodes[I]);
    }
    for (int J = 0; J < k; ++J) e.test_test(I, J) = integrate_unit(e.Mt[I] * e.Mt[J], e.alpha);
  }
  return e;
}

}  // namespace tfem::gen
