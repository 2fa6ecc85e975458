#!/usr/bin/env bash
# cavity_botella_study.sh: the Re = 1000 cavity (cases/lidDrivenCavityRe1000's settings) at N particles per side,
# with the singular lid (`lid`), the same with the wall blocks above the side walls at rest instead of moving with
# the lid (`cornersAtRest`), the regularised lid (`regularisedLid`, U = 16 x^2 (1 - x)^2) or the singular lid
# with the columns next to its corners at half speed (`ramped`: regularisedLid with ramp: dx), its centrelines
# sampled by quadratic MLS and compared with Botella & Peyret (1998) (../shared/reference/botella1998).
#
#   scripts/cavity_botella_study.sh singular|cornersAtRest|regularised|ramped N [N ...]
#
# Walls are 3 dx thick at every N. Runs go to ${STUDY_DIR:-build/studies}/cavity_<variant>_N<N> on ${THREADS:-2}
# threads (ENDTIME overrides t = 50, CFL the case's cfl 0.2, SPH_BIN build/bin); a finished run is reused. scripts/cavity_self_convergence.py compares runs.
# SOLVER="key: value; key: value" replaces (or adds) keys of the case's system/solver.yaml, a dotted key one
# inside its block, e.g. SOLVER="timeScheme: midpoint; projectionTheta: 0.5" or SOLVER="shifting.A: 4"; NAME
# names such a study's runs (cavity_<variant>_<NAME>_N<N>).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
if (($# < 2)); then sed -n 2,14p "$0" >&2; exit 2; fi
variant=$1
shift
overCorners=true # the lid's blocks cover the wall corners above the side walls, or only the fluid's width
case $variant in
  singular) lid="{type: lid, value: [100, 0]}" ;;
  cornersAtRest) lid="{type: lid, value: [100, 0]}"; overCorners=false ;;
  regularised) lid="{type: regularisedLid, value: [100, 0], extent: [0, 100]}" ;;
  ramped) lid="{type: regularisedLid, value: [100, 0], extent: [0, 100], ramp: DX}" ;;
  *) echo "cavity_botella_study.sh: variant must be singular, cornersAtRest, regularised or ramped, not '$variant'" >&2; exit 2 ;;
esac
study=${STUDY_DIR:-build/studies}
for n in "$@"; do
  run="$study/cavity_${variant}${NAME:+_$NAME}_N$n"
  if [[ ! -f $run/postProcessing/deviation.md ]]; then
    read -r dx lo hi < <(python3 -c "d = 100 / $n; print(d, -3 * d, 100 + 3 * d)")
    if $overCorners; then lidLo=$lo lidHi=$hi; else lidLo=0 lidHi=100; fi
    rm -rf "$run"; mkdir -p "$run"
    cp -r cases/lidDrivenCavityRe1000/system cases/lidDrivenCavityRe1000/constant "$run/"
    cp ../shared/reference/botella1998/botella1998_re1000_{u,v}.csv "$run/constant/"
    cat > "$run/constant/geometry.yaml" <<G
spacing: $dx
domain: {min: [0, 0], max: [100, 100]}
regions:
  - {name: walls, type: box, min: [$lo, $lo], max: [$hi, $hi], marker: wall}
  - {name: lid, type: box, min: [$lidLo, 100], max: [$lidHi, $hi], marker: lid}
  - {name: fluid, type: box, min: [0, 0], max: [100, 100], marker: fluid}
markers:
  wall: {type: wall, value: [0, 0]}
  lid: ${lid/DX/$dx}
G
    cat > "$run/system/sample.yaml" <<S
interpolation: quadratic
lines:
  - {name: u_vertical_centreline, start: [50.0, 0], end: [50.0, 100], points: 101, field: velocity, component: 0,
     reference: {file: constant/botella1998_re1000_u.csv, axis: 1, coordinateScale: 100, valueScale: 100}}
  - {name: v_horizontal_centreline, start: [0, 50.0], end: [100, 50.0], points: 101, field: velocity, component: 1,
     reference: {file: constant/botella1998_re1000_v.csv, axis: 0, coordinateScale: 100, valueScale: 100}}
S
    sed -i 's/^writeInterval:.*/writeInterval: 5/' "$run/system/controlDict.yaml"
    python3 - "$run/system/solver.yaml" "${SOLVER:-}" <<'PY'
import re, sys
path, settings = sys.argv[1], [kv.strip() for kv in sys.argv[2].split(";") if kv.strip()]
lines = open(path).read().split("\n")
for kv in settings:
    key, value = (x.strip() for x in kv.split(":", 1))
    parent, _, child = key.rpartition(".")
    top = parent or key
    start = next((i for i, l in enumerate(lines) if re.match(re.escape(top) + r"\s*:", l)), None)
    if start is None:
        lines.insert(len(lines) - (lines[-1] == ""), f"{top}:\n  {child}: {value}" if parent else f"{key}: {value}")
        continue
    end = start + 1
    while end < len(lines) and lines[end].startswith(" "):
        end += 1
    if not parent:
        lines[start:end] = [f"{key}: {value}"]
    elif "{" in lines[start]:
        sys.exit(f"{path}: {top} is a flow mapping; give {top}: {{...}} whole")
    else:
        at = next((i for i in range(start + 1, end) if re.match(r"\s+" + re.escape(child) + r"\s*:", lines[i])), None)
        if at is None:
            lines.insert(end, f"  {child}: {value}")
        else:
            lines[at] = f"  {child}: {value}"
open(path, "w").write("\n".join(lines))
PY
    if [[ -n ${ENDTIME:-} ]]; then sed -i "s/^endTime:.*/endTime: $ENDTIME/" "$run/system/controlDict.yaml"; fi
    if [[ -n ${CFL:-} ]]; then sed -i "s/^cfl:.*/cfl: $CFL/" "$run/system/controlDict.yaml"; fi
    "${SPH_BIN:-build/bin}/sphRun" -case "$run" -threads "${THREADS:-2}" --no-progress > "$run/log.txt" 2>&1 ||
      { echo "$run: failed: $(tail -1 "$run/log.txt")"; continue; }
  fi
  echo "$run: $(grep -o 'in [0-9.]* s' "$run/log.txt" | tail -1)"
  grep "vs reference" "$run/log.txt" | sed 's/^/  /'
done
