#!/usr/bin/env python3
"""Compare the last VTK output of two runs of one case, particle by particle (the output is in the case's order on
any number of ranks).

    compare_fields.py RUN_A RUN_B [--velocity TOL] [--pressure TOL]

Prints the largest difference of velocity (over the largest speed of RUN_A) and of pressure (over the pressure
range of RUN_A), and of the positions (over dx estimated from the volumes); exits 1 when a difference exceeds its
tolerance, or the two runs' last outputs differ in time or particle count.
"""
import argparse
import glob
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def last_output(case):
    pvd = sorted(glob.glob(os.path.join(case, "VTK", "*.pvd")))
    if not pvd:
        sys.exit(f"compare_fields.py: no VTK/*.pvd in {case}")
    entries = ET.parse(pvd[0]).getroot().findall(".//DataSet")
    last = max(entries, key=lambda e: float(e.get("timestep")))
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(os.path.join(case, "VTK", last.get("file")))
    reader.Update()
    data = reader.GetOutput()
    fields = {n: vtk_to_numpy(data.GetPointData().GetArray(n)) for n in ("velocity", "pressure", "volume")
              if data.GetPointData().GetArray(n) is not None}
    return float(last.get("timestep")), vtk_to_numpy(data.GetPoints().GetData()), fields


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--velocity", type=float, default=1e-6)
    ap.add_argument("--pressure", type=float, default=1e-6)
    ap.add_argument("--position", type=float, default=1e-6)
    args = ap.parse_args()
    ta, xa, fa = last_output(args.a)
    tb, xb, fb = last_output(args.b)
    if abs(ta - tb) > 1e-12 * max(1.0, abs(ta)) or xa.shape != xb.shape:
        sys.exit(f"compare_fields.py: different outputs: t = {ta} with {len(xa)} particles against t = {tb} with {len(xb)}")
    dx = np.sqrt(np.median(fa["volume"])) if "volume" in fa else 1.0
    du = np.abs(fa["velocity"] - fb["velocity"]).max() / max(np.abs(fa["velocity"]).max(), 1e-300)
    dp = np.abs(fa["pressure"] - fb["pressure"]).max() / max(np.ptp(fa["pressure"]), 1e-300)
    dxm = np.abs(xa - xb).max() / dx
    print(f"t = {ta}, {len(xa)} particles: velocity {du:.3e} (of max |u|), pressure {dp:.3e} (of its range), "
          f"position {dxm:.3e} (of dx)")
    bad = [n for n, v, tol in (("velocity", du, args.velocity), ("pressure", dp, args.pressure),
                               ("position", dxm, args.position)) if not v <= tol]
    if bad:
        print("compare_fields.py: beyond tolerance: " + ", ".join(bad))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
