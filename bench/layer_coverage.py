#!/usr/bin/python3
"""Do the Knudsen-layer edge's intervals cover on profiles of the real shape?

    /usr/bin/python3 bench/layer_coverage.py --build build --runs out/calibration \\
        [--figure fig2] [--length 32000] [--noise 1.0] [--draws 200] [--json out.json]

The change-point detector's coverage tests (tests/compare/test_change_point.cpp) plant layers of
the model's own shape. Real layers are not of that shape; this measures the intervals on them.
From the long runs of bench/calibrate_errors.py (independent seeds of one scene) it cuts the
stretches of --length collisions per particle (bench/md_error_calibration: the engine's own
results on each), and takes their mean profile as the truth and their scatter per strip (sd over
the stretches) as one run's actual error. Each draw is the truth plus independent Gaussian noise
of that sd on q, T and ν (times --noise: 0.566 gives the noise of 100,000 collisions per particle
from 32,000), with the sd as the stated standard errors, through `knudsen layer --theory jenkins
--json`. The reference is the detector's own edge (and decay length) on the truth with the errors
divided by 20: the model's best fit to the real shape, with the same weights. Reported per wall:
the share of 95% intervals that cover it, the bias, the edges' scatter against the median
reported sd. (The noise is independent between strips; the MD's is correlated across them —
the same measurement on the real stretches, whose truth is unknown, is in layer_cost.py.)
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NOISY = ("nu", "T", "q")


def read_table(path):
    lines = open(path).read().splitlines()
    head = [l for l in lines if l.startswith("#")]
    body = [l for l in lines if not l.startswith("#")]
    columns = body[0].split(",")
    return head, columns, np.array([[float(v) for v in l.split(",")] for l in body[1:]])


def write_table(path, head, columns, data):
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(head) + "\n" + ",".join(columns) + "\n")
        for row in data:
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    os.replace(path + ".tmp", path)


def layer(build, path):
    r = subprocess.run([os.path.join(build, "cli", "knudsen"), "layer", "-i", path, "--json",
                        "--theory", "jenkins"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       text=True)
    if r.returncode != 0:
        raise RuntimeError(f"knudsen layer {path}: {r.stderr.strip()}")
    return json.loads(r.stdout)["walls"]


def inside(interval, value, high_default):
    low, high = interval
    return (low if low is not None else 0.0) <= value <= (high if high is not None else high_default)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--runs", nargs="+", default=[os.path.join(ROOT, "out", "calibration")],
                        help="directories of run files FIGURE-seedS.h5")
    parser.add_argument("--figure", default="fig2")
    parser.add_argument("--length", type=int, default=32000)
    parser.add_argument("--noise", type=float, default=1.0)
    parser.add_argument("--draws", type=int, default=200)
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--json", help="write the tallies here")
    args = parser.parse_args()

    files = sorted(os.path.join(d, f) for d in args.runs for f in os.listdir(d)
                   if f.startswith(args.figure + "-seed") and f.endswith(".h5"))
    if len(files) < 3:
        sys.exit(f"layer_coverage: fewer than 3 run files of {args.figure} in {args.runs}")
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run([os.path.join(args.build, "bench", "md_error_calibration"), "--csv",
                              tmp, str(args.length)] + files, stdout=subprocess.PIPE, text=True,
                             check=True).stdout
        stretches = [json.loads(l) for l in out.splitlines()]
        stretches = [s for s in stretches if s["length"] == args.length]
        tables = [read_table(s["csv"]) for s in stretches]
        head, columns, _ = tables[0]
        stack = np.array([t[2] for t in tables])
        truth = stack.mean(axis=0)
        sd = stack.std(axis=0, ddof=1) * args.noise
        precise = truth.copy()
        for q in NOISY:
            precise[:, columns.index(q + "_se")] = sd[:, columns.index(q)] / 20.0
        write_table(os.path.join(tmp, "truth.csv"), head, columns, precise)
        reference = layer(args.build, os.path.join(tmp, "truth.csv"))
        rng = np.random.default_rng(args.seed)
        paths = []
        for k in range(args.draws):
            d = truth.copy()
            for q in NOISY:
                i = columns.index(q)
                d[:, i] = truth[:, i] + rng.normal(size=len(truth)) * sd[:, i]
                d[:, columns.index(q + "_se")] = sd[:, i]
            paths.append(os.path.join(tmp, f"draw{k}.csv"))
            write_table(paths[-1], head, columns, d)
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            reports = list(pool.map(lambda p: layer(args.build, p), paths))

    result = dict(figure=args.figure, length=args.length, noise=args.noise, draws=args.draws,
                  stretches=len(stretches), walls={})
    print(f"{args.figure}: truth = mean of {len(stretches)} stretches of {args.length} collisions "
          f"per particle; noise = {args.noise} x their scatter; {args.draws} draws")
    for wall in ("cold", "hot"):
        row = {}
        for name, key in (("edge", "error_edge"), ("decay length", "error_decay_length")):
            true_value = reference[wall][key]
            found = [r[wall] for r in reports if r[wall][key] is not None]
            values = np.array([f[key] for f in found])
            sds = [f[key + "_uncertainty"] for f in found if f[key + "_uncertainty"] is not None]
            covered = sum(inside(f[key + "_interval"], true_value, 1e9) for f in found)
            # misses by side: the interval entirely beyond the truth (outwards) or short of it
            beyond = sum(f[key + "_interval"][0] is not None and f[key + "_interval"][0] > true_value
                         for f in found)
            row[name] = dict(truth=true_value, found=len(found), covered=covered,
                             missed_beyond=beyond, missed_short=len(found) - covered - beyond,
                             bias=float(values.mean() - true_value) if len(values) else None,
                             scatter=float(values.std(ddof=1)) if len(values) > 2 else None,
                             reported_sd=float(np.median(sds)) if sds else None,
                             open_sd=len(found) - len(sds))
            r = row[name]
            print(f"  {wall:4s} {name:12s}: truth {true_value:.4f} L; found {r['found']}/"
                  f"{args.draws}; 95% intervals cover it in {r['covered']}"
                  f" ({100.0 * r['covered'] / max(1, r['found']):.1f}%; misses {r['missed_beyond']} beyond,"
                  f" {r['missed_short']} short of it); bias {r['bias']:+.4f} L;"
                  f" scatter {r['scatter']:.4f} L against median reported sd "
                  f"{r['reported_sd'] or float('nan'):.4f} L ({r['open_sd']} unbounded)")
        result["walls"][wall] = row
    if args.json:
        with open(args.json + ".tmp", "w") as f:
            json.dump(result, f, indent=1)
        os.replace(args.json + ".tmp", args.json)


if __name__ == "__main__":
    main()
