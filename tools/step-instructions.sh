#!/bin/sh
# Instructions of a fixed number of steps (tools/step_instructions.cpp) under callgrind, for
# the runtime and generated/ of each given checkout, e.g. before and after a change:
#   git worktree add /tmp/before REV
#   sh tools/step-instructions.sh /tmp/before .
# Prints, per case and checkout, the program's total instruction count (the same ~1.7e6 of
# process start-up in each) and its steps and updates.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
i=0
for root in "$@"; do
  i=$((i + 1))
  root=$(cd "$root" && pwd)
  ${CXX:-g++} -std=c++17 -O3 -DNDEBUG -I"$root/runtime" -I"$root/generated" -I/usr/include/eigen3 \
    "$here/step_instructions.cpp" -o "$tmp/steps$i"
done
for c in pendulum kepler fpu double_pendulum; do
  i=0
  for root in "$@"; do
    i=$((i + 1))
    out=$(valgrind --tool=callgrind --callgrind-out-file="$tmp/cg" "$tmp/steps$i" "$c" 2>"$tmp/err")
    refs=$(grep -o 'refs: *[0-9,]*' "$tmp/err" | tr -dc '0-9')
    printf '%-16s %-40s %12s instructions  %s\n' "$c" "$root" "$refs" "$out"
  done
done
