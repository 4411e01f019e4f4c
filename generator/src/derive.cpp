#include <tfem/gen/derive.hpp>

#include <tfem/gen/difference.hpp>

#include <Eigen/Dense>
#include <cctype>
#include <cstdio>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

namespace tfem::gen {
namespace {

using GiNaC::ex;

// The functions the expression syntax allows (docs/model-format.md); each has a
// C++ counterpart in the emitter.
const std::set<std::string>& allowed_functions() {
  static const std::set<std::string> f = {"sin",  "cos",  "tan",  "exp",  "log", "sinh",
                                          "cosh", "tanh", "asin", "acos", "atan"};
  return f;
}

// GiNaC's parser is recursive descent: each '(' and each unary sign (which parses the rest
// of its parenthesised group) costs stack frames, and 10^4 of them overflowed the stack
// (bad_input/deep_nesting_*). Reject deeper nesting, counted conservatively, before parsing.
constexpr int max_expression_nesting = 200;

int expression_nesting(const std::string& text) {
  std::vector<int> unary{0};  // unary signs seen in each open group
  int depth = 1, deepest = 1;
  bool operand_expected = true;  // a sign here is unary
  for (const char c : text) {
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') continue;
    if (c == '(') {
      unary.push_back(0);
      ++depth;
      operand_expected = true;
    } else if (c == ')') {
      if (unary.size() > 1) {
        depth -= 1 + unary.back();
        unary.pop_back();
      }
      operand_expected = false;
    } else if ((c == '+' || c == '-') && operand_expected) {
      ++unary.back();
      ++depth;
    } else {
      operand_expected = c == '+' || c == '-' || c == '*' || c == '/' || c == '^' || c == ',';
    }
    deepest = std::max(deepest, depth);
  }
  return deepest;
}

bool has_empty_parentheses(const std::string& text) {
  char previous = ' ';
  for (const char c : text) {
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') continue;
    if (previous == '(' && c == ')') return true;
    previous = c;
  }
  return false;
}

// The first place where an expression cannot be read, found before GiNaC (whose parser
// reports every error at line 0, column 0): a character the syntax has no use for, a ')'
// with no '(' before it, or a '(' never closed. Empty if there is none of these.
std::string syntax_problem(const std::string& text) {
  static const std::string allowed = "+-*/^().,_ \t\r\n";
  std::vector<std::size_t> open;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const std::string column = "column " + std::to_string(i + 1);
    if (!std::isalnum(static_cast<unsigned char>(c)) && allowed.find(c) == std::string::npos)
      return std::string("'") + c + "' at " + column + " is not part of the expression syntax (+ - * / ^, parentheses, numbers, names)";
    if (c == '(') open.push_back(i);
    if (c == ')') {
      if (open.empty()) return "')' at " + column + " closes no '('";
      open.pop_back();
    }
  }
  if (!open.empty()) return "'(' at column " + std::to_string(open.back() + 1) + " is never closed";
  // A binary operator needs an operand on each side: not at the start, not after another
  // operator or '(', not at the end or before ')'. (+ and - may also be signs.)
  auto binary = [](char c) { return c == '*' || c == '/' || c == '^'; };
  auto any_operator = [](char c) { return c == '+' || c == '-' || c == '*' || c == '/' || c == '^'; };
  char previous = '(';  // the start behaves like an opening parenthesis
  std::size_t previous_at = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') continue;
    const std::string column = "column " + std::to_string(i + 1);
    if (binary(c) && (any_operator(previous) || previous == '(') && !(c == '*' && previous == '*'))
      return std::string("'") + c + "' at " + column + " has no operand before it";
    if (c == ')' && any_operator(previous))
      return std::string("'") + previous + "' at column " + std::to_string(previous_at + 1) + " has no operand after it";
    previous = c;
    previous_at = i;
  }
  if (any_operator(previous))
    return std::string("'") + previous + "' at column " + std::to_string(previous_at + 1) + " has no operand after it";
  return {};
}

class expression_reader {
 public:
  expression_reader(const model& m, GiNaC::symtab table) : m_(m), table_(std::move(table)) {}

