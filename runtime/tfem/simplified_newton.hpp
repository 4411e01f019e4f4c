// Simplified Newton for the system of one time element: the iteration matrix is formed
// once per step and reused for every iterate.
//
// Stage (Runge-Kutta) form, R(Y) = Y - h (a (x) I) F(z_1 + Y): the iteration matrix is
// I - h a (x) J with J = dF/dz at z_1 (F = Jmat grad H, so J = Jmat Hess H(z_1)). With the
// eigendecomposition a = T Lambda T^-1 it splits into the n x n blocks I - h lambda_j J
// (Hairer & Wanner, Solving ODEs II, IV.8, the RADAU5 device): the conjugate pairs of the
// Gauss matrix need one complex factorisation each and a real eigenvalue (k odd) one real
// one, floor(k/2) complex + (k mod 2) real matrices of size n instead of one of size k n.
//
// Other forms (nodal, eliminated, (26), (47)): the exact tangent at the predictor, factorised
// once, is reused for the step (its size is that of the unknowns; for k = 1 it is n).
#pragma once
#include <Eigen/Dense>
#include <array>
#include <type_traits>
#include <cfloat>
#include <cmath>
#include <complex>
#include <tfem/fixed_size_lu.hpp>
#include <tfem/newton.hpp>
#include <tfem/stage_eigenstructure.hpp>

namespace tfem {

namespace detail {
// ||R|| small enough at x, with the tangent norm kn (newton_options, residual criterion).
inline bool residual_accepted(double rn, double xn, double state_norm, double kn, const newton_options& o) {
  return rn <= kn * (o.residual_tol * xn + 64.0 * DBL_EPSILON * (xn + state_norm));
}
}  // namespace detail

// Simplified Newton in the stage form (see the top of this file).
template <class Scheme>
class stage_simplified_newton {
 public:
  static constexpr int s = Scheme::n_quad;
  static constexpr int n = Scheme::n_state;
  static constexpr int ndof = Scheme::ndof;
  static constexpr int N = Scheme::n_unknowns;
  static_assert(N == s * n, "stage form: s stages of n_state unknowns");
  using vector = Eigen::Matrix<double, N, 1>;
  using rmatrix = square_matrix<double, n>;  // dynamic storage above Eigen's stack limit
  using cmatrix = square_matrix<std::complex<double>, n>;
  using cvector = Eigen::Matrix<std::complex<double>, n, 1>;

  // Whether a has complex eigenvalues (known at compile time from the generator's tables;
  // a one-stage table never has them). Without, no complex arithmetic is compiled.
  static constexpr bool has_complex_blocks = [] {
    if constexpr (has_stage_eigen_tables<Scheme>::value) {
      for (int j = 0; j < s; ++j)
        if (Scheme::a_lambda_kind[j] != 0) return true;
      return false;
    } else {
      return s > 1;
    }
  }();

  // From the generator's tables when the header has them (no eigensolver to compile),
  // else computed here once.
  static const stage_eigenstructure<s>& eigen() {
    static const stage_eigenstructure<s> table = [] {
      if constexpr (has_stage_eigen_tables<Scheme>::value)
        return stage_eigenstructure<s>::from_tables(Scheme::a_eigen_ok, Scheme::a_norm, Scheme::a_lambda,
                                                    Scheme::a_lambda_kind, Scheme::a_T, Scheme::a_T_inv);
      else
        return stage_eigenstructure<s>::from_table(Scheme::a);
    }();
    return table;
  }

