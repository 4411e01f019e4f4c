#!/usr/bin/env bash
# Thread scaling of `tfem ensemble` (docs/ensemble.md): the same grid with --threads 1, 2,
# ... (default 1 and 2) side by side, the wall time the ensemble reports (the runner
# compiled beforehand, so not counted), the speed-up over 1 thread, and whether every
# thread count wrote the same ensemble.csv byte for byte. The load average is printed
# first and last: another process on the cores shows up as a smaller speed-up (and CPU
# seconds about equal to the wall time with 2 threads).
#   bash tools/ensemble-threads.sh [build/generator/tfem] [THREADS...]
set -euo pipefail
cd "$(dirname "$0")/.."
tfem=$(realpath "${1:-build/generator/tfem}")
[ $# -gt 0 ] && shift
threads=(1 2)
[ $# -gt 0 ] && threads=("$@")
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
grid="q1=-3:3:24,q2=-3:3:24"
cmd=("$tfem" ensemble models/double_pendulum.toml --quadrature gauss:3 --h 0.01 --grid "$grid")
"${cmd[@]}" --T 0 --quiet --out "$scratch/warm" > /dev/null  # compiles the runner
cmd+=(--T 20)
echo "double pendulum, cG(1) gauss:3, h = 0.01, T = 20, --grid $grid (576 members), $(nproc) cores"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
printf "%-8s %10s %9s %10s %s\n" "threads" "wall (s)" "speed-up" "CPU (s)" "ensemble.csv"
base=""
for n in "${threads[@]}"; do
  # The ensemble's own wall time (its summary line), and the CPU time of the process.
  /usr/bin/time -f "%U %S" -o "$scratch/cpu$n" "${cmd[@]}" --threads "$n" --out "$scratch/t$n" > "$scratch/out$n" 2> /dev/null
  wall=$(sed -n 's/^  wall time *\([0-9.]*\) s$/\1/p' "$scratch/out$n")
  cpu=$(awk '{print $1 + $2}' "$scratch/cpu$n")
  [ -z "$base" ] && base=$wall && first=$n
  same=$(cmp -s "$scratch/t$first/ensemble.csv" "$scratch/t$n/ensemble.csv" && echo "identical to $first thread(s)" || echo "DIFFERS from $first thread(s)")
  printf "%-8s %10.2f %9.2f %10.2f %s\n" "$n" "$wall" "$(echo "$base / $wall" | bc -l)" "$cpu" "$same"
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
