#!/usr/bin/env bash
# The main job: set-up, an optimised build, then the paper's simulation scenario with the built-in defaults.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DLPVFE_BUILD_TESTS=OFF -DLPVFE_BUILD_BENCHMARKS=OFF > build.configure.log \
  || { cat build.configure.log; exit 1; }
cmake --build build -j"$(nproc)" --target lpvfe
mkdir -p out/paper
./build/lpvfe design -o out/paper/gains.toml --json > out/paper/design.json
./build/lpvfe analyze out/paper/gains.toml --out out/paper/analysis
./build/lpvfe simulate scenarios/paper-sim.toml --gains out/paper/gains.toml -o out/paper/paper-sim.csv --json "$@"
