#include "gauss_rule.hpp"

#include <cmath>

namespace tfem_study {

gauss_rule gauss_legendre(int n) {
  // Roots of P_n by Newton from the Chebyshev-like guess cos(pi (i - 1/4) / (n + 1/2)),
  // P_n and P_n' from the three-term recurrence; weights 2 / ((1 - x^2) P_n'(x)^2) on [-1, 1].
  gauss_rule r;
  for (int i = 1; i <= n; ++i) {
    double x = std::cos(M_PI * (i - 0.25) / (n + 0.5));
    double dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = x;
      for (int j = 2; j <= n; ++j) {
        const double p2 = ((2 * j - 1) * x * p1 - (j - 1) * p0) / j;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const double dx = p1 / dp;
      x -= dx;
      if (std::fabs(dx) < 1e-16) break;
    }
    r.nodes.push_back(0.5 * (1 - x));
    r.weights.push_back(1.0 / ((1 - x * x) * dp * dp));  // half of the [-1, 1] weight
  }
  return r;
}

}  // namespace tfem_study
