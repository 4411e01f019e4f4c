// Stage 1 of the generator: read a model file (TOML, ../docs/model-format.md)
// into a validated, still textual description. Nothing symbolic happens here;
// every complaint names the file, the key and the reason.
#pragma once
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tfem::gen {

// Thrown for any bad input; what() is one line: "<file>: <key>: <reason>".
class input_error : public std::runtime_error {
 public:
  input_error(const std::string& file, const std::string& key, const std::string& reason)
      : std::runtime_error(file + ": " + (key.empty() ? "" : key + ": ") + reason) {}
};

struct named_expression {
  std::string name;
  std::string text;  // GiNaC parser syntax, validated later by derive()
};

struct parameter {
  std::string name;
  double value;
};

// Scene defaults for `tfem run`; each may be absent.
struct scene {
  std::optional<int> k;
  std::optional<std::string> quadrature;
  std::optional<double> h;
  std::optional<double> T;
};

enum class dynamics_form { hamiltonian, natural };

// Which sign changes of an event function g count: rising is g < 0 before and g >= 0
// after, falling the reverse, both either.
enum class event_direction { both, rising, falling };

// [events] name = "g" or name = { expression = "g", direction = "...", terminal = ... }:
// the times where g(q, p) changes sign, located on the element polynomial (43).
struct event_definition {
  std::string name;
  std::string text;  // g, GiNaC parser syntax
  event_direction direction = event_direction::both;
  bool terminal = false;  // the run stops at the first such event
};

struct model {
  std::string file;  // where it came from, for error messages and the banner
  std::string name;
  std::string title;
  std::vector<parameter> parameters;
  std::vector<std::string> q_names, p_names;
  dynamics_form form = dynamics_form::hamiltonian;
  std::string hamiltonian;                        // form == hamiltonian
  std::vector<std::vector<std::string>> mass_matrix;  // form == natural, n x n
  std::string potential;                          // form == natural
  std::vector<named_expression> invariants;
  std::vector<event_definition> events;  // sorted by name
  // [step_control] time_scale: sigma(q, p) > 0, the local time scale of the solution;
  // --step-control reversible takes steps proportional to it. Empty: none given.
  std::string time_scale;
  std::vector<std::string> initial_q, initial_p;  // expressions in parameters and pi
  scene defaults;

  std::size_t ndof() const { return q_names.size(); }
};

// Reads and validates the structure of a model file. Throws input_error.
model read_model_file(const std::string& path);
// Same, from TOML text (for tests and the fuzzer); `file` names it in errors.
model read_model_string(const std::string& toml_text, const std::string& file);

}  // namespace tfem::gen
