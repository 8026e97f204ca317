#!/usr/bin/env python3
"""The speed of `knudsen md --replicas` over MPI ranks (docs/cluster.md, "Measured here").

1. Aggregate pair collisions per second of the same K = 2 replicas (examples/paper/fig2.toml,
   shortened: equilibrate --equilibrate, collect --collect in all) run in turn on one rank and on
   2 MPI ranks: the parallel efficiency is rate(2 ranks) / (2 rate(1 rank)), from the end-to-end
   wall time (mpirun's start, MPI, the combination and the files included). Medians of --repeat
   runs of each. Also from the CPU time of all the processes (ranks and mpirun): the work besides
   the MD. On a machine shared with other sessions the wall clock measures the share the kernel
   gives (Linux's autogroup shares the CPU between sessions, not processes: two ranks in one
   session get no more than one); only a quiet machine gives the efficiency.
2. With --fig2: the paper-length Fig. 2 average, `mpirun -n 2 knudsen md examples/paper/fig2.toml
   --replicas 2` (100,000 collisions per particle collected in all, 50,000 per replica, each after
   10,000 of equilibration), timed once.

Run it on a quiet machine under the benchmark lock:
    flock /work/bench.lock /usr/bin/python3 bench/replicas.py --build build --fig2
"""
import argparse
import json
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--build", default="build")
parser.add_argument("--repeat", type=int, default=3)
parser.add_argument("--equilibrate", type=float, default=1000)
parser.add_argument("--collect", type=float, default=8000, help="in all, over the 2 replicas")
parser.add_argument("--fig2", action="store_true", help="also time the paper-length Fig. 2 on 2 ranks")
args = parser.parse_args()

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
knudsen = os.path.abspath(os.path.join(args.build, "cli", "knudsen"))
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
work = tempfile.mkdtemp(prefix="knudsen-replicas-bench-")


def load():
    return open("/proc/loadavg").read().split()[:3]


def run(command, summary):
    """Wall seconds, CPU seconds of every process started (the ranks, mpirun), pair collisions."""
    cpu = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    subprocess.run(command, check=True, env=env, cwd=work, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    seconds = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu_seconds = after.ru_utime + after.ru_stime - cpu.ru_utime - cpu.ru_stime
    s = json.load(open(os.path.join(work, summary)))
    return seconds, cpu_seconds, s["collisions"], s


fig2 = open(os.path.join(root, "examples", "paper", "fig2.toml")).read()
scene = re.sub(r"(?m)^equilibrate = .*$", f"equilibrate = {args.equilibrate}", fig2)
scene = re.sub(r"(?m)^collect = .*$", f"collect = {args.collect}", scene)
scene = re.sub(r"(?m)^series_every = .*$", "", scene)
open(os.path.join(work, "scene.toml"), "w").write(scene)

result = {"load_before": load(), "started": time.strftime("%Y-%m-%d %H:%M"), "scene": "fig2.toml with "
          f"equilibrate = {args.equilibrate} per replica and collect = {args.collect} in all"}
configurations = {
    "1 rank": [knudsen, "md", "scene.toml", "--replicas", "2", "--summary", "one.json", "-o", "one.h5",
               "--checkpoint", "0"],
    "2 ranks": ["mpirun", "--oversubscribe", "-n", "2", knudsen, "md", "scene.toml", "--replicas", "2",
                "--summary", "two.json", "-o", "two.h5", "--checkpoint", "0"],
}
times = {name: [] for name in configurations}
cpu = {name: [] for name in configurations}
collisions = {}
for _ in range(args.repeat):  # alternate, so that a change of the machine's speed hits both
    for name, command in configurations.items():
        seconds, cpu_seconds, pairs, _ = run(command, "one.json" if name == "1 rank" else "two.json")
        times[name].append(seconds)
        cpu[name].append(cpu_seconds)
        collisions[name] = pairs
rates = {name: collisions[name] / statistics.median(t) for name, t in times.items()}
cpu_rates = {name: collisions[name] / statistics.median(t) for name, t in cpu.items()}
result["runs"] = {name: {"seconds": times[name], "median_seconds": statistics.median(times[name]),
                         "cpu_seconds": cpu[name], "pair_collisions": collisions[name],
                         "aggregate_rate": rates[name], "rate_per_cpu_second": cpu_rates[name]}
                  for name in configurations}
# wall clock: the speed-up a user sees (on a loaded machine, bounded by the share it gives);
# CPU time: what the ranks spent besides the MD (MPI, waiting, combining) for the same work
result["parallel_efficiency"] = rates["2 ranks"] / (2 * rates["1 rank"])
result["cpu_efficiency"] = cpu_rates["2 ranks"] / cpu_rates["1 rank"]
if args.fig2:
    command = ["mpirun", "--oversubscribe", "-n", "2", knudsen, "md", os.path.join(root, "examples", "paper",
               "fig2.toml"), "--replicas", "2", "--summary", "fig2.json", "-o", "fig2.h5", "--csv", "fig2.csv",
               "--checkpoint", "0"]
    seconds, cpu_seconds, pairs, s = run(command, "fig2.json")
    result["fig2"] = {"command": "mpirun -n 2 knudsen md examples/paper/fig2.toml --replicas 2",
                      "seconds": seconds, "cpu_seconds": cpu_seconds, "pair_collisions": pairs,
                      "aggregate_rate": pairs / seconds,
                      "collisions_per_particle_collected_in_all": 2 * s["collect_collisions"] / s["N"]}
result["load_after"] = load()
print(json.dumps(result, indent=2))
print(f"\nload {' '.join(result['load_before'])} before, {' '.join(result['load_after'])} after", file=sys.stderr)
for name, r in result["runs"].items():
    print(f"{name}: median {r['median_seconds']:.1f} s ({', '.join(f'{t:.1f}' for t in times[name])}), "
          f"{r['aggregate_rate'] / 1e6:.3f} M pair collisions/s", file=sys.stderr)
print(f"parallel efficiency {result['parallel_efficiency']:.3f} (wall clock), "
      f"{result['cpu_efficiency']:.3f} (CPU time)", file=sys.stderr)
if args.fig2:
    print(f"Fig. 2 at the paper's length on 2 ranks: {result['fig2']['seconds']:.1f} s", file=sys.stderr)
