#!/usr/bin/env bash
# Regenerates generated/ from generated/manifest.txt with the given tfem binary,
# or with --check compares byte for byte and fails on any difference.
#   tools/regenerate.sh build/generator/tfem           # rewrite generated/
#   tools/regenerate.sh build/generator/tfem --check   # what the golden test runs
set -euo pipefail
tfem=$(realpath "$1")
mode=${2:-write}
cd "$(dirname "$0")/.."
status=0
while read -r model k quad; do
  [[ -z "$model" || "$model" == \#* ]] && continue
  name=$(basename "$model" .toml)
  out="generated/${name}_k${k}_${quad//[:-]/_}.hpp"
  if [[ "$mode" == "--check" ]]; then
    tmp=$(mktemp)
    "$tfem" gen "$model" --k "$k" --quadrature "$quad" -o "$tmp" 2>/dev/null
    if ! cmp -s "$tmp" "$out"; then
      echo "DIFFERS: $out (regenerate with tools/regenerate.sh)"; diff "$out" "$tmp" | head -20 || true; status=1
    else
      echo "identical: $out"
    fi
    rm -f "$tmp"
  else
    "$tfem" gen "$model" --k "$k" --quadrature "$quad" -o "$out"
  fi
done < generated/manifest.txt
exit $status
