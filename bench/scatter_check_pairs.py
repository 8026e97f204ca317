#!/usr/bin/python3
"""How often does `knudsen combine`'s scatter check rescale errors that are (nearly) right?

    /usr/bin/python3 bench/scatter_check_pairs.py --build build --runs out/calibration \
        [--more-runs DIR ...] [--lengths 2000,8000] [--figures fig2 fig5 fig7 fig8c]

From the calibration's long runs (bench/calibrate_errors.py: many seeds of each scene, 32,000
collisions per particle in 16,384 blocks) bench/md_error_calibration --csv cuts consecutive
stretches of each length and writes each as `knudsen md --csv` would (with its "independent
strips" header line). Stretch k of seed a is combined with stretch k of seed b, for disjoint pairs
of seeds (two independent runs of that length), by `knudsen combine` itself, twice: as written,
and with the "independent strips" line removed (strips then taken as independent, as for a
table not from knudsen md). Printed per scene, length and quantity: the share of pairs whose
errors were rescaled, and the mean R² (1 when the errors are right on average).
"""
import argparse
import collections
import glob
import os
import re
import subprocess
import sys
import tempfile

NAMES = ["nu", "T", "q", "q_kin", "q_coll", "gamma"]
LINE = re.compile(r"# knudsen combine: (\w+): R = ([0-9.]+) .*: \w+_se (not scaled|multiplied by)")


def combine(knudsen, inputs):
    out = subprocess.run([knudsen, "combine"] + inputs, stdout=subprocess.PIPE,
                         stderr=subprocess.DEVNULL, text=True, check=True).stdout
    return {m[1]: (float(m[2]), m[3] != "not scaled") for m in map(LINE.match, out.splitlines()) if m}


def without_line(path, work, index):
    stripped = os.path.join(work, f"no-line-{index}.csv")
    with open(path) as f, open(stripped, "w") as g:
        g.writelines(l for l in f if not l.startswith("# independent strips of"))
    return stripped


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default="build")
    parser.add_argument("--runs", required=True)
    parser.add_argument("--more-runs", nargs="*", default=[])
    parser.add_argument("--lengths", default="2000,8000")
    parser.add_argument("--figures", nargs="+", default=["fig2", "fig5", "fig7", "fig8c"])
    args = parser.parse_args()
    knudsen = os.path.join(args.build, "cli", "knudsen")
    with tempfile.TemporaryDirectory() as work:
        csv = os.path.join(work, "csv")
        os.makedirs(csv)
        for figure in args.figures:
            runs = sorted(p for d in [args.runs] + args.more_runs
                          for p in glob.glob(os.path.join(d, f"{figure}-seed*.h5")))
            subprocess.run([os.path.join(args.build, "bench", "md_error_calibration"), "--csv", csv,
                            args.lengths] + runs, stdout=subprocess.DEVNULL, check=True)
        for L in args.lengths.split(","):
            for figure in args.figures:
                by = collections.defaultdict(dict)
                for p in glob.glob(os.path.join(csv, f"{figure}-*-L{L}-s*-k1.csv")):
                    m = re.search(rf"{figure}-(.+)-L{L}-s(\d+)-k1\.csv$", p)
                    by[m[1]][int(m[2])] = p
                seeds = sorted(by)
                tally = {mode: collections.Counter() for mode in ("as written", "no line")}
                R2 = {mode: collections.defaultdict(list) for mode in tally}
                pairs = 0
                for a, b in zip(seeds[0::2], seeds[1::2]):
                    for k in sorted(set(by[a]) & set(by[b])):
                        pairs += 1
                        inputs = [by[a][k], by[b][k]]
                        for mode in tally:
                            files = inputs if mode == "as written" else [
                                without_line(p, work, i) for i, p in enumerate(inputs)]
                            for name, (R, scaled) in combine(knudsen, files).items():
                                tally[mode][name] += scaled
                                R2[mode][name].append(R * R)
                if not pairs:
                    continue
                for mode in tally:
                    cells = [f"{n} {100 * tally[mode][n] / pairs:.0f}% "
                             f"(R² {sum(R2[mode][n]) / len(R2[mode][n]):.2f})"
                             for n in NAMES if R2[mode][n]]
                    print(f"{figure} {int(L):>6,} {pairs:3d} pairs, {mode:10s}: " + ", ".join(cells))
    return 0


if __name__ == "__main__":
    sys.exit(main())
