#!/usr/bin/python3
"""scaling_model.py: a model of the decomposed ISPH step at 1e8 particles on 1,000 ranks, from the measurements of
docs/results/decomposedRuns.md (scripts/decomposed_study.sh), written to docs/results/scalingModel.md.

    scripts/scaling_model.py                  # after scripts/decomposed_study.sh
    scripts/scaling_model.py --latency 2e-6 --bandwidth 1.2e10 --particles 1e8 --ranks 1000

The model, per rank and step (n = N / P particles per rank, 2D, square regions):
  compute      d_explicit n + it(P) d_iteration n        the measured per-particle costs of a rank of the
                                                          two-rank run (step minus PPE, and PPE per iteration);
                                                          the efficiency is against one rank x one thread's;
  halo         E (k_nb alpha) + B_copy copies(n) / beta   E exchanges per step (the measured messages per step and
                                                          neighbour), k_nb neighbour ranks (8 for square regions),
                                                          copies(n) = 4 d sqrt(n) + 4 d^2 for a halo d particles
                                                          deep, B_copy the measured bytes per copy and step;
  reductions   R(it) alpha ceil(log2 P)                  the step's global sums and maxima (20) and GMRES's: one per
                                                          product (w . x) and j + 1 in its j-th iteration (modified
                                                          Gram-Schmidt), so it (it + 3) / 2 per solve;
  AMG levels   it(P) L 4 k_nb alpha                      per V-cycle, four neighbour exchanges on each of L levels
                                                          (smoothing down and up, restriction, interpolation),
                                                          latency-bound on the coarse levels;
  it(P)        it(1) (1 + g log2 P)                       g from the measured one- and two-rank iterations.
The whole cloud every rank builds at the start (and rank 0 gathers for the sample lines and probes) is reported
separately: it is memory, not time.
"""
import argparse
import math
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "docs/results/decomposedRuns.md"
OUT = ROOT / "docs/results/scalingModel.md"


def measured_rows(text):
    """The sphBench rows of decomposedRuns.md: {(particles, 'R x T'): {column: value}}."""
    rows = {}
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if line.startswith("| particles | ranks x threads"):
            header = [c.strip() for c in line.strip("|").split("|")]
            for row in lines[i + 2:]:  # (the sizes' rows, a sentence between them, up to the next paragraph)
                if row.startswith("Peak RSS") or row.startswith("#"):
                    break
                if not re.match(r"\| \d", row):
                    continue
                cells = [c.strip() for c in row.strip("|").split("|")]
                values = dict(zip(header, cells))
                rows[(int(values["particles"]), values["ranks x threads"])] = values
    return rows


