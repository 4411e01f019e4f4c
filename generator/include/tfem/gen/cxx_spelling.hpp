// How numbers and functions are spelled in C++: lossless literals and the <cmath>
// counterparts of GiNaC's functions. Shared by the printer (cxx_printer.hpp) and the
// expression DAG's canonical keys (expression_dag.hpp), which order operands by these
// spellings.
#pragma once
#include <ginac/ginac.h>

#include <string>

namespace tfem::gen {

// Lossless C++ literal of an exact or float number: integers and small
// rationals as exact IEEE operations ("2.0", "(1.0 / 3)"), other values as the
// correctly rounded double in %.17g.
std::string cxx_literal(const GiNaC::numeric& x);
// cxx_literal as an operand: a negative number is parenthesised, "(-2.0)".
std::string cxx_operand_literal(const GiNaC::numeric& x);
// The shortest %.*g text of x that reads back as x (with ".0" if it looks like an integer).
std::string double_literal(double x);

// The C++ function of a one-argument GiNaC function ("sin" -> "std::sin"), or "" if
// there is none.
std::string cxx_function(const std::string& ginac_name);

}  // namespace tfem::gen
