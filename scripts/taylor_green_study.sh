#!/usr/bin/env bash
# taylor_green_study.sh: the Taylor-Green vortex (cases/taylorGreen, nu = 0.01) at several spacings with one set of
# solver controls, to t = ENDTIME (default 1); the velocity and pressure errors over every particle against the exact
# decaying vortex (sample.yaml analytic), for measuring the order in space (fixed cfl) and in time (CFL=... or a
# fixed step DT=...).
#
#   scripts/taylor_green_study.sh NAME "SOLVER_YAML" DX [DX ...]
#   e.g. CFL=0.1 scripts/taylor_green_study.sh theta06 "projectionTheta: 0.6" 0.02 0.01
#        DT=0.01 scripts/taylor_green_study.sh midpoint_dt0.01 "$(printf 'timeScheme: midpoint\nprojectionTheta: 0.5')" 0.04
#
# SOLVER_YAML is written into system/solver.yaml after `ppe: {tolerance: 1.0e-8}` and `referenceVelocity: 1`
# (shifting is the solver's default, A = 2, unless SOLVER_YAML sets it). Runs go to ${STUDY_DIR:-build/studies}/
# tg_NAME_dx<DX> on ${THREADS:-1} threads; a finished run is reused. Prints each run's deviation lines.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
if (($# < 3)); then sed -n 2,12p "$0" >&2; exit 2; fi
name=$1 solver=$2
shift 2
study=${STUDY_DIR:-build/studies}
for dx in "$@"; do
  run="$study/tg_${name}_dx$dx"
  if [[ ! -f $run/postProcessing/deviation.md ]]; then
    rm -rf "$run"; mkdir -p "$run"; cp -r cases/taylorGreen/system cases/taylorGreen/constant "$run/"
    sed -i "s/^spacing:.*/spacing: $dx/" "$run/constant/geometry.yaml"
    sed -i "s/^endTime:.*/endTime: ${ENDTIME:-1}/; s/^writeInterval:.*/writeInterval: ${ENDTIME:-1}/" "$run/system/controlDict.yaml"
    sed -i "s/^writeFields:.*/writeFields: [velocity, pressure]/" "$run/system/controlDict.yaml"
    if [[ -n ${CFL:-} ]]; then sed -i "s/^cfl:.*/cfl: $CFL/" "$run/system/controlDict.yaml"; fi
    if [[ -n ${DT:-} ]]; then echo "deltaT: $DT" >> "$run/system/controlDict.yaml"; fi
    printf 'ppe: {tolerance: 1.0e-8}\nreferenceVelocity: 1\n%s\n' "$solver" > "$run/system/solver.yaml"
    cat > "$run/system/sample.yaml" <<S
analytic:
  - {name: velocity, field: velocity, expression: ["-cos(2*pi*x)*sin(2*pi*y)*exp(-8*pi^2*0.01*t)", "sin(2*pi*x)*cos(2*pi*y)*exp(-8*pi^2*0.01*t)"]}
  - {name: pressure, field: pressure, zeroMean: true, expression: "-0.25*(cos(4*pi*x)+cos(4*pi*y))*exp(-16*pi^2*0.01*t)"}
S
    build/bin/sphRun -case "$run" -threads "${THREADS:-1}" --no-progress > "$run/log.txt" 2>&1 ||
      { echo "$run: failed: $(tail -1 "$run/log.txt")"; continue; }
  fi
  echo "$run: $(grep -o 'steps to t = [0-9.]* in [0-9.]* s' "$run/log.txt" | tail -1)"
  grep "vs reference" "$run/log.txt" | sed 's/^/  /'
done
