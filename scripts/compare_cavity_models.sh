#!/usr/bin/env bash
# The seed's Fig. 3 comparison as a table and a plot: a cavity case run with NORMAL, PART_INVERSE2 and
# FULL_INVERSE2 (PPE and viscous Laplacian), each with and without particle shifting.
#
# usage: scripts/compare_cavity_models.sh [CASE_DIR] [OUT_DIR] [THREADS] [END_TIME]
#   CASE_DIR   default cases/lidDrivenCavityRe100
#   OUT_DIR    default compare-<case name>  (one case copy per variant, summary.md, comparison.png)
#   THREADS    default 2 (OpenMP threads per run)
#   END_TIME   default: the case's endTime
#   VARIANTS   environment: which MODEL:SHIFT variants to run (default all six, shifting-on first), e.g.
#              VARIANTS="FULL_INVERSE2:true"; a second call with the same OUT_DIR adds to the same summary.
#              MODEL may be PPE/VISCOUS, two Laplacian models: the PPE's and the viscous term's (viscousLaplacian),
#              e.g. VARIANTS="EDGE_CUBIC/FULL_INVERSE2:true" (folder EDGE_CUBIC+visc-FULL_INVERSE2_shift-true)
#   JOBS=2     environment: runs at a time (default 1). On 2 cores, JOBS=2 THREADS=1 gives more throughput than
#              one 2-thread run at a time (a 2-thread cavity step is ~1.6x faster than a 1-thread one, not 2x).
# Each variant's deviation from Ghia (RMS and max / U on both centrelines) and wall time come from its own run;
# the shifting-on variants start first (without shifting the cavity runs blow up within a few L/U).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
case_dir="${1:-$root/cases/lidDrivenCavityRe100}"
name="$(basename "$case_dir")"
out="${2:-compare-$name}"
threads="${3:-2}"
end="${4:-}"
jobs="${JOBS:-1}"
bin="${BUILD_DIR:-$root/build}/bin/sphRun"
mkdir -p "$out"
run_variant() { # model[/viscous model] shift
  local model="${1%%/*}" viscous="" shift="$2" v
  [ "$1" != "$model" ] && viscous="${1#*/}"
  v="$out/${model}${viscous:++visc-$viscous}_shift-$2"
  rm -rf "$v"; mkdir -p "$v"
  cp -r "$case_dir/system" "$case_dir/constant" "$v/"
  sed -i "s/^laplacian: .*/laplacian: $model/" "$v/system/schemes.yaml"
  [ -n "$viscous" ] && sed -i "s/^viscousLaplacian: .*//; s/^laplacian: .*/&\nviscousLaplacian: $viscous/" "$v/system/schemes.yaml"
  sed -i "/^shifting:/,/^[a-z]/ s/enabled: .*/enabled: $shift/" "$v/system/solver.yaml"
  [ "$shift" = true ] || sed -i "s/^writeFields: .*/writeFields: [velocity, pressure]/" "$v/system/controlDict.yaml"
  local args=(-case "$v" -threads "$threads" --no-progress)
  [ -n "$end" ] && args+=(-endTime "$end")
  echo "== $1, shifting $shift ($(date +%T))"
  "$bin" "${args[@]}" > "$v/log.sphRun" 2>&1 || echo "   ($1, shifting $shift failed: see $v/log.sphRun)"
  echo "== $1, shifting $shift done ($(date +%T))"
}
variants="${VARIANTS:-NORMAL:true PART_INVERSE2:true FULL_INVERSE2:true NORMAL:false PART_INVERSE2:false FULL_INVERSE2:false}"
for variant in $variants; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  run_variant "${variant%%:*}" "${variant##*:}" &
done
wait
python3 "$root/scripts/plot_model_comparison.py" "$out" || echo "plotting skipped"
cat "$out/summary.md"
