// tfem::fixed_size_lu (runtime/tfem/fixed_size_lu.hpp) against Eigen's PartialPivLU, whose
// arithmetic it repeats: same pivots, same factors, same solutions, on matrices where
// pivoting matters; and its refusals: zero, NaN and Inf pivots.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <tfem/fixed_size_lu.hpp>
#include <tfem/newton.hpp>

namespace {

template <int N>
void expect_same_as_eigen(unsigned seed, int trials) {
  using matrix = tfem::square_matrix<double, N>;  // fixed size up to Eigen's stack limit
  using vector = Eigen::Matrix<double, N, 1>;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < trials; ++t) {
    matrix K = tfem::make_square_matrix<double, N>();
    vector b;
    for (int i = 0; i < N; ++i) {
      b(i) = u(rng);
      for (int j = 0; j < N; ++j) K(i, j) = u(rng);
    }
    // Every other trial a small diagonal, so that rows must be swapped.
    if (t % 2) K.diagonal() *= 1e-3;
    tfem::fixed_size_lu<N> lu;
    ASSERT_TRUE(lu.compute(K));
    const Eigen::PartialPivLU<matrix> ref(K);
    // Up to N = 16 Eigen factorises unblocked, with the same pivot choices and the same
    // operations in the same order: bit-identical factors. (Above, Eigen switches to a
    // blocked algorithm that sums in another order; the solution check below still holds.)
    if (N <= 16) {
      EXPECT_EQ(lu.matrixLU(), ref.matrixLU()) << "N = " << N << ", trial " << t;
    }
    const vector x = lu.solve(b), xr = ref.solve(b);
    // Both are backward stable (backward error ~ N eps), so the solutions agree to the
    // forward error bound ~ kappa N eps; the factor 8 is the margin.
    const double eps = std::numeric_limits<double>::epsilon();
    const double kappa = K.template lpNorm<Eigen::Infinity>() * ref.inverse().template lpNorm<Eigen::Infinity>();
    EXPECT_LE((x - xr).template lpNorm<Eigen::Infinity>(), 8 * N * eps * kappa * xr.template lpNorm<Eigen::Infinity>())
        << "N = " << N << ", trial " << t << ", kappa " << kappa;
    // And it solves the system: backward error at the rounding level.
    EXPECT_LE((K * x - b).template lpNorm<Eigen::Infinity>(),
              8 * N * eps * K.template lpNorm<Eigen::Infinity>() * x.template lpNorm<Eigen::Infinity>());
  }
}

// Complex scalars (simplified Newton's blocks I - h lambda J, lambda complex): the solution
// against Eigen's PartialPivLU, and the residual. (The first version used Eigen's dot() in
// the substitutions, which conjugates its left side: solutions off by 1e-8 and more, caught
// by simplified Newton diverging on the FPU chain.)
template <int N>
void expect_complex_solves(unsigned seed, int trials) {
  using scalar = std::complex<double>;
  using matrix = tfem::square_matrix<scalar, N>;
  using vector = Eigen::Matrix<scalar, N, 1>;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double eps = std::numeric_limits<double>::epsilon();
  for (int t = 0; t < trials; ++t) {
    matrix K = tfem::make_square_matrix<scalar, N>();
    vector b;
    for (int i = 0; i < N; ++i) {
      b(i) = {u(rng), u(rng)};
      for (int j = 0; j < N; ++j) K(i, j) = {u(rng), u(rng)};
    }
    if (t % 2) K.diagonal() *= 1e-3;
    tfem::fixed_size_lu<N, scalar> lu;
    ASSERT_TRUE(lu.compute(K));
    const Eigen::PartialPivLU<matrix> ref(K);
    const vector x = lu.solve(b), xr = ref.solve(b);
    const double kappa = K.template lpNorm<Eigen::Infinity>() * ref.inverse().template lpNorm<Eigen::Infinity>();
    EXPECT_LE((x - xr).template lpNorm<Eigen::Infinity>(), 8 * N * eps * kappa * xr.template lpNorm<Eigen::Infinity>())
        << "N = " << N << ", trial " << t << ", kappa " << kappa;
    EXPECT_LE((K * x - b).template lpNorm<Eigen::Infinity>(),
              8 * N * eps * K.template lpNorm<Eigen::Infinity>() * x.template lpNorm<Eigen::Infinity>());
  }
}

}  // namespace