  // Parses `text` (at `key` in the model file); only names in `allowed` may appear.
  ex parse(const std::string& text, const std::string& key, const std::set<std::string>& allowed,
           const std::string& allowed_what) const {
    GiNaC::symtab t;
    for (const auto& kv : table_)
      if (allowed.count(kv.first) || kv.first == "pi") t.insert(kv);
    // GiNaC 1.8 builds cos() with no argument and then crashes evaluating it (found by
    // fuzz/fuzz_model.cpp; bad_input/fuzz_empty_function_call). No expression has "()".
    if (const std::string problem = syntax_problem(text); !problem.empty())
      throw input_error(m_.file, key, "cannot parse expression '" + text + "': " + problem);
    if (has_empty_parentheses(text))
      throw input_error(m_.file, key, "empty parentheses '()': every function takes one argument");
    if (expression_nesting(text) > max_expression_nesting)
      throw input_error(m_.file, key, "expression nested too deeply (parentheses and signs, at most " +
                                          std::to_string(max_expression_nesting) + " levels)");
    ex e;
    try {
      GiNaC::parser reader(t, true);
      e = reader(text);
    } catch (const std::exception& err) {
      // Strict parsing failed: find out whether an unknown name is the reason.
      try {
        GiNaC::parser loose(t, false);
        loose(text);
        for (const auto& kv : loose.get_syms())
          if (!t.count(kv.first)) {
            std::string why = table_.count(kv.first)
                                  ? "'" + kv.first + "' may not appear here (only " + allowed_what + ")"
                                  : "unknown name '" + kv.first + "' (not a declared coordinate, momentum or parameter" +
                                        (table_.count(kv.first + "0") ? "; the array parameter " + kv.first + " is " +
                                                                            kv.first + "0, " + kv.first + "1, ...)"
                                                                      : std::string(")"));
            throw input_error(m_.file, key, why);
          }
      } catch (const input_error&) {
        throw;
      } catch (const std::exception&) {
      }
      std::string why = err.what();
      why = why.substr(0, why.find('\n'));
      if (why.rfind("GiNaC: ", 0) == 0) why = why.substr(7);
      // GiNaC 1.8 reports every position as line 0, column 0: say nothing rather than that.
      for (const std::string noise : {" at line 0, column 0", " at line 0 column 0"})
        if (const auto at = why.find(noise); at != std::string::npos) why.erase(at, noise.size());
      if (const auto star = text.find("**"); star != std::string::npos)
        why += "; '**' at column " + std::to_string(star + 1) + ": write powers with ^ (p^2), not **";
      throw input_error(m_.file, key, "cannot parse expression '" + text + "': " + why);
    }
    check(e, key);
    return e;
  }

  // The checks of parse(), for an expression derived from the one at `key`: derivatives
  // can bring in what the text did not have, e.g. d/dq (-1)^q = I*pi*(-1)^q, which the
  // emitter rejected with "cxx_literal: complex number" and no file or key.
  void check_derived(const ex& e, const std::string& key) const { check(e, key, " in its derivatives"); }

 private:
  void check(const ex& e, const std::string& key, const char* where = "") const {
    if (GiNaC::is_a<GiNaC::function>(e)) {
      const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
      if (!allowed_functions().count(name) && name != "sqrt")
        throw input_error(m_.file, key, "function '" + name + "' is not supported (allowed: sin cos tan exp log sqrt sinh cosh tanh asin acos atan)" + where);
    } else if (GiNaC::is_a<GiNaC::numeric>(e)) {
      const GiNaC::numeric& x = GiNaC::ex_to<GiNaC::numeric>(e);
      if (!x.is_real()) throw input_error(m_.file, key, std::string("complex numbers are not supported") + where);
      // 1e400 became `inf` in the generated C++, which then did not compile.
      if (!std::isfinite(x.to_double()))
        throw input_error(m_.file, key, "the number " + number_text(x) + " is out of the range of a double" + where);
    } else if (GiNaC::is_a<GiNaC::constant>(e)) {
      if (!e.is_equal(GiNaC::Pi))
        throw input_error(m_.file, key, std::string("the only constant allowed is pi") + where);
    } else if (!GiNaC::is_a<GiNaC::symbol>(e) && !GiNaC::is_a<GiNaC::add>(e) &&
               !GiNaC::is_a<GiNaC::mul>(e) && !GiNaC::is_a<GiNaC::power>(e)) {
      throw input_error(m_.file, key, std::string("unsupported construct in expression") + where);
    }
    for (std::size_t i = 0; i < e.nops(); ++i) check(e.op(i), key, where);
  }

  static std::string number_text(const GiNaC::numeric& x) {
    std::ostringstream os;
    os << x;
    std::string s = os.str();
    return s.size() > 40 ? s.substr(0, 20) + "..." : s;
  }

  const model& m_;
  GiNaC::symtab table_;
};

