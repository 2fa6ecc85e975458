#!/usr/bin/env python3
"""Free-surface figures: the still tank (pressure against depth) and Martin & Moyce's dam break (surge front).

usage: scripts/free_surface_study.py [OUT_DIR] [--end-T T] [--no-run]   (default build/studies/freeSurface; ~40 minutes)

Runs, on 2 threads, one run at a time:
  - cases/hydrostaticTank as shipped (40 x 40, to t sqrt(g/H) = 20), and sphVerify's Laplacian models on its
    cloud (the water and its walls, the free surface its top edge) for the hydrostatic 1 - y and for (1 - y)^2;
  - cases/damBreak2D at a / dx = 25 and 50 (the shipped case), to T = t sqrt(2 g / a) = --end-T (default: the
    case's own end, T = 20), and at a / dx = 100 to T = 2.7 (through the Martin & Moyce points: the front's
    convergence with the spacing);
  - the dam break at a / dx = 50 to T = 5 with the density relaxation of the stabilised ISPH at 0, 0.03 and 0.2
    instead of the case's 0.1: volume drift and front;
  - the dam break to T = 20 at both resolutions with one of its settings changed (no surfaceCollision, its
    distance 0.7, no densityRelaxation, neither, no wallInterpolationLimit, no positiveLaplacian, the NORMAL
    Laplacian): how far each gets, and its volume drift;
and writes docs/results/hydrostaticTank.{md,png} and docs/results/damBreak2D.{md,png}: the tank's pressure error
per layer, speed, flatness and volume; the dam break's surge front Z = z / a against T with every Martin & Moyce
(1952) point with Z < 4, the far-wall pressures, the volume drift and the wall time. A run the health guard stops
is reported with its time and message, not dropped.
"""
import csv
import math
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plotting_env import ensure_matplotlib  # noqa: E402
from case_runs import BIN, ROOT, copy_case, edit, last_vtk  # noqa: E402

A = 0.05715  # Martin & Moyce's column width (m)
G = 9.81
T_SCALE = math.sqrt(2 * G / A)  # T = t * T_SCALE
REFERENCE = os.path.join(ROOT, "..", "shared", "reference", "martinMoyce1952", "surge_front_a2.25in.csv")
RESULTS = os.path.join(ROOT, "docs", "results")
VERIFY = os.path.join(os.path.dirname(BIN), "sphVerify")
SURFACE_MODELS = "FULL_INVERSE2,FULL_INVERSE2_ROBUST,PART_INVERSE2,EDGE_CUBIC,NORMAL"


def run(folder, threads=2):
    """sphRun on the folder: (exit code, wall seconds, last line of its output)."""
    start = time.time()
    out = subprocess.run([BIN, "-case", folder, "-threads", str(threads), "--no-progress"], capture_output=True, text=True)
    open(os.path.join(folder, "log.txt"), "w").write(out.stdout + out.stderr)
    last = (out.stderr.strip() or out.stdout.strip()).splitlines()[-1] if (out.stderr.strip() or out.stdout.strip()) else ""
    return out.returncode, time.time() - start, last


def run_once(folder, no_run, prepare):
    """prepare() the case in folder and run it, keeping (exit code, wall seconds, last line) in its status.txt;
    with --no-run, read them back from there."""
    status = os.path.join(folder, "status.txt")
    if not no_run:
        prepare()
        code, wall, last = run(folder)
        open(status, "w").write(f"{code}\t{wall}\t{last}")
    code, wall, last = open(status).read().split("\t", 2)
    return int(code), float(wall), last


def table(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) if r[k] not in ("", "nan") else math.nan for r in rows] for k in rows[0]} if rows else {}


