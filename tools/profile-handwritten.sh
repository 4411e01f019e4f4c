#!/usr/bin/env bash
# Instructions executed (callgrind) by generated and hand-written steppers for the same
# 1500 steps of the double pendulum: a machine-independent companion to the timing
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
for scheme in midpoint gauss2; do
  g=$(count "$scheme-generated")
  h=$(count "$scheme-handwritten")
  awk -v s="$scheme" -v g="$g" -v h="$h" 'BEGIN { printf "%-9s generated %12d  hand-written %12d  instructions, ratio %.3f\n", s, g, h, g / h }'
done
