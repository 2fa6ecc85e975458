#!/usr/bin/env bash
# Operators at the edge of a cloud: every particle of a truncated lattice, cubic-exact and composite Laplacians
# against FULL_INVERSE2 and against the cubic GMLS figures of the issue "As accurate at the edge as inside".
#
# usage: scripts/edge_accuracy_study.sh [OUT_DIR]     (default build/studies/edgeAccuracy; about 2 minutes)
# Runs sphVerify on 1 thread (the timings are per particle, build + apply, all models in one run):
#   2D: n = 40, 80, 160, 320, eps = 0 and 0.2;  3D: n = 10, 20, 40, eps = 0 and 0.2; truncated clouds
# and writes docs/results/edgeAccuracy.md and docs/results/edgeAccuracy.png (scripts/plot_edge_accuracy.py).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/build/studies/edgeAccuracy}"
bin="${BUILD_DIR:-$root/build}/bin/sphVerify"
models="FULL_INVERSE2,FULL_INVERSE2_ROBUST,CUBIC_LAPLACIAN,EDGE_CUBIC"
export OMP_WAIT_POLICY=passive
mkdir -p "$out"
"$bin" --models "$models" --dim 2 --n 40,80,160,320 --eps 0,0.2 --threads 1 --out "$out/2d" --no-plots
"$bin" --models "$models" --dim 3 --n 10,20,40 --eps 0,0.2 --threads 1 --out "$out/3d" --no-plots
python3 "$root/scripts/plot_edge_accuracy.py" "$out" "$root/docs/results"