def surface_operators(out, no_run):
    """Markdown rows: the Laplacian models' error on the tank's cloud, interior and edge rows."""
    import random
    folder = os.path.join(out, "tankOperators")
    os.makedirs(folder, exist_ok=True)
    dx = 0.025
    rows = ["", "sphVerify on the tank's cloud (the water [0, 1]^2 on a lattice or displaced by up to 0.2 dx, seed 1, and",
            "three regular wall layers on the left, right and floor: 1,978 points, h/dx 1.3; edge: within 0.065 = 2.6 dx",
            "of the cloud's edge, i.e. the free surface's rows and the walls' outer rows), max abs error of the Laplacian:",
            "", "| model | field | cloud | interior | edge |", "|---|---|---|---|---|"]
    for disorder in (0.0, 0.2):
        cloud = os.path.join(folder, f"tank_eps{disorder}.csv")
        rng = random.Random(1)
        with open(cloud, "w") as f:
            f.write("x,y,volume\n")
            for i in range(-3, 43):
                for j in range(-3, 40):
                    water = 0 <= i < 40 and j >= 0
                    ex, ey = ((rng.uniform(-1, 1) * disorder * dx, rng.uniform(-1, 1) * disorder * dx) if water else (0, 0))
                    f.write(f"{(i + 0.5) * dx + ex!r},{(j + 0.5) * dx + ey!r},{dx * dx!r}\n")
        for name, field in (("hydrostatic", "1 - y"), ("quadratic", "(1 - y)^2")):
            target = os.path.join(folder, f"{name}_eps{disorder}")
            if not no_run:
                subprocess.run([VERIFY, "--points", cloud, "--field", field, "--models", SURFACE_MODELS, "--edge-distance",
                                "0.065", "--out", target, "--threads", "2", "--no-plots"], check=True, capture_output=True)
            with open(os.path.join(target, "points_summary.csv")) as f:
                summary = {(r["model"], r["region"]): float(r["max_abs_err"]) for r in csv.DictReader(f)}
            for model in SURFACE_MODELS.split(","):
                rows.append(f"| {model} | {field} | {'lattice' if disorder == 0 else 'eps 0.2'} | "
                            f"{summary[(model, 'interior')]:.1e} | {summary[(model, 'edge')]:.1e} |")
    return rows


def tank(out, no_run):
    import numpy as np
    import matplotlib.pyplot as plt
    folder = os.path.join(out, "hydrostaticTank")
    if not no_run:
        copy_case("hydrostaticTank", folder)
        code, wall, last = run(folder)
        if code != 0:
            raise SystemExit(f"hydrostaticTank failed: {last}")
    _, x, f = last_vtk(folder)
    fluid = f["marker"] == 0
    p, layer, u = f["pressure"], f["freeSurface"], f["velocity"]
    H, dx = 1.0, 0.025
    err = np.abs(p - (H - x[:, 1]))
    log = table(os.path.join(folder, "postProcessing", "log.csv"))
    vol = np.array(log["fluid_volume"])
    surface = fluid & (layer == 2)
    rows = [("below the surface layer (layers 0, 1)", fluid & (layer < 2)), ("surface layer (2)", surface), ("all fluid", fluid)]
    md = ["# Still water in a tank: hydrostatic pressure, rest, a flat surface",
          "",
          "`scripts/free_surface_study.py` (cases/hydrostaticTank: depth H = 1, 40 x 40 particles, walls above the water,",
          "g = 1, rho = 1, to t sqrt(g/H) = 20, freeSurface.condition particleEdge).",
          "",
          "| particles | count | max abs(p - rho g (H - y)) / (rho g H) |",
          "|---|---|---|"]
    for name, m in rows:
        md.append(f"| {name} | {int(m.sum())} | {err[m].max():.2e} |")
    md += ["",
           f"- Largest speed over the run: {max(log['max_speed']):.2e} sqrt(g H) (target 1e-3).",
           f"- Surface particles' heights at the end: {x[surface, 1].min():.6f} .. {x[surface, 1].max():.6f}, a spread of "
           f"{(x[surface, 1].max() - x[surface, 1].min()) / dx:.2e} dx (target 0.1 dx).",
           f"- Fluid volume (log.csv fluid_volume): drift {abs(vol[-1] / vol[0] - 1):.1e}; fluid particles at the end "
           f"{int(fluid.sum())} of 1600, all inside the tank: {bool(((x[fluid, 0] > 0) & (x[fluid, 0] < 1) & (x[fluid, 1] > 0)).all())}.",
           "- With `condition: particleCentre` (p = 0 at the surface particles' centres) every pressure is rho g dx/2 =",
           "  0.0125 rho g H short: the surface then sits half a spacing too low (the regression test's negative control).",
           ""] + surface_operators(out, no_run) + [""]
    open(os.path.join(RESULTS, "hydrostaticTank.md"), "w").write("\n".join(md))
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    depth = H - x[fluid, 1]
    ax[0].plot(p[fluid], depth, ".", ms=3, label="libsph, every fluid particle")
    ax[0].plot([0, 1], [0, 1], "k-", lw=1, label="rho g (H - y)")
    ax[0].invert_yaxis()
    ax[0].set_xlabel("p / (rho g H)")
    ax[0].set_ylabel("depth (H - y) / H")
    ax[0].legend()
    ax[0].set_title("pressure against depth, t sqrt(g/H) = 20")
    ax[1].semilogx(np.maximum(err[fluid], 1e-16), depth, ".", ms=3)
    ax[1].invert_yaxis()
    ax[1].set_xlabel("|p - rho g (H - y)| / (rho g H)")
    ax[1].set_title("error (surface particles at the top)")
    fig.tight_layout()
    fig.savefig(os.path.join(RESULTS, "hydrostaticTank.png"), dpi=110)


