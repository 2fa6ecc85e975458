#!/usr/bin/env python3
"""Self-convergence of the cavity centrelines (runs of scripts/cavity_botella_study.sh).

usage: cavity_self_convergence.py singular|regularised N1 N2 N3
Three runs at N1 < N2 < N3 particles per side, sampled on the same 101 points at their last sample time. The
differences d12 = f1 - f2 and d23 = f2 - f3 (RMS over the line, divided by U = 100) give the observed order p of
|d12| / |d23| = (h1^p - h2^p) / (h2^p - h3^p), h = 100 / N; also over the inner 80 % of each line (away from walls)."""
import csv, glob, math, os, sys

def last_sample(run, line):
    times = sorted(glob.glob(os.path.join(run, "postProcessing/sample/*")), key=lambda p: float(os.path.basename(p)))
    with open(os.path.join(times[-1], line + ".csv")) as f:
        r = list(csv.DictReader(f))
    return [float(x["velocity"]) for x in r], float(os.path.basename(times[-1]))

def order(r, h):
    lo, hi = 0.01, 6.0
    f = lambda p: (h[0]**p - h[1]**p) / (h[1]**p - h[2]**p) - r
    if f(lo) * f(hi) > 0: return float("nan")
    for _ in range(100):
        m = 0.5 * (lo + hi)
        if f(lo) * f(m) <= 0: hi = m
        else: lo = m
    return 0.5 * (lo + hi)

variant, ns = sys.argv[1], [int(n) for n in sys.argv[2:5]]
study = os.environ.get("STUDY_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "studies"))
runs = [os.path.join(study, f"cavity_{variant}_N{n}") for n in ns]
h = [100.0 / n for n in ns]
for line in ("u_vertical_centreline", "v_horizontal_centreline"):
    f = [last_sample(r, line) for r in runs]
    vals = [x[0] for x in f]
    rms = lambda a, b, s=slice(None): math.sqrt(sum((x - y) ** 2 for x, y in zip(a[s], b[s])) / len(a[s])) / 100
    d12, d23 = rms(vals[0], vals[1]), rms(vals[1], vals[2])
    inner = slice(10, 91)  # away from the walls (10 % of L)
    e12, e23 = rms(vals[0], vals[1], inner), rms(vals[1], vals[2], inner)
    print(f"{variant} {line}: t = {[x[1] for x in f]}, |f{ns[0]}-f{ns[1]}| = {d12:.5f}, |f{ns[1]}-f{ns[2]}| = {d23:.5f}, "
          f"order {order(d12 / d23, h):.2f}; inner 80 %: {e12:.5f}, {e23:.5f}, order {order(e12 / e23, h):.2f}")
