#!/usr/bin/env bash
# Does a Verlet list pay in the default case? The Re = 1000 cavity to t = 1 (417 steps) on 2 threads, with the
# neighbour skin 0 (a search every step), 1, 1.5 and 2 h, alternating, each skin twice; the lists are the same bit
# for bit (tests/unit/NeighbourListTest.cpp, VerletList.*), so only the time differs.
#
# usage: scripts/verlet_skin_study.sh [OUT_DIR]     (default build/studies/verletSkin; about 2 minutes)
# writes docs/results/verletList.md
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/build/studies/verletSkin}"
bin="${BUILD_DIR:-$root/build}/bin/sphRun"
case_src="$root/cases/lidDrivenCavityRe1000"
skins="0 1 1.5 2"
mkdir -p "$out"
rows=""
for round in 1 2; do
  for skin in $skins; do
    dir="$out/skin$skin"
    rm -rf "$dir" && mkdir -p "$dir" && cp -r "$case_src/system" "$case_src/constant" "$dir/"
    echo "neighbourSkin: $skin" >> "$dir/system/solver.yaml"
    "$bin" -case "$dir" -endTime 1 -threads 2 --no-progress > "$dir/log.txt" 2>&1
    total=$(grep -o 'in [0-9.]* s:' "$dir/log.txt" | grep -o '[0-9.]*')
    nb=$(grep -o 'neighbours [0-9.]*,' "$dir/log.txt" | head -1 | grep -o '[0-9.]*')
    searches=$(grep -o 'neighbour searches: [0-9]* in [0-9]* steps' "$dir/log.txt" | sed 's/neighbour searches: //')
    rows+="| $round | $skin | $searches | $nb | $total |"$'\n'
    echo "round $round skin $skin: $searches, neighbours $nb s, total $total s"
  done
done
{
  echo "# A Verlet list in the Re = 1000 cavity"
  echo
  echo "\`scripts/verlet_skin_study.sh\`: the default case to t = 1 (417 steps), 2 threads, \`neighbourSkin\` (units of h)"
  echo "alternating in two rounds on the same machine. The neighbour lists are identical bit for bit at every skin."
  echo
  echo "| round | skin / h | searches | neighbour module, s | whole run, s |"
  echo "|---|---|---|---|---|"
  printf '%s' "$rows"
  echo
  echo "Shifting moves a particle up to maxShift dx (0.2 dx) per step on top of cfl h (0.2 h), and the particle order is"
  echo "renewed every ppePreconditionerInterval steps (10), which invalidates the list. A skin that lasts several steps"
  echo "has (R + s)^2 / R^2 = 1.6-4 times the pairs to filter, and the kernel values of the kept pairs, half of a"
  echo "search's cost, are needed every step anyway. So the default skin is 0: a search every step."
} > "$root/docs/results/verletList.md"
