#!/usr/bin/env bash
# knudsen combine on two MD runs of one system with different seeds: the standard errors of the
# combined profile are those of one run over √2 (equal-length independent runs), times the
# scatter check's factor where the runs scatter more than their errors say.
source "$(dirname "$0")/common.sh" "$@"
for seed in 1 2; do
  sed -e 's/^equilibrate = .*/equilibrate = 50/' -e 's/^collect = .*/collect = 1000/' \
      -e "s/^seed = .*/seed = $seed/" "$source_dir/examples/paper/fig7.toml" > "$work/run$seed.toml"
  "$knudsen" md "$work/run$seed.toml" -o "$work/run$seed.h5" --csv "$work/run$seed.csv" 2> /dev/null \
    || fail "md seed $seed failed"
done
"$knudsen" combine "$work/run1.csv" "$work/run2.h5" -o "$work/both.csv" 2> "$work/err.txt" || fail "combine failed: $(cat "$work/err.txt")"
# the only warnings allowed are those of the scatter check, which may scale an _se up (below)
! grep -v "the runs scatter" "$work/err.txt" | grep -q . || fail "unexpected warnings: $(cat "$work/err.txt")"
cat > "$work/read.py" <<'PY'
import re
def read(path):
    lines = [l for l in open(path) if l.strip() and not l.startswith("#")]
    names = lines[0].strip().split(",")
    return {n: [float(r.split(",")[i]) for r in lines[1:]] for i, n in enumerate(names)}
def factors(path):
    """The scatter check's factor for each quantity (1 when not scaled), from the header."""
    out = {}
    for l in open(path):
        m = re.match(r"# knudsen combine: (\w+): R = ([0-9.]+) .*: \w+_se (not scaled|multiplied by ([0-9.]+))", l)
        if m: out[m[1]] = float(m[4]) if m[4] else 1.0
    return out
PY
$py - "$work/run1.csv" "$work/run2.csv" "$work/both.csv" <<'PY' || fail "combined standard errors are not those of one run over sqrt(2) (times the scatter check's factor)"
import sys, statistics
sys.path.insert(0, sys.argv[3].rsplit("/", 1)[0]); from read import read, factors
a, b, c = (read(p) for p in sys.argv[1:])
f = factors(sys.argv[3])
assert set(f) == {"nu", "T", "q", "q_kin", "q_coll", "gamma"}, f  # every quantity with an _se checked
for i in range(len(a["x"])):
    assert abs(c["T"][i] - (a["T"][i] + b["T"][i]) / 2) < 1e-12 * c["T"][i]
    for q in f:
        se = f[q] * ((a[q + "_se"][i] ** 2 + b[q + "_se"][i] ** 2) ** 0.5) / 2
        assert abs(c[q + "_se"][i] - se) <= 1e-3 * se, (q, i)  # the header's factor: 3 decimals
# sqrt(sa^2 + sb^2)/2 is 1/sqrt(2) of one run's when sa = sb; the runs' own errors scatter by
# ~9% (the model of the blocks sees 63 degrees of freedom above its finest scale of 16 collisions
# per particle in a run of 1,000), so the median ratio lies within 0.707 +- 0.1
ratio = statistics.median(c["T_se"][i] / f["T"] / a["T_se"][i] for i in range(len(a["x"])))
assert 0.6 < ratio < 0.82, ratio
PY
# a run whose T is moved by 3 of its standard errors everywhere scatters far beyond them
# (E[R^2] = 1 + 3^2/2 with equal errors, R = 2.3; the limit for T's effective dof, ~5-10 of 28
# here, is R = 1.3-1.4): T_se is scaled, with a warning, and nothing else is
$py - "$work/run2.csv" "$work/shifted.csv" <<'PY' || fail "cannot write the shifted run"
import sys
lines = open(sys.argv[1]).read().splitlines()
names = next(l for l in lines if not l.startswith("#")).split(",")
T, T_se = names.index("T"), names.index("T_se")
with open(sys.argv[2], "w") as out:
    for l in lines:
        if not l.startswith("#") and l != ",".join(names):
            v = l.split(","); v[T] = repr(float(v[T]) + 3 * float(v[T_se])); l = ",".join(v)
        out.write(l + "\n")
PY
"$knudsen" combine "$work/run1.csv" "$work/shifted.csv" -o "$work/shifted-both.csv" 2> "$work/err.txt" \
  || fail "combine of the shifted run failed: $(cat "$work/err.txt")"
grep -q "warning: T: the runs scatter [0-9.]* times more than their standard errors say" "$work/err.txt" \
  || fail "the shifted T was not flagged: $(cat "$work/err.txt")"
grep -q "^# knudsen combine: T: R = [0-9.]* +- [0-9.]* (chi2 = .*, dof = 28, effective dof = [0-9.]*; .*): T_se multiplied by" "$work/shifted-both.csv" \
  || fail "the header does not record T's scaling"
# md says what each profile's correlated strips are worth together (in the CSV and the run file),
# and the check counts its degrees of freedom with it: q's strips move nearly as one
grep -q "^# independent strips of 28 (.*): nu = [0-9.]*, T = [0-9.]*, q = [0-9.]*" "$work/run1.csv" \
  || fail "md's CSV does not say what its strips are worth together"
grep -q "^# independent strips of 28 (the mean of the runs'" "$work/both.csv" \
  || fail "the combined profile (of a CSV and a run file) lost the independent strips line"
$py - "$work/both.csv" <<'PY' || fail "q's effective dof is not below T's and nu's"
import re, sys
eff = {m[1]: float(m[2]) for m in (re.match(r"# knudsen combine: (\w+): .*effective dof = ([0-9.e+]+);", l)
                                   for l in open(sys.argv[1])) if m}
assert {"nu", "T", "q"} <= set(eff), eff
assert 1 <= eff["q"] < min(eff["nu"], eff["T"]) and max(eff.values()) <= 28, eff
PY
$py - "$work/both.csv" "$work/shifted-both.csv" <<'PY' || fail "the shifted T's _se is not the unshifted one times R"
import sys
sys.path.insert(0, sys.argv[1].rsplit("/", 1)[0]); from read import read, factors
c, s = read(sys.argv[1]), read(sys.argv[2])
f, g = factors(sys.argv[1]), factors(sys.argv[2])
for i in range(len(c["x"])):
    expected = c["T_se"][i] / f["T"] * g["T"]
    assert abs(s["T_se"][i] - expected) <= 1e-3 * expected, i
    assert s["nu_se"][i] == c["nu_se"][i]
PY
"$knudsen" combine "$work/run1.csv" "$work/run1.csv" > /dev/null 2> "$work/err.txt"
grep -q "not independent" "$work/err.txt" || fail "a repeated seed was not flagged"
"$knudsen" layer --input "$work/both.csv" --json > /dev/null || fail "layer cannot read the combined profile"
finish "knudsen combine"
