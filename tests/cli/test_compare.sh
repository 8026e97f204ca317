#!/usr/bin/env bash
# End-to-end checks of `knudsen compare`: on profiles cut from a BVP solution at the strip centres
# the reduced-domain BVP reproduces them (the restriction of a solution is a solution of the
# reduced problem), no layer is found, the report directory holds every file, and a failure
# leaves no directory behind.
source "$(dirname "$0")/common.sh" "$@"

# Garzó–Dufty at e = 0.9, nu_bar = 0.1, T_H/T_C = 2, L/d = 35, on x = k/60; the strip centres of
# 30 strips are the odd k, and the reported ones (without the wall strips) are k = 3 … 57.
"$knudsen" bvp --theory garzo-dufty --nu-bar 0.1 --e 0.9 --ratio 2 --L-over-d 35 --points 61 \
  --tol 1e-9 -o "$work/bvp.csv" 2> /dev/null || fail "bvp failed"
awk -F, '/^#/ { next } $1 == "x" { print "x,nu,T,q"; row = 0; next }
         { if (row % 2 == 1 && row >= 3 && row <= 57) print $1 "," $3 "," $2 "," $4; row++ }' \
  "$work/bvp.csv" > "$work/profile.csv"
rows=$(tail -n +2 "$work/profile.csv" | wc -l)
[ "$rows" -eq 28 ] || fail "expected 28 profile rows, got $rows"

"$knudsen" compare --input "$work/profile.csv" --theory garzo-dufty --e 0.9 --L-over-d 35 \
  -o "$work/report" > "$work/stdout.txt" || fail "compare failed: $(cat "$work/stdout.txt")"
for f in profiles.csv bvp_garzo-dufty.csv summary.json profiles.png bvp.png; do
  [ -s "$work/report/$f" ] || fail "report lacks $f"
done
$py - "$work/report/summary.json" <<'PY' || fail "the reduced-domain BVP does not reproduce the profile it was cut from"
import json, sys
s = json.load(open(sys.argv[1]))
d = s["reduced_domain"]
assert abs(d["x_begin"] - 0.05) < 1e-12 and abs(d["x_end"] - 0.95) < 1e-12, d
assert abs(d["L_over_d"] - 31.5) < 1e-9, d
r = s["results"]["garzo-dufty"]
b = r["bvp"]
# The only approximation is nu_bar of the reduced domain by the trapezoidal rule on 28 points
# (exact for strip-averaged MD data, but these are point values): it is 0.024% low here (against
# the solution's own nu_cum), which moves T by about three times that in the dense cold region.
# A wrong mapping of x, T or the parameters would be off by percents.
assert b["nu_max_error_percent"] < 0.2, b
assert b["T_max_error_percent"] < 0.2, b
assert b["nu_rms_error_percent"] < 0.1 and b["T_rms_error_percent"] < 0.1, b
l = r["layers"]
assert l["walls"]["cold"]["error_edge"] is None and l["walls"]["hot"]["error_edge"] is None, l
assert abs(l["interior_error_percent"]) < 0.5, l
PY
grep -q "reduced domain (Section 3.2)" "$work/stdout.txt" || fail "no summary table on stdout"
ls "$work" | grep -q "report.tmp" && fail "temporary directory left behind"

# a failing run (the BVP's tolerance is not positive) leaves no report and keeps an old one
"$knudsen" compare --input "$work/profile.csv" --e 0.9 --L-over-d 35 --tol 0 -o "$work/none" > /dev/null 2> "$work/err.txt"
[ $? -eq 2 ] || fail "bad --tol: exit status not 2"
grep -q -- "--tol must be positive" "$work/err.txt" || fail "bad --tol message: $(cat "$work/err.txt")"
[ ! -e "$work/none" ] || fail "a failed compare left a directory"
"$knudsen" compare --input "$work/profile.csv" --e 0.9 --tol 0 -o "$work/report" > /dev/null 2>&1
[ -s "$work/report/summary.json" ] || fail "a failed compare damaged the existing report"
# e and L/d are needed from somewhere
"$knudsen" compare --input "$work/profile.csv" > /dev/null 2> "$work/err.txt"
grep -q -- "--e is needed" "$work/err.txt" || fail "missing --e message: $(cat "$work/err.txt")"

finish "knudsen compare"
