#!/usr/bin/env bash
# End-to-end checks of `knudsen md`: a run's files, bad scenes named by key, and a run killed
# (kill -9) or stopped (SIGTERM) and resumed that ends bit-identical to an uninterrupted run.
set -u
knudsen=$(realpath "$1")
work=$(mktemp -d)
trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
cd "$work"

cat > small.toml <<'TOML'
[system]
L_over_d = [20.0, 10.0, 10.0]
nu_bar = 0.1
e = 0.95
seed = 3
[walls]
x_low  = { type = "thermal", T = 1.0 }
x_high = { type = "thermal", T = 2.0 }
[run]
equilibrate = 50
collect = 200
[measure]
strips = 17
quantities = ["nu", "T", "q", "gamma", "Z"]
series_every = 25
blocks = 16
TOML

# --- happy path: every file, the CSV header, the summary's keys, knudsen flux reads the CSV
"$knudsen" md small.toml -o run.h5 --csv p.csv --summary s.json --series t.csv 2> log.txt || fail "md on small.toml failed: $(cat log.txt)"
for f in run.h5 p.csv s.json t.csv; do [ -s "$f" ] || fail "$f not written"; done
[ ! -e run.h5.checkpoint ] || fail "checkpoint left behind after a finished run"
header=$(grep -v '^#' p.csv | head -1)
[ "$header" = "x,nu,T,q,q_kin,q_coll,gamma,nu_se,T_se,q_se,q_kin_se,q_coll_se,gamma_se" ] || fail "profiles header is '$header'"
rows=$(grep -v '^#' p.csv | tail -n +2 | wc -l)
[ "$rows" -eq 15 ] || fail "expected 15 reported strips (17 minus the 2 at the walls), got $rows"
[ "$(grep -v '^#' t.csv | head -1)" = "collisions_per_particle,time,T,Z,x_cm,energy_lost" ] || fail "series header"
for key in N collisions collisions_per_particle wall_seconds collisions_per_second T_mean Z Z_se \
           collision_rate collision_rate_se energy_drift_rel warnings; do
  grep -q "\"$key\":" s.json || fail "summary lacks '$key'"
done
grep -q "collisions/s" log.txt || fail "no summary line on a non-terminal stderr"
"$knudsen" flux --theory garzo-dufty --e 0.95 --L-over-d 20 --input p.csv -o f.csv || fail "knudsen flux cannot read md's CSV"

# --- bad scenes: exit status 2, a message naming the key, no output file
expect_error() {  # expect_error <message fragment> <sed expression on small.toml>
  sed "$2" small.toml > bad.toml
  rm -f bad.h5
  "$knudsen" md bad.toml -o bad.h5 2> err.txt
  local status=$?
  [ $status -eq 2 ] || fail "exit status $status (not 2) for '$1'"
  grep -qF -- "$1" err.txt || fail "message for '$1' was: $(cat err.txt)"
  [ ! -e bad.h5 ] || fail "output written for '$1'"
}
expect_error "bad.toml:3: system.nu_bra: unknown key" 's/^nu_bar/nu_bra/'
expect_error "did you mean 'nu_bar'" 's/^nu_bar/nu_bra/'
expect_error "system.nu_bar: 3629 particles do not fit" 's/^nu_bar = 0.1/nu_bar = 0.95/'
expect_error "system.e: e (coefficient of restitution) must be in (0, 1], got 1.2" 's/^e = 0.95/e = 1.2/'
expect_error "walls.x_low.T: temperature must be positive, got -1" 's/T = 1.0 }/T = -1.0 }/'
expect_error "system.L_over_d[2]: the box must be at least 2 d long, got 1.5" 's/10.0, 10.0\]/10.0, 1.5]/'
expect_error "measure.quantities: unknown quantity 'rho'" 's/"nu", "T"/"rho", "T"/'
expect_error "walls.x_high.type: unknown wall type 'hot'" 's/x_high = { type = "thermal"/x_high = { type = "hot"/'
expect_error "walls.x_low.U: the plate's speed into the gas must be finite and >= 0, got -1" 's/x_low  = { type = "thermal", T = 1.0 }/x_low = { type = "sawtooth", U = -1.0 }/'
# gravity needs walls: the same scene without its [walls] table (periodic in x) is refused
expect_error "bad.toml:6: system.gravity: gravity along x needs walls" 's/^seed = 3/seed = 3\ngravity = -0.1/; /^\[walls\]/,/^x_high/d'
"$knudsen" md small.toml -o none.h5 --resume 2> err.txt
[ $? -eq 2 ] && grep -q "no checkpoint 'none.h5.checkpoint'" err.txt || fail "--resume without a checkpoint: $(cat err.txt)"

# --- kill -9 and resume: bit-identical to the uninterrupted run
cat > long.toml <<'TOML'
[system]
L_over_d = [25.0, 12.0, 12.0]
nu_bar = 0.08
e = 0.98
seed = 5
[walls]
x_low  = { type = "thermal", T = 1.0 }
x_high = { type = "thermal", T = 3.0 }
[run]
equilibrate = 200
collect = 5000
[measure]
strips = 20
series_every = 100
blocks = 32
TOML
"$knudsen" md long.toml -o ref.h5 --csv ref.csv --series ref-t.csv 2> /dev/null || fail "reference run failed"

wait_for_checkpoint() {  # a checkpoint written (and one more interval passed) while the run goes on
  for _ in $(seq 1 400); do
    [ -s "$1" ] && { sleep 0.3; return 0; }
    sleep 0.025
  done
  return 1
}
"$knudsen" md long.toml -o killed.h5 --csv killed.csv --series killed-t.csv --checkpoint 0.2 2> /dev/null &
pid=$!
wait_for_checkpoint killed.h5.checkpoint || fail "no checkpoint appeared"
kill -9 $pid 2> /dev/null
wait $pid 2> /dev/null
if [ -e killed.csv ]; then
  echo "note: the run finished before it could be killed; the resume check is vacuous"
else
  "$knudsen" md long.toml -o killed.h5 --csv killed.csv --series killed-t.csv --resume 2> log.txt || fail "resume after kill -9 failed: $(cat log.txt)"
  cmp -s ref.csv killed.csv || fail "profiles after kill -9 and --resume differ from the uninterrupted run"
  cmp -s ref-t.csv killed-t.csv || fail "series after kill -9 and --resume differ from the uninterrupted run"
fi

# --- SIGTERM: a checkpoint is written at once, exit status 143, and resume continues
"$knudsen" md long.toml -o stopped.h5 --csv stopped.csv --series stopped-t.csv --checkpoint 0 2> err.txt &
pid=$!
sleep 1
kill -TERM $pid
wait $pid
status=$?
if [ -e stopped.csv ]; then
  echo "note: the run finished before SIGTERM; the stop check is vacuous"
else
  [ $status -eq 143 ] || fail "exit status $status after SIGTERM (expected 143)"
  grep -q "continue with --resume" err.txt || fail "no resume hint after SIGTERM: $(cat err.txt)"
  "$knudsen" md long.toml -o stopped.h5 --csv stopped.csv --series stopped-t.csv --resume 2> /dev/null || fail "resume after SIGTERM failed"
  cmp -s ref.csv stopped.csv || fail "profiles after SIGTERM and --resume differ from the uninterrupted run"
  cmp -s ref-t.csv stopped-t.csv || fail "series after SIGTERM and --resume differ"
fi

if [ $failures -ne 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all knudsen md checks passed"
