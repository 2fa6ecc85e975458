#!/usr/bin/env python3
"""Kinetic-energy decay rate of a Taylor-Green run against the exact one, from postProcessing/log.csv.

usage: decay_rate.py CASE_DIR [CASE_DIR ...]
Fits log(KE) against t by least squares over every logged step and compares the slope with the exact rate
16 pi^2 nu of u = -cos(2 pi x) sin(2 pi y), v = sin(2 pi x) cos(2 pi y) (nu read from constant/physics.yaml).
The excess rate over the exact one, divided by it, is the scheme's numerical dissipation as a fraction of nu.
"""
import csv
import math
import re
import sys


def viscosity(case):
    text = open(f"{case}/constant/physics.yaml").read()
    m = re.search(r"^viscosity:\s*([0-9.eE+-]+)", text, re.M)
    if not m:
        sys.exit(f"{case}/constant/physics.yaml: no 'viscosity' key")
    return float(m.group(1))


def main(cases):
    if not cases:
        sys.exit(__doc__)
    print("| case | steps | t_end | fitted rate | exact rate | excess / exact |")
    print("|---|---|---|---|---|---|")
    for case in cases:
        rows = list(csv.DictReader(open(f"{case}/postProcessing/log.csv")))
        if len(rows) < 2:
            sys.exit(f"{case}/postProcessing/log.csv: fewer than two steps")
        t = [float(r["time"]) for r in rows]
        k = [math.log(float(r["kinetic_energy"])) for r in rows]
        mt, mk = sum(t) / len(t), sum(k) / len(k)
        slope = sum((a - mt) * (b - mk) for a, b in zip(t, k)) / sum((a - mt) ** 2 for a in t)
        exact = 16 * math.pi ** 2 * viscosity(case)
        print(f"| {case} | {len(rows)} | {t[-1]:.4g} | {-slope:.5f} | {exact:.5f} | {(-slope - exact) / exact * 100:+.2f} % |")


if __name__ == "__main__":
    main(sys.argv[1:])
