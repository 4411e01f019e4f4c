#!/usr/bin/env bash
# The whole ctest suite built with AddressSanitizer and UndefinedBehaviorSanitizer
# (gcc), in build-asan/ (separate from build/). Any sanitizer report fails the test it
# happens in (halt_on_error / -fno-sanitize-recover).
#   bash tools/test-sanitized.sh          # everything (~40 min on 2 cores)
#   bash tools/test-sanitized.sh --quick  # what CI runs: generator, runtime, numerics and the
#                                         # bad-input files, without the studies and without
#                                         # the tests that compile a stepper per case
set -euo pipefail
quick=0
[ "${1:-}" = "--quick" ] && quick=1
cd "$(dirname "$0")/.."
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
# Exported before the build: it runs tfem (examples) and the test binaries (discovery).
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$PWD/tools/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
start=$(date +%s)
extra=()
exclude=()
if [ "$quick" = 1 ]; then
  extra=(-DTFEM_BUILD_TOOLS=OFF -DTFEM_BUILD_EXAMPLES=OFF)
  exclude=(-E "^(Cli|Faults|BadInputCommandLine|BadInputDeterminism|runner_mock)|BadInputFile[.]singular_mass")
fi
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$flags" "${extra[@]}" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined"
cmake --build build-asan -j"$(nproc)"
built=$(date +%s)
status=0
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" "${exclude[@]}" || status=$?
end=$(date +%s)
echo "test-sanitized: build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s"
exit "$status"
