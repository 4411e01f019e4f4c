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
// so each sweep evaluates the k gradients once, updates mu with one evaluation of H, and
// applies the map with it. With k points (collocation) mu comes from the energy identity of
// the polynomial through the current stages (energy_identity_mu), which leaves the stages'
// contraction that of plain Gauss collocation; with N > k points from one Newton step on
//   f(mu) = H(z_end(mu)) - H(z_1) = 0,   z_end the end value the stepper will store,
// from the previous sweep's mu (corrected_map_finish). Either way, at the accepted iterate
// H(z_end) = H(z_1) holds in the computed values up to the rounding of H and of the last
// increment: the energy of the stored states does not random-walk with a sum of roundings.
#pragma once
#include <cfloat>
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

// The slopes F_l that made the current stages, Y = h a F (collocation), kept from one sweep
// of an element to the next: the energy identity below needs the polynomial's derivative at
// the nodes, and for collocation that is the F of the previous sweep. Not valid before the
// first sweep of an element (the predictor's stages come from another polynomial).
//
// floor: how far the rounding of the energy defect alone moves the stages through mu
// (energy_identity_mu), the level below which a sweep's increment says nothing more.
// size: the size of the last sweep's input. updated: whether the last sweep imposed the
// energy identity (not in an element's first sweep, whose slopes are not yet valid).
// gp: dH/dp at the p stages the last Gauss-Seidel sweep returned (gp_valid), which are the
// next sweep's p stages (the fixed point passes Phi on unchanged): k evaluations of dH/dp
// fewer per sweep, the same values.
// Deferring mu's update until the stages settle (a sweep's change below 1e-6 of their size)
// was measured and dropped: `EnergyExact.DISABLED_CostPerStepAgainstGauss` gave 1.79x gauss:2
// per step on the pendulum against 1.66-1.71x updating in every sweep, and 1.39x / 1.22x against
// 1.41-1.45x / 1.28-1.29x on the double pendulum (k = 2, 3).
template <class S>
struct stage_slopes {
  double F[S::n_unknowns];
  bool valid = false;
  double floor = 0.0;
  double size = 0.0;
  bool updated = false;
  double gp[S::n_quad][S::ndof];
  bool gp_valid = false;
};

// What the fixed point compares with its round-off floor for a sweep of the corrected map
// with k points, from the increment inc it measured: 0 below the stages' jitter from the
// rounding of the energy defect (slopes.floor), and no less than 64 eps |y| after a sweep
// that left mu as it was (an element's first sweep: the energy condition was not imposed in
// it, so it is not accepted).
template <class S>
TFEM_FORMS_INLINE double corrected_increment(const stage_slopes<S>& slopes, double inc) {
  if (!slopes.updated) return inc > 64.0 * DBL_EPSILON * slopes.size ? inc : 64.0 * DBL_EPSILON * slopes.size;
  return inc <= slopes.floor ? 0.0 : inc;
}

