#include <tfem/gen/plan.hpp>

#include <stdexcept>

namespace tfem::gen {

using GiNaC::ex;

std::string form_name(system_form f) { return f == system_form::full ? "full" : "eliminated"; }

bool constant_mass_matrix(const derived_model& m) {
  if (m.constant_mass_from_hamiltonian) return true;
  if (!m.natural()) return false;
  for (const auto& dMi : m.dM)
    if (!all_zero(dMi)) return false;
  return true;
}

namespace {

// Total degree of a polynomial f in the given symbols (-1 if not a polynomial).
int total_degree(const ex& f, const std::vector<GiNaC::symbol>& vars) {
  GiNaC::lst l;
  for (const auto& v : vars) l.append(v);
  // No expand(): it can take forever on (q + p)^1000000; degree() of the unexpanded form
  // is an upper bound (exact unless terms cancel), and a higher Gauss rule stays exact.
  const ex e = f;
  if (!e.is_polynomial(l)) return -1;
  const GiNaC::symbol lambda("lambda");
  GiNaC::exmap scale;
  for (const auto& v : vars) scale[v] = lambda * v;
  return e.subs(scale).degree(lambda);
}

bool separable(const derived_model& m) {
  if (m.n != 1) return false;
  if (m.natural()) return constant_mass_matrix(m);
  return m.hess[0][1].normal().is_zero();
}

}  // namespace

int polynomial_degree(const derived_model& m) {
  std::vector<GiNaC::symbol> z = m.q;
  z.insert(z.end(), m.p.begin(), m.p.end());
  if (!m.natural()) return total_degree(m.H, z);
  if (!constant_mass_matrix(m)) return -1;  // M(q)^-1 is rational in q
  const int dv = total_degree(m.V, m.q);
  return dv < 0 ? -1 : std::max(2, dv);
}

scheme_plan plan_scheme(const derived_model& m, int k, const quadrature_spec& q, form_request form) {
  scheme_plan p;
  p.k = k;
  p.requested = q;
  const std::string others = "quadratures that apply: gauss:N, midpoint, trapezoidal, discrete-gradient, equip";
  switch (q.kind) {
    case quadrature_kind::gauss:
    case quadrature_kind::midpoint:
    case quadrature_kind::trapezoidal:
      p.rule = make_rule(q);
      p.explanation = q.name();
      break;
    case quadrature_kind::exact: {
      const int deg = polynomial_degree(m);
      if (deg >= 0) {
        const int N = std::max(1, (k * deg + 1) / 2);
        p.rule = gauss_legendre(N);
        p.explanation = "exact: H is a polynomial of degree " + std::to_string(deg) +
                        ", so the integrands of (41) have degree " + std::to_string(k * deg - 1) + " and gauss:" +
                        std::to_string(N) + " integrates them exactly";
      } else if (k == 1 && separable(m)) {
        p.integrals = integral_kind::divided_difference;
        p.explanation = "exact: divided differences (26) of H = T(p) + V(q)";
      } else {
        std::string why = "H is not a polynomial in (q, p)";
        if (m.n != 1) why += " and the model has " + std::to_string(m.n) + " degrees of freedom";
        else if (k != 1) why += " and k = " + std::to_string(k);
        else why += " and it is not separable as T(p) + V(q)";
        throw std::invalid_argument(
            "--quadrature: 'exact' does not apply to model '" + m.source.name + "': " + why +
            " (the divided difference (26) needs one degree of freedom, k = 1 and H = T(p) + V(q)); " + others);
      }
      break;
    }
    case quadrature_kind::discrete_gradient: {
      // N Gauss points, N >= k (check_scheme_request); the default is k. k = 1 with one
      // point is the rule (47) itself (its exact form, not a correction of the midpoint rule).
      const int N = q.points == 0 ? k : q.points;
      if (k == 1 && N == 1) {
        p.integrals = integral_kind::discrete_gradient;
        p.explanation = "discrete-gradient: the nonstandard rule (47)";
      } else {
        p.rule = gauss_legendre(N);
        p.energy_correction = true;
        p.explanation = "discrete-gradient: " + std::to_string(N) + "-point Gauss" +
                        (N == k ? " collocation" : " (cG(" + std::to_string(k) + ") with " + std::to_string(N) +
                                                       " points: HBVM(" + std::to_string(k) + ", " +
                                                       std::to_string(N) + "))") +
                        " with the scalar energy correction of the stage gradients";
      }
      break;
    }
    case quadrature_kind::equip:
      // k >= 2 (check_scheme_request). The stage form of k-point Gauss; the runtime perturbs
      // its tableau by alpha Delta per element. Always the full form: the eliminated form has
      // no stage gradients to carry the perturbation.
      p.rule = gauss_legendre(k);
      p.energy_correction = true;
      p.equip = true;
      p.explanation = "equip: " + std::to_string(k) +
                      "-point Gauss with the EQUIP perturbation of its tableau (Brugnano, Iavernaro & Trigiante "
                      "2012): H and the quadratic invariants kept";
      break;
  }
  const bool eliminable = constant_mass_matrix(m) && p.integrals == integral_kind::quadrature_rule &&
                          p.rule.degree() >= 2 * k - 1 && !p.energy_correction;
  if (form == form_request::eliminated && !eliminable)
    throw std::invalid_argument(
        "--form eliminated: needs a natural system with a constant mass matrix ([natural] with M free of q, or H = "
        "1/2 p' K p + V(q) with K constant and positive definite) and a standard rule that integrates degree 2k - 1 "
        "exactly");
  // A Hamiltonian model recognised as natural (derive: H = 1/2 p' K p + V(q), K constant) is
  // eliminated on request only: its fixed point in the eliminated form stopped at a higher
  // round-off level than in the (q, p) form (Henon-Heiles cG(3) exact, 1e4 steps: max |dH|
  // 4.6e-13 against 5.7e-16; Kepler cG(2) gauss:2: angular momentum 2.3e-13 against 5.6e-15
  // over 1e5 steps), so `auto` keeps the form those models had.
  const bool automatic_eliminates = !m.constant_mass_from_hamiltonian;
  p.form = (form == form_request::full || !eliminable || (form == form_request::automatic && !automatic_eliminates))
               ? system_form::full
               : system_form::eliminated;
  p.form_forced = form != form_request::automatic;
  // The energy correction lives in the stage form (energy_correction.hpp); with N > k points
  // that form has N stages, a = N^T A^-1 W of rank k (the Runge-Kutta form of HBVM(k, N)).
  p.stage_unknowns = p.form == system_form::full && p.integrals == integral_kind::quadrature_rule &&
                     (p.rule.nodes.size() == static_cast<std::size_t>(k) || p.energy_correction);
  return p;
}

}  // namespace tfem::gen
