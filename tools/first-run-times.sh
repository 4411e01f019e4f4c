#!/usr/bin/env bash
# Wall time of a first and a second `tfem run` of a model's scene, with an empty runner
# cache (what a user waits for before the first result; docs/first-run.md). The runtime's
# precompiled header comes from the build tree, as after tools/setup.sh; with --cold-pch
# it is rebuilt too (its one-off cost).
#   bash tools/first-run-times.sh [build/generator/tfem] [--cold-pch]
set -euo pipefail
cd "$(dirname "$0")/.."
tfem=$(realpath "${1:-build/generator/tfem}")
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
export TFEM_CACHE_DIR="$scratch/cache"
[ "${2:-}" = "--cold-pch" ] && export TFEM_PCH_DIR="$scratch/pch"
seconds() { local s e; s=$(date +%s.%N); "$@" > /dev/null 2>&1; e=$(date +%s.%N); echo "$e - $s" | bc; }
printf "%-36s %10s %10s\n" "run" "first (s)" "second (s)"
for spec in "pendulum" "double_pendulum" "solar_system --k 2"; do
  read -r model args <<< "$spec"
  cmd=("$tfem" run "models/$model.toml" $args --quiet --out "$scratch/out")
  first=$(seconds "${cmd[@]}")
  second=$(seconds "${cmd[@]}")
  printf "%-36s %10.2f %10.2f\n" "$model $args" "$first" "$second"
done
