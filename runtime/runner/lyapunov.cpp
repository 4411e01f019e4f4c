// Benettin's finite-time Lyapunov indicator over the compiled scheme (lyapunov.hpp).
#include "lyapunov.hpp"

#include <algorithm>

#include "runner_text.hpp"

namespace tfem::runner {

void reference_recorder::operator()(double t, const double* z, double, const double*) {
  std::copy(z, z + last_.size(), last_.begin());
  t_last_ = t;
  ++nodes_;
  if (!(tau_ > 0)) return;
  if (keep_times_) times_.push_back(t);
  // A node within rounding of t0 + j tau ends segment j (uniform steps with tau a multiple
  // of h end every segment on a node, not one step later).
  const double tol = 1e-12 * std::fmax(1.0, std::fabs(t));
  if (boundaries_.empty() || t >= t0_ + double(segment_ + 1) * tau_ - tol) {
    boundaries_.push_back({nodes_ - 1, t, last_});
    while (t0_ + double(segment_ + 1) * tau_ - tol <= t) ++segment_;
  }
}

namespace {

// The neighbour's sink: its state at the last node.
class last_state_sink final : public node_sink {
 public:
  explicit last_state_sink(std::size_t n) : z_(n, NAN) {}
  void operator()(double, const double* z, double, const double*) override { std::copy(z, z + z_.size(), z_.begin()); }
  const std::vector<double>& z() const { return z_; }

 private:
  std::vector<double> z_;
};

}  // namespace

lyapunov_result finite_time_lyapunov(const scheme_runner& scheme, const run_request& reference,
                                     const run_outcome& outcome, const reference_recorder& recorded,
                                     const lyapunov_settings& settings) {
  lyapunov_result out;
  std::vector<reference_recorder::boundary> ends = recorded.boundaries();
  if (ends.empty()) return out;
  const std::size_t last_node = recorded.nodes() - 1;
  // The last node always ends a (possibly shorter) segment, unless the run did not reach it
  // as a node: a failed step, or a terminal event (its state is the element polynomial's).
  const bool complete = outcome.result.ok() && outcome.stopped_by_event < 0;
  if (complete && ends.back().node != last_node)
    ends.push_back({last_node, recorded.last_time(), recorded.last_state()});
  if (!complete && ends.size() > 1 && ends.back().node == last_node) ends.pop_back();

  const std::size_t n = recorded.last_state().size();
  std::vector<double> direction(n, 1.0 / std::sqrt(double(n)));  // any unit vector would do
  run_request request = reference;
  request.adaptive = false;
  request.reversible = false;
  request.dt_out = 0.0;
  const bool uniform = uniform_steps(reference);
  std::vector<double> nodes;
  double sum = 0.0, covered = 0.0;
  for (std::size_t j = 0; j + 1 < ends.size(); ++j) {
    request.t0 = ends[j].t;
    request.T = ends[j + 1].t;
    // Uniform steps: the neighbour steps with the same h from node to node (integrate_const
    // counts the whole steps in the segment); only each segment's last step is T - t,
    // h up to the rounding of t. Else (step size control, given nodes): the nodes
    // themselves, whose differences are the reference's steps up to that rounding.
    request.nodes = nullptr;
    if (!uniform) {
      const auto& times = recorded.times();
      nodes.assign(times.begin() + std::ptrdiff_t(ends[j].node), times.begin() + std::ptrdiff_t(ends[j + 1].node) + 1);
      request.nodes = &nodes;
    }
    request.initial_state = ends[j].z;
    for (std::size_t i = 0; i < n; ++i) request.initial_state[i] += settings.d0 * direction[i];
    last_state_sink neighbour(n);
    const run_outcome o = scheme.run(request, neighbour);
    if (!o.result.ok()) {
      out.failure = "Lyapunov neighbour from t = " + text_g(request.t0) + ": " + o.result.message();
      return out;
    }
    if (o.stopped_by_event >= 0) break;
    double d = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      direction[i] = neighbour.z()[i] - ends[j + 1].z[i];
      d += direction[i] * direction[i];
    }
    d = std::sqrt(d);
    if (!(d > 0 && std::isfinite(d))) {
      out.failure = "Lyapunov neighbour: distance " + text_g(d) + " at t = " + text_g(request.T);
      return out;
    }
    for (double& x : direction) x /= d;
    sum += std::log(d / settings.d0);
    covered = request.T - ends.front().t;
  }
  if (covered > 0) out.ftli = sum / covered;
  return out;
}

}  // namespace tfem::runner
