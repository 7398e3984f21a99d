#!/usr/bin/env bash
# The remesh table of docs/RESULTS.md: nmc remesh on every shared mesh and on
# the generated molecule, with the remesh's topology checked against the
# input's, and its flipped faces counted (flip: faces turned more than 90°
# from the input's smoothed normal at the nearest point).
# Usage: scripts/remesh-table.sh [NMC_BINARY] [MESH_DIR] [REMESH OPTIONS...]
# (e.g. --no-fit: the pierced remesh, every vertex on the input).
set -euo pipefail
nmc=${1:-build/bin/nmc}
dir=${2:-../shared/data/meshes}
shift $(( $# < 2 ? $# : 2 ))
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$nmc" generate molecule -q -o "$tmp/molecule.ply"
meshes=("$tmp/molecule.ply")
for m in dinosaur skull venus horse bunny feline fertility rocker-arm armadillo-43k nefertiti fandisk max-planck-5k igea ogre; do
  [[ -f "$dir/$m.off" ]] && meshes+=("$dir/$m.off")
done
printf "%-14s %7s %5s %3s %7s %6s %7s %8s %9s %7s %4s %-22s\n" mesh V_in base J V_out ratio nonnorm nonnorm% rms_rel psnr_dB flip "topology (in -> out)"
for m in "${meshes[@]}"; do
  name=$(basename "${m%.*}")
  if ! "$nmc" remesh -q --json "$@" "$m" -o "$tmp/$name.ply" > "$tmp/$name.json" 2> "$tmp/$name.err"; then
    printf "%-14s failed: %s\n" "$name" "$(head -c 200 "$tmp/$name.err")"
    continue
  fi
  "$nmc" info --json "$m" > "$tmp/in.json"
  "$nmc" info --json "$tmp/$name.ply" > "$tmp/out.json"
  python3 - "$name" "$tmp/$name.json" "$tmp/in.json" "$tmp/out.json" <<'PY'
import json, sys
name, r, i, o = sys.argv[1], *[json.load(open(p)) for p in sys.argv[2:]]
topo = lambda d: f"g{d['genus']} b{d['boundary_loops']} c{d['components']}"
ok = (i['genus'], i['boundary_loops'], i['components']) == (o['genus'], o['boundary_loops'], o['components']) \
     and o['non_manifold_edges'] == 0 and o['non_manifold_vertices'] == 0
print(f"{name:<14} {r['input_vertices']:>7} {r['base_vertices']:>5} {r['levels']:>3} {r['vertices']:>7} "
      f"{r['vertices']/r['input_vertices']:>6.2f} {r['non_normal']:>7} {100*r['non_normal_fraction']:>8.2f} "
      f"{r['rms_rel']:>9.2e} {r['psnr_db']:>7.2f} {r['flipped_faces']:>4} {topo(i)} -> {topo(o)} {'ok' if ok else 'MISMATCH'} "
      f"({r['seconds']['total']:.1f} s)")
PY
done
