#!/usr/bin/env bash
# examples/paper/reproduce.py end to end on one figure at a tiny length: every output is produced
# and sane (finite numbers, the right columns, layers inside the domain); the figure runs as 2
# seeds (md --replicas 2, under mpirun when knudsen has MPI) combined with the scatter check, and
# the report states its rules before the numbers and gives each edge's detector sensitivity.
source "$(dirname "$0")/../cli/common.sh" "$@"

"$py" "$source_dir/examples/paper/reproduce.py" --knudsen "$knudsen" --figures fig7 \
  --collect 100 --equilibrate 100 --jobs 1 --out "$work/runs" --docs "$work/docs" \
  > "$work/log.txt" 2>&1 || fail "reproduce.py failed: $(tail -5 "$work/log.txt")"
for f in paper-reproduction.md paper/default/results.json paper/default/fig7-profiles.png \
         paper/default/fig7-bvp.png; do
  [ -s "$work/docs/$f" ] || fail "missing $f"
done
head -c 8 "$work/docs/paper/default/fig7-profiles.png" | od -An -c | grep -q "P   N   G" || fail "not a PNG"
for f in run.h5 profiles.csv md.json report/profiles.csv report/summary.json; do
  [ -s "$work/runs/default/fig7/$f" ] || fail "missing run output $f"
done
header=$(grep -v '^#' "$work/runs/default/fig7/profiles.csv" | head -1)
[ "$header" = "x,nu,T,q,q_kin,q_coll,gamma,nu_se,T_se,q_se,q_kin_se,q_coll_se,gamma_se" ] \
  || fail "profile header is '$header'"
"$py" - "$work/docs/paper/default/results.json" <<'PY' || fail "results not sane"
import json, math, sys
r = json.load(open(sys.argv[1]))
assert r["failures"] == [], r["failures"]
(fig,) = r["figures"]
assert fig["name"] == "fig7" and fig["collect"] == 100 and fig["seeds"] == 2
md = fig["md"]
# two seeds, each equilibrated (100) and collecting half (50), summed over the seeds
assert md["N"] == 4094 and md["replicas"] == 2 and md["seeds"] == [1, 2], md.get("seeds")
assert md["collisions_per_particle"] >= 300, md["collisions_per_particle"]
scatter = fig["stats"]["scatter"]
assert scatter["runs"] == 2 and {"nu", "T", "q"} <= set(scatter["quantities"]), scatter
for q in scatter["quantities"].values():
    assert q["dof"] == 28 and q["R"] > 0 and math.isfinite(q["chi2"]), q
assert set(fig["thresholds"]) == {"2", "3", "5"}
for tau, t in fig["thresholds"].items():
    for wall in ("cold", "hot"):
        w = t["theories"]["jenkins"]["walls"][wall]
        assert w["error_edge_method"] == "threshold", (tau, wall, w["error_edge_method"])
for name, t in fig["layer"]["theories"].items():
    for wall in ("cold", "hot"):
        w = t["walls"][wall]
        for key in ("rule_2_5", "rule_5_0", "error_edge", "dTdx_edge"):
            v = w[key]
            assert v is None or (math.isfinite(v) and 0 < v < 1), (name, wall, key, v)
for name, c in fig["compare"]["results"].items():
    b = c["bvp"]
    for key in ("nu_max_error_percent", "T_max_error_percent"):
        assert math.isfinite(b[key]) and b[key] >= 0, (name, key, b[key])
PY
grep -q "### Fig. 7: e = 0.9, ν̄ = 0.05" "$work/docs/paper-reproduction.md" || fail "report lacks the fig7 section"
# the temperature-jump section (issue 21) from compare --fit-jump's summary.json
grep -q "^## Temperature-jump walls: does slip explain the mismatch?" "$work/docs/paper-reproduction.md" \
  || fail "report lacks the temperature-jump section"
grep -q "^| fig7 | [0-9]* | " "$work/docs/paper-reproduction.md" || fail "the temperature-jump table lacks fig7"
grep -q "| fig7 | 3 | interior q_x error about 30% | Jenkins " "$work/docs/paper-reproduction.md" \
  || fail "report lacks the paper-vs-measured row of fig7"
# the rules come before the numbers; the scatter check and the sensitivity table are there
rules=$(grep -n "^## Method and verdict rules" "$work/docs/paper-reproduction.md" | cut -d: -f1)
numbers=$(grep -n "^## Against the paper" "$work/docs/paper-reproduction.md" | cut -d: -f1)
[ -n "$rules" ] && [ -n "$numbers" ] && [ "$rules" -lt "$numbers" ] || fail "the verdict rules are not stated before the numbers"
grep -q "^| fig7 | 2 | 28 | " "$work/docs/paper-reproduction.md" || fail "report lacks fig7's scatter-check row"
[ "$(grep -c "^| fig7 | \(cold\|hot\) | " "$work/docs/paper-reproduction.md")" = 2 ] \
  || fail "report lacks fig7's detector-sensitivity rows"
grep -q "^| figure | wall | change-point, m = 2 | m = 3 | m free in \[2, 4\] | τ = 2 | τ = 3 | τ = 5 |" \
  "$work/docs/paper-reproduction.md" || fail "the sensitivity table lacks the onset-shape columns"
"$py" - "$work/docs/paper/default/results.json" <<'PY' || fail "the onset-shape edges are not in results.json"
import json, sys
(fig,) = json.load(open(sys.argv[1]))["figures"]
shapes = fig["stats"]["shapes"]
assert set(shapes) == {"m = 3", "m free in [2, 4]"}, set(shapes)
assert shapes["m = 3"]["walls"]["cold"]["error_edge_method"] == "change-point"
PY
# --resume keeps a finished figure's MD (same scene, same seeds) and redoes only its analysis
"$py" "$source_dir/examples/paper/reproduce.py" --knudsen "$knudsen" --figures fig7 \
  --collect 100 --equilibrate 100 --jobs 1 --out "$work/runs" --docs "$work/docs" --resume \
  > "$work/log3.txt" 2>&1 || fail "--resume failed: $(tail -5 "$work/log3.txt")"
[ "$(grep -c '^\$ .* md .*--replicas 2' "$work/runs/default/fig7/log.txt")" = 1 ] \
  || fail "--resume ran the finished figure's MD again"
grep -q "^| fig7 | 2 | 28 | " "$work/docs/paper-reproduction.md" || fail "--resume lost the report's rows"
# --report-only rewrites the report from results.json, without MD
rm "$work/docs/paper-reproduction.md"
"$py" "$source_dir/examples/paper/reproduce.py" --report-only --out "$work/runs" --docs "$work/docs" \
  > "$work/log2.txt" 2>&1 || fail "--report-only failed: $(tail -5 "$work/log2.txt")"
grep -q "## Against the paper (from the default runs)" "$work/docs/paper-reproduction.md" \
  || fail "--report-only did not rewrite the report"
finish "reproduce.py"