def dam_break_case(folder, per_a, end_T):
    copy_case("damBreak2D", folder)
    dx = A / per_a
    geometry = os.path.join(folder, "constant", "geometry.yaml")
    edit(geometry, r"^spacing:.*$", f"spacing: {dx:.7g}")
    edit(geometry, r"min: \[-0\.003429, -0\.003429\]", f"min: [{-3 * dx:.7g}, {-3 * dx:.7g}]")
    edit(geometry, r"max: \[0\.232029, 0\]", f"max: [{4 * A + 3 * dx:.7g}, 0]")
    edit(geometry, r"min: \[-0\.003429, 0\]", f"min: [{-3 * dx:.7g}, 0]")
    edit(geometry, r"max: \[0\.232029, 0\.17145\]", f"max: [{4 * A + 3 * dx:.7g}, 0.17145]")
    if end_T:
        edit(os.path.join(folder, "system", "controlDict.yaml"), r"^endTime:.*$", f"endTime: {end_T / T_SCALE:.6g}")


# The dam break to T = 20 with one setting changed: (name, file, pattern, replacement).
VARIANTS = [("as shipped", None, None, None),
            ("no surfaceCollision", "system/solver.yaml", r"^surfaceCollision: .*\n", ""),
            ("surfaceCollision distance 0.7", "system/solver.yaml", r"distance: 0\.5\}", "distance: 0.7}"),
            ("no densityRelaxation", "system/solver.yaml", r"^densityRelaxation: .*\n", ""),
            ("neither of the two", "system/solver.yaml", r"^densityRelaxation: .*\nsurfaceCollision: .*\n", ""),
            ("no wallInterpolationLimit", "system/solver.yaml", r"^wallInterpolationLimit: 5", "wallInterpolationLimit: 1e300"),
            ("no positiveLaplacian", "system/solver.yaml", r"^positiveLaplacian: \{enabled: true", "positiveLaplacian: {enabled: false"),
            ("laplacian NORMAL", "system/schemes.yaml", r"^laplacian: FULL_INVERSE2", "laplacian: NORMAL")]
FINE_END_T = 2.7  # the a / dx = 100 run's end: past the last Martin & Moyce point with Z < 4 (T = 2.55)
# The density relaxation of the stabilised ISPH (Asai et al. 2012) at a / dx = 50 to T = 5: alpha (the case's is 0.1).
RELAXATIONS = [0.0, 0.03, 0.2]
SHIPPED_RELAXATION = 0.1
RELAXATION_END_T = 5.0


