// Common subexpressions and C++ printing of GiNaC expressions.
//
// GiNaC has no CSE pass, so this is ours (cf. heyoka's decomposition): every
// distinct subexpression of all outputs becomes one node of a DAG; a node used
// more than once is computed once into `const double t_N`, a node used once is
// printed inline. Integer powers become products by repeated squaring (no
// pow(x, 2)), x^(m/2) goes through sqrt, and numbers are printed losslessly.
#pragma once
#include <ginac/ginac.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace tfem::gen {

// Lossless C++ literal of an exact or float number: integers and small
// rationals as exact IEEE operations ("2.0", "(1.0 / 3)"), other values as the
// correctly rounded double in %.17g.
std::string cxx_literal(const GiNaC::numeric& x);
// The shortest %.*g text of x that reads back as x (with ".0" if it looks like an integer).
std::string double_literal(double x);

class cse_program {
 public:
  // symbol_name maps a GiNaC symbol to the C++ expression that holds it.
  explicit cse_program(std::function<std::string(const GiNaC::symbol&)> symbol_name);

  // Registers an output; returns its handle for output_code().
  int add_output(const GiNaC::ex& e);

  // The temporaries, one "const double t_N = ...;" per line, with `indent`
  // (numbered t_0, t_1, ... in order of definition).
  std::string temporaries(const std::string& indent, const std::string& type = "double") const;
  // The C++ expression of output `handle` (a temporary's name or inline code).
  std::string output_code(int handle) const;

  std::size_t node_count() const { return nodes_.size(); }
  std::size_t temporary_count() const;

 private:
  enum class kind { leaf, add, mul, scale, sq, mulpair, sqrt, pow_real, func };
  struct term { int node; bool negate; };
  struct node {
    kind k;
    std::string text;              // leaf code, function name
    std::vector<term> terms;       // add: signed terms; mul: numerator factors
    std::vector<int> den;          // mul: denominator factors
    std::string coeff;             // mul: numeric coefficient, "" if 1
    bool negative = false;         // mul: overall sign
    std::vector<int> args;         // sq, mulpair, sqrt, pow_real, func
    double exponent = 0;           // pow_real
    std::string canon;             // deterministic structural key (see canonicalise)
  };

  int visit(const GiNaC::ex& e);
  int power_node(int base, long n);  // base^n, n >= 1
  int synthetic(const std::string& key, node n);
  int intern(const GiNaC::ex& e, node n);
  std::string code(int id) const;      // name if temporary, else inline
  std::string render(int id) const;    // the defining expression
  bool is_temporary(int id) const;

  std::function<std::string(const GiNaC::symbol&)> symbol_name_;
  std::vector<node> nodes_;
  std::map<GiNaC::ex, int, GiNaC::ex_is_less> by_ex_;
  std::map<std::string, int> by_key_;
  std::vector<int> outputs_;
  // GiNaC orders the operands of sums and products by hashes that depend on
  // addresses (ASLR), so its order changes from run to run. Generated code must be
  // byte-identical, so operands are sorted by a structural key of our own and
  // temporaries are numbered in a depth-first walk from the outputs.
  void canonicalise(node& n);
  int add_node(node n);
  int strip_negation(int id, bool& negative) const;
  void ensure_counted() const;
  std::map<std::string, int> by_canon_;
  mutable std::vector<int> uses_;
  mutable bool counted_ = false;
  std::vector<int> children(int id) const;
  void ensure_named() const;
  mutable std::vector<int> temp_order_;
  mutable std::map<int, std::string> names_;  // temporaries, by node id
  mutable bool named_ = false;
};

}  // namespace tfem::gen
