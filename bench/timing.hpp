// CPU time of one run: best of several repetitions, each repeating the run in a loop for
// at least a minimum time and dividing, so that short runs are not lost in clock
// resolution and a noisy shared machine shows its quietest moment.
#pragma once
#include <functional>

namespace bench {

double cpu_now();  // process CPU time in seconds

double cpu_seconds_per_run(const std::function<void()>& run, int repetitions, double min_seconds);

}  // namespace bench
