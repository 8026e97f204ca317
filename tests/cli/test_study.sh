#!/usr/bin/env bash
# knudsen study: a 2 x 2 grid with 2 replicas a point. The table is the same alone and on 2 and 3
# MPI ranks (apart from the timing column); a point's profile is knudsen combine of its replicas and
# its report knudsen compare's; a run whose rank is killed, run again, completes the same table
# without redoing a finished replica; bad study files are refused before any MD starts, naming
# the key. Usage: test_study.sh knudsen source_dir with_mpi(ON|OFF)
source "$(dirname "$0")/common.sh" "$@"
knudsen=$(realpath "$knudsen")
with_mpi=${3:-OFF}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # CI runs as root
cd "$work"
trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT

cat > base.toml <<'TOML'
[system]
L_over_d = [14.0, 7.0, 7.0]
nu_bar = 0.1
e = 1.0
seed = 1
[walls]
x_low  = { type = "thermal", T = 1.0 }
x_high = { type = "thermal", T = 2.0 }
[run]
equilibrate = 50
collect = 400
[measure]
strips = 12
quantities = ["nu", "T", "q", "gamma"]
blocks = 8
TOML
cat > study.toml <<'TOML'
[study]
scene = "base.toml"
replicas = 2
analyses = ["layer", "compare", "bvp"]
[axes]
nu_bar = [0.05, 0.1]
e = "0.95:1.0:2"
TOML
# the table without its comments and its timing column
table() {
  $py - "$1" <<'PY'
import csv, sys
rows = list(csv.reader(l for l in open(sys.argv[1]) if not l.startswith("#")))
skip = rows[0].index("wall_seconds")
for r in rows:
    print(",".join(c for k, c in enumerate(r) if k != skip))
PY
}

# --- alone, with the figures
"$knudsen" study study.toml -o one 2> log.txt || fail "study failed: $(cat log.txt)"
for f in study.csv study.json layer-map.png layer-edges.png interior-error-map.png interior-error.png bvp-mismatch.png; do
  [ -s "one/$f" ] || fail "one/$f not written"
done
[ "$(ls one/points | wc -l)" = 4 ] || fail "points: $(ls one/points)"
p=one/points/p003_nu_bar0.1_e1
for f in scene.toml replica-000.h5 replica-001.h5 profiles.csv analysis.json report/summary.json report/profiles.png report/bvp.png; do
  [ -e "$p/$f" ] || fail "$p/$f not written"
done
ls one/points/*/*.checkpoint > /dev/null 2>&1 && fail "checkpoints left behind"
grep -q '"system.seed" = 2' <("$py" -c "import h5py; print(h5py.File('$p/replica-001.h5')['scene'][()].decode())") \
  || fail "replica 1 of a point does not run seed + 1"
"$knudsen" combine "$p/replica-000.h5" "$p/replica-001.h5" -o combined.csv 2> /dev/null
cmp -s combined.csv "$p/profiles.csv" || fail "a point's profiles.csv is not knudsen combine of its replicas"
"$knudsen" compare --input "$p/profiles.csv" -o compare-again --no-figures > /dev/null 2>&1
$py - compare-again/summary.json "$p/report/summary.json" <<'PY' || fail "a point's report is not knudsen compare's"
import json, sys
def strip(j):  # the input's path (and the title made from it) and the solve's time differ
    if isinstance(j, dict):
        return {k: strip(v) for k, v in j.items() if k not in ("input", "title", "solve_seconds")}
    return [strip(v) for v in j] if isinstance(j, list) else j
a, b = (strip(json.load(open(f))) for f in sys.argv[1:])
assert a == b
PY
$py - one/study.csv one/study.json <<'PY' || fail "study.csv / study.json"
import csv, json, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#")))
assert [r["point"] for r in rows] == ["p000_nu_bar0.05_e0.95", "p001_nu_bar0.05_e1", "p002_nu_bar0.1_e0.95", "p003_nu_bar0.1_e1"]
for r in rows:
    for key in ("nu_bar", "e", "Kn", "N", "collisions", "wall_seconds", "rule_2_5_cold",
                "layer_edge_lambda_hot_jenkins", "layer_p_cold_jenkins", "layer_decay_lambda_hot_jenkins",
                "interior_error_percent_garzo-dufty_se",
                "bvp_T_rms_error_percent_jenkins"):
        assert key in r, key
    # Kn = 1/(6 nu_bar L/d) with the scene's nu_bar (from N) and L/d = 14
    nu = int(r["N"]) * 3.141592653589793 / 6 / (14 * 7 * 7)
    assert abs(float(r["Kn"]) - 1 / (6 * nu * 14)) < 1e-12
    assert float(r["bvp_T_rms_error_percent_jenkins"]) >= 0
s = json.load(open(sys.argv[2]))
assert s["replicas"] == 2 and s["axes"] == {"nu_bar": [0.05, 0.1], "e": [0.95, 1.0]}
assert len(s["points"]) == 4 and s["timing_columns"] == ["wall_seconds"]
assert "jenkins" in s["points"][0]["layers"] and "walls" in s["points"][0]["layers"]["jenkins"]
PY
table one/study.csv > one.txt
# a rerun finds everything finished and writes the same table
"$knudsen" study study.toml -o one --no-figures 2> log.txt || fail "rerun failed"
grep -q "16 of 16 tasks finished before\|12 of 12 tasks finished before" log.txt || fail "the rerun redid tasks: $(cat log.txt)"
table one/study.csv | cmp -s - one.txt || fail "the rerun's table differs"

# --- bad study files: exit status 2, the key named, no MD run (no directory made)
expect_error() {  # expect_error <message fragment> <sed expression on study.toml>
  sed "$2" study.toml > bad.toml
  rm -rf bad
  "$knudsen" study bad.toml -o bad 2> err.txt
  local status=$?
  [ $status -eq 2 ] || fail "exit status $status (not 2) for '$1'"
  grep -qF -- "$1" err.txt || fail "message for '$1' was: $(cat err.txt)"
  [ ! -e bad ] || fail "the directory was made for '$1'"
}
expect_error "bad.toml:6: axes.nu: unknown key 'nu'" 's/^nu_bar = /nu = /'
expect_error "bad.toml:7: axes.e: an empty list" 's/^e = .*/e = []/'
expect_error "bad.toml:6: axes.nu_bar (nu_bar = 0.9, e = 0.95, point 2): not a valid scene" 's/^nu_bar = .*/nu_bar = [0.05, 0.9]/'
expect_error "particles do not fit" 's/^nu_bar = .*/nu_bar = [0.05, 0.9]/'
expect_error "bad.toml:7: axes.e (nu_bar = 0.05, e = 1.5, point 1): not a valid scene" 's/^e = .*/e = [0.95, 1.5]/'
expect_error "bad.toml:7: axes.e: '1:0.9' does not read FROM:TO:COUNT" 's/^e = .*/e = "1:0.9"/'
expect_error "bad.toml:4: study.analyses: unknown study.analyses 'bvpp'" 's/"bvp"\]/"bvpp"]/'
expect_error "bad.toml:3: study.replicas: a whole number" 's/^replicas = 2/replicas = 0/'
expect_error "bad.toml:2: study.scene: cannot open scene" 's/base.toml/nothere.toml/'
expect_error "bad.toml:4: study.edge_method: change-point or threshold" 's/^replicas = 2/replicas = 2\nedge_method = "cp"/'
expect_error "bad.toml:5: study.threshold: belongs to edge_method = \"threshold\"" 's/^replicas = 2/replicas = 2\nedge_method = "change-point"\nthreshold = 3/'
expect_error "bad.toml:5: axis: unknown key 'axis'" 's/^\[axes\]/[axis]/'
# a point's scene other than the one the directory holds: refused, nothing run
sed 's/^e = .*/e = [0.95, 0.99]/' study.toml > other.toml
"$knudsen" study other.toml -o one 2> err.txt
[ $? -eq 2 ] && grep -q "holds the results of another study" err.txt || fail "another study in the same directory: $(cat err.txt)"

