#!/usr/bin/env bash
# The whole ctest suite built with AddressSanitizer and UndefinedBehaviorSanitizer
# (gcc), in build-asan/ (separate from build/). Any sanitizer report fails the test it
# happens in (halt_on_error / -fno-sanitize-recover). CI runs this after tools/test.sh.
#   bash tools/test-sanitized.sh
# The study, bench and stress programs are not built (TFEM_BUILD_TOOLS=OFF): they hold
# no tests, and building Boost.Odeint and SUNDIALS drivers under ASan costs minutes.
# TFEM_ITERATION_TEST_FEW_SCHEMES: tests/numerics/test_iterations.cpp runs one scheme of each
# form instead of every shipped one (the plain suite runs them all).
# TFEM_LU_TEST_FEW_SIZES: tests/runtime/test_fixed_size_lu.cpp checks fixed_size_lu at
# a subset of its sizes here (every size is its own unrolled template instances, which
# compile slowly under the sanitizers); the plain build (tools/test.sh) checks them all.
# Optimisation and debug info: -O1 -g1 instead of RelWithDebInfo's -O2 -g. The sanitizers
# need line tables only, for file:line in their stack traces (-g1 has them: a deliberate
# heap overflow and signed overflow built with these flags report file:line, inlined
# frames included), not the types and variables of -g; ASan asks for -O1 or higher for
# reasonable speed. Per translation unit this takes 0.5-0.7 of the CPU time of -O2 -g
# (docs/ci.md has the measured CPU seconds and the command that measured them).
# Steppers that `tfem run` compiles during the end-to-end tests are compiled with the
# runner cache's own flags (docs/runner-flags.md; not sanitized); the same runtime and
# runner code is also compiled into the sanitized test binaries (test_numerics,
# tfem_runner_mock).
set -euo pipefail
cd "$(dirname "$0")/.."
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
# Exported before the build: it runs tfem (examples) and the test binaries (discovery).
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$PWD/tools/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
start=$(date +%s)
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCMAKE_CXX_FLAGS="$flags" -DTFEM_BUILD_TOOLS=OFF -DTFEM_BUILD_EXAMPLES=ON \
  -DTFEM_LU_TEST_FEW_SIZES=ON -DTFEM_ITERATION_TEST_FEW_SCHEMES=ON \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined"
cmake --build build-asan -j"$(nproc)"
built=$(date +%s)
status=0
# Left out here (the plain suite runs them): four end-to-end tests that spend their minutes
# compiling unsanitized runners with the system compiler for many schemes; what they run of
# the sanitized generator and runner library, the other end-to-end tests run too. Also left
# out: the two ensemble tests of the Lyapunov indicator's values (a runner each, and long
# runs of the unsanitized stepper); the ensemble's threads and failed members, in the
# sanitized runner library, are tested here by the other two.
skip='^(ModelNames\.EmitterAndKeywordNamesAreOrdinaryNames|Plot\.WritesThePngsOfARun|Compare\.TableReferenceErrorAndEnergyPlot|RunInputs\.DtOutEvaluatesTheElementPolynomial|Ensemble\.HarmonicOscillatorIndicatorIsZero|Ensemble\.ChaoticHenonHeilesOrbitHasAPositiveIndicator)$'
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -E "$skip" -LE mpi || status=$?
# The mpirun tests (label mpi) again without LeakSanitizer, every other check on: OpenMPI's
# MPI_Init and MPI_Finalize leave about 120 kB in 3350 allocations per rank (libmpi,
# libopen-pal and the components it loads and unloads again, so that most stacks end in
# "<unknown module>" and no suppression can name them); measured, nothing else is reported.
# The ensemble code they run is the objects the other ensemble tests check with leaks on.
ASAN_OPTIONS="${ASAN_OPTIONS/detect_leaks=1/detect_leaks=0}" \
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -L mpi || status=$?
end=$(date +%s)
echo "test-sanitized: build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s"
exit "$status"
