#!/usr/bin/env bash
# The README's first command: install the dependencies, build in Release, and run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
echo
echo "== main job: knudsen flux on a sample profile (examples/profiles/) =="
build/cli/knudsen flux --theory garzo-dufty --e 1 --L-over-d 35 \
  --input examples/profiles/sample-jenkins-e1-ratio2.csv
