// Adaptor that makes a tfem::cg_stepper a Boost.Odeint stepper (stepper_tag), so that
// odeint's integrate_const, integrate_n_steps, integrate_times and integrate_adaptive drive
// a generated cG(k) scheme:
//
//   #include <tfem/odeint.hpp>
//   #include "pendulum_k2_gauss_2.hpp"
//   tfem::odeint_stepper<tfem_generated::pendulum_k2_gauss_2::scheme> stepper;
//   auto z = stepper.initial_state();
//   boost::numeric::odeint::integrate_const(std::ref(stepper), tfem::no_system{}, z, 0.0, 8.0, 0.05, observer);
//
// This is the only runtime header that includes Boost. The rest of tfem/ needs Eigen only,
// so that a generated stepper builds without Boost (tfem_add_stepper, `tfem run`); a program
// that wants odeint's loops opts in by including this file, and then needs Boost's headers
// (libboost-dev; header-only, nothing to link). Only odeint's integrate headers are included,
// not <boost/numeric/odeint.hpp> with all its steppers and algebras: for a stepper_tag stepper
// those loops only call do_step and the observer, never resize, copy or add states, so the
// fixed-size Eigen state needs no odeint algebra (external/eigen or vector_space_algebra are for
// odeint's own steppers on Eigen types).
//
// Differences from tfem's own loops (tfem/integrate.hpp; docs/architecture.md, "Boost.Odeint"):
//  - a failed step throws tfem::step_failed: odeint's loops have no way to report one;
//  - odeint's integrate_const (Boost 1.74, with or without an observer) never shortens a
//    step: it stops at the last t0 + n dt with t0 + (n + 1) dt > t1 + 2.2e-16 (an *absolute*
//    epsilon), so it may end before t1, even a whole step early when (t1 - t0) / dt is meant to
//    be an integer (t1 = 3, dt = 0.1: 29 steps, to t = 2.9000000000000004). tfem's ends on t1.
//    Odeint's integrate_adaptive (and its integrate_const given a max_step_checker and no
//    observer, which hands over to it) adds a last step of t1 - (t0 + n dt), as tfem's does;
//  - odeint takes the stepper by value, and integrate_adaptive copies it again for its last
//    step: pass std::ref(stepper) to keep one history (the predictor's previous element, the
//    summation compensation) and to see last_report() and stepper() in your object.
#pragma once
#include <boost/numeric/odeint/integrate/integrate_adaptive.hpp>
#include <boost/numeric/odeint/integrate/integrate_const.hpp>
#include <boost/numeric/odeint/integrate/integrate_n_steps.hpp>
#include <boost/numeric/odeint/integrate/integrate_times.hpp>
#include <boost/numeric/odeint/stepper/stepper_categories.hpp>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <tfem/cg_stepper.hpp>
#include <tfem/newton.hpp>

namespace tfem {

// Thrown by odeint_stepper::do_step when the element's system was not solved. The state
// passed in is left as it was (cg_stepper leaves it unchanged on failure), i.e. at t().
class step_failed : public std::runtime_error {
 public:
  step_failed(const step_report& report, double t, double h)
      : std::runtime_error(describe(report, t, h)), report_(report), t_(t), h_(h) {}

  const step_report& report() const noexcept { return report_; }
  newton_status status() const noexcept { return report_.status; }
  double t() const noexcept { return t_; }  // start of the element that failed
  double h() const noexcept { return h_; }  // its length

 private:
  static std::string describe(const step_report& r, double t, double h) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "tfem: the element from t = %.17g with h = %.17g failed: %s (%s, %d iterations, %d sweeps, "
                  "residual norm %.3g)",
                  t, h, to_string(r.status), to_string(r.used), r.iterations, r.sweeps, r.residual_norm);
    return text;
  }

  step_report report_;
  double t_, h_;
};

// What to pass as odeint's `system`: the scheme carries its own vector field, so do_step
// ignores whatever is passed; this empty type says so at the call site.
struct no_system {};

template <class Scheme>
class odeint_stepper {
 public:
  using stepper_type = cg_stepper<Scheme>;
  using scheme_type = Scheme;
  using parameters_type = typename stepper_type::parameters_type;
  using state_type = typename stepper_type::state_type;
  // dz/dt has the shape of z; odeint's loops for stepper_tag never form a derivative, the
  // typedef is part of the concept (and odeint's checked_stepper forwards it).
  using deriv_type = state_type;
  using value_type = typename stepper_type::value_type;
  using time_type = typename stepper_type::time_type;
  using order_type = typename stepper_type::order_type;
  using stepper_category = boost::numeric::odeint::stepper_tag;

  // There is no order(). The nodal order is 2k only with a quadrature of degree >= 2k - 1
  // (gauss:k or better) and drops with a cruder rule, which the generated header does not
  // declare (cg_stepper.hpp); a number here would be a guess. Odeint's loops for a plain
  // stepper_tag stepper (integrate_const/_n_steps/_times/_adaptive, Boost 1.74) never call
  // order(): only its error steppers, controllers and multistep methods use an order, and
  // this is none of those. `degree` is what is known: k.
  static constexpr int degree = stepper_type::degree;

  explicit odeint_stepper(parameters_type parameters = {},
                          newton_options options = stepper_type::default_options())
      : stepper_(parameters, options) {}
  explicit odeint_stepper(const stepper_type& stepper) : stepper_(stepper) {}

  // The model file's initial state with this stepper's parameters.
  state_type initial_state() const {
    state_type z;
    Scheme::initial_state(stepper_.parameters(), z.data());
    return z;
  }

  // Odeint's do_step(system, x, t, dt). The system is not evaluated: the generated scheme has
  // the vector field of its model built in (an odeint system for another right-hand side
  // would silently not be the one integrated, so pass no_system{}). Throws step_failed,
  // with x unchanged, if the element's system is not solved.
  template <class System>
  void do_step(const System& /*system*/, state_type& x, time_type t, time_type dt) {
    last_ = stepper_.do_step(x, t, dt);
    if (last_.status != newton_status::converged) throw step_failed(last_, t, dt);
  }

  // The wrapped stepper: options, parameters, last_element(), compensation(), reset().
  stepper_type& stepper() noexcept { return stepper_; }
  const stepper_type& stepper() const noexcept { return stepper_; }

  // Report of the last step attempted (iterations, the iteration used). Odeint works on a
  // copy of the stepper unless given std::ref(stepper); only then is this the last step of
  // odeint's loop.
  const step_report& last_report() const noexcept { return last_; }

 private:
  stepper_type stepper_;
  step_report last_;
};

}  // namespace tfem
