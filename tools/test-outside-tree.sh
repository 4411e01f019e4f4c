#!/usr/bin/env bash
# tfem used from outside its tree, the two ways the README shows, as CI runs them:
#  1. installed: cmake --install, then examples/pendulum_app as a project of its own with
#     find_package(tfem CONFIG REQUIRED), and `tfem run` from the installed prefix;
#  2. from the sources: examples/pendulum_app with add_subdirectory(<tfem source tree>).
# The example is copied out of the tree first, so nothing can reach into the tree by a
# relative path. Needs a build (bash tools/setup.sh; another build folder: TFEM_BUILD_DIR=...).
#   bash tools/test-outside-tree.sh
set -euo pipefail
cd "$(dirname "$0")/.."
src=$PWD
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
jobs=-j"$(nproc)"
cp -r examples/pendulum_app "$work/app"

echo "== 1. installed tfem, find_package(tfem CONFIG REQUIRED)"
cmake --install "${TFEM_BUILD_DIR:-build}" --prefix "$work/prefix" >/dev/null
cmake -S "$work/app" -B "$work/with-installed" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix"
cmake --build "$work/with-installed" "$jobs"
"$work/with-installed/pendulum_app"
# The installed tfem runs a model without the build tree (its runtime, runner and models
# come from the prefix; its cache is a fresh one).
TFEM_CACHE_DIR="$work/cache" "$work/prefix/bin/tfem" run "$work/prefix/share/tfem/models/pendulum.toml" \
  --k 2 --quadrature gauss:2 --T 10 --out "$work/run"
grep -q '"status": "ok"' "$work/run/summary.json"

echo "== 2. tfem's source tree, add_subdirectory"
# Built unoptimised, without debug info (build type None: no flags of its own), unlike
# route 1: what this route proves is that the tree configures, builds the generator and
# generates and compiles the stepper as a subdirectory from a clean state, which does not
# depend on the optimisation level, while -O3 cost a third of the route's CPU time (223 ->
# 150 s for the whole route, mostly the GiNaC- and toml11-heavy generator sources;
# docs/ci.md). The app still runs the generated stepper; -O3 is built and tested by
# tools/test.sh.
cmake -S "$work/app" -B "$work/with-sources" -DCMAKE_BUILD_TYPE=None -DTFEM_SOURCE_DIR="$src"
cmake --build "$work/with-sources" "$jobs"
"$work/with-sources/pendulum_app"
echo "outside-tree builds: ok"