def front_at(probes, T):
    """Z of the surge front at T (None when the run did not get there)."""
    import numpy as np
    t = np.array(probes["time"]) * T_SCALE
    return float(np.interp(T, t, np.array(probes["front"]) / A)) if T <= t[-1] else None


def until(r, end_T):
    """A run's log and probes up to end_T (T), for comparing runs of different lengths."""
    cut = {}
    for name in ("log", "probes"):
        t = r[name]["time"]
        n = sum(1 for x in t if x * T_SCALE <= end_T + 1e-9)
        cut[name] = {k: v[:n] for k, v in r[name].items()}
    return dict(r, **cut)


def relaxation(out, no_run, ref, shipped):
    """Markdown rows: the dam break at a / dx = 50 to T = 5 with densityRelaxation alpha, against the shipped run
    (alpha 0.1) up to T = 5."""
    import numpy as np
    points = [(T, Z) for T, Z in ref if Z < 4]
    end_T = RELAXATION_END_T
    rows = ["", f"With the density relaxation of the stabilised ISPH (`densityRelaxation: alpha`, Asai et al. 2012), "
            f"a / dx = 50, to T = {end_T:g}: volume drift and front against Martin & Moyce:", "",
            "| alpha | reached T | steps | volume drift (max) | largest density error | " +
            " | ".join(f"front at T = {T:.2f}" for T, _ in points) + " |",
            "|---|---|---|---|---|" + "---|" * len(points)]
    runs = [(SHIPPED_RELAXATION, until(shipped, end_T))]
    for alpha in RELAXATIONS:
        folder = os.path.join(out, f"damBreak2D_50_densityRelaxation{alpha}")

        def prepare():
            dam_break_case(folder, 50, end_T)
            edit(os.path.join(folder, "system", "solver.yaml"), r"^densityRelaxation: [0-9.]+", f"densityRelaxation: {alpha}")
        code = run_once(folder, no_run, prepare)[0]
        runs.append((alpha, dict(code=code, probes=table(os.path.join(folder, "postProcessing", "probes.csv")),
                                 log=table(os.path.join(folder, "postProcessing", "log.csv")))))
    for alpha, r in sorted(runs, key=lambda run: run[0]):
        v = np.array(r["log"]["fluid_volume"])
        error = max(r["log"]["density_error"]) if "density_error" in r["log"] else None
        fronts = [front_at(r["probes"], T) for T, _ in points]
        rows.append(f"| {alpha:g} | {r['log']['time'][-1] * T_SCALE:.2f}{'' if r['code'] == 0 else ' (stopped)'} | {len(v)} | "
                    f"{np.abs(v / v[0] - 1).max() * 100:.2f} % | {'-' if error is None else f'{error:.3f}'} | " +
                    " | ".join("-" if z is None else f"{100 * (z / Z - 1):+.1f} %" for z, (_, Z) in zip(fronts, points)) + " |")
    rows += ["", "The fluid volume of an interior particle is 1 / sum_j w_ij, the kernel sum the relaxation drives to its "
             "lattice value, so the volume drift is not an independent check of it; the front is."]
    return rows


def stability(out, no_run, shipped):
    """Markdown rows: how far each variant gets towards T = 20 at a / dx = 25 and 50 (shipped: per a / dx, the
    folder of the main run, when that ran to T = 20)."""
    rows = ["", "How far the run gets towards T = 20 (the health guard's stop, or the end), the largest volume drift on the "
            "way and the steps taken:", "",
            "| setting | a / dx = 25 | a / dx = 50 |", "|---|---|---|"]
    for name, file, pattern, replacement in VARIANTS:
        cells = []
        for per_a in (25, 50):
            folder = os.path.join(out, f"damBreak2D_T20_{per_a}_{name.replace(' ', '_').replace('/', '')}")
            reuse = file is None and per_a in shipped  # the main run of this spacing: read back, not run again
            if reuse:
                folder = shipped[per_a]

            def prepare():
                dam_break_case(folder, per_a, 20.0)
                if file:
                    edit(os.path.join(folder, file), pattern, replacement)
            code = run_once(folder, no_run or reuse, prepare)[0]
            log = table(os.path.join(folder, "postProcessing", "log.csv"))
            v = [x / log["fluid_volume"][0] - 1 for x in log["fluid_volume"]]
            cells.append(f"T = {log['time'][-1] * T_SCALE:.2f}" + (" (end)" if code == 0 else " (stopped)") +
                         f", drift {100 * max(abs(x) for x in v):.2f} %, {len(v)} steps")
        rows.append(f"| {name} | " + " | ".join(cells) + " |")
    return rows


