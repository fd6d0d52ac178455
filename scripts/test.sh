#!/usr/bin/env bash
# Builds lpvfe with warnings as errors under AddressSanitizer and UndefinedBehaviorSanitizer and runs every
# test. Does all set-up on a fresh Debian machine (scripts/setup.sh installs the packages).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build=build-test
# -O1 without debug information: the sanitizer build compiles fast enough on 2 cores and keeps asserts.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O1 -DCMAKE_C_FLAGS_DEBUG=-O1 -DLPVFE_WERROR=ON -DLPVFE_SANITIZE=ON \
  -DPython3_EXECUTABLE=/usr/bin/python3 > "$build.configure.log" || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j"$(nproc)"
# detect_leaks: CSDP and SLICOT are checked too; halt_on_error makes any report a failure.
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$build" --output-on-failure -j"$(nproc)"
