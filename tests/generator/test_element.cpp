// Exact tables of the master element against the paper: Table I, (A.4), (A.7)
// and the eliminated-form ingredients of (24), compared as exact rationals.
#include <gtest/gtest.h>

#include <tfem/gen/element.hpp>
#include <tfem/gen/scheme.hpp>

using GiNaC::ex;
using GiNaC::numeric;

namespace {

void expect_row(const GiNaC::matrix& m, int row, std::vector<ex> expected, const ex& scale) {
  ASSERT_EQ(m.cols(), expected.size());
  for (unsigned j = 0; j < m.cols(); ++j)
    EXPECT_TRUE((m(row, j) * scale - expected[j]).expand().is_zero())
        << "row " << row << " column " << j << ": got " << m(row, j) << ", expected " << expected[j] / scale;
}

TEST(MasterElement, TestTimesTrialDerivativeIsA4ForK2) {
  const auto e = tfem::gen::make_master_element(2);
  // (A.4): -5 z1 + 4 z2 + z3 and -z1 - 4 z2 + 5 z3, each over 6 h int M~_I f.
  expect_row(e.test_dtrial, 0, {-5, 4, 1}, 6);
  expect_row(e.test_dtrial, 1, {-1, -4, 5}, 6);
}

TEST(MasterElement, TestTimesTrialDerivativeIsA7ForK3) {
  const auto e = tfem::gen::make_master_element(3);
  expect_row(e.test_dtrial, 0, {-83, 99, -9, -7}, 120);
  expect_row(e.test_dtrial, 1, {-11, -27, 27, 11}, 30);
  expect_row(e.test_dtrial, 2, {7, 9, -99, 83}, 120);
}

TEST(MasterElement, LinearElementIsTableI) {
  const auto e = tfem::gen::make_master_element(1);
  EXPECT_TRUE((e.M[0] - (1 - e.alpha)).expand().is_zero());
  EXPECT_TRUE((e.M[1] - e.alpha).expand().is_zero());
  expect_row(e.qtilde, 0, {-1, 1}, 1);
  expect_row(e.test_dtrial, 0, {-1, 1}, 1);
}

TEST(MasterElement, QtildeIsTableIForK2AndK3) {
  const auto e2 = tfem::gen::make_master_element(2);
  expect_row(e2.qtilde, 0, {-3, 4, -1}, 1);
  expect_row(e2.qtilde, 1, {1, -4, 3}, 1);
  const auto e3 = tfem::gen::make_master_element(3);
  // Table I, k = 3: q~_1 = (-11 q1 + 18 q2 - 9 q3 + 2 q4)/2, q~_2 = (q1 - 27 q2 + 27 q3 - q4)/4... checked
  // through the defining identity instead: q'(alpha) = sum_I M~_I q~_I for every alpha.
  for (int J = 0; J < 4; ++J) {
    ex recon = 0;
    for (int I = 0; I < 3; ++I) recon += e3.Mt[I] * e3.qtilde(I, J);
    EXPECT_TRUE((recon - e3.M[J].diff(e3.alpha)).expand().is_zero()) << "J = " << J;
  }
  expect_row(e3.qtilde, 0, {numeric(-11, 2), 9, numeric(-9, 2), 1}, 1);
}

TEST(MasterElement, ShapeFunctionsAreTableIForK3) {
  const auto e = tfem::gen::make_master_element(3);
  const ex a = e.alpha;
  const numeric t(1, 3), tt(2, 3);
  const std::vector<ex> M = {numeric(-9, 2) * (a - t) * (a - tt) * (a - 1), numeric(27, 2) * (a - tt) * (a - 1) * a,
                             numeric(-27, 2) * (a - t) * (a - 1) * a, numeric(9, 2) * (a - t) * (a - tt) * a};
  for (int I = 0; I < 4; ++I) EXPECT_TRUE((e.M[I] - M[I]).expand().is_zero()) << "M_" << I + 1 << " = " << e.M[I];
}

TEST(MasterElement, PartitionOfUnityAndExactnessForAnyK) {
  for (int k = 1; k <= 6; ++k) {
    const auto e = tfem::gen::make_master_element(k);
    ex sM = 0, sMt = 0;
    for (const auto& m : e.M) sM += m;
    for (const auto& m : e.Mt) sMt += m;
    EXPECT_TRUE((sM - 1).expand().is_zero()) << k;
    EXPECT_TRUE((sMt - 1).expand().is_zero()) << k;  // used in (21)-(22)
    // Each row of int M~_I M'_J sums to zero (constants have zero derivative).
    for (int I = 0; I < k; ++I) {
      ex row = 0;
      for (int J = 0; J <= k; ++J) row += e.test_dtrial(I, J);
      EXPECT_TRUE(row.is_zero()) << k;
    }
  }
}

TEST(MasterElement, MomentumRowsOfEq38) {
  // (38) rows 3-4 for k = 2: int M~_I M~_J p~_J with p~ from Table I gives
  // 5/6 p1 - 2/3 p2 - 1/6 p3 and 1/6 p1 + 2/3 p2 - 5/6 p3 (up to the overall sign of (38)).
  const auto e = tfem::gen::make_master_element(2);
  const GiNaC::matrix coeff = e.test_test.mul(e.qtilde);
  expect_row(coeff, 0, {numeric(-5, 6), numeric(2, 3), numeric(1, 6)}, 1);
  expect_row(coeff, 1, {numeric(-1, 6), numeric(-2, 3), numeric(5, 6)}, 1);
}

}  // namespace

