#!/usr/bin/env bash
# Instructions per pair collision of the md engine (valgrind --tool=callgrind), for each system of
# knudsen_md_speed: repeatable whatever the machine's load, unlike timings. The set-up and the
# relaxation from the lattice are removed by differencing two run lengths.
#   bench/md_instructions.sh build/bench/knudsen_md_speed
set -euo pipefail
speed=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
count() {  # count <system> <collisions>: instructions of the whole process
  valgrind --tool=callgrind --callgrind-out-file="$work/out" "$speed" --only "$1" --repeats 1 --collisions "$2" \
    > /dev/null 2> "$work/log"
  grep -oP 'Collected : \K[0-9]+' "$work/log"
}
echo "| system | instructions per pair collision |"
echo "|---|---|"
for system in "walls, nu 0.05, e 1" "walls, nu 0.05, e 0.99" "walls, nu 0.15, e 1" "walls, nu 0.15, e 0.99" \
              "bare periodic, nu 0.05, e 1" "bare periodic, nu 0.15, e 1"; do
  short=$(count "$system" 200000)
  long=$(count "$system" 600000)
  echo "| $system | $(( (long - short) / 400000 )) |"
done
