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

# --- the full-domain BVP with temperature-jump walls and --fit-jump. A profile cut from a jump
# BVP's own solution (Jenkins, e = 1, T_H/T_C = 2, C = 1.3 at both walls) on the centres' domain
# [d/2, L - d/2] (L'/d = 34, nu_bar' = nu_bar 35/34), whose header says what a knudsen md CSV
# says (N = 4094 spheres in 35^3 d^3: nu_bar = 0.0500003; thermal walls at T = 1 and 2): the
# strip centres x = (k + 1/2)/30 are x' = (35k + 5/2)/1020 = m/2040 with m = 70k + 5.
nu_prime=$($py -c "import math; print(4094 * math.pi / 6 / 35**3 * 35 / 34)")
"$knudsen" bvp --theory jenkins --nu-bar "$nu_prime" --e 1 --ratio 2 --L-over-d 34 --wall temperature-jump \
  --jump-coefficient 1.3 --points 2041 --tol 1e-10 --order 8 -o "$work/jump-bvp.csv" 2> /dev/null || fail "jump bvp failed"
{
  echo "# knudsen md test.toml: N = 4094, nu_bar = 0.05, e = 1, L/d = [35, 35, 35], seed = 1, walls: x = 0 thermal (T = 1), x = L_x thermal (T = 2)"
  echo "# units: m = 1, lengths in L_x (x from 0 to 1, d = 0.028571429), temperatures in T_unit = 1 (the x = 0 wall's T if it has one, otherwise the initial T)"
  echo "x,nu,T,nu_se,T_se"
  grep -v '^#' "$work/jump-bvp.csv" | tail -n +2 | awk -F, '
    { m = NR - 1; if (m >= 75 && m <= 1965 && (m - 5) % 70 == 0) { k = (m - 5) / 70; printf "%.17g,%.17g,%.17g,%.17g,%.17g\n", (k + 0.5) / 30, $3, $2, 1e-3 * $3, 1e-3 * $2 } }'
} > "$work/jump-profile.csv"
[ "$(grep -v '^#' "$work/jump-profile.csv" | tail -n +2 | wc -l)" -eq 28 ] || fail "the jump profile has not 28 rows"
"$knudsen" compare --input "$work/jump-profile.csv" --theory jenkins --fit-jump -o "$work/jump-report" \
  > "$work/jump-stdout.txt" 2>&1 || fail "compare --fit-jump failed: $(cat "$work/jump-stdout.txt")"
for f in bvp_jump_jenkins.csv bvp_jump_fitted_jenkins.csv bvp.png; do
  [ -s "$work/jump-report/$f" ] || fail "the jump report lacks $f"
done
grep -q "jump fit (jenkins): C = 1.3 " "$work/jump-stdout.txt" || fail "no fit on stdout: $(cat "$work/jump-stdout.txt")"
$py - "$work/jump-report/summary.json" "$work/jump-report/profiles.csv" <<'PY' || fail "the full-domain jump BVP or the fit is wrong"
import json, math, sys
s = json.load(open(sys.argv[1]))
f = s["full_domain"]
assert abs(f["x_begin"] - 0.5 / 35) < 1e-12 and abs(f["L_over_d"] - 34) < 1e-12, f
assert abs(f["nu_bar"] - 4094 * math.pi / 6 / 35**3 * 35 / 34) < 1e-12 and f["T_hot"] == 2, f
assert s["interior"]["multiple"] == 2.5 and s["interior"]["points"] > 10, s["interior"]
r = s["results"]["jenkins"]
fit = r["jump_fit"]
# the profile is the model's own at C = 1.3 (to the BVP's 1e-10): the fit returns it, chi2 ~ 0
assert abs(fit["C"] - 1.3) < 1e-5 and 0 < fit["C_se"] < 0.1, fit
assert abs(fit["C_cold"] - 1.3) < 1e-4 and abs(fit["C_hot"] - 1.3) < 1e-4, fit
assert fit["chi2_per_dof"] < 1e-6, fit
fitted = r["bvp_jump"]["fitted"]
assert fitted["parameters"]["wall"] == "temperature-jump", fitted["parameters"]
for q in ("nu", "T"):
    m = fitted["mismatch"][q]["all"]
    assert m["points"] == 28 and m["rms_in_se"] < 1e-3, (q, m)
assert abs(fitted["walls"]["cold"]["C"] - 1.3) < 1e-5, fitted["walls"]
# kinetic theory's C is 1.50404/g0(nu at the wall): 1.27 at the denser cold wall, 1.35 at the hot
kinetic = r["bvp_jump"]["kinetic"]
walls = kinetic["walls"]
assert 1.2 < walls["cold"]["C"] < walls["hot"]["C"] < 1.5, walls
assert kinetic["mismatch"]["T"]["interior"]["rms_in_se"] > 1, kinetic["mismatch"]
# and the reduced-domain no-slip BVP reproduces it too: the restriction of a solution to the
# reported points is a solution of the reduced problem, whatever the walls did (the jump matters
# only for a BVP given the walls' own temperatures)
assert r["bvp"]["mismatch"]["T"]["interior"]["rms_in_se"] < 0.05, r["bvp"]["mismatch"]
header = open(sys.argv[2]).read().split("\n")
columns = [l for l in header if l and not l.startswith("#")][0].split(",")
for c in ("interior", "nu_bvp_jump_jenkins", "T_bvp_jump_jenkins", "T_bvp_jump_fitted_jenkins",
          "T_error_percent_jump_jenkins", "nu_error_percent_jump_fitted_jenkins"):
    assert c in columns, (c, columns)
