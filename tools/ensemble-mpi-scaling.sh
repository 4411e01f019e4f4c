#!/usr/bin/env bash
# Strong scaling of `tfem ensemble` over MPI ranks and threads (docs/ensemble.md): one fixed
# ensemble (the double pendulum's chaos map at 32 x 32) run as one plain process with 1
# thread (the reference), then under mpirun with 1 and 2 ranks of 1 and 2 threads each. For
# each: the ensemble's own wall time (its summary line: from the first member to the last
# row, so without mpirun's start and the per-rank header generation), the whole command's
# wall time, the speed-up of the ensemble's wall time over the reference, the CPU seconds
# of all processes, the 1-minute load average as the run started, and whether ensemble.csv
# is byte-identical to the reference's. The
# runners (with and without MPI) are compiled beforehand. The load average is printed first
# and last: another process on the cores shows up as a smaller speed-up.
#   bash tools/ensemble-mpi-scaling.sh [build/generator/tfem] [GRID_SIDE]
set -euo pipefail
cd "$(dirname "$0")/.."
tfem=$(realpath "${1:-build/generator/tfem}")
side=${2:-32}
command -v mpirun > /dev/null || { echo "ensemble-mpi-scaling: no mpirun (apt-get install openmpi-bin)" >&2; exit 2; }
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
# OpenMPI refuses root unless told twice; 2 ranks x 2 threads oversubscribe a 2-core
# machine; and by default it binds each rank to one core (for up to 2 ranks), where a
# rank's 2 threads would share that core (measured: 1 rank x 2 threads 0.98x of 1 thread).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpirun=(mpirun --oversubscribe --bind-to none)
grid="q1=-3.14159:3.14159:$side,q2=-3.14159:3.14159:$side"
cmd=("$tfem" ensemble models/double_pendulum.toml --quadrature discrete-gradient --h 0.02 --grid "$grid"
     --lyapunov-tau 1)
"${cmd[@]}" --T 0 --quiet --out "$scratch/warm" > /dev/null                    # compiles the runner
"${mpirun[@]}" -np 1 "${cmd[@]}" --T 0 --quiet --out "$scratch/warm" > /dev/null  # and the MPI one
cmd+=(--T 30)
echo "double pendulum, cG(1) discrete-gradient, h = 0.02, T = 30, tau = 1, --grid $grid ($((side * side)) members), $(nproc) cores"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
printf "%-16s %6s %8s %12s %9s %8s %8s %6s %s\n" "run" "ranks" "threads" "ensemble (s)" "speed-up" "all (s)" "CPU (s)" "load" "ensemble.csv"
base=""
run() {  # NAME RANKS THREADS COMMAND...
  local name=$1 ranks=$2 threads=$3
  shift 3
  local start end load
  load=$(cut -d' ' -f1 /proc/loadavg)  # the 1-minute load average as the run starts
  start=$(date +%s.%N)
  /usr/bin/time -f "%U %S" -o "$scratch/cpu-$name" "$@" --threads "$threads" --out "$scratch/$name" > "$scratch/out-$name" 2> /dev/null
  end=$(date +%s.%N)
  local wall cpu same
  wall=$(sed -n 's/^  wall time *\([0-9.]*\) s$/\1/p' "$scratch/out-$name")
  cpu=$(awk '{print $1 + $2}' "$scratch/cpu-$name")
  [ -z "$base" ] && base=$wall
  same=$(cmp -s "$scratch/plain-1/ensemble.csv" "$scratch/$name/ensemble.csv" && echo "identical" || echo "DIFFERS")
  printf "%-16s %6s %8s %12.2f %9.2f %8.2f %8.2f %6s %s\n" "$name" "$ranks" "$threads" "$wall" \
    "$(echo "$base / $wall" | bc -l)" "$(echo "$end - $start" | bc -l)" "$cpu" "$load" "$same"
}
run plain-1 "-" 1 "${cmd[@]}"
for ranks in 1 2; do
  for threads in 1 2; do
    run "mpirun-$ranks-$threads" "$ranks" "$threads" "${mpirun[@]}" -np "$ranks" "${cmd[@]}"
  done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
