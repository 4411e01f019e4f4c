// EQUIP: k-point Gauss with the perturbation of Brugnano, Iavernaro & Trigiante,
// "Energy- and quadratic invariants-preserving integrators based upon Gauss collocation
// formulae", SIAM J. Numer. Anal. 50 (2012) 2897-2916. Gauss's tableau in W-transformed form
// is a = P X P^T Omega (P the orthonormal shifted Legendre polynomials at the nodes, Omega =
// diag(b), X tridiagonal with X + X^T = e_0 e_0^T); for any scalar alpha,
//   a(alpha) = P (X + alpha W) P^T Omega = a + alpha Delta,   W skew (the last pair of X),
// still satisfies Omega a(alpha) + a(alpha)^T Omega = b b^T, so the Runge-Kutta map
//   Y_l = h sum_m a(alpha)_lm Jmat grad H(z_1 + Y_m),   z_end = z_1 + h sum_m b_m Jmat grad H(z_1 + Y_m)
// is symplectic and keeps every quadratic invariant (angular momentum, linear momentum)
// exactly, whatever alpha is. One alpha per element is chosen so that H(z_end) = H(z_1); the
// paper shows that it is O(h^(2s-2)) or smaller and the order 2s of Gauss is kept (measured
// here: tests/numerics/test_equip.cpp).
//
// The end value must be the sum with the Gauss weights b, which is what the symplecticity
// condition is about: the stage form's extrapolation sum_l D_kl Y_l of the stage values
// (stage_form.hpp) equals it for a = Gauss's table (D_k a = b^T), but differs by
// -alpha h D_k Delta Jmat G for a(alpha). So each sweep also returns that sum, and the stepper
// stores it as the end increment (cg_stepper); the nodal values between stay those of the
// extrapolation (dense output only).
//
// alpha is solved inside the fixed-point sweeps, as mu of energy_correction.hpp (no outer loop
// of full solves): the stage map is linear in alpha, Phi(Y; alpha) = Phi_0(Y) + alpha Psi(Y),
// Psi_l = h sum_m Delta_lm Jmat G_m. Unlike mu, alpha does not enter the end value of a
// sweep directly (b does not change), only through the next sweep's stages. So the slope of
//   f(alpha) = H(z_end) - H(z_1)
// is the change of f when the stages move by Psi d alpha. It is measured once per element by
// a difference quotient (k more gradient evaluations and one of H, at the first sweep near the
// fixed point): an estimate from the stage gradients alone is not available, since for s = 2
// the leading term of d z_end / d alpha cancels in the b-weighted sum (sum_l b_l L_1(c_l) = 0)
// and the slope is O(h^3), set by the Hessian. f is nearly linear in alpha (the perturbation
// is O(h alpha) of the stages), so a step of 2^-8 in alpha gives the slope to a relative
// O(2^-8 h L) and far above the rounding of H; a wrong slope only slows the sweeps that refine
// alpha, each of which takes one Newton step on f from the previous alpha.
#pragma once
#include <cmath>
#ifdef TFEM_EQUIP_DEBUG
#include <cstdio>
#endif
#ifdef TFEM_EQUIP_DEBUG
#include <cstdio>
#endif

#include "inline.hpp"
#include "stage_form.hpp"