  // The Jacobian J = Jmat Hess H(z_1) and the factorised blocks I - h lambda_j J. Returns
  // converged, or why the iteration matrix could not be formed.
  newton_status prepare(const typename Scheme::parameters& P, const double* z1, double h) {
    const auto& E = eigen();
    if (!E.ok) return newton_status::singular_tangent;
    double g[n], hs[Scheme::n_hessian > 0 ? Scheme::n_hessian : 1];
    if (Scheme::gradient_hessian(P, z1, g, hs) != 0) return newton_status::singular_mass_matrix;
    rmatrix hess = rmatrix::Zero(n, n);
    for (int e = 0; e < Scheme::n_hessian; ++e) {
      hess(Scheme::hessian_pattern[e][0], Scheme::hessian_pattern[e][1]) = hs[e];
      hess(Scheme::hessian_pattern[e][1], Scheme::hessian_pattern[e][0]) = hs[e];
    }
    // F = (dH/dp, -dH/dq) (3): rows of J are the p rows of Hess H, then minus its q rows.
    J_.template topRows<ndof>() = hess.template bottomRows<ndof>();
    J_.template bottomRows<ndof>() = -hess.template topRows<ndof>();
    if (!J_.allFinite()) return newton_status::non_finite;
    tangent_norm_ = 1.0 + h * E.a_norm * J_.cwiseAbs().rowwise().sum().maxCoeff();
    for (int j = 0; j < s; ++j) {
      if (E.kind[j] == 0) {
        const rmatrix Mj = rmatrix::Identity(n, n) - (h * E.lambda[j].real()) * J_;
        if (!real_lu_[j].compute(Mj)) return newton_status::singular_tangent;
      } else if (E.kind[j] == 1) {
        if constexpr (has_complex_blocks) {
          const cmatrix Mj = cmatrix::Identity(n, n) - (h * E.lambda[j]) * J_.template cast<std::complex<double>>();
          if (!complex_lu_[j].compute(Mj)) return newton_status::singular_tangent;
        }
      }
    }
    return newton_status::converged;
  }

  // Iterates Y <- Y - (I - h a (x) J)^-1 R(Y) from Y (the predictor) with the blocks of
  // prepare(). The convergence test is Newton's (newton_options), at the updated iterate,
  // whose residual is also the start of the next iteration (no extra evaluation).
  // max_contraction < 1 (automatic iteration): give up (not_contracting) from the third
  // iteration on if the mean contraction factor of the increments exceeds it.
  template <class ResidualFn>
  step_report solve(vector& Y, double state_norm, ResidualFn&& residual, const newton_options& options,
                    double max_contraction = 1.0) const {
    const auto& E = eigen();
    step_report report;
    report.used = iteration_kind::simplified_newton;
    report.jacobians = 1;
    const double increment_limit = options.increment_tol * std::fmax(1.0, state_norm);
    vector R;
    if (residual(Y, R) != 0) return fail(report, newton_status::singular_mass_matrix);
    double previous = INFINITY, before = INFINITY, first = INFINITY;
    for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
      report.iterations = iteration;
      // W = (T^-1 (x) I) R: column j = sum_l T^-1_jl R_l.
      Eigen::Map<const Eigen::Matrix<double, n, s>> Rm(R.data());
      Eigen::Matrix<double, n, s> dY = Eigen::Matrix<double, n, s>::Zero();
      for (int j = 0; j < s; ++j) {
        if (E.kind[j] == 2) continue;
        if (E.kind[j] == 0) {
          Eigen::Matrix<double, n, 1> w = Rm * E.T_inv.row(j).real().transpose();
          const Eigen::Matrix<double, n, 1> dw = real_lu_[j].solve(w);
          for (int l = 0; l < s; ++l) dY.col(l) += E.T(l, j).real() * dw;
        } else if constexpr (has_complex_blocks) {
          const cvector w = Rm.template cast<std::complex<double>>() * E.T_inv.row(j).transpose();
          const cvector dw = complex_lu_[j].solve(w);
          for (int l = 0; l < s; ++l) dY.col(l) += 2.0 * (E.T(l, j) * dw).real();
        }
      }
      Eigen::Map<const vector> dx(dY.data());
      if (!std::isfinite(dx.sum())) return fail(report, newton_status::non_finite);
      Y -= dx;
      report.increment_norm = dx.template lpNorm<Eigen::Infinity>();
      if (residual(Y, R) != 0) return fail(report, newton_status::singular_mass_matrix);
      report.residual_norm = R.template lpNorm<Eigen::Infinity>();
      if (!std::isfinite(report.residual_norm)) return fail(report, newton_status::non_finite);
      // Linear convergence: iterate to round-off (as the fixed point does), so that every
      // iteration ends on the same solution to rounding; a growing increment above the
      // tolerance means the frozen matrix does not contract.
      const double yn = Y.template lpNorm<Eigen::Infinity>();
      if (report.increment_norm <= increment_limit &&
          detail::residual_accepted(report.residual_norm, yn, state_norm, tangent_norm_, options) &&
          detail::reached_roundoff(report.increment_norm, previous, before, detail::roundoff_floor(yn)))
        return report;
      if (iteration > 1 && report.increment_norm > previous) return fail(report, newton_status::not_contracting);
      if (iteration == 1) first = report.increment_norm;
      if (detail::contracts_too_slowly(report.increment_norm, first, iteration, max_contraction))
        return fail(report, newton_status::not_contracting);
      before = previous;
      previous = report.increment_norm;
    }
    return fail(report, newton_status::max_iterations);
  }

