#!/usr/bin/env bash
# decomposed_study.sh: one rank against two, in two parts, each setting run once, one after the other on the same
# machine, written to docs/results/decomposedRuns.md:
#   1. the default case (Re = 1000 cavity, 100 x 100) to t = END (default 1) on 1 rank x 1 thread, 1 rank x 2
#      threads and 2 ranks x 1 thread (mpirun -np 2): wall time per part of the step, PPE iterations, each rank's
#      halo traffic;
#   2. sphBench's ISPH step (periodic Taylor-Green, amg, GMRES to 1e-8) at SIZES particles (default 1e5,1e6),
#      STEPS timed steps (default 10: one preconditioner set-up and re-partition in them) after three untimed (the
#      start of the impulsively started vortex), on the same three settings: seconds per step, PPE iterations, the
#      busiest rank's halo.
#
#   scripts/decomposed_study.sh            # needs build/ (scripts/setup.sh); about 3 minutes on 2 cores
#   END=5 SIZES=1e5 scripts/decomposed_study.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
END=${END:-1}
SIZES=${SIZES:-1e5,1e6}
STEPS=${STEPS:-10}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=docs/results/decomposedRuns.md
settings=("1 1" "1 2" "2 1")
launcher() { [[ $1 -gt 1 ]] && echo "mpirun -np $1" || true; }
efficiency() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.0f", 100 * a / (2 * b) }'; }
{
  echo "# Decomposed runs: one rank against two"
  echo
  echo "Each setting run once, one after the other on the same machine ($(nproc) cores), by"
  echo "\`scripts/decomposed_study.sh\` on $(date -u +%Y-%m-%d). Strong-scaling efficiency of two ranks is"
  echo "wall(1 x 1) / (2 wall(2 x 1)), of two threads wall(1 x 1) / (2 wall(1 x 2))."
  echo
  echo "## The default case"
  echo
  echo "cases/lidDrivenCavityRe1000 (100 x 100 fluid particles) to t = $END. PPE: the case's GMRES with its automatic"
  echo "preconditioner, ilu0: libsph's on one rank, libsph's on each rank's block under hypre's GMRES on two."
  echo
  echo "| ranks x threads | wall s | ppeSolve s | stencils s | neighbours s | output/setup s | PPE iterations per step |"
  echo "|---|---|---|---|---|---|---|"
} > "$out"
declare -A walls
for setting in "${settings[@]}"; do
  read -r ranks threads <<< "$setting"
  dir="$work/r${ranks}t${threads}"
  cp -r cases/lidDrivenCavityRe1000 "$dir"
  rm -rf "$dir/VTK" "$dir/postProcessing" "$dir/checkpoints"
  # shellcheck disable=SC2046
  $(launcher "$ranks") build/bin/sphRun -case "$dir" -endTime "$END" -threads "$threads" --no-progress > "$dir.log"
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
  echo "Two ranks, the halo and the exchanges (the log's last lines; hypre's own messages in the solve not counted):"
  echo
  cat "$work/traffic"
  echo
  echo "Efficiency of two ranks $(efficiency "${walls[11]}" "${walls[21]}") %, of two threads $(efficiency "${walls[11]}" "${walls[12]}") %."
  echo
  echo "## The 2D ISPH step at $SIZES particles (sphBench)"
  echo
  echo "\`sphBench --only isph --dims 2 --ppe amg --isph-steps $STEPS --isph-warmup 3\`, under \`mpirun -np 2\` for two"
  echo "ranks: periodic Taylor-Green, GMRES to 1e-8 with one BoomerAMG V-cycle per iteration (one rank: libsph's"
  echo "threaded cycle on hypre's hierarchy; two: hypre's cycle over both ranks), after three untimed steps (the"
  echo "vortex's start: its second step took 70 iterations on two ranks, 17 on one). The $STEPS timed steps hold one"
  echo "preconditioner set-up and, on two ranks, one re-partition. Halo: the busiest rank's copies and the bytes and"
  echo "messages it sent per step (libsph's halo and exchanges, hypre's V-cycle messages not counted)."
  echo
  echo "| particles | ranks x threads | s per step | ppeSolve ms | stencils ms | neighbours ms | PPE iterations | peak RSS B per particle | halo copies | halo bytes per step | messages per step |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
} >> "$out"
declare -A steps
for size in ${SIZES//,/ }; do
  for setting in "${settings[@]}"; do
    read -r ranks threads <<< "$setting"
    b="$work/bench$size-$ranks$threads"
    # shellcheck disable=SC2046
    $(launcher "$ranks") build/bin/sphBench --only isph --dims 2 --threads "$threads" --sizes-isph "$size" --ppe amg \
      --isph-steps "$STEPS" --isph-warmup 3 --out "$b" > "$b.log"
    row=$(grep -m1 "^isph" "$b/bench.csv")
    field() { grep -o "[,;]$1=[^;]*" <<< "$row" | head -1 | cut -d= -f2; }
    seconds=$(cut -d, -f6 <<< "$row")
    n=$(cut -d, -f3 <<< "$row")
    echo "| $n | $ranks x $threads | $seconds | $(field ppeSolve_ms) | $(field stencils_ms) | $(field neighbours_ms) | $(field ppe_iterations) | $(field peak_rss_delta_bytes_per_particle) | $(field halo_copies_max) | $(field halo_bytes_per_step_max) | $(field halo_messages_per_step_max) |" >> "$out"
    steps[$size$ranks$threads]=$seconds
  done
  echo >> "$out"
  echo "At $size: efficiency of two ranks $(efficiency "${steps[${size}11]}" "${steps[${size}21]}") %, of two threads $(efficiency "${steps[${size}11]}" "${steps[${size}12]}") %." >> "$out"
  echo >> "$out"
done
{
  echo "Peak RSS is each process's growth over the timed steps divided by all N particles (every rank also holds the"
  echo "whole cloud it was built from). How closely the ranks agree is measured by the tests:"
  echo "\`build/bin/ranksAgreeTests\` (label mpi) prints the largest differences of velocity, pressure and positions of"
  echo "2 ranks against 1 (Taylor-Green, the Re = 100 cavity, the 3D duct, restarts across rank counts)."
} >> "$out"
cat "$out"
