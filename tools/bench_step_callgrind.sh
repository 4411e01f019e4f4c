#!/bin/sh
# Instructions per step of one bench_step case under callgrind (robust on a shared machine,
# unlike its wall time): the inclusive instruction count of the benchmark's one_step<...>
# over the steps it took in all its runs (bench_step reports them on stderr when
# TFEM_BENCH_STEP_COUNT is set; Google Benchmark runs a case several times).
#   tools/bench_step_callgrind.sh BENCH_STEP_BINARY CASE [OUT_DIR]
set -eu
bin=$1
case_name=$2
out=${3:-${TMPDIR:-/tmp}}
file=$out/callgrind.$case_name.$$
log=$out/callgrind.$case_name.$$.log
TFEM_BENCH_STEP_COUNT=1 valgrind --tool=callgrind --callgrind-out-file="$file" "$bin" \
  --benchmark_filter="^$case_name\$" --benchmark_min_time=0.02 >/dev/null 2>"$log"
total=$(callgrind_annotate --inclusive=yes "$file" | grep "one_step<" | head -1 | awk '{print $1}' | tr -d ,)
steps=$(awk '$1 == "tfem_steps" { n += $2 } END { print n + 0 }' "$log")
rm -f "$file" "$log"
awk -v t="$total" -v n="$steps" -v c="$case_name" \
  'BEGIN { if (n == 0) { print c ": no steps counted"; exit 1 } printf "%s: %d steps, %.0f instructions per step\n", c, n, t / n }'
