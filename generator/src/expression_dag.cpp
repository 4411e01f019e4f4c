#include <tfem/gen/expression_dag.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <stdexcept>

#include <tfem/gen/cxx_spelling.hpp>
#include <tfem/gen/scheme.hpp>  // to_double

namespace tfem::gen {

using GiNaC::ex;
using GiNaC::numeric;

expression_dag::expression_dag(std::function<std::string(const GiNaC::symbol&)> symbol_key)
    : symbol_key_(std::move(symbol_key)) {}

int expression_dag::add_root(const ex& e) {
  const int id = visit(e);
  roots_.push_back(id);
  return id;
}

int expression_dag::intern(const ex& e, dag_node n) {
  auto it = by_ex_.find(e);
  if (it != by_ex_.end()) return it->second;
  const int id = add_node(std::move(n));
  by_ex_.emplace(e, id);
  return id;
}

// Adds a node unless one with the same canonical key exists: GiNaC may give
// one value different forms (e.g. a - b and -(b - a)) from run to run, and both
// must become the same node.
int expression_dag::add_node(dag_node n) {
  canonicalise(n);
  std::size_t negated = 0;
  for (const dag_term& t : n.terms) negated += t.negate;
  const bool flip = n.op == dag_op::add && !n.terms.empty() &&
                    (2 * negated > n.terms.size() || (2 * negated == n.terms.size() && n.terms.front().negate));
  if (flip) {
    // Canonical sign: at most half the terms negated, the leading one positive on a tie;
    // -(...) otherwise.
    for (dag_term& t : n.terms) t.negate = !t.negate;
    canonicalise(n);
    return negation(add_node(std::move(n)));
  }
  auto it = by_key_.find(n.key);
  if (it != by_key_.end()) return it->second;
  nodes_.push_back(std::move(n));
  const int id = static_cast<int>(nodes_.size()) - 1;
  by_key_.emplace(nodes_[id].key, id);
  return id;
}

int expression_dag::negation(int id) {
  dag_node ng;
  ng.op = dag_op::scale;
  ng.negative = true;
  ng.args = {id};
  return add_node(std::move(ng));
}

// If `id` is a pure negation -(x), returns x and toggles `negative`.
int expression_dag::strip_negation(int id, bool& negative) const {
  const dag_node& n = nodes_[id];
  if (n.op == dag_op::scale && n.negative && n.value == 1) {
    negative = !negative;
    return n.args[0];
  }
  return id;
}

// The nodes of repeated squaring and sqrt are found by their operands' ids, before
// their keys are compared.
int expression_dag::synthetic(dag_op op, int a, int b, dag_node n) {
  const auto k = std::make_tuple(op, a, b);
  auto it = by_operands_.find(k);
  if (it != by_operands_.end()) return it->second;
  const int id = add_node(std::move(n));
  by_operands_.emplace(k, id);
  return id;
}

// base^n by repeated squaring, sharing the intermediate powers.
int expression_dag::power_node(int base, long n) {
  if (n == 1) return base;
  dag_node nd;
  if (n % 2 == 0) {
    const int half = power_node(base, n / 2);
    nd.op = dag_op::square;
    nd.args = {half};
    return synthetic(dag_op::square, half, -1, nd);
  }
  const int rest = power_node(base, n - 1);
  nd.op = dag_op::times;
  nd.args = {rest, base};
  return synthetic(dag_op::times, rest, base, nd);
}

int expression_dag::visit(const ex& e) {
  if (auto it = by_ex_.find(e); it != by_ex_.end()) return it->second;
  dag_node n;
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    n.op = dag_op::symbol;
    n.symbol = e;
    return intern(e, n);
  }
  if (GiNaC::is_a<GiNaC::numeric>(e)) {
    n.op = dag_op::number;
    n.value = GiNaC::ex_to<numeric>(e);
    return intern(e, n);
  }
  if (GiNaC::is_a<GiNaC::constant>(e)) {
    n.op = dag_op::number;
    n.value = GiNaC::ex_to<numeric>(GiNaC::evalf(e));
    return intern(e, n);
  }
  if (GiNaC::is_a<GiNaC::add>(e)) {
    n.op = dag_op::add;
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
  if (GiNaC::is_a<GiNaC::power>(e)) return visit_power(e);
  if (GiNaC::is_a<GiNaC::mul>(e)) return visit_mul(e);
  if (GiNaC::is_a<GiNaC::function>(e)) {
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    if (cxx_function(name).empty() || e.nops() != 1)
      throw std::invalid_argument("function '" + name + "' has no C++ counterpart");
    n.op = dag_op::call;
    n.function = name;
    n.args = {visit(e.op(0))};
    return intern(e, n);
  }
  throw std::invalid_argument("cannot emit expression");
}

int expression_dag::visit_power(const ex& e) {
  const ex base = e.op(0), expo = e.op(1);
  dag_node p;
  p.op = dag_op::pow;
  if (!GiNaC::is_a<GiNaC::numeric>(expo)) {
    const int b = visit(base), c = visit(expo);
    p.args = {b, c};
    p.value = 0;
    return intern(e, p);
  }
  const numeric x = GiNaC::ex_to<numeric>(expo);
  // A negative exponent makes the power a denominator: a product.
  if (!x.is_positive()) return visit_mul(e);
  if (x.is_integer()) {
    // (-b)^n = b^n for even n and -(b^n) for odd n: keeps one form of each power.
    bool neg = false;
    const int b = strip_negation(visit(base), neg);
    int id = power_node(b, x.to_long());
    if (neg && x.to_long() % 2 == 1) id = negation(id);
    by_ex_.emplace(e, id);
    return id;
  }
  if (x.is_rational() && x.denom() == 2) {
    const int b = visit(base);
    dag_node s;
    s.op = dag_op::sqrt;
    s.args = {b};
    const int r = synthetic(dag_op::sqrt, b, -1, s);
    const int id = power_node(r, x.numer().to_long());
    by_ex_.emplace(e, id);
    return id;
  }
  p.args = {visit(base)};
  p.value = x;
  return intern(e, p);
}

// A product, or a lone power with a negative exponent (a product with one denominator).
int expression_dag::visit_mul(const ex& e) {
  // c * rest with a numeric c != 1: share `rest` with its other multiples
  // (e.g. x*y and -2*x*y), then scale.
  if (GiNaC::is_a<GiNaC::mul>(e)) {
    const ex c = e.op(e.nops() - 1);
    if (GiNaC::is_a<GiNaC::numeric>(c) && !c.is_equal(1)) {
      bool inner_neg = false;
      const int rest = strip_negation(visit(e / c), inner_neg);
      dag_node sc;
      sc.op = dag_op::scale;
      numeric cv = GiNaC::ex_to<numeric>(c);
      sc.negative = cv.is_negative() != inner_neg;
      if (cv.is_negative()) cv = -cv;
      sc.value = cv;
      sc.args = {rest};
      // (-1) * (-x) is x itself: an identity scale would print as (x), and GiNaC gives
      // some sums this form in some runs only (the header text then varied from run to
      // run, and with it the runner cache's key).
      if (sc.value == 1 && !sc.negative) {
        by_ex_.emplace(e, rest);
        return rest;
      }
      if (sc.value == 1 || !sc.negative) return intern(e, sc);
      // -(c x) as a negation of the positive multiple, so that sums can absorb the sign.
      sc.negative = false;
      dag_node ng;
      ng.op = dag_op::scale;
      ng.negative = true;
      ng.args = {add_node(std::move(sc))};
      return intern(e, ng);
    }
  }
  std::vector<ex> factors;
  if (GiNaC::is_a<GiNaC::mul>(e))
    for (std::size_t i = 0; i < e.nops(); ++i) factors.push_back(e.op(i));
  else
    factors.push_back(e);
  dag_node n;
  n.op = dag_op::mul;
  bool negative = false;
  for (const ex& f : factors) {
    if (GiNaC::is_a<GiNaC::numeric>(f)) {
      numeric c = GiNaC::ex_to<numeric>(f);
      if (c.is_negative()) { negative = true; c = -c; }
      n.value = c;
      continue;
    }
    if (GiNaC::is_a<GiNaC::power>(f) && GiNaC::is_a<GiNaC::numeric>(f.op(1)) &&
        GiNaC::ex_to<numeric>(f.op(1)).is_negative()) {
      bool neg = false;
      const int id = strip_negation(visit(GiNaC::pow(f.op(0), -f.op(1))), neg);
      negative = negative != neg;
      n.den.push_back(id);
      continue;
    }
    bool neg = false;
    const int id = strip_negation(visit(f), neg);
    negative = negative != neg;
    n.factors.push_back(id);
  }
  // Signs are pulled out of products: -(a b), never (-a) b.
  if (!negative) return intern(e, n);
  return intern(e, [&] {
    dag_node ng;
    ng.op = dag_op::scale;
    ng.negative = true;
    ng.args = {add_node(std::move(n))};
    return ng;
  }());
}

namespace {

// A child's key inside its parent's: short keys verbatim (readable order),
// long ones by a stable hash (bounded size).
std::string key_of(const std::string& key) {
  if (key.size() <= 80) return key;
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : key) { h ^= c; h *= 1099511628211ull; }
  char buf[24];
  std::snprintf(buf, sizeof buf, "#%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// The digit that starts an operation's key.
int op_digit(dag_op op) {
  switch (op) {
    case dag_op::symbol:
    case dag_op::number: return 0;
    case dag_op::add: return 1;
    case dag_op::mul: return 2;
    case dag_op::scale: return 3;
    case dag_op::square: return 4;
    case dag_op::times: return 5;
    case dag_op::sqrt: return 6;
    case dag_op::pow: return 7;
    case dag_op::call: return 8;
  }
  return 0;
}

}  // namespace

// GiNaC orders the operands of sums and products by hashes that depend on
// addresses (ASLR), so its order changes from run to run. Generated code must be
// byte-identical, so operands are sorted by a structural key of our own, and nodes
// with equal keys are one node.
//
// The key spells leaves, coefficients and functions as the printer does (numbers
// equal as doubles are one node). Its format fixes the order of the operands of
// every generated header: a change to it (the digits of op_digit included) reorders
// them, and the committed headers in generated/ change.
void expression_dag::canonicalise(dag_node& n) const {
  auto by_key = [this](int a, int b) { return key_of(nodes_[a].key) < key_of(nodes_[b].key); };
  // By key, then sign (the sign of the sum is normalised in add_node).
  std::sort(n.terms.begin(), n.terms.end(), [&](const dag_term& a, const dag_term& b) {
    const std::string ka = key_of(nodes_[a.node].key), kb = key_of(nodes_[b.node].key);
    if (ka != kb) return ka < kb;
    return !a.negate && b.negate;
  });
  std::sort(n.factors.begin(), n.factors.end(), by_key);
  std::sort(n.den.begin(), n.den.end(), by_key);
  // Leaves first ('!' sorts before the digits that start other keys): "x - 3.0 * y".
  if (n.op == dag_op::symbol) {
    n.key = "!" + symbol_key_(GiNaC::ex_to<GiNaC::symbol>(n.symbol));
    return;
  }
  if (n.op == dag_op::number) {
    n.key = "!" + cxx_operand_literal(n.value);
    return;
  }
  std::string c = std::to_string(op_digit(n.op)) + "(";
  if (n.op == dag_op::call) c += cxx_function(n.function);
  if ((n.op == dag_op::mul || n.op == dag_op::scale) && n.value != 1) c += cxx_literal(n.value);
  if (n.negative) c += "-";
  for (const dag_term& t : n.terms) c += (t.negate ? "-" : "+") + key_of(nodes_[t.node].key) + ",";
  for (int f : n.factors) c += "+" + key_of(nodes_[f].key) + ",";
  c += "/";
  for (int d : n.den) c += key_of(nodes_[d].key) + ",";
  c += "|";
  for (int a : n.args) c += key_of(nodes_[a].key) + ",";
  if (n.op == dag_op::pow) c += std::to_string(to_double(n.value));
  n.key = c + ")";
}

std::vector<int> expression_dag::children(int id) const {
  const dag_node& n = nodes_.at(id);
  std::vector<int> c;
  for (const dag_term& t : n.terms) c.push_back(t.node);
  c.insert(c.end(), n.factors.begin(), n.factors.end());
  c.insert(c.end(), n.den.begin(), n.den.end());
  c.insert(c.end(), n.args.begin(), n.args.end());
  return c;
}

std::vector<int> expression_dag::use_counts() const {
  std::vector<int> uses(nodes_.size(), 0);
  std::vector<char> seen(nodes_.size(), 0);
  std::function<void(int)> walk = [&](int id) {
    if (seen[id]) return;
    seen[id] = 1;
    for (int c : children(id)) {
      uses[c] += nodes_[id].op == dag_op::square ? 2 : 1;
      walk(c);
    }
  };
  for (int r : roots_) {
    uses[r]++;
    walk(r);
  }
  return uses;
}

}  // namespace tfem::gen
