// One-element stepper for a generated cG(k) scheme (docs/generated-interface.md), shaped
// like a Boost.Odeint stepper: do_step(z, t, h) advances z over [t, t + h] in place.
#pragma once
// The compensated (Kahan) summation of the state update and the round-off guards of (26)
// and (47) rely on IEEE arithmetic, which -ffast-math gives up (it may reassociate
// (s + y) - s to y and drop the compensation).
#ifdef __FAST_MATH__
#error "tfem's runtime needs IEEE arithmetic: do not compile it with -ffast-math (or -Ofast)"
#endif
#include <Eigen/Dense>
#include <cmath>
#include <algorithm>
#include <cfloat>
#include <limits>
#include <stdexcept>
#include <string>
#include <tfem/fixed_point.hpp>
#include <tfem/forms/eliminated_form.hpp>
#include <tfem/forms/energy_correction.hpp>
#include <tfem/forms/equip.hpp>
#include <tfem/forms/hamiltonian_difference.hpp>
#include <tfem/newton.hpp>
#include <tfem/scheme_traits.hpp>
#include <tfem/simplified_newton.hpp>
#include <type_traits>

namespace tfem {

// Whether a scheme declares `extended_refinement = true`, i.e. has residual<long double>, or
// for discrete-gradient with k > 1 hamiltonian_difference (docs/generated-interface.md);
// decided at compile time, so other schemes pay nothing.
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

  // Throws std::invalid_argument if options.iteration needs what the header leaves out
  // (e.g. newton with a header generated for the fixed point only).
  // The default options take the iteration the header was generated for (tfem gen
  // --iteration, tfem_add_stepper(... ITERATION ...)); automatic for a header of all.
  static newton_options default_options() {
    newton_options o;
    if constexpr (has_generated_iteration<Scheme>::value) parse_iteration(Scheme::iteration, o.iteration);
    return o;
  }

  explicit cg_stepper(parameters_type parameters = {}, newton_options options = default_options())
      : parameters_(parameters), options_(options) {
    if (!supports(options.iteration))
      throw std::invalid_argument(std::string("iteration ") + to_string(options.iteration) +
                                  " is not available in this generated stepper (generated for " +
                                  generated_iteration() + "); regenerate it with --iteration " +
                                  to_string(options.iteration));
  }

  // Whether this scheme header supports an iteration (scheme_traits.hpp).
  static constexpr bool supports(iteration_kind kind) {
    switch (kind) {
      case iteration_kind::fixed_point: return supports_fixed_point<Scheme>();
      case iteration_kind::simplified_newton: return supports_simplified_newton<Scheme>();
      case iteration_kind::newton: return supports_newton<Scheme>();
      case iteration_kind::automatic:
        return supports_fixed_point<Scheme>() || supports_simplified_newton<Scheme>() || supports_newton<Scheme>();
    }
    return false;
  }

  // Advances z from t to t + h by solving (41) for d_J = z_J - z_1. On failure z is
  // left unchanged and the report says why. H is autonomous: t only places the element in
  // time for value_at().
  step_report do_step(state_type& z, time_type t, time_type h) { return step(z, t, h, accept_every_element{}); }

  // One element as do_step, taken only if accept(z_1, z_end, estimate, order) returns true;
  // otherwise z and the stepper stay as they were and report.committed is false. For step
  // size control (integrate_adaptive.hpp). estimate is the element's end value minus the
  // predictor's, an error estimate that costs no extra solve, of order `order` in h: k + 1
  // when the predictor continued the previous element's polynomial (43), 2 when it was
  // explicit Euler (the first element, or one that does not continue the last).
  template <class Accept>
  step_report try_step(state_type& z, time_type t, time_type h, Accept&& accept) {
    return step(z, t, h, accept);
  }

 private:
  // do_step's acceptance test: with it, step() leaves out what only a real test needs (the
  // copy of the predicted end, the automatic iteration's memory, the end value and estimate
  // passed to the test). Those copies cost the FPU chain (n = 12) 7.8% more instructions per
  // do_step than before try_step existed (docs/bench/step_cost_before_after.md).
  struct accept_every_element {};

