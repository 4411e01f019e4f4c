// The eigenstructure a = T diag(lambda) T^-1 of a Runge-Kutta stage table a, on which
// simplified Newton in the stage form splits its iteration matrix into n x n blocks
// (simplified_newton.hpp). Shared by the runtime and the generator, which computes it
// once per scheme and emits it as tables.
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <type_traits>
#include <vector>

namespace tfem {

// a = T diag(lambda) T^-1 for a real s x s table A (fixed or dynamic Eigen sizes: the
// runtime and the generator run the same algorithm). A real eigenvalue gets kind 0 and a
// real column; of a conjugate pair, the one with positive imaginary part leads (kind 1)
// and its partner (kind 2) gets exactly the conjugate column and eigenvalue. False if the
// eigensolver fails, a complex eigenvalue has no partner, or T is singular.
template <class RealMatrix, class ComplexMatrix, class ComplexVector, class IntVector>
bool decompose_stage_table(const RealMatrix& A, ComplexMatrix& T, ComplexMatrix& T_inv, ComplexVector& lambda,
                           IntVector& kind) {
  const Eigen::Index s = A.rows();
  T.resize(s, s);
  lambda.resize(s);
  kind.resize(s);
  Eigen::EigenSolver<RealMatrix> es(A);
  if (es.info() != Eigen::Success) return false;
  const auto values = es.eigenvalues();
  const auto vectors = es.eigenvectors();
  std::vector<bool> used(static_cast<std::size_t>(s), false);
  for (Eigen::Index j = 0; j < s; ++j) {
    if (used[std::size_t(j)]) continue;
    used[std::size_t(j)] = true;
    lambda(j) = values(j);
    const double scale = std::abs(values(j));
    if (std::fabs(values(j).imag()) <= 1e-12 * scale) {
      kind(j) = 0;
      lambda(j) = values(j).real();
      T.col(j) = vectors.col(j).real().template cast<std::complex<double>>();
      continue;
    }
    // Find the conjugate partner and give it exactly the conjugate column.
    Eigen::Index partner = -1;
    for (Eigen::Index m = j + 1; m < s && partner < 0; ++m)
      if (!used[std::size_t(m)] && std::abs(values(m) - std::conj(values(j))) <= 1e-10 * scale) partner = m;
    if (partner < 0) return false;
    used[std::size_t(partner)] = true;
    const bool leader_first = values(j).imag() > 0;
    const Eigen::Index lead = leader_first ? j : partner, other = leader_first ? partner : j;
    lambda(lead) = values(lead);
    lambda(other) = std::conj(values(lead));
    T.col(lead) = vectors.col(lead);
    T.col(other) = vectors.col(lead).conjugate();
    kind(lead) = 1;
    kind(other) = 2;
  }
  T_inv = T.inverse();
  return T_inv.allFinite();
}

// The eigenstructure of a stage table a (s x s), computed once per scheme in double: it
// only shapes the iteration matrix, never the solution (the residual is exact), so its
// rounding costs at most a slightly slower contraction.
template <int S>
struct stage_eigenstructure {
  using cmatrix = Eigen::Matrix<std::complex<double>, S, S>;
  cmatrix T, T_inv;  // a = T diag(lambda) T^-1, conjugate pairs with conjugate columns
  std::complex<double> lambda[S];
  // 0: real eigenvalue (one real block), 1: first of a conjugate pair (one complex block),
  // 2: its partner (no block: its solution is the conjugate of the leader's).
  int kind[S] = {};
  double a_norm = 0.0;  // ||a||_inf, for the residual floor
  bool ok = false;

  // Computed from a with Eigen's EigenSolver (the generator does this once per scheme and
  // emits the result, see from_tables: the eigensolver is most of the compile time of a
  // small stepper).
  template <class Table>
  static stage_eigenstructure from_table(const Table& a) {
    stage_eigenstructure e;
    e.compute(a);
    return e;
  }

  // From the tables a generated header carries (a_lambda etc., each complex number as
  // {real, imaginary}).
  static stage_eigenstructure from_tables(bool ok, double a_norm, const double (&lambda)[S][2], const int (&kind)[S],
                                          const double (&T)[S][S][2], const double (&T_inv)[S][S][2]) {
    stage_eigenstructure e;
    e.ok = ok;
    e.a_norm = a_norm;
    for (int j = 0; j < S; ++j) {
      e.lambda[j] = {lambda[j][0], lambda[j][1]};
      e.kind[j] = kind[j];
      for (int m = 0; m < S; ++m) {
        e.T(j, m) = {T[j][m][0], T[j][m][1]};
        e.T_inv(j, m) = {T_inv[j][m][0], T_inv[j][m][1]};
      }
    }
    return e;
  }

 private:
  template <class Table>
  void compute(const Table& a) {
    Eigen::Matrix<double, S, S> A;
    for (int l = 0; l < S; ++l)
      for (int m = 0; m < S; ++m) A(l, m) = a[l][m];
    a_norm = A.cwiseAbs().rowwise().sum().maxCoeff();
    Eigen::Matrix<std::complex<double>, S, 1> values;
    Eigen::Matrix<int, S, 1> kinds;
    ok = decompose_stage_table(A, T, T_inv, values, kinds);
    for (int j = 0; j < S; ++j) lambda[j] = values(j), kind[j] = kinds(j);
  }
};

// Whether a scheme header carries its stage table's eigenstructure (from_tables).
template <class S, class = void>
struct has_stage_eigen_tables : std::false_type {};
template <class S>
struct has_stage_eigen_tables<S, std::void_t<decltype(S::a_lambda), decltype(S::a_T), decltype(S::a_T_inv),
                                             decltype(S::a_lambda_kind), decltype(S::a_eigen_ok), decltype(S::a_norm)>>
    : std::true_type {};


}  // namespace tfem
