// Hand-written baselines for the double pendulum: the implicit midpoint rule and the
// 2-stage Gauss-Legendre Runge-Kutta method (= cG(1) midpoint and cG(2) gauss:2), on
// fixed-size Eigen types with Newton on the analytic Jacobian of problems.hpp (closed-form
// inverse of the 2 x 2 mass matrix). They copy the algorithm of tfem's runtime on purpose
// -- same predictor (the previous step's polynomial extrapolated), same two-part
// convergence test (newton.hpp), same LU -- so that the time ratio measures the generated
// code, not a different algorithm; the iteration counts are reported to confirm it.
//
// The linear solver is a template parameter: Eigen's PartialPivLU (eigen_lu, what a
// hand-written Eigen implementation uses, and the baseline the issue asks for) or the
// runtime's own tfem::fixed_size_lu (tfem_lu), which separates what the generated code and
// the runtime around it cost from what the faster solver saves.
#pragma once
#include <Eigen/Dense>
#include <cfloat>
#include <cmath>
#include <tfem/fixed_size_lu.hpp>

#include "problems.hpp"

namespace bench {

using dp_state = Eigen::Matrix<double, 4, 1>;

// newton.hpp's criteria: increment <= 1e-10 max(1, |z1|), then the residual at the
// updated point <= 1e-10 |x| + 64 eps |z1|.
struct newton_limits {
  double increment, floor;
  explicit newton_limits(const dp_state& z1)
      : increment(1e-10 * std::fmax(1.0, z1.lpNorm<Eigen::Infinity>())),
        floor(64.0 * DBL_EPSILON * z1.lpNorm<Eigen::Infinity>()) {}
  template <class V>
  bool residual_small(const V& R, const V& x) const {
    return R.template lpNorm<Eigen::Infinity>() <= 1e-10 * x.template lpNorm<Eigen::Infinity>() + floor;
  }
};
constexpr int hand_max_iterations = 25;

// Factorise K, solve K dx = R. A singular K shows as a non-converging Newton: the
// hand-written loop has no checks.
template <class LU, int N>
struct lu_solver {
  LU lu;
  Eigen::Matrix<double, N, 1> solve(const Eigen::Matrix<double, N, N>& K, const Eigen::Matrix<double, N, 1>& R) {
    lu.compute(K);
    return lu.solve(R);
  }
};
template <int N>
using eigen_lu = lu_solver<Eigen::PartialPivLU<Eigen::Matrix<double, N, N>>, N>;
template <int N>
using tfem_lu = lu_solver<tfem::fixed_size_lu<N>, N>;

// z1 = z0 + d, d = h f(z0 + d / 2). Residual R = d - h f(z0 + d/2), tangent I - h/2 J.
template <template <int> class Solver = eigen_lu>
class hand_midpoint {
 public:
  // Returns the Newton iterations, or -1 if Newton failed (z unchanged).
  int do_step(dp_state& z, double h) {
    // Predictor: the previous step's straight line continued, d = (h / h_prev) d_prev
    // (explicit Euler on the first step).
    dp_state d;
    if (has_history_) {
      d = (h / last_h_) * last_d_;
    } else {
      problem_.rhs(z.data(), d.data());
      d *= h;
    }
    const newton_limits limits(z);
    dp_state R, f, dx;
    Eigen::Matrix<double, 4, 4> K;
    for (int it = 1; it <= hand_max_iterations; ++it) {
      residual_tangent(z, d, h, R, K);
      dx = solver_.solve(K, R);
      d -= dx;
      if (dx.lpNorm<Eigen::Infinity>() <= limits.increment) {
        const dp_state zc = z + 0.5 * d;
        problem_.rhs(zc.data(), f.data());
        R = d - h * f;
        if (limits.residual_small(R, d)) {
          z += d;
          last_d_ = d, last_h_ = h, has_history_ = true;
          return it;
        }
      }
    }
    return -1;
  }

  // One tangent evaluation of do_step: R = d - h f(z + d/2), K = I - h/2 J(z + d/2).
  void residual_tangent(const dp_state& z, const dp_state& d, double h, dp_state& R,
                        Eigen::Matrix<double, 4, 4>& K) const {
    dp_state f;
    Eigen::Matrix<double, 4, 4> J;
    const dp_state zm = z + 0.5 * d;
    problem_.rhs_jacobian(zm.data(), f.data(), J.data());
    R = d - h * f;
    K = Eigen::Matrix<double, 4, 4>::Identity() - (0.5 * h) * J;
  }

