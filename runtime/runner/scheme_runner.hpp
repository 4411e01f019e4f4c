// The boundary between the two halves of the program `tfem run` builds for a scheme:
//   - the prebuilt runner library (runner_main.cpp: command line, step sequences, CSV,
//     progress, summary.json), compiled once with tfem;
//   - the per-scheme translation unit (scheme_main.cpp + scheme_adapter.hpp): the
//     generated header and the stepper loop, compiled per scheme.
// Only this header is shared, so the per-scheme compile never parses CLI11 or
// nlohmann/json (they were about 7 of the 16 s a small runner took to compile).
#pragma once
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <tfem/integrate.hpp>
#include <tfem/integrate_adaptive.hpp>

namespace tfem::runner {

// What the runner library needs to know about the compiled scheme.
struct scheme_description {
  std::string model_name, quadrature_name, form;
  int k = 0;
  std::vector<std::string> state_names, invariant_names;
  std::vector<std::string> parameter_names;  // the model file's [parameters], in order
  std::vector<double> parameter_defaults;    // their values in the model file
  bool supports_extended_refinement = false;
  bool has_time_scale = false;  // [step_control] time_scale: reversible step control possible
  std::vector<std::string> event_names;  // [events], in order; empty: none
  std::vector<bool> event_terminal;
};

// One run: a uniform step h from t0 to T (integrate_const), the given nodes, step size
// control from a first step h (integrate_adaptive), or the reversible control from a
// first step h (integrate_reversible).
struct run_request {
  double t0 = 0.0, T = 0.0, h = 0.0;
  const std::vector<double>* nodes = nullptr;  // not null: integrate_times over these
  bool adaptive = false;                       // integrate_adaptive with these:
  step_tolerances tolerances;
  step_size_control control;                   // with reversible: h_min only
  bool reversible = false;
  newton_options options;
  integrate_options retry;
  bool extended_refinement = true;
  std::vector<double> parameters;       // one per parameter_names entry
  std::vector<double> initial_state;    // empty: the model's [initial] at these parameters
  // > 0: the sink receives the state at t0, t0 + dt_out, ... (from each element's
  // polynomial (43), not from extra steps) and at the last node, instead of every node.
  double dt_out = 0.0;
};

// What a run produced; the energy figures are those of energy_monitor (observers.hpp).
struct run_outcome {
  integrate_result result;
  std::vector<double> initial_state;    // z at t0, as used
  double H0 = 0.0, H_final = 0.0, max_abs_dH = 0.0, e_H = 0.0;
  std::vector<double> max_abs_dI;       // order of invariant_names
  double wall_seconds = 0.0;            // the stepping loop, observers included
  std::vector<std::size_t> event_counts;  // order of event_names
  int stopped_by_event = -1;            // >= 0: this terminal event ended the run
  double t_end = NAN;                   // where the run ended (the terminal event's time)
};

// Receives every time node: t, the state (n_state values), H and the invariants.
class node_sink {
 public:
  virtual ~node_sink() = default;
  virtual void operator()(double t, const double* z, double H, const double* invariants) = 0;
  // An event located on the element polynomial (tfem/events.hpp): its index in
  // event_names, its time and the state there. Called before the node that ends its element.
  virtual void event(int /*index*/, double /*t*/, const double* /*z*/) {}
};

// The compiled scheme, seen through virtual calls (one per time node: negligible against
// a step's implicit solve).
class scheme_runner {
 public:
  virtual ~scheme_runner() = default;
  virtual const scheme_description& describe() const = 0;
  virtual bool supports(iteration_kind iteration) const = 0;
  // z at t0 from the model's [initial] with the given parameters.
  virtual std::vector<double> initial_state(const std::vector<double>& parameters) const = 0;
  virtual run_outcome run(const run_request& request, node_sink& sink) const = 0;
};

// The runner's main(): parses argv (the options of `tfem run` that reach the runner),
// runs, writes trajectory.csv and summary.json. Defined in the runner library.
int main(int argc, char** argv, const scheme_runner& scheme);

}  // namespace tfem::runner
