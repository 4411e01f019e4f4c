#!/usr/bin/env bash
# The ensemble under ThreadSanitizer: the runner `tfem ensemble` builds for Henon-Heiles,
# compiled here by hand with -fsanitize=thread (the runner library's sources included, not
# the prebuilt library), then run on 2 threads over a grid (uniform steps), over samples
# with failing members (a NaN, an escape) and with step size control (the neighbours on
# the reference's nodes). Any data race fails the script (halt_on_error). About 1.5 min.
#   bash tools/ensemble-tsan.sh [build/generator/tfem]
set -euo pipefail
cd "$(dirname "$0")/.."
tfem=$(realpath "${1:-build/generator/tfem}")
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
export TFEM_CACHE_DIR="$scratch/cache"
"$tfem" ensemble models/henon_heiles.toml --grid q2=0:0:1 --T 0 --quiet --out "$scratch/warm"  # writes scheme.hpp
scheme_dir=$(dirname "$(ls "$scratch"/cache/henon_heiles-*/scheme.hpp)")
eigen=$(pkg-config --cflags-only-I eigen3 2> /dev/null || echo -I/usr/include/eigen3)
${CXX:-g++} -std=c++17 -O1 -g -fsanitize=thread -DNDEBUG -I runtime $eigen -I "$scheme_dir" \
  -DTFEM_SCHEME_HEADER='"scheme.hpp"' -DTFEM_SCHEME=tfem_generated::cached::scheme \
  runtime/runner/scheme_main.cpp runtime/runner/runner_main.cpp runtime/runner/ensemble.cpp \
  runtime/runner/ensemble_members.cpp runtime/runner/ensemble_rows.cpp runtime/runner/ensemble_journal.cpp \
  runtime/runner/ensemble_no_mpi.cpp runtime/runner/lyapunov.cpp -pthread -o "$scratch/runner"
export TSAN_OPTIONS="halt_on_error=1"
printf 'q2,p2,E0\n0.1,0,0.125\nnan,0,0.125\n0.3,0,0.1666666\n-0.2,0.05,0.125\n' > "$scratch/samples.csv"
"$scratch/runner" --h 0.1 --T 100 --grid "q2=-0.2:0.4:6,p2=-0.1:0.1:4" --threads 2 --quiet --out "$scratch/grid"
status=0
"$scratch/runner" --h 0.1 --T 200 --samples "$scratch/samples.csv" --threads 2 --quiet --out "$scratch/samples" || status=$?
[ "$status" -eq 3 ] || { echo "ensemble-tsan: expected exit status 3 (failed members), got $status"; exit 1; }
"$scratch/runner" --h 0.1 --T 100 --tol 1e-8 --grid "q2=-0.2:0.2:3,p2=0:0.1:2" --threads 2 --quiet --out "$scratch/tol"
echo "ensemble-tsan: no data race in 3 ensembles on 2 threads"