  template <class Accept>
  step_report step(state_type& z, time_type t, time_type h, Accept&& accept) {
    constexpr bool tested = !std::is_same_v<std::decay_t<Accept>, accept_every_element>;
    const bool continues = has_history_ && (z.array() == last_end_.array()).all();
    if (!continues) compensation_.setZero();
    if constexpr (has_energy_correction<Scheme>())
      if (!continues) energy_target_ = Scheme::hamiltonian(parameters_, z.data());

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
    [[maybe_unused]] state_type predicted_end;
    [[maybe_unused]] int auto_memory[3] = {};
    if constexpr (tested) {
      predicted_end = dz.template tail<n_state>();
      auto_memory[0] = preferred_, auto_memory[1] = steps_until_probe_, auto_memory[2] = probe_interval_;
    }
    const double mu_before = mu_;
    [[maybe_unused]] const auto equip_before = equip_;
    unknowns_type x;
    Scheme::unknowns_from_nodes(dz.data(), x.data());

    const state_type z1 = z;
    auto& lu = lu_;
    bool have_lu = false;
    step_report report = solve(z1, h, x, lu, have_lu);
    if (report.status != newton_status::converged) {
      mu_ = mu_before;
      equip_ = equip_before;
      return report;
    }
    if constexpr (has_equip<Scheme>()) {
      if (forms::equip_finish<Scheme>(parameters_, z1.data(), x.data(), h, equip_) != 0) {
        equip_ = equip_before;
        report.status = newton_status::non_finite;
        return report;
      }
    }
    if (Scheme::nodes_from_unknowns(parameters_, z1.data(), x.data(), h, dz.data()) != 0 || !dz.allFinite()) {
      report.status = newton_status::non_finite;
      return report;
    }
    if constexpr (has_equip<Scheme>()) {
      // EQUIP's end value is the Runge-Kutta sum with the Gauss weights (what is symplectic),
      // not the extrapolation of the stages (forms/equip.hpp).
      for (int i = 0; i < n_state; ++i) dz[(Scheme::k - 1) * n_state + i] = equip_.d_end[i];
      if (!dz.allFinite()) {
        report.status = newton_status::non_finite;
        return report;
      }
    }
    const auto& d = dz;
    if constexpr (tested) {
      const state_type end_increment = d.template tail<n_state>();
      if (!accept(z1, state_type(z1 + end_increment), state_type(end_increment - predicted_end),
                  continues ? Scheme::k + 1 : 2)) {
        // As if the step had not been offered: also the automatic iteration's memory.
        preferred_ = auto_memory[0];
        steps_until_probe_ = auto_memory[1];
        probe_interval_ = auto_memory[2];
        mu_ = mu_before;
        equip_ = equip_before;
        report.committed = false;
        return report;
      }
    }

    // Refined end value and its compensation, before anything is updated (on failure the
    // stepper is left as it was).
    [[maybe_unused]] bool refined = false;
    [[maybe_unused]] state_type z_end, compensation_end;
    if constexpr (has_extended_refinement<Scheme>::value) {
      if (extended_) {
        if (const auto status = refine(z, x, d.template tail<n_state>(), h, have_lu ? &lu : nullptr,
                                           report.used == iteration_kind::newton, z_end, compensation_end);
            status != newton_status::converged) {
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
      last_t_ = t;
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
    last_t_ = t;
    has_history_ = true;
    return report;
  }

 public:
  // Nodal values z_1..z_{k+1} of the last successful element (for evaluating the
  // element polynomial (43) between nodes, e.g. in the error norm (36)).
  const element_type& last_element() const { return element_; }

  // Dense output: the last successful element's polynomial (43), sum_I M_I(alpha) z_I with
  // alpha = (t - t_start) / h, at any t of [t_start, t_start + h] (outside it extrapolates,
  // as the predictor does). Its error between the nodes is O(h^(k+1)), the order of the
  // degree-k trial functions (for k nodes of Gauss, the collocation polynomial's uniform
  // order s + 1); at the end node it is the scheme's nodal order (2k with gauss:k or
  // better). Tested against the pendulum's exact solution (tests/numerics/test_dense_output.cpp).
  // Before the first step it is the zero state.
  state_type value_at(time_type t) const {
    double M[n_nodes];
    Scheme::shape(last_h_ != 0.0 ? (t - last_t_) / last_h_ : 0.0, M);
    state_type v = state_type::Zero();
    for (int I = 0; I < n_nodes; ++I) v += M[I] * element_.col(I);
    return v;
  }
  // Where the last successful element starts and how long it is.
  time_type last_start() const { return last_t_; }
  time_type last_step() const { return last_h_; }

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
  static const char* generated_iteration() {
    if constexpr (has_generated_iteration<Scheme>::value) return Scheme::iteration;
    else return "auto";
  }

  // One element's system from the predictor x with the chosen iteration; on success x is the
  // solution, and have_lu says whether lu holds a factorised tangent (Newton, frozen tangent).
  step_report solve(const state_type& z1, double h, unknowns_type& x, fixed_size_lu<n_unknowns>& lu, bool& have_lu) {
    const double state_norm = z1.template lpNorm<Eigen::Infinity>();
    if (options_.iteration != iteration_kind::automatic)
      return solve_with(options_.iteration, z1, state_norm, h, x, lu, have_lu, fixed_point_control{});

    // Automatic: the cheapest iteration that is preferred now; on failure the next dearer
    // one from the same predictor. After a fallback the dearer one is kept for a number of
    // steps that doubles with every failed probe of the cheaper one (16 .. 1024), so a
    // stiff stretch does not pay a failed fixed point per step, and a non-stiff one returns
    // to the fixed point soon.
    const unknowns_type x0 = x;
    step_report total;
    const bool probing = preferred_ > 0 && --steps_until_probe_ <= 0;
    const int start = probing ? 0 : preferred_;
    for (int level = start; level < 3; ++level) {
      const iteration_kind kind = auto_order[level];
      if (!supports(kind)) continue;
      x = x0;
      // The dearest iteration the header offers runs without the early exit.
      fixed_point_control control;
      control.max_contraction = level < last_auto_level() ? auto_max_contraction : 1.0;
      step_report r = solve_with(kind, z1, state_norm, h, x, lu, have_lu, control);
      r.sweeps += total.sweeps;
      r.iterations += total.iterations;
      r.jacobians += total.jacobians;
      total = r;
      if (r.status != newton_status::converged) continue;
      if (level == 0) {
        preferred_ = 0;
        probe_interval_ = min_probe_interval;
      } else if (level > start || probing) {
        // A fresh fallback keeps the dearer level for min_probe_interval steps; a failed probe
        // doubles that.
        probe_interval_ = probing ? std::min(2 * probe_interval_, max_probe_interval) : min_probe_interval;
        preferred_ = level;
        steps_until_probe_ = probe_interval_;
      }
      return total;
    }
    return total;
  }

  // The Gauss-Seidel sweep reads only the q stages (forms::stage_gauss_seidel_map): the
  // increment of the q stages tells how far the iteration is (fixed_point_solve).
  static double q_stage_increment(const unknowns_type& u, const unknowns_type& phi, double) {
    // Comparisons, not std::fmax: that is a libm call per entry without -ffast-math. A NaN
    // entry is caught by the whole residual's test in fixed_point_solve.
    double c = 0.0;
    for (int l = 0; l < Scheme::n_quad; ++l)
      for (int i = 0; i < Scheme::ndof; ++i) {
        const double d = std::fabs(u[l * n_state + i] - phi[l * n_state + i]);
        c = d > c ? d : c;
      }
    return c;
  }

  step_report solve_with(iteration_kind kind, const state_type& z1, double state_norm, double h, unknowns_type& x,
                         fixed_size_lu<n_unknowns>& lu, bool& have_lu, const fixed_point_control& control) {
    have_lu = false;
    if (kind == iteration_kind::fixed_point) {
      if constexpr (has_equip<Scheme>()) {
        // EQUIP: alpha and its sensitivity V (kept from the last element) solved in the same
        // sweeps, the slope measured afresh in each element; the energy target as for mu below.
        const state_type c = compensated_ ? compensation_ : state_type::Zero();
        const double H1 = energy_target_;
        forms::equip_start_element(equip_);
        // The element's perturbation direction, from the predicted stages (s >= 3).
        forms::equip_choose_direction<Scheme>(parameters_, z1.data(), x.data(), h, equip_);
        auto map = [&](const unknowns_type& u, unknowns_type& phi) {
          return forms::equip_stage_fixed_point_map<Scheme>(parameters_, z1.data(), c.data(), H1, u.data(), h,
                                                            equip_, phi.data());
        };
        fixed_point_control equip_control = control;
        equip_control.max_growth = 1e12;
        return fixed_point_solve<n_unknowns>(x, state_norm, map, options_, equip_control);
      } else if constexpr (has_energy_correction<Scheme>()) {
        // The energy-exact stage form: mu_ (kept from the last element as its predictor)
        // is solved in the same sweeps, against the end value as step() will store it.
        // The energy it keeps is that of the first state of the history (energy_target_, set
        // in step()): in exact arithmetic the same as H(z_1), but a per-step target H(z_1)
        // would let each step's rounding of H (~eps |z| |grad H|) random-walk over the run.
        const state_type c = compensated_ ? compensation_ : state_type::Zero();
        const double H1 = energy_target_;
        forms::stage_slopes<Scheme> slopes;
        if constexpr (has_split_gradient<Scheme>::value) {
          auto map = [&](const unknowns_type& u, unknowns_type& phi) {
            return forms::corrected_stage_gauss_seidel_map<Scheme>(parameters_, z1.data(), c.data(), H1, u.data(),
                                                                   h, mu_, slopes, phi.data());
          };
          // Round-off judged on the q stages' increment, as for the plain Gauss-Seidel sweep,
          // where mu follows the energy identity of the stages (k points, collocation: mu no
          // longer disturbs their contraction). With N > k points mu takes a Newton step on
          // H(z_end) per sweep, and the p stages' increment also shows whether it has settled:
          // judged on the q stages alone, H drifted to 1.9e-11 over 2e4 random pendulum steps
          // (tests/numerics/test_energy_exact.cpp), against 6.5e-15 on the whole increment.
          // With k points an increment below the stages' jitter from the rounding of the
          // energy defect (slopes.floor, forms::energy_identity_mu) counts as round-off.
          if constexpr (Scheme::n_quad == Scheme::k) {
            auto measure = [&](const unknowns_type& u, const unknowns_type& phi, double r) {
              return forms::corrected_increment<Scheme>(slopes, q_stage_increment(u, phi, r));
            };
            return fixed_point_solve<n_unknowns>(x, state_norm, map, measure, options_, control);
          } else {
            return fixed_point_solve<n_unknowns>(x, state_norm, map, options_, control);
          }
        } else {
          auto map = [&](const unknowns_type& u, unknowns_type& phi) {
            return forms::corrected_stage_fixed_point_map<Scheme>(parameters_, z1.data(), c.data(), H1, u.data(), h,
                                                                  mu_, slopes, phi.data());
          };
          if constexpr (Scheme::n_quad == Scheme::k) {
            auto measure = [&](const unknowns_type&, const unknowns_type&, double r) {
              return forms::corrected_increment<Scheme>(slopes, r);
            };
            return fixed_point_solve<n_unknowns>(x, state_norm, map, measure, options_, control);
          } else {
            return fixed_point_solve<n_unknowns>(x, state_norm, map, options_, control);
          }
        }
      } else if constexpr (has_eliminated_products<Scheme>::value) {
        const forms::eliminated_prepared_map<Scheme> prepared(parameters_, z1.data(), h);
        auto map = [&](const unknowns_type& u, unknowns_type& phi) { return prepared(u.data(), phi.data()); };
        return fixed_point_solve<n_unknowns>(x, state_norm, map, options_, control);
      } else if constexpr (has_gauss_seidel_map<Scheme>::value) {
        auto map = [&](const unknowns_type& u, unknowns_type& phi) {
          return Scheme::gauss_seidel_map(parameters_, z1.data(), u.data(), h, phi.data());
        };
        return fixed_point_solve<n_unknowns>(x, state_norm, map, q_stage_increment, options_, control);
      } else if constexpr (has_mass_gauss_seidel_map<Scheme>::value) {
        auto map = [&](const unknowns_type& u, unknowns_type& phi) {
          return Scheme::mass_gauss_seidel_map(parameters_, z1.data(), u.data(), h, phi.data());
        };
        return fixed_point_solve<n_unknowns>(x, state_norm, map, options_, control);
      } else if constexpr (supports_fixed_point<Scheme>()) {
        auto map = [&](const unknowns_type& u, unknowns_type& phi) {
          if constexpr (has_fixed_point_map<Scheme>::value) {
            return Scheme::fixed_point_map(parameters_, z1.data(), u.data(), h, phi.data());
          } else {
            // R(x) = x - Phi(x) in these forms (scheme_traits.hpp).
            unknowns_type R;
            const int fault = Scheme::residual(parameters_, z1.data(), u.data(), h, R.data());
            phi = u - R;
            return fault;
          }
        };
        return fixed_point_solve<n_unknowns>(x, state_norm, map, options_, control);
      }
    }
    auto residual = [&](const unknowns_type& u, unknowns_type& R) {
      return Scheme::residual(parameters_, z1.data(), u.data(), h, R.data());
    };
    if (kind == iteration_kind::simplified_newton) {
      if constexpr (is_stage_form<Scheme>() && has_gradient_hessian<Scheme>::value) {
        step_report r;
        r.used = iteration_kind::simplified_newton;
        r.jacobians = 1;
        if ((r.status = stage_newton_.prepare(parameters_, z1.data(), h)) != newton_status::converged) return r;
        return stage_newton_.solve(x, state_norm, residual, options_, control.max_contraction);
      } else if constexpr (has_residual_tangent<Scheme>::value) {
        auto residual_tangent = [&](const unknowns_type& u, unknowns_type& R,
                                    square_matrix<double, n_unknowns>& K) {
          return Scheme::residual_tangent(parameters_, z1.data(), u.data(), h, R.data(), K.data());
        };
        step_report r = frozen_tangent_solve<n_unknowns>(x, state_norm, residual_tangent, residual, options_, lu,
                                                         control.max_contraction);
        have_lu = r.status == newton_status::converged;
        return r;
      }
    }
    if constexpr (has_residual_tangent<Scheme>::value) {
      auto residual_tangent = [&](const unknowns_type& u, unknowns_type& R,
                                  square_matrix<double, n_unknowns>& K) {
        return Scheme::residual_tangent(parameters_, z1.data(), u.data(), h, R.data(), K.data());
      };
      step_report r = newton_solve<n_unknowns>(x, state_norm, residual_tangent, residual, options_, lu);
      r.used = iteration_kind::newton;
      have_lu = r.status == newton_status::converged;
      return r;
    }
    step_report r;  // unreachable: the constructor refuses unsupported iterations
    r.status = newton_status::not_contracting;
    return r;
  }

  static constexpr iteration_kind auto_order[3] = {iteration_kind::fixed_point, iteration_kind::simplified_newton,
                                                   iteration_kind::newton};
  // Automatic gives up the fixed point (and then simplified Newton) when its mean contraction
  // factor exceeds this: from a predictor error of ~1e-4 relative the updates to round-off
  // are then more than ~20, dearer than the next iteration's few (measured on the pendulum
  // at h = 0.4: 21 fixed-point sweeps or 10.6 simplified-Newton updates against 3.9 Newton
  // iterations).
  static constexpr double auto_max_contraction = 0.2;
  static constexpr int min_probe_interval = 16, max_probe_interval = 1024;
  static constexpr int last_auto_level() {
    return supports_newton<Scheme>() ? 2 : supports_simplified_newton<Scheme>() ? 1 : 0;
  }

  // Continuing the previous element's polynomial z(alpha) = sum_I M_I(alpha) z_I (43) to
  // the new nodes, alpha_prev = 1 + (h / h_prev) alpha_J: error O(h^{k+1}).
  // The shape values depend on h / h_prev only, so they are kept while the ratio repeats
  // (every step of a fixed-step run): k (k + 1) Horner evaluations of degree k saved per
  // step (k = 2: 31 of a pendulum fixed-point step's ~1200 instructions, callgrind).
  void predict_by_extrapolation(const state_type& z1, double h, increments_type& d) {
    const double ratio = h / last_h_;
    if (!(ratio == predictor_ratio_)) {
      for (int J = 1; J < n_nodes; ++J) Scheme::shape(1.0 + ratio * Scheme::nodes[J], predictor_shape_[J - 1]);
      predictor_ratio_ = ratio;
    }
    for (int J = 1; J < n_nodes; ++J) {
      state_type zJ = state_type::Zero();
      for (int I = 0; I < n_nodes; ++I) zJ += predictor_shape_[J - 1][I] * element_.col(I);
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
  // Without a factorised tangent (the step was solved by the fixed point) the correction is
  // the fixed-point sweep d <- d - R(d) in long double (S = I for (26) and (47)), repeated
  // until it is below the long double rounding of d (each sweep contracts by ~ h L).
  //
  // Where the header has hamiltonian_difference (forms/hamiltonian_difference.hpp), the
  // refinement is cheaper: what the rounding of d costs is energy, and the energy change of
  // the tracked state, f = H(z_1 + d) - H(z_1), is that difference in long double, with its
  // rounding eps_ld |grad H| |d| and without the cancellation of two values of H. One Newton
  // step along g = grad H(z_1 + d) (in double: s = f / |g|^2 is ~eps |d| / |g|, so its own
  // rounding is ~eps^2) moves d by ~eps |d| to the tracked energy H(z_1) up to O(s^2 |Hess H|);
  // (26) / (47) then hold to the rounding of double, as before, and the energy to that of
  // long double. One long double evaluation instead of a long double residual per sweep
  // (pendulum: 2 long double sines per step instead of 3 per sweep, 2-3 sweeps).
  //
  // discrete-gradient with k > 1 (the corrected Gauss rule, energy_correction): the same step
  // on the end increment d_end (the last nodal increment). mu makes H(z_end) = H_0 only in
  // double values of H at the double-rounded z_end, i.e. up to eps |z| |grad H| (with the
  // double pendulum's angles grown to O(100) by its rotations, ~1e-13 on H ~ 0), and the
  // tracked energy then wanders within that; the step moves z_end by ~that / |grad H|, far
  // below the scheme's error, so the order stays 2k. The other nodes (the predictor's
  // history) are left as solved.
  template <class End>
  newton_status refine(const state_type& z, const unknowns_type& x, const End& d_end, double h,
                       const fixed_size_lu<n_unknowns>* lu, bool newton_tangent, state_type& z_end,
                       state_type& compensation_end) const {
    using lstate = Eigen::Matrix<long double, n_state, 1>;
    const lstate z1 = z.template cast<long double>() - compensation_.template cast<long double>();
    if constexpr (forms::has_hamiltonian_difference<Scheme>::value) {
      lstate d;
      if constexpr (has_energy_correction<Scheme>()) d = d_end.template cast<long double>();
      else d = x.template cast<long double>();
      const long double f = Scheme::template hamiltonian_difference<long double>(parameters_, z1.data(), d.data());
      state_type z2 = (z1 + d).template cast<double>(), g;
      if (!std::isfinite(f)) return newton_status::non_finite;
      if (Scheme::gradient(parameters_, z2.data(), g.data()) != 0) return newton_status::singular_mass_matrix;
      const double g2 = g.squaredNorm();
      if (g2 > 0.0 && std::isfinite(g2)) d -= (f / g2) * g.template cast<long double>();
      return finish_refinement(z1 + d, z_end, compensation_end);
    } else {
      static_assert(n_unknowns == n_state, "the residual refinement is for the full form with k = 1 ((26), (47))");
      lstate d = x.template cast<long double>(), R;
      // Newton's tangent is one update old (a second sweep changed nothing measurable); a frozen
      // tangent or none contracts more slowly, so sweep until the correction reaches the floor.
      const bool fresh_tangent = lu && newton_tangent;
      const int sweeps = fresh_tangent ? refinement_sweeps : max_fixed_point_refinement_sweeps;
      for (int sweep = 0; sweep < sweeps; ++sweep) {
        if (Scheme::template residual<long double>(parameters_, z1.data(), d.data(), h, R.data()) != 0)
          return newton_status::singular_mass_matrix;
        if (!R.allFinite()) return newton_status::non_finite;
        lstate correction;
        if (lu) {
          const unknowns_type dx = lu->solve(R.template cast<double>());
          if (!dx.allFinite()) return newton_status::non_finite;
          correction = dx.template cast<long double>();
        } else {
          correction = R;
        }
        d -= correction;
        const long double floor = 4 * LDBL_EPSILON * (d.cwiseAbs().maxCoeff() + z1.cwiseAbs().maxCoeff());
        if (correction.cwiseAbs().maxCoeff() <= floor) break;
      }
      return finish_refinement(z1 + d, z_end, compensation_end);
    }
  }
  // The refined end value in long double: z is its rounding and the compensation the rest.
  newton_status finish_refinement(const Eigen::Matrix<long double, n_state, 1>& end, state_type& z_end,
                                  state_type& compensation_end) const {
    z_end = end.template cast<double>();
    if (compensated_) compensation_end = (z_end.template cast<long double>() - end).template cast<double>();
    else compensation_end.setZero();
    return newton_status::converged;
  }
  static constexpr int refinement_sweeps = 1;
  static constexpr int max_fixed_point_refinement_sweeps = 6;

  parameters_type parameters_;
  newton_options options_;
  element_type element_ = element_type::Zero();
  state_type last_end_ = state_type::Zero();
  state_type compensation_ = state_type::Zero();
  double last_h_ = 0.0;
  // predict_by_extrapolation's shape values M_I(1 + ratio alpha_J) and their ratio (NaN: none).
  double predictor_shape_[n_nodes - 1][n_nodes] = {};
  double predictor_ratio_ = std::numeric_limits<double>::quiet_NaN();
  double last_t_ = 0.0;
  bool has_history_ = false;
  bool compensated_ = true;
  bool extended_ = true;
  // Automatic iteration: the level of auto_order tried first, and when to probe the cheapest.
  int preferred_ = 0;
  int steps_until_probe_ = 0;
  int probe_interval_ = 16;
  // Energy-exact stage form: the element's correction scalar (forms/energy_correction.hpp).
  double mu_ = 0.0;
  double energy_target_ = 0.0;
  // EQUIP stage form: the element's alpha, slope and end increment (forms/equip.hpp).
  struct no_equip {};
  std::conditional_t<has_equip<Scheme>(), forms::equip_scalar<Scheme>, no_equip> equip_;
  // The factorised tangent of the current step (a member, not a local: above Eigen's stack
  // limit its storage is on the heap, and a per-step allocation of it cost a fixed-point
  // step of 256 unknowns 18x its gradient evaluations).
  fixed_size_lu<n_unknowns> lu_;
  struct no_stage_newton {};
  std::conditional_t<is_stage_form<Scheme>() && has_gradient_hessian<Scheme>::value,
                     stage_simplified_newton<Scheme>, no_stage_newton>
      stage_newton_;
};

}  // namespace tfem