 private:
  double_pendulum problem_;
  Solver<4> solver_;
  dp_state last_d_;
  double last_h_ = 0.0;
  bool has_history_ = false;
};

// Stages Y_i = z0 + Z_i, Z_i = h sum_j a_ij f(Y_j), c = 1/2 -+ sqrt(3)/6; the end value
// z0 + sum_i e_i Z_i with e = b' A^-1 = (-sqrt 3, sqrt 3) needs no further f. Tangent
// blocks delta_ij I - h a_ij J(Y_j).
template <template <int> class Solver = eigen_lu>
class hand_gauss2 {
 public:
  int do_step(dp_state& z, double h) {
    using vec8 = Eigen::Matrix<double, 8, 1>;
    vec8 Z;
    if (has_history_) {
      // The collocation polynomial of the last step through (0, z_prev), (c_i, Y_i),
      // evaluated at 1 + (h / h_prev) c_i, minus the new start z.
      const double theta[3] = {0.0, c[0], c[1]};
      for (int i = 0; i < 2; ++i) {
        const double x = 1.0 + (h / last_h_) * c[i];
        dp_state u = dp_state::Zero();
        for (int m = 0; m < 3; ++m) {
          double L = 1.0;
          for (int j = 0; j < 3; ++j)
            if (j != m) L *= (x - theta[j]) / (theta[m] - theta[j]);
          u += L * (m == 0 ? last_z0_ : dp_state(last_z0_ + last_Z_.segment<4>(4 * (m - 1))));
        }
        Z.segment<4>(4 * i) = u - z;
      }
    } else {
      dp_state f;
      problem_.rhs(z.data(), f.data());
      Z << c[0] * h * f, c[1] * h * f;
    }
    const newton_limits limits(z);
    vec8 R, dx;
    Eigen::Matrix<double, 8, 8> K;
    for (int it = 1; it <= hand_max_iterations; ++it) {
      residual_tangent(z, Z, h, R, K);
      dx = solver_.solve(K, R);
      Z -= dx;
      if (dx.lpNorm<Eigen::Infinity>() <= limits.increment) {
        residual(z, Z, h, R);
        if (limits.residual_small(R, Z)) {
          last_z0_ = z, last_Z_ = Z, last_h_ = h, has_history_ = true;
          z += r3 * (Z.segment<4>(4) - Z.segment<4>(0));
          return it;
        }
      }
    }
    return -1;
  }

  using vec8 = Eigen::Matrix<double, 8, 1>;
  // R_i = Z_i - h sum_j a_ij f(z + Z_j) and its tangent, blocks delta_ij I - h a_ij J(z + Z_j).
  void residual_tangent(const dp_state& z, const vec8& Z, double h, vec8& R, Eigen::Matrix<double, 8, 8>& K) const {
    dp_state f[2];
    Eigen::Matrix<double, 4, 4> J[2];
    for (int j = 0; j < 2; ++j) {
      const dp_state Y = z + Z.segment<4>(4 * j);
      problem_.rhs_jacobian(Y.data(), f[j].data(), J[j].data());
    }
    for (int i = 0; i < 2; ++i) R.segment<4>(4 * i) = Z.segment<4>(4 * i) - h * (a[i][0] * f[0] + a[i][1] * f[1]);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) K.block<4, 4>(4 * i, 4 * j) = -(h * a[i][j]) * J[j];
    K.diagonal().array() += 1.0;
  }
  void residual(const dp_state& z, const vec8& Z, double h, vec8& R) const {
    dp_state f[2];
    for (int j = 0; j < 2; ++j) {
      const dp_state Y = z + Z.segment<4>(4 * j);
      problem_.rhs(Y.data(), f[j].data());
    }
    for (int i = 0; i < 2; ++i) R.segment<4>(4 * i) = Z.segment<4>(4 * i) - h * (a[i][0] * f[0] + a[i][1] * f[1]);
  }

  static inline const double r3 = std::sqrt(3.0);
  static inline const double a[2][2] = {{0.25, 0.25 - r3 / 6}, {0.25 + r3 / 6, 0.25}};
  static inline const double c[2] = {0.5 - r3 / 6, 0.5 + r3 / 6};

 private:
  double_pendulum problem_;
  Solver<8> solver_;
  dp_state last_z0_;
  Eigen::Matrix<double, 8, 1> last_Z_;
  double last_h_ = 0.0;
  bool has_history_ = false;
};

}  // namespace bench
