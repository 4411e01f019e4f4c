#!/usr/bin/env bash
# The whole ctest suite built with AddressSanitizer and UndefinedBehaviorSanitizer
# (gcc), in build-asan/ (separate from build/). Any sanitizer report fails the test it
# happens in (halt_on_error / -fno-sanitize-recover).
#   bash tools/test-sanitized.sh
set -euo pipefail
cd "$(dirname "$0")/.."
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
start=$(date +%s)
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined"
cmake --build build-asan -j"$(nproc)"
built=$(date +%s)
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" || status=$?
end=$(date +%s)
echo "test-sanitized: build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s"
exit "$status"
