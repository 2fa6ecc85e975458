#!/usr/bin/env python3
"""Tables and figure of scripts/edge_accuracy_study.sh.

usage: plot_edge_accuracy.py STUDY_DIR RESULTS_DIR

Reads STUDY_DIR/2d and STUDY_DIR/3d (sphVerify convergence.csv and conditioning.csv) and writes
RESULTS_DIR/edgeAccuracy.md (all-particle and interior Laplacian RMSE per model, eps and n, the cubic GMLS figures
of the issue beside them, build + apply time per particle and its ratio to FULL_INVERSE2's in the same run, the
rows each way of EDGE_CUBIC built) and RESULTS_DIR/edgeAccuracy.png.
"""
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plotting_env import ensure_matplotlib  # noqa: E402

# GMLS of order 3 (Compadre) on the same lattice clouds, all particles: the figures.
GMLS = {0.0: {40: 0.350, 80: 0.0882, 160: 0.0221, 320: 0.00552}, 0.2: {40: 0.295, 80: 0.0742, 160: 0.0186, 320: 0.00463}}
TIMING_N = {2: 160, 3: 20}


def read(folder):
    rows = {}
    with open(os.path.join(folder, "convergence.csv"), newline="") as f:
        for r in csv.DictReader(f):
            if r["quantity"] != "laplacian":
                continue
            key = (r["model"], float(r["eps"]), int(r["n"]), r["region"])
            n = int(r["n"]) ** int(r["dim"])
            rows[key] = (float(r["rmse"]), float(r["max_abs_err"]),
                         (float(r["seconds_build"]) + float(r["seconds_apply"])) / n * 1e6)
    ways = {}
    with open(os.path.join(folder, "conditioning.csv"), newline="") as f:
        for r in csv.DictReader(f):
            ways[(r["model"], float(r["eps"]), int(r["n"]))] = r.get("row_models", "")
    return rows, ways


def fmt(x):
    return "-" if x is None or not math.isfinite(x) else ("%.3g" % x)


def order(rows, model, eps, ns, region):
    a, b = rows.get((model, eps, ns[-2], region)), rows.get((model, eps, ns[-1], region))
    if not a or not b or not (a[0] > 0 and b[0] > 0):
        return float("nan")
    return math.log(a[0] / b[0]) / math.log(ns[-1] / ns[-2])


def tables(dim, rows, ways):
    models = sorted({k[0] for k in rows}, key=lambda m: (m != "FULL_INVERSE2", m))
    epss = sorted({k[1] for k in rows})
    ns = sorted({k[2] for k in rows})
    out = []
    for region in ("all", "interior"):
        for eps in epss:
            out.append("\n### %dD, eps = %g, region %s\n" % (dim, eps, region))
            out.append("| model | " + " | ".join("n=%d" % n for n in ns) + " | order | max at n=%d |" % ns[-1])
            out.append("|---|" + "---:|" * (len(ns) + 2))
            for m in models:
                cells = [fmt(rows.get((m, eps, n, region), (float("nan"),))[0]) for n in ns]
                mx = rows.get((m, eps, ns[-1], region), (0, float("nan")))[1]
                out.append("| %s | %s | %.2f | %s |" % (m, " | ".join(cells), order(rows, m, eps, ns, region), fmt(mx)))
            if dim == 2 and region == "all" and eps in GMLS:
                out.append("| GMLS order 3 (issue) | " + " | ".join(fmt(GMLS[eps].get(n)) for n in ns) + " | %.2f | - |"
                           % (math.log(GMLS[eps][160] / GMLS[eps][320]) / math.log(2)))
    tn = TIMING_N[dim]
    out.append("\n### %dD, build + apply per particle at n = %d (1 thread, one run)\n" % (dim, tn))
    out.append("| model | eps | us/particle | / FULL_INVERSE2 | all-particle RMSE | rows per way |")
    out.append("|---|---:|---:|---:|---:|---|")
    for eps in epss:
        ref = rows.get(("FULL_INVERSE2", eps, tn, "all"), (0, 0, float("nan")))[2]
        for m in models:
            r = rows.get((m, eps, tn, "all"))
            if r:
                out.append("| %s | %g | %.2f | %.2f | %s | %s |" % (m, eps, r[2], r[2] / ref, fmt(r[0]),
                                                                 ways.get((m, eps, tn), "").replace(";", ", ") or "-"))
    return out


def figure(data, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(2, 2, figsize=(12, 9))
    colours = {}
    for panel, (dim, region) in zip(ax.flat[:3], ((2, "all"), (2, "interior"), (3, "all"))):
        rows, _ = data[dim]
        models = sorted({k[0] for k in rows})
        for m in models:
            for eps, style in ((0.0, "-o"), (0.2, "--s")):
                pts = sorted((n, v[0]) for (mm, e, n, r), v in rows.items() if mm == m and e == eps and r == region
                             and math.isfinite(v[0]))
                if pts:
                    line, = panel.loglog([2.0 / p[0] for p in pts], [p[1] for p in pts], style,
                                         color=colours.get(m), label="%s, eps %g" % (m, eps), ms=4)
                    colours[m] = line.get_color()
        if dim == 2 and region == "all":
            for eps, mk in ((0.0, "k*"), (0.2, "kx")):
                panel.loglog([2.0 / n for n in GMLS[eps]], list(GMLS[eps].values()), mk, ms=9, label="GMLS order 3, eps %g" % eps)
        panel.set_title("%dD Laplacian RMSE, %s" % (dim, "every particle" if region == "all" else "interior particles"))
        panel.set_xlabel("dx")
        panel.set_ylabel("RMSE")
        panel.grid(True, which="both", alpha=0.3)
        panel.legend(fontsize=6)
    rows, _ = data[2]
    panel = ax[1][1]
    for (m, eps, n, region), v in rows.items():
        if region == "all" and n == TIMING_N[2]:
            panel.loglog(v[2], v[0], "o" if eps == 0 else "s", color=colours.get(m), ms=7)
            panel.annotate("%s\neps %g" % (m, eps), (v[2], v[0]), fontsize=6)
    panel.set_title("2D, n = %d: speed against error (every particle)" % TIMING_N[2])
    panel.set_xlabel("build + apply, us per particle (1 thread)")
    panel.set_ylabel("RMSE")
    panel.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    study, results = sys.argv[1], sys.argv[2]
    data = {dim: read(os.path.join(study, "%dd" % dim)) for dim in (2, 3)}
    text = ["# Operators at the edge of a cloud: the Laplacian over every particle",
            "",
            "Generated by `scripts/edge_accuracy_study.sh` (sphVerify, sin(pi x) sin(pi y) [sin(pi z)] on truncated "
            "lattices of [0,2]^D, Wendland C2, h = 1.3 dx, 1 thread). Region *all* is every particle, edges and corners "
            "included; *interior* is farther than three support radii from the edge. The GMLS rows are the issue's "
            "figures (Compadre, order 3, the same clouds), not rerun here.",
            "",
            "![edge accuracy](edgeAccuracy.png)"]
    for dim in (2, 3):
        text += tables(dim, *data[dim])
    os.makedirs(results, exist_ok=True)
    with open(os.path.join(results, "edgeAccuracy.md"), "w") as f:
        f.write("\n".join(text) + "\n")
    if ensure_matplotlib():
        figure(data, os.path.join(results, "edgeAccuracy.png"))
    print("wrote", os.path.join(results, "edgeAccuracy.md"))


if __name__ == "__main__":
    main()
