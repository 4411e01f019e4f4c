#include "slopes.hpp"

#include <cmath>

namespace tfem_study {

double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  // Centred sums: the normal equations of y = a + s x in log space, without the
  // cancellation of n*sxy - sx*sy.
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += std::log(x[i]) / n;
    my += std::log(y[i]) / n;
  }
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double dx = std::log(x[i]) - mx;
    sxx += dx * dx;
    sxy += dx * (std::log(y[i]) - my);
  }
  return sxy / sxx;
}

void fit_slopes(figure& f) {
  for (curve& c : f.curves) {
    if (!c.fitted) continue;
    std::vector<double> x, y;
    for (std::size_t i = 0; i < f.x.size(); ++i)
      if (std::isfinite(c.y[i]) && c.y[i] > f.floor) {
        x.push_back(f.x[i]);
        y.push_back(c.y[i]);
      }
    c.points_fitted = static_cast<int>(x.size());
    if (c.points_fitted >= min_points_for_slope) c.slope = log_log_slope(x, y);
    else c.slope.reset();
  }
}

}  // namespace tfem_study
