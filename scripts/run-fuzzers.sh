#!/usr/bin/env bash
# Runs every libFuzzer binary in DIR (default build/fuzz/bin) for SECONDS each
# (default 30; the decoder, which faces untrusted bytes, at least 60) on a scratch copy of its committed corpus fuzz/corpus/<name>/.
# Fails on the first finding (crash, leak, timeout, out-of-memory); the
# reproducer is kept in build/fuzz/artifacts/.
set -euo pipefail
dir=${1:-build/fuzz/bin}
seconds=${2:-30}
root=$(cd "$(dirname "$0")/.." && pwd)
artifacts="$root/build/fuzz/artifacts"
mkdir -p "$artifacts"
shopt -s nullglob
fuzzers=("$dir"/*_fuzz)
if [[ ${#fuzzers[@]} -eq 0 ]]; then
  echo "run-fuzzers: no fuzz targets in $dir" >&2
  exit 1
fi
for fuzzer in "${fuzzers[@]}"; do
  name=$(basename "$fuzzer")
  run_seconds=$seconds
  if [[ $name == decode_fuzz && $run_seconds -lt 60 ]]; then run_seconds=60; fi
  scratch=$(mktemp -d)
  trap 'rm -rf "$scratch"' EXIT
  corpus="$root/fuzz/corpus/$name"
  [[ -d "$corpus" ]] && cp -r "$corpus"/. "$scratch"/
  echo "fuzz: $name for ${run_seconds}s"
  if ! "$fuzzer" "$scratch" -max_total_time="$run_seconds" -timeout=10 -rss_limit_mb=2048 \
       -artifact_prefix="$artifacts/$name-" -print_final_stats=1 >"$scratch.log" 2>&1; then
    tail -n 60 "$scratch.log" >&2
    echo "fuzz: $name FAILED (reproducer in $artifacts)" >&2
    exit 1
  fi
  grep -E "stat::number_of_executed_units" "$scratch.log" | sed "s/^/fuzz: $name: /" || true
  rm -rf "$scratch" "$scratch.log"
  trap - EXIT
done
