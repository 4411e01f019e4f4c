#include <tfem/gen/cse.hpp>

#include <cln/integer.h>
#include <cln/rational.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include <tfem/gen/scheme.hpp>  // to_double

namespace tfem::gen {

using GiNaC::ex;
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

namespace {

const std::map<std::string, std::string>& cxx_functions() {
  static const std::map<std::string, std::string> f = {
      {"sin", "std::sin"},   {"cos", "std::cos"},   {"tan", "std::tan"},   {"exp", "std::exp"},
      {"log", "std::log"},   {"sinh", "std::sinh"}, {"cosh", "std::cosh"}, {"tanh", "std::tanh"},
      {"asin", "std::asin"}, {"acos", "std::acos"}, {"atan", "std::atan"}};
  return f;
}

}  // namespace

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

cse_program::cse_program(std::function<std::string(const GiNaC::symbol&)> symbol_name)
    : symbol_name_(std::move(symbol_name)) {}

int cse_program::intern(const ex& e, node n) {
  auto it = by_ex_.find(e);
  if (it != by_ex_.end()) return it->second;
  const int id = add_node(std::move(n));
  by_ex_.emplace(e, id);
  return id;
}

// Adds a node unless one with the same structural key exists: GiNaC may give
// one value different forms (e.g. a - b and -(b - a)) from run to run, and both
// must become the same node.
int cse_program::add_node(node n) {
  canonicalise(n);
  std::size_t negated = 0;
  for (const term& t : n.terms) negated += t.negate;
  const bool flip = n.k == kind::add && !n.terms.empty() &&
                    (2 * negated > n.terms.size() || (2 * negated == n.terms.size() && n.terms.front().negate));
  if (flip) {
    // Canonical sign: at most half the terms negated, the leading one positive on a tie;
    // -(...) otherwise.
    for (term& t : n.terms) t.negate = !t.negate;
    canonicalise(n);
    node neg;
    neg.k = kind::scale;
    neg.negative = true;
    neg.args = {add_node(std::move(n))};
    return add_node(std::move(neg));
  }
  auto it = by_canon_.find(n.canon);
  if (it != by_canon_.end()) return it->second;
  nodes_.push_back(std::move(n));
  const int id = static_cast<int>(nodes_.size()) - 1;
  by_canon_.emplace(nodes_[id].canon, id);
  return id;
}

// If `id` is a pure negation -(x), returns x and toggles `negative`.
int cse_program::strip_negation(int id, bool& negative) const {
  const node& n = nodes_[id];
  if (n.k == kind::scale && n.negative && n.coeff.empty()) {
    negative = !negative;
    return n.args[0];
  }
  return id;
}

int cse_program::synthetic(const std::string& key, node n) {
  auto it = by_key_.find(key);
  if (it != by_key_.end()) return it->second;
  const int id = add_node(std::move(n));
  by_key_.emplace(key, id);
  return id;
}

// base^n by repeated squaring, sharing the intermediate powers.
int cse_program::power_node(int base, long n) {
  if (n == 1) return base;
  node nd;
  std::string key;
  if (n % 2 == 0) {
    const int half = power_node(base, n / 2);
    nd.k = kind::sq;
    nd.args = {half};
    key = "sq:" + std::to_string(half);
  } else {
    const int rest = power_node(base, n - 1);
    nd.k = kind::mulpair;
    nd.args = {rest, base};
    key = "mp:" + std::to_string(rest) + ":" + std::to_string(base);
  }
  return synthetic(key, nd);
}

int cse_program::visit(const ex& e) {
  if (auto it = by_ex_.find(e); it != by_ex_.end()) return it->second;
  node n;
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    n.k = kind::leaf;
    n.text = symbol_name_(GiNaC::ex_to<GiNaC::symbol>(e));
    return intern(e, n);
  }
  if (GiNaC::is_a<GiNaC::numeric>(e)) {
    n.k = kind::leaf;
    const numeric& x = GiNaC::ex_to<numeric>(e);
    n.text = x.is_negative() ? "(-" + cxx_literal(-x) + ")" : cxx_literal(x);
    return intern(e, n);
  }
  if (GiNaC::is_a<GiNaC::constant>(e)) {
    n.k = kind::leaf;
    n.text = cxx_literal(GiNaC::ex_to<numeric>(GiNaC::evalf(e)));
    return intern(e, n);
  }
  if (GiNaC::is_a<GiNaC::add>(e)) {
    n.k = kind::add;
    for (std::size_t i = 0; i < e.nops(); ++i) {
      const ex t = e.op(i);
      bool neg = false;
      ex body = t;
      if (GiNaC::is_a<GiNaC::numeric>(t) && GiNaC::ex_to<numeric>(t).is_negative()) {
        neg = true;
        body = -t;
      } else if (GiNaC::is_a<GiNaC::mul>(t)) {
        const ex c = t.op(t.nops() - 1);
        if (GiNaC::is_a<GiNaC::numeric>(c) && GiNaC::ex_to<numeric>(c).is_negative()) {
          neg = true;
          body = -t;
        }
      }
      bool inner_neg = false;
      const int id = strip_negation(visit(body), inner_neg);
      n.terms.push_back({id, neg != inner_neg});
    }
    return intern(e, n);
  }
  if (GiNaC::is_a<GiNaC::mul>(e) || GiNaC::is_a<GiNaC::power>(e)) {
    std::vector<ex> factors;
    if (GiNaC::is_a<GiNaC::mul>(e))
      for (std::size_t i = 0; i < e.nops(); ++i) factors.push_back(e.op(i));
    else
      factors.push_back(e);
    // A lone power with a positive exponent is not a product: handle it here.
    if (factors.size() == 1 && GiNaC::is_a<GiNaC::power>(e)) {
      const ex base = e.op(0), expo = e.op(1);
      if (GiNaC::is_a<GiNaC::numeric>(expo)) {
        const numeric x = GiNaC::ex_to<numeric>(expo);
        if (x.is_positive() && x.is_integer()) {
          // (-b)^n = b^n for even n and -(b^n) for odd n: keeps one form of each power.
          bool neg = false;
          const int b = strip_negation(visit(base), neg);
          int id = power_node(b, x.to_long());
          if (neg && x.to_long() % 2 == 1) {
            node ng;
            ng.k = kind::scale;
            ng.negative = true;
            ng.args = {id};
            id = add_node(std::move(ng));
          }
          by_ex_.emplace(e, id);
          return id;
        }
        if (x.is_positive() && x.is_rational() && x.denom() == 2) {
          const int b = visit(base);
          node s;
          s.k = kind::sqrt;
          s.args = {b};
          const int r = synthetic("sqrt:" + std::to_string(b), s);
          const int id = power_node(r, x.numer().to_long());
          by_ex_.emplace(e, id);
          return id;
        }
        if (x.is_positive()) {
          const int b = visit(base);
          node p;
          p.k = kind::pow_real;
          p.args = {b};
          p.exponent = to_double(x);
          return intern(e, p);
        }
      } else {
        const int b = visit(base), c = visit(expo);
        node p;
        p.k = kind::pow_real;
        p.args = {b, c};
        return intern(e, p);
      }
    }
    // c * rest with a numeric c != 1: share `rest` with its other multiples
    // (e.g. x*y and -2*x*y), then scale.
    if (GiNaC::is_a<GiNaC::mul>(e)) {
      const ex c = e.op(e.nops() - 1);
      if (GiNaC::is_a<GiNaC::numeric>(c) && !c.is_equal(1)) {
        bool inner_neg = false;
        const int rest = strip_negation(visit(e / c), inner_neg);
        node sc;
        sc.k = kind::scale;
        numeric cv = GiNaC::ex_to<numeric>(c);
        sc.negative = cv.is_negative() != inner_neg;
        if (cv.is_negative()) cv = -cv;
        if (cv != 1) sc.coeff = cxx_literal(cv);
        sc.args = {rest};
        // (-1) * (-x) is x itself: an identity scale would print as (x), and GiNaC gives
        // some sums this form in some runs only (the header text then varied from run to
        // run, and with it the runner cache's key).
        if (sc.coeff.empty() && !sc.negative) {
          by_ex_.emplace(e, rest);
          return rest;
        }
        if (sc.coeff.empty() || !sc.negative) return intern(e, sc);
        // -(c x) as a negation of the positive multiple, so that sums can absorb the sign.
        sc.negative = false;
        node ng;
        ng.k = kind::scale;
        ng.negative = true;
        ng.args = {add_node(std::move(sc))};
        return intern(e, ng);
      }
    }
    n.k = kind::mul;
    for (const ex& f : factors) {
      if (GiNaC::is_a<GiNaC::numeric>(f)) {
        numeric c = GiNaC::ex_to<numeric>(f);
        if (c.is_negative()) { n.negative = true; c = -c; }
        if (c != 1) n.coeff = cxx_literal(c);
        continue;
      }
      if (GiNaC::is_a<GiNaC::power>(f) && GiNaC::is_a<GiNaC::numeric>(f.op(1)) &&
          GiNaC::ex_to<numeric>(f.op(1)).is_negative()) {
        bool neg = false;
        const int id = strip_negation(visit(GiNaC::pow(f.op(0), -f.op(1))), neg);
        n.negative = n.negative != neg;
        n.den.push_back(id);
        continue;
      }
      bool neg = false;
      const int id = strip_negation(visit(f), neg);
      n.negative = n.negative != neg;
      n.terms.push_back({id, false});
    }
    // Signs are pulled out of products: -(a b), never (-a) b.
    const bool negative = n.negative;
    n.negative = false;
    if (!negative) return intern(e, n);
    const int body = add_node(std::move(n));
    node neg;
    neg.k = kind::scale;
    neg.negative = true;
    neg.args = {body};
    return intern(e, neg);
  }
  if (GiNaC::is_a<GiNaC::function>(e)) {
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    auto f = cxx_functions().find(name);
    if (f == cxx_functions().end() || e.nops() != 1)
      throw std::invalid_argument("function '" + name + "' has no C++ counterpart");
    n.k = kind::func;
    n.text = f->second;
    const int a = visit(e.op(0));
    n.args = {a};
    return intern(e, n);
  }
  throw std::invalid_argument("cannot emit expression");
}

