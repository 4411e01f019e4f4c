#!/usr/bin/env bash
# Fuzz the model reader (fuzz/fuzz_model.cpp: read_model_string + derive) with libFuzzer,
# AddressSanitizer and UndefinedBehaviorSanitizer, for SECONDS (default 600).
#   bash tools/fuzz.sh [SECONDS]
# Builds with clang++ in build-fuzz/ (separate from build/); new inputs go to
# build-fuzz/corpus/, crashes to build-fuzz/artifacts/ (keep a fixed one as a regression
# case in tests/bad_input/). Seeds: fuzz/corpus/ (the shipped models) and tests/bad_input/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}"
jobs="$(nproc)"

if ! command -v clang++ >/dev/null 2>&1 || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends clang libclang-rt-14-dev
fi

flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g"
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ -DTFEM_FUZZ=ON \
  -DTFEM_BUILD_TESTS=OFF -DTFEM_BUILD_EXAMPLES=OFF -DCMAKE_CXX_FLAGS="$flags" >/dev/null
cmake --build build-fuzz --target fuzz_model -j"$jobs"

mkdir -p build-fuzz/corpus build-fuzz/artifacts
log=build-fuzz/fuzz.log
# The first corpus directory receives new inputs; the others are read only.
status=0
symbolizer="$(command -v llvm-symbolizer || ls /usr/bin/llvm-symbolizer-* 2>/dev/null | head -n 1 || true)"
ASAN_SYMBOLIZER_PATH="$symbolizer" ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1" \
LSAN_OPTIONS="suppressions=$PWD/tools/lsan.supp:print_suppressions=0" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
  build-fuzz/fuzz/fuzz_model -max_total_time="$seconds" -timeout=25 -rss_limit_mb=4096 -max_len=4096 \
  -dict=fuzz/toml.dict -artifact_prefix=build-fuzz/artifacts/ -print_final_stats=1 \
  build-fuzz/corpus fuzz/corpus tests/bad_input >"$log" 2>&1 || status=$?

echo "== last coverage lines ($log)"
grep -E '^#[0-9]+' "$log" | tail -n 3
grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb|new_units_added)' "$log" || true
if [ "$status" -ne 0 ]; then
  echo "== libFuzzer stopped with status $status: a crash, leak, timeout or sanitizer report"
  grep -E 'ERROR|SUMMARY|Test unit written|deadly|timeout' "$log" | head -n 20
  ls -l build-fuzz/artifacts/
fi
exit "$status"