TEST(FixedSizeLu, ComplexSystemsAreSolved) {
  expect_complex_solves<1>(101, 20);
  expect_complex_solves<3>(103, 100);
#ifndef TFEM_LU_TEST_FEW_SIZES
  expect_complex_solves<12>(112, 50);  // unrolled
#endif
  expect_complex_solves<20>(120, 20);  // loops
}

// TFEM_LU_TEST_FEW_SIZES (the sanitized build, tools/test-sanitized.sh): each unrolled size
// is its own set of template instances, and under ASan/UBSan they compile slowly, so that
// build keeps the smallest sizes, both sides of the unrolling limit and one size well past
// it; the plain build tests every size below.
TEST(FixedSizeLu, SameFactorsAsEigenPartialPivLu) {
  expect_same_as_eigen<1>(1, 20);
  expect_same_as_eigen<2>(2, 200);
  expect_same_as_eigen<4>(4, 200);
#ifndef TFEM_LU_TEST_FEW_SIZES
  expect_same_as_eigen<8>(8, 200);
  expect_same_as_eigen<12>(12, 50);
#endif
  expect_same_as_eigen<16>(16, 50);  // the largest unrolled size
  expect_same_as_eigen<17>(17, 50);  // the smallest with loops
  expect_same_as_eigen<30>(30, 20);
}

// Above Eigen's stack allocation limit (128 KiB: 128 x 128 doubles) the factors live on the
// heap; the same code must still build and solve (a 100-body problem has 300+ unknowns).
TEST(FixedSizeLu, BeyondEigensStackLimit) {
  static_assert(tfem::fits_eigen_stack_limit<double, 128>, "128 x 128 doubles are 128 KiB");
  static_assert(!tfem::fits_eigen_stack_limit<double, 129>, "the first size on the heap");
  static_assert(tfem::square_matrix<double, 129>::RowsAtCompileTime == Eigen::Dynamic, "dynamic storage");
  expect_same_as_eigen<129>(129, 3);
  expect_same_as_eigen<260>(260, 2);

  // Newton on a linear system of that size: one update reaches the solution.
  constexpr int N = 260;
  using vec = Eigen::Matrix<double, N, 1>;
  using mat = tfem::square_matrix<double, N>;
  mat A = mat::Identity(N, N) * 4.0;
  for (int i = 0; i + 1 < N; ++i) A(i, i + 1) = A(i + 1, i) = 1.0;
  const vec b = vec::LinSpaced(N, -1.0, 1.0);
  auto residual = [&](const vec& x, vec& R) {
    R = A * x - b;
    return 0;
  };
  auto residual_tangent = [&](const vec& x, vec& R, mat& K) {
    K = A;
    return residual(x, R);
  };
  vec x = vec::Zero();
  const auto rep = tfem::newton_solve<N>(x, 1.0, residual_tangent, residual, tfem::newton_options{});
  EXPECT_EQ(rep.status, tfem::newton_status::converged);
  EXPECT_LE((A * x - b).lpNorm<Eigen::Infinity>(), 1e-14);
}

TEST(FixedSizeLu, PivotsOnTheLargestEntry) {
  // [[0, 1], [1, 0]] cannot be factorised without a row swap; the solution is exact.
  Eigen::Matrix2d K;
  K << 0.0, 1.0, 1.0, 0.0;
  tfem::fixed_size_lu<2> lu;
  ASSERT_TRUE(lu.compute(K));
  const Eigen::Vector2d x = lu.solve(Eigen::Vector2d(3.0, 5.0));
  EXPECT_EQ(x(0), 5.0);
  EXPECT_EQ(x(1), 3.0);
}

TEST(FixedSizeLu, RefusesZeroAndNonFinitePivots) {
  tfem::fixed_size_lu<3> lu;
  Eigen::Matrix3d singular;
  singular << 1, 2, 3, 2, 4, 6, 0, 0, 1;  // rows 1 and 2 dependent: an exactly zero pivot
  EXPECT_FALSE(lu.compute(singular));
  Eigen::Matrix3d zero_column = Eigen::Matrix3d::Identity();
  zero_column(1, 1) = 0.0;
  EXPECT_FALSE(lu.compute(zero_column));
  Eigen::Matrix3d with_nan = Eigen::Matrix3d::Identity();
  with_nan(0, 0) = std::nan("");
  EXPECT_FALSE(lu.compute(with_nan));
  Eigen::Matrix3d with_inf = Eigen::Matrix3d::Identity();
  with_inf(2, 0) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(lu.compute(with_inf));
  EXPECT_TRUE(lu.compute(Eigen::Matrix3d::Identity()));  // and recovers
}

