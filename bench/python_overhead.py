"""The Python module's cost over the C++ library (docs/library.md, Speed; issue 22):

    PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py --build build [--repeats 7]

prints, as medians over REPEATS runs:
  - knudsen.solve_bvp for Fig. 8a (both theories) against the C++ solve it calls: the call's wall
    time against the solve's own (Solution.seconds, timed inside conduction::solve) and against
    build/bench/bvp_sweep's warm C++ solve (the same library call in a C++ loop);
  - a sweep's cost per point, e from 0.9 to 1 in 100 points at nu_bar = 0.05, T_H/T_C = 2,
    L/d = 35 (Garzo-Dufty): from Python (knudsen.sweep), from the CLI (`knudsen bvp --sweep`,
    the process's wall time, and the solve time it reports), and the same points each from scratch;
  - a 100 x 100 map from Python (knudsen.solve_grid).
"""

import argparse
import re
import statistics
import subprocess
import time

import numpy as np

import knudsen

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--build", default="build")
parser.add_argument("--repeats", type=int, default=7)
args = parser.parse_args()
median = statistics.median


def warm_cpp():
    out = subprocess.run([f"{args.build}/bench/bvp_sweep", "3"], capture_output=True, text=True,
                         check=True).stdout
    return {m.group(1): float(m.group(2)) * 1e-6
            for m in re.finditer(r"warm Fig. 8a solve \((\S+)\): ([0-9.]+) us", out)}


print("## Fig. 8a (tol 1e-6, order 6): the Python call against the C++ solve")
cpp = warm_cpp()
for theory in ("garzo-dufty", "jenkins"):
    case = dict(theory=theory, nu_bar=0.15, e=0.99, ratio=1, L_over_d=35)
    knudsen.solve_bvp(**case)  # warm-up
    calls, inside = [], []
    for _ in range(args.repeats):
        solves, wall, seconds = 200, 0.0, 0.0
        for _ in range(solves):
            start = time.perf_counter()
            s = knudsen.solve_bvp(**case)
            wall += time.perf_counter() - start
            seconds += s.seconds
        calls.append(wall / solves)
        inside.append(seconds / solves)
    call, solve = median(calls), median(inside)
    print(f"{theory}: knudsen.solve_bvp {1e6 * call:.1f} us a call; the solve inside it "
          f"{1e6 * solve:.1f} us: overhead {1e6 * (call - solve):.1f} us = "
          f"{100 * (call - solve) / solve:.1f}%; C++ loop (bench/bvp_sweep) {1e6 * cpp[theory]:.1f} us: "
          f"{100 * (call - cpp[theory]) / cpp[theory]:+.1f}%")

print("\n## The sweep e = 0.9:1.0:100 (nu_bar 0.05, T_H/T_C 2, L/d 35, Garzo-Dufty), per point")
values = [0.9 + (1.0 - 0.9) * k / 99 for k in range(100)]  # the CLI's points
case = dict(theory="garzo-dufty", nu_bar=0.05, ratio=2, L_over_d=35)
python, cli_wall, cli_solves, scratch = [], [], [], []
command = [f"{args.build}/cli/knudsen", "bvp", "--theory", "garzo-dufty", "--nu-bar", "0.05",
           "--ratio", "2", "--L-over-d", "35", "--sweep", "e=0.9:1.0:100"]
for _ in range(args.repeats):
    start = time.perf_counter()
    knudsen.sweep("e", values, **case)
    python.append((time.perf_counter() - start) / 100)
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, check=True)
    cli_wall.append((time.perf_counter() - start) / 100)
    cli_solves.append(float(re.search(r"failed, ([0-9.]+) ms", done.stderr).group(1)) * 1e-3 / 100)
    start = time.perf_counter()
    for e in values:
        knudsen.solve_bvp(e=e, **case)
    scratch.append((time.perf_counter() - start) / 100)
fig8a = cpp["garzo-dufty"]
for name, t in [("knudsen.sweep (Python)", median(python)),
                ("knudsen bvp --sweep, the process's wall time", median(cli_wall)),
                ("knudsen bvp --sweep, the solves it reports", median(cli_solves)),
                ("each point from scratch (knudsen.solve_bvp)", median(scratch))]:
    print(f"{name}: {1e6 * t:.1f} us a point = {t / fig8a:.2f} x a warm Fig. 8a solve (C++)")

print("\n## A map of 100 x 100 points (nu_bar 0.05:0.15 by e 0.9:1.0, T_H/T_C 2)")
maps = []
for _ in range(max(1, args.repeats // 3)):
    start = time.perf_counter()
    g = knudsen.solve_grid("nu_bar", np.linspace(0.05, 0.15, 100), "e", np.linspace(0.9, 1, 100),
                           theory="garzo-dufty", ratio=2, L_over_d=35)
    maps.append(time.perf_counter() - start)
print(f"knudsen.solve_grid: {median(maps):.2f} s ({1e6 * median(maps) / 1e4:.1f} us a point), "
      f"{len(g.failures)} failed, largest error estimate {np.nanmax(g.error_estimate):.1e}")