namespace {
// A child's key inside its parent's: short keys verbatim (readable order),
// long ones by a stable hash (bounded size).
std::string key_of(const std::string& canon) {
  if (canon.size() <= 80) return canon;
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : canon) { h ^= c; h *= 1099511628211ull; }
  char buf[24];
  std::snprintf(buf, sizeof buf, "#%016llx", static_cast<unsigned long long>(h));
  return buf;
}
}  // namespace

void cse_program::canonicalise(node& n) {
  auto by_key = [this](int a, int b) { return key_of(nodes_[a].canon) < key_of(nodes_[b].canon); };
  // By key, then sign (the sign of the sum is normalised in add_node).
  std::sort(n.terms.begin(), n.terms.end(), [&](const term& a, const term& b) {
    const std::string ka = key_of(nodes_[a.node].canon), kb = key_of(nodes_[b.node].canon);
    if (ka != kb) return ka < kb;
    return !a.negate && b.negate;
  });
  std::sort(n.den.begin(), n.den.end(), by_key);
  std::string c = std::to_string(static_cast<int>(n.k)) + "(" + n.text + n.coeff + (n.negative ? "-" : "");
  for (const term& t : n.terms) c += (t.negate ? "-" : "+") + key_of(nodes_[t.node].canon) + ",";
  c += "/";
  for (int d : n.den) c += key_of(nodes_[d].canon) + ",";
  c += "|";
  for (int a : n.args) c += key_of(nodes_[a].canon) + ",";
  if (n.k == kind::pow_real) c += std::to_string(n.exponent);
  // Leaves first ('!' sorts before the digits that start other keys): "x - 3.0 * y".
  n.canon = n.k == kind::leaf ? "!" + n.text : c + ")";
}

