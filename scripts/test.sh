#!/usr/bin/env bash
# Builds lpvfe with warnings as errors under AddressSanitizer and UndefinedBehaviorSanitizer and runs every
# test, then fuzzes every reader for 30 s each (scripts/fuzz.sh, docs/fuzzing.md). Does all set-up on a
# fresh Debian machine (scripts/setup.sh installs the packages).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build=build-test
# -O0 Debug: fast to compile on 2 cores, asserts on; GCC 12 reports false -Wmaybe-uninitialized at -O1 and
# above inside std::regex and std::function with the sanitizers, which -Werror would turn into failures.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DLPVFE_WERROR=ON -DLPVFE_SANITIZE=ON \
  -DPython3_EXECUTABLE=/usr/bin/python3 > "$build.configure.log" || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j"$(nproc)"
# detect_leaks: CSDP and SLICOT are checked too; halt_on_error makes any report a failure.
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$build" --output-on-failure -j"$(nproc)"
bash scripts/fuzz.sh 30
