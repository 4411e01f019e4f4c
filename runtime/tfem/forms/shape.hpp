// The trial functions M_1..M_{k+1} of the master element, Lagrange polynomials of
// degree k on the k+1 equally spaced nodes 0, 1/k, ..., 1 ((11); paper notes,
// ERRATA.md). The scheme supplies their monomial coefficients
//   S::shape_coefficients[J][i]   (ascending powers of alpha)
// and this evaluates them by Horner's rule at any real alpha: also outside [0, 1],
// where the runtime's predictor extrapolates the previous element.
#pragma once

#include "inline.hpp"

namespace tfem::forms {

template <class S>
TFEM_FORMS_INLINE void shape(double alpha, double* M) {
  constexpr int k = S::k;
  for (int J = 0; J <= k; ++J) {
    double v = S::shape_coefficients[J][k];
    for (int i = k - 1; i >= 0; --i) v = v * alpha + S::shape_coefficients[J][i];
    M[J] = v;
  }
}

}  // namespace tfem::forms
