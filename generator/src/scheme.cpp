#include <tfem/gen/scheme.hpp>

#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace tfem::gen {

using GiNaC::ex;

scheme_tables assemble(int k, const quadrature_rule& rule) {
  scheme_tables s;
  s.k = k;
  s.rule = rule;
  s.element = make_master_element(k);
  const auto& e = s.element;
  s.A = GiNaC::matrix(k, k);
  for (int I = 0; I < k; ++I)
    for (int J = 0; J < k; ++J) s.A(I, J) = e.test_dtrial(I, J + 1);
  const std::size_t nq = rule.nodes.size();
  s.W.assign(k, std::vector<ex>(nq));
  s.N.assign(k, std::vector<ex>(nq));
  for (int I = 0; I < k; ++I)
    for (std::size_t l = 0; l < nq; ++l) {
      s.W[I][l] = (rule.weights[l] * e.Mt[I].subs(e.alpha == rule.nodes[l])).expand();
      s.N[I][l] = e.M[I + 1].subs(e.alpha == rule.nodes[l]).expand();
    }
  return s;
}

eliminated_tables eliminate(const master_element& el) {
  const int k = el.k;
  GiNaC::matrix Chat(k, k), Ahat(k, k), c1(k, 1);
  for (int I = 0; I < k; ++I) {
    c1(I, 0) = el.test_trial(I, 0);
    for (int J = 0; J < k; ++J) {
      Chat(I, J) = el.test_trial(I, J + 1);
      Ahat(I, J) = el.test_dtrial(I, J + 1);
    }
  }
  const GiNaC::matrix Cinv = Chat.inverse();
  eliminated_tables t;
  t.G = Cinv.mul(el.test_dtrial);
  const GiNaC::matrix gv = Cinv.mul(c1);
  t.E = Ahat.mul(t.G);
  const GiNaC::matrix Ag = Ahat.mul(gv);
  for (int I = 0; I < k; ++I) {
    t.g.push_back(-gv(I, 0));
    t.e.push_back(el.test_dtrial(I, 0) - Ag(I, 0));
  }
  return t;
}

rk_tableau tableau(const scheme_tables& s) {
  const int k = s.k;
  const std::size_t nq = s.rule.nodes.size();
  const GiNaC::matrix Ainv = s.A.inverse();  // exact rationals
  // B = A^-1 W (k x nq)
  std::vector<std::vector<ex>> B(k, std::vector<ex>(nq));
  for (int J = 0; J < k; ++J)
    for (std::size_t l = 0; l < nq; ++l) {
      ex sum = 0;
      for (int I = 0; I < k; ++I) sum += Ainv(J, I) * s.W[I][l];
      B[J][l] = sum.expand();
    }
  rk_tableau t;
  t.c = s.rule.nodes;
  t.b = B[k - 1];
  t.a.assign(nq, std::vector<ex>(nq));
  for (std::size_t i = 0; i < nq; ++i)
    for (std::size_t j = 0; j < nq; ++j) {
      ex sum = 0;
      for (int J = 0; J < k; ++J) sum += s.N[J][i] * B[J][j];
      t.a[i][j] = sum.expand();
    }
  return t;
}

double to_double(const ex& e) {
  GiNaC::Digits = quadrature_digits;
  const ex v = GiNaC::evalf(e);
  if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_real())
    throw std::logic_error("to_double: not a real number");
  // Print all carried digits, then let strtod (correctly rounded in glibc)
  // pick the nearest double: avoids double rounding through CLN's own path.
  std::ostringstream os;
  os << GiNaC::ex_to<GiNaC::numeric>(v);
  std::string s = os.str();
  // CLN prints long floats as 1.23L-5 or with precision suffixes; normalise the exponent marker.
  for (char& ch : s)
    if (ch == 'L' || ch == 'l' || ch == 'd' || ch == 'D' || ch == 'f' || ch == 'F' || ch == 's' || ch == 'S') ch = 'e';
  return std::strtod(s.c_str(), nullptr);
}

GiNaC::matrix eliminated_tables::E_increments() const {
  const unsigned k = E.rows();
  GiNaC::matrix out(k, k);
  for (unsigned I = 0; I < k; ++I)
    for (unsigned J = 0; J < k; ++J) out(I, J) = E(I, J + 1);
  return out;
}

GiNaC::matrix exact_inverse(const GiNaC::matrix& m) {
  if (m.rows() != m.cols()) throw std::invalid_argument("exact_inverse: the matrix is not square");
  for (unsigned r = 0; r < m.rows(); ++r)
    for (unsigned c = 0; c < m.cols(); ++c)
      if (!GiNaC::is_a<GiNaC::numeric>(m(r, c)) || !GiNaC::ex_to<GiNaC::numeric>(m(r, c)).is_rational())
        throw std::invalid_argument("exact_inverse: an entry is not a rational number");
  try {
    return m.inverse();  // Gauss elimination on CLN rationals: exact
  } catch (const std::exception&) {
    throw std::invalid_argument("exact_inverse: the matrix is singular");
  }
}

}  // namespace tfem::gen
