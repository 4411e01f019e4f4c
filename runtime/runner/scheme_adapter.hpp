// The per-scheme half of the runner (scheme_runner.hpp): a cg_stepper for Scheme driven
// by integrate_const / integrate_times, with the energy monitor, behind the virtual
// interface the prebuilt runner library calls.
#pragma once
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <tfem/cg_stepper.hpp>
#include <tfem/events.hpp>
#include <tfem/integrate.hpp>
#include <tfem/integrate_adaptive.hpp>
#include <tfem/integrate_reversible.hpp>
#include <tfem/observers.hpp>

#include "scheme_runner.hpp"

namespace tfem::runner {

// Headers that name their parameters (parameter_names, parameter_members) can have them
// set at run time; others run with the model file's values only.
template <class S, class = void>
struct has_parameter_members : std::false_type {};
template <class S>
struct has_parameter_members<S, std::void_t<decltype(S::parameter_names), decltype(S::parameter_members)>>
    : std::true_type {};

template <class Scheme>
class scheme_adapter final : public scheme_runner {
 public:
  using parameters_type = typename Scheme::parameters;
  using stepper_type = cg_stepper<Scheme>;

  scheme_adapter() {
    d_.model_name = Scheme::model_name;
    d_.quadrature_name = Scheme::quadrature_name;
    d_.form = Scheme::form;
    d_.k = Scheme::k;
    for (const char* n : Scheme::state_names) d_.state_names.emplace_back(n);
    for (const char* n : Scheme::invariant_names) d_.invariant_names.emplace_back(n);
    if constexpr (has_parameter_members<Scheme>::value) {
      const parameters_type defaults{};
      for (std::size_t i = 0; i < Scheme::parameter_names.size(); ++i) {
        d_.parameter_names.emplace_back(Scheme::parameter_names[i]);
        d_.parameter_defaults.push_back(defaults.*Scheme::parameter_members[i]);
      }
    }
    d_.supports_extended_refinement = stepper_type::supports_extended_refinement;
    d_.has_time_scale = has_time_scale<Scheme>::value;
    if constexpr (has_events<Scheme>::value)
      for (int e = 0; e < Scheme::n_events; ++e) {
        d_.event_names.emplace_back(Scheme::event_names[std::size_t(e)]);
        d_.event_terminal.push_back(Scheme::event_terminal[std::size_t(e)]);
      }
  }

  const scheme_description& describe() const override { return d_; }
  bool supports(iteration_kind iteration) const override { return stepper_type::supports(iteration); }

  std::vector<double> initial_state(const std::vector<double>& values) const override {
    const parameters_type P = parameters_from(values);
    std::vector<double> z(Scheme::n_state);
    Scheme::initial_state(P, z.data());
    return z;
  }