std::vector<int> cse_program::children(int id) const {
  const node& n = nodes_[id];
  std::vector<int> c;
  for (const term& t : n.terms) c.push_back(t.node);
  c.insert(c.end(), n.den.begin(), n.den.end());
  c.insert(c.end(), n.args.begin(), n.args.end());
  return c;
}

int cse_program::add_output(const ex& e) {
  const int id = visit(e);
  outputs_.push_back(id);
  named_ = false;
  counted_ = false;
  return static_cast<int>(outputs_.size()) - 1;
}

bool cse_program::is_temporary(int id) const {
  ensure_counted();
  return nodes_[id].k != kind::leaf && uses_[id] > 1;
}

// How often each node's code would appear in the printed outputs: once per
// reference from a distinct reachable parent (twice from a square), once per output.
void cse_program::ensure_counted() const {
  if (counted_) return;
  uses_.assign(nodes_.size(), 0);
  std::vector<char> seen(nodes_.size(), 0);
  std::function<void(int)> walk = [&](int id) {
    if (seen[id]) return;
    seen[id] = 1;
    for (int c : children(id)) {
      uses_[c] += nodes_[id].k == kind::sq ? 2 : 1;
      walk(c);
    }
  };
  for (int o : outputs_) {
    uses_[o]++;
    walk(o);
  }
  counted_ = true;
}

