#!/usr/bin/env bash
# Instructions executed (callgrind) by generated and hand-written steppers for the same
# 1500 steps of the double pendulum (h = 0.01): a machine-independent companion to the timing
# ratio of `tfem bench --only handwritten`. Needs valgrind and a build with tools.
#   bash tools/profile-handwritten.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
exe="$build/bench/bench_handwritten_profile"
cmake --build "$build" --target bench_handwritten_profile -j"$(nproc)" >/dev/null
count() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$exe" "$1" 2>&1 |
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p; s/.*I *refs: *\([0-9,]*\).*/\1/p' | tr -d , | tail -1
}
# Startup (the dynamic loader, about 0.15 M instructions) is counted in every leg alike.
# "hand-written, tfem LU": the same hand-written loop with the runtime's fixed_size_lu
# instead of Eigen's PartialPivLU, which leaves the generated code and the runtime's
# checks as the only difference.
for scheme in midpoint gauss2; do
  g=$(count "$scheme-generated")
  h=$(count "$scheme-handwritten")
  t=$(count "$scheme-handwritten-tfem-lu")
  awk -v s="$scheme" -v g="$g" -v h="$h" -v t="$t" 'BEGIN {
    printf "%-9s generated %10d  hand-written %10d (ratio %.3f)  hand-written, tfem LU %10d (ratio %.3f)  instructions\n", s, g, h, g / h, t, g / t }'
done
