#!/usr/bin/python3
"""The kinetic-energy budget of an isph run with `energyBudget: true` (system/solver.yaml), from its
postProcessing/log.csv: per step module, the mean rate of change of the fluid's kinetic energy over a time window,
and the viscous dissipation 2 rho nu S:S dV, each also as a fraction of that dissipation.

    scripts/energy_budget.py CASE [T0 T1] [CASE [T0 T1] ...] [--plot OUT.png]

In a steady state the modules' rates sum to zero: what the lid puts in through the viscous term is what the
viscous term dissipates, less what the projection and the shift's Taylor correction change. A module that
changes the energy where the physics does not (the projection, the shift) shows here as a fraction of the
physical dissipation. The window defaults to the last fifth of the run. --plot draws, for each case, each
module's rate over time (means over windows of 1/50 of the run) as a fraction of the dissipation rate.
"""
import csv
import os
import sys
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plotting_env import ensure_matplotlib  # noqa: E402


def read_log(case):
    # (a row cut short: a run still writing)
    rows = [r for r in csv.DictReader(open(Path(case) / "postProcessing" / "log.csv")) if None not in r.values()]
    if not rows or "viscous_dissipation" not in rows[0]:
        sys.exit(f"{case}: postProcessing/log.csv has no energy columns (set energyBudget: true in system/solver.yaml)")
    return rows


def budget(case, t0=None, t1=None):
    """(window, {module: rate}, dissipation rate) over [t0, t1), rates per unit time."""
    rows = read_log(case)
    end = float(rows[-1]["time"])
    t0 = 0.8 * end if t0 is None else t0
    t1 = end + 1 if t1 is None else t1
    chosen = [r for r in rows if t0 <= float(r["time"]) < t1]
    if not chosen:
        sys.exit(f"{case}: no steps in [{t0}, {t1})")
    span = sum(float(r["dt"]) for r in chosen)
    modules = [c for c in rows[0] if c.startswith("energy_")]
    rates = {c[len("energy_"):]: sum(float(r[c]) for r in chosen) / span for c in modules}
    dissipation = sum(float(r["viscous_dissipation"]) for r in chosen) / span
    return (float(chosen[0]["time"]), float(chosen[-1]["time"])), rates, dissipation


def plot(cases, out):
    if not ensure_matplotlib():
        sys.exit("--plot needs matplotlib (python3-matplotlib)")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(cases), 1, figsize=(8, 3 * len(cases)), squeeze=False)
    for ax, case in zip(axes[:, 0], cases):
        rows = read_log(case)
        end, start = float(rows[-1]["time"]), float(rows[0]["time"])
        edges = [start + (end - start) * k / 50 for k in range(51)]
        modules = [c for c in rows[0] if c.startswith("energy_") and any(float(r[c]) != 0 for r in rows)]
        mids, series = [], {c: [] for c in modules}
        for a, b in zip(edges, edges[1:]):
            chosen = [r for r in rows if a <= float(r["time"]) < b]
            dissipation = sum(float(r["viscous_dissipation"]) for r in chosen)
            if not chosen or dissipation <= 0:
                continue
            mids.append(0.5 * (a + b))
            for c in modules:
                series[c].append(sum(float(r[c]) for r in chosen) / dissipation)
        for c in modules:
            ax.plot(mids, series[c], label=c[len("energy_"):])
        ax.axhline(0, color="0.6", lw=0.5)
        ax.set_title(f"{Path(case).name}: kinetic-energy rate per module / viscous dissipation rate", fontsize=9)
        ax.set_xlabel("t")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if argv else 2
    out = None
    if "--plot" in argv:
        k = argv.index("--plot")
        if k + 1 >= len(argv):
            sys.exit("--plot needs an output file")
        out = argv[k + 1]
        argv = argv[:k] + argv[k + 2:]
    def number(a):
        try:
            return float(a)
        except ValueError:
            return None

    runs, k = [], 0
    while k < len(argv):
        window = [number(a) for a in argv[k + 1:k + 3]]
        if len(window) == 2 and None not in window:
            runs.append((argv[k], budget(argv[k], *window)))
            k += 3
        else:
            runs.append((argv[k], budget(argv[k])))
            k += 1
    modules = []
    for _, (_, rates, _) in runs:
        modules += [m for m, v in rates.items() if v != 0 and m not in modules]
    print("| run | window | " + " | ".join(modules) + " | sum | viscous dissipation |")
    print("|---|---|" + "---|" * (len(modules) + 2))
    for case, ((a, b), rates, dissipation) in runs:
        cells = [f"{rates.get(m, 0) / dissipation:+.4f}" for m in modules]
        total = sum(rates.values()) / dissipation
        print(f"| {Path(case).name} | t = {a:.4g}-{b:.4g} | " + " | ".join(cells) + f" | {total:+.4f} | {dissipation:.4g} |")
    print("\nEach module's rate of change of the kinetic energy over the window, divided by the viscous dissipation rate "
          "(last column, per unit time).")
    if out:
        plot([case for case, _ in runs], out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
