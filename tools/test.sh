#!/usr/bin/env bash
# The whole test suite (GoogleTest through ctest). Builds first if needed.
#   bash tools/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
[ -d build ] || cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