def number(v):
    return float(v) if v not in ("", None) else float("nan")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--particles", type=float, default=1e8)
    p.add_argument("--ranks", type=int, default=1000)
    p.add_argument("--latency", type=float, nargs="*", default=[1e-6, 5e-6, 20e-6], help="seconds per message")
    p.add_argument("--bandwidth", type=float, nargs="*", default=[1.2e10, 1.2e9], help="bytes per second per rank")
    p.add_argument("--levels", type=int, default=0, help="AMG levels (0: log4 of the particles per level, aggressive first)")
    p.add_argument("--cloud-bytes", type=float, default=100,
                   help="bytes per particle of the whole cloud every rank builds (2D: position, volume, marker, "
                        "velocity, pressure, shift, wall points)")
    args = p.parse_args()
    if not RESULTS.exists():
        sys.exit(f"scaling_model.py: {RESULTS} is missing: run scripts/decomposed_study.sh first")
    rows = measured_rows(RESULTS.read_text())
    sizes = sorted({n for n, _ in rows})
    if not sizes:
        sys.exit(f"scaling_model.py: {RESULTS} has no sphBench table")
    n_big = sizes[-1]
    one, two = rows[(n_big, "1 x 1")], rows[(n_big, "2 x 1")]
    step1 = number(one["s per step"])
    ppe1 = number(one["ppeSolve ms"]) / 1e3
    it1, it2 = number(one["PPE iterations"]), number(two["PPE iterations"])
    c_explicit = (step1 - ppe1) / n_big
    c_iteration = ppe1 / (it1 * n_big)
    # a rank's own costs in a decomposed run (2 x 1: the halo's copies, hypre's one-thread V-cycle)
    step2, ppe2 = number(two["s per step"]), number(two["ppeSolve ms"]) / 1e3
    d_explicit = (step2 - ppe2) / (n_big / 2)
    d_iteration = ppe2 / (it2 * n_big / 2)
    g = max(0.0, (it2 / it1 - 1.0))  # iterations' growth per doubling of the ranks
    copies2 = number(two["halo copies"])
    bytes2 = number(two["halo bytes per step"])
    messages2 = number(two["messages per step"])
    # two ranks of a periodic strip: each has one neighbour rank and two faces of side sqrt(N) particles
    depth = copies2 / (2 * math.sqrt(n_big))  # halo depth in particles
    bytes_per_copy = bytes2 / copies2
    exchanges = messages2  # per step, to the one neighbour
    N, P = args.particles, args.ranks
    n = N / P
    neighbours = 8
    copies = 4 * depth * math.sqrt(n) + 4 * depth * depth
    it = it1 * (1 + g * math.log2(P))
    levels = args.levels or max(2, math.ceil(math.log(N / 4, 4)))
    reductions = 20 + it * (it + 3) / 2
    compute = d_explicit * n + it * d_iteration * n

    out = []
    out.append("# A model of the decomposed step at %.0e particles on %d ranks" % (N, P))
    out.append("")
    out.append("Written by `scripts/scaling_model.py` from the measurements in `docs/results/decomposedRuns.md`")
    out.append("(`scripts/decomposed_study.sh`); the model and its terms are in the script's docstring. 2D, square")
    out.append("regions of n = N / P = %.3g particles per rank, one thread per rank." % n)
    out.append("")
    out.append("## Measured inputs (sphBench, %.3g particles)" % n_big)
    out.append("")
    out.append("| quantity | value | from |")
    out.append("|---|---|---|")
    out.append("| explicit parts per particle and step | %.3g us | (step - ppeSolve) / N, 1 x 1 |" % (c_explicit * 1e6))
    out.append("| PPE per particle and iteration | %.3g us | ppeSolve / (iterations N), 1 x 1 |" % (c_iteration * 1e6))
    out.append("| the same on a rank of a decomposed run | %.3g us, %.3g us | 2 x 1, per own particle (the model's compute) |"
               % (d_explicit * 1e6, d_iteration * 1e6))
    out.append("| PPE iterations, 1 and 2 ranks | %.3g, %.3g | g = %.3f more per doubling of the ranks |" % (it1, it2, g))
    out.append("| halo depth | %.2f particles | copies / (2 sqrt N), 2 x 1 (a periodic strip: two faces) |" % depth)
    out.append("| bytes per copy and step | %.0f | halo bytes per step / copies, 2 x 1 |" % bytes_per_copy)
    out.append("| exchanges per step | %.1f | messages per step to the one neighbour, 2 x 1 |" % exchanges)
    out.append("")
    out.append("## The step at %.0e particles on %d ranks" % (N, P))
    out.append("")
    out.append("Per rank: %.0f copies (%.1f %% of its particles), %d neighbour ranks, %.1f PPE iterations, %d AMG levels,"
               % (copies, 100 * copies / n, neighbours, it, levels))
    out.append("%.0f global reductions per step." % reductions)
    out.append("")
    out.append("| latency us | bandwidth GB/s | compute s | halo s | reductions s | AMG levels s | step s | parallel efficiency |")
    out.append("|---|---|---|---|---|---|---|---|")
    for alpha in args.latency:
        for beta in args.bandwidth:
            halo = exchanges * neighbours * alpha + bytes_per_copy * copies / beta
            red = reductions * alpha * math.ceil(math.log2(P))
            amg = it * levels * 4 * neighbours * alpha
            step = compute + halo + red + amg
            # against the ideal: one rank's measured cost per particle, iterations of one rank
            ideal = (c_explicit + it1 * c_iteration) * n
            out.append("| %.0f | %.1f | %.3g | %.3g | %.3g | %.3g | %.3g | %.0f %% |"
                       % (alpha * 1e6, beta / 1e9, compute, halo, red, amg, step, 100 * ideal / step))
    out.append("")
    # the iteration growth is measured between one and two ranks only: the step with the largest growth measured
    small = sizes[0]
    g_small = max(0.0, number(rows[(small, "2 x 1")]["PPE iterations"]) / number(rows[(small, "1 x 1")]["PPE iterations"]) - 1)
    g_max = max(g, g_small)
    it_max = it1 * (1 + g_max * math.log2(P))
    alpha, beta = 5e-6, 1.2e10
    step_max = (d_explicit * n + it_max * d_iteration * n + exchanges * neighbours * alpha + bytes_per_copy * copies / beta
                + (20 + it_max * (it_max + 3) / 2) * alpha * math.ceil(math.log2(P)) + it_max * levels * 4 * neighbours * alpha)
    out.append("The iterations' growth g is measured between one and two ranks only. With the largest measured (g = %.3f,"
               % g_max)
    out.append("%.3g particles), it(P) = %.1f and the step at 5 us and 12 GB/s takes %.3g s (efficiency %.0f %%)."
               % (small if g_small >= g else n_big, it_max, step_max, 100 * (c_explicit + it1 * c_iteration) * n / step_max))
    out.append("")
    # which part stops scaling first: as P grows at fixed N, compute falls as 1/P, the halo as 1/sqrt(P), and the
    # latency terms grow (log2 P) or stay; the first to exceed a tenth of the compute
    alpha, beta = max(args.latency), min(args.bandwidth)
    first = {}
    for name in ("halo", "global reductions", "AMG coarse levels"):
        for q in [2 ** k for k in range(1, 24)]:
            nq = N / q
            itq = it1 * (1 + g * math.log2(q))
            cq = d_explicit * nq + itq * d_iteration * nq
            cp = 4 * depth * math.sqrt(nq) + 4 * depth * depth
            t = {"halo": exchanges * neighbours * alpha + bytes_per_copy * cp / beta,
                 "global reductions": (20 + itq * (itq + 3) / 2) * alpha * math.ceil(math.log2(q)),
                 "AMG coarse levels": itq * levels * 4 * neighbours * alpha}[name]
            if t > 0.1 * cq:
                first[name] = q
                break
    order = sorted(first.items(), key=lambda kv: kv[1])
    out.append("At %.0f us latency and %.1f GB/s, each communication part exceeds a tenth of the compute at:" % (alpha * 1e6, beta / 1e9))
    out.append("")
    for name, q in order:
        out.append("- %s: %d ranks (%.3g particles per rank)" % (name, q, N / q))
    out.append("")
    if order:
        out.append("The first part to stop scaling is **%s**." % order[0][0])
    out.append("")
    out.append("At any number of ranks, though, the largest loss is a rank's own PPE: %.3g us per particle and iteration"
               % (d_iteration * 1e6))
    out.append("in the decomposed run against %.3g us on one rank (hypre's V-cycle on one thread, and BoomerAMG's finest"
               % (c_iteration * 1e6))
    out.append("level assembled at every solve, against libsph's threaded cycle on the step's own matrix).")
    out.append("")
    out.append("## Before any of these: memory")
    out.append("")
    out.append("Every rank builds the whole cloud at the start and reads every checkpoint piece on a restart, and rank 0")
    out.append("gathers it for sample lines and probes (sph/app/IsphCase.cpp; VTK output and checkpoints are per rank).")
    out.append("At %.0e particles and about %.0f B per particle of the whole" % (N, args.cloud_bytes))
    out.append("cloud's fields that is %.0f GB on every rank, besides its own region's working set (%.0f B per particle"
               % (args.cloud_bytes * N / 1e9, number(two["peak RSS B per particle"]) * 2))
    out.append("of its own, measured on two ranks). A 1e8-particle run needs each rank to build, restart and sample")
    out.append("only its region's particles, first.")
    OUT.write_text("\n".join(out) + "\n")
    print(OUT.read_text())


if __name__ == "__main__":
    main()