  run_outcome run(const run_request& request, node_sink& sink) const override {
    const parameters_type P = parameters_from(request.parameters);
    typename stepper_type::state_type z;
    if (request.initial_state.empty()) {
      Scheme::initial_state(P, z.data());
    } else {
      if (request.initial_state.size() != std::size_t(Scheme::n_state))
        throw std::invalid_argument("initial state: expected " + std::to_string(Scheme::n_state) + " values");
      for (int i = 0; i < Scheme::n_state; ++i) z(i) = request.initial_state[std::size_t(i)];
    }
    run_outcome out;
    out.initial_state.assign(z.data(), z.data() + Scheme::n_state);
    stepper_type stepper(P, request.options);
    if (!request.extended_refinement) stepper.set_extended_refinement(false);
    energy_monitor<Scheme> energy(P);
    auto emit = [&](const typename stepper_type::state_type& state, double t) {
      std::array<double, Scheme::n_invariants> invariants{};
      Scheme::invariants(P, state.data(), invariants.data());
      sink(t, state.data(), Scheme::hamiltonian(P, state.data()), invariants.data());
    };
    // Dense output: the requested times t0 + i dt_out inside each element come from its
    // polynomial z(alpha) = sum_I M_I(alpha) z_I (43), alpha = (t - t_n) / h_n; a requested
    // time on a node (to 1e-12 relative) is the node itself.
    const double dt = request.dt_out;
    std::size_t next = 0;  // index i of the next requested time t0 + i dt
    double t_last = request.t0, t_emitted = NAN;
    auto requested = [&](std::size_t i) { return request.t0 + double(i) * dt; };
    auto output = [&](const typename stepper_type::state_type& state, double t) {
      if (!(dt > 0)) {
        emit(state, t);
      } else if (next == 0) {
        emit(state, t);
        t_emitted = t;
        next = 1;
      } else {
        const double tol = 1e-12 * std::fmax(1.0, std::fabs(t));
        while (requested(next) < t - tol) {
          emit(stepper.value_at(requested(next)), requested(next));  // the element polynomial (43)
          ++next;
        }
        if (std::fabs(requested(next) - t) <= tol) {
          emit(state, t);
          t_emitted = t;
          ++next;
        }
      }
      t_last = t;
    };
    // The energy monitor sees the nodes only: a state interpolated between them (dense
    // output, a terminal event) carries the polynomial's O(h^(k+1)) error in H.
    auto observer = [&](const typename stepper_type::state_type& state, double t) {
      energy(state, t);
      output(state, t);
    };
    auto drive = [&](auto& obs) {
      return request.reversible ? reversible(stepper, z, request, obs)
             : request.adaptive
                 ? integrate_adaptive(stepper, z, request.t0, request.T, request.h, request.tolerances, obs,
                                      request.control)
             : request.nodes
                 ? integrate_times(stepper, z, request.nodes->cbegin(), request.nodes->cend(), obs, request.retry)
                 : integrate_const(stepper, z, request.t0, request.T, request.h, obs, request.retry);
    };
    const auto start = std::chrono::steady_clock::now();
    if constexpr (has_events<Scheme>::value) {
      event_detector<Scheme> detector(P);
      out.event_counts.assign(std::size_t(Scheme::n_events), 0);
      auto on_hit = [&](const typename event_detector<Scheme>::hit_type& hit) {
        ++out.event_counts[std::size_t(hit.event)];
        sink.event(hit.event, hit.t, hit.z.data());
      };
      auto with_events = [&](const typename stepper_type::state_type& state, double t) {
        if (!detector.started()) {
          detector.start(state);
        } else if (!detector.after_step(stepper, on_hit)) {
          output(detector.terminal_hit().z, detector.terminal_hit().t);  // the run ends on the event
          return false;
        }
        observer(state, t);
        return true;
      };
      out.result = drive(with_events);
      if (detector.stopped()) {
        z = detector.terminal_hit().z;
        out.stopped_by_event = detector.terminal_hit().event;
      }
    } else {
      out.result = drive(observer);
    }
    if (dt > 0 && t_emitted != t_last) emit(z, t_last);  // the last node, always
    out.t_end = t_last;
    out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.H0 = energy.H0();
    out.H_final = energy.H_final();
    out.max_abs_dH = energy.max_abs_dH();
    out.e_H = energy.e_H();
    out.max_abs_dI.assign(energy.max_abs_dI().begin(), energy.max_abs_dI().end());
    return out;
  }

 private:
  template <class Observer>
  static integrate_result reversible(stepper_type& stepper, typename stepper_type::state_type& z,
                                     const run_request& request, Observer& observer) {
    if constexpr (has_time_scale<Scheme>::value)
      return integrate_reversible(stepper, z, request.t0, request.T, request.h, observer, request.control.h_min);
    else
      throw std::invalid_argument("reversible step control: the model has no [step_control] time_scale");
  }

  // The model's parameters with the given values (empty: the model file's).
  static parameters_type parameters_from(const std::vector<double>& values) {
    parameters_type P{};
    if constexpr (has_parameter_members<Scheme>::value) {
      if (!values.empty()) {
        if (values.size() != Scheme::parameter_names.size())
          throw std::invalid_argument("parameters: expected " + std::to_string(Scheme::parameter_names.size()) +
                                      " values");
        for (std::size_t i = 0; i < values.size(); ++i) P.*Scheme::parameter_members[i] = values[i];
      }
    } else {
      if (!values.empty()) throw std::invalid_argument("this stepper's header does not name its parameters");
    }
    return P;
  }

  scheme_description d_;
};

}  // namespace tfem::runner
