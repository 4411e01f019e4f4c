#include <tfem/gen/quadrature.hpp>

#include <cln/float.h>
#include <cln/real.h>

#include <cmath>
#include <stdexcept>

namespace tfem::gen {

using GiNaC::ex;
using GiNaC::numeric;

std::string quadrature_spec::name() const {
  switch (kind) {
    case quadrature_kind::gauss: return "gauss:" + std::to_string(points);
    case quadrature_kind::midpoint: return "midpoint";
    case quadrature_kind::trapezoidal: return "trapezoidal";
    case quadrature_kind::exact: return "exact";
    case quadrature_kind::discrete_gradient:
      return points == 0 ? "discrete-gradient" : "discrete-gradient:" + std::to_string(points);
    case quadrature_kind::equip: return "equip";
  }
  return "?";
}

std::string quadrature_spec::identifier() const {
  std::string s = name();
  for (char& c : s)
    if (c == ':' || c == '-') c = '_';
  return s;
}

quadrature_spec parse_quadrature(const std::string& text) {
  const std::string accepted = "expected gauss:N (N = 1.." + std::to_string(max_gauss_points) +
                               "), midpoint, trapezoidal, exact, discrete-gradient, discrete-gradient:N or equip";
  quadrature_spec s;
  if (text == "midpoint") s.kind = quadrature_kind::midpoint;
  else if (text == "trapezoidal") s.kind = quadrature_kind::trapezoidal;
  else if (text == "exact") s.kind = quadrature_kind::exact;
  else if (text == "equip") {
    s.kind = quadrature_kind::equip;
    s.points = 0;  // k Gauss points, k known only with the scheme (plan_scheme)
  }
  else if (text == "discrete-gradient") {
    s.kind = quadrature_kind::discrete_gradient;
    s.points = 0;  // k points, k known only with the scheme (plan_scheme)
  } else if (text.rfind("discrete-gradient:", 0) == 0) {
    const std::string n = text.substr(18);
    const std::string why = "'" + text +
                            "': the number of Gauss points of discrete-gradient:N must be a whole number from k to " +
                            std::to_string(max_gauss_points);
    if (n.empty() || n.size() > 4 || n.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument(why);
    s.kind = quadrature_kind::discrete_gradient;
    s.points = std::stoi(n);
    if (s.points < 1) throw std::invalid_argument(why);
    // N < k and N > max_gauss_points: check_scheme_request (pipeline.cpp), which knows k.
  }
  else if (text.rfind("gauss:", 0) == 0) {
    const std::string n = text.substr(6);
    if (n.empty() || n.size() > 4 || n.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument("'" + text + "': the number of Gauss points must be a whole number from 1 to " +
                                  std::to_string(max_gauss_points));
    s.kind = quadrature_kind::gauss;
    s.points = std::stoi(n);
    if (s.points < 1)
      throw std::invalid_argument("'" + text + "': the number of Gauss points must be a whole number from 1 to " +
                                  std::to_string(max_gauss_points));
    // More than max_gauss_points: check_scheme_request (pipeline.cpp) says so.
  } else {
    throw std::invalid_argument("'" + text + "': unknown quadrature; " + accepted);
  }
  return s;
}

int quadrature_rule::degree() const {
  switch (spec.kind) {
    case quadrature_kind::gauss: return 2 * spec.points - 1;
    case quadrature_kind::midpoint: return 1;
    case quadrature_kind::trapezoidal: return 1;
    default: return -1;
  }
}

namespace {

// P_N(x) and P_N'(x) by the three-term recurrence, in CLN floats.
void legendre(int N, const cln::cl_F& x, cln::cl_F& P, cln::cl_F& dP) {
  const cln::float_format_t fmt = cln::float_format(x);
  cln::cl_F p0 = cln::cl_float(1, fmt), p1 = x;
  for (int n = 2; n <= N; ++n) {
    cln::cl_F p2 = (cln::cl_float(2 * n - 1, fmt) * x * p1 - cln::cl_float(n - 1, fmt) * p0) /
                   cln::cl_float(n, fmt);
    p0 = p1;
    p1 = p2;
  }
  P = N == 0 ? cln::cl_float(1, fmt) : p1;
  // P_N' = N (x P_N - P_{N-1}) / (x^2 - 1)
  dP = cln::cl_float(N, fmt) * (x * P - p0) / (x * x - cln::cl_float(1, fmt));
}

}  // namespace

quadrature_rule gauss_legendre(int N, bool force_float) {
  quadrature_rule r;
  r.spec.kind = quadrature_kind::gauss;
  r.spec.points = N;
  const numeric half(1, 2);
  if (!force_float && N <= 3) {
    r.closed_form = true;
    if (N == 1) {
      r.nodes = {half};
      r.weights = {1};
    } else if (N == 2) {
      const ex s = GiNaC::sqrt(ex(3)) / 6;
      r.nodes = {half - s, half + s};
      r.weights = {half, half};
    } else {
      const ex s = GiNaC::sqrt(ex(15)) / 10;
      r.nodes = {half - s, half, half + s};
      r.weights = {numeric(5, 18), numeric(4, 9), numeric(5, 18)};
    }
    return r;
  }
  // Newton on P_N from the classical cosine guess, in floats of ~80 digits so
  // that the 60 digits kept are all correct.
  const cln::float_format_t fmt = cln::float_format(quadrature_digits + 20);
  const cln::cl_F one = cln::cl_float(1, fmt);
  const cln::cl_F tol = cln::scale_float(one, -(quadrature_digits + 10) * 10 / 3);
  for (int i = N; i >= 1; --i) {  // ascending nodes on [0, 1]
    double guess = std::cos(M_PI * (i - 0.25) / (N + 0.5));
    cln::cl_F x = cln::cl_float(guess, fmt), P, dP;
    for (int it = 0; it < 100; ++it) {
      legendre(N, x, P, dP);
      const cln::cl_F dx = P / dP;
      x = x - dx;
      if (cln::abs(dx) < tol) break;
    }
    legendre(N, x, P, dP);
    const cln::cl_F w = cln::cl_float(2, fmt) / ((one - x * x) * dP * dP);
    r.nodes.push_back(numeric(cln::cl_N((one + x) / cln::cl_float(2, fmt))));
    r.weights.push_back(numeric(cln::cl_N(w / cln::cl_float(2, fmt))));
  }
  return r;
}

quadrature_rule make_rule(const quadrature_spec& spec) {
  switch (spec.kind) {
    case quadrature_kind::gauss: return gauss_legendre(spec.points);
    case quadrature_kind::midpoint: {
      quadrature_rule r;
      r.spec = spec;
      r.nodes = {numeric(1, 2)};
      r.weights = {1};
      r.closed_form = true;
      return r;
    }
    case quadrature_kind::trapezoidal: {
      quadrature_rule r;
      r.spec = spec;
      r.nodes = {0, 1};
      r.weights = {numeric(1, 2), numeric(1, 2)};
      r.closed_form = true;
      return r;
    }
    default:
      throw std::invalid_argument("'" + spec.name() +
                                  "' has no fixed nodes and weights (it depends on the model); only gauss:N, "
                                  "midpoint and trapezoidal are fixed rules");
  }
}

}  // namespace tfem::gen
