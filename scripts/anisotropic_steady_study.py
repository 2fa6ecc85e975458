#!/usr/bin/env python3
"""Steady anisotropic diffusion (anisotropy ratio 1000) on the unit disk: error, order and solver iterations against N.

usage: scripts/anisotropic_steady_study.py [OUT_DIR] [--max-n N]   (default build/studies/anisotropicSteady; ~5 minutes)

Runs cases/anisotropicSteady (one steady solve, GMRES + amgStandard to 1e-10) at about 1e4, 3e4, 1e5, 3e5 and 1e6 fluid
particles (dx = 1 / round(sqrt(N / pi))), 2 threads, one run at a time, and for comparison amg (aggressive coarsening) and ilu0 up to 1e5. Writes
docs/results/anisotropicSteady.md and docs/results/anisotropicSteady.png (error against dx, iterations against N).
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plotting_env import ensure_matplotlib  # noqa: E402
from case_runs import ROOT, copy_case, edit, run_diffusion_case  # noqa: E402

SIZES = [1e4, 3e4, 1e5, 3e5, 1e6]
ILU_UP_TO = 1e5


def make_case(N, preconditioner, folder):
    copy_case("anisotropicSteady", folder)
    dx = 1.0 / round(math.sqrt(N / math.pi))  # the disk's radius a multiple of dx (rings dx apart)
    edit(os.path.join(folder, "constant", "geometry.yaml"), r"^spacing:.*$", f"spacing: {dx!r}")
    edit(os.path.join(folder, "system", "diffusion.yaml"), r"preconditioner: \w+", f"preconditioner: {preconditioner}")
    return dx


def main():
    ensure_matplotlib()  # first: without matplotlib here it re-runs this script under /usr/bin/python3
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    maxN = float(sys.argv[sys.argv.index("--max-n") + 1]) if "--max-n" in sys.argv else SIZES[-1]
    if "--max-n" in sys.argv:
        args = [a for a in args if a != sys.argv[sys.argv.index("--max-n") + 1]]
    out = args[0] if args else os.path.join(ROOT, "build", "studies", "anisotropicSteady")
    rows = []
    for N in [s for s in SIZES if s <= maxN]:
        for pre in ("amgStandard", "amg", "ilu0"):
            if pre != "amgStandard" and N > ILU_UP_TO:
                continue
            folder = os.path.join(out, f"{pre}_{int(N)}")
            dx = make_case(N, pre, folder)
            r = run_diffusion_case(folder)
            rows.append((N, pre, dx, r))
            print(f"N {N:.0e} {pre}: " + (f"RMS {r['rms']:.3e}, {r['iterations']} iterations, build {r['build']:.2f} s, "
                                         f"solve {r['solve']:.2f} s" if r else "FAILED (see log.txt)"), flush=True)
    lines = ["# Steady anisotropic diffusion on the unit disk, anisotropy ratio 1000", "",
             "`scripts/anisotropic_steady_study.py` (cases/anisotropicSteady; README there): -div(K grad phi) = s with",
             "K = R(theta) diag(1, 1e-3) R(theta)^T, theta = pi/6 + x y, the manufactured phi = sin(pi x) cos(pi y / 2) + x y^2,",
             "Dirichlet rings outside the disk, FULL_INVERSE2_HESSIAN + CORRECTED_GRADIENT, one GMRES(100) solve to 1e-10.",
             "N: fluid particles asked for (dx = 1 / round(sqrt(N / pi))); order between successive rows of one preconditioner;",
             "seconds on 2 threads.", "",
             "| N | dx | preconditioner | RMS error | order | max error | iterations | build s | solve s |",
             "|---|---|---|---|---|---|---|---|---|"]
    prev = {}
    for N, pre, dx, r in rows:
        if not r:
            lines.append(f"| {N:.0e} | {dx:.5f} | {pre} | failed | | | | | |")
            continue
        o = ""
        if pre in prev:
            pdx, prms = prev[pre]
            o = f"{math.log(prms / r['rms']) / math.log(pdx / dx):.2f}"
        prev[pre] = (dx, r["rms"])
        lines.append(f"| {N:.0e} | {dx:.5f} | {pre} | {r['rms']:.3e} | {o} | {r['max']:.3e} | {r['iterations']} | "
                     f"{r['build']:.2f} | {r['solve']:.2f} |")
    amg = [r["iterations"] for N, p, dx, r in rows if p == "amgStandard" and r]
    if amg:
        lines += ["", f"amgStandard iterations from the smallest to the largest N: {amg[0]} to {amg[-1]} "
                      f"(ratio {amg[-1] / amg[0]:.2f}; largest / smallest {max(amg) / min(amg):.2f})."]
    open(os.path.join(ROOT, "docs", "results", "anisotropicSteady.md"), "w").write("\n".join(lines) + "\n")
    if not ensure_matplotlib():
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for pre, mark in (("amgStandard", "o-"), ("amg", "^-."), ("ilu0", "s--")):
        pts = [(N, dx, r) for N, p, dx, r in rows if p == pre and r]
        if not pts:
            continue
        a.loglog([dx for _, dx, _ in pts], [r["rms"] for _, _, r in pts], mark, label=pre)
        b.semilogx([N for N, _, _ in pts], [r["iterations"] for _, _, r in pts], mark, label=pre)
    pts = [(dx, r) for N, p, dx, r in rows if p == "amgStandard" and r]
    if pts:
        a.loglog([dx for dx, _ in pts], [pts[0][1]["rms"] * (dx / pts[0][0]) ** 2 for dx, _ in pts], "k:", label="order 2")
    a.set_xlabel("dx")
    a.set_ylabel("RMS error")
    b.set_xlabel("fluid particles N")
    b.set_ylabel("GMRES iterations to 1e-10")
    for ax in (a, b):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.suptitle("steady anisotropic diffusion, ratio 1000 (FULL_INVERSE2_HESSIAN)")
    fig.tight_layout()
    fig.savefig(os.path.join(ROOT, "docs", "results", "anisotropicSteady.png"), dpi=110)


if __name__ == "__main__":
    main()
