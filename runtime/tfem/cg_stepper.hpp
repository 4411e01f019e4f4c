// One-element stepper for a generated cG(k) scheme (docs/generated-interface.md), shaped
// like a Boost.Odeint stepper: do_step(z, t, h) advances z over [t, t + h] in place.
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <tfem/newton.hpp>
#include <type_traits>

namespace tfem {

// Whether a scheme declares `extended_refinement = true`, i.e. has residual<long double>
// (docs/generated-interface.md); decided at compile time, so other schemes pay nothing.
template <class Scheme, class = void>
struct has_extended_refinement : std::false_type {};
template <class Scheme>
struct has_extended_refinement<Scheme, std::void_t<decltype(Scheme::extended_refinement)>>
    : std::bool_constant<Scheme::extended_refinement> {};

template <class Scheme>
class cg_stepper {
 public:
  static constexpr int n_state = Scheme::n_state;
  static constexpr int n_unknowns = Scheme::n_unknowns;
  static constexpr int n_nodes = Scheme::k + 1;

  using scheme_type = Scheme;
  using parameters_type = typename Scheme::parameters;
  using state_type = Eigen::Matrix<double, n_state, 1>;
  using value_type = double;
  using time_type = double;
  using order_type = int;
  using unknowns_type = Eigen::Matrix<double, n_unknowns, 1>;  // the scheme's Newton unknowns
  using increments_type = Eigen::Matrix<double, n_state * Scheme::k, 1>;  // d_J = z_J - z_1, J = 2..k+1
  using element_type = Eigen::Matrix<double, n_state, n_nodes>;  // columns z_1..z_{k+1}

  // Polynomial degree of the element. There is deliberately no order(): the nodal order
  // is 2k only with a quadrature of sufficient degree (gauss:k or better); with a
  // cruder rule (e.g. gauss:1 for k = 2) it drops, so it is a property of the scheme.
  static constexpr order_type degree = Scheme::k;

  explicit cg_stepper(parameters_type parameters = {}, newton_options options = {})
      : parameters_(parameters), options_(options) {}

  // Advances z from t to t + h by solving (41) for d_J = z_J - z_1. On failure z is
  // left unchanged and the report says why. t is unused: H is autonomous.
  step_report do_step(state_type& z, time_type /*t*/, time_type h) {
    const bool continues = has_history_ && (z.array() == last_end_.array()).all();
    if (!continues) compensation_.setZero();

    // The predictor gives nodal increments; the scheme maps them to its unknowns (all of
    // them in the full form, the q part in the eliminated form) and back.
    increments_type dz;
    if (continues) {
      predict_by_extrapolation(z, h, dz);
    } else if (predict_by_explicit_euler(z, h, dz) != 0) {
      step_report report;
      report.status = newton_status::singular_mass_matrix;
      return report;
    }
    unknowns_type x;
    Scheme::unknowns_from_nodes(dz.data(), x.data());

    const state_type z1 = z;
    auto residual_tangent = [&](const unknowns_type& u, unknowns_type& R,
                                Eigen::Matrix<double, n_unknowns, n_unknowns>& K) {
      return Scheme::residual_tangent(parameters_, z1.data(), u.data(), h, R.data(), K.data());
    };
    auto residual = [&](const unknowns_type& u, unknowns_type& R) {
      return Scheme::residual(parameters_, z1.data(), u.data(), h, R.data());
    };
    fixed_size_lu<n_unknowns> lu;
    step_report report = newton_solve<n_unknowns>(
        x, z1.template lpNorm<Eigen::Infinity>(), residual_tangent, residual, options_, lu);
    if (report.status != newton_status::converged) return report;
    if (Scheme::nodes_from_unknowns(parameters_, z1.data(), x.data(), h, dz.data()) != 0 || !dz.allFinite()) {
      report.status = newton_status::non_finite;
      return report;
    }
    const auto& d = dz;

    // Refined end value and its compensation, before anything is updated (on failure the
    // stepper is left as it was).
    [[maybe_unused]] bool refined = false;
    [[maybe_unused]] state_type z_end, compensation_end;
    if constexpr (has_extended_refinement<Scheme>::value) {
      if (extended_) {
        if (const auto status = refine(z, x, h, lu, z_end, compensation_end); status != newton_status::converged) {
          report.status = status;
          return report;
        }
        refined = true;
      }
    }

    element_.col(0) = z1;
    for (int J = 1; J < n_nodes; ++J) element_.col(J) = z1 + d.template segment<n_state>((J - 1) * n_state);

    if (refined) {
      z = z_end;
      compensation_ = compensation_end;
      last_end_ = z;
      last_h_ = h;
      has_history_ = true;
      return report;
    }

    // z_{n+1} = z_n + d_{k+1} with Kahan compensation. Plain summation loses up to
    // eps * |z| per step, and over 1e5+ steps that drift shows up in H before the
    // scheme's own energy error does (exact quadrature, small h). The compensation is the
    // part of earlier increments that did not fit into z; it is carried only while the
    // caller passes back the state it got (otherwise it belongs to a different history).
    // Needs IEEE arithmetic: -ffast-math may fold the compensation away.
    if (compensated_) {
      const state_type y = d.template tail<n_state>() - compensation_;
      const state_type sum = z + y;
      compensation_ = (sum - z) - y;
      z = sum;
    } else {
      z += d.template tail<n_state>();
    }

    last_end_ = z;
    last_h_ = h;
    has_history_ = true;
    return report;
  }

