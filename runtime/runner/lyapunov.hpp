// A finite-time Lyapunov indicator by Benettin's method with a renormalised neighbour
// (G. Benettin, L. Galgani, A. Giorgilli, J.-M. Strelcyn, Meccanica 15 (1980) 9-20):
// the reference run is cut into segments of length tau at its own time nodes; a neighbour
// starts each segment at distance d0 from the reference, is stepped over the same nodes,
// and its distance d at the segment's end gives log(d / d0); the neighbour of the next
// segment starts d0 away along the direction it ended in. The indicator is
//   FTLI = sum over segments of log(d / d0), divided by the time they cover.
// The same nodes for both trajectories matter: two step sequences would differ by their
// discretisation errors, far above d0 = 1e-8 with step size control.
#pragma once
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "scheme_runner.hpp"

namespace tfem::runner {

struct lyapunov_settings {
  double tau = 0.0;  // segment length; 0: no indicator
  double d0 = 1e-8;  // the neighbour's distance (Euclidean, in z = (q, p)) at each segment's start
};

// Uniform steps h (integrate_const): a neighbour steps with the same h between the segment
// ends; otherwise over the reference's own nodes, which the recorder then keeps.
inline bool uniform_steps(const run_request& r) { return !r.adaptive && !r.reversible && !r.nodes; }

// The reference run's sink: its final state always; with tau > 0 also the segment ends,
// the first node at or after t0 + j tau (j = 1, 2, ...), with their state; and with
// keep_times every node's time (for neighbours that step over the reference's own nodes:
// 8 bytes a node; uniform steps need only the segment ends).
class reference_recorder final : public node_sink {
 public:
  reference_recorder(double t0, double tau, bool keep_times, std::size_t n_state)
      : t0_(t0), tau_(tau), keep_times_(keep_times), last_(n_state, NAN) {}
  void operator()(double t, const double* z, double H, const double* invariants) override;
  const std::vector<double>& last_state() const { return last_; }
  double last_time() const { return t_last_; }
  std::size_t nodes() const { return nodes_; }  // calls so far (the nodes, and a terminal event's point)

  struct boundary {
    std::size_t node;  // index in the calls
    double t;
    std::vector<double> z;
  };
  const std::vector<boundary>& boundaries() const { return boundaries_; }  // the first node is one
  const std::vector<double>& times() const { return times_; }              // with keep_times

 private:
  double t0_, tau_;
  bool keep_times_;
  std::size_t segment_ = 0;  // index j of the last boundary recorded
  std::size_t nodes_ = 0;
  double t_last_ = NAN;
  std::vector<double> last_, times_;
  std::vector<boundary> boundaries_;
};

struct lyapunov_result {
  double ftli = NAN;
  std::string failure;  // empty: ftli is the indicator
};

// The neighbour runs for the recorded reference (`reference` is the request it ran with,
// `outcome` what it gave). A segment the reference did not complete (a failed step, a
// terminal event) is left out; so is any after a neighbour stopped by a terminal event.
lyapunov_result finite_time_lyapunov(const scheme_runner& scheme, const run_request& reference,
                                     const run_outcome& outcome, const reference_recorder& recorded,
                                     const lyapunov_settings& settings);

}  // namespace tfem::runner
