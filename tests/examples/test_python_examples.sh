#!/usr/bin/env bash
# examples/python/*.py end to end: each runs, prints what it should and writes a PNG, and
# docs/python.md shows the worked example as the file is; README's three lines of `import knudsen`
# and docs/python.md's first example run as they stand.
# Arguments: the Python, the build's python/ directory, the source directory.
set -euo pipefail
python=$1 package=$2 source_dir=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
export PYTHONPATH=$package
"$python" "$source_dir/examples/python/worked_example.py" "$work" > "$work/worked.txt" \
  || fail "worked_example.py: $(cat "$work/worked.txt")"
grep -q "^BVP: .* mesh nodes" "$work/worked.txt" || fail "worked_example.py: $(cat "$work/worked.txt")"
grep -q "^MD: N = 4094, 600 collisions per particle" "$work/worked.txt" || fail "no MD line"
grep -q "^layers (2.5 lambda_wall rule)" "$work/worked.txt" || fail "no layer line"
"$python" "$source_dir/examples/python/parameter_map.py" "$work" 10 > "$work/map.txt" \
  || fail "parameter_map.py: $(cat "$work/map.txt")"
grep -q "^map of 10 x 10 points in .* 0 failed" "$work/map.txt" || fail "map: $(cat "$work/map.txt")"
for png in worked_example.png parameter_map.png; do
  head -c 8 "$work/$png" | od -An -c | grep -q "P   N   G" || fail "$png is not a PNG"
done
"$python" - "$source_dir" <<'PY' || fail "docs/python.md does not show examples/python/worked_example.py as it is"
import pathlib, sys
root = pathlib.Path(sys.argv[1])
code = (root / "examples/python/worked_example.py").read_text()
assert "```python\n" + code + "```" in (root / "docs/python.md").read_text()
PY
# README's three lines (its "From Python" section) and docs/python.md's "At a glance" run as they are
"$python" - "$source_dir" <<'PY' || fail "README's or docs/python.md's first Python lines"
import contextlib, io, pathlib, re, sys
root = pathlib.Path(sys.argv[1])
def block(doc, heading):
    text = (root / doc).read_text()
    return re.search(r"```python\n(.*?)```", text[text.index(heading):], re.S).group(1)
readme = block("README.md", "### From Python")
assert readme.count("\n") == 3 and readme.startswith("import knudsen\n"), readme
out = io.StringIO()
with contextlib.redirect_stdout(out):
    exec(readme, {})
T, error = map(float, out.getvalue().split())
assert 0 < T < 1 and 0 < error <= 1e-6, out.getvalue()  # Fig. 8a: colder than the walls inside
exec(block("docs/python.md", "## At a glance"), {})
PY
echo "python examples passed"
