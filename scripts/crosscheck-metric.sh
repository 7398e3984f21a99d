#!/usr/bin/env bash
# crosscheck-metric.sh — compares `nmc metric` with MeshLab's Hausdorff filter
# (the METRO figures, Cignoni, Rocchini, Scopigno 1998) on Draco-quantized
# copies of shared meshes.
#
# For each mesh X: drop its unreferenced vertices and scale it so that its
# bounding-box diagonal is 1000 (MeshLab prints six decimals, and samples
# unreferenced vertices), write A = X.ply; quantize it with Draco
# (-qp $QP -cl 10) and decode, B = Xq.ply; then measure A vs B with nmc and
# with MeshLab both ways (larger RMS and larger max taken, as nmc does).
# Relative figures divide by A's diagonal; PSNR = 20 log10(diag / RMS).
#
# Usage: scripts/crosscheck-metric.sh [mesh.off ...]
#   NMC      nmc binary (default build/bin/nmc)
#   SAMPLES  samples per direction for both tools (default 1000000)
#   QP       Draco position quantization bits (default 8)
#   MESHES_DIR  where the default meshes are (default ../shared/data/meshes)
# Needs: python3, draco_encoder, draco_decoder, meshlabserver, xvfb-run.
# Target: |ΔPSNR| < 0.1 dB and |Δmax| < 2 %.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
NMC="${NMC:-$here/build/bin/nmc}"
SAMPLES="${SAMPLES:-1000000}"
QP="${QP:-8}"
MESHES_DIR="${MESHES_DIR:-$here/../shared/data/meshes}"

