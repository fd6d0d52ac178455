#!/usr/bin/env bash
# Builds lpvfe with warnings as errors under AddressSanitizer and UndefinedBehaviorSanitizer and runs every
# test, then fuzzes every reader for 30 s each (scripts/fuzz.sh, docs/fuzzing.md). Does all set-up on a
# fresh Debian machine (scripts/setup.sh installs the packages).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build=build-test
# The build below takes about 4.3 GB (pytest's files included) and the fuzzers' build 0.4 GB: say so
# before the compiler fails half-way.
need_kib=$((5 * 1024 * 1024))
free_kib=$(df -Pk . | awk 'NR == 2 { print $4 }')
if [ "$free_kib" -lt "$need_kib" ] && [ ! -d "$build" ]; then
  echo "scripts/test.sh: $(pwd) has $((free_kib / 1024)) MiB free; the test and fuzzer builds need about 5 GiB" >&2
  exit 1
fi
# -O0 Debug: fast to compile on 2 cores, asserts on; GCC 12 reports false -Wmaybe-uninitialized at -O1 and
# above inside std::regex and std::function with the sanitizers, which -Werror would turn into failures.
# -g1: line tables only, enough for the sanitizers' stack traces with file and line. Full -g with the
# benchmarks made this build 8.8 GB, which filled a CI machine's disk; -g1 without them 4.7 GB, and
# executables without PIE (CMakeLists.txt, LPVFE_SANITIZE) 3.95 GB, with pytest's 0.35 GB now kept here
# too. The benchmarks are not built: no test runs them, and sanitized -O0 timings would mean nothing
# (docs/benchmarks.md builds Release).
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DLPVFE_WERROR=ON -DLPVFE_SANITIZE=ON \
  -DCMAKE_C_FLAGS_DEBUG=-g1 -DCMAKE_CXX_FLAGS_DEBUG=-g1 -DCMAKE_Fortran_FLAGS_DEBUG=-g1 \
  -DLPVFE_BUILD_BENCHMARKS=OFF -DPython3_EXECUTABLE=/usr/bin/python3 > "$build.configure.log" ||
  { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j"$(nproc)"
# detect_leaks: CSDP and SLICOT are checked too; halt_on_error makes any report a failure.
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$build" --output-on-failure -j"$(nproc)"
bash scripts/fuzz.sh 30
