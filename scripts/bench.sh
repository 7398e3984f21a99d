#!/usr/bin/env bash
# make bench: the micro-benchmarks (Google Benchmark), then the
# rate-distortion curves (nmc rd, against Draco and the parametric remesh) on
# dinosaur, skull, venus, horse, bunny and feline from ../shared, and the
# end-to-end speed on venus for nmc and Draco. Writes docs/rd/<mesh>/
# (rd.csv, rd.svg, rd.json), docs/rd/speed.txt, and regenerates the block
# between the rd markers of docs/RESULTS.md (scripts/rd-report.py).
# Usage: scripts/bench.sh [BIN_DIR] [MESH_DIR]   (BENCH_MICRO=0 skips the micro-benchmarks)
set -euo pipefail
dir=${1:-build/release/bin}
root=$(cd "$(dirname "$0")/.." && pwd)
meshes=${2:-$root/../shared/data/meshes}
nmc="$dir/nmc"
shopt -s nullglob
if [[ "${BENCH_MICRO:-1}" != 0 ]]; then
  for b in "$dir"/*_bench; do
    echo "== $(basename "$b")"
    "$b" --benchmark_counters_tabular=true
  done
  # The decodes again with the allocator policy the nmc command sets
  # (apps/cli/main.cpp: freed memory kept, blocks up to 32 MiB from the
  # heap), here through glibc's tunables: without it, each decode faults in
  # its memory afresh (the "faults" column), at about 9 us a page on the
  # project's virtual machines.
  if [[ -x "$dir/codec_bench" ]]; then
    echo "== codec_bench, decodes, allocator keeping freed memory (as nmc)"
    GLIBC_TUNABLES=glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=1073741824 \
      "$dir/codec_bench" --benchmark_filter='BM_Decode' --benchmark_counters_tabular=true
  fi
fi
if [[ ! -d "$meshes" ]]; then
  echo "bench: $meshes is absent: no rate-distortion curves (they need the shared meshes)" >&2
  exit 0
fi
out="$root/docs/rd"
mkdir -p "$out"
# nmc rd runs from the repository's root with a relative output directory,
# so that the csv and svg paths of the committed rd.json files do not name
# the clone the benchmark ran in.
nmc_abs=$(cd "$(dirname "$nmc")" && pwd)/$(basename "$nmc")
meshes_abs=$(cd "$meshes" && pwd)
for name in dinosaur skull venus horse bunny feline; do
  mesh="$meshes_abs/$name.off"
  [[ -f "$mesh" ]] || { echo "bench: $mesh absent, skipped" >&2; continue; }
  echo "== nmc rd $name"
  mkdir -p "$out/$name"
  (cd "$root" && "$nmc_abs" rd "$mesh" -o "docs/rd/$name" --peers draco,parametric --json --quiet) > "$out/$name/rd.json.tmp"
  mv "$out/$name/rd.json.tmp" "$out/$name/rd.json"
done

# Speed on venus: wall seconds and peak resident memory (GNU time).
venus="$meshes/venus.off"
if [[ -f "$venus" ]]; then
  work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
  measure() {  # label, command...
    local label=$1; shift
    /usr/bin/time -f "%e %M" -o "$work/time" "$@" >/dev/null 2>"$work/err" || { cat "$work/err" >&2; exit 1; }
    read -r seconds kb < "$work/time"
    printf "%-34s %8.2f s %8.1f MB\n" "$label" "$seconds" "$(awk -v k="$kb" 'BEGIN { print k / 1024 }')"
  }
  {
    measure "nmc encode (remesh + code)" "$nmc" encode -q "$venus" -o "$work/venus.nmc"
    measure "nmc decode (whole stream)" "$nmc" decode -q "$work/venus.nmc" -o "$work/venus-nmc.ply"
    printf "%-34s %8d bytes\n" "nmc stream" "$(stat -c %s "$work/venus.nmc")"
    # Draco gets the positions only, as in nmc rd.
    python3 - "$venus" "$work/venus-pos.ply" <<'PY'
import sys
t = open(sys.argv[1]).read().split()
nv, nf = int(t[1]), int(t[2])
v = t[4:4 + 3 * nv]; f = t[4 + 3 * nv:]
with open(sys.argv[2], "w") as o:
    o.write(f"ply\nformat ascii 1.0\nelement vertex {nv}\nproperty float x\nproperty float y\nproperty float z\n"
            f"element face {nf}\nproperty list uchar int vertex_indices\nend_header\n")
    for i in range(nv): o.write(" ".join(v[3 * i:3 * i + 3]) + "\n")
    i = 0
    for _ in range(nf):
        n = int(f[i]); o.write(" ".join(f[i:i + 1 + n]) + "\n"); i += 1 + n
PY
    measure "draco_encoder -qp 11 -cl 10" draco_encoder -i "$work/venus-pos.ply" -o "$work/venus.drc" -qp 11 -cl 10
    measure "draco_decoder" draco_decoder -i "$work/venus.drc" -o "$work/venus-drc.ply"
    printf "%-34s %8d bytes\n" "draco stream (-qp 11)" "$(stat -c %s "$work/venus.drc")"
  } | tee "$out/speed.txt"
fi
python3 "$root/scripts/rd-report.py" "$out" "$root/docs/RESULTS.md"
echo "bench: wrote docs/rd/ and the rate-distortion section of docs/RESULTS.md"
