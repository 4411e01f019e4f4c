// Which scheme to emit for a request (model, k, quadrature): how the time
// integrals of (15) are evaluated, and whether the momenta are eliminated.
//  - A standard rule (gauss:N, midpoint, trapezoidal) is used as given.
//  - `exact`: for a polynomial H the smallest Gauss rule that integrates every
//    time integrand of (41) and its tangent exactly (degree k deg(H) - 1, so
//    N = ceil(k deg(H) / 2)); for one degree of freedom, k = 1 and a separable
//    H = T(p) + V(q), the divided differences (26); otherwise an error.
//  - `discrete-gradient`: the nonstandard rule (47) for k = 1, any n; for k > 1 the
//    k-point Gauss rule in the stage form with the scalar energy correction of the stage
//    gradients (runtime/tfem/forms/energy_correction.hpp), always the full form.
//  - `equip` (k >= 2): the k-point Gauss stage form with the EQUIP perturbation of its
//    tableau (Brugnano, Iavernaro & Trigiante 2012), one scalar per element solved in the
//    fixed-point sweeps (runtime/tfem/forms/equip.hpp); H and every quadratic invariant kept.
//  - The eliminated form (Tables II-IV generalised) when the system is natural
//    with a constant mass matrix and the rule integrates the momentum terms
//    M~_I M_J exactly (degree >= 2k - 1); otherwise the full z = (q, p) form.
//  - In the full form with a k-node rule (gauss:k, midpoint for k = 1) the unknowns are the
//    stage increments: the same equations, a tangent with k^2 instead of k^3 Hessian terms.
#pragma once
#include <string>

#include <tfem/gen/derive.hpp>
#include <tfem/gen/quadrature.hpp>

namespace tfem::gen {

enum class integral_kind { quadrature_rule, divided_difference, discrete_gradient };
enum class system_form { full, eliminated };
enum class form_request { automatic, full, eliminated };

struct scheme_plan {
  int k = 1;
  quadrature_spec requested;
  integral_kind integrals = integral_kind::quadrature_rule;
  quadrature_rule rule;  // the rule evaluated (for quadrature_rule)
  system_form form = system_form::full;
  bool form_forced = false;  // asked for explicitly: the namespace then says which
  // Full form with a rule of exactly k nodes: Newton on the stage increments
  // Y_l = z(xi_l) - z_1 (the Runge-Kutta form (A.1)-(A.3)) instead of the nodal ones.
  bool stage_unknowns = false;
  // discrete-gradient with k > 1: the stage form plus the runtime's energy correction.
  bool energy_correction = false;
  // equip (k >= 2): k-point Gauss with the EQUIP perturbation A(alpha) = A + alpha Delta of
  // its tableau (runtime/tfem/forms/equip.hpp); also energy_correction (the same
  // fixed-point-only solve of one scalar per element), always the full stage form.
  bool equip = false;
  std::string explanation;  // one line for `tfem gen` and the banner
};

// Polynomial degree of H in (q, p), or -1 if H is not a polynomial in them.
int polynomial_degree(const derived_model& m);

// True for a natural system whose mass matrix does not depend on q, and for a Hamiltonian
// H = 1/2 p' K p + V(q) with K constant (derive: M = K^-1).
bool constant_mass_matrix(const derived_model& m);

// Throws std::invalid_argument (naming the option and why) when the request
// cannot be met, e.g. `exact` for a non-polynomial H with two degrees of freedom.
scheme_plan plan_scheme(const derived_model& m, int k, const quadrature_spec& q, form_request form);

std::string form_name(system_form f);

}  // namespace tfem::gen
