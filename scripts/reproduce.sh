#!/usr/bin/env bash
# The main job: set-up, an optimised build, then `lpvfe reproduce`: every figure and table of the paper, with
# plots, their data and an HTML report in out/paper/index.html. Arguments go to `lpvfe reproduce`
# (e.g. --quick for a fast look, --out DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DLPVFE_BUILD_TESTS=OFF -DLPVFE_BUILD_BENCHMARKS=OFF > build.configure.log \
  || { cat build.configure.log; exit 1; }
cmake --build build -j"$(nproc)" --target lpvfe
./build/lpvfe reproduce "$@"