def dam_break(out, no_run, end_T):
    import numpy as np
    import matplotlib.pyplot as plt
    ref = np.loadtxt(REFERENCE, delimiter=",", skiprows=1)
    runs = []
    for per_a in (25, 50, 100):
        folder = os.path.join(out, f"damBreak2D_{per_a}")
        # a / dx = 100 only through the Martin & Moyce points (T < 2.7): is the front's offset the spacing's?
        end = min(end_T or 5.0, FINE_END_T) if per_a == 100 else end_T
        code, wall, last = run_once(folder, no_run, lambda: dam_break_case(folder, per_a, end))
        probes = table(os.path.join(folder, "postProcessing", "probes.csv"))
        log = table(os.path.join(folder, "postProcessing", "log.csv"))
        runs.append(dict(per_a=per_a, code=code, wall=wall, last=last, probes=probes, log=log, folder=folder))
    md = ["# Dam break (Martin & Moyce 1952): surge front, far-wall pressure, volume",
          "",
          f"`scripts/free_surface_study.py{' --end-T ' + str(end_T) if end_T else ''}` (cases/damBreak2D: a = 57.15 mm, "
          "column a x 2a against the left wall of a tank 4a x 3a, water, g = 9.81 m/s^2; 2 threads).",
          "The front is the farthest fluid particle within 0.1a of the floor plus dx/2; T = t sqrt(2 g / a), Z = z / a.",
          "",
          "| a / dx | fluid particles | reached T | steps | wall time (s) | volume drift (max) | outcome |",
          "|---|---|---|---|---|---|---|"]
    for r in runs:
        v = np.array(r["log"]["fluid_volume"])
        md.append(f"| {r['per_a']} | {2 * r['per_a'] ** 2} | {r['log']['time'][-1] * T_SCALE:.2f} | {len(v)} | {r['wall']:.1f} | "
                  f"{np.abs(v / v[0] - 1).max() * 100:.2f} % | {'end of run' if r['code'] == 0 else r['last'][:140]} |")
    md += ["", "Surge front against every Martin & Moyce point with Z < 4:", "",
           "| T | Z (Martin & Moyce) | " + " | ".join(f"Z, a/dx = {r['per_a']} | deviation" for r in runs) + " |",
           "|---|---|" + "---|---|" * len(runs)]
    for T, Z in ref:
        if Z >= 4:
            continue
        cells = []
        for r in runs:
            z = front_at(r["probes"], T)
            cells += ["(not reached)", ""] if z is None else [f"{z:.3f}", f"{100 * (z / Z - 1):+.1f} %"]
        md.append(f"| {T:.3f} | {Z:.3f} | " + " | ".join(cells) + " |")
    early = [(T, Z) for T, Z in ref if Z < 4 and T < 2.1]
    spread = [[100 * (front_at(r["probes"], T) / Z - 1) for r in runs if front_at(r["probes"], T) is not None] for T, Z in early]
    md += ["", "Up to T = 2.1 the front's deviation spans " +
           ", ".join(f"{min(d):+.1f} to {max(d):+.1f} % at T = {T:.2f}" for d, (T, _) in zip(spread, early)) +
           f" over a / dx = {', '.join(str(r['per_a']) for r in runs)}: it " +
           ("shrinks" if all(abs(d[-1]) < abs(d[0]) - 3 for d in spread) else "does not shrink") +
           " with the spacing (the finest run against the coarsest, by more than 3 points at every T)."]
    md += ["", "The same comparison as a time: the run reaches each Martin & Moyce front position Z earlier, by dT = "
           "T(Martin & Moyce) - T(libsph at Z):", "",
           "| Z (Martin & Moyce) | " + " | ".join(f"dT, a/dx = {r['per_a']}" for r in runs) + " |",
           "|---|" + "---|" * len(runs)]
    offsets = []
    for T, Z in ref:
        if Z >= 4:
            continue
        cells = []
        for r in runs:
            t = np.array(r["probes"]["time"]) * T_SCALE
            reach = np.maximum.accumulate(np.array(r["probes"]["front"]) / A)  # the farthest front so far
            dT = T - float(np.interp(Z, reach, t)) if reach[-1] >= Z else None
            cells.append("-" if dT is None else f"{dT:+.3f}")
            if dT is not None:
                offsets.append(dT)
        md.append(f"| {Z:.3f} | " + " | ".join(cells) + " |")
    md += ["", f"dT lies between {min(offsets):+.3f} and {max(offsets):+.3f} (t = dT / sqrt(2 g / a) = "
           f"{1000 * min(offsets) / T_SCALE:.0f}-{1000 * max(offsets) / T_SCALE:.0f} ms) at every point and spacing: the "
           "front moves at the experiment's speed, a constant time ahead of it, which is what a later start of the "
           "experiment's collapse (the release of the column) would give. The comparison above is not shifted by it."]
    md += relaxation(out, no_run, ref, runs[1])
    md += stability(out, no_run, {r["per_a"]: r["folder"] for r in runs
                                  if r["per_a"] != 100 and r["log"]["time"][-1] * T_SCALE > 19.99 - 1e-9 and (end_T or 20) >= 20})
    md.append("")
    open(os.path.join(RESULTS, "damBreak2D.md"), "w").write("\n".join(md))
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    ax[0].plot(ref[:, 0], ref[:, 1], "ko", label="Martin & Moyce 1952")
    for r in runs:
        t = np.array(r["probes"]["time"]) * T_SCALE
        ax[0].plot(t, np.array(r["probes"]["front"]) / A, "-", label=f"libsph, a/dx = {r['per_a']}")
        for name, style in (("p_wall_0.1a", "-"), ("p_wall_0.4a", "--")):
            ax[1].plot(t, np.array(r["probes"][name]) / (1000 * G * 2 * A), style, label=f"{name}, a/dx = {r['per_a']}")
    ax[0].axhline(4, color="grey", lw=0.8)
    ax[0].set_xlim(0, 5)  # the front stays at the far wall (Z = 4) after T = 3.2
    ax[0].set_ylim(1, 5)
    ax[0].set_xlabel("T = t sqrt(2 g / a)")
    ax[0].set_ylabel("Z = z / a")
    ax[0].legend()
    ax[0].set_title("surge front (far wall at Z = 4)")
    ax[1].set_xlabel("T")
    ax[1].set_ylabel("p / (rho g 2a)")
    ax[1].set_title("pressure on the far wall")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(RESULTS, "damBreak2D.png"), dpi=110)


def main():
    ensure_matplotlib()  # first: without matplotlib here it re-runs this script under /usr/bin/python3
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    end_T = float(sys.argv[sys.argv.index("--end-T") + 1]) if "--end-T" in sys.argv else None
    if end_T is not None:
        args = [a for a in args if a != sys.argv[sys.argv.index("--end-T") + 1]]
    out = args[0] if args else os.path.join(ROOT, "build", "studies", "freeSurface")
    os.makedirs(out, exist_ok=True)
    no_run = "--no-run" in sys.argv
    tank(out, no_run)
    dam_break(out, no_run, end_T)
    print("wrote docs/results/hydrostaticTank.{md,png} and docs/results/damBreak2D.{md,png}")


if __name__ == "__main__":
    main()
