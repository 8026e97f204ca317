#!/usr/bin/env bash
# knudsen combine on two MD runs of one system with different seeds: the standard errors of the
# combined profile are those of one run over √2 (equal-length independent runs).
source "$(dirname "$0")/common.sh" "$@"
for seed in 1 2; do
  sed -e 's/^equilibrate = .*/equilibrate = 50/' -e 's/^collect = .*/collect = 200/' \
      -e "s/^seed = .*/seed = $seed/" "$source_dir/examples/paper/fig7.toml" > "$work/run$seed.toml"
  "$knudsen" md "$work/run$seed.toml" -o "$work/run$seed.h5" --csv "$work/run$seed.csv" 2> /dev/null \
    || fail "md seed $seed failed"
done
"$knudsen" combine "$work/run1.csv" "$work/run2.h5" -o "$work/both.csv" 2> "$work/err.txt" || fail "combine failed: $(cat "$work/err.txt")"
[ ! -s "$work/err.txt" ] || fail "unexpected warnings: $(cat "$work/err.txt")"
$py - "$work/run1.csv" "$work/run2.csv" "$work/both.csv" <<'PY' || fail "combined standard errors are not those of one run over sqrt(2)"
import sys, statistics
def read(path):
    lines = [l for l in open(path) if l.strip() and not l.startswith("#")]
    names = lines[0].strip().split(",")
    return {n: [float(r.split(",")[i]) for r in lines[1:]] for i, n in enumerate(names)}
a, b, c = (read(p) for p in sys.argv[1:])
for i in range(len(a["x"])):
    assert abs(c["T"][i] - (a["T"][i] + b["T"][i]) / 2) < 1e-12 * c["T"][i]
# sqrt(sa^2 + sb^2)/2 is 1/sqrt(2) of one run's when sa = sb; the runs' own errors scatter by
# ~10% (64 blocks), so the median ratio lies within 0.707 +- 0.1
ratio = statistics.median(c["T_se"][i] / a["T_se"][i] for i in range(len(a["x"])))
assert 0.6 < ratio < 0.82, ratio
PY
"$knudsen" combine "$work/run1.csv" "$work/run1.csv" > /dev/null 2> "$work/err.txt"
grep -q "not independent" "$work/err.txt" || fail "a repeated seed was not flagged"
"$knudsen" layer --input "$work/both.csv" --json > /dev/null || fail "layer cannot read the combined profile"
finish "knudsen combine"
