// Events: the times where an event function g(z) of the model file's [events] changes
// sign, located on the element polynomial (43) of each step, so that no extra steps
// are taken and the step sizes stay what the step control chose.
//
//   tfem::event_detector<Scheme> events(P);
//   auto on_event = [&](const auto& hit) { ... hit.event, hit.t, hit.z ... };
//   auto result = tfem::integrate_const(stepper, z, t0, t1, h,
//                                       tfem::observe_events(events, stepper, on_event, observer));
//   if (events.stopped()) z = events.terminal_hit().z;  // a terminal event ended the run
//
// Within one element the sign of g is checked at the k + 1 nodes (the values z_I are the
// element's own), so two crossings of g inside one element are found when a node lies
// between them; crossings closer together than the node spacing, which leave g with the
// same sign at every node, are not (as with any event location on a step's interpolant).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace tfem {

// Headers generated from a model with an [events] table have n_events, event_names,
// event_directions (+1 rising, -1 falling, 0 both), event_terminal and events(P, z, out).
template <class Scheme, class = void>
struct has_events : std::false_type {};
template <class Scheme>
struct has_events<Scheme, std::void_t<decltype(Scheme::n_events)>> : std::true_type {};

// Does g going from g_before to g_after count as a crossing in this direction? Rising is
// g < 0 before and g >= 0 after: a g that touches 0 exactly at a node counts there once,
// and a run that starts on the surface (g(z_0) = 0) does not report its start.
inline bool crosses(int direction, double g_before, double g_after) {
  const bool rising = g_before < 0.0 && g_after >= 0.0;
  const bool falling = g_before > 0.0 && g_after <= 0.0;
  return direction > 0 ? rising : direction < 0 ? falling : rising || falling;
}

// The root of phi on [a, b] where phi(a), phi(b) are a crossing in `direction`: the
// Illinois variant of regula falsi (Dowell & Jarratt, BIT 11, 1971), superlinear on the
// smooth phi that an element polynomial gives, with a bisection step whenever the bracket
// does not shrink by half (so at most about 2 x 64 evaluations on a double interval).
// Written here because the runtime depends on Eigen only (Boost.Math's toms748 would do).
// Returns the point on the crossed side of the final bracket (g >= 0 for rising), at most
// 4 ulps of t (or of 1) from the other side.
template <class Phi>
double locate_crossing(Phi&& phi, double a, double b, double phi_a, double phi_b, int direction) {
  const double width_tol = 4.0 * std::numeric_limits<double>::epsilon() * std::fmax(1.0, std::fmax(std::fabs(a), std::fabs(b)));
  // Which side a value belongs to: "after" means the crossing has happened.
  const bool rising = direction > 0 || (direction == 0 && phi_a < 0.0);
  auto after = [&](double v) { return rising ? v >= 0.0 : v <= 0.0; };
  int kept = 0;  // which end was kept in the last step: -1 a, +1 b (Illinois halves its value)
  for (int it = 0; it < 200 && b - a > width_tol; ++it) {
    const double width = b - a;
    double c = a - phi_a * (b - a) / (phi_b - phi_a);
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    double phi_c = phi(c);
    if (!std::isfinite(phi_c)) return b;
    if (after(phi_c)) {
      b = c;
      phi_b = phi_c;
      if (kept == -1) phi_a *= 0.5;
      kept = -1;
    } else {
      a = c;
      phi_a = phi_c;
      if (kept == +1) phi_b *= 0.5;
      kept = +1;
    }
    if (b - a > 0.5 * width) {  // slow: bisect once
      const double m = 0.5 * (a + b);
      if (m <= a || m >= b) break;
      const double phi_m = phi(m);
      if (!std::isfinite(phi_m)) return b;
      if (after(phi_m)) {
        b = m;
        phi_b = phi_m;
      } else {
        a = m;
        phi_a = phi_m;
      }
      kept = 0;
    }
  }
  return b;
}

// One located event: which ([events] order), when, and the state there (the element
// polynomial's value).
template <int NState>
struct event_hit {
  int event = 0;
  double t = 0.0;
  Eigen::Matrix<double, NState, 1> z;
};

// Finds the events of Scheme along the steps of a cg_stepper<Scheme>.
template <class Scheme>
class event_detector {
  static_assert(has_events<Scheme>::value, "event_detector needs a header generated from a model with [events]");

 public:
  static constexpr int n_events = Scheme::n_events;
  static constexpr int n_state = Scheme::n_state;
  using state_type = Eigen::Matrix<double, n_state, 1>;
  using hit_type = event_hit<n_state>;

  explicit event_detector(const typename Scheme::parameters& P) : P_(P) {
    // The nodes in time order (the first, alpha = 0, is the previous element's end).
    for (int I = 0; I <= Scheme::k; ++I) order_[std::size_t(I)] = I;
    std::sort(order_.begin(), order_.end(),
              [](int a, int b) { return Scheme::nodes[std::size_t(a)] < Scheme::nodes[std::size_t(b)]; });
  }

