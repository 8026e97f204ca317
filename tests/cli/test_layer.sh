#!/usr/bin/env bash
# End-to-end checks of `knudsen layer`: the JSON shape, a layer planted in a profile is found, and
# bad input fails with a clear message.
source "$(dirname "$0")/common.sh" "$@"
# --- JSON shape on the theory's own solution: no error edge, both rules, convention stated
"$knudsen" layer --theory jenkins --e 1 --L-over-d 35 --input "$sample" --json > "$work/own.json" || fail "layer --json failed"
$py - "$work/own.json" <<'PY' || fail "JSON shape"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["convention"] == "lambda_wall = d/(6 nu_wall)", j["convention"]
for wall in ("cold", "hot"):
    w = j["walls"][wall]
    for key in ("error_edge", "error_edge_uncertainty", "rule_2_5", "rule_5_0", "dTdx_edge", "lambda_wall"):
        assert key in w, key
    assert w["error_edge"] is None, w
    assert 0 < w["rule_2_5"] < w["rule_5_0"] < 1
    assert abs(w["rule_2_5"] / w["lambda_wall"] - 2.5) < 1e-9
assert abs(j["layer_share"] - (j["walls"]["cold"]["rule_2_5"] + j["walls"]["hot"]["rule_2_5"])) < 1e-12
PY

# --- plant a layer: the measured q 30% below the theory's within 0.12 of the cold wall
"$knudsen" flux --theory jenkins --e 1 --L-over-d 35 --input "$sample" -o "$work/flux.csv"
awk -F, 'BEGIN { OFS = "," } /^#/ { next } $1 == "x" { print "x,nu,T,q"; next }
         { q = $6; if ($1 < 0.12) q = $6 / 1.3; print $1, $2, $3, q }' "$work/flux.csv" > "$work/planted.csv"
"$knudsen" layer --theory both --e 1 --L-over-d 35 --input "$work/planted.csv" --json > "$work/planted.json" || fail "layer on planted profile failed"
$py - "$work/planted.json" <<'PY' || fail "planted layer not found within one strip (1/30) of 0.12"
import json, sys
j = json.load(open(sys.argv[1]))
for name, r in j["theories"].items():
    cold = r["walls"]["cold"]
    assert cold["error_edge"] is not None and abs(cold["error_edge"] - 0.12) <= 1 / 30, (name, cold)
    assert r["walls"]["hot"]["error_edge"] is None, name
    assert abs(r["interior_error_percent"]) < 0.1
PY
"$knudsen" layer --theory jenkins --e 1 --L-over-d 35 --input "$work/planted.csv" > "$work/table.txt" || fail "table output failed"
grep -q "heat-flux error edge" "$work/table.txt" || fail "table lacks the error-edge row"
grep -q "lambda_wall = d/(6 nu_wall)" "$work/table.txt" || fail "table does not state the convention"

# --- the change-point detector (the default) on a profile with standard errors: a departure of the
# model's shape, 25 percentage points at the nearest point with its edge at 0.2 from the cold
# wall, noise-free, with MD-like standard errors
awk -F, 'BEGIN { OFS = "," } /^#/ { next } $1 == "x" { print "x,nu,T,q,nu_se,T_se,q_se"; next }
         { e = $1 < 0.2 ? 0.25 * (($1 < 0.2 ? 0.2 - $1 : 0) / 0.15) ^ 2 : 0; q = $6 / (1 + e);
           print $1, $2, $3, q, 3e-4 * $2, 5e-4 * $3, 2e-3 * (q < 0 ? -q : q) }' \
  "$work/flux.csv" > "$work/with-se.csv"
"$knudsen" layer --theory jenkins --e 1 --L-over-d 35 --input "$work/with-se.csv" --json > "$work/model.json" || fail "layer (change-point) failed"
$py - "$work/model.json" <<'PY' || fail "change-point report"
import json, sys
j = json.load(open(sys.argv[1]))
cold, hot = j["walls"]["cold"], j["walls"]["hot"]
assert cold["error_edge_method"] == "change-point", cold
# noise-free: the fit is exact, the edge is the planted one, its interval brackets it
assert abs(cold["error_edge"] - 0.2) < 1e-3, cold
low, high = cold["error_edge_interval"]
assert low < 0.2 < high and cold["error_edge_uncertainty"] > 0, cold
assert cold["error_edge_p_value"] < 0.01 and cold["error_edge_shape_power"] == 2, cold
assert abs(cold["error_edge_departure_at_wall"] - 25) < 0.05, cold
for key in ("error_decay_length", "error_decay_length_uncertainty", "error_decay_length_interval",
            "error_decay_length_lambda", "dTdx_edge_interval", "dTdx_edge_method", "dTdx_decay_length"):
    assert key in cold, key
assert cold["error_decay_length"] > 0 and cold["error_decay_length_lambda"] > 0, cold
assert hot["error_edge"] is None and hot["error_edge_interval"] is None, hot
assert "not significant" in hot["error_edge_note"], hot
assert abs(j["interior_error_percent"]) < 0.05, j
m = j["error_model"]
assert m["dof"] == 28 - 2 - 2 and m["chi2"] < 1, m   # plateau (2) and the layer's A and edge
assert len(m["plateau"]) == 2 and len(m["plateau_covariance"]) == 2, m
assert j["error_masked_x"] == [], j
PY
# a steeper departure (m = 3, edge 0.2): the default m = 2 puts the edge nearer the wall (the
# shape is a convention); with --onset-power-max 6 the shape is fitted too, m = 3 and the edge 0.2
# come back, and the interval widens with the shape's uncertainty
awk -F, 'BEGIN { OFS = "," } /^#/ { next } $1 == "x" { print "x,nu,T,q,nu_se,T_se,q_se"; next }
         { e = $1 < 0.2 ? 0.25 * ((0.2 - $1) / 0.15) ^ 3 : 0; q = $6 / (1 + e);
           print $1, $2, $3, q, 3e-4 * $2, 5e-4 * $3, 2e-3 * (q < 0 ? -q : q) }' \
  "$work/flux.csv" > "$work/steeper.csv"
