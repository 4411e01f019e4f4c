#include <tfem/gen/cxx_printer.hpp>

#include <tfem/gen/cxx_spelling.hpp>
#include <tfem/gen/scheme.hpp>  // to_double

namespace tfem::gen {

cxx_printer::cxx_printer(const expression_dag& dag, std::function<std::string(const GiNaC::symbol&)> symbol_name)
    : dag_(dag), symbol_name_(std::move(symbol_name)), uses_(dag.use_counts()) {
  // Post-order from the roots: a temporary is named after everything it uses, and the
  // numbering depends on the DAG's structure only (the roots in order, each node's
  // operands in canonical order), never on GiNaC's.
  std::vector<char> seen(dag_.size(), 0);
  std::function<void(int)> walk = [&](int id) {
    if (seen[id]) return;
    seen[id] = 1;
    for (int c : dag_.children(id)) walk(c);
    if (is_temporary(id)) {
      names_[id] = "t_" + std::to_string(order_.size());
      order_.push_back(id);
    }
  };
  for (int r : dag_.roots()) walk(r);
}

bool cxx_printer::is_temporary(int id) const {
  const dag_op op = dag_.node(id).op;
  return op != dag_op::symbol && op != dag_op::number && uses_[id] > 1;
}

std::string cxx_printer::code(int id) const {
  if (!is_temporary(id)) return render(id);
  return names_.at(id);
}

namespace {
// Wraps code in parentheses unless it is an identifier, literal or call.
std::string atomic(const std::string& s) {
  int depth = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '(') ++depth;
    else if (c == ')') --depth;
    else if (depth == 0 && (c == ' ' || c == '+' || c == '*' || c == '/' || (c == '-' && i > 0)))
      return "(" + s + ")";
  }
  if (!s.empty() && s[0] == '-') return "(" + s + ")";
  return s;
}
// Wraps code in parentheses if it has a top-level + or - (for use after a minus sign).
std::string after_minus(const std::string& s) {
  int depth = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '(') ++depth;
    else if (c == ')') --depth;
    else if (depth == 0 && (c == '+' || c == '-') && i > 0 && s[i - 1] == ' ') return "(" + s + ")";
  }
  if (!s.empty() && s[0] == '-') return "(" + s + ")";
  return s;
}
}  // namespace

std::string cxx_printer::render(int id) const {
  const dag_node& n = dag_.node(id);
  // mul, scale: a coefficient of 1 is no coefficient.
  const auto coefficient = [&n] { return n.value == 1 ? std::string() : cxx_literal(n.value); };
  switch (n.op) {
    case dag_op::symbol: return symbol_name_(GiNaC::ex_to<GiNaC::symbol>(n.symbol));
    case dag_op::number: return cxx_operand_literal(n.value);
    case dag_op::add: {
      std::string s;
      for (const dag_term& t : n.terms) {
        std::string c = code(t.node);
        if (s.empty()) s = t.negate ? "-" + after_minus(c) : c;
        else s += (t.negate ? " - " + after_minus(c) : " + " + c);
      }
      return s;
    }
    case dag_op::mul: {
      const std::string coeff = coefficient();
      std::string num = coeff;
      for (int f : n.factors) num += (num.empty() ? "" : " * ") + atomic(code(f));
      if (num.empty()) num = "1.0";
      std::string s = num;
      if (!n.den.empty()) {
        std::string den;
        for (int d : n.den) den += (den.empty() ? "" : " * ") + atomic(code(d));
        s = (n.factors.size() + !coeff.empty() > 1 ? "(" + num + ")" : num) + " / " +
            (n.den.size() > 1 ? "(" + den + ")" : den);
      }
      return n.negative ? "-" + atomic(s) : s;
    }
    case dag_op::scale: {
      const std::string coeff = coefficient();
      const std::string a = atomic(code(n.args[0]));
      const std::string s = coeff.empty() ? a : coeff + " * " + a;
      return n.negative ? "-" + (coeff.empty() ? a : "(" + s + ")") : s;
    }
    case dag_op::square: {
      const std::string a = atomic(code(n.args[0]));
      return a + " * " + a;
    }
    case dag_op::times: return atomic(code(n.args[0])) + " * " + atomic(code(n.args[1]));
    case dag_op::sqrt: return "std::sqrt(" + code(n.args[0]) + ")";
    case dag_op::pow:
      if (n.args.size() == 2) return "std::pow(" + code(n.args[0]) + ", " + code(n.args[1]) + ")";
      return "std::pow(" + code(n.args[0]) + ", " + double_literal(to_double(n.value)) + ")";
    case dag_op::call: return cxx_function(n.function) + "(" + code(n.args[0]) + ")";
  }
  return "";
}

std::string cxx_printer::temporaries(const std::string& indent, const std::string& type) const {
  std::string out;
  for (int id : order_) out += indent + "const " + type + " " + names_.at(id) + " = " + render(id) + ";\n";
  return out;
}

}  // namespace tfem::gen
