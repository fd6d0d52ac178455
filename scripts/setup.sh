#!/usr/bin/env bash
# Installs every Debian package lpvfe needs. Idempotent and quick when all is present.
set -euo pipefail
packages=(
  build-essential cmake pkg-config gfortran
  libeigen3-dev libsdp-dev libslicot-dev liblapack-dev libblas-dev libboost-dev
  libceres-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libmatio-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox libpng-dev coinor-csdp
  libopenmpi-dev openmpi-bin
  gcc-arm-none-eabi libnewlib-arm-none-eabi
  clang-14 libclang-rt-14-dev qemu-system-arm
  chromium
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
)
# zlib1g-dev: the MAT reader inflates a compressed variable's header itself (src/io/mat_precheck.h);
# gcc-arm-none-eabi, qemu-system-arm: the generated estimator on an emulated Cortex-M4 (docs/embedded.md);
# clang-14: the fuzzers (docs/fuzzing.md); chromium: the test that renders the report page (docs/report.md);
# pybind11-dev, python3-dev, python3-numpy: the Python module; python3-pytest: its tests; python3-matplotlib: its
# example (docs/python.md).
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present" >&2
  exit 0
fi
echo "setup: installing ${missing[*]}" >&2
sudo_cmd=""
[ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo_cmd apt-get update -qq
$sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done" >&2
