#!/usr/bin/env bash
# Rate-distortion with and without the 2^-level weighting of the details
# (docs/RESULTS.md). Usage: scripts/compare-level-weighting.sh NMC MESH... 
# Prints: mesh, bpv, PSNR with weighting, PSNR without.
set -euo pipefail
nmc=$1; shift
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
printf "%-22s %6s %12s %12s\n" mesh bpv weighted unweighted
for mesh in "$@"; do
  name=$(basename "$mesh"); name=${name%.*}
  "$nmc" remesh -q "$mesh" -o "$work/$name.nrm"
  "$nmc" encode -q "$work/$name.nrm" -o "$work/w.nmc"
  "$nmc" encode -q --no-level-weighting "$work/$name.nrm" -o "$work/u.nmc"
  for bpv in 0.5 1 2 4 8; do
    row=()
    for s in w u; do
      "$nmc" decode -q --bpv "$bpv" "$work/$s.nmc" -o "$work/$s.ply" 2>/dev/null
      row+=("$("$nmc" metric -q --json --samples 200000 "$mesh" "$work/$s.ply" | sed -n 's/.*"psnr_db": \([0-9.]*\).*/\1/p')")
    done
    printf "%-22s %6s %12.2f %12.2f\n" "$name" "$bpv" "${row[0]}" "${row[1]}"
  done
done
