// Energy-exact cG(k) for any H and any k >= 1 with k Gauss points: the stage form
// (stage_form.hpp) with the stage gradients corrected by one scalar per element,
//   G_l = grad H(z_1 + Y_l) + mu Jmat grad H(z_1 + Y_l),
// mu chosen so that H(z_end) = H(z_1). Why this works: with k Gauss points, cG(k) is
// collocation, z'(xi_l) = Jmat G_l, and the rule is exact for the degree 2k - 2 products
// of the test space, so the discrete energy balance of (20) reads
//   H(z_end) - H(z_1) = h sum_l b_l grad H_l . Jmat G_l + delta,
// with delta the rule's error on int grad H(z) . z' dt, O(h^(2k+1)). With the correction
// grad H_l . Jmat G_l = -mu |grad H_l|^2, so one scalar can cancel delta; mu = O(h^(2k))
// changes the step by O(h^(2k+1)) and keeps the order 2k (the local error is already
// O(h^(2k+1))). For k = 1 this is the discrete gradient of Gonzalez's midpoint form,
// which is what rule (47) evaluates. Compare the scalar corrections of Gross, Betsch &
// Steinmann (IJNME 63, 2005) and the line-integral methods of Brugnano, Iavernaro &
// Trigiante (HBVMs), which are exact only for polynomial H.
//
// mu is solved inside the fixed-point iteration (no outer loop of full solves): the stage
// map is linear in mu, Phi(Y; mu) = Phi_0(Y) + mu Psi(Y) with Psi_l = -h sum_m a_lm grad H_m,
// so each sweep evaluates the k gradients once and then solves the scalar equation
//   f(mu) = H(z_end(mu)) - H(z_1) = 0,   z_end the end value the stepper will store,
// by one Newton step per sweep from the previous sweep's mu, with the slope estimated from
// the stage gradients (one evaluation of H per sweep; f is nearly linear since mu Psi is
// tiny, and the next sweeps refine it). Then the sweeps contract as those of plain Gauss
// collocation, and at the accepted iterate H(z_end) = H(z_1) holds in the computed values:
// the energy of the stored states does not random-walk, each step's defect is the
// rounding of one evaluation of H, not a sum of them.
#pragma once
#include <cmath>

#include "inline.hpp"
#include "stage_form.hpp"

