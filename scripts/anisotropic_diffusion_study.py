#!/usr/bin/env python3
"""Anisotropic Gaussian study: error against spacing and cost for the Hessian models and the two-gradients baseline.

usage: scripts/anisotropic_diffusion_study.py [OUT_DIR]     (default build/studies/anisotropicGaussian; ~2 minutes)

Runs the `diffusion` application (build/bin/sphRun, 2 threads, one run at a time) on the cases/anisotropicGaussian
problem, K = R(pi/4) diag(0.2, 1) R(pi/4)^T, Crank-Nicolson to t = 0.02 with dt = 0.02 / (n / 2), on [-1, 1]^2 with
n = 40, 80, 160 particles per side, disorder eps = 0.2 and 0.45, a frame of 3 regular layers holding the exact
solution; and in 3D (cases/anisotropicGaussian3D, K = R_z(pi/4) diag(0.2, 1, 0.5) R_z^T) at n = 16 and 32, eps = 0.2.
Variants: form hessian with FULL_INVERSE2_HESSIAN, FULL_INVERSE2_ROBUST_HESSIAN and CUBIC_HESSIAN, and form
twoGradients (CORRECTED_GRADIENT twice). Every fluid particle is an interior one (the frame covers the support).
Writes docs/results/anisotropicGaussian.md (RMS and max error, observed order between successive n, largest
undershoot, build and solve seconds) and docs/results/anisotropicGaussian.png (error against dx, error against cost).
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plotting_env import ensure_matplotlib  # noqa: E402
from case_runs import ROOT, copy_case, edit, run_diffusion_case  # noqa: E402

VARIANTS = [("FULL_INVERSE2_HESSIAN", "hessian", "FULL_INVERSE2_HESSIAN"),
            ("FULL_INVERSE2_ROBUST_HESSIAN", "hessian", "FULL_INVERSE2_ROBUST_HESSIAN"),
            ("CUBIC_HESSIAN", "hessian", "CUBIC_HESSIAN"),
            ("twoGradients", "twoGradients", "FULL_INVERSE2_HESSIAN")]
STUDIES = [(2, 0.2, [40, 80, 160]), (2, 0.45, [40, 80, 160]), (3, 0.2, [16, 32])]
HALF = 1.0  # the fluid fills [-1, 1]^D


def make_case(dim, eps, n, form, hessian, folder):
    copy_case("anisotropicGaussian" if dim == 2 else "anisotropicGaussian3D", folder)
    dx = 2 * HALF / n
    frame = HALF + 3 * dx
    lo, hi = [-frame] * dim, [frame] * dim
    with open(os.path.join(folder, "constant", "geometry.yaml"), "w") as f:
        f.write(f"spacing: {dx!r}\ndomain:\n  min: {lo}\n  max: {hi}\nregions:\n"
                f"  - {{name: frame, type: box, min: {lo}, max: {hi}, marker: edge}}\n"
                f"  - {{name: fluid, type: box, min: {[-HALF] * dim}, max: {[HALF] * dim}, marker: fluid, "
                f"disorder: {{epsilon: {eps}, seed: 1}}}}\nmarkers:\n  edge: {{type: wall}}\n")
    control = os.path.join(folder, "system", "controlDict.yaml")
    edit(control, r"^deltaT:.*$", f"deltaT: {0.02 / (n / 2)!r}")
    edit(control, r"^writeInterval:.*$", "writeInterval: 0.02")
    edit(os.path.join(folder, "system", "schemes.yaml"), r"^hessian:.*$", f"hessian: {hessian}")
    with open(os.path.join(folder, "system", "diffusion.yaml"), "w") as f:
        f.write(f"form: {form}\ntimeScheme: crankNicolson\nsolve: {{solver: gmres, preconditioner: ilu0, tolerance: 1.0e-10}}\n")


def main():
    ensure_matplotlib()  # first: without matplotlib here it re-runs this script under /usr/bin/python3
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "studies", "anisotropicGaussian")
    results = {}
    for dim, eps, ns in STUDIES:
        for name, form, hessian in VARIANTS:
            for n in ns:
                folder = os.path.join(out, f"{dim}d_eps{eps}_{name}_{n}")
                make_case(dim, eps, n, form, hessian, folder)
                r = run_diffusion_case(folder)
                results[(dim, eps, name, n)] = r
                print(f"{dim}D eps {eps} {name} n {n}: " + (f"RMS {r['rms']:.3e}, build {r['build']:.3f} s, solve {r['solve']:.3f} s"
                                                              if r else "FAILED"), flush=True)
    write_report(results)


def order(a, b, na, nb):
    return math.log(a / b) / math.log(nb / na) if a and b and a > 0 and b > 0 else float("nan")


def write_report(results):
    lines = ["# Anisotropic Gaussian: Hessian models against two first derivatives", "",
             "`scripts/anisotropic_diffusion_study.py` (the cases/anisotropicGaussian problem; README there). Crank-Nicolson to",
             "t = 0.02 with dt = 0.04 / n, disordered fluid on [-1, 1]^D, n particles per side, a frame of 3 regular layers",
             "holding the exact solution. RMS and max: absolute errors over every fluid particle at t = 0.02 (the Gaussian's",
             "peak is 0.5 there); order: observed between this n and the previous one; undershoot: the largest",
             "max(0, -min phi) / max |phi| over the writes; build: neighbours, stencils and matrix; solve: preconditioner",
             "and Crank-Nicolson steps. Seconds on 2 threads, one run at a time.", ""]
    for dim, eps, ns in STUDIES:
        lines += [f"## {dim}D, eps = {eps}", "", "| model | n | RMS | order | max | undershoot | build s | solve s |",
                  "|---|---|---|---|---|---|---|---|"]
        for name, _, _ in VARIANTS:
            prev = None
            for n in ns:
                r = results.get((dim, eps, name, n))
                if not r:
                    lines.append(f"| {name} | {n} | failed | | | | | |")
                    prev = None
                    continue
                o = order(prev[1]["rms"], r["rms"], prev[0], n) if prev else float("nan")
                lines.append(f"| {name} | {n} | {r['rms']:.3e} | {'' if math.isnan(o) else f'{o:.2f}'} | {r['max']:.3e} | "
                             f"{r['undershoot']:.1e} | {r['build']:.3f} | {r['solve']:.3f} |")
                prev = (n, r)
        lines.append("")
    open(os.path.join(ROOT, "docs", "results", "anisotropicGaussian.md"), "w").write("\n".join(lines))
    if not ensure_matplotlib():
        print("matplotlib missing: no figure")
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, len(STUDIES), figsize=(5 * len(STUDIES), 8.5))
    for col, (dim, eps, ns) in enumerate(STUDIES):
        for name, _, _ in VARIANTS:
            pts = [(n, results[(dim, eps, name, n)]) for n in ns if results.get((dim, eps, name, n))]
            if not pts:
                continue
            axes[0][col].loglog([2.0 / n for n, _ in pts], [r["rms"] for _, r in pts], "o-", label=name)
            axes[1][col].loglog([r["build"] + r["solve"] for _, r in pts], [r["rms"] for _, r in pts], "o-", label=name)
        dxs = [2.0 / n for n in ns]
        ref = results.get((dim, eps, VARIANTS[0][0], ns[0]))
        if ref:
            axes[0][col].loglog(dxs, [ref["rms"] * (d / dxs[0]) ** 2 for d in dxs], "k:", label="order 2")
        axes[0][col].set_title(f"{dim}D, eps = {eps}")
        axes[0][col].set_xlabel("dx")
        axes[0][col].set_ylabel("RMS error at t = 0.02")
        axes[1][col].set_xlabel("build + solve seconds (2 threads)")
        axes[1][col].set_ylabel("RMS error")
        axes[0][col].legend(fontsize=7)
        axes[1][col].legend(fontsize=7)
        for a in (axes[0][col], axes[1][col]):
            a.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(ROOT, "docs", "results", "anisotropicGaussian.png"), dpi=110)


if __name__ == "__main__":
    main()