namespace tfem::forms {

// The element's scalar and what the sweeps hand to the stepper.
template <class S>
struct equip_scalar {
  double alpha = 0.0;                 // kept from the last element as its predictor
  double V[S::n_unknowns] = {};       // d Y / d alpha at the fixed point (Neumann iterates)
  double Vs[S::n_unknowns] = {};      // the V the slope was measured along
  double slope = 0.0;                 // f'(Y) Vs: d f / d alpha with the stages moved by Vs
  int updates = 0;                    // Neumann iterations of V in this element (the stepper
                                      // resets it per element)
  double d_end[S::n_state] = {};      // h sum_m b_m Jmat G_m of the last sweep's input stages
};

// d = h sum_m b_m Jmat G_m.
template <class S>
TFEM_FORMS_INLINE void equip_end_increment(double h, const double (*G)[S::n_state], double* d) {
  constexpr int n = S::ndof;
  for (int i = 0; i < n; ++i) {
    double sq = 0.0, sp = 0.0;
    for (int m = 0; m < S::n_quad; ++m) {
      sq += S::b[m] * G[m][n + i];
      sp += S::b[m] * G[m][i];
    }
    d[i] = h * sq;
    d[n + i] = -h * sp;
  }
}

// Psi_l = h sum_m Delta_lm Jmat G_m.
template <class S>
TFEM_FORMS_INLINE void equip_psi(double h, const double (*G)[S::n_state], double* psi) {
  constexpr int n = S::ndof, ns = S::n_state, nq = S::n_quad;
  for (int l = 0; l < nq; ++l)
    for (int i = 0; i < n; ++i) {
      double sq = 0.0, sp = 0.0;
      for (int m = 0; m < nq; ++m) {
        sq += S::equip_delta[l][m] * G[m][n + i];
        sp += S::equip_delta[l][m] * G[m][i];
      }
      psi[l * ns + i] = h * sq;
      psi[l * ns + n + i] = -h * sp;
    }
}

// H(z_1 + (d - c)) - H1: the energy defect of the end value as the stepper stores it (its
// compensated summation stores z_1 + (d - c)).
template <class S>
TFEM_FORMS_INLINE double equip_defect(const typename S::parameters& P, const double* z1, const double* c,
                                      double H1, const double* d) {
  double z_end[S::n_state];
  for (int i = 0; i < S::n_state; ++i) z_end[i] = z1[i] + (d[i] - c[i]);
  return S::hamiltonian(P, z_end) - H1;
}

// Neumann iterations of V per element: V = Psi, then Psi + Phi' Psi, whose slope alpha's
// steps use (measured, Kepler e = 0.6 at the pericentre, h = 0.02: 5% from that of the
// converged V, -3.32e-5 against -3.49e-5; enough for a Newton step that contracts faster
// than the stages do).
constexpr int equip_updates_per_element = 1000;
// The most the Newton step on alpha may move the stages relative to the sweep's change, and
// the change (relative to the stages) below which f is accurate enough for any step.
constexpr double equip_step_cap = 1.0;
constexpr double equip_converged = 1e-12;
constexpr double equip_alpha_max = 0.25;

// One sweep: the gradients at y, the end increment from them, and phi = Phi(y; alpha); near
// the fixed point also one Newton step on f(alpha) = 0 along V (header comment). Returns the
// first fault.
template <class S>
TFEM_FORMS_INLINE int equip_stage_fixed_point_map(const typename S::parameters& P, const double* z1,
                                                  const double* c, double H1, const double* y, double h,
                                                  equip_scalar<S>& e, double* phi) {
  constexpr int ns = S::n_state, nu = S::n_unknowns, nq = S::n_quad;
  double G[nq][ns];
  if (const int fault = stage_gradients<S>(P, z1, y, G)) return fault;
  double psi[nu];
  stage_map_from_gradients<S>(h, G, phi);
  equip_psi<S>(h, G, psi);
  for (int j = 0; j < nu; ++j) phi[j] += e.alpha * psi[j];
  equip_end_increment<S>(h, G, e.d_end);
  // As for mu (energy_correction.hpp): far from the fixed point the energy condition says
  // nothing about alpha, so it is updated only once a sweep changes the stages by less than
  // 1e-3 of their size.
  double change = 0.0, size = 0.0;
  for (int j = 0; j < nu; ++j) {
    change = std::fmax(change, std::fabs(phi[j] - y[j]));
    size = std::fmax(size, std::fabs(y[j]));
  }
  if (!(change <= 1e-3 * size)) return 0;
  const double f = equip_defect<S>(P, z1, c, H1, e.d_end);
  if (!std::isfinite(f)) return 0;
  // V starts from Psi in every element: one carried over from the last element was measured
  // to give slopes off by a factor 2 (the slope is a small difference, sensitive to V's O(h)
  // parts), which threw alpha off in the first sweeps.
  if (e.updates == 0)
    for (int j = 0; j < nu; ++j) e.V[j] = psi[j];
  const double* V = e.V;
  if (e.updates < equip_updates_per_element) {
    // One Neumann iteration V <- Phi'(y) V + Psi, and the slope f'(y) V, from the gradients
    // at y + eps V (difference quotients; eps V of 2^-20 of the state's size: f and Phi are
    // smooth, and V only steers the sweeps, it does not change their fixed point).
    double vmax = 0.0, zmax = 0.0;
    for (int j = 0; j < nu; ++j) vmax = std::fmax(vmax, std::fabs(V[j]));
    for (int i = 0; i < ns; ++i) zmax = std::fmax(zmax, std::fabs(z1[i]));
    if (vmax > 0.0) {
      const double eps = 0x1p-20 * std::fmax(zmax, size) / vmax;
      double y2[nu], G2[nq][ns], phi2[nu], psi2[nu], d2[ns];
      for (int j = 0; j < nu; ++j) y2[j] = y[j] + eps * V[j];
      if (stage_gradients<S>(P, z1, y2, G2) == 0) {
        stage_map_from_gradients<S>(h, G2, phi2);
        equip_psi<S>(h, G2, psi2);
        equip_end_increment<S>(h, G2, d2);
        // f'(y) V = grad H(z_end) . d z_end / d alpha, with d z_end from the gradients: not as a
        // difference of H, whose rounding (~eps |H|) swamps the slope for s = 3 (Kepler
        // e = 0.6, h = 0.02: slope ~1e-13, while H's rounding over eps is ~1e-15 / 1e-4).
        double z_end[ns], g_end[ns];
        for (int i = 0; i < ns; ++i) z_end[i] = z1[i] + (e.d_end[i] - c[i]);
        double s = NAN;
        if (S::gradient(P, z_end, g_end) == 0) {
          s = 0.0;
          for (int i = 0; i < ns; ++i) s += g_end[i] * (d2[i] - e.d_end[i]);
          s /= eps;
        }
        double Vn[nu];
        bool finite = std::isfinite(s);
        for (int j = 0; j < nu; ++j) {
          Vn[j] = (phi2[j] + e.alpha * psi2[j] - phi[j]) / eps + psi[j];
          finite = finite && std::isfinite(Vn[j]);
        }
        if (finite) {
          e.slope = s;
          for (int j = 0; j < nu; ++j) e.Vs[j] = V[j], e.V[j] = Vn[j];
          ++e.updates;
        }
      }
    }
  }
  // The Newton step along the V whose slope was measured: alpha moves by da and the stages by
  // V da, so that the next sweep's f sees the whole response, not only Psi da.
  // From the element's second measurement on (the first one's V is Psi, the one-sweep
  // response, whose slope misses the stages' feedback; alpha keeps the last element's value).
  // Not within the rounding of f: alpha is determined only to ~ eps |H| / |slope|, and as the
  // slope is a small difference (O(h^3) for s = 2), steps on the rounding of H moved the stages
  // by ~1e-12 per sweep, forever (measured: Kepler e = 0.6 near the apocentre, h = 0.02, a
  // 3-cycle that never passed the round-off test). The floor is that of H at z_end,
  // 16 eps (|H1| + |z_1| |grad H|_1), grad H ~ the b-weighted stage gradients (measured: f of
  // converged stages scatters to 8e-15 on Kepler, where 4 eps (...) is 2.2e-15).
  if (e.updates >= 2 && e.slope != 0.0) {
    double zmax = 0.0, g1 = 0.0;
    for (int i = 0; i < ns; ++i) {
      zmax = std::fmax(zmax, std::fabs(z1[i]));
      double v = 0.0;
      for (int m = 0; m < nq; ++m) v += S::b[m] * G[m][i];
      g1 += std::fabs(v);
    }
    const double floor = 16.0 * 2.220446049250313e-16 * (std::fabs(H1) + zmax * g1);
    if (std::fabs(f) > floor) {
      const double da = -f / e.slope;
      // At a symmetric point of a reversible orbit (Kepler's pericentre and apocentre) f and
      // its slope both pass through zero (a symmetric step keeps H for every alpha); alpha,
      // their ratio, stays smooth (Kepler e = 0.6, h = 0.02: 1.053e-4, 1.087e-4 at the two
      // steps around the pericentre), but there f of stages not yet converged, over a slope
      // near zero, threw alpha to 1e2 and the sweeps diverged. So a step that would move the
      // stages by more than the sweep moves them is left out until the stages have
      // converged (then f is accurate, the step is taken and the sweeps reconverge).
      double vmax = 0.0;
      for (int j = 0; j < nu; ++j) vmax = std::fmax(vmax, std::fabs(e.Vs[j]));
      if (std::fabs(da) * vmax > equip_step_cap * change && change > equip_converged * size) return 0;
      // alpha = O(h^(2s-2)) is a small perturbation of Gauss (measured: ~1e-4 for s = 2 and 3,
      // Kepler, h = 0.02); a step beyond |alpha| = 1/4 follows f's rounding over a slope that is
      // itself at rounding (s = 3 away from the pericentre, where Gauss keeps H to 1e-15 anyway)
      // and once walked alpha to 40 over 4640 steps, where the sweeps failed.
      if (std::fabs(e.alpha + da) > equip_alpha_max) return 0;
      e.alpha += da;
      for (int j = 0; j < nu; ++j) phi[j] += e.Vs[j] * da;
    }
  }
#ifdef TFEM_EQUIP_DEBUG
  std::fprintf(stderr, "  f %.3e slope %.3e alpha %.3e change %.3e updates %d\n", f, e.slope, e.alpha, change, e.updates);
#endif
  return 0;
}

}  // namespace tfem::forms
