#!/usr/bin/env bash
# End-to-end checks of `knudsen flux`: the happy path, and for each kind of bad input a non-zero
# exit, a message naming the file, line and column (or the parameter), and no output file.
source "$(dirname "$0")/common.sh" "$@"

# --- happy path: stdout and -o give the same table; the header names every column
"$knudsen" flux --theory jenkins --e 1 --L-over-d 35 --input "$sample" > "$work/stdout.csv" || fail "flux on the sample failed"
"$knudsen" flux --theory jenkins --e 1 --L-over-d 35 --input "$sample" -o "$work/out.csv" || fail "flux -o failed"
cmp -s "$work/stdout.csv" "$work/out.csv" || fail "stdout and -o differ"
header=$(grep -v '^#' "$work/out.csv" | head -1)
[ "$header" = "x,nu,T,dTdx,dnudx,q_theory,q,q_error_percent" ] || fail "header is '$header'"
rows=$(grep -v '^#' "$work/out.csv" | tail -n +2 | wc -l)
[ "$rows" -eq 28 ] || fail "expected 28 rows, got $rows"
# The sample is Jenkins's own solution at e = 1, so the theory's q matches the sample's q to the
# error of the second-order differences on 28 strips: (Δx)² T'''/6 relative, about 1e-4 here, and
# 4x that at the one-sided ends. Anything above 0.1% is a bug.
awk -F, '!/^#/ && NR > 1 && $1 != "x" { e = $8 < 0 ? -$8 : $8; if (e > 0.1) bad = 1 } END { exit bad }' "$work/out.csv" \
  || fail "q_error_percent above 0.1% for the theory's own solution"
# Garzó–Dufty at e = 1 is Jenkins: identical numbers.
"$knudsen" flux --theory garzo-dufty --e 1 --L-over-d 35 --input "$sample" -o "$work/gd.csv"
paste -d, "$work/out.csv" "$work/gd.csv" | awk -F, '!/^#/ && $1 != "x" {
    d = $6 - $14; if (d < 0) d = -d; s = $6 < 0 ? -$6 : $6; if (d > 1e-12 * s) bad = 1 } END { exit bad }' \
  || fail "garzo-dufty q_theory differs from jenkins at e = 1 beyond round-off"

# --- bad inputs
expect_error() {  # expect_error <message fragment> <input file> [theory e L/d g0]
  local fragment=$1 input=$2 theory=${3:-jenkins} e=${4:-1} L=${5:-35} g0=${6:-carnahan-starling}
  rm -f "$work/bad-out.csv"
  "$knudsen" flux --theory "$theory" --e "$e" --L-over-d "$L" --g0 "$g0" --input "$input" \
    -o "$work/bad-out.csv" 2> "$work/err.txt"
  local status=$?
  [ $status -ne 0 ] || fail "exit status 0 for '$fragment'"
  grep -qF -- "$fragment" "$work/err.txt" || fail "message for '$fragment' was: $(cat "$work/err.txt")"
  [ ! -e "$work/bad-out.csv" ] || fail "output file left behind for '$fragment'"
  ls "$work" | grep -q 'bad-out.csv.tmp' && fail "temporary file left behind for '$fragment'"
  return 0
}
printf 'x,T\n0.1,1\n0.2,1\n0.3,1\n' > "$work/no-nu.csv"
expect_error "no-nu.csv: missing column 'nu'" "$work/no-nu.csv"
printf '# c\nx,nu,T\n0.1,0.1,1\n0.2,zero,1\n0.3,0.1,1\n' > "$work/text.csv"
expect_error "text.csv:4: column 'nu': 'zero' is not a number" "$work/text.csv"
printf 'x,nu,T\n0.1,0.1,1\n0.2,0.1,NaN\n0.3,0.1,1\n' > "$work/nan.csv"
expect_error "nan.csv:3: column 'T': 'NaN' is not a finite number" "$work/nan.csv"
printf 'x,nu,T\n0.1,0.1,1\n0.3,0.1,1\n0.2,0.1,1\n' > "$work/order.csv"
expect_error "order.csv:4: column 'x'" "$work/order.csv"
printf 'x,nu,T\n0.1,0.1,1\n0.3,0.1,1\n' > "$work/short.csv"
expect_error "short.csv: 2 data rows; at least 3" "$work/short.csv"
printf 'x,nu,T\n0.1,0.1,1\n0.2,0.65,1\n0.3,0.1,1\n' > "$work/dense.csv"
expect_error "dense.csv:3: column 'nu': nu = 0.65 is outside (0, 0.64]" "$work/dense.csv"
printf 'x,nu,T\n0.1,0.1,1\n0.2,0.1,0\n0.3,0.1,1\n' > "$work/cold.csv"
expect_error "cold.csv:3: column 'T': T = 0 must be positive" "$work/cold.csv"
expect_error "cannot open" "$work/does-not-exist.csv"
expect_error "e (coefficient of restitution) must be in (0, 1], got 1.5" "$sample" jenkins 1.5
expect_error "e (coefficient of restitution) must be in (0, 1], got 0" "$sample" garzo-dufty 0
expect_error "--L-over-d must be greater than 1" "$sample" jenkins 1 0.5
expect_error "unknown theory 'jenkin'; valid names: garzo-dufty, jenkins (did you mean 'jenkins'?)" "$sample" jenkin
expect_error "unknown radial distribution function 'cs'" "$sample" jenkins 1 35 cs
# an existing output is not damaged by a failed run
echo "precious" > "$work/keep.csv"
"$knudsen" flux --theory jenkins --e 1 --L-over-d 35 --input "$work/nan.csv" -o "$work/keep.csv" 2>/dev/null
[ "$(cat "$work/keep.csv")" = "precious" ] || fail "a failed run damaged an existing output file"

finish "knudsen flux"
