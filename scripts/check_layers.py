#!/usr/bin/env python3
"""Check that libsph's layers only look down: every #include "sph/<layer>/..." in libsph/include/sph/<L>/ and
libsph/src/<L>/ must name L itself or a layer L may use, and libsph never includes a plugin.

    scripts/check_layers.py [LIBSPH_DIR]        (default: the libsph/ next to this script)

Prints one line per forbidden include, `file:line: layer 'a' may not include 'sph/b/...' (a may use: ...)`, and
exits 1 if there is any. The build runs it before compiling libsph (target layerCheck), so a forbidden include
fails the build.
"""
import os
import re
import sys

# Each layer and the layers below it that it may include. Layers: core (types, errors), kernels, neighbours,
# operators (stencils), plugin (the model registry), boundary (boundary-condition models), parallel (MPI ranks:
# the communicator, regions, halo), linalg (Krylov solvers, the distributed pressure solve,
# preconditioners), formats (file formats: YAML schema, VTK, particle files, checkpoints), verify (accuracy
# studies), solver (the ISPH step), case (the case description and its geometry), app (the applications: the run
# drivers, probes).
BELOW = {
    "core": set(),
    "kernels": {"core"},
    "neighbours": {"core", "kernels"},
    "operators": {"core", "kernels", "neighbours"},
    "plugin": {"core", "kernels", "neighbours", "operators"},
    "boundary": {"core"},
    "parallel": {"core"},
    "linalg": {"core", "parallel"},
    "formats": {"core"},
    "verify": {"core", "kernels", "neighbours", "operators", "plugin"},
    "solver": {"core", "kernels", "neighbours", "operators", "plugin", "boundary", "linalg", "parallel"},
    "case": {"core", "kernels", "neighbours", "operators", "plugin", "boundary", "linalg", "formats"},
    "app": {"core", "kernels", "neighbours", "operators", "plugin", "boundary", "linalg", "parallel", "formats", "verify",
            "solver", "case"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s+[<"]([^">]+)[">]')


def check(libsph):
    problems = []
    for top in ("include/sph", "src"):
        base = os.path.join(libsph, top)
        if not os.path.isdir(base):
            problems.append(f"{base}: missing")
            continue
        for entry in sorted(os.listdir(base)):
            path = os.path.join(base, entry)
            if os.path.isfile(path):
                problems.append(f"{path}: a file outside the layer folders (valid layers: {', '.join(BELOW)})")
                continue
            if entry not in BELOW:
                problems.append(f"{path}: unknown layer '{entry}' (valid: {', '.join(BELOW)}; add it to {__file__})")
                continue
            for folder, _, files in os.walk(path):
                for name in sorted(files):
                    if not re.search(r"\.(hpp|cpp|h|in)$", name):
                        continue
                    file = os.path.join(folder, name)
                    with open(file, errors="replace") as f:
                        for number, line in enumerate(f, 1):
                            m = INCLUDE.match(line)
                            if not m:
                                continue
                            target = m.group(1)
                            if "plugins/" in target or target.startswith("sphplugin"):
                                problems.append(f"{file}:{number}: libsph may not include a plugin ('{target}')")
                                continue
                            parts = target.split("/")
                            if len(parts) < 3 or parts[0] != "sph":
                                continue
                            layer = parts[1]
                            if layer != entry and layer not in BELOW[entry]:
                                may = ", ".join(sorted(BELOW[entry])) or "nothing"
                                problems.append(f"{file}:{number}: layer '{entry}' may not include '{target}' ({entry} may use: {may})")
    return problems


def main():
    libsph = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "libsph")
    problems = check(os.path.normpath(libsph))
    for p in problems:
        print(p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
