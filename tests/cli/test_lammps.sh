#!/usr/bin/env bash
# LAMMPS fix ave/chunk files read by every command: the example in examples/profiles/ (a knudsen
# run in LAMMPS's format) gives the same report as the CSV it came from; two blocks are averaged
# with their block-to-block standard error; a --map column the file lacks, or a malformed file,
# is refused by every command with the same message and no output.
source "$(dirname "$0")/common.sh" "$@"
chunk=$source_dir/examples/profiles/fig2-lammps.chunk
csv=$source_dir/examples/profiles/fig2-short.csv
lammps=(--blocks mean --map q=c_q --e 1)

same_json() {  # same_json <a.json> <b.json> <relative tolerance> [absolute, percentage points]
  $py - "$@" <<'PY'
import sys, json
a, b = (json.load(open(p)) for p in sys.argv[1:3])
tol = float(sys.argv[3])
points = float(sys.argv[4]) if len(sys.argv) > 4 else 1e-12
def same(u, v, path):
    if isinstance(u, dict):
        assert set(u) == set(v), (path, set(u) ^ set(v))
        for k in u:
            if k not in ("input", "units"): same(u[k], v[k], path + "/" + k)
    elif isinstance(u, list):
        assert len(u) == len(v), path
        for i, (p, q) in enumerate(zip(u, v)): same(p, q, f"{path}[{i}]")
    elif isinstance(u, float) and isinstance(v, (int, float)):
        in_points = ("percent" in path or "interior_error_uncertainty" in path
                     or "error_model/plateau[" in path)
        floor = points if in_points else 1e-12
        # the change-point detector's numbers sit at a minimum that Brent's method locates to 1e-7
        # of its bracket (compare/src/change_point.cpp): a last-digit change in the input moves
        # them by up to ~1e-6 relative (9e-7 measured on this example), so 1e-5 is allowed there
        fitted = any(s in path for s in ("_model/", "_edge", "_decay_length", "interior_error",
                                         "layer_share"))
        relative = max(tol, 1e-5) if fitted else tol
        assert abs(u - v) <= relative * max(abs(u), abs(v)) + floor, (path, u, v)
    else:
        assert u == v, (path, u, v)
same(a, b, "")
PY
}

# --- the example: the same report as the CSV. With the box given (--L 35, --diameter 1) the bins
# are exact and the numbers agree to rounding (the change-point fit's to its minimiser's tolerance);
# with the box taken from the bins' span, to the 6
# digits LAMMPS prints Coord1 with: a relative 1e-7 in L and d, so 1e-6 allowed, and in the
# percentage error of q_theory (K ∝ 1/d²) 100 × 2e-7 = 2e-5 percentage points, so 1e-4 allowed
"$knudsen" layer --input "$csv" --json > "$work/csv.json" || fail "layer on the CSV"
"$knudsen" layer --input "$chunk" "${lammps[@]}" --L 35 --diameter 1 --json > "$work/chunk.json" \
  || fail "layer on the LAMMPS example"
same_json "$work/chunk.json" "$work/csv.json" 1e-13 || fail "the LAMMPS example's report differs from its CSV's"
"$knudsen" layer --input "$chunk" "${lammps[@]}" --L-over-d 35 --json > "$work/span.json" \
  || fail "layer on the LAMMPS example, box from the bins"
same_json "$work/span.json" "$work/csv.json" 1e-6 1e-4 || fail "with the box from the bins, the report differs"
"$knudsen" layer --input "$chunk" "${lammps[@]}" --L 35 --diameter 1 > "$work/table.txt" || fail "layer table"
"$knudsen" layer --input "$csv" > "$work/csv-table.txt"
grep -q "^units: converted on reading to the paper's" "$work/table.txt" || fail "the table does not state the conversion"
tail -n +3 "$work/table.txt" | cmp -s - "$work/csv-table.txt" || fail "the layer tables differ"
# the reading is stated where the output has a header
"$knudsen" flux --theory jenkins --input "$chunk" "${lammps[@]}" --L 35 --diameter 1 --L-over-d 35 -o "$work/flux.csv" \
  || fail "flux on the LAMMPS example"
grep -q "^# input: .*fig2-lammps.chunk (lammps-chunk, the mean of 2 blocks" "$work/flux.csv" || fail "flux header: input"
grep -q "^# columns: x = Coord1, n = density/number, T = temp, q = c_q" "$work/flux.csv" || fail "flux header: columns"
grep -q "^# the wall-adjacent bins (chunk 1 and 30) left out" "$work/flux.csv" || fail "flux header: wall bins"

# --- two blocks averaged: T and T_se from the file's two blocks, chunk by chunk
$py - "$chunk" "$work/flux.csv" <<'PY' || fail "the two blocks' mean and standard error"
import sys
blocks, block = [], None
for line in open(sys.argv[1]):
    if line.startswith("#"): continue
    f = line.split()
    if len(f) == 3: block = []; blocks.append(block); continue
    block.append(float(f[4]))  # temp