namespace tfem::forms {

// b_m = sum_l D[k-1][l] a[l][m]: the weights with which the stage slopes make the end
// increment, d_k = h sum_m b_m Jmat G_m (for Gauss collocation, the Gauss weights).
template <class S>
constexpr double end_weight(int m) {
  double b = 0.0;
  for (int l = 0; l < S::n_quad; ++l) b += S::D[S::k - 1][l] * S::a[l][m];
  return b;
}

// The scalar part of a sweep, shared by both sweep orders: given the uncorrected map phi0,
// its derivative psi = d Phi / d mu and v = sum_m b_m grad H_m (the end-weighted stage
// gradients), one Newton step on f(mu) = H(z_end(mu)) - H1 = 0 from the given mu, then
// phi = phi0 + mu psi.
template <class S>
TFEM_FORMS_INLINE void corrected_map_finish(const typename S::parameters& P, const double* z1, const double* c,
                                            double H1, const double* y, double h, const double* phi0,
                                            const double* psi, const double* v, double& mu, double* phi) {
  constexpr int ns = S::n_state, nu = S::n_unknowns;
  // The end value for a given mu, with the sums of stage_nodes_from_unknowns.
  auto defect = [&](double m_) {
    double z_end[S::n_state];
    for (int i = 0; i < ns; ++i) {
      double d = 0.0;
      for (int l = 0; l < S::n_quad; ++l) d += S::D[S::k - 1][l] * (phi0[l * ns + i] + m_ * psi[l * ns + i]);
      z_end[i] = z1[i] + (d - c[i]);
    }
    return S::hamiltonian(P, z_end) - H1;
  };
  // Far from the stage values' fixed point the energy condition says nothing about mu (and
  // a Newton step would throw it far off): update it only once the sweep changes the stages
  // by less than 1e-3 of their size; before, mu stays.
  double change = 0.0, size = 0.0;
  for (int j = 0; j < nu; ++j) {
    change = std::fmax(change, std::fabs(phi0[j] + mu * psi[j] - y[j]));
    size = std::fmax(size, std::fabs(y[j]));
  }
  if (change <= 1e-3 * size) {
    // df/dmu ~ grad H . dv with dv = d z_end / d mu = -h v and grad H at the end ~ v.
    double dv2 = 0.0;
    for (int i = 0; i < ns; ++i) dv2 += v[i] * v[i];
    const double slope = -h * dv2;
    // One Newton step on f with that slope per sweep: f is nearly linear in mu, and the
    // sweeps that follow refine it with the stages (measured: the same energy to round-off
    // as a secant iteration to convergence in every sweep, at a quarter of the H evaluations).
    const double f = defect(mu);
    if (std::isfinite(f) && slope != 0.0) mu -= f / slope;
  }
  for (int j = 0; j < nu; ++j) phi[j] = phi0[j] + mu * psi[j];
}

// One sweep: the gradients at y, one Newton step on f(mu) = 0 from the given mu, and
// phi = Phi(y; mu). c is the stepper's compensation (cg_stepper's compensated summation
// stores z_1 + (d_k - c)). Returns the first fault.
template <class S>
TFEM_FORMS_INLINE int corrected_stage_fixed_point_map(const typename S::parameters& P, const double* z1,
                                                      const double* c, double H1, const double* y, double h,
                                                      double& mu, double* phi) {
  constexpr int ns = S::n_state, nu = S::n_unknowns;
  double G[S::n_quad][S::n_state];
  if (const int fault = stage_gradients<S>(P, z1, y, G)) return fault;
  // Phi_0 (the uncorrected map) and Psi = d Phi / d mu: Jmat (Jmat grad H) = -grad H.
  double phi0[nu], psi[nu];
  stage_map_from_gradients<S>(h, G, phi0);
  for (int l = 0; l < S::n_quad; ++l)
    for (int i = 0; i < ns; ++i) {
      double s = 0.0;
      for (int m = 0; m < S::n_quad; ++m) s += S::a[l][m] * G[m][i];
      psi[l * ns + i] = -h * s;
    }
  double v[ns];
  for (int i = 0; i < ns; ++i) {
    v[i] = 0.0;
    for (int m = 0; m < S::n_quad; ++m) v[i] += end_weight<S>(m) * G[m][i];
  }
  corrected_map_finish<S>(P, z1, c, H1, y, h, phi0, psi, v, mu, phi);
  return 0;
}

// The same map swept Gauss-Seidel style for H = T(p) + V(q) (the scheme's gradient_q reads
// only q, gradient_p only p; stage_form.hpp has the uncorrected sweep). With
// Jmat G = (dH/dp - mu dH/dq, -dH/dq - mu dH/dp), first the p stages from the current stages,
//   Phi_p,l = -h sum_m a_lm (dH/dq(Q_m) + mu dH/dp(P_m)),
// then the q stages from these new p stages P'_m = p_1 + Phi_p,m,
//   Phi_q,l = h sum_m a_lm (dH/dp(P'_m) - mu dH/dq(Q_m)),
// and the scalar step with the gradients (dH/dq(Q_m), dH/dp(P'_m)). The same fixed points as
// corrected_stage_fixed_point_map, in fewer sweeps (pendulum k = 2, h = 0.05: 0.74 of them,
// tests/numerics/test_energy_exact.cpp); k more evaluations of dH/dp per sweep than the
// plain Gauss-Seidel sweep (for T = p' M^-1 p / 2, a product).
template <class S>
TFEM_FORMS_INLINE int corrected_stage_gauss_seidel_map(const typename S::parameters& P, const double* z1,
                                                       const double* c, double H1, const double* y, double h,
                                                       double& mu, double* phi) {
  constexpr int n = S::ndof, ns = S::n_state, nu = S::n_unknowns, nq = S::n_quad;
  double gq[nq][n], gp[nq][n];
  for (int m = 0; m < nq; ++m) {
    double zm[ns];
    for (int i = 0; i < ns; ++i) zm[i] = z1[i] + y[m * ns + i];
    if (const int fault = S::gradient_q(P, zm, gq[m])) return fault;
    if (const int fault = S::gradient_p(P, zm, gp[m])) return fault;
  }
  double phi0[nu], psi[nu];
  for (int l = 0; l < nq; ++l)
    for (int i = 0; i < n; ++i) {
      double sq = 0.0, sp = 0.0;
      for (int m = 0; m < nq; ++m) {
        sq += S::a[l][m] * gq[m][i];
        sp += S::a[l][m] * gp[m][i];
      }
      phi0[l * ns + n + i] = -h * sq;
      psi[l * ns + n + i] = -h * sp;
      psi[l * ns + i] = -h * sq;
    }
  for (int m = 0; m < nq; ++m) {
    double zm[ns];
    for (int i = 0; i < n; ++i) zm[n + i] = z1[n + i] + (phi0[m * ns + n + i] + mu * psi[m * ns + n + i]);
    if (const int fault = S::gradient_p(P, zm, gp[m])) return fault;
  }
  for (int l = 0; l < nq; ++l)
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int m = 0; m < nq; ++m) s += S::a[l][m] * gp[m][i];
      phi0[l * ns + i] = h * s;
    }
  double v[ns];
  for (int i = 0; i < n; ++i) {
    double vq = 0.0, vp = 0.0;
    for (int m = 0; m < nq; ++m) {
      vq += end_weight<S>(m) * gq[m][i];
      vp += end_weight<S>(m) * gp[m][i];
    }
    v[i] = vq, v[n + i] = vp;
  }
  corrected_map_finish<S>(P, z1, c, H1, y, h, phi0, psi, v, mu, phi);
  return 0;
}

}  // namespace tfem::forms
