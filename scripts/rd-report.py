#!/usr/bin/env python3
"""Rate-distortion section of docs/RESULTS.md from the rd.csv files of make bench.

Usage: scripts/rd-report.py RD_DIR RESULTS_MD
Reads RD_DIR/<mesh>/rd.csv (codec,bytes,bpv,psnr_db,rms_rel,max_rel,seconds)
and RD_DIR/speed.txt, and replaces the text between the markers
<!-- bench:rd begin --> and <!-- bench:rd end --> of RESULTS_MD (appending
them when absent). Interpolation: PSNR is linear in log2(bytes) between
measured points of a curve; nothing is extrapolated.
"""
import csv
import math
import os
import sys

BEGIN, END = "<!-- bench:rd begin -->", "<!-- bench:rd end -->"
PAPER_DINOSAUR = [(549, 45.0), (1225, 54.0), (3037, 62.0), (18111, 75.0)]
DRACO_RATIO_TARGET = {"venus": 1 / 4, "horse": 1 / 4, "bunny": 1 / 3, "skull": 1 / 3}


def load(path):
    curves = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            curves.setdefault(row["codec"], []).append(
                (int(row["bytes"]), float(row["bpv"]), float(row["psnr_db"]), float(row["seconds"])))
    for c in curves.values():
        c.sort()
    return curves


def psnr_at_bytes(curve, b):
    """PSNR of the curve at b bytes (None outside the measured range)."""
    pts = [(x, p) for x, _, p, _ in curve if math.isfinite(p)]
    for (x0, p0), (x1, p1) in zip(pts, pts[1:]):
        if x0 <= b <= x1:
            if x1 == x0:
                return max(p0, p1)
            t = (math.log2(b) - math.log2(x0)) / (math.log2(x1) - math.log2(x0))
            return p0 + t * (p1 - p0)
    return None


def bytes_at_psnr(curve, p):
    """Fewest bytes at which the curve reaches p dB, interpolated (None if never)."""
    pts = [(x, q) for x, _, q, _ in curve if math.isfinite(q)]
    if pts and pts[0][1] >= p:
        return None  # below the measured range: not extrapolated
    for (x0, q0), (x1, q1) in zip(pts, pts[1:]):
        if q0 < p <= q1:
            t = (p - q0) / (q1 - q0)
            return 2 ** (math.log2(x0) + t * (math.log2(x1) - math.log2(x0)))
    return None


def monotone(curve, tol=0.05):
    ps = [p for _, _, p, _ in curve]
    return all(b >= a - tol for a, b in zip(ps, ps[1:]))


def fmt(x, digits=2):
    return "–" if x is None else f"{x:.{digits}f}"


