// Common subexpressions and C++ printing of GiNaC expressions, for the emitter: the
// outputs of one function go into one expression DAG (expression_dag.hpp), which is
// printed once all are in (cxx_printer.hpp).
#pragma once
#include <ginac/ginac.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <tfem/gen/cxx_printer.hpp>
#include <tfem/gen/cxx_spelling.hpp>
#include <tfem/gen/expression_dag.hpp>

namespace tfem::gen {

class cse_program {
 public:
  // symbol_name maps a GiNaC symbol to the C++ expression that holds it; it is also
  // the DAG's key of the symbol (deterministic, one per symbol).
  explicit cse_program(std::function<std::string(const GiNaC::symbol&)> symbol_name);
  // The printer refers to the DAG it prints.
  cse_program(const cse_program&) = delete;
  cse_program& operator=(const cse_program&) = delete;

  // Registers an output; returns its handle for output_code().
  int add_output(const GiNaC::ex& e);

  // The temporaries, one "const double t_N = ...;" per line, with `indent`
  // (numbered t_0, t_1, ... in order of definition).
  std::string temporaries(const std::string& indent, const std::string& type = "double") const;
  // The C++ expression of output `handle` (a temporary's name or inline code).
  std::string output_code(int handle) const;

  std::size_t node_count() const { return dag_.size(); }
  std::size_t temporary_count() const { return printer().temporary_count(); }

 private:
  // Printed as the DAG is when first asked, again after an output is added.
  const cxx_printer& printer() const;

  std::function<std::string(const GiNaC::symbol&)> symbol_name_;
  expression_dag dag_;
  mutable std::unique_ptr<cxx_printer> printer_;
};

}  // namespace tfem::gen