"$knudsen" layer --theory jenkins --e 1 --L-over-d 35 --input "$work/steeper.csv" --json > "$work/m2.json" || fail "layer (m = 3 planted) failed"
"$knudsen" layer --theory jenkins --e 1 --L-over-d 35 --input "$work/steeper.csv" --json --onset-power-max 6 \
  > "$work/free.json" || fail "layer --onset-power-max failed"
$py - "$work/m2.json" "$work/free.json" <<'PY' || fail "a free onset power"
import json, sys
fixed, free = (json.load(open(p)) for p in sys.argv[1:3])
c = fixed["walls"]["cold"]
assert c["error_edge_shape_power"] == 2 and c["error_edge"] < 0.18, c
c = free["walls"]["cold"]
assert abs(c["error_edge_shape_power"] - 3) < 1e-6 and abs(c["error_edge"] - 0.2) < 1e-3, c
low, high = c["error_edge_interval"]
assert low < 0.2 < high and high - low > 1.5 * (fixed["walls"]["cold"]["error_edge_interval"][1]
                                                - fixed["walls"]["cold"]["error_edge_interval"][0]), c
assert free["error_model"]["dof"] == fixed["error_model"]["dof"] - 1, free["error_model"]  # m
PY
"$knudsen" layer --theory jenkins --e 1 --L-over-d 35 --input "$work/with-se.csv" > "$work/model.txt" || fail "table (change-point) failed"
grep -q "95% interval" "$work/model.txt" || fail "table lacks the interval column"
grep -q "error decay length" "$work/model.txt" || fail "table lacks the decay length row"
grep -q "change-point model" "$work/model.txt" || fail "table does not name the detector"
# --threshold alone selects the paper-style threshold detector; --edge-method names it
for args in "--threshold 5" "--edge-method threshold"; do
  "$knudsen" layer --theory jenkins --e 1 --L-over-d 35 --input "$work/with-se.csv" --json $args > "$work/threshold.json" || fail "layer $args failed"
  $py - "$work/threshold.json" <<'PY' || fail "threshold method with $args"
import json, sys
cold = json.load(open(sys.argv[1]))["walls"]["cold"]
assert cold["error_edge_method"] == "threshold", cold
low, high = cold["error_edge_interval"]
assert low < cold["error_edge"] < high, cold
assert cold["error_decay_length"] is not None, cold   # from the model, beside the threshold edge
PY
done

# --- a knudsen md run file gives the same report as its CSV, with e and L/d read from it
sed -e 's/^equilibrate = .*/equilibrate = 20/' -e 's/^collect = .*/collect = 40/' \
  "$source_dir/examples/paper/fig7.toml" > "$work/tiny.toml"
"$knudsen" md "$work/tiny.toml" -o "$work/tiny.h5" --csv "$work/tiny.csv" 2> /dev/null || fail "md run failed"
"$knudsen" layer --input "$work/tiny.h5" --json | grep -v '"input"' > "$work/from-h5.json" || fail "layer on run.h5 failed"
"$knudsen" layer --input "$work/tiny.csv" --json | grep -v '"input"' > "$work/from-csv.json" || fail "layer on the CSV failed"
cmp -s "$work/from-h5.json" "$work/from-csv.json" || fail "run.h5 and its CSV give different reports"
grep -q '"e": 0.9' "$work/from-h5.json" || fail "e not read from the run file"

# --- bad input
expect_error() {
  local fragment=$1
  shift
  "$knudsen" layer "$@" > /dev/null 2> "$work/err.txt"
  local status=$?
  [ $status -ne 0 ] || fail "exit status 0 for '$fragment'"
  grep -qF -- "$fragment" "$work/err.txt" || fail "message for '$fragment' was: $(cat "$work/err.txt")"
}
expect_error "unknown theory 'both2'" --theory both2 --e 1 --L-over-d 35 --input "$sample"
expect_error "must be in (0, 1]" --e 2 --L-over-d 35 --input "$sample"
expect_error "--threshold must be positive" --e 1 --L-over-d 35 --input "$sample" --threshold -1
expect_error "belong to --edge-method threshold" --e 1 --L-over-d 35 --input "$sample" --edge-method change-point --threshold 3
expect_error "--onset-power-max must lie in [--onset-power (3), 10], got 2" --e 1 --L-over-d 35 --input "$sample" --onset-power 3 --onset-power-max 2
expect_error "--edge-method must be change-point or threshold, got 'eyeball'" --e 1 --L-over-d 35 --input "$sample" --edge-method eyeball
printf 'x,nu,T,q\n1,0.1,1,1\n2,0.1,1.1,1\n3,0.1,1.2,1\n' > "$work/units.csv"
expect_error "must lie in [0, 1]" --e 1 --L-over-d 35 --input "$work/units.csv"
printf '\x89HDF\r\n\x1a\nbroken' > "$work/broken.h5"
expect_error "cannot open '$work/broken.h5' as an HDF5 file" --input "$work/broken.h5"
expect_error "--e is needed" --input "$sample"

finish "knudsen layer"