ex_vector diff_all(const ex& f, const std::vector<GiNaC::symbol>& by) {
  ex_vector out;
  for (const auto& s : by) out.push_back(f.diff(s));
  return out;
}

// Differentiation can fail where parsing did not: d/dq 0^q = 0^q*log(0) threw
// "power::eval(): division by zero" past derive() with no file or key. Runs `f` and
// turns such GiNaC errors into input_error at `key`.
template <class F>
void differentiating(const model& m, const std::string& key, F f) {
  try {
    f();
  } catch (const input_error&) {
    throw;
  } catch (const std::exception& e) {
    std::string why = e.what();
    why = why.substr(0, why.find('\n'));
    throw input_error(m.file, key, "cannot differentiate the expression: " + why);
  }
}

}  // namespace

bool all_zero(const ex_matrix& m) {
  for (const auto& row : m)
    for (const auto& e : row)
      if (!e.is_zero()) return false;
  return true;
}

namespace {
// M(q_0) with the model file's parameters must be positive definite (T = p^T M^-1 p / 2):
// said here, naming the key, instead of after the compile as a fault of the first step.
// Sylvester's criterion on the leading principal minors, evaluated in double.
void check_mass_matrix_at_start(const model& m, const derived_model& d) {
  GiNaC::exmap at_start;
  for (std::size_t i = 0; i < d.params.size(); ++i) at_start[d.params[i]] = GiNaC::numeric(m.parameters[i].value);
  for (std::size_t i = 0; i < d.n; ++i) at_start[d.q[i]] = d.initial[i].subs(at_start);
  Eigen::MatrixXd M(d.n, d.n);
  for (std::size_t i = 0; i < d.n; ++i)
    for (std::size_t j = 0; j < d.n; ++j) {
      const ex v = GiNaC::evalf(d.M[i][j].subs(at_start));
      if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_real())
        throw input_error(m.file, "[natural] mass_matrix[" + std::to_string(i) + "][" + std::to_string(j) + "]",
                          "not a real number at the initial state");
      M(Eigen::Index(i), Eigen::Index(j)) = GiNaC::ex_to<GiNaC::numeric>(v).to_double();
    }
  const bool constant = [&] {
    for (const auto& row : d.M)
      for (const auto& e : row)
        for (const auto& q : d.q)
          if (e.has(q)) return false;
    return true;
  }();
  for (Eigen::Index r = 1; r <= M.rows(); ++r) {
    const double minor = M.topLeftCorner(r, r).determinant();
    if (!(minor > 0)) {
      char value[32];
      std::snprintf(value, sizeof value, "%.3g", minor);
      throw input_error(m.file, "[natural] mass_matrix",
                        std::string("not positive definite ") + (constant ? "(it is constant)" : "at the initial state") +
                            " with the model's parameters: its leading minor of order " + std::to_string(r) + " is " +
                            value + "; the kinetic energy p^T M^-1 p / 2 needs M positive definite");
    }
  }
}

