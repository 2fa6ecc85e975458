#!/usr/bin/env python3
"""Deviation from the reference data against time, from a case's line samples: is the run steady yet?

usage: deviation_history.py CASE_DIR [OUT_PREFIX]
Reads every CASE_DIR/postProcessing/sample/<t>/<line>.csv and, for each line of system/sample.yaml that has a
`reference: {file, axis, coordinateScale, valueScale}` entry, interpolates the sample linearly to the reference
points and computes the RMS and maximum deviation divided by valueScale. Writes OUT_PREFIX.csv and OUT_PREFIX.png
(default CASE_DIR/postProcessing/deviation_history.*) and prints the last rows.

The end-of-run deviation.md interpolates the SPH field at the reference points themselves; this script works
from the samples (points 1 dx apart in the shipped cases), interpolated to the reference points by cubic Lagrange
interpolation through the four nearest samples. On the default case at t = 50 its RMS figures agree with
deviation.md to 2e-5 U (u) and 3e-6 U (v); linear interpolation between the samples, which misses the curvature
of the profiles in the boundary layers where Botella's points lie within 1 dx of each other, was 5.5e-4 U below
(u) and 2.9e-4 U above (v).
"""
import bisect
import csv
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plotting_env import ensure_matplotlib  # noqa: E402


def sample_lines(case):
    """(name, reference file, axis, coordinateScale, valueScale) for each line with reference data."""
    path = os.path.join(case, "system", "sample.yaml")
    text = open(path).read()
    lines = []
    for block in re.split(r"\n\s*-\s+\{?\s*name:", "\n" + text)[1:]:  # block or flow style
        name = re.split(r"[,}\n]", block, maxsplit=1)[0].strip()
        ref = re.search(r"reference:\s*\{([^}]*)\}", block)
        if not ref:
            continue
        fields = dict(kv.split(":", 1) for kv in ref.group(1).split(","))
        fields = {k.strip(): v.strip() for k, v in fields.items()}
        lines.append((name, os.path.join(case, fields["file"]), int(fields.get("axis", 0)),
                      float(fields.get("coordinateScale", 1)), float(fields.get("valueScale", 1))))
    if not lines:
        sys.exit(f"{path}: no line with a reference: {{file, axis, ...}} entry")
    return lines


def read_reference(path, scale):
    with open(path) as f:
        rows = list(csv.reader(f))
    return [(float(r[0]) * scale, float(r[1])) for r in rows[1:] if r]


def read_sample(path, axis):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    coord = "xyz"[axis]
    value = [k for k in rows[0] if k not in ("s", "x", "y", "z")][0]
    pts = sorted((float(r[coord]), float(r[value])) for r in rows)
    return [p[0] for p in pts], [p[1] for p in pts]


def interpolate(xs, ys, x):
    """Cubic Lagrange interpolation through the four samples around x (two at an end of the line)."""
    if len(xs) < 4:
        k = min(max(bisect.bisect_left(xs, x), 1), len(xs) - 1)
        x0, x1 = xs[k - 1], xs[k]
        w = 0.0 if x1 == x0 else (x - x0) / (x1 - x0)
        return ys[k - 1] + w * (ys[k] - ys[k - 1])
    k = min(max(bisect.bisect_left(xs, x) - 2, 0), len(xs) - 4)
    value = 0.0
    for a in range(k, k + 4):
        weight = 1.0
        for b in range(k, k + 4):
            if b != a:
                weight *= (x - xs[b]) / (xs[a] - xs[b])
        value += weight * ys[a]
    return value


def deviation_history(case):
    """(header, rows): per sample time, the RMS and maximum deviation of each line with reference data."""
    lines = sample_lines(case)
    refs = {name: read_reference(f, cs) for name, f, _, cs, _ in lines}
    root = os.path.join(case, "postProcessing", "sample")
    if not os.path.isdir(root):
        sys.exit(f"{root}: no samples yet")
    rows = []
    for t in sorted(os.listdir(root), key=float):
        row = [float(t)]
        for name, _, axis, _, vs in lines:
            path = os.path.join(root, t, name + ".csv")
            if not os.path.exists(path):
                row += [float("nan")] * 2
                continue
            xs, ys = read_sample(path, axis)
            dev = [(interpolate(xs, ys, x) - v * vs) / vs for x, v in refs[name]]
            row += [(sum(d * d for d in dev) / len(dev)) ** 0.5, max(abs(d) for d in dev)]
        rows.append(row)
    return ["time"] + [f"{name}_{k}" for name, *_ in lines for k in ("rms", "max")], rows


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    case = sys.argv[1]
    prefix = sys.argv[2] if len(sys.argv) > 2 else os.path.join(case, "postProcessing", "deviation_history")
    header, history = deviation_history(case)
    with open(prefix + ".csv", "w") as f:
        f.write(",".join(header) + "\n")
        for row in history:
            f.write(",".join(f"{x:.6g}" for x in row) + "\n")
    print(",".join(header))
    for row in history[-5:]:
        print(",".join(f"{x:.5g}" for x in row))
    if not ensure_matplotlib():
        print("deviation_history.py: matplotlib not available, no plot", file=sys.stderr)
        return 0
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4))
    for j, name in enumerate(h[: -len("_rms")] for h in header[1::2]):
        ax.semilogy([r[0] for r in history], [r[1 + 2 * j] for r in history], label=f"{name} RMS")
        ax.semilogy([r[0] for r in history], [r[2 + 2 * j] for r in history], "--", label=f"{name} max")
    ax.axhline(0.01, color="grey", lw=0.8, ls=":")
    ax.set_xlabel("t")
    ax.set_ylabel("deviation / valueScale")
    ax.set_title(os.path.basename(os.path.normpath(case)) + ": deviation from the reference against time")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(prefix + ".png", dpi=110)
    print("wrote", prefix + ".csv", "and", prefix + ".png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
