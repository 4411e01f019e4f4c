// Gauss-Legendre rule on [0, 1], used to integrate the error norms (36) and (53) over each
// element: the error z_h - z_* is smooth inside an element, so a rule of a few more points
// than the element degree integrates |e|^2 to far below the errors measured.
#pragma once
#include <vector>

namespace tfem_study {

struct gauss_rule {
  std::vector<double> nodes, weights;  // on [0, 1], weights sum to 1
};

gauss_rule gauss_legendre(int n);

}  // namespace tfem_study
