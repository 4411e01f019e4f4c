// Square matrices whose size is known at compile time (tangents, iteration matrices).
//
// Eigen refuses fixed-size objects larger than EIGEN_STACK_ALLOCATION_LIMIT (128 KiB by
// default, a 128 x 128 matrix of doubles) wherever they would live
// (OBJECT_ALLOCATED_ON_STACK_IS_TOO_BIG), which would make a system of more than 128 unknowns
// per element impossible to build. Above that limit the same matrix is therefore an Eigen
// matrix of dynamic size, given its fixed dimension when it is made (one heap allocation,
// negligible against its O(N^3) factorisation). Below it, the type is the fixed-size one and
// a step still allocates nothing on the heap.
#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <type_traits>

namespace tfem {

template <class T, int N>
inline constexpr bool fits_eigen_stack_limit =
    std::size_t(N) * std::size_t(N) * sizeof(T) <= std::size_t(EIGEN_STACK_ALLOCATION_LIMIT);

template <class T, int N>
using square_matrix = std::conditional_t<fits_eigen_stack_limit<T, N>, Eigen::Matrix<T, N, N>,
                                         Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>>;

// An N x N matrix of either storage, its entries unset.
template <class T, int N>
square_matrix<T, N> make_square_matrix() {
  if constexpr (fits_eigen_stack_limit<T, N>)
    return square_matrix<T, N>();
  else
    return square_matrix<T, N>(N, N);
}

}  // namespace tfem
