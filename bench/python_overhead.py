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
Each time is wall-clock with the CPU time beside it (time.process_time for this process, the
child's rusage for the CLI's): on a loaded machine the CPU times leave out the waits for a core
(not the slowdown of a shared cache), so their ratios are the better measure there.
"""

import argparse
import re
import resource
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
    """{theory: (wall, CPU)} seconds of bench/bvp_sweep's warm Fig. 8a solve (one run of 200)."""
    out = subprocess.run([f"{args.build}/bench/bvp_sweep", "fig8a", "1"], capture_output=True,
                         text=True, check=True).stdout
    return {m.group(1): (float(m.group(2)) * 1e-6, float(m.group(3)) * 1e-6)
            for m in re.finditer(r"warm Fig. 8a solve \((\S+)\): ([0-9.]+) us \(CPU ([0-9.]+) us\)",
                                 out)}


def children_cpu():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


class Watch:
    """Wall and CPU seconds since it was made."""
    def __init__(self):
        self.wall0, self.cpu0 = time.perf_counter(), time.process_time()

    def read(self):
        return time.perf_counter() - self.wall0, time.process_time() - self.cpu0


def us(t):
    return f"{1e6 * t[0]:.1f} us (CPU {1e6 * t[1]:.1f})"


def medians(pairs):
    return median(p[0] for p in pairs), median(p[1] for p in pairs)


print("## Fig. 8a (tol 1e-6, order 6): the Python call against the C++ solve")
print("(each repeat: 200 solves in C++, bench/bvp_sweep fig8a 1, then 200 Python calls, so that")
print(" both see the same load; the ratio is the median of the repeats' ratios)")
theories = ("garzo-dufty", "jenkins")
cases = {t: dict(theory=t, nu_bar=0.15, e=0.99, ratio=1, L_over_d=35) for t in theories}
for case in cases.values():
    knudsen.solve_bvp(**case)  # warm-up
calls = {t: [] for t in theories}
inside = {t: [] for t in theories}
cpp_runs = {t: [] for t in theories}
for _ in range(args.repeats):
    cpp_now = warm_cpp()
    for theory in theories:
        solves, seconds = 200, 0.0
        watch = Watch()
        for _ in range(solves):
            seconds += knudsen.solve_bvp(**cases[theory]).seconds
        wall, cpu = watch.read()
        calls[theory].append((wall / solves, cpu / solves))
        inside[theory].append(seconds / solves)
        cpp_runs[theory].append(cpp_now[theory])
cpp = {}
for theory in theories:
    call, solve, c = medians(calls[theory]), median(inside[theory]), medians(cpp_runs[theory])
    cpp[theory] = c
    wall_ratio = median(p[0] / q[0] for p, q in zip(calls[theory], cpp_runs[theory]))
    cpu_ratio = median(p[1] / q[1] for p, q in zip(calls[theory], cpp_runs[theory]))
    print(f"{theory}: knudsen.solve_bvp {us(call)} a call; the solve inside it (wall) "
          f"{1e6 * solve:.1f} us: {100 * (call[0] - solve) / solve:+.1f}%; C++ loop "
          f"(bench/bvp_sweep) {us(c)}: {100 * (wall_ratio - 1):+.1f}% wall, "
          f"{100 * (cpu_ratio - 1):+.1f}% CPU")

print("\n## The sweep e = 0.9:1.0:100 (nu_bar 0.05, T_H/T_C 2, L/d 35, Garzo-Dufty), per point")
values = [0.9 + (1.0 - 0.9) * k / 99 for k in range(100)]  # the CLI's points
case = dict(theory="garzo-dufty", nu_bar=0.05, ratio=2, L_over_d=35)
python, cli_process, cli_solves, scratch = [], [], [], []
command = [f"{args.build}/cli/knudsen", "bvp", "--theory", "garzo-dufty", "--nu-bar", "0.05",
           "--ratio", "2", "--L-over-d", "35", "--sweep", "e=0.9:1.0:100"]
for _ in range(args.repeats):
    watch = Watch()
    knudsen.sweep("e", values, **case)
    wall, cpu = watch.read()
    python.append((wall / 100, cpu / 100))
    start, child_cpu = time.perf_counter(), children_cpu()
    done = subprocess.run(command, capture_output=True, text=True, check=True)
    cli_process.append(((time.perf_counter() - start) / 100, (children_cpu() - child_cpu) / 100))
    cli_solves.append(float(re.search(r"failed, ([0-9.]+) ms", done.stderr).group(1)) * 1e-3 / 100)
    watch = Watch()
    for e in values:
        knudsen.solve_bvp(e=e, **case)
    wall, cpu = watch.read()
    scratch.append((wall / 100, cpu / 100))
fig8a = cpp["garzo-dufty"]
for name, t in [("knudsen.sweep (Python)", medians(python)),
                ("knudsen bvp --sweep, the whole process", medians(cli_process)),
                ("knudsen bvp --sweep, the solves it reports (wall)", (median(cli_solves), None)),
                ("each point from scratch (knudsen.solve_bvp)", medians(scratch))]:
    cpu = f" (CPU {1e6 * t[1]:.1f} = {t[1] / fig8a[1]:.2f} x)" if t[1] is not None else ""
    print(f"{name}: {1e6 * t[0]:.1f} us a point = {t[0] / fig8a[0]:.2f} x a warm Fig. 8a solve "
          f"(C++){cpu}")

print("\n## A map of 100 x 100 points (nu_bar 0.05:0.15 by e 0.9:1.0, T_H/T_C 2)")
maps = []
for _ in range(max(1, args.repeats // 3)):
    watch = Watch()
    g = knudsen.solve_grid("nu_bar", np.linspace(0.05, 0.15, 100), "e", np.linspace(0.9, 1, 100),
                           theory="garzo-dufty", ratio=2, L_over_d=35)
    maps.append(watch.read())
wall, cpu = medians(maps)
print(f"knudsen.solve_grid: {wall:.2f} s (CPU {cpu:.2f} s; {1e6 * wall / 1e4:.1f} us a point), "
      f"{len(g.failures)} failed, largest error estimate {np.nanmax(g.error_estimate):.1e}")