out = [l.strip().split(",") for l in open(sys.argv[2]) if l.strip() and not l.startswith("#")]
names, rows = out[0], out[1:]
assert len(blocks) == 2 and len(rows) == 28, (len(blocks), len(rows))
for i, r in enumerate(rows):  # chunk i + 2: the wall bins 1 and 30 are left out
    a, b = blocks[0][i + 1], blocks[1][i + 1]
    T, T_se = float(r[names.index("T")]), float(r[names.index("T_se")])
    assert abs(T - (a + b) / 2) <= 1e-15 * T, (i, T, a, b)
    assert abs(T_se - abs(a - b) / 2) <= 1e-12 * T_se, (i, T_se, a, b)
PY
# --blocks last: the last block as written; --wall-bins keep: all 30 bins
"$knudsen" flux --theory jenkins --e 1 --L-over-d 35 --input "$chunk" --map q=c_q --wall-bins keep \
  -o "$work/last.csv" || fail "flux --blocks last --wall-bins keep"
rows=$(grep -v '^#' "$work/last.csv" | tail -n +2 | wc -l)
[ "$rows" -eq 30 ] || fail "--wall-bins keep: $rows rows, not 30"
grep -q "T_se" "$work/last.csv" && fail "--blocks last has no standard errors"
# combine reads it as well
"$knudsen" combine "$chunk" "$chunk" --blocks mean --map q=c_q --L 35 --diameter 1 -o "$work/combined.csv" \
  2> /dev/null || fail "combine of LAMMPS files"
same_table "$work/combined.csv" "$csv" nu T q || fail "combine of the LAMMPS example differs from its CSV"
grep -q "^# knudsen combine: columns: x = Coord1" "$work/combined.csv" || fail "combine's header does not say what it read"
"$knudsen" layer --input "$work/combined.csv" --e 1 --L-over-d 35 --json > /dev/null \
  || fail "the combined LAMMPS runs cannot be read back"

# --- refusals: the same message from every command, status 2, no output
refused() {  # refused <fragment> <input> [options...]
  local fragment=$1 input=$2 first="" command message
  shift 2
  for command in flux layer compare combine; do
    rm -rf "$work/out.csv" "$work/out-dir"
    case $command in
      flux) "$knudsen" flux --theory jenkins --e 1 --L-over-d 35 --input "$input" -o "$work/out.csv" "$@" ;;
      layer) "$knudsen" layer --e 1 --L-over-d 35 --input "$input" "$@" > "$work/out.txt" ;;
      compare) "$knudsen" compare --e 1 --L-over-d 35 --input "$input" --no-figures -o "$work/out-dir" "$@" > /dev/null ;;
      combine) "$knudsen" combine "$input" "$input" --L-over-d 35 -o "$work/out.csv" "$@" ;;
    esac 2> "$work/err.txt"
    local status=$?
    [ $status -eq 2 ] || fail "$command: exit status $status for '$fragment'"
    message=$(sed -e "s/^knudsen $command: error: //" "$work/err.txt")
    grep -qF -- "$fragment" <<< "$message" || fail "$command: message was: $message"
    [ -z "$first" ] && first=$message
    [ "$message" = "$first" ] || fail "$command's message differs: $message"
    [ ! -e "$work/out.csv" ] && [ ! -e "$work/out-dir" ] || fail "$command left an output for '$fragment'"
    [ "$command" != layer ] || [ ! -s "$work/out.txt" ] || fail "layer wrote a report for '$fragment'"
  done
}
refused "--map q=c_heat: $chunk has no column 'c_heat'; its columns: Chunk, Coord1, Ncount, density/number, temp, c_q" \
  "$chunk" --map q=c_heat
refused "(did you mean 'c_q'?)" "$chunk" --map q=c_qq
header='# Chunk-averaged data for fix prof and group all\n# Timestep Number-of-chunks Total-count\n'
printf "$header"'# Chunk Coord1 Coord2 Ncount temp\n' > "$work/2d.chunk"
refused "2d.chunk:3: the chunks are bins in two or three dimensions (Coord2)" "$work/2d.chunk"
printf "$header"'# Chunk Coord1 Ncount density/number temp\n10 3 6\n  1 0.5 2 0.1 1\n  2 1.5 2 0.1 1.1\n20 3 6\n' > "$work/short.chunk"
refused "short.chunk:7: the block at line 4 (timestep 10) announces 3 chunks but has 2" "$work/short.chunk"
printf "$header"'# Chunk Coord1 Ncount density/number temp\n10 3 6\n  1 0.5 2 0.1 1\n  2 1.5 2 0 1.1\n  3 2.5 2 0.1 1.2\n' > "$work/empty.chunk"
refused "empty.chunk:6: column 'density/number' (read as nu): nu = 0 is outside (0, 0.64]" "$work/empty.chunk" --wall-bins keep --diameter 1

finish "lammps-chunk"
