#!/usr/bin/env bash
# Deterministic instruction counts per call of the navigation filter's functions, counted by
# callgrind inside each function in turn (libm included), over bench_navigation's 10000 steps.
# Usage: bash bench/callgrind_navigation.sh [build dir]
set -euo pipefail
build=${1:-build}
steps=10000
command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 2; }
for real in double float; do
  for fn in auvmpc_navigation_predict auvmpc_navigation_correct_state \
            auvmpc_navigation_correct_sensors auvmpc_navigation_estimate; do
    out=$(mktemp)
    valgrind --tool=callgrind --toggle-collect=$fn --callgrind-out-file="$out" \
      "$build/bench/auvmpc_bench_navigation_$real" >/dev/null 2>&1
    total=$(awk '/^totals:/ {print $2}' "$out")
    rm -f "$out"
    echo "$real $fn: $((total / steps)) instructions/call"
  done
done
