#!/usr/bin/env python3
"""Figures and summary of an sphVerify accuracy study.

usage: plot_convergence.py OUTDIR

Reads OUTDIR/convergence.csv (model,quantity,dim,n,dx,eps,seed,region,rmse,max_abs_err,seconds_build,
seconds_apply,mean_neighbours) and writes into OUTDIR
  fig1_laplacian_rmse.png   Laplacian RMSE vs dx, every Laplacian model; rows eps = 0 (regular) and the
                            largest eps (disordered), columns region all / interior; slope-1 and slope-2 guides
  fig2_mixed_derivative.png dxy RMSE vs dx for every Hessian model (same grid)
  speed_vs_error.png        Laplacian RMSE (region all) against build+apply time per particle, one subplot per eps
  summary.md                per (dim, eps, region): RMSE per model and n, observed order between the two finest n,
                            us/particle, and the cheapest (model, n) reaching a few error thresholds
When the CSV holds several dimensions, every figure is written once per dimension with a suffix _2d / _3d.
Several seeds are averaged (arithmetic mean of the RMSE and of the timings). NaN RMSEs (an empty interior at
small n) are left out of the plots and shown as "-" in the tables.
"""
import csv
import math
import os
import sys
from collections import defaultdict

THRESHOLDS = (1e-1, 3e-2, 1e-2)