def mesh_section(name, curves):
    out = [f"### {name}", ""]
    nmc = [c for c in ("nmc-butterfly", "nmc-loop", "nmc-parametric") if c in curves]
    if nmc:
        bpvs = sorted({round(bpv, 3) for c in nmc for _, bpv, _, _ in curves[c]})
        out.append("| bpv | " + " | ".join(f"{c} PSNR dB (bytes)" for c in nmc) + " |")
        out.append("|---:|" + "---:|" * len(nmc))
        for v in bpvs:
            cells = []
            for c in nmc:
                hit = [(b, p) for b, bpv, p, _ in curves[c] if round(bpv, 3) == v]
                cells.append(f"{hit[0][1]:.2f} ({hit[0][0]})" if hit else "–")
            out.append(f"| {v:g} | " + " | ".join(cells) + " |")
        out.append("")
    if "draco" in curves:
        out.append("| draco -qp | bytes | bpv | PSNR dB |")
        out.append("|---:|---:|---:|---:|")
        for q, (b, bpv, p, _) in enumerate(curves["draco"]):
            out.append(f"| {6 + q} | {b} | {bpv:.2f} | {p:.2f} |")
        out.append("")
    notes = []
    for c in nmc:
        notes.append(f"{c} monotone in bytes: {'yes' if monotone(curves[c]) else 'NO'}")
    if "nmc-butterfly" in curves and "draco" in curves:
        ratios = []
        for p in (55, 57.5, 60, 62.5, 65, 67.5, 70):
            a, d = bytes_at_psnr(curves["nmc-butterfly"], p), bytes_at_psnr(curves["draco"], p)
            if a is not None and d is not None:
                ratios.append((p, a / d))
        if ratios:
            worst = max(r for _, r in ratios)
            target = DRACO_RATIO_TARGET.get(name)
            verdict = "" if target is None else (" (target ≤ %.2f: %s)" % (target, "met" if worst <= target else "NOT met"))
            notes.append("nmc/Draco bytes at equal PSNR: " +
                         ", ".join(f"{p:g} dB {r:.2f}" for p, r in ratios) + f"; worst {worst:.2f}{verdict}")
        else:
            notes.append("nmc/Draco bytes at equal PSNR: no common PSNR in 55–70 dB")
    if "nmc-butterfly" in curves and "nmc-parametric" in curves:
        gains = []
        for v in (1, 2):
            pn = [p for _, bpv, p, _ in curves["nmc-butterfly"] if abs(bpv - v) < 0.01]
            pp = [p for _, bpv, p, _ in curves["nmc-parametric"] if abs(bpv - v) < 0.01]
            if pn and pp:
                gains.append(f"{v} bpv {pn[0] - pp[0]:+.2f} dB")
        notes.append("normal minus parametric remesh (Butterfly): " + ", ".join(gains))
    if "nmc-butterfly" in curves and "nmc-loop" in curves:
        diffs = []
        for b, _, p, _ in curves["nmc-butterfly"]:
            q = psnr_at_bytes(curves["nmc-loop"], b)
            if q is not None:
                diffs.append(p - q)
        if diffs:
            notes.append(f"Butterfly minus Loop at equal bytes: {min(diffs):+.2f} to {max(diffs):+.2f} dB")
    if name == "dinosaur" and "nmc-butterfly" in curves:
        cells = []
        for b, paper in PAPER_DINOSAUR:
            ours = psnr_at_bytes(curves["nmc-butterfly"], b)
            cells.append(f"{b} B: {fmt(ours)} dB (paper {paper:g})")
        notes.append("the paper's Figure 1 points: " + "; ".join(cells))
    out += [f"- {n}" for n in notes] + [""]
    out.append(f"Plot: [docs/rd/{name}/rd.svg](rd/{name}/rd.svg)")
    out.append("")
    return out


def main():
    rd_dir, results = sys.argv[1], sys.argv[2]
    lines = [BEGIN, "", "## Rate–distortion (make bench)", "",
             "Produced by `make bench` (scripts/bench.sh: `nmc rd MESH -o docs/rd/MESH --peers draco,parametric`); "
             "rates are 8·bytes / referenced input vertices; PSNR by our metric (300K face points per direction besides the vertices; mean and RMS over the face points, §1). "
             "Draco: `draco_encoder -qp Q -cl 10`, positions only.", ""]
    for name in ("dinosaur", "skull", "venus", "horse", "bunny", "feline"):
        path = os.path.join(rd_dir, name, "rd.csv")
        if os.path.exists(path):
            lines += mesh_section(name, load(path))
    speed = os.path.join(rd_dir, "speed.txt")
    if os.path.exists(speed):
        lines += ["### Speed on venus (this machine, 2 cores; wall seconds, peak resident memory)", "", "```"]
        lines += open(speed).read().rstrip("\n").split("\n")
        lines += ["```", ""]
    lines.append(END)
    text = open(results).read() if os.path.exists(results) else ""
    block = "\n".join(lines)
    if BEGIN in text and END in text:
        text = text[:text.index(BEGIN)] + block + text[text.index(END) + len(END):]
    else:
        text = text.rstrip("\n") + "\n\n" + block + "\n"
    tmp = results + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, results)


if __name__ == "__main__":
    main()
