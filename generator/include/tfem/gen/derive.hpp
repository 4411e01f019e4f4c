// Stage 2 of the generator: parse the model's expressions with GiNaC and
// derive what the schemes need: grad H and its Hessian (Hamiltonian form), or
// M(q), V(q) and their q-derivatives (natural form, never inverting M
// symbolically so that models with many degrees of freedom do not swell).
#pragma once
#include <ginac/ginac.h>

#include <vector>

#include <tfem/gen/model.hpp>

namespace tfem::gen {

using ex_vector = std::vector<GiNaC::ex>;
using ex_matrix = std::vector<ex_vector>;

struct derived_model {
  model source;
  std::vector<GiNaC::symbol> q, p, params;  // same order as in the model file
  std::size_t n = 0;                         // degrees of freedom

  // Hamiltonian form: H, grad H = (dH/dq, dH/dp) and the Hessian (2n x 2n).
  GiNaC::ex H;
  ex_vector grad;
  ex_matrix hess;

  // Natural form: H = 1/2 p' M(q)^-1 p + V(q). Also filled for a Hamiltonian model whose H is
  // 1/2 p' K p + V(q) with a constant K (constant_mass_from_hamiltonian: M = K^-1, dM = 0),
  // which then has the eliminated form; its kernels stay those of the Hamiltonian form.
  ex_matrix M;                 // n x n
  std::vector<ex_matrix> dM;   // dM[i] = dM/dq_i
  std::vector<std::vector<ex_matrix>> d2M;  // d2M[i][j] = d2M/dq_i dq_j
  GiNaC::ex V;
  ex_vector dV;
  ex_matrix d2V;

  std::vector<GiNaC::ex> invariants;  // same order as source.invariants
  std::vector<GiNaC::ex> events;      // the event functions g, same order as source.events
  // [step_control] time_scale sigma and its gradient in z = (q, p); empty if not given.
  GiNaC::ex time_scale;
  ex_vector time_scale_gradient;
  bool has_time_scale() const { return !source.time_scale.empty(); }
  ex_vector initial;                  // 2n values: q then p, in parameters and pi

  // The increments dz = (dq, dp), named d_<name>_, and the difference H(z + dz) - H(z)
  // rewritten without subtracting two values of H (difference.hpp), for the round-off of
  // (26) and (47): Hamiltonian form H_difference; natural form V_difference and the entries
  // of M(q + dq) - M(q). difference_missing: why there is none ("" if there is).
  std::vector<GiNaC::symbol> dz;
  GiNaC::ex H_difference, V_difference;
  ex_matrix M_difference;
  std::string difference_missing;
  bool has_difference() const { return difference_missing.empty(); }

  bool natural() const { return source.form == dynamics_form::natural; }
  bool constant_mass_from_hamiltonian = false;
};

// Throws input_error naming the file, the key and the reason (unknown names,
// unsupported functions, momenta inside a natural system's M or V, ...).
derived_model derive(const model& m);

// True if every entry of the matrix is identically zero.
bool all_zero(const ex_matrix& m);

}  // namespace tfem::gen
