#!/usr/bin/env bash
# make bench: runs every benchmark binary in DIR (default build/release/bin)
# and prints its figures. docs/RESULTS.md records the latest run.
set -euo pipefail
dir=${1:-build/release/bin}
shopt -s nullglob
for b in "$dir"/*_bench; do
  echo "== $(basename "$b")"
  "$b" --benchmark_counters_tabular=true
done
