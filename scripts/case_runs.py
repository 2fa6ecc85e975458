"""Shared helpers of the study scripts: copy a shipped case, edit its files, run a diffusion case and read its results."""
import csv
import glob
import os
import re
import shutil
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(os.environ.get("BUILD_DIR", os.path.join(ROOT, "build")), "bin", "sphRun")


def copy_case(name, folder):
    """cases/<name>'s system and constant folders into a fresh folder."""
    if os.path.exists(folder):
        shutil.rmtree(folder)
    for part in ("system", "constant"):
        shutil.copytree(os.path.join(ROOT, "cases", name, part), os.path.join(folder, part))


def edit(path, pattern, replacement):
    """Replace the one match of pattern (multiline) in the file; a file without exactly one is an error."""
    text = open(path).read()
    new, count = re.subn(pattern, replacement, text, flags=re.M)
    if count != 1:
        raise SystemExit(f"{path}: expected one match of {pattern!r}, found {count}")
    open(path, "w").write(new)


def case_value(name, part, key, default=None):
    """The value of the first `key: value` line (any indentation, comment stripped) of cases/<name>/system/<part>.yaml,
    or default when there is none."""
    text = open(os.path.join(ROOT, "cases", name, "system", part + ".yaml")).read()
    m = re.search(rf"^ *{re.escape(key)}: *([^ #\n]+)", text, flags=re.M)
    return m.group(1) if m else default


def set_block_key(path, block, key, value):
    """Set `key: value` inside the top-level block `block:` of a YAML file in block style: the key's line replaced,
    or added as the block's first line when the block does not have it (an error when there is no such block)."""
    lines = open(path).read().split("\n")
    start = next((i for i, l in enumerate(lines) if re.match(re.escape(block) + r"\s*:\s*(#.*)?$", l)), None)
    if start is None:
        raise SystemExit(f"{path}: no block {block}:")
    end = start + 1
    while end < len(lines) and lines[end].startswith(" "):
        end += 1
    at = next((i for i in range(start + 1, end) if re.match(r"\s+" + re.escape(key) + r"\s*:", lines[i])), None)
    if at is None:
        lines.insert(start + 1, f"  {key}: {value}")
    else:
        lines[at] = f"  {key}: {value}"
    open(path, "w").write("\n".join(lines))


def run_diffusion_case(folder, threads=2):
    """Run sphRun on the folder; None if it failed, else the last history row's error, the largest undershoot,
    the iterations of the last solve and the timings."""
    out = subprocess.run([BIN, "-case", folder, "-threads", str(threads), "--no-progress"], capture_output=True, text=True)
    open(os.path.join(folder, "log.txt"), "w").write(out.stdout + out.stderr)
    if out.returncode != 0:
        return None
    hist = list(csv.DictReader(open(os.path.join(folder, "postProcessing", "history.csv"))))
    last = hist[-1]
    t = {r["part"]: float(r["seconds"]) for r in csv.DictReader(open(os.path.join(folder, "postProcessing", "timings.csv")))}
    return {"rms": float(last["phi_error_rms"]), "max": float(last["phi_error_max"]),
            "undershoot": max(float(r["undershoot"]) for r in hist), "iterations": int(last["iterations"]),
            "build": t["neighbours"] + t["stencils"] + t["matrix"], "solve": t["preconditioner"] + t["solve"],
            "total": t["total"]}


def last_vtk(folder):
    """(file, positions N x 3, {field: array}) of a case's last VTK output (not a crash snapshot)."""
    from vtk import vtkXMLPolyDataReader
    from vtk.util.numpy_support import vtk_to_numpy
    files = sorted(f for f in glob.glob(os.path.join(folder, "VTK", "*_*.vtp")) if not f.endswith("crash.vtp"))
    if not files:
        raise SystemExit(f"{folder}: no VTK output")
    r = vtkXMLPolyDataReader()
    r.SetFileName(files[-1])
    r.Update()
    d = r.GetOutput()
    pd = d.GetPointData()
    return files[-1], vtk_to_numpy(d.GetPoints().GetData()), {pd.GetArrayName(k): vtk_to_numpy(pd.GetArray(k))
                                                              for k in range(pd.GetNumberOfArrays())}
