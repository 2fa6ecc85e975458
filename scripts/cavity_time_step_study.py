#!/usr/bin/env python3
"""The Re = 1000 cavity's time step against the shift per step: deviation, cost and stability.

usage: scripts/cavity_time_step_study.py [OUT_DIR] [--jobs 2] [--no-run]
       (default build/studies/cavityTimeStep; each run takes 6-15 minutes on one thread; finished runs are reused;
       --no-run: only the report, from the runs there are)

Each variant is cases/lidDrivenCavityRe1000 with cfl, shifting.A, shifting.maxShift (dx per step) and
shifting.limiter set as in VARIANTS; the case's other settings are kept, including its end (t = 50 or the
steady-state stop). The runs take one thread each, --jobs of them at a time, so their wall times compare only with
one another. The shift per step is A h |u| dt grad C = A cfl h^2 (|u| / u_max) grad C: A cfl is the diffusion number
of an explicit step (docs/results/stability.md, section 16), and A alone the shift per unit time.

Writes docs/results/cavityTimeStep.md (per variant: where it ended, the deviation from Botella & Peyret (1998) at
the end and averaged over the samples of the last 10 L/U, the steps, PPE iterations and ill-conditioned rows per
step) and docs/results/cavityTimeStep.png (v RMS against time).
"""
import csv
import os
import re
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from case_runs import BIN, ROOT, case_value, copy_case, edit, set_block_key  # noqa: E402
from deviation_history import deviation_history  # noqa: E402
from plotting_env import ensure_matplotlib  # noqa: E402

CASE = "lidDrivenCavityRe1000"
# (cfl, A, maxShift, limiter); the report marks the case's own
VARIANTS = [
    (0.2, 2.0, 0.2, "none"),
    (0.2, 2.0, 0.2, "bounded"),
    (0.2, 1.3333, 0.2, "bounded"),
    (0.2, 1.0, 0.2, "bounded"),
    (0.3, 2.0, 0.2, "none"),
    (0.3, 1.3333, 0.3, "none"),
    (0.3, 1.3333, 0.3, "bounded"),
    (0.3, 1.0, 0.3, "bounded"),
    (0.4, 2.0, 0.2, "none"),
    (0.4, 1.0, 0.4, "none"),
    (0.4, 1.0, 0.4, "bounded"),
    (0.4, 1.3333, 0.4, "bounded"),
]


def name(v):
    return "cfl{:g}_A{:g}_shift{:g}_{}".format(*v)


def make_run(folder, v):
    cfl, A, shift, limiter = v
    copy_case(CASE, folder)
    edit(os.path.join(folder, "system", "controlDict.yaml"), r"^cfl:.*$", f"cfl: {cfl!r}")
    solver = os.path.join(folder, "system", "solver.yaml")
    for key, value in (("A", A), ("maxShift", shift), ("limiter", limiter)):
        set_block_key(solver, "shifting", key, value)


def case_settings():
    """The case's own (cfl, A, maxShift, limiter)."""
    return (float(case_value(CASE, "controlDict", "cfl")), float(case_value(CASE, "solver", "A")),
            float(case_value(CASE, "solver", "maxShift")), case_value(CASE, "solver", "limiter", "none"))


def outcome(folder):
    """(how the run ended, its end-of-run deviations (u, v) or None, seconds or None)."""
    log = os.path.join(folder, "log.txt")
    if not os.path.exists(log):
        return "not run", None, None
    text = open(log).read()
    m = re.search(r"(\d+) steps to t = ([0-9.e+-]+)( \(steady\))? in ([0-9.e+-]+) s", text)
    stop = re.search(r"step (\d+) \(t = ([0-9.e+-]+)\): (.*?) at particle \d+ \(x = ([0-9.e+-]+) ([0-9.e+-]+)", text)
    if stop:
        return f"stopped at t = {float(stop.group(2)):.2f}: {stop.group(3)} at ({float(stop.group(4)):.1f}, {float(stop.group(5)):.1f})", None, None
    if not m:
        return "did not finish", None, None
    dev = [float(re.search(rf"{line} vs reference: RMS ([0-9.e+-]+) U", text).group(1))
           for line in ("u_vertical_centreline", "v_horizontal_centreline")]
    return (f"t = {float(m.group(2)):.1f}" + (" (steady)" if m.group(3) else "")), dev, float(m.group(4))


def step_log(folder):
    with open(os.path.join(folder, "postProcessing", "log.csv")) as f:
        rows = [r for r in csv.DictReader(f) if r.get("ill_conditioned_rows")]  # (a running run's last line may be partial)
    n = max(len(rows), 1)
    return len(rows), sum(float(r["ppe_iterations"]) for r in rows) / n, sum(float(r["ill_conditioned_rows"]) for r in rows) / n