  // Nodal values z_1..z_{k+1} of the last successful element (for evaluating the
  // element polynomial (43) between nodes, e.g. in the error norm (36)).
  const element_type& last_element() const { return element_; }

  // Forgets the previous element (predictor history) and the summation compensation.
  void reset() {
    has_history_ = false;
    compensation_.setZero();
  }

  // The part of the state that did not fit into z: the state the scheme tracks is
  // z - compensation() (exactly, in higher precision). Energy errors below eps |z| |grad H|
  // are only visible there: the double z itself cannot represent them.
  const state_type& compensation() const { return compensation_; }

  // Plain summation instead (for studies of round-off, e.g. Brouwer's law). With the
  // extended refinement on, the refined end value is then rounded to z and nothing is carried.
  void set_compensated_summation(bool on) {
    compensated_ = on;
    compensation_.setZero();
  }

  // Extended-precision refinement of the converged step, for schemes that have it
  // (has_extended_refinement; on by default). Off: the Newton solution in double and Kahan
  // summation, as for the other schemes.
  void set_extended_refinement(bool on) {
    extended_ = on;
    compensation_.setZero();
  }
  static constexpr bool supports_extended_refinement = has_extended_refinement<Scheme>::value;

  const parameters_type& parameters() const { return parameters_; }
  const newton_options& options() const { return options_; }

 private:
  // Continuing the previous element's polynomial z(alpha) = sum_I M_I(alpha) z_I (43) to
  // the new nodes, alpha_prev = 1 + (h / h_prev) alpha_J: error O(h^{k+1}).
  void predict_by_extrapolation(const state_type& z1, double h, increments_type& d) const {
    double M[n_nodes];
    for (int J = 1; J < n_nodes; ++J) {
      Scheme::shape(1.0 + (h / last_h_) * Scheme::nodes[J], M);
      state_type zJ = state_type::Zero();
      for (int I = 0; I < n_nodes; ++I) zJ += M[I] * element_.col(I);
      d.template segment<n_state>((J - 1) * n_state) = zJ - z1;
    }
  }

  // First step (or after a jump): d_J = alpha_J h f(z_1), f = Jmat grad H, one explicit
  // Euler step to each node. Falls back to d = 0 if f(z_1) is not finite.
  int predict_by_explicit_euler(const state_type& z1, double h, increments_type& d) const {
    d.setZero();
    state_type f;
    if (int fault = Scheme::vector_field(parameters_, z1.data(), f.data())) return fault;
    if (!f.allFinite()) return 0;
    for (int J = 1; J < n_nodes; ++J) d.template segment<n_state>((J - 1) * n_state) = (Scheme::nodes[J] * h) * f;
    return 0;
  }

  // Energy-conserving rules (26), (47): the double Newton solution d satisfies R(d) = 0 only up
  // to the residual's own rounding, eps |d| per component, and H then moves by ~eps |grad H| |d|
  // per step as a random walk (1.5e-13 after 1e5 steps of the chaotic double pendulum). Here
  // R is evaluated in long double (64-bit mantissa) at the tracked state z_1 - compensation and
  // d is corrected by a Newton step with the last double tangent (iterative refinement). The
  // correction is ~eps |d|, and the stale tangent (one Newton update old, relative change
  // <= increment_tol) leaves ~1e-10 of it: one sweep reaches the long double rounding, a second
  // changed nothing measurable (1.7e-15 either way, double pendulum 1e5 steps) for +40% step time.
  // The end value z_1 + d is formed in long double; z is its rounding and the compensation the
  // rest (at most 11 bits, exact in double), so z - compensation is that end value exactly.
  template <class LU>
  newton_status refine(const state_type& z, const unknowns_type& x, double h, const LU& lu, state_type& z_end,
                       state_type& compensation_end) const {
    static_assert(n_unknowns == n_state, "the refinement is for the full form with k = 1 ((26), (47))");
    using lstate = Eigen::Matrix<long double, n_state, 1>;
    const lstate z1 = z.template cast<long double>() - compensation_.template cast<long double>();
    lstate d = x.template cast<long double>(), R;
    for (int sweep = 0; sweep < refinement_sweeps; ++sweep) {
      if (Scheme::template residual<long double>(parameters_, z1.data(), d.data(), h, R.data()) != 0)
        return newton_status::singular_mass_matrix;
      if (!R.allFinite()) return newton_status::non_finite;
      const unknowns_type dx = lu.solve(R.template cast<double>());
      if (!dx.allFinite()) return newton_status::non_finite;
      d -= dx.template cast<long double>();
    }
    const lstate end = z1 + d;
    z_end = end.template cast<double>();
    if (compensated_) compensation_end = (z_end.template cast<long double>() - end).template cast<double>();
    else compensation_end.setZero();
    return newton_status::converged;
  }
  static constexpr int refinement_sweeps = 1;

  parameters_type parameters_;
  newton_options options_;
  element_type element_ = element_type::Zero();
  state_type last_end_ = state_type::Zero();
  state_type compensation_ = state_type::Zero();
  double last_h_ = 0.0;
  bool has_history_ = false;
  bool compensated_ = true;
  bool extended_ = true;
};

}  // namespace tfem