// H = 1/2 p' K p + V(q) with K constant (it may hold parameters) is a natural system with the
// constant mass matrix M = K^-1: recognised here so that a Hamiltonian model file gets the
// q-only (eliminated) form and its fixed point, as a [natural] one does (GNI_IRK2 runs the
// pendulum this way). Structural checks only (is_zero, has): no expand() of large H. K^-1 is
// taken symbolically for a diagonal K of any size and a full one with n <= 3 (the size the
// closed-form inverses elsewhere stop at); otherwise the model stays in the full form.
void recognise_constant_mass(const model& m, derived_model& d) {
  const std::size_t n = d.n;
  auto has_state = [&d](const ex& e) {
    for (const auto& s : d.q)
      if (e.has(s)) return true;
    for (const auto& s : d.p)
      if (e.has(s)) return true;
    return false;
  };
  bool diagonal = true;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (!d.hess[i][n + j].is_zero()) return;  // dH/dp depends on q
      const ex& K = d.hess[n + i][n + j];
      if (has_state(K)) return;  // not quadratic in p
      if (i != j && !K.is_zero()) diagonal = false;
    }
  if (!diagonal && n > 3) return;
  // The eliminated form needs M positive definite (its fixed point and Newton divide by M);
  // an indefinite K (a negative mass, a Hamiltonian of a rotating frame) stays in the full form.
  GiNaC::exmap at_model;
  for (std::size_t i = 0; i < d.params.size(); ++i) at_model[d.params[i]] = GiNaC::numeric(m.parameters[i].value);
  Eigen::MatrixXd Kd(n, n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const ex v = GiNaC::evalf(d.hess[n + i][n + j].subs(at_model));
      if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_real()) return;
      Kd(Eigen::Index(i), Eigen::Index(j)) = GiNaC::ex_to<GiNaC::numeric>(v).to_double();
    }
  if (Kd.llt().info() != Eigen::Success) return;
  // dH/dp = K p exactly: no term linear in p (its value at p = 0 vanishes).
  GiNaC::exmap p_zero;
  for (const auto& s : d.p) p_zero[s] = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!d.grad[n + i].subs(p_zero).normal().is_zero()) return;
  ex_matrix M(n, ex_vector(n, ex(0)));
  if (diagonal) {
    for (std::size_t i = 0; i < n; ++i) {
      if (d.hess[n + i][n + i].is_zero()) return;
      M[i][i] = (1 / d.hess[n + i][n + i]).normal();
    }
  } else {
    GiNaC::matrix K(static_cast<unsigned>(n), static_cast<unsigned>(n));
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j < n; ++j) K(i, j) = d.hess[n + i][n + j];
    GiNaC::matrix Ki;
    try {
      Ki = K.inverse();
    } catch (const std::exception&) {
      return;  // singular: the full form reports it when it runs
    }
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j < n; ++j) M[i][j] = Ki(i, j).normal();
  }
  d.M = M;
  d.dM.assign(n, ex_matrix(n, ex_vector(n, ex(0))));
  d.V = d.H.subs(p_zero);
  d.dV.assign(d.grad.begin(), d.grad.begin() + static_cast<std::ptrdiff_t>(n));
  d.d2V.clear();
  for (std::size_t i = 0; i < n; ++i) d.d2V.emplace_back(d.hess[i].begin(), d.hess[i].begin() + static_cast<std::ptrdiff_t>(n));
  d.constant_mass_from_hamiltonian = true;
}
}  // namespace

