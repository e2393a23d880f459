#!/usr/bin/env bash
# Deterministic instruction counts per C/GMRES update, counted by callgrind inside
# auvmpc_cgmres_update only (libm included, the benchmark's plant excluded).
# Usage: bash bench/callgrind_per_update.sh [build dir] [updates]
set -euo pipefail
build=${1:-build}
updates=${2:-2000}
command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 2; }
count() { # binary, extra arguments...
  local out; out=$(mktemp)
  valgrind --tool=callgrind --toggle-collect=auvmpc_cgmres_update --callgrind-out-file="$out" \
    "$@" >/dev/null 2>&1
  local total; total=$(awk '/^totals:/ {print $2}' "$out")
  rm -f "$out"
  echo $((total / updates))
}
for real in double float; do
  echo "$real N=25 kmax=3: $(count "$build/bench/auvmpc_bench_$real" "$updates") instructions/update"
done
for n in 10 25 50 100; do
  echo "double N=$n kmax=3: $(count "$build/bench/auvmpc_bench_n100" "$updates" "$n" 3) instructions/update"
done