  // The first node: g there is the reference for the first element's signs.
  void start(const state_type& z) {
    Scheme::events(P_, z.data(), g_.data());
    started_ = true;
    stopped_ = false;
  }

  // The events inside the stepper's last element (from last_start() to last_start() +
  // last_step()), in time order, each passed to on_hit(const hit_type&). Stops at the first
  // terminal one and returns false; true otherwise. The element's end is the new reference.
  template <class Stepper, class OnHit>
  bool after_step(const Stepper& stepper, OnHit&& on_hit) {
    const double t0 = stepper.last_start(), h = stepper.last_step();
    const auto& element = stepper.last_element();
    hits_.clear();
    std::array<double, n_events> g_before = g_, g_after{};
    double t_before = t0;
    for (std::size_t j = 1; j < order_.size(); ++j) {  // node 0 is the previous end, whose g we have
      const int I = order_[j];
      const double t_after = t0 + Scheme::nodes[std::size_t(I)] * h;
      const state_type z_I = element.col(I);
      Scheme::events(P_, z_I.data(), g_after.data());
      for (int e = 0; e < n_events; ++e) {
        const int direction = Scheme::event_directions[std::size_t(e)];
        if (!crosses(direction, g_before[std::size_t(e)], g_after[std::size_t(e)])) continue;
        auto phi = [&](double t) {
          std::array<double, n_events> g{};
          const state_type z = stepper.value_at(t);
          Scheme::events(P_, z.data(), g.data());
          return g[std::size_t(e)];
        };
        const double t_hit = locate_crossing(phi, t_before, t_after, g_before[std::size_t(e)],
                                             g_after[std::size_t(e)], direction);
        hits_.push_back({e, t_hit, stepper.value_at(t_hit)});
      }
      g_before = g_after;
      t_before = t_after;
    }
    g_ = g_after;
    // In place (not stable_sort: its temporary buffer ignores the alignment Eigen's
    // fixed-size state needs); equal times keep the [events] order.
    std::sort(hits_.begin(), hits_.end(),
              [](const hit_type& a, const hit_type& b) { return a.t < b.t || (a.t == b.t && a.event < b.event); });
    for (const auto& hit : hits_) {
      on_hit(static_cast<const hit_type&>(hit));
      if (Scheme::event_terminal[std::size_t(hit.event)]) {
        stopped_ = true;
        terminal_ = hit;
        return false;
      }
    }
    return true;
  }

  bool started() const { return started_; }
  // A terminal event ended the run; terminal_hit() is that event (t and state).
  bool stopped() const { return stopped_; }
  const hit_type& terminal_hit() const { return terminal_; }

 private:
  typename Scheme::parameters P_;
  std::array<int, Scheme::k + 1> order_{};  // node indices by time
  std::array<double, n_events> g_{};
  std::vector<hit_type> hits_;
  hit_type terminal_{};
  bool started_ = false, stopped_ = false;
};

// An observer for the integrate functions (integrate.hpp, integrate_adaptive.hpp,
// integrate_reversible.hpp): at the first node it starts the detector, after every step it
// reports that element's events to on_hit, then passes the node to `observer`. At a
// terminal event the observer sees the event's time and state instead of the node, and the
// loop stops there (it returns false). on_hit and observer passed as lvalues are held by
// reference (an energy monitor keeps its state), rvalues by value.
template <class Scheme, class Stepper, class OnHit, class Observer>
class event_observer {
 public:
  event_observer(event_detector<Scheme>& detector, const Stepper& stepper, OnHit on_hit, Observer observer)
      : detector_(detector), stepper_(stepper), on_hit_(std::forward<OnHit>(on_hit)),
        observer_(std::forward<Observer>(observer)) {}

  template <class State>
  bool operator()(const State& z, double t) {
    if (!detector_.started()) {
      detector_.start(z);
    } else if (!detector_.after_step(stepper_, on_hit_)) {
      const auto& hit = detector_.terminal_hit();
      observer_(static_cast<const State&>(hit.z), hit.t);
      return false;
    }
    observer_(z, t);
    return true;
  }

 private:
  event_detector<Scheme>& detector_;
  const Stepper& stepper_;
  OnHit on_hit_;
  Observer observer_;
};

template <class Scheme, class Stepper, class OnHit, class Observer>
event_observer<Scheme, Stepper, OnHit, Observer> observe_events(event_detector<Scheme>& detector,
                                                                const Stepper& stepper, OnHit&& on_hit,
                                                                Observer&& observer) {
  return {detector, stepper, std::forward<OnHit>(on_hit), std::forward<Observer>(observer)};
}

}  // namespace tfem