std::size_t cse_program::temporary_count() const {
  std::size_t c = 0;
  for (std::size_t i = 0; i < nodes_.size(); ++i) c += is_temporary(static_cast<int>(i));
  return c;
}

std::string cse_program::code(int id) const {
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

std::string cse_program::render(int id) const {
  const node& n = nodes_[id];
  switch (n.k) {
    case kind::leaf: return n.text;
    case kind::add: {
      std::string s;
      for (const term& t : n.terms) {
        std::string c = code(t.node);
        if (s.empty()) s = t.negate ? "-" + after_minus(c) : c;
        else s += (t.negate ? " - " + after_minus(c) : " + " + c);
      }
      return s;
    }
    case kind::mul: {
      std::string num;
      if (!n.coeff.empty()) num = n.coeff;
      for (const term& t : n.terms) num += (num.empty() ? "" : " * ") + atomic(code(t.node));
      if (num.empty()) num = "1.0";
      std::string s = num;
      if (!n.den.empty()) {
        std::string den;
        for (int d : n.den) den += (den.empty() ? "" : " * ") + atomic(code(d));
        s = (n.terms.size() + !n.coeff.empty() > 1 ? "(" + num + ")" : num) + " / " +
            (n.den.size() > 1 ? "(" + den + ")" : den);
      }
      return n.negative ? "-" + atomic(s) : s;
    }
    case kind::scale: {
      const std::string a = atomic(code(n.args[0]));
      const std::string s = n.coeff.empty() ? a : n.coeff + " * " + a;
      return n.negative ? "-" + (n.coeff.empty() ? a : "(" + s + ")") : s;
    }
    case kind::sq: {
      const std::string a = atomic(code(n.args[0]));
      return a + " * " + a;
    }
    case kind::mulpair: return atomic(code(n.args[0])) + " * " + atomic(code(n.args[1]));
    case kind::sqrt: return "std::sqrt(" + code(n.args[0]) + ")";
    case kind::pow_real:
      if (n.args.size() == 2) return "std::pow(" + code(n.args[0]) + ", " + code(n.args[1]) + ")";
      return "std::pow(" + code(n.args[0]) + ", " + double_literal(n.exponent) + ")";
    case kind::func: return n.text + "(" + code(n.args[0]) + ")";
  }
  return "";
}

void cse_program::ensure_named() const {
  if (named_) return;
  names_.clear();
  temp_order_.clear();
  std::vector<char> seen(nodes_.size(), 0);
  // Post-order from the outputs: a temporary is named after everything it uses.
  std::function<void(int)> walk = [&](int id) {
    if (seen[id]) return;
    seen[id] = 1;
    for (int c : children(id)) walk(c);
    if (is_temporary(id)) {
      names_[id] = "t_" + std::to_string(temp_order_.size());
      temp_order_.push_back(id);
    }
  };
  for (int o : outputs_) walk(o);
  named_ = true;
}

std::string cse_program::temporaries(const std::string& indent, const std::string& type) const {
  ensure_named();
  std::string out;
  for (int id : temp_order_) out += indent + "const " + type + " " + names_.at(id) + " = " + render(id) + ";\n";
  return out;
}

std::string cse_program::output_code(int handle) const {
  ensure_named();
  return code(outputs_.at(handle));
}

}  // namespace tfem::gen