def main():
    args = [a for i, a in enumerate(sys.argv[1:], 1) if not a.startswith("--") and not sys.argv[i - 1].startswith("--")]
    out = args[0] if args else os.path.join(ROOT, "build", "studies", "cavityTimeStep")
    jobs = int(sys.argv[sys.argv.index("--jobs") + 1]) if "--jobs" in sys.argv else 2
    if "--no-run" not in sys.argv:
        pending = [v for v in VARIANTS if outcome(os.path.join(out, name(v)))[0] in ("not run", "did not finish")]
        pending.sort(key=lambda v: v[3] != "bounded")  # the limited variants first: the controls without it stop early
        running = []
        while pending or running:
            while pending and len(running) < jobs:
                v = pending.pop(0)
                folder = os.path.join(out, name(v))
                make_run(folder, v)
                logf = open(os.path.join(folder, "log.txt"), "w")
                running.append((v, subprocess.Popen([BIN, "-case", folder, "-threads", "1", "--no-progress"], stdout=logf,
                                                    stderr=subprocess.STDOUT)))
                print(f"{name(v)}: started", flush=True)
            time.sleep(5)
            for v, p in [r for r in running if r[1].poll() is not None]:
                running.remove((v, p))
                print(f"{name(v)}: {outcome(os.path.join(out, name(v)))[0]}", flush=True)
    report(out)


def report(out):
    lines = ["# The Re = 1000 cavity: time step against the shift per step", "",
             "`scripts/cavity_time_step_study.py`: cases/lidDrivenCavityRe1000 with cfl, shifting.A, shifting.maxShift (dx",
             "per step) and shifting.limiter changed, the rest as shipped (to t = 50 or the steady-state stop). One",
             "thread per run, beside one or two other runs: the wall times are rough, the steps and PPE iterations are",
             "the cost (the case's 2-thread time: its README). A cfl is the diffusion",
             "number of the shift's explicit step, A the shift per unit time. Deviation: RMS / U from Botella & Peyret",
             "(1998) on the case's 17 points per centreline, at the end, and averaged over the samples of the last 10 L/U",
             "before it (one per L/U). Per step: PPE iterations and ill-conditioned rows, averaged over the run.",
             "What the rows show, and why the case keeps cfl 0.2 with A = 2 (cfl 0.3 with A = 1.3333 fails at 50 and 75",
             "particles per side): `firstOrderSuspects.md`, section \"The time step moves the steady deviation\".", "",
             "| cfl | A | A cfl | maxShift | limiter | end | u RMS | v RMS | u, v over the last 10 L/U | steps | PPE its | ill rows | wall s |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    histories = {}
    shipped = case_settings()
    for v in VARIANTS:
        folder = os.path.join(out, name(v))
        end, dev, seconds = outcome(folder)
        cells = [f"{v[0]:g}", f"{v[1]:g}", f"{v[0] * v[1]:.2f}", f"{v[2]:g}", v[3] + (" (**the case**)" if v == shipped else ""), end]
        if os.path.exists(os.path.join(folder, "postProcessing", "log.csv")) and end != "not run":
            steps, its, ill = step_log(folder)
            mean = ""
            if dev:
                header, rows = deviation_history(folder)
                histories[v] = (header, rows)
                iu, iv = header.index("u_vertical_centreline_rms"), header.index("v_horizontal_centreline_rms")
                last = [r for r in rows if r[0] >= rows[-1][0] - 10 - 1e-6]
                mean = f"{sum(r[iu] for r in last) / len(last):.4f}, {sum(r[iv] for r in last) / len(last):.4f}"
            cells += [f"{dev[0]:.4f}" if dev else "", f"{dev[1]:.4f}" if dev else "", mean, str(steps), f"{its:.1f}",
                      f"{ill:.1f}", f"{seconds:.0f}" if seconds else ""]
        else:
            cells += [""] * 7
        lines.append("| " + " | ".join(cells) + " |")
    open(os.path.join(ROOT, "docs", "results", "cavityTimeStep.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))
    if not histories or not ensure_matplotlib():
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, line in zip(axes, ("u_vertical_centreline_rms", "v_horizontal_centreline_rms")):
        for v, (header, rows) in histories.items():
            k = header.index(line)
            case = v == shipped
            ax.semilogy([r[0] for r in rows], [r[k] for r in rows], lw=2.5 if case else 1.2,
                        label="cfl {:g}, A {:g}, maxShift {:g}, {}".format(*v) + (" (the case)" if case else ""))
        ax.set_xlabel("t [L/U]")
        ax.set_title(line.replace("_rms", "") + ": RMS / U against Botella & Peyret")
        ax.set_ylim(0.005, 0.1)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(ROOT, "docs", "results", "cavityTimeStep.png"), dpi=110)


if __name__ == "__main__":
    ensure_matplotlib()  # first: without matplotlib here it re-runs this script under /usr/bin/python3
    main()