derived_model derive(const model& m) {
  derived_model d;
  d.source = m;
  d.n = m.ndof();
  GiNaC::symtab table;
  table["pi"] = GiNaC::Pi;
  std::set<std::string> qs, ps, pars;
  for (const auto& s : m.q_names) { d.q.emplace_back(s); table[s] = d.q.back(); qs.insert(s); }
  for (const auto& s : m.p_names) { d.p.emplace_back(s); table[s] = d.p.back(); ps.insert(s); }
  for (const auto& par : m.parameters) {
    d.params.emplace_back(par.name);
    table[par.name] = d.params.back();
    pars.insert(par.name);
  }
  expression_reader reader(m, table);
  std::set<std::string> all = qs;
  all.insert(ps.begin(), ps.end());
  all.insert(pars.begin(), pars.end());
  std::set<std::string> q_and_pars = qs;
  q_and_pars.insert(pars.begin(), pars.end());

  std::vector<GiNaC::symbol> z = d.q;
  z.insert(z.end(), d.p.begin(), d.p.end());

  if (!d.natural()) {
    d.H = reader.parse(m.hamiltonian, "hamiltonian", all, "coordinates, momenta and parameters");
    bool has_p = false;
    for (const auto& s : d.p) has_p = has_p || d.H.has(s);
    if (!has_p)
      throw input_error(m.file, "hamiltonian", "H does not depend on any momentum, so dq/dt = dH/dp = 0; this is not a Hamiltonian system in q and p");
    differentiating(m, "hamiltonian", [&] {
      d.grad = diff_all(d.H, z);
      for (const auto& g : d.grad) d.hess.push_back(diff_all(g, z));
      for (const auto& row : d.hess)
        for (const auto& e : row) reader.check_derived(e, "hamiltonian");
      for (const auto& e : d.grad) reader.check_derived(e, "hamiltonian");
    });
    recognise_constant_mass(m, d);
  } else {
    const std::string why = "coordinates and parameters: M(q) and V(q) do not depend on the momenta";
    for (std::size_t i = 0; i < d.n; ++i) {
      ex_vector row;
      for (std::size_t j = 0; j < d.n; ++j) {
        const std::string key = "[natural] mass_matrix[" + std::to_string(i) + "][" + std::to_string(j) + "]";
        row.push_back(reader.parse(m.mass_matrix[i][j], key, q_and_pars, why));
      }
      d.M.push_back(row);
    }
    // The plain difference first: expand() of equal entries such as (q1+q2)^100000 would take forever.
    for (std::size_t i = 0; i < d.n; ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (!(d.M[i][j] - d.M[j][i]).is_zero() && !(d.M[i][j] - d.M[j][i]).expand().is_zero())
          throw input_error(m.file, "[natural] mass_matrix[" + std::to_string(i) + "][" + std::to_string(j) + "]",
                            "the mass matrix must be symmetric, but this entry differs from [" +
                                std::to_string(j) + "][" + std::to_string(i) + "]");
    d.V = reader.parse(m.potential, "[natural] potential", q_and_pars, why);
    differentiating(m, "[natural] mass_matrix", [&] {
      for (std::size_t i = 0; i < d.n; ++i) {
        ex_matrix dMi(d.n, ex_vector(d.n));
        for (std::size_t r = 0; r < d.n; ++r)
          for (std::size_t c = 0; c < d.n; ++c) dMi[r][c] = d.M[r][c].diff(d.q[i]);
        d.dM.push_back(dMi);
      }
      d.d2M.assign(d.n, std::vector<ex_matrix>(d.n));
      for (std::size_t i = 0; i < d.n; ++i)
        for (std::size_t j = 0; j < d.n; ++j) {
          ex_matrix m2(d.n, ex_vector(d.n));
          for (std::size_t r = 0; r < d.n; ++r)
            for (std::size_t c = 0; c < d.n; ++c) m2[r][c] = d.dM[i][r][c].diff(d.q[j]);
          d.d2M[i][j] = m2;
        }
      for (const auto& dMi : d.dM)
        for (const auto& row : dMi)
          for (const auto& e : row) reader.check_derived(e, "[natural] mass_matrix");
      for (const auto& d2Mi : d.d2M)
        for (const auto& m2 : d2Mi)
          for (const auto& row : m2)
            for (const auto& e : row) reader.check_derived(e, "[natural] mass_matrix");
    });
    differentiating(m, "[natural] potential", [&] {
      d.dV = diff_all(d.V, d.q);
      for (const auto& g : d.dV) d.d2V.push_back(diff_all(g, d.q));
      for (const auto& row : d.d2V)
        for (const auto& e : row) reader.check_derived(e, "[natural] potential");
      for (const auto& e : d.dV) reader.check_derived(e, "[natural] potential");
    });
  }

  // Differences for the round-off of (26) and (47); a function without a rule leaves the
  // runtime's quadrature guard in place, so this never rejects a model.
  for (const auto& s : z) d.dz.push_back(GiNaC::symbol("d_" + s.get_name() + "_"));
  auto take = [&d, &z](const ex& e) -> ex {
    if (!d.difference_missing.empty()) return 0;
    const difference_result r = difference(e, z, d.dz);
    if (!r.value) d.difference_missing = "no difference rule for " + r.missing;
    return r.value ? *r.value : ex(0);
  };
  if (!d.natural()) {
    d.H_difference = take(d.H);
  } else {
    d.V_difference = take(d.V);
    for (const auto& row : d.M) {
      ex_vector r;
      for (const auto& e : row) r.push_back(take(e));
      d.M_difference.push_back(r);
    }
  }

  for (std::size_t i = 0; i < m.invariants.size(); ++i)
    d.invariants.push_back(reader.parse(m.invariants[i].text, "[invariants] " + m.invariants[i].name, all,
                                        "coordinates, momenta and parameters"));
  for (const auto& e : m.events)
    d.events.push_back(reader.parse(e.text, "[events] " + e.name, all, "coordinates, momenta and parameters"));
  if (!m.time_scale.empty()) {
    const std::string key = "[step_control] time_scale";
    d.time_scale = reader.parse(m.time_scale, key, all, "coordinates, momenta and parameters");
    differentiating(m, key, [&] {
      d.time_scale_gradient = diff_all(d.time_scale, z);
      for (const auto& e : d.time_scale_gradient) reader.check_derived(e, key);
    });
  }
  const std::string init_why = "parameters and pi: initial values are numbers";
  for (std::size_t i = 0; i < d.n; ++i)
    d.initial.push_back(reader.parse(m.initial_q[i], "[initial] q[" + std::to_string(i) + "]", pars, init_why));
  for (std::size_t i = 0; i < d.n; ++i)
    d.initial.push_back(reader.parse(m.initial_p[i], "[initial] p[" + std::to_string(i) + "]", pars, init_why));
  if (d.natural()) check_mass_matrix_at_start(m, d);
  return d;
}

}  // namespace tfem::gen