def _matplotlib():
    """Import matplotlib with the Agg backend; if this interpreter lacks it, re-run under the system python3."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        return plt
    except ImportError:
        if not os.environ.get("SPH_PLOT_REEXEC"):
            for cand in ("/usr/bin/python3", "/bin/python3", "/usr/local/bin/python3"):
                if os.path.exists(cand) and os.path.realpath(cand) != os.path.realpath(sys.executable):
                    os.environ["SPH_PLOT_REEXEC"] = "1"
                    sys.stdout.flush()
                    os.execv(cand, [cand, os.path.abspath(__file__)] + sys.argv[1:])
        return None


def fnum(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return float("nan")


def finite(x):
    return x is not None and math.isfinite(x)


def read(path):
    """Rows averaged over seeds: key (model, quantity, dim, n, eps, region) -> dict."""
    acc = defaultdict(lambda: {"rmse": [], "max": [], "build": [], "apply": [], "nb": []})
    dx = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            k = (r["model"], r["quantity"], int(r["dim"]), int(r["n"]), fnum(r["eps"]), r["region"])
            a = acc[k]
            a["rmse"].append(fnum(r["rmse"]))
            a["max"].append(fnum(r["max_abs_err"]))
            a["build"].append(fnum(r["seconds_build"]))
            a["apply"].append(fnum(r["seconds_apply"]))
            a["nb"].append(fnum(r["mean_neighbours"]))
            dx[k] = fnum(r["dx"])

    def mean(v):
        v = [x for x in v if finite(x)]
        return sum(v) / len(v) if v else float("nan")

    out = {}
    for k, a in acc.items():
        out[k] = {"rmse": mean(a["rmse"]), "max": mean(a["max"]), "build": mean(a["build"]),
                  "apply": mean(a["apply"]), "nb": mean(a["nb"]), "dx": dx[k], "seeds": len(a["rmse"])}
    return out


class Study:
    def __init__(self, rows):
        self.rows = rows
        self.dims = sorted({k[2] for k in rows})

    def eps(self, dim):
        return sorted({k[4] for k in self.rows if k[2] == dim})

    def ns(self, dim):
        return sorted({k[3] for k in self.rows if k[2] == dim})

    def models(self, dim, quantity):
        return sorted({k[0] for k in self.rows if k[2] == dim and k[1] == quantity})

    def quantities(self, dim, model):
        order = ["laplacian", "dxx", "dyy", "dzz", "dxy", "dyz", "dzx"]
        qs = {k[1] for k in self.rows if k[2] == dim and k[0] == model}
        return sorted(qs, key=lambda q: (order.index(q) if q in order else 99, q))

    def series(self, model, quantity, dim, eps, region):
        """[(n, row)] sorted by n."""
        return sorted(((k[3], v) for k, v in self.rows.items()
                       if k[0] == model and k[1] == quantity and k[2] == dim and k[4] == eps and k[5] == region),
                      key=lambda t: t[0])


def observed_order(series):
    """Order between the two finest n: log(e_coarse / e_fine) / log(n_fine / n_coarse)."""
    if len(series) < 2:
        return float("nan")
    (n1, a), (n2, b) = series[-2], series[-1]
    e1, e2 = a["rmse"], b["rmse"]
    if not (finite(e1) and finite(e2)) or e1 <= 0 or e2 <= 0 or n2 == n1:
        return float("nan")
    return math.log(e1 / e2) / math.log(n2 / n1)


def us_per_particle(row, n, dim):
    t = row["build"] + row["apply"]
    return 1e6 * t / float(n) ** dim if finite(t) else float("nan")


def fmt(x, spec=".3g"):
    return format(x, spec) if finite(x) else "-"


def suffix(study, dim):
    return "" if len(study.dims) == 1 else "_%dd" % dim


def eps_rows(study, dim):
    e = study.eps(dim)
    if not e:
        return []
    return [e[0]] if len(e) == 1 or e[0] == e[-1] else [e[0], e[-1]]


def eps_label(eps):
    return "regular (eps = 0)" if eps == 0 else "disordered (eps = %g)" % eps


# --- figures ---------------------------------------------------------------------------------------------------

MARKERS = "osD^v<>pPX*hH8d"


def style(i):
    return {"marker": MARKERS[i % len(MARKERS)], "markersize": 5, "linewidth": 1.2}


def reference_slopes(ax, xs, ys):
    """Dashed slope-1 and slope-2 guides anchored below the data at the finest dx."""
    xs = [x for x in xs if finite(x) and x > 0]
    ys = [y for y in ys if finite(y) and y > 0]
    if len(set(xs)) < 2 or not ys:
        return
    lo, hi = min(xs), max(xs)
    y0 = min(ys) * 0.5
    for p, ls in ((1, "--"), (2, ":")):
        ax.plot([lo, hi], [y0, y0 * (hi / lo) ** p], color="0.35", linestyle=ls, linewidth=1.0,
                label="slope %d" % p)


def data_ticks(ax, xs):
    """Major x ticks at the dx values of the data, labelled plainly (no overlapping minor labels)."""
    from matplotlib.ticker import NullFormatter, NullLocator
    xs = sorted({x for x in xs if finite(x) and x > 0})
    if not xs:
        return
    ax.xaxis.set_minor_locator(NullLocator())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xticks(xs)
    ax.set_xticklabels(["%g" % x for x in xs], fontsize=8)


def grid_figure(plt, study, dim, quantity, models, title, ylabel, path):
    rows = eps_rows(study, dim)
    regions = ["all", "interior"]
    fig, axes = plt.subplots(len(rows), 2, figsize=(11, 4.2 * len(rows)), squeeze=False)
    for r, eps in enumerate(rows):
        for c, region in enumerate(regions):
            ax = axes[r][c]
            xs, ys = [], []
            for i, m in enumerate(models):
                s = [(v["dx"], v["rmse"]) for n, v in study.series(m, quantity, dim, eps, region)
                     if finite(v["rmse"]) and v["rmse"] > 0]
                if not s:
                    continue
                ax.loglog([a for a, _ in s], [b for _, b in s], label=m, **style(i))
                xs += [a for a, _ in s]
                ys += [b for _, b in s]
            reference_slopes(ax, xs, ys)
            data_ticks(ax, xs)
            if not ys:
                ax.text(0.5, 0.5, "no finite data", transform=ax.transAxes, ha="center", va="center")
            ax.set_title("%s, region %s" % (eps_label(eps), region), fontsize=10)
            ax.set_xlabel("dx")
            ax.set_ylabel(ylabel)
            ax.grid(True, which="both", alpha=0.3)
    handles, labels = [], []
    for ax in axes.flat:
        for h, l in zip(*ax.get_legend_handles_labels()):
            if l not in labels:
                handles.append(h)
                labels.append(l)
    fig.legend(handles, labels, loc="lower center", ncol=min(5, max(1, len(labels))), fontsize=8, frameon=False)
    fig.suptitle(title)
    nrow = (len(labels) + 4) // 5
    fig.tight_layout(rect=(0, 0.035 * nrow / len(rows) + 0.02, 1, 0.96))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def speed_figure(plt, study, dim, models, path):
    epss = study.eps(dim)
    fig, axes = plt.subplots(1, len(epss), figsize=(5.8 * len(epss), 4.8), squeeze=False)
    for c, eps in enumerate(epss):
        ax = axes[0][c]
        any_data = False
        for i, m in enumerate(models):
            pts = [(us_per_particle(v, n, dim), v["rmse"], n) for n, v in study.series(m, "laplacian", dim, eps, "all")]
            pts = [p for p in pts if finite(p[0]) and p[0] > 0 and finite(p[1]) and p[1] > 0]
            if not pts:
                continue
            any_data = True
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], label=m, **style(i))
            for x, y, n in pts:
                ax.annotate(str(n), (x, y), textcoords="offset points", xytext=(3, 3), fontsize=6, color="0.3")
        if not any_data:
            ax.text(0.5, 0.5, "no finite data", transform=ax.transAxes, ha="center", va="center")
        ax.set_title(eps_label(eps) + ", region all", fontsize=10)
        ax.set_xlabel("build + apply time per particle [us]")
        ax.set_ylabel("Laplacian RMSE")
        ax.grid(True, which="both", alpha=0.3)
    handles, labels = axes[0][0].get_legend_handles_labels()
    for ax in axes.flat[1:]:
        for h, l in zip(*ax.get_legend_handles_labels()):
            if l not in labels:
                handles.append(h)
                labels.append(l)
    fig.legend(handles, labels, loc="lower center", ncol=min(5, max(1, len(labels))), fontsize=8, frameon=False)
    fig.suptitle("Speed vs error, %dD (points labelled with n)" % dim)
    nrow = (len(labels) + 4) // 5
    fig.tight_layout(rect=(0, 0.045 * nrow + 0.02, 1, 0.95))
    fig.savefig(path, dpi=110)
    plt.close(fig)


# --- summary ---------------------------------------------------------------------------------------------------

def summary(study):
    out = ["# Accuracy study summary", "",
           "RMSE of each model per particle count n (dx = 2/n), averaged over seeds where several were run; "
           "`order` is the observed order log(e_coarse/e_fine)/log(n_fine/n_coarse) between the two finest n; "
           "`us/particle` is (build + apply) time per particle at the finest n. \"-\" marks an undefined value "
           "(e.g. an empty interior region at small n).", ""]
    for dim in study.dims:
        ns = study.ns(dim)
        entries = []  # (label, model, quantity)
        for m in study.models(dim, "laplacian"):
            entries.append((m, m, "laplacian"))
        hess = sorted({k[0] for k in study.rows if k[2] == dim and k[1] != "laplacian"})
        for m in hess:
            for q in study.quantities(dim, m):
                entries.append(("%s (%s)" % (m, q), m, q))
        for eps in study.eps(dim):
            for region in ("all", "interior"):
                out.append("## %dD, eps = %g (%s), region %s" % (dim, eps, "regular" if eps == 0 else "disordered",
                                                                region))
                out.append("")
                out.append("| model | " + " | ".join("n=%d" % n for n in ns) + " | order | us/particle |")
                out.append("|---|" + "---:|" * (len(ns) + 2))
                for label, m, q in entries:
                    s = dict(study.series(m, q, dim, eps, region))
                    if not s:
                        continue
                    ser = study.series(m, q, dim, eps, region)
                    cells = [fmt(s[n]["rmse"]) if n in s else "" for n in ns]
                    nmax = ser[-1][0]
                    out.append("| %s | %s | %s | %s |" % (label, " | ".join(cells), fmt(observed_order(ser), ".2f"),
                                                          fmt(us_per_particle(s[nmax], nmax, dim), ".3g")))
                out.append("")
                out += cheapest(study, dim, eps, region)
                out.append("")
    return "\n".join(out) + "\n"


def cheapest(study, dim, eps, region):
    lines = []
    cands = []
    for m in study.models(dim, "laplacian"):
        for n, v in study.series(m, "laplacian", dim, eps, region):
            t = v["build"] + v["apply"]
            if finite(v["rmse"]) and finite(t):
                cands.append((t, m, n, v["rmse"]))
    if not study.models(dim, "laplacian"):
        return lines  # a study of gradient models only: no Laplacian thresholds to report
    for x in THRESHOLDS:
        ok = sorted(c for c in cands if c[3] <= x)
        where = "%dD, eps = %g, region %s" % (dim, eps, region)
        if ok:
            t, m, n, e = ok[0]
            lines.append("- cheapest model reaching Laplacian RMSE <= %g at %s: **%s at n = %d** "
                         "(RMSE %.3g, build+apply %.3g ms, %.3g us/particle)"
                         % (x, where, m, n, e, 1e3 * t, 1e6 * t / float(n) ** dim))
        else:
            lines.append("- no model reaches Laplacian RMSE <= %g at %s" % (x, where))
    return lines


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    outdir = argv[1]
    path = os.path.join(outdir, "convergence.csv")
    if not os.path.exists(path):
        print("plot_convergence.py: %s not found" % path, file=sys.stderr)
        return 1
    study = Study(read(path))
    if not study.rows:
        print("plot_convergence.py: %s has no data rows" % path, file=sys.stderr)
        return 1
    plt = _matplotlib()
    written = []
    with open(os.path.join(outdir, "summary.md"), "w") as f:
        f.write(summary(study))
    written.append("summary.md")
    if plt is None:
        print("plot_convergence.py: matplotlib not available; wrote only summary.md", file=sys.stderr)
        return 3
    for dim in study.dims:
        sfx = suffix(study, dim)
        lap = study.models(dim, "laplacian")
        if lap:
            name = "fig1_laplacian_rmse%s.png" % sfx
            grid_figure(plt, study, dim, "laplacian", lap, "Laplacian RMSE vs dx, %dD" % dim, "Laplacian RMSE",
                        os.path.join(outdir, name))
            written.append(name)
            name = "speed_vs_error%s.png" % sfx
            speed_figure(plt, study, dim, lap, os.path.join(outdir, name))
            written.append(name)
        hess = study.models(dim, "dxy")
        if hess:
            name = "fig2_mixed_derivative%s.png" % sfx
            grid_figure(plt, study, dim, "dxy", hess, "Mixed derivative d2phi/dxdy RMSE vs dx, %dD" % dim,
                        "dxy RMSE", os.path.join(outdir, name))
            written.append(name)
    print("plot_convergence.py: wrote " + ", ".join(os.path.join(outdir, w) for w in written))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
