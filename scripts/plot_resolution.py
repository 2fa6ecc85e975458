#!/usr/bin/env python3
"""Deviation from the reference against particle spacing, for runs of one case at several resolutions.

usage: plot_resolution.py [--target E] OUT_PREFIX CASE_DIR [CASE_DIR ...]
Each CASE_DIR is a finished run: its spacing is read from constant/geometry.yaml (`spacing:`), its end-of-run
deviations and wall time from postProcessing/deviation.md (RMS and max / U per line). Writes OUT_PREFIX.md (a
table with the wall time and the observed order between neighbouring spacings, log(e1/e2) / log(dx1/dx2)) and
OUT_PREFIX.png: log-log RMS against dx, with first- and second-order guides and, with --target E, a line at the
target deviation E (in U), and RMS against wall time (speed against error).
"""
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plotting_env import ensure_matplotlib  # noqa: E402


def spacing(case):
    path = os.path.join(case, "constant", "geometry.yaml")
    with open(path) as f:
        for line in f:
            m = re.match(r"\s*spacing:\s*([0-9.eE+-]+)", line)
            if m:
                return float(m.group(1))
    sys.exit(f"plot_resolution.py: {path}: no 'spacing:' key")


def deviations(case):
    path = os.path.join(case, "postProcessing", "deviation.md")
    if not os.path.exists(path):
        sys.exit(f"plot_resolution.py: {path}: missing (has the run finished?)")
    out, time, wall = {}, "", float("nan")
    with open(path) as f:
        for line in f:
            if line.startswith("t = "):
                time = line.split(",")[0][4:]
                m = re.search(r"wall time ([0-9.eE+-]+) s", line)
                if m:
                    wall = float(m.group(1))
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) == 4 and cells[1].isdigit():
                out[cells[0]] = (float(cells[2]), float(cells[3]))
    if not out:
        sys.exit(f"plot_resolution.py: {path}: no deviation rows")
    return out, time, wall


def main():
    args = sys.argv[1:]
    target = None
    if args[:1] == ["--target"]:
        target, args = float(args[1]), args[2:]
    if len(args) < 2:
        sys.exit(__doc__)
    prefix, cases = args[0], args[1:]
    have_plot = ensure_matplotlib()  # first: it may re-run the script under /usr/bin/python3
    runs = sorted(((spacing(c), c) + deviations(c) for c in cases), reverse=True)  # coarse first
    lines = sorted(runs[0][2])
    with open(prefix + ".md", "w") as md:
        md.write("| case | dx | t | wall time (s) | " + " | ".join(f"{l} RMS / max" for l in lines) + " | " +
                 " | ".join(f"order ({l} RMS)" for l in lines) + " |\n")
        md.write("|---" * (4 + 2 * len(lines)) + "|\n")
        for k, (dx, case, dev, time, wall) in enumerate(runs):
            orders = []
            for l in lines:
                if k == 0:
                    orders.append("-")
                else:
                    dx0, e0, e1 = runs[k - 1][0], runs[k - 1][2][l][0], dev[l][0]
                    orders.append(f"{math.log(e0 / e1) / math.log(dx0 / dx):.2f}")
            md.write(f"| {os.path.basename(os.path.normpath(case))} | {dx:.4g} | {time} | {wall:.1f} | " +
                     " | ".join(f"{dev[l][0]:.3g} / {dev[l][1]:.3g}" for l in lines) + " | " + " | ".join(orders) + " |\n")
    print(open(prefix + ".md").read(), end="")
    if not have_plot:
        print("plot_resolution.py: matplotlib not available, no plot", file=sys.stderr)
        return 0
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, at) = plt.subplots(1, 2, figsize=(11, 4.5))
    dxs = [r[0] for r in runs]
    for l, marker in zip(lines, "os^vDxP*"):
        ax.loglog(dxs, [r[2][l][0] for r in runs], marker + "-", label=f"{l} RMS / U")
    e_ref = runs[-1][2][lines[-1]][0]
    for order, style in ((1, ":"), (2, "--")):
        ax.loglog(dxs, [e_ref * (dx / dxs[-1]) ** order for dx in dxs], "k" + style, lw=0.8, label=f"order {order}")
    if target:
        ax.axhline(target, color="r", lw=0.8, label=f"target {target:g} U")
    ax.set_xlabel("particle spacing dx")
    ax.set_ylabel("deviation from the reference / U")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", lw=0.3)
    walls = [r[4] for r in runs]
    for l, marker in zip(lines, "os^vDxP*"):
        at.loglog(walls, [r[2][l][0] for r in runs], marker + "-", label=f"{l} RMS / U")
        for r in runs:
            at.annotate(f"dx {r[0]:.3g}", (r[4], r[2][l][0]), fontsize=7, xytext=(3, 3), textcoords="offset points")
    if target:
        at.axhline(target, color="r", lw=0.8, label=f"target {target:g} U")
    at.set_xlabel("wall time of the run (s)")
    at.set_ylabel("deviation from the reference / U")
    at.set_title("speed against error", fontsize=10)
    at.legend(fontsize=8)
    at.grid(True, which="both", lw=0.3)
    fig.tight_layout()
    fig.savefig(prefix + ".png", dpi=120)
    print(f"wrote {prefix}.md and {prefix}.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
