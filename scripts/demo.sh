#!/usr/bin/env bash
# The main job (make demo): what the pipeline can do so far, on the embedded
# default mesh. Usage: scripts/demo.sh NMC_BINARY OUT_DIR
set -euo pipefail
nmc=${1:-build/bin/nmc}
out=${2:-build/demo}
mkdir -p "$out"
echo "== nmc generate molecule"
"$nmc" generate molecule -o "$out/molecule.ply"
echo
echo "== nmc info"
"$nmc" info "$out/molecule.ply"
echo
echo "== a perturbed copy (each vertex moved by 1e-4 of the diagonal) and a re-tessellation"
"$nmc" generate molecule --noise 1e-4 -q -o "$out/molecule-noisy.ply"
"$nmc" generate molecule --resolution 40 -q -o "$out/molecule-coarse.ply"
echo
echo "== nmc metric molecule.ply molecule-noisy.ply"
"$nmc" metric "$out/molecule.ply" "$out/molecule-noisy.ply"
echo
echo "== nmc metric molecule.ply molecule-coarse.ply"
"$nmc" metric "$out/molecule.ply" "$out/molecule-coarse.ply"
echo
echo "== nmc remesh molecule.ply -o molecule.nrm (normal remesh, about as many vertices as the input)"
"$nmc" remesh "$out/molecule.ply" -o "$out/molecule.nrm"
"$nmc" info "$out/molecule.nrm"
echo
echo "demo: outputs in $out; the CLI is at build/bin/nmc"
