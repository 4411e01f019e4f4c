// C++ code of an expression DAG (expression_dag.hpp): a node used more than once is
// computed once into `const double t_N`, a node used once is printed inline. Integer
// powers print as the DAG's products (never pow(x, 2)), x^(m/2) through std::sqrt, and
// numbers losslessly (cxx_spelling.hpp).
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <tfem/gen/expression_dag.hpp>

namespace tfem::gen {

class cxx_printer {
 public:
  // symbol_name maps a GiNaC symbol to the C++ expression that holds it. The printer
  // reads the DAG as it is now: a root added later is not printed.
  cxx_printer(const expression_dag& dag, std::function<std::string(const GiNaC::symbol&)> symbol_name);

  // The temporaries, one "const double t_N = ...;" per line, with `indent`
  // (numbered t_0, t_1, ... in order of definition).
  std::string temporaries(const std::string& indent, const std::string& type = "double") const;
  // The C++ expression of a node: a temporary's name or inline code.
  std::string code(int id) const;
  std::size_t temporary_count() const { return order_.size(); }

 private:
  bool is_temporary(int id) const;
  std::string render(int id) const;  // the defining expression

  const expression_dag& dag_;
  std::function<std::string(const GiNaC::symbol&)> symbol_name_;
  std::vector<int> uses_;
  std::vector<int> order_;             // the temporaries, in order of definition
  std::map<int, std::string> names_;   // temporaries, by node id
};

}  // namespace tfem::gen
