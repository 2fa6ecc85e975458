#!/usr/bin/env bash
# decomposed_study.sh: the default case (Re = 1000 cavity, 100 x 100) to t = END (default 1) on 1 rank x 1 thread,
# 1 rank x 2 threads and 2 ranks x 1 thread (mpirun -np 2), run one after the other on the same machine; writes the
# wall time per part of the step, the PPE iterations and each rank's halo traffic to docs/results/decomposedRuns.md.
#
#   scripts/decomposed_study.sh            # needs build/ (scripts/setup.sh)
#   END=5 scripts/decomposed_study.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
END=${END:-1}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=docs/results/decomposedRuns.md
{
  echo "# Decomposed runs: one rank against two"
  echo
  echo "The default case (cases/lidDrivenCavityRe1000, 100 x 100 fluid particles) to t = $END, each setting run once, one"
  echo "after the other on the same machine ($(nproc) cores), by \`scripts/decomposed_study.sh\` on $(date -u +%Y-%m-%d)."
  echo "PPE: one rank, libsph's GMRES + ilu0 (the case's auto choice); two ranks, hypre GMRES + one BoomerAMG V-cycle,"
  echo "set up every step."
  echo
  echo "| ranks x threads | wall s | ppeSolve s | stencils s | neighbours s | output/setup s | PPE iterations per step |"
  echo "|---|---|---|---|---|---|---|"
} > "$out"
declare -A walls
for setting in "1 1" "1 2" "2 1"; do
  read -r ranks threads <<< "$setting"
  dir="$work/r${ranks}t${threads}"
  cp -r cases/lidDrivenCavityRe1000 "$dir"
  rm -rf "$dir/VTK" "$dir/postProcessing" "$dir/checkpoints"
  launch=()
  [[ $ranks -gt 1 ]] && launch=(mpirun -np "$ranks")
  "${launch[@]}" build/bin/sphRun -case "$dir" -endTime "$END" -threads "$threads" --no-progress > "$dir.log"
  line=$(grep " steps to t = " "$dir.log")
  part() { sed -n "s|.* $1 \([0-9.e+-]*\)[,]*.*|\1|p" <<< "$line"; }
  wall=$(sed -n 's/.* in \([0-9.]*\) s:.*/\1/p' <<< "$line")
  its=$(awk -F, 'NR > 1 { s += $6; n++ } END { printf "%.1f", s / n }' "$dir/postProcessing/log.csv")
  echo "| $ranks x $threads | $wall | $(part ppeSolve) | $(part stencils) | $(part neighbours) | $(part output/setup) | $its |" >> "$out"
  walls[$ranks$threads]=$wall
  [[ $ranks -gt 1 ]] && grep -E "isph: (rank|[0-9]+ cuts)" "$dir.log" | sed 's/^isph: /- /' > "$work/traffic"
done
{
  echo
  echo "Two ranks, the halo and the exchanges (the log's last lines):"
  echo
  cat "$work/traffic"
  echo
  echo "Strong-scaling efficiency of two ranks, wall(1 x 1) / (2 wall(2 x 1)): $(awk -v a="${walls[11]}" -v b="${walls[21]}" 'BEGIN { printf "%.0f", 100 * a / (2 * b) }') %;"
  echo "of two threads, wall(1 x 1) / (2 wall(1 x 2)): $(awk -v a="${walls[11]}" -v b="${walls[12]}" 'BEGIN { printf "%.0f", 100 * a / (2 * b) }') %."
  echo "The explicit parts (stencils, neighbours) divide among the ranks as among threads. The distributed PPE sets"
  echo "BoomerAMG up at every step (the one-rank path reuses its preconditioner for ppePreconditionerInterval steps),"
  echo "and output/setup holds the gathering of the whole cloud on rank 0 after every step."
  echo
  echo "How closely the ranks agree is measured by the tests: \`build/bin/ranksAgreeTests\` (label mpi) prints the"
  echo "largest differences of velocity, pressure and positions of 2 ranks against 1 (Taylor-Green, the Re = 100 cavity,"
  echo "restarts across rank counts)."
} >> "$out"
cat "$out"
