// The Hamiltonian vector field f = Jmat grad H = (dH/dp, -dH/dq), eq. (3), from
// the scheme's gradient; the runtime's first-step predictor (explicit Euler) uses it.
#pragma once

#include "inline.hpp"

namespace tfem::forms {

// Returns the gradient's fault code (natural form: 1 = M(q) not positive definite).
template <class S>
TFEM_FORMS_INLINE int vector_field(const typename S::parameters& P, const double* z, double* f) {
  double g[S::n_state];
  if (const int fault = S::gradient(P, z, g)) return fault;
  for (int i = 0; i < S::ndof; ++i) {
    f[i] = g[S::ndof + i];
    f[S::ndof + i] = -g[i];
  }
  return 0;
}

}  // namespace tfem::forms