namespace {

using GiNaC::numeric;

// Tables II-IV of the paper (one degree of freedom, M = m l^2): the eliminated form's
// R1 (q_1 and p_1 coefficients), K1, and the momentum updates, exactly.
void expect_eliminated(int k, const std::vector<ex>& R1q, const std::vector<ex>& R1p,
                       const std::vector<std::vector<ex>>& K1, const std::vector<std::vector<ex>>& Pq,
                       const std::vector<ex>& Pp) {
  const auto t = tfem::gen::eliminate(tfem::gen::make_master_element(k));
  for (int I = 0; I < k; ++I) {
    EXPECT_TRUE((t.E(I, 0) - R1q[I]).expand().is_zero()) << "k = " << k << " R1 q row " << I << ": " << t.E(I, 0);
    EXPECT_TRUE((t.e[I] - R1p[I]).expand().is_zero()) << "k = " << k << " R1 p row " << I << ": " << t.e[I];
    for (int J = 0; J < k; ++J)
      EXPECT_TRUE((t.E(I, J + 1) - K1[I][J]).expand().is_zero()) << "k = " << k << " K1 " << I << J << ": " << t.E(I, J + 1);
    for (int L = 0; L <= k; ++L)
      EXPECT_TRUE((t.G(I, L) - Pq[I][L]).expand().is_zero()) << "k = " << k << " p_" << I + 2 << " q_" << L + 1 << ": " << t.G(I, L);
    EXPECT_TRUE((t.g[I] - Pp[I]).expand().is_zero()) << "k = " << k << " p_" << I + 2 << " p_1: " << t.g[I];
  }
}

TEST(EliminatedForm, IsTableIIForK1) {
  // R = (2 m l^2 / h)(q2 - q1) - 2 p1 + h int dV;  p2 = (2 m l^2 / h)(q2 - q1) - p1
  expect_eliminated(1, {-2}, {-2}, {{2}}, {{-2, 2}}, {-1});
}

TEST(EliminatedForm, IsTableIIIForK2) {
  expect_eliminated(2, {-1, 5}, {-1, 1}, {{0, 1}, {-8, 3}},
                    {{numeric(-5, 2), 2, numeric(1, 2)}, {4, -8, 4}}, {numeric(-1, 2), 1});
}

TEST(EliminatedForm, IsTableIVForK3) {
  expect_eliminated(3, {numeric(-5, 2), 3, -7}, {-1, 0, -1},
                    {{numeric(3, 2), numeric(3, 2), numeric(-1, 2)}, {-3, -3, 3}, {15, -12, 4}},
                    {{numeric(-175, 54), numeric(13, 6), numeric(7, 6), numeric(-5, 54)},
                     {numeric(74, 27), numeric(-20, 3), numeric(10, 3), numeric(16, 27)},
                     {numeric(-13, 2), numeric(27, 2), numeric(-27, 2), numeric(13, 2)}},
                    {numeric(-11, 27), numeric(11, 27), -1});
}

}  // namespace