// With k Gauss points (collocation), mu from the energy identity of the polynomial u through
// the current stages Y = h a F (F the previous sweep's slopes): exactly,
//   H(u(1)) - H_1 = h sum_l b_l grad H(u(xi_l)) . F_l + delta(u),
// delta the rule's error on int grad H(u) . u' dt. The next sweep's slopes Jmat G_l - mu G_l
// (G_l = grad H(u(xi_l))) give h sum b_l G_l . F_l = -mu h sum b_l |G_l|^2, so
//   mu = delta / (h sum_l b_l |G_l|^2),   delta = H(u(1)) - H_1 - h sum_l b_l G_l . F_l,
// makes the energy balance of the next polynomial vanish up to the change of delta between
// the two polynomials. Why not a Newton step on H(z_end(mu)) - H_1 at the new stages
// (corrected_map_finish, kept for N > k points): that defect carries the stages' whole
// iteration error e (|grad H| e), so mu moved by ~ e / h every sweep and pushed an O(e)
// error back into the stages; the increments then fell by 0.1-0.3 per sweep instead of the
// plain Gauss sweep's ~0.01 (pendulum, k = 2, h = 0.1). delta is a quadrature error, whose
// dependence on the stages is O(h^(2k)) small: mu now follows the stages without disturbing
// their contraction. At the fixed point delta = H(z_end) - H_1 + mu h sum b |G|^2, so the
// update leaves mu in place only where H(z_end) = H_1 in the computed values, as before.
template <class S>
TFEM_FORMS_INLINE void energy_identity_mu(const typename S::parameters& P, const double* z1, const double* c,
                                          double H1, const double* y, double h, const double (*G)[S::n_state],
                                          stage_slopes<S>& slopes, double& mu) {
  static_assert(S::n_quad == S::k, "the identity needs the stages of collocation (k Gauss points)");
  if (!slopes.valid) return;
  constexpr int ns = S::n_state;
  double z_end[ns];
  for (int i = 0; i < ns; ++i) {
    double d = 0.0;
    for (int l = 0; l < S::n_quad; ++l) d += S::D[S::k - 1][l] * y[l * ns + i];
    z_end[i] = z1[i] + (d - c[i]);
  }
  double work = 0.0, norm = 0.0;
  for (int l = 0; l < S::n_quad; ++l) {
    const double b = end_weight<S>(l);
    for (int i = 0; i < ns; ++i) {
      work += b * G[l][i] * slopes.F[l * ns + i];
      norm += b * G[l][i] * G[l][i];
    }
  }
  const double delta = S::hamiltonian(P, z_end) - H1 - h * work;
  if (std::isfinite(delta) && norm > 0.0) mu = delta / (h * norm);
  // The rounding of delta, e ~ 4 eps (|H_1| + sum_i |z_end,i| |dH/dz_i|) (H's rounding at
  // z_end; the last stage's gradient stands for the one at z_end), makes mu jitter by
  // e / (h norm) from sweep to sweep, and that moves the stages Y_l = h sum_m a_lm F_m by up
  // to e (max_l sum_m |a_lm|) max |G| / norm even once they have converged. A sweep whose
  // increment is below that has reached round-off: without this, the stages kept moving by
  // ~1e-17 on Kepler (h = 0.01, |Y| ~ 0.02, so just above 4 eps |Y|) and the iteration took
  // one more sweep per step than gauss:2 to notice (4.45 against 3.39 sweeps).
  double scale = std::fabs(H1), gmax = 0.0;
  for (int i = 0; i < ns; ++i) scale += std::fabs(z_end[i] * G[S::n_quad - 1][i]);
  for (int l = 0; l < S::n_quad; ++l)
    for (int i = 0; i < ns; ++i) gmax = std::fabs(G[l][i]) > gmax ? std::fabs(G[l][i]) : gmax;
  constexpr double a_norm = [] {
    double m = 0.0;
    for (int l = 0; l < S::n_quad; ++l) {
      double r = 0.0;
      for (int j = 0; j < S::n_quad; ++j) r += S::a[l][j] < 0 ? -S::a[l][j] : S::a[l][j];
      m = r > m ? r : m;
    }
    return m;
  }();
  slopes.floor = norm > 0.0 ? 4.0 * DBL_EPSILON * scale * a_norm * gmax / norm : 0.0;
}