 private:
  static step_report fail(step_report r, newton_status s) {
    r.status = s;
    return r;
  }
  rmatrix J_ = rmatrix::Zero(n, n);
  double tangent_norm_ = 1.0;
  fixed_size_lu<n> real_lu_[s];
  // The unrolled LU for the complex blocks too: Eigen's PartialPivLU runs (and compiles) its
  // dynamic-size blocked kernel even for fixed sizes.
  struct no_complex_blocks {};
  std::conditional_t<has_complex_blocks, std::array<fixed_size_lu<n, std::complex<double>>, s>, no_complex_blocks>
      complex_lu_;
};

// Simplified Newton with the exact tangent frozen at the predictor: one tangent evaluation
// and one factorisation per step. On success lu holds that factorisation (for the
// refinement of (26) and (47)).
template <int N, class ResidualTangentFn, class ResidualFn>
step_report frozen_tangent_solve(Eigen::Matrix<double, N, 1>& x, double state_norm,
                                 ResidualTangentFn&& residual_tangent, ResidualFn&& residual,
                                 const newton_options& options, fixed_size_lu<N>& lu,
                                 double max_contraction = 1.0) {
  using vector = Eigen::Matrix<double, N, 1>;
  vector R = vector::Zero();
  square_matrix<double, N> K = make_square_matrix<double, N>();
  step_report report;
  report.used = iteration_kind::simplified_newton;
  report.jacobians = 1;
  auto fail = [&](newton_status s) {
    report.status = s;
    report.residual_norm = R.template lpNorm<Eigen::Infinity>();
    return report;
  };
  const double increment_limit = options.increment_tol * std::fmax(1.0, state_norm);
  if (residual_tangent(x, R, K) != 0) return fail(newton_status::singular_mass_matrix);
  if (!lu.compute(K))
    return fail(R.allFinite() && K.allFinite() ? newton_status::singular_tangent : newton_status::non_finite);
  const double tangent_norm = K.cwiseAbs().rowwise().sum().maxCoeff();
  double previous = INFINITY, before = INFINITY, first = INFINITY;
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    report.iterations = iteration;
    const vector dx = lu.solve(R);
    if (!std::isfinite(dx.sum())) return fail(newton_status::non_finite);
    x -= dx;
    report.increment_norm = dx.template lpNorm<Eigen::Infinity>();
    if (residual(x, R) != 0) return fail(newton_status::singular_mass_matrix);
    report.residual_norm = R.template lpNorm<Eigen::Infinity>();
    if (!std::isfinite(report.residual_norm)) return fail(newton_status::non_finite);
    const double xn = x.template lpNorm<Eigen::Infinity>();
    if (report.increment_norm <= increment_limit &&
        detail::residual_accepted(report.residual_norm, xn, state_norm, tangent_norm, options) &&
        detail::reached_roundoff(report.increment_norm, previous, before, detail::roundoff_floor(xn)))
      return report;
    if (iteration > 1 && report.increment_norm > previous) return fail(newton_status::not_contracting);
    if (iteration == 1) first = report.increment_norm;
    if (detail::contracts_too_slowly(report.increment_norm, first, iteration, max_contraction))
      return fail(newton_status::not_contracting);
    before = previous;
    previous = report.increment_norm;
  }
  return fail(newton_status::max_iterations);
}

}  // namespace tfem
