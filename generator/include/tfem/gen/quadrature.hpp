// Quadrature rules on [0, 1] for the time integrals of (15) and (45). A rule
// is kept exact (rationals and square roots) where closed forms are known
// (midpoint, trapezoidal, Gauss with N <= 3) and otherwise as floats of
// `digits` decimal digits, so that the emitted doubles are correctly rounded.
#pragma once
#include <ginac/ginac.h>

#include <string>
#include <vector>

namespace tfem::gen {

// The most Gauss points a scheme may use (check_scheme_request): beyond it the emitted
// code grows without use.
constexpr int max_gauss_points = 64;

enum class quadrature_kind { gauss, midpoint, trapezoidal, exact, discrete_gradient, equip };

struct quadrature_spec {
  quadrature_kind kind = quadrature_kind::gauss;
  int points = 1;  // for gauss; for discrete_gradient N of discrete-gradient:N, 0 for the default k
  std::string name() const;            // canonical name: "gauss:3", "midpoint", ...
  std::string identifier() const;      // for C++ names: "gauss_3", "midpoint", ...
};

// Parses "gauss:N", "midpoint", "trapezoidal", "exact", "discrete-gradient", "discrete-gradient:N",
// "equip".
// Throws std::invalid_argument with a message naming the accepted forms.
quadrature_spec parse_quadrature(const std::string& text);

struct quadrature_rule {
  quadrature_spec spec;
  std::vector<GiNaC::ex> nodes;    // xi_l in [0, 1]
  std::vector<GiNaC::ex> weights;  // w_l, summing to 1
  bool closed_form = false;        // nodes and weights exact, not floats
  int degree() const;              // polynomials up to this degree are integrated exactly
};

// Decimal digits carried by float nodes and weights (and GiNaC::Digits).
constexpr int quadrature_digits = 60;

// N-point Gauss-Legendre on [0, 1]; closed forms for N <= 3 unless
// force_float, otherwise Newton's method on P_N in CLN floats.
quadrature_rule gauss_legendre(int N, bool force_float = false);

// The rule for a standard quadrature spec (gauss, midpoint, trapezoidal).
quadrature_rule make_rule(const quadrature_spec& spec);

}  // namespace tfem::gen
