#!/usr/bin/env python3
"""Summarise and plot every variant in a compare_cavity_models.sh output folder.

usage: plot_model_comparison.py OUT_DIR   -> OUT_DIR/summary.md (deviation, wall time, outcome per variant)
                                             OUT_DIR/comparison.png (centreline profiles over the reference)
"""
import csv
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plotting_env import ensure_matplotlib  # noqa: E402


def deviation(pp, name):
    f = os.path.join(pp, name + "_vs_reference.csv")
    if not os.path.exists(f):
        return ("-", "-")
    e = [float(r["deviation_over_scale"]) for r in csv.DictReader(open(f))]
    return ("%.4f" % ((sum(x * x for x in e) / len(e)) ** 0.5), "%.4f" % max(abs(x) for x in e))


def summary(out):
    lines = ["# %s: Laplacian model x shifting" % os.path.basename(os.path.abspath(out)), "",
             "| variant | u RMS/U | u max/U | v RMS/U | v max/U | wall time [s] | steps | outcome |",
             "|---|---|---|---|---|---|---|---|"]
    for v in sorted(os.listdir(out)):
        pp = os.path.join(out, v, "postProcessing")
        if not os.path.isdir(pp):
            continue
        u = deviation(pp, "u_vertical_centreline")
        w = deviation(pp, "v_horizontal_centreline")
        wall = "-"
        tf = os.path.join(pp, "timings.csv")
        if os.path.exists(tf):
            for r in csv.reader(open(tf)):
                if r and r[0] == "total":
                    wall = "%.0f" % float(r[1])
        rows = list(csv.reader(open(os.path.join(pp, "log.csv")))) if os.path.exists(os.path.join(pp, "log.csv")) else []
        steps = rows[-1][0] if len(rows) > 1 else "-"
        logf = os.path.join(out, v, "log.sphRun")
        log = open(logf).read() if os.path.exists(logf) else ""
        m = re.search(r"sphRun: (step \d+ \(t = [0-9.e+-]+\))", log)
        outcome = "failed health check at " + m.group(1) if m else ("steady" if "steady state" in log else "ran to endTime")
        lines.append("| %s | %s | %s | %s | %s | %s | %s | %s |" % (v, u[0], u[1], w[0], w[1], wall, steps, outcome))
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    out = sys.argv[1]
    summary(out)
    if not ensure_matplotlib():
        print("matplotlib not available", file=sys.stderr)
        return 3
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (au, av) = plt.subplots(1, 2, figsize=(12, 5.5))
    ref_done = False
    failed = []
    for v in sorted(os.listdir(out)):
        pp = os.path.join(out, v, "postProcessing")
        if not os.path.isdir(pp):
            continue
        if not os.path.exists(os.path.join(pp, "u_vertical_centreline_vs_reference.csv")):
            failed.append(v)  # no final profiles: the run stopped early (see summary.md); its samples are transient
            continue
        samples = os.path.join(pp, "sample")
        times = sorted(os.listdir(samples), key=float) if os.path.isdir(samples) else []
        if not times:
            continue
        last = os.path.join(samples, times[-1])
        style = "-" if "shift-true" in v else "--"
        ref_here = False
        for ax, name, coord in ((au, "u_vertical_centreline", "y"), (av, "v_horizontal_centreline", "x")):
            f = os.path.join(last, name + ".csv")
            if not os.path.exists(f):
                continue
            rows = list(csv.DictReader(open(f)))
            c = [float(r[coord]) for r in rows]
            val = [float(r["velocity"]) for r in rows]
            if coord == "y":
                ax.plot(val, c, style, label=v)
            else:
                ax.plot(c, val, style, label=v)
            rf = os.path.join(pp, name + "_vs_reference.csv")
            if not ref_done and os.path.exists(rf):
                rr = list(csv.DictReader(open(rf)))
                rc = [float(r["coordinate"]) for r in rr]
                rv = [float(r["reference"]) for r in rr]
                if coord == "y":
                    ax.plot(rv, rc, "ko", mfc="none", label="Ghia et al. 1982")
                else:
                    ax.plot(rc, rv, "ko", mfc="none", label="Ghia et al. 1982")
                ref_here = True
        ref_done = ref_done or ref_here
    au.set_xlabel("u"); au.set_ylabel("y"); au.grid(alpha=0.3); au.legend(fontsize=7)
    av.set_xlabel("x"); av.set_ylabel("v"); av.grid(alpha=0.3); av.legend(fontsize=7)
    title = "Laplacian model x shifting (solid: shifting on, dashed: off)"
    if failed:
        title += "\nnot shown (stopped before the end, see summary.md): " + ", ".join(failed)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "comparison.png"), dpi=110)
    print("wrote", os.path.join(out, "comparison.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