// One sweep: the gradients at y, one Newton step on f(mu) = 0 from the given mu, and
// phi = Phi(y; mu). c is the stepper's compensation (cg_stepper's compensated summation
// stores z_1 + (d_k - c)). Returns the first fault.
template <class S>
TFEM_FORMS_INLINE int corrected_stage_fixed_point_map(const typename S::parameters& P, const double* z1,
                                                      const double* c, double H1, const double* y, double h,
                                                      double& mu, stage_slopes<S>& slopes, double* phi) {
  constexpr int n = S::ndof, ns = S::n_state, nu = S::n_unknowns;
  double G[S::n_quad][S::n_state];
  if (const int fault = stage_gradients<S>(P, z1, y, G)) return fault;
  if constexpr (S::n_quad == S::k) {
    slopes.updated = slopes.valid;
    energy_identity_mu<S>(P, z1, c, H1, y, h, G, slopes, mu);
    // F_l = Jmat G_l - mu G_l, and phi = h a F.
    for (int l = 0; l < S::n_quad; ++l)
      for (int i = 0; i < n; ++i) {
        slopes.F[l * ns + i] = G[l][n + i] - mu * G[l][i];
        slopes.F[l * ns + n + i] = -G[l][i] - mu * G[l][n + i];
      }
    slopes.valid = true;
    double size = 0.0;
    for (int l = 0; l < S::n_quad; ++l)
      for (int i = 0; i < ns; ++i) {
        double s = 0.0;
        for (int m = 0; m < S::n_quad; ++m) s += S::a[l][m] * slopes.F[m * ns + i];
        phi[l * ns + i] = h * s;
        size = std::fabs(y[l * ns + i]) > size ? std::fabs(y[l * ns + i]) : size;
      }
    slopes.size = size;
    return 0;
  } else {
    // More points than k (discrete-gradient:N): the Newton step on H(z_end(mu)) per sweep.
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
}

// The same map swept Gauss-Seidel style for H = T(p) + V(q) (the scheme's gradient_q reads
// only q, gradient_p only p; stage_form.hpp has the uncorrected sweep). With
// Jmat G = (dH/dp - mu dH/dq, -dH/dq - mu dH/dp), first the p stages from the current stages,
//   Phi_p,l = -h sum_m a_lm (dH/dq(Q_m) + mu dH/dp(P_m)),
// then the q stages from these new p stages P'_m = p_1 + Phi_p,m,
//   Phi_q,l = h sum_m a_lm (dH/dp(P'_m) - mu dH/dq(Q_m)),
// and the scalar step with the gradients (dH/dq(Q_m), dH/dp(P'_m)). The same fixed points as
// corrected_stage_fixed_point_map, in fewer sweeps (pendulum k = 2, h = 0.05: 0.56 of them,
// tests/numerics/test_energy_exact.cpp); k more evaluations of dH/dp per sweep than the
// plain Gauss-Seidel sweep (for T = p' M^-1 p / 2, a product).
template <class S>
TFEM_FORMS_INLINE int corrected_stage_gauss_seidel_map(const typename S::parameters& P, const double* z1,
                                                       const double* c, double H1, const double* y, double h,
                                                       double& mu, stage_slopes<S>& slopes, double* phi) {
  constexpr int n = S::ndof, ns = S::n_state, nu = S::n_unknowns, nq = S::n_quad;
  double gq[nq][n], gp[nq][n];
  if constexpr (nq == S::k) {
    // dH/dp at the current p stages: the last sweep's (stage_slopes::gp), else evaluated.
    for (int m = 0; m < nq; ++m) {
      double zm[ns];
      for (int i = 0; i < ns; ++i) zm[i] = z1[i] + y[m * ns + i];
      if (const int fault = S::gradient_q(P, zm, gq[m])) return fault;
      if (slopes.gp_valid) {
        for (int i = 0; i < n; ++i) gp[m][i] = slopes.gp[m][i];
      } else if (const int fault = S::gradient_p(P, zm, gp[m])) {
        return fault;
      }
    }
    slopes.gp_valid = false;
    double G[nq][ns];
    for (int m = 0; m < nq; ++m)
      for (int i = 0; i < n; ++i) G[m][i] = gq[m][i], G[m][n + i] = gp[m][i];
    slopes.updated = slopes.valid;
    energy_identity_mu<S>(P, z1, c, H1, y, h, G, slopes, mu);
    // The p stages' slopes F_p = -dH/dq(Q) - mu dH/dp(P), then the q stages' from the new p
    // stages P' = p_1 + h a F_p: F_q = dH/dp(P') - mu dH/dq(Q).
    for (int m = 0; m < nq; ++m)
      for (int i = 0; i < n; ++i) slopes.F[m * ns + n + i] = -gq[m][i] - mu * gp[m][i];
    for (int l = 0; l < nq; ++l)
      for (int i = 0; i < n; ++i) {
        double s = 0.0;
        for (int m = 0; m < nq; ++m) s += S::a[l][m] * slopes.F[m * ns + n + i];
        phi[l * ns + n + i] = h * s;
      }
    for (int m = 0; m < nq; ++m) {
      double zm[ns];
      for (int i = 0; i < n; ++i) zm[n + i] = z1[n + i] + phi[m * ns + n + i];
      if (const int fault = S::gradient_p(P, zm, slopes.gp[m])) return fault;
      for (int i = 0; i < n; ++i) slopes.F[m * ns + i] = slopes.gp[m][i] - mu * gq[m][i];
    }
    slopes.gp_valid = true;
    slopes.valid = true;
    double size = 0.0;
    for (int l = 0; l < nq; ++l)
      for (int i = 0; i < n; ++i) {
        double s = 0.0;
        for (int m = 0; m < nq; ++m) s += S::a[l][m] * slopes.F[m * ns + i];
        phi[l * ns + i] = h * s;
      }
    for (int j = 0; j < nu; ++j) size = std::fabs(y[j]) > size ? std::fabs(y[j]) : size;
    slopes.size = size;
    return 0;
  } else {
    for (int m = 0; m < nq; ++m) {
      double zm[ns];
      for (int i = 0; i < ns; ++i) zm[i] = z1[i] + y[m * ns + i];
      if (const int fault = S::gradient_q(P, zm, gq[m])) return fault;
      if (const int fault = S::gradient_p(P, zm, gp[m])) return fault;
    }
    // More points than k (discrete-gradient:N): the Newton step on H(z_end(mu)) per sweep.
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
}

}  // namespace tfem::forms
