// Process CPU time (not wall time: the machine is shared, and a descheduled run should
// not count), measured as timing.hpp describes.
#include "timing.hpp"

#include <algorithm>
#include <ctime>
#include <limits>

namespace bench {

double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

double cpu_seconds_per_run(const std::function<void()>& run, int repetitions, double min_seconds) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < repetitions; ++r) {
    const double start = cpu_now();
    long count = 0;
    double elapsed = 0.0;
    do {
      run();
      ++count;
      elapsed = cpu_now() - start;
    } while (elapsed < min_seconds);
    best = std::min(best, elapsed / double(count));
  }
  return best;
}

}  // namespace bench
