#!/usr/bin/env bash
# kill -9 a running sphRun at random moments and check that what it leaves behind is readable.
#
# usage: scripts/kill9_check.sh [SPHRUN] [KILLS] [SEED] [WORK_DIR]
#   SPHRUN    default build/bin/sphRun
#   KILLS     default 5: runs killed with SIGKILL, each after a random 0.2-2.5 s
#   SEED      default: $RANDOM (printed, so a failure can be repeated)
#   WORK_DIR  default: a new mktemp -d directory (removed on success)
#
# The case is cases/lidDrivenCavityRe100 with an output every 0.01 (about every 2 steps) and a checkpoint at
# every preconditioner rebuild (checkpoint.steps: 1), so kills land in the middle of .vtp, .pvd and checkpoint
# writes. The first run starts afresh, every later one continues with --restart from what the killed one left.
# After each kill `sphRun --check-output` must read the newest checkpoint and every file listed in the .pvd.
# Finally a --restart run, stopped by a stop file, must succeed and read back the same way. Exit 0 when all of it held.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sphrun="$(realpath "${1:-$root/build/bin/sphRun}")"
kills="${2:-5}"
seed="${3:-$RANDOM}"
work="${4:-$(mktemp -d)}"
RANDOM=$seed
echo "kill9_check: $kills kills, seed $seed, in $work"

mkdir -p "$work"
dir="$work/cavity"
rm -rf "$dir"
cp -r "$root/cases/lidDrivenCavityRe100" "$dir"
rm -rf "$dir/VTK" "$dir/postProcessing" "$dir/checkpoints"
cat > "$dir/system/controlDict.yaml" <<'YAML'
application: isph
dimension: 2
startTime: 0
endTime: 30
cfl: 0.2
writeInterval: 0.01
writeFields: [velocity, pressure, shift]
checkpoint: {steps: 1, keep: 2}
YAML
# No steady-state stop: with an output every 0.01 the kinetic-energy test ends the run at t = 2.6 (step 500). On a
# fast, quiet machine the killed runs get that far, and the final run would then end there before the stop file is
# read.
sed -i 's/^steadyStateTolerance:.*/steadyStateTolerance: 0/' "$dir/system/solver.yaml"
grep -q "^steadyStateTolerance: 0$" "$dir/system/solver.yaml" || { echo "kill9_check: cannot disable the steady-state stop"; exit 1; }
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive

check() {
  if ! "$sphrun" -case "$dir" --check-output > "$work/check.log" 2>&1; then
    echo "kill9_check: FAILED after $1:"
    cat "$work/check.log"
    exit 1
  fi
  grep -E "checkpoint OK|collection OK|checkpoints: none" "$work/check.log" | sed "s|^|  after $1: |"
}

for ((k = 1; k <= kills; ++k)); do
  restart=()
  [[ -n "$(ls "$dir/checkpoints"/*.ckpt 2>/dev/null)" ]] && restart=(--restart)
  "$sphrun" -case "$dir" --no-progress "${restart[@]}" > "$work/run$k.log" 2>&1 &
  pid=$!
  delay=$(awk -v m=$((RANDOM % 1000)) 'BEGIN { printf "%.3f", 0.2 + 2.3 * m / 1000 }')
  sleep "$delay"
  kill -9 "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  newest=$(ls "$dir/checkpoints"/*.ckpt 2>/dev/null | tail -1 || true) # none yet when killed early (pipefail)
  echo "kill9_check: run $k ${restart[*]:-(fresh)} killed after ${delay} s; newest checkpoint ${newest##*/}; leftovers: $(cd "$dir" && ls VTK/*.tmp checkpoints/*.tmp 2>/dev/null | tr '\n' ' ')"
  check "kill $k"
done

# The last run continues and stops by the stop file (a checkpoint within ppePreconditionerInterval steps).
touch "$dir/stop"
"$sphrun" -case "$dir" --no-progress --restart > "$work/final.log" 2>&1 && grep -q "isph: stopped (stop file)" "$work/final.log" || {
  echo "kill9_check: FAILED: the final --restart run (stopped by the stop file)"
  tail -5 "$work/final.log"
  exit 1
}
grep -E "^restart: from|isph: stopped" "$work/final.log" | sed 's|^|  final: |'
check "the final run"
echo "kill9_check: OK"
[[ -n "${4:-}" ]] || rm -rf "$work"
