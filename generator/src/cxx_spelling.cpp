#include <tfem/gen/cxx_spelling.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <stdexcept>

#include <tfem/gen/scheme.hpp>  // to_double

namespace tfem::gen {

using GiNaC::numeric;

std::string double_literal(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  std::string s = buf;
  // Fewest digits that still round-trip, for readability.
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, x);
    if (std::strtod(buf, nullptr) == x) { s = buf; break; }
  }
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string cxx_literal(const numeric& x) {
  if (!x.is_real()) throw std::logic_error("cxx_literal: complex number");
  const double limit = 9007199254740992.0;  // 2^53: integers below are exact doubles
  if (x.is_integer() && std::fabs(x.to_double()) < limit) {
    std::ostringstream os;
    os << x << ".0";
    return os.str();
  }
  if (x.is_rational()) {
    const numeric num = x.numer(), den = x.denom();
    if (std::fabs(num.to_double()) < limit && den.to_double() < limit) {
      // One IEEE division of two exact doubles is correctly rounded.
      std::ostringstream os;
      os << "(" << num << ".0 / " << den << ")";
      return os.str();
    }
  }
  return double_literal(to_double(x));
}

std::string cxx_operand_literal(const numeric& x) {
  return x.is_negative() ? "(-" + cxx_literal(-x) + ")" : cxx_literal(x);
}

std::string cxx_function(const std::string& ginac_name) {
  static const std::map<std::string, std::string> f = {
      {"sin", "std::sin"},   {"cos", "std::cos"},   {"tan", "std::tan"},   {"exp", "std::exp"},
      {"log", "std::log"},   {"sinh", "std::sinh"}, {"cosh", "std::cosh"}, {"tanh", "std::tanh"},
      {"asin", "std::asin"}, {"acos", "std::acos"}, {"atan", "std::atan"}};
  const auto it = f.find(ginac_name);
  return it == f.end() ? std::string() : it->second;
}

}  // namespace tfem::gen
