#!/usr/bin/env python3
"""Plot the centreline profiles of a lid-driven cavity case against its reference data (Ghia et al. 1982).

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
    refs = sorted(f for f in os.listdir(pp) if f.endswith("_vs_reference.csv"))
    fig, axes = plt.subplots(1, max(1, len(refs)), figsize=(5.5 * max(1, len(refs)), 5))
    if len(refs) <= 1:
        axes = [axes]
    for ax, ref in zip(axes, refs):
        name = ref[: -len("_vs_reference.csv")]
        rows = read(os.path.join(pp, ref))
        rc = [float(r["coordinate"]) for r in rows]
        rv = [float(r["reference"]) for r in rows]
        dev = [abs(float(r["deviation_over_scale"])) for r in rows]
        rms = (sum(d * d for d in dev) / len(dev)) ** 0.5 if dev else float("nan")
        vertical = name.startswith("u")
        if latest and os.path.exists(os.path.join(latest, name + ".csv")):
            srows = read(os.path.join(latest, name + ".csv"))
            key = [k for k in srows[0].keys() if k not in ("s", "x", "y", "z")][0]
            coord = "y" if vertical else "x"
            c = [float(r[coord]) for r in srows]
            v = [float(r[key]) for r in srows]
            if vertical:
                ax.plot(v, c, "-", label="libsph (t = %s)" % times[-1])
            else:
                ax.plot(c, v, "-", label="libsph (t = %s)" % times[-1])
        if vertical:
            ax.plot(rv, rc, "ko", mfc="none", label="Ghia et al. 1982")
            ax.set_xlabel("u"); ax.set_ylabel("y")
        else:
            ax.plot(rc, rv, "ko", mfc="none", label="Ghia et al. 1982")
            ax.set_xlabel("x"); ax.set_ylabel("v")
        ax.set_title("%s\nRMS %.4f U, max %.4f U" % (name, rms, max(dev) if dev else float("nan")))
        ax.grid(alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print("wrote", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
