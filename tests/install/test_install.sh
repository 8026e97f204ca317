#!/usr/bin/env bash
# `cmake --install` to a prefix chosen after the build, then the prefix moved elsewhere: the
# out-of-tree consumer (examples/consumer, find_package(knudsen 0.2 CONFIG REQUIRED)) builds
# against the moved prefix, runs, passes its own checks and writes the Fig. 8a profile exactly
# as the build tree's `knudsen bvp` does; the same program builds with pkg-config; the installed
# executable runs from the moved prefix; the Python module imports from it and solves Fig. 8a as
# the installed executable does.
# Arguments: build dir, source dir, C++ compiler, compiler launcher (may be empty), the Python
# package's directory under the prefix (empty: no Python module) and the Python to run.
set -euo pipefail
build=$1 source_dir=$2 cxx=$3 launcher=${4:-} python_dir=${5:-} python=${6:-/usr/bin/python3}
work=$build/install-test  # inside the build tree (ccache's base_dir makes repeated runs hits)
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log" || fail "cmake --install"
mv "$work/prefix" "$work/moved"
prefix=$work/moved

# --- what is installed, and what is not: no private header, no test or benchmark
for f in bin/knudsen include/knudsen/bvp/conduction.hpp include/knudsen/theory/closure.hpp \
         include/knudsen/common/version.hpp include/knudsen/compare/layer_report.hpp \
         lib/cmake/knudsen/knudsenConfig.cmake lib/cmake/knudsen/knudsenConfigVersion.cmake \
         lib/pkgconfig/knudsen.pc; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done
if find "$prefix" -name 'band_lu.hpp' -o -name 'sizes.hpp' -o -name 'plot_report.hpp' \
     -o -name 'test_*' -o -name 'bench_*' | grep -q .; then
  fail "private or test files installed: $(find "$prefix" -name 'band_lu.hpp' -o -name 'test_*')"
fi
if grep -rlE "$work/prefix|$build/[a-z]" "$prefix" --include='*.cmake' --include='*.pc'; then
  fail "an absolute path of the build tree or of the first prefix is installed (above)"
fi
for binary in "$prefix"/bin/knudsen "$prefix"/lib/libknudsen_*.so.*; do
  if ldd "$binary" | grep -q "not found"; then fail "$binary: $(ldd "$binary" | grep 'not found')"; fi
  for library in $(ldd "$binary" | awk '/libknudsen/ { print $3 }'); do
    case "$(realpath "$library")" in
      "$prefix"/lib/*) ;;
      *) fail "$binary loads $library, outside the prefix" ;;
    esac
  done
done
"$prefix/bin/knudsen" --version | grep -qx "knudsen 0.2.0" || fail "installed knudsen --version"

# --- the consumer, by find_package against the moved prefix
launcher_option=()
[ -n "$launcher" ] && launcher_option=(-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher")
cmake -S "$source_dir/examples/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" "${launcher_option[@]}" -DCMAKE_PREFIX_PATH="$prefix" \
  > "$work/consumer-configure.log" 2>&1 || { cat "$work/consumer-configure.log"; fail "consumer configure"; }
cmake --build "$work/consumer" --parallel 2 > "$work/consumer-build.log" 2>&1 || { cat "$work/consumer-build.log"; fail "consumer build"; }
"$work/consumer/fig8a" > "$work/consumer.csv" || fail "the consumer's checks (above)"
"$prefix/bin/knudsen" bvp --theory garzo-dufty --nu-bar 0.15 --e 0.99 --ratio 1 --L-over-d 35 \
  --points 11 -o "$work/cli.csv" 2> /dev/null || fail "knudsen bvp"
diff <(grep -v '^#' "$work/consumer.csv") <(grep -v '^#' "$work/cli.csv") \
  || fail "the consumer's profile differs from knudsen bvp's"
[ "$(grep -vc '^#' "$work/consumer.csv")" -eq 12 ] || fail "the consumer wrote no profile"

# --- docs/library.md's examples, one per library: each runs, and the doc shows each file as it is
for part in theory bvp conduction md compare; do
  arguments=()
  [ "$part" = compare ] && arguments=("$source_dir/examples/profiles/sample-jenkins-e1-ratio2.csv")
  "$work/consumer/example_$part" "${arguments[@]}" > "$work/example_$part.txt" \
    || fail "example_$part: $(cat "$work/example_$part.txt")"
done
grep -q '"rule_2_5"' "$work/example_compare.txt" || fail "example_compare wrote no layer report"
/usr/bin/python3 - "$source_dir" <<'PY' || fail "docs/library.md does not show examples/consumer/*.cpp as they are"
import sys, pathlib
root = pathlib.Path(sys.argv[1])
doc = (root / "docs/library.md").read_text()
for part in ("theory", "bvp", "conduction", "md", "compare"):
    code = (root / f"examples/consumer/{part}.cpp").read_text()
    assert "```cpp\n" + code + "```" in doc, part
PY

# --- a version the package does not satisfy is refused (0.x: minor versions are incompatible)
mkdir -p "$work/old"
cat > "$work/old/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(old LANGUAGES CXX)
find_package(knudsen 0.1 CONFIG QUIET)
if(knudsen_FOUND)
  message(FATAL_ERROR "knudsen ${knudsen_VERSION} accepted for a request of 0.1")
endif()
CMAKE
cmake -S "$work/old" -B "$work/old/build" -DCMAKE_PREFIX_PATH="$prefix" > "$work/old.log" 2>&1 \
  || { cat "$work/old.log"; fail "find_package(knudsen 0.1) should not find 0.2"; }

# --- the same program with pkg-config
export PKG_CONFIG_PATH=$prefix/lib/pkgconfig
[ "$(pkg-config --modversion knudsen)" = "0.2.0" ] || fail "pkg-config --modversion"
read -r -a flags <<< "$(pkg-config --cflags --libs knudsen)"
$launcher "$cxx" -std=c++20 -O2 "$source_dir/examples/consumer/fig8a.cpp" -o "$work/fig8a-pc" \
  "${flags[@]}" -Wl,-rpath,"$(pkg-config --variable=libdir knudsen)" || fail "pkg-config build"
"$work/fig8a-pc" 2> /dev/null | cmp -s - "$work/consumer.csv" || fail "pkg-config build's output"
# --- the Python module from the moved prefix: PYTHONPATH=<prefix>/<python_dir> (docs/python.md)
if [ -n "$python_dir" ]; then
  module=$(ls "$prefix/$python_dir"/knudsen/_knudsen*.so) || fail "the Python module is not installed"
  if ldd "$module" | grep -q libmpi; then fail "the Python module needs MPI: $(ldd "$module" | grep libmpi)"; fi
  for library in $(ldd "$module" | awk '/libknudsen/ { print $3 }'); do
    case "$(realpath "$library")" in
      "$prefix"/lib/*) ;;
      *) fail "$module loads $library, outside the prefix" ;;
    esac
  done
  (cd "$work" && PYTHONPATH="$prefix/$python_dir" "$python" - "$prefix" "$work/cli.csv" <<'PY') \
    || fail "import knudsen from the moved prefix"
import csv, sys
import knudsen
assert knudsen.__file__.startswith(sys.argv[1]), knudsen.__file__
assert knudsen.__version__ == "0.2.0"
s = knudsen.solve_bvp("garzo-dufty", nu_bar=0.15, e=0.99, ratio=1, L_over_d=35)
rows = [r for r in csv.reader(l for l in open(sys.argv[2]) if not l.startswith("#"))][1:]
assert [float(r[1]) for r in rows] == list(s.profile(11)["T"])
PY
fi
echo "install test passed"
