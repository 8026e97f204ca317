# Sourced by the CLI test scripts: arguments, a scratch directory removed on exit, failure counting.
# Usage: source common.sh "$@"   (with $1 the knudsen executable and $2 the source directory)
set -u
knudsen=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
sample=$source_dir/examples/profiles/sample-jenkins-e1-ratio2.csv
py=/usr/bin/python3
finish() {  # finish <what was checked>
  if [ $failures -ne 0 ]; then
    echo "$failures check(s) failed"
    exit 1
  fi
  echo "all $1 checks passed"
}
