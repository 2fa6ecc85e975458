#!/usr/bin/env bash
# resolution_study.sh: run one case at several particle spacings and report the deviation from its reference
# (sample lines with reference data, analytic comparisons) against dx, with the observed order and the wall time.
#
#   scripts/resolution_study.sh CASE OUT_PREFIX DX [DX ...]
#   e.g. scripts/resolution_study.sh cases/taylorCouette docs/results/taylorCouette 0.1 0.0714285714285714 0.05
#
# Each run is a copy of CASE in ${STUDY_DIR:-build/studies}/<case>_dx<DX> with `spacing:` replaced, run with
# ${THREADS:-2} threads (an existing finished run is reused; delete its directory to rerun). Then
# scripts/plot_resolution.py writes OUT_PREFIX.md (table, orders between neighbouring spacings) and OUT_PREFIX.png.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
if (($# < 3)); then sed -n 2,11p "$0" >&2; exit 2; fi
case_dir=$1 prefix=$2
shift 2
sphrun=${SPHRUN:-build/bin/sphRun}
[[ -x $sphrun ]] || { echo "resolution_study.sh: $sphrun not built (run scripts/setup.sh)" >&2; exit 1; }
study=${STUDY_DIR:-build/studies}
runs=()
for dx in "$@"; do
  run="$study/$(basename "$case_dir")_dx$dx"
  runs+=("$run")
  if [[ -f $run/postProcessing/deviation.md ]]; then
    echo "resolution_study.sh: $run has finished; reused"
    continue
  fi
  rm -rf "$run"
  mkdir -p "$run"
  cp -r "$case_dir/system" "$case_dir/constant" "$run/"
  grep -q '^spacing:' "$run/constant/geometry.yaml" || { echo "resolution_study.sh: no top-level spacing: key in $case_dir/constant/geometry.yaml" >&2; exit 1; }
  sed -i "s/^spacing:.*/spacing: $dx/" "$run/constant/geometry.yaml"
  echo "resolution_study.sh: dx = $dx -> $run"
  "$sphrun" -case "$run" -threads "${THREADS:-2}" --no-progress > "$run/log.txt" 2>&1 || { echo "resolution_study.sh: run failed, see $run/log.txt" >&2; tail -3 "$run/log.txt" >&2; exit 1; }
  grep "vs reference" "$run/log.txt" | sed 's/^/  /'
done
mkdir -p "$(dirname "$prefix")"
scripts/plot_resolution.py "$prefix" "${runs[@]}"
