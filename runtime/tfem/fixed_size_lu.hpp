// LU factorisation with partial pivoting for the small fixed-size Newton tangents of one
// time element (N = k * n_state unknowns), unrolled at compile time up to N = 16.
//
// Why not Eigen::PartialPivLU: for fixed sizes it still runs its dynamic-size kernel
// (an Eigen::Ref with run-time strides and loop bounds), which costs more than the
// arithmetic does. Measured with callgrind on one factorisation and solve: 755
// instructions for N = 4 and 2855 for N = 8 with PartialPivLU, 235 and 1150 here; on the
// double pendulum that is about a third of a whole step (tools/profile-handwritten.sh).
// The arithmetic is Eigen's own unblocked algorithm (same pivot choice, same order of
// operations: the multipliers divided by the pivot, then a rank-one update of the trailing
// block, written with Eigen's fixed-size block expressions), so up to N = 16, where Eigen
// also factorises unblocked, the factors are bit-identical to PartialPivLU's
// (tests/runtime/test_fixed_size_lu.cpp). Above 16 the same operations run as loops.
//
// compute() reports a zero or non-finite pivot instead of dividing by it, so Newton
// needs no separate scan of the tangent for singularity (newton.hpp).
#pragma once
#include <Eigen/Core>
#include <tfem/square_matrix.hpp>
#include <cfloat>
#include <cmath>
#include <complex>
#include <utility>

namespace tfem {

// Scalar: double, or std::complex<double> for the complex blocks of simplified Newton
// (the pivot is then the largest modulus). The row products of the solve are written
// conjugate().dot(): Eigen's dot conjugates its left side (for real scalars a no-op).
template <int N, class Scalar = double>
class fixed_size_lu {
  static_assert(N >= 1, "at least one unknown");

 public:
  using matrix_type = square_matrix<Scalar, N>;  // dynamic storage above Eigen's stack limit
  using vector_type = Eigen::Matrix<Scalar, N, 1>;

  // Factorises P K = L U. Returns false (and leaves the factors unusable) if a pivot, the
  // largest remaining entry of its column, is zero or not finite: K is singular to working
  // precision, or holds a NaN/Inf there. A NaN or Inf elsewhere in K does not stop compute,
  // but reaches every component of a later solve (NaN * 0 is NaN), where Newton tests it.
  bool compute(const matrix_type& K) {
    lu_ = K;
    if constexpr (N <= unroll_limit) {
      return eliminate<0>();
    } else {
      for (int j = 0; j < N; ++j)
        if (!eliminate_column(j)) return false;
      return true;
    }
  }

  // x = K^-1 b with the factors of the last successful compute().
  vector_type solve(const vector_type& b) const {
    vector_type x = b;
    for (int j = 0; j < N; ++j)
      if (row_of_pivot_[j] != j) std::swap(x(j), x(row_of_pivot_[j]));
    if constexpr (N <= unroll_limit) {
      forward<1>(x);
      backward<N - 1>(x);
    } else {
      for (int i = 1; i < N; ++i) x(i) -= lu_.row(i).head(i).conjugate().dot(x.head(i));
      for (int i = N - 1; i >= 0; --i) {
        if (i < N - 1) x(i) -= lu_.row(i).tail(N - i - 1).conjugate().dot(x.tail(N - i - 1));
        x(i) /= lu_(i, i);
      }
    }
    return x;
  }

  // L (unit diagonal, below) and U (on and above the diagonal) in one matrix, as Eigen's.
  const matrix_type& matrixLU() const { return lu_; }

 private:
  // Above this size the elimination runs as loops with run-time bounds: unrolling buys
  // little once the arithmetic dominates, and the compile time grows fast (N = 60, the
  // solar system with k = 2, took three times as long to compile unrolled).
  static constexpr int unroll_limit = 16;

  // Column j's pivot: the first largest |entry| on or below the diagonal (as Eigen), swapped
  // up. False if it is zero or not finite.
  bool choose_pivot(int j) {
    int pivot_row = j;
    double largest = std::abs(lu_(j, j));
    for (int i = j + 1; i < N; ++i) {
      const double a = std::abs(lu_(i, j));
      if (a > largest) largest = a, pivot_row = i;
    }
    row_of_pivot_[j] = pivot_row;
    if (!(largest > 0.0 && largest <= DBL_MAX)) return false;  // zero, NaN or Inf
    if (pivot_row != j) lu_.row(j).swap(lu_.row(pivot_row));
    return true;
  }

  // Column j after its pivot: scale the multipliers, update the trailing block. j is a
  // template parameter so every block has a compile-time size.
  template <int j>
  bool eliminate() {
    if constexpr (j == N) {
      return true;
    } else {
      constexpr int rest = N - j - 1;
      if (!choose_pivot(j)) return false;
      if constexpr (rest > 0) {
        lu_.col(j).template tail<rest>() /= lu_(j, j);
        lu_.template bottomRightCorner<rest, rest>().noalias() -=
            lu_.col(j).template tail<rest>() * lu_.row(j).template tail<rest>();
      }
      return eliminate<j + 1>();
    }
  }

  // The same with run-time sizes, above unroll_limit.
  bool eliminate_column(int j) {
    if (!choose_pivot(j)) return false;
    const int rest = N - j - 1;
    if (rest > 0) {
      lu_.col(j).tail(rest) /= lu_(j, j);
      lu_.bottomRightCorner(rest, rest).noalias() -= lu_.col(j).tail(rest) * lu_.row(j).tail(rest);
    }
    return true;
  }

  // L y = P b (unit diagonal), row by row.
  template <int i>
  void forward(vector_type& x) const {
    if constexpr (i < N) {
      x(i) -= lu_.row(i).template head<i>().conjugate().dot(x.template head<i>());
      forward<i + 1>(x);
    }
  }

  // U x = y, from the last row up.
  template <int i>
  void backward(vector_type& x) const {
    if constexpr (i >= 0) {
      constexpr int rest = N - i - 1;
      if constexpr (rest > 0) x(i) -= lu_.row(i).template tail<rest>().conjugate().dot(x.template tail<rest>());
      x(i) /= lu_(i, i);
      backward<i - 1>(x);
    }
  }

  // Not zeroed: compute() overwrites it, and a step that never factorises (the fixed point)
  // would otherwise pay for clearing N^2 doubles (a third of a fixed-point step of the
  // outer solar system, measured with callgrind).
  matrix_type lu_ = make_square_matrix<Scalar, N>();
  int row_of_pivot_[N] = {};
};

}  // namespace tfem
