#!/usr/bin/env bash
# The install test (docs/install.md): install the build into a prefix, move the prefix, and check that
#   1. the moved lpvfe runs from elsewhere with its built-in data, LPVFE_DATA_DIR unset and set, and records
#      built-in files by name (no path of this machine in its outputs);
#   2. no installed file contains the source or the build directory;
#   3. examples/consumer builds against the moved prefix and its alpha_hat equals `lpvfe estimate`'s;
#   4. lpvfe::runtime's link interface (lpvfeTargets.cmake) names nothing of the synthesis side, nor does the
#      consumer's executable;
#   5. with the Python module built: `import lpvfe` from the moved prefix finds its data there (not in the
#      source tree) and its estimate equals the installed CLI's, bit for bit.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR SANITIZE(ON|OFF) CXX_COMPILER [COMPILER_LAUNCHER]
set -euo pipefail
build=$(cd "$1" && pwd -P)
source_dir=$(cd "$2" && pwd -P)
sanitize=$3
cxx=$4
launcher=${5:-}
work=$(mktemp -d "${TMPDIR:-/tmp}/lpvfe-install-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "install test: FAILED: $*" >&2; exit 1; }
step() { echo "install test: $*"; }

step "cmake --install into $work/a, then moved to $work/moved"
cmake --install "$build" --prefix "$work/a" > "$work/install.log" || { cat "$work/install.log"; fail "cmake --install"; }
mv "$work/a" "$work/moved"
prefix=$work/moved
lpvfe=$prefix/bin/lpvfe
[ -x "$lpvfe" ] || fail "no $lpvfe"
for folder in vehicles designs scenarios campaigns; do
  [ -d "$prefix/share/lpvfe/$folder" ] || fail "no share/lpvfe/$folder"
done
for file in share/doc/lpvfe/LICENSE share/doc/lpvfe/COPYING.md include/lpvfe/version.h include/lpvfe/kernel/lpvfe_kernel.h \
            lib/pkgconfig/lpvfe-runtime.pc lib/cmake/lpvfe/lpvfeConfig.cmake; do
  [ -f "$prefix/$file" ] || fail "no $file in the prefix"
done

# 1. The moved tree runs from a directory that is neither the source nor the build tree.
run=$work/run
mkdir -p "$run"
cd "$run"
unset LPVFE_DATA_DIR
printf '[verification]\npoints = 51\n' > coarse.toml  # a coarse check of the design: the test's time
step "lpvfe design (the built-in soben-car), LPVFE_DATA_DIR unset"
"$lpvfe" design --config coarse.toml -o gains.toml --json > design.json 2> design.log || { cat design.log; fail "design"; }
grep -q '^file = "soben-car"$' gains.toml || fail "the gains file does not name its vehicle 'soben-car': $(grep '^file' gains.toml)"
# A short scenario from the installed paper-appendix-a, in a data directory of its own: found by name through
# LPVFE_DATA_DIR, its vehicle "soben-car" through the executable's share/lpvfe (the list's last entry).
mkdir -p data/scenarios
sed -e 's/^duration = .*/duration = 6.0/' -e 's/^t_start = .*/t_start = 3.0/' -e 's/^window = .*/window = [1.0, 6.0]/' \
    -e 's/^steps = .*/steps = [[0.0, 0.25]]/' "$prefix/share/lpvfe/scenarios/paper-appendix-a.toml" > data/scenarios/short.toml
step "lpvfe simulate short (LPVFE_DATA_DIR=$run/data)"
LPVFE_DATA_DIR=$run/data "$lpvfe" simulate short --gains gains.toml -o run.csv --json > simulate.json 2> simulate.log ||
  { cat simulate.log; fail "simulate by a name in LPVFE_DATA_DIR"; }
grep -q '"scenario":"short"' simulate.json || fail "simulate's summary does not name the scenario 'short': $(head -c 300 simulate.json)"
# Without LPVFE_DATA_DIR the name is unknown, and the message says where it looked and about LPVFE_DATA_DIR.
set +e
"$lpvfe" simulate short -o never.csv 2> unknown.log
code=$?
set -e
[ "$code" = 2 ] || fail "an unknown scenario exits $code, not 2"
grep -q -F "$prefix/share/lpvfe" unknown.log && grep -q "LPVFE_DATA_DIR" unknown.log || fail "unclear unknown-scenario message: $(cat unknown.log)"
# With LPVFE_DATA_DIR naming a copy of the data, a built-in name resolves there first.
cp -r "$prefix/share/lpvfe" "$work/data-copy"
LPVFE_DATA_DIR=$work/data-copy "$lpvfe" design --config coarse.toml -o gains-copy.toml 2> design-copy.log || { cat design-copy.log; fail "design with LPVFE_DATA_DIR"; }
grep -q '^file = "soben-car"$' gains-copy.toml || fail "the gains file made with LPVFE_DATA_DIR does not name 'soben-car'"
step "lpvfe estimate on the simulated log"
"$lpvfe" estimate --gains gains.toml --data run.csv -o cli-estimate.csv 2> estimate.log || { cat estimate.log; fail "estimate"; }
for output in gains.toml gains-copy.toml design.json simulate.json run.csv cli-estimate.csv; do
  if grep -q -F -e "$source_dir" -e "$build" -e "$prefix" -e "$work/data-copy" "$output"; then
    fail "$output records a directory of this machine: $(grep -o -F -e "$source_dir" -e "$build" -e "$prefix" "$output" | head -1)"
  fi
done

# 2. No installed file names the source or the build directory.
step "scan of the installed files for $source_dir and $build"
scan_text=(-e "$source_dir" -e "$build")
found=$(grep -r -a -l -F "${scan_text[@]}" "$prefix" || true)
if [ -n "$found" ] && [ "$sanitize" = ON ]; then
  # GCC 12 writes the compiled file's path as given into the AddressSanitizer and UndefinedBehaviorSanitizer
  # data, ignoring -ffile-prefix-map: in a sanitizer build, only the object code may hold the source path.
  found=$(for f in $found; do
    magic=$(head -c 7 "$f" | tr -d '\0')  # read whole by tr: no early exit, so no SIGPIPE under pipefail
    [[ $magic == $'\x7fELF'* || $magic == '!<arch>'* ]] || echo "$f"
  done)
  grep -r -a -l -F -e "$build/" "$prefix" > /dev/null && found="$found $(grep -r -a -l -F -e "$build/" "$prefix")"
  step "(sanitizer build: the binaries' source file names are not checked, GCC 12 keeps them)"
fi
[ -z "${found// /}" ] || fail "installed files name the source or build directory: $found"

# 3. The consumer against the moved prefix.
step "examples/consumer built against $prefix"
flags=()
if [ "$sanitize" = ON ]; then
  flags=(-DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined")
fi
[ -n "$launcher" ] && flags+=(-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher")
cmake -S "$source_dir/examples/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
      -DCMAKE_PREFIX_PATH="$prefix" "${flags[@]}" > "$work/consumer-configure.log" 2>&1 ||
  { cat "$work/consumer-configure.log"; fail "configuring the consumer"; }
cmake --build "$work/consumer" -j2 > "$work/consumer-build.log" 2>&1 || { cat "$work/consumer-build.log"; fail "building the consumer"; }
"$work/consumer/lpvfe_consumer" gains.toml run.csv consumer-estimate.csv > consumer.out 2> consumer.log ||
  { cat consumer.log; fail "running the consumer"; }
grep -q "alpha_hat_lpv" consumer.out || fail "the consumer printed no alpha_hat: $(cat consumer.out)"
/usr/bin/python3 - cli-estimate.csv consumer-estimate.csv <<'PY' || fail "the consumer's alpha_hat differs from lpvfe estimate's"
import csv, sys
def column(path):
    with open(path) as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith('#')]
    i = rows[0].index('alpha_hat_lpv')
    return [r[i] for r in rows[1:]]
cli, consumer = column(sys.argv[1]), column(sys.argv[2])
print(f"install test: alpha_hat_lpv: {len(cli)} CLI samples, {len(consumer)} consumer samples, "
      f"{sum(a != b for a, b in zip(cli, consumer))} differ")
sys.exit(0 if cli == consumer and len(cli) > 1000 else 1)
PY

# 4. The run-time target's link interface: no synthesis module, no SLICOT, no CSDP.
step "lpvfe::runtime's link interface"
targets=$(cat "$prefix"/lib/cmake/lpvfe/lpvfeTargets*.cmake)
runtime_modules="runtime kernel vehicle estimation io ident sim codegen report control workflow"
for module in $runtime_modules; do
  # Here-strings, not pipes into early-exiting readers: under `set -o pipefail` a writer killed by SIGPIPE
  # (awk's exit, grep -q's first match) failed the assignment and ended the test silently, now and then.
  block=$(awk -v t="set_target_properties(lpvfe::$module PROPERTIES" 'index($0, t) == 1 {on = 1} on {print} on && /^\)/ {on = 0}' <<< "$targets")
  [ -n "$block" ] || fail "lpvfe::$module is not exported"
  links=$(printf '%s\n' "$block" | grep 'INTERFACE_LINK_LIBRARIES' || true)
  if grep -q -i -E 'slicot|libsdp|csdp|lpvfe::(lti|lmi|lpv|stress|workflow_design|campaign)([^a-z_]|$)' <<< "$links"; then
    fail "lpvfe::$module links the synthesis side: $links"
  fi
done
consumer_libraries=$(ldd "$work/consumer/lpvfe_consumer")
if grep -q -i -E 'slicot|libsdp' <<< "$consumer_libraries"; then
  fail "the consumer loads SLICOT or CSDP: $(ldd "$work/consumer/lpvfe_consumer" | grep -i -E 'slicot|libsdp')"
fi
step "pkg-config lpvfe-runtime from the moved prefix"
pc=$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs lpvfe-runtime) || fail "pkg-config lpvfe-runtime"
include_dir=""
for word in $pc; do
  if [[ $word == -I* ]]; then include_dir=${word#-I}; break; fi
done
[ "$(cd "$include_dir" && pwd -P)" = "$(cd "$prefix/include" && pwd -P)" ] || fail "lpvfe-runtime.pc's -I is $include_dir, not the moved prefix's"
if grep -q -i -E 'slicot|-lsdp|lpvfe_(lti|lmi|lpv|stress|workflow_design|campaign)' <<< "$pc"; then
  fail "lpvfe-runtime.pc names the synthesis side: $pc"
fi

# 5. The Python module from the moved prefix.
package=$prefix/lib/python3/dist-packages
if [ -d "$package/lpvfe" ]; then
  step "import lpvfe from $package"
  python_env=(PYTHONPATH="$package")
  if [ "$sanitize" = ON ]; then  # the extension is instrumented: python3 needs the runtimes first
    python_env+=(LD_PRELOAD="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libubsan.so)" ASAN_OPTIONS=detect_leaks=0)
  fi
  env "${python_env[@]}" /usr/bin/python3 - "$prefix" gains.toml run.csv cli-estimate.csv <<'PY' || fail "the installed Python module"
import os, sys
import numpy as np
import lpvfe
prefix, gains, log, cli = sys.argv[1:]
assert os.path.realpath(lpvfe.__file__).startswith(os.path.realpath(prefix)), lpvfe.__file__
dirs = [os.path.realpath(d) for d in lpvfe.data_dirs()]
assert os.path.realpath(os.path.join(prefix, "share", "lpvfe")) in dirs, dirs
run = lpvfe.estimate(gains, lpvfe.read_log(log))
expected = lpvfe.read_log(cli)["alpha_hat_lpv"]
same = np.array_equal(run["alpha_hat_lpv"].view(np.uint64), expected.view(np.uint64))
print(f"install test: the installed module's alpha_hat_lpv equals the CLI's: {same} ({len(expected)} samples)")
sys.exit(0 if same else 1)
PY
fi
step "passed"
