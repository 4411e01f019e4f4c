// Sequences of step counts and tolerances the methods are swept over.
#include <cmath>

#include "study.hpp"

namespace bench {

std::vector<long> step_counts(long n_min, long n_max, double ratio) {
  std::vector<long> out;
  for (double n = double(n_min); n <= double(n_max) * 1.0001; n *= ratio) {
    const long whole = std::lround(n);
    if (out.empty() || whole != out.back()) out.push_back(whole);
  }
  return out;
}

std::vector<double> geometric(double largest, double smallest, double ratio) {
  std::vector<double> out;
  for (double h = largest; h >= smallest * 0.9999; h /= ratio) out.push_back(h);
  return out;
}

std::vector<double> tolerances(int from, int to, int stride) {
  std::vector<double> out;
  for (int e = from; e <= to; e += stride) out.push_back(std::pow(10.0, -e));
  return out;
}

}  // namespace bench
