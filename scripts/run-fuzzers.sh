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
# One fuzzer per core at a time (FUZZ_JOBS, default nproc): each runs for a
# fixed time, so running them side by side shortens make test.
jobs=${FUZZ_JOBS:-$(nproc)}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run_one() {  # fuzzer binary; exit status 0 when it found nothing
  local fuzzer=$1 name run_seconds scratch corpus
  name=$(basename "$fuzzer")
  run_seconds=$seconds
  if [[ $name == decode_fuzz && $run_seconds -lt 60 ]]; then run_seconds=60; fi
  scratch="$work/$name"
  mkdir -p "$scratch"
  corpus="$root/fuzz/corpus/$name"
  [[ -d "$corpus" ]] && cp -r "$corpus"/. "$scratch"/
  echo "fuzz: $name for ${run_seconds}s"
  if ! "$fuzzer" "$scratch" -max_total_time="$run_seconds" -timeout=10 -rss_limit_mb=2048 \
       -artifact_prefix="$artifacts/$name-" -print_final_stats=1 >"$scratch.log" 2>&1; then
    tail -n 60 "$scratch.log" >&2
    echo "fuzz: $name FAILED (reproducer in $artifacts)" >&2
    return 1
  fi
  grep -E "stat::number_of_executed_units" "$scratch.log" | sed "s/^/fuzz: $name: /" || true
}
# The longest first, so that the lanes finish together.
ordered=()
for fuzzer in "${fuzzers[@]}"; do [[ $(basename "$fuzzer") == decode_fuzz ]] && ordered+=("$fuzzer"); done
for fuzzer in "${fuzzers[@]}"; do [[ $(basename "$fuzzer") != decode_fuzz ]] && ordered+=("$fuzzer"); done
pids=()
failed=0
for fuzzer in "${ordered[@]}"; do
  while [[ $(jobs -rp | wc -l) -ge $jobs ]]; do wait -n || failed=1; done
  run_one "$fuzzer" &
  pids+=($!)
done
for pid in "${pids[@]}"; do wait "$pid" || failed=1; done
if [[ $failed -ne 0 ]]; then
  echo "run-fuzzers: a fuzzer failed" >&2
  exit 1
fi