if [ "$with_mpi" != ON ] || ! command -v mpirun > /dev/null; then
  echo "note: knudsen built without MPI or no mpirun: the MPI checks are skipped"
  finish "knudsen study (one process)"
fi

# --- the same table on 2 and 3 ranks
for ranks in 2 3; do
  mpirun --oversubscribe -n $ranks "$knudsen" study study.toml -o ranks$ranks --no-figures 2> log.txt \
    || fail "study on $ranks ranks failed: $(cat log.txt)"
  table ranks$ranks/study.csv | cmp -s - one.txt || fail "the table on $ranks ranks differs from one process's"
done
mpirun --oversubscribe -n 2 "$knudsen" study bad.toml -o bad 2> err.txt
[ $? -ne 0 ] && [ "$(grep -c "unknown key 'axis'" err.txt)" = 1 ] || fail "a bad study file on 2 ranks: $(cat err.txt)"

# --- rank 1 killed (kill -9) while replicas run; the command run again completes the same table
# and keeps the replicas that were finished
sed 's/^replicas = 2/replicas = 2\ncollect = 3000/' study.toml > long.toml
"$knudsen" study long.toml -o ref --no-figures 2> /dev/null || fail "reference study failed"
mpirun --oversubscribe -n 2 "$knudsen" study long.toml -o killed --no-figures --checkpoint 0.2 2> killed-err.txt &
launcher=$!
for _ in $(seq 1 400); do
  [ "$(ls killed/points/*/replica-*.h5 2> /dev/null | wc -l)" -ge 2 ] && break
  sleep 0.025
done
for pid in $(pgrep -P $launcher); do
  tr '\0' '\n' < /proc/$pid/environ 2> /dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=1' && kill -9 $pid
done
wait $launcher
status=$?
if [ -e killed/study.csv ]; then
  echo "note: the study finished before rank 1 could be killed; the resume check is vacuous"
else
  [ $status -ne 0 ] || fail "the study went on with a killed rank"
  ls -l --time-style=full-iso killed/points/*/replica-*.h5 > kept.txt
  mpirun --oversubscribe -n 2 "$knudsen" study long.toml -o killed --no-figures 2> log.txt || fail "the rerun failed: $(cat log.txt)"
  grep -q "[1-9][0-9]* of 12 tasks finished before" log.txt || fail "the rerun found nothing finished: $(cat log.txt)"
  while read -r line; do
    file=${line##* }
    [ "$(ls -l --time-style=full-iso "$file")" = "$line" ] || fail "$file was written again"
  done < kept.txt
  cmp -s <(table ref/study.csv) <(table killed/study.csv) || fail "the completed table differs from the uninterrupted one"
fi
finish "knudsen study"