// The contract newton_solve relies on: a NaN or Inf anywhere in K, or in the right-hand side,
// either stops compute() (it spreads into a pivot through the rank-one updates) or shows in
// the sum of the solution (NaN * 0 = NaN in the substitutions). Every position, both values.
template <int N>
void expect_non_finite_is_caught() {
  using matrix = Eigen::Matrix<double, N, N>;
  using vector = Eigen::Matrix<double, N, 1>;
  const double bad[] = {std::nan(""), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  const matrix K0 = matrix::Identity() * 3.0 + matrix::Constant(0.1);
  const vector b0 = vector::LinSpaced(1.0, 2.0);
  tfem::fixed_size_lu<N> lu;
  for (const double v : bad) {
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < N; ++j) {
        matrix K = K0;
        K(i, j) = v;
        const bool factorised = lu.compute(K);
        EXPECT_TRUE(!factorised || !std::isfinite(lu.solve(b0).sum())) << "K(" << i << ", " << j << ") = " << v;
      }
      ASSERT_TRUE(lu.compute(K0));
      vector b = b0;
      b(i) = v;
      EXPECT_FALSE(std::isfinite(lu.solve(b).sum())) << "b(" << i << ") = " << v;
    }
  }
}

TEST(FixedSizeLu, NonFiniteEntriesNeverGiveAFiniteSolution) {
  expect_non_finite_is_caught<1>();
  expect_non_finite_is_caught<4>();
#ifndef TFEM_LU_TEST_FEW_SIZES
  expect_non_finite_is_caught<8>();
#endif
  expect_non_finite_is_caught<20>();
}

TEST(NewtonSolve, ClassifiesSingularAndNonFiniteTangents) {
  using vec = Eigen::Matrix<double, 2, 1>;
  using mat = Eigen::Matrix<double, 2, 2>;
  tfem::newton_options options;
  auto residual_only = [](const vec& x, vec& R) {
    R = x;
    return 0;
  };
  vec x(1.0, 1.0);
  // A singular tangent with a finite residual.
  auto singular = [](const vec& x, vec& R, mat& K) {
    R = x;
    K << 1.0, 1.0, 1.0, 1.0;
    return 0;
  };
  auto rep = tfem::newton_solve<2>(x, 1.0, singular, residual_only, options);
  EXPECT_EQ(rep.status, tfem::newton_status::singular_tangent);
  EXPECT_EQ(rep.iterations, 1);
  EXPECT_EQ(rep.residual_norm, 1.0);
  // A NaN in the residual only: not singular, non-finite.
  auto nan_residual = [](const vec& x, vec& R, mat& K) {
    R = x;
    R(1) = std::nan("");
    K.setIdentity();
    return 0;
  };
  x << 1.0, 1.0;
  EXPECT_EQ(tfem::newton_solve<2>(x, 1.0, nan_residual, residual_only, options).status,
            tfem::newton_status::non_finite);
  // An off-pivot Inf in the tangent.
  auto inf_tangent = [](const vec& x, vec& R, mat& K) {
    R = x;
    K << 2.0, 0.0, std::numeric_limits<double>::infinity(), 1.0;
    return 0;
  };
  x << 1.0, 1.0;
  EXPECT_EQ(tfem::newton_solve<2>(x, 1.0, inf_tangent, residual_only, options).status,
            tfem::newton_status::non_finite);
  // And a regular linear problem converges in one step to the solution.
  auto linear = [](const vec& x, vec& R, mat& K) {
    K << 2.0, 1.0, 1.0, 3.0;
    R = K * x - vec(1.0, 2.0);
    return 0;
  };
  auto linear_residual = [](const vec& x, vec& R) {
    mat K;
    K << 2.0, 1.0, 1.0, 3.0;
    R = K * x - vec(1.0, 2.0);
    return 0;
  };
  x << 0.0, 0.0;
  rep = tfem::newton_solve<2>(x, 1.0, linear, linear_residual, options);
  EXPECT_EQ(rep.status, tfem::newton_status::converged);
  EXPECT_NEAR(x(0), 0.2, 1e-15);
  EXPECT_NEAR(x(1), 0.6, 1e-15);
}
