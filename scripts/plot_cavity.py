#!/usr/bin/env python3
"""Plot the centreline profiles of a lid-driven cavity case against its reference data (Botella & Peyret 1998, Ghia
et al. 1982: each comparison names its data set in its `source` column).

usage: plot_cavity.py CASE_DIR [OUT.png]
Reads CASE_DIR/postProcessing/*_vs_reference.csv (written by sphRun at the end of an isph run) and the latest
CASE_DIR/postProcessing/sample/<t>/*.csv line samples; writes CASE_DIR/postProcessing/centrelines.png.
"""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plotting_env import ensure_matplotlib  # noqa: E402


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    case = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(case, "postProcessing", "centrelines.png")
    if not ensure_matplotlib():
        print("plot_cavity.py: matplotlib not available", file=sys.stderr)
        return 3
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pp = os.path.join(case, "postProcessing")
    sample_root = os.path.join(pp, "sample")
    times = sorted(os.listdir(sample_root), key=float) if os.path.isdir(sample_root) else []
    latest = os.path.join(sample_root, times[-1]) if times else None
    names = sorted(f[: -len("_vs_reference.csv")] for f in os.listdir(pp) if f.endswith("_vs_reference.csv"))
    # One panel per sample line; a comparison named <line>_<suffix> (the same line against a second data set, e.g.
    # u_vertical_centreline_ghia) joins the panel of <line>.
    panels = {}
    for n in sorted(names, key=len):
        base = next((b for b in panels if n.startswith(b + "_")), n)
        panels.setdefault(base, []).append(n)
    fig, axes = plt.subplots(1, max(1, len(panels)), figsize=(5.5 * max(1, len(panels)), 5))
    if len(panels) <= 1:
        axes = [axes]
    markers = ["ko", "rs", "b^"]
    for ax, (line, comparisons) in zip(axes, sorted(panels.items())):
        vertical = line.startswith("u")
        if latest and os.path.exists(os.path.join(latest, line + ".csv")):
            srows = read(os.path.join(latest, line + ".csv"))
            key = [k for k in srows[0].keys() if k not in ("s", "x", "y", "z")][0]
            coord = "y" if vertical else "x"
            c = [float(r[coord]) for r in srows]
            v = [float(r[key]) for r in srows]
            if vertical:
                ax.plot(v, c, "-", label="libsph (t = %s)" % times[-1])
            else:
                ax.plot(c, v, "-", label="libsph (t = %s)" % times[-1])
        title = [line]
        for k, name in enumerate(comparisons):
            rows = read(os.path.join(pp, name + "_vs_reference.csv"))
            source = rows[0].get("source", "reference") if rows else "reference"
            label = ("Botella & Peyret 1998" if source.startswith("botella1998") else
                     "Ghia et al. 1982" if source.startswith("ghia1982") else source)
            rc = [float(r["coordinate"]) for r in rows]
            rv = [float(r["reference"]) for r in rows]
            dev = [abs(float(r["deviation_over_scale"])) for r in rows]
            rms = (sum(d * d for d in dev) / len(dev)) ** 0.5 if dev else float("nan")
            m = markers[k % len(markers)]
            if vertical:
                ax.plot(rv, rc, m, mfc="none", label=label)
            else:
                ax.plot(rc, rv, m, mfc="none", label=label)
            title.append("%s: RMS %.4f U, max %.4f U" % (label, rms, max(dev) if dev else float("nan")))
        if vertical:
            ax.set_xlabel("u"); ax.set_ylabel("y")
        else:
            ax.set_xlabel("x"); ax.set_ylabel("v")
        ax.set_title("\n".join(title), fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print("wrote", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