if [[ $# -gt 0 ]]; then
  meshes=("$@")
else
  meshes=()
  for m in fertility dinosaur skull bunny horse venus; do meshes+=("$MESHES_DIR/$m.off"); done
fi

for tool in python3 draco_encoder draco_decoder meshlabserver xvfb-run; do
  command -v "$tool" >/dev/null || { echo "crosscheck-metric: $tool not found" >&2; exit 1; }
done
[[ -x "$NMC" ]] || { echo "crosscheck-metric: nmc binary $NMC not found (set NMC)" >&2; exit 1; }

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# The helper: OFF or PLY (ascii / binary little-endian) in, cleaned ASCII PLY
# out (unreferenced vertices dropped, scaled by a factor), and the JSON and
# MeshLab log parsers.
cat > "$tmp/helper.py" <<'PY'
import json, math, re, struct, sys

def read_off(path):
    tok = open(path).read().split()
    assert tok[0] == "OFF"
    nv, nf = int(tok[1]), int(tok[2])
    i = 4
    v = [tuple(float(x) for x in tok[i + 3 * k:i + 3 * k + 3]) for k in range(nv)]
    i += 3 * nv
    f = []
    for _ in range(nf):
        n = int(tok[i]); idx = [int(x) for x in tok[i + 1:i + 1 + n]]; i += 1 + n
        f += [(idx[0], idx[k], idx[k + 1]) for k in range(1, n - 1)]
    return v, f

PLY_TYPES = {"char": "b", "int8": "b", "uchar": "B", "uint8": "B", "short": "h", "int16": "h",
             "ushort": "H", "uint16": "H", "int": "i", "int32": "i", "uint": "I", "uint32": "I",
             "float": "f", "float32": "f", "double": "d", "float64": "d"}

def read_ply(path):
    data = open(path, "rb").read()
    end = data.index(b"end_header") + len(b"end_header")
    while data[end:end + 1] in (b"\r", b"\n"):
        end += 1
    header = data[:end].decode().split("\n")
    fmt, elements = None, []
    for line in header:
        w = line.split()
        if not w: continue
        if w[0] == "format": fmt = w[1]
        elif w[0] == "element": elements.append((w[1], int(w[2]), []))
        elif w[0] == "property": elements[-1][2].append(w[1:])
    v, f = [], []
    if fmt == "ascii":
        tok = data[end:].split(); i = 0
        for name, count, props in elements:
            for _ in range(count):
                vals = {}
                for p in props:
                    if p[0] == "list":
                        n = int(tok[i]); vals[p[3]] = [int(x) for x in tok[i + 1:i + 1 + n]]; i += 1 + n
                    else:
                        vals[p[1]] = float(tok[i]); i += 1
                if name == "vertex": v.append((vals["x"], vals["y"], vals["z"]))
                elif name == "face":
                    idx = vals.get("vertex_indices", vals.get("vertex_index"))
                    f += [(idx[0], idx[k], idx[k + 1]) for k in range(1, len(idx) - 1)]
        return v, f
    assert fmt == "binary_little_endian", fmt
    off = end
    for name, count, props in elements:
        for _ in range(count):
            vals = {}
            for p in props:
                if p[0] == "list":
                    ct, it = "<" + PLY_TYPES[p[1]], "<" + PLY_TYPES[p[2]]
                    (n,) = struct.unpack_from(ct, data, off); off += struct.calcsize(ct)
                    vals[p[3]] = list(struct.unpack_from("<%d%s" % (n, it[1]), data, off))
                    off += n * struct.calcsize(it)
                else:
                    t = "<" + PLY_TYPES[p[0]]
                    (vals[p[1]],) = struct.unpack_from(t, data, off); off += struct.calcsize(t)
            if name == "vertex": v.append((vals["x"], vals["y"], vals["z"]))
            elif name == "face":
                idx = vals.get("vertex_indices", vals.get("vertex_index"))
                f += [(idx[0], idx[k], idx[k + 1]) for k in range(1, len(idx) - 1)]
    return v, f

def read_mesh(path):
    return read_off(path) if path.lower().endswith(".off") else read_ply(path)

def referenced(v, f):
    used = sorted({i for t in f for i in t})
    remap = {old: new for new, old in enumerate(used)}
    return [v[i] for i in used], [tuple(remap[i] for i in t) for t in f]

def diag(v):
    return math.sqrt(sum((max(p[k] for p in v) - min(p[k] for p in v)) ** 2 for k in range(3)))

def to_float32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]

# float32 coordinates (Draco reads no doubles, MeshLab stores floats): the
# values are rounded to float32 here and printed with 9 digits, which reads
# back to the same float32, so every tool sees the same numbers.
def write_ply(path, v, f):
    with open(path, "w") as out:
        out.write("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
                  "property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n"
                  % (len(v), len(f)))
        out.writelines("%.9g %.9g %.9g\n" % tuple(to_float32(c) for c in p) for p in v)
        out.writelines("3 %d %d %d\n" % t for t in f)

cmd = sys.argv[1]
if cmd == "prepare":      # prepare IN OUT: referenced vertices only, diagonal 1000
    v, f = referenced(*read_mesh(sys.argv[2]))
    s = 1000.0 / diag(v)
    write_ply(sys.argv[3], [(x * s, y * s, z * s) for x, y, z in v], f)
    print("%d %d" % (len(v), len(f)))
elif cmd == "clean":      # clean IN OUT: referenced vertices only, no scaling
    v, f = referenced(*read_mesh(sys.argv[2]))
    write_ply(sys.argv[3], v, f)
    print("%d %d" % (len(v), len(f)))
elif cmd == "diag":
    print("%.17g" % diag(referenced(*read_mesh(sys.argv[2]))[0]))
elif cmd == "nmc":        # nmc JSON -> psnr max_rel
    r = json.load(open(sys.argv[2]))
    psnr = r["psnr_db"] if r["psnr_db"] is not None else float("inf")
    print("%.6f %.6e" % (psnr, r["max_rel"]))
elif cmd == "meshlab":    # meshlab FACES_AB FACES_BA ALL_AB ALL_BA DIAG -> psnr max_rel
    # RMS from the face-point runs, max from the runs with the vertices too.
    d = float(sys.argv[6]); rms = mx = 0.0
    for k, log in enumerate(sys.argv[2:6]):
        text = open(log, errors="replace").read()
        m = re.findall(r"min : ([-+0-9.eE]+)\s+max :? ?([-+0-9.eE]+)\s+mean : ([-+0-9.eE]+)\s+RMS : ([-+0-9.eE]+)", text)
        if not m:
            sys.exit("crosscheck-metric: no Hausdorff figures in " + log)
        _, mxi, _, rmsi = (float(x) for x in m[0])  # the first line is absolute
        if k < 2: rms = max(rms, rmsi)
        else: mx = max(mx, mxi)
    print("%.6f %.6e" % (20 * math.log10(d / rms) if rms > 0 else float("inf"), mx / d))
PY

# The Hausdorff filter: layer 0 sampled, layer 1 the target. MaxDist is an
# absolute distance (RichAbsPerc): the diagonal, 1000, so nothing is cut off.
# nmc takes every vertex and SAMPLES face points, and averages over the face
# points only (mean and RMS are surface integrals; the vertices serve the
# maximum). MeshLab averages over all its samples, so it runs twice: face
# points only (SampleVert false) for the RMS, vertices and face points for
# the maximum, each with SampleNum = SAMPLES face points.
hausdorff_script() {  # face samples, sample the vertices (true/false)
  cat <<XML
<!DOCTYPE FilterScript>
<FilterScript>
 <filter name="Hausdorff Distance">
  <Param type="RichMesh" value="0" name="SampledMesh"/>
  <Param type="RichMesh" value="1" name="TargetMesh"/>
  <Param type="RichBool" value="false" name="SaveSample"/>
  <Param type="RichBool" value="$2" name="SampleVert"/>
  <Param type="RichBool" value="false" name="SampleEdge"/>
  <Param type="RichBool" value="false" name="SampleFauxEdge"/>
  <Param type="RichBool" value="true" name="SampleFace"/>
  <Param type="RichInt" value="$1" name="SampleNum"/>
  <Param type="RichAbsPerc" value="1000" min="0" max="2000" name="MaxDist"/>
 </filter>
</FilterScript>
XML
}

printf "%-10s %10s %12s %8s %12s %14s %8s\n" mesh nmc_psnr meshlab_psnr dB nmc_max_rel meshlab_max_rel "d%"
for mesh in "${meshes[@]}"; do
  name="$(basename "${mesh%.*}")"
  a="$tmp/$name.ply" q="$tmp/${name}q.ply"
  read -r va _ < <(python3 "$tmp/helper.py" prepare "$mesh" "$a")
  draco_encoder -i "$a" -o "$tmp/$name.drc" -qp "$QP" -cl 10 > /dev/null
  draco_decoder -i "$tmp/$name.drc" -o "$tmp/${name}q_raw.ply" > /dev/null
  # Draco's output has no unreferenced vertices in practice; clean anyway,
  # since MeshLab would sample them.
  read -r vq _ < <(python3 "$tmp/helper.py" clean "$tmp/${name}q_raw.ply" "$q")
  diag="$(python3 "$tmp/helper.py" diag "$a")"

  "$NMC" metric "$a" "$q" --json -q --samples "$SAMPLES" > "$tmp/$name.json"
  read -r nmc_psnr nmc_max < <(python3 "$tmp/helper.py" nmc "$tmp/$name.json")

  for vert in false true; do
    hausdorff_script "$SAMPLES" "$vert" > "$tmp/h.mlx"
    xvfb-run -a meshlabserver -i "$a" "$q" -s "$tmp/h.mlx" > "$tmp/${name}_ab_$vert.log" 2>&1 || true
    xvfb-run -a meshlabserver -i "$q" "$a" -s "$tmp/h.mlx" > "$tmp/${name}_ba_$vert.log" 2>&1 || true
  done
  read -r ml_psnr ml_max < <(python3 "$tmp/helper.py" meshlab "$tmp/${name}_ab_false.log" "$tmp/${name}_ba_false.log" \
    "$tmp/${name}_ab_true.log" "$tmp/${name}_ba_true.log" "$diag")

  python3 - "$name" "$nmc_psnr" "$ml_psnr" "$nmc_max" "$ml_max" <<'PY'
import sys
name, a, b, c, d = sys.argv[1], *map(float, sys.argv[2:])
print("%-10s %10.3f %12.3f %+8.3f %12.5e %14.5e %+8.3f" % (name, a, b, a - b, c, d, 100 * (c - d) / d))
PY
done