PY
# --- the figures draw what the summary says: its title, a panel letter on every panel, a legend
# for every line (each (l/lambda)_wall line, the BVP lines as BVP solutions), and in (d) the edges
# with their 95% intervals (an open end dotted to the largest edge tried, 0.5), the plateau band
# and the masked points as crosses with a note. Edges, intervals and masked points are planted in
# a copy of the first report's summary (its profile, cut from a BVP, has none).
cp -r "$work/report" "$work/figures"
$py - "$source_dir/compare" "$work/figures" "$work/jump-report" <<'PY' || fail "the figures do not show what the summary says"
import json, os, sys
sys.path.insert(0, sys.argv[1])
import plot_report
figures = {}
plot_report.save = lambda fig, path: figures.__setitem__((os.path.dirname(path), os.path.basename(path)), fig)
report, jump_report = sys.argv[2], sys.argv[3]
path = os.path.join(report, "summary.json")
s = json.load(open(path))
s["title"] = "Fig. T: a test"
layers = s["results"]["garzo-dufty"]["layers"]
cold, hot = layers["walls"]["cold"], layers["walls"]["hot"]
cold.update(error_edge=0.2, error_edge_interval=[0.15, 0.28])
hot.update(error_edge=0.25, error_edge_interval=[0.2, None])
cold.update(dTdx_edge=None, dTdx_edge_interval=None, dTdx_edge_p_value=0.5)
layers["error_model"] = dict(plateau=[0.1, 0.0], plateau_covariance=[[0.01, 0.0], [0.0, 0.01]])
x = plot_report.read_csv(os.path.join(report, "profiles.csv"))["x"]
layers["error_masked_x"] = [x[10], x[11]]
json.dump(s, open(path, "w"))
plot_report.main(report)
plot_report.main(jump_report)
rules = [f"$(\\ell/\\lambda)_{{wall}}$ = {v} from the {w} wall" for v in ("2.5", "5.0") for w in ("cold", "hot")]

fig = figures[(report, "profiles.png")]
assert fig._suptitle.get_text() == "Fig. T: a test", fig._suptitle.get_text()
a, b, c, d = fig.axes[:4]
assert [ax.get_title(loc="left") for ax in (a, b, c, d)] == ["(a)", "(b)", "(c)", "(d)"]
labels = [t.get_text() for t in fig.legends[0].get_texts()]
for label in rules + ["detected edge, its 95% interval (grey: of dT/dx; dotted: open)",
                      "interior plateau (fitted), its 95% band", "masked: |q| too small for a percentage"]:
    assert label in labels, (label, labels)
assert any(l.startswith("(d) Garzó & Dufty (1999): its $q_x$") for l in labels), labels
assert [t.get_text() for t in a.get_legend().get_texts()][0] == "Garzó & Dufty (1999): BVP solution"
lines = [list(map(float, l.get_xdata())) for l in d.get_lines()]
assert [0.15, 0.28] in lines, lines  # the cold edge's interval
assert [0.8, 0.75] in lines and [0.75, 0.5] in lines, lines  # the hot one's, open towards 0.5
crosses = [l for l in d.get_lines() if l.get_marker() in ("x", "^", "v") and l.get_linestyle() == "None"]
assert sorted(float(l.get_xdata()[0]) for l in crosses) == sorted([x[10], x[11]]), crosses
assert d.collections, "no plateau band"
assert any("masked" in t.get_text() for t in fig.texts), [t.get_text() for t in fig.texts]
assert any(t.get_text() == "no layer (p = 0.5)" for t in c.texts), [t.get_text() for t in c.texts]

fig = figures[(jump_report, "bvp.png")]
assert [ax.get_title(loc="left") for ax in fig.axes[:2]] == ["(a)", "(b)"]
labels = [t.get_text() for t in fig.legends[0].get_texts()]
for label in rules:
    assert label in labels, (label, labels)
theory = [l for l in labels if l.startswith("Jenkins")]
assert len(theory) == 3 and all(": BVP solution, " in l for l in theory), labels
assert any("temperature-jump walls, fitted C = " in l for l in theory), labels
PY

# without the walls in the header: no full-domain BVP (said so), and --fit-jump is refused
"$knudsen" compare --input "$work/profile.csv" --theory jenkins --e 0.9 --L-over-d 35 > "$work/nowalls.txt" 2>&1 \
  || fail "compare without walls failed"
grep -q "full-domain BVP with temperature-jump walls: not solved" "$work/nowalls.txt" || fail "no note on the missing walls"
"$knudsen" compare --input "$work/profile.csv" --theory jenkins --e 0.9 --L-over-d 35 --fit-jump -o "$work/nofit" > /dev/null 2> "$work/err.txt"
[ $? -eq 2 ] || fail "--fit-jump without walls: exit status not 2"
grep -q -- "--fit-jump: .* does not say that both walls are thermal" "$work/err.txt" || fail "--fit-jump message: $(cat "$work/err.txt")"
[ ! -e "$work/nofit" ] || fail "a refused --fit-jump left a directory"
"$knudsen" compare --input "$work/jump-profile.csv" --theory jenkins --interior 0 > /dev/null 2> "$work/err.txt"
grep -q -- "--interior must be positive" "$work/err.txt" || fail "--interior message: $(cat "$work/err.txt")"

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
