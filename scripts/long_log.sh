#!/usr/bin/env bash
# Writes a long log for the streaming measurement of docs/benchmarks.md to stdout: the first 60 s (60000
# rows) of a 1 kHz `lpvfe simulate` run (t, z_def, zs_ddot, d_c, alpha) repeated for HOURS hours with a
# continuous time column. Usage: scripts/long_log.sh RUN.csv HOURS > long.csv
set -euo pipefail
run=$1
hours=$2
awk -F, -v hours="$hours" '
  NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; print "t,z_def,zs_ddot,d_c,alpha"; next }
  NR <= 60001 { row[NR - 2] = $(col["z_def"]) "," $(col["zs_ddot"]) "," $(col["d_c"]) "," $(col["alpha"]) }
  END {
    n = hours * 3600000
    for (k = 0; k < n; ++k) printf "%.3f,%s\n", k / 1000, row[k % 60000]
  }' "$run"
