#!/usr/bin/env bash
# The main job (make demo): compress the embedded default mesh (the generated
# molecule), decode prefixes of the stream, and print the rate-distortion
# table of nmc (Butterfly and Loop) against Draco.
# Usage: scripts/demo.sh NMC_BINARY OUT_DIR
set -euo pipefail
nmc=${1:-build/bin/nmc}
out=${2:-build/demo}
mkdir -p "$out"
echo "== nmc generate molecule (an iso-surface we own: genus 1, irregular triangles)"
"$nmc" generate molecule -q -o "$out/molecule.ply"
"$nmc" info "$out/molecule.ply"
echo
echo "== nmc encode molecule.ply -o molecule.nmc (normal remesh, Butterfly wavelets, zerotrees)"
"$nmc" encode "$out/molecule.ply" -o "$out/molecule.nmc"
"$nmc" info "$out/molecule.nmc"
echo
echo "== progressive decoding: the first 1, 2 and 4 bits per input vertex of the same file"
for bpv in 1 2 4; do
  "$nmc" decode -q --bpv "$bpv" "$out/molecule.nmc" -o "$out/molecule-$bpv-bpv.ply" 2>/dev/null
  printf "  %s bpv: " "$bpv"
  "$nmc" metric -q --json --samples 300000 "$out/molecule.ply" "$out/molecule-$bpv-bpv.ply" |
    sed -n 's/.*"psnr_db": \([0-9.]*\).*/PSNR \1 dB/p'
done
echo
echo "== nmc rd molecule.ply (nmc Butterfly and Loop against Draco at -qp 6..16)"
"$nmc" rd "$out/molecule.ply" -o "$out/rd" --peers draco
echo
echo "demo: outputs in $out (rate-distortion table $out/rd/rd.csv, plot $out/rd/rd.svg); the CLI is at build/bin/nmc"
