#!/usr/bin/env bash
# The README's first command: install the dependencies, build in Release, and run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
echo
echo "== main job: the boundary-value problem of Fig. 8a (Garzo-Dufty, e = 0.99, nu-bar = 0.15, T_H/T_C = 1, L/d = 35) =="
mkdir -p out
build/cli/knudsen bvp --theory garzo-dufty --nu-bar 0.15 --e 0.99 --ratio 1 --L-over-d 35 \
  --points 101 -o out/fig8a-garzo-dufty.csv
echo "profile (x, T, nu, q, nu_cum at 101 points) written to out/fig8a-garzo-dufty.csv"
