#!/usr/bin/python3
"""How far the first layer of fluid particles stands from each wall of a box case (the lid-driven cavities), from
the case's last VTK output: along each wall, in ten stretches, the mean distance of the nearest particle columns,
in units of dx, and the particles within 1 dx of the wall per column (dx of its length). A lattice that fills the
box stands at 0.5 dx with one particle per column; more distance and fewer particles are a depleted layer.

With the output's shift field (writeFields: shift), also where the last step's shift changed the kinetic energy,
sum_i m_i dr_i . grad(|u|^2 / 2)_i (grad by a quadratic least-squares fit over the fluid neighbours within 2.4 dx),
split into the two top corners (squares of a tenth of the side), the top layer between them (a tenth deep), the
other walls' layers and the interior.

    scripts/wall_layer.py CASE [CASE ...]

The box and dx are the case's constant/geometry.yaml domain and spacing; the density is 1.
"""
import os
import sys
from pathlib import Path

import numpy as np
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from case_runs import last_vtk  # noqa: E402


def box(case):
    geometry = yaml.safe_load(open(Path(case) / "constant" / "geometry.yaml"))
    return np.array(geometry["domain"]["min"], float), np.array(geometry["domain"]["max"], float), float(geometry["spacing"])


def wall_layers(case, stretches=10):
    """{wall: ([mean first-layer distance / dx per stretch], [particles within 1 dx per column, per stretch])} for the
    walls bottom, top, left, right."""
    lo, hi, dx = box(case)
    _, x, _ = last_vtk(case)
    x = x[:, :2]
    inside = np.all((x > lo) & (x < hi), axis=1)
    walls = {"bottom": (1, lo[1], 1), "top": (1, hi[1], -1), "left": (0, lo[0], 1), "right": (0, hi[0], -1)}
    out = {}
    for name, (axis, at, sign) in walls.items():
        along = 1 - axis
        edges = np.linspace(lo[along], hi[along], stretches + 1)
        row, count = [], []
        for a, b in zip(edges, edges[1:]):
            sel = inside & (x[:, along] >= a) & (x[:, along] < b)
            columns = max(1, int(round((b - a) / dx)))
            distance = np.sort(sign * (x[sel, axis] - at))
            row.append(distance[:columns].mean() / dx)
            count.append(np.sum(distance < dx) / columns)
        out[name] = (row, count)
    return out


def shift_energy(case):
    """{region: share of the last step's shift energy change}, and the total; None without a shift field."""
    from scipy.spatial import cKDTree

    lo, hi, dx = box(case)
    _, x, fields = last_vtk(case)
    x = x[:, :2]
    if "shift" not in fields:
        return None
    u, dr = fields["velocity"][:, :2], fields["shift"][:, :2]
    fluid = np.all((x > lo) & (x < hi), axis=1)
    k = 0.5 * (u ** 2).sum(axis=1)
    tree = cKDTree(x)
    change = np.zeros(len(x))
    for i in np.flatnonzero(fluid):
        j = [j for j in tree.query_ball_point(x[i], 2.4 * dx) if j != i and fluid[j]]
        d = x[j] - x[i]
        basis = np.c_[d, 0.5 * d[:, 0] ** 2, 0.5 * d[:, 1] ** 2, d[:, 0] * d[:, 1]]
        gradient = np.linalg.lstsq(basis, k[j] - k[i], rcond=None)[0][:2]
        change[i] = dx * dx * dr[i] @ gradient
    tenth = (hi - lo) / 10
    top, bottom = x[:, 1] > hi[1] - tenth[1], x[:, 1] < lo[1] + tenth[1]
    left, right = x[:, 0] < lo[0] + tenth[0], x[:, 0] > hi[0] - tenth[0]
    regions = {"top-left corner": top & left, "top-right corner": top & right, "top layer": top & ~left & ~right,
               "other walls' layers": (bottom | left | right) & ~top, "interior": ~(top | bottom | left | right)}
    total = change[fluid].sum()
    if total == 0:  # (the initial output: no shift yet)
        return None
    return {name: change[fluid & r].sum() / total for name, r in regions.items()}, total


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if argv else 2
    for case in argv:
        print(f"{case} ({Path(last_vtk(case)[0]).name}): first layer's distance from each wall / dx, in ten stretches "
              "(bottom and top from x = min to max, left and right from y = min to max)")
        for name, (row, count) in wall_layers(case).items():
            print(f"  {name:6s} distance " + " ".join(f"{v:.2f}" for v in row) + f"   mean {np.mean(row):.2f}")
            print(f"  {'':6s} per column " + " ".join(f"{v:.2f}" for v in count) + f"   mean {np.mean(count):.2f}")
        shares = shift_energy(case)
        if shares:
            print(f"  the last step's shift changed the kinetic energy by {shares[1]:.4g}:")
            print("    " + ", ".join(f"{name} {share:+.3f}" for name, share in shares[0].items()))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
