// The expression DAG of the common-subexpression pass (GiNaC has none; cf. heyoka's
// decomposition): every distinct subexpression of all roots becomes one node, whatever
// form GiNaC gave it. Numbers stay exact (GiNaC::numeric) until they are printed
// (cxx_printer.hpp). Integer powers are already products by repeated squaring here
// (square and times nodes), x^(m/2) a power of sqrt(x), so that the intermediate powers
// are shared like any other node.
#pragma once
#include <ginac/ginac.h>

#include <functional>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace tfem::gen {

enum class dag_op {
  symbol,  // a GiNaC symbol
  number,  // a number (GiNaC constants such as Pi as their 80-digit value)
  add,     // sum of signed terms
  mul,     // product of factors over a product of denominator factors, times |coefficient|
  scale,   // +-|coefficient| * args[0]
  square,  // args[0]^2
  times,   // args[0] * args[1] (the odd steps of repeated squaring)
  sqrt,    // sqrt(args[0])
  pow,     // args[0]^exponent, or args[0]^args[1]
  call,    // function(args[0])
};

struct dag_term {
  int node;
  bool negate;
};

struct dag_node {
  dag_op op;
  GiNaC::ex symbol;                   // symbol (an ex: a default GiNaC::symbol would be a
                                      // new symbol, and take a serial number)
  GiNaC::numeric value = 1;           // number: the value; mul, scale: the coefficient's
                                      // magnitude (1: none); pow: the exponent (0 if args[1])
  bool negative = false;              // scale: the sign
  std::vector<dag_term> terms;        // add
  std::vector<int> factors, den;      // mul
  std::vector<int> args;              // scale, square, times, sqrt, pow, call
  std::string function;               // call: the GiNaC function's name
  std::string key;                    // canonical structural key (see expression_dag.cpp)
};

class expression_dag {
 public:
  // symbol_key: a deterministic key of each symbol, distinct for distinct symbols (the
  // emitter passes the symbol's C++ name). It orders operands, so it must not depend
  // on addresses.
  explicit expression_dag(std::function<std::string(const GiNaC::symbol&)> symbol_key);

  // Adds e's subexpressions and registers its node as a root; returns the node.
  // Throws std::invalid_argument for a function without a C++ counterpart.
  int add_root(const GiNaC::ex& e);

  const std::vector<int>& roots() const { return roots_; }
  const dag_node& node(int id) const { return nodes_.at(id); }
  std::size_t size() const { return nodes_.size(); }
  // The operands of a node, in order (terms, factors, denominators, args).
  std::vector<int> children(int id) const;
  // How often each node is used by the nodes reachable from the roots (once per
  // reference, twice by a square), plus once per root it is; 0 if unreachable.
  std::vector<int> use_counts() const;

 private:
  int visit(const GiNaC::ex& e);
  int visit_power(const GiNaC::ex& e);
  int visit_mul(const GiNaC::ex& e);
  int power_node(int base, long n);  // base^n, n >= 1
  int negation(int id);              // -(node id)
  int synthetic(dag_op op, int a, int b, dag_node n);
  int intern(const GiNaC::ex& e, dag_node n);
  int add_node(dag_node n);
  int strip_negation(int id, bool& negative) const;
  void canonicalise(dag_node& n) const;

  std::function<std::string(const GiNaC::symbol&)> symbol_key_;
  std::vector<dag_node> nodes_;
  std::vector<int> roots_;
  std::map<GiNaC::ex, int, GiNaC::ex_is_less> by_ex_;
  std::map<std::tuple<dag_op, int, int>, int> by_operands_;  // square, times, sqrt
  std::map<std::string, int> by_key_;
};

}  // namespace tfem::gen
