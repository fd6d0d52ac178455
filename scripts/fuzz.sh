#!/usr/bin/env bash
# Fuzzes every reader with libFuzzer (docs/fuzzing.md): builds the harnesses with clang-14 under
# AddressSanitizer and UndefinedBehaviorSanitizer, then runs each for SECONDS (default 30) on a scratch copy
# of its seed corpus (fuzz/corpus/<reader>, plus fuzz/regressions/<reader>: every input a run ever found),
# as many at once as there are cores. Any crash, sanitizer report, leak or reader exception other than
# lpvfe::InputError fails the script and leaves the input in out/fuzz/<reader>-*.
#   bash scripts/fuzz.sh [SECONDS] [READER ...]     (readers: the fuzz/*_fuzzer.cpp names; default all)
# The MAT harness is in the default set again since lpvfe checks a MAT file's structure before matio parses it
# (src/io/mat_precheck.h; matio 1.5 allocates what a corrupt header declares: docs/fuzzing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
readers=("$@")
[ ${#readers[@]} -gt 0 ] || readers=(scenario vehicle design_config gains csv mat campaign stress_campaign)
# Per-harness libFuzzer options. gains: inputs up to 32 KB, so mutations start from the 21 KB coarse-grid seed
# (libFuzzer's default -max_len is the largest seed, the 200 KB default design, which made each execution
# 10 times slower); that seed is loaded truncated then, and read whole by the unit tests.
declare -A options=([gains]="-max_len=32768")
build=build-fuzz
CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLPVFE_FUZZ=ON \
  -DLPVFE_BUILD_TESTS=OFF -DLPVFE_BUILD_BENCHMARKS=OFF -DLPVFE_MPI=OFF > "$build.configure.log" ||
  { cat "$build.configure.log"; exit 1; }
cmake --build "$build" --target lpvfe_fuzzers -j"$(nproc)"
mkdir -p out/fuzz
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
run() {
  local reader=$1 corpus=("fuzz/corpus/$1")
  [ -d "fuzz/regressions/$1" ] && corpus+=("fuzz/regressions/$1")
  mkdir -p "$scratch/$reader"
  # shellcheck disable=SC2086 # the options are words
  if "$build/fuzz/${reader}_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 ${options[$reader]:-} \
      -artifact_prefix="out/fuzz/$reader-" "$scratch/$reader" "${corpus[@]}" > "$scratch/$reader.log" 2>&1; then
    echo "fuzz: $reader: $(grep -Eo 'Done [0-9]+ runs in [0-9]+ second' "$scratch/$reader.log" | tail -1)s, no finding"
  else
    echo "fuzz: $reader: FINDING (input in out/fuzz/$reader-*); the log:" >&2
    tail -40 "$scratch/$reader.log" >&2
    return 1
  fi
}
failed=0
jobs=$(nproc)
pids=()
for reader in "${readers[@]}"; do
  run "$reader" & pids+=($!)
  if [ ${#pids[@]} -ge "$jobs" ]; then
    wait "${pids[0]}" || failed=1
    pids=("${pids[@]:1}")
  fi
done
for pid in "${pids[@]}"; do wait "$pid" || failed=1; done
exit $failed
