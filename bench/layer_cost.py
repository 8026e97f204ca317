#!/usr/bin/python3
"""What a Knudsen-layer edge costs: its uncertainty against MD run length (and wall time), and
the strips-against-noise trade-off.

    /usr/bin/python3 bench/layer_cost.py --build build --runs out/calibration [--speed PAIRS_PER_S]

Reads the long runs of bench/calibrate_errors.py (each scene 8 seeds x 32,000 collisions per
particle after equilibration, 30 strips) and cuts from them runs of 2,000 ... 32,000 collisions
per particle (bench/md_error_calibration: the engine's own results on each stretch), also with
each 2 or 3 adjacent strips merged (15, 10 strips: the same collisions measured on coarser
strips, every strip sum being additive). Each stretch's profile goes through `knudsen layer
--json --theory jenkins` (the default change-point detector). Per scene, wall, strips and
length it reports:
  - the median reported 1-sd edge uncertainty (L and lambda_wall), and how often an edge is found;
  - the actual scatter of the edges over the independent stretches (sd), a check of the former;
  - the MD wall time of that length: pair collisions / speed, the speed measured by this machine's
    bench (--speed; default: measured here with `knudsen md` on the scene, 3 runs, median).
Nothing is extrapolated: every row is a set of runs of that length.
Writes docs/accuracy/layer-cost.json and docs/accuracy/layer-cost.png.
"""
import argparse
import concurrent.futures
import json
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LENGTHS = [2000, 4000, 8000, 16000, 32000]
MERGES = [1, 2, 3]  # 30, 15, 10 strips
MAX_STRETCHES = 4   # per seed and length


def stretch_profiles(args, figure, merge, csv_dir):
    binary = os.path.join(args.build, "bench", "md_error_calibration")
    files = sorted(os.path.join(args.runs, f) for f in os.listdir(args.runs)
                   if f.startswith(figure + "-seed") and f.endswith(".h5"))
    out = subprocess.run([binary, "--merge-strips", str(merge), "--csv", csv_dir,
                          ",".join(str(L) for L in LENGTHS)] + files,
                         stdout=subprocess.PIPE, text=True, check=True).stdout
    rows = [json.loads(line) for line in out.splitlines()]
    return [r for r in rows if r["stretch"] < MAX_STRETCHES], len(files)


def layer(args, csv):
    knudsen = os.path.join(args.build, "cli", "knudsen")
    r = subprocess.run([knudsen, "layer", "-i", csv, "--json", "--theory", "jenkins"],
                       stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    if r.returncode != 0:
        return None
    report = json.loads(r.stdout)
    walls = report["theories"]["jenkins"]["walls"] if "theories" in report else report["walls"]
    return {w: {k: walls[w].get(k) for k in ("error_edge", "error_edge_uncertainty",
                                             "error_edge_interval", "lambda_wall")}
            for w in ("cold", "hot")}


def measured_speed(args, figure):
    """Pair collisions per second of `knudsen md` on the scene (2,000 collisions per particle of
    collection after 500 of equilibration), median of 3 runs."""
    text = open(os.path.join(ROOT, "examples", "paper", f"{figure}.toml")).read()
    text = re.sub(r"(?m)^equilibrate\s*=.*$", "equilibrate = 500", text)
    text = re.sub(r"(?m)^collect\s*=.*$", "collect = 2000", text)
    knudsen = os.path.join(args.build, "cli", "knudsen")
    speeds = []
    with tempfile.TemporaryDirectory() as tmp:
        scene = os.path.join(tmp, "scene.toml")
        open(scene, "w").write(text)
        for _ in range(3):
            r = subprocess.run([knudsen, "md", scene, "-o", os.path.join(tmp, "run.h5")],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, check=True)
            m = re.search(r"([0-9.]+) M collisions/s", r.stderr)
            speeds.append(float(m.group(1)) * 1e6)
    return statistics.median(speeds)


def analyse(args, figure, speed):
    table = []
    with tempfile.TemporaryDirectory() as tmp:
        for merge in MERGES:
            rows, seeds = stretch_profiles(args, figure, merge, tmp)
            with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
                layers = list(pool.map(lambda r: layer(args, r["csv"]), rows))
            for L in LENGTHS:
                at = [(r, lay) for r, lay in zip(rows, layers) if r["length"] == L and lay]
                if not at:
                    continue
                N = None
                for wall in ("cold", "hot"):
                    found = [lay[wall] for _, lay in at if lay[wall]["error_edge"] is not None]
                    sds = [w["error_edge_uncertainty"] for w in found
                           if w["error_edge_uncertainty"] is not None]
                    lam = statistics.median(w["lambda_wall"] for _, lay in at
                                            for w in [lay[wall]] if w["lambda_wall"])
                    edges = [w["error_edge"] for w in found]
                    row = dict(figure=figure, wall=wall, strips=30 // merge, length=L,
                               runs=len(at), seeds=seeds, found=len(found),
                               reported_sd=statistics.median(sds) if sds else None,
                               open_intervals=len(found) - len(sds),
                               scatter_sd=statistics.stdev(edges) if len(edges) >= 3 else None,
                               mean_edge=statistics.mean(edges) if edges else None,
                               lambda_wall=lam)
                    table.append(row)
            print(f"layer_cost: {figure} {30 // merge} strips done", file=sys.stderr)
    return table


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--runs", default=os.path.join(ROOT, "out", "calibration"))
    parser.add_argument("--figures", nargs="+", default=["fig2", "fig5"])
    parser.add_argument("--speed", type=float, help="pair collisions per second (else measured)")
    parser.add_argument("--speed-source", default="measured here: knudsen md on the scene, median of 3",
                        help="where --speed comes from, for the report")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--output", default=os.path.join(ROOT, "docs", "accuracy", "layer-cost.json"))
    args = parser.parse_args()
    result = {"lengths": LENGTHS, "figures": {}}
    for figure in args.figures:
        speed = args.speed or measured_speed(args, figure)
        text = open(os.path.join(ROOT, "examples", "paper", f"{figure}.toml")).read()
        nu_bar = float(re.search(r"(?m)^nu_bar\s*=\s*([0-9.]+)", text).group(1))
        box = [float(v) for v in re.search(r"(?m)^L_over_d\s*=\s*\[([^\]]+)\]", text).group(1).split(",")]
        N = round(nu_bar * box[0] * box[1] * box[2] * 6 / math.pi)
        table = analyse(args, figure, speed)
        for row in table:
            row["md_seconds"] = row["length"] * N / 2 / speed
        result["figures"][figure] = dict(speed=speed, N=N, table=table,
                                         speed_source=args.speed_source if args.speed else
                                         "measured here: knudsen md on the scene, median of 3")
    os.makedirs(os.path.dirname(args.output), exist_ok=True)
    with open(args.output + ".tmp", "w") as f:
        json.dump(result, f, indent=1)
    os.replace(args.output + ".tmp", args.output)
    print("| scene | wall | strips | collisions/particle | MD time (s) | edges found | reported sd (L) "
          "| sd (λ_wall) | scatter sd (L) | open intervals |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    f = lambda v, d=3: "—" if v is None else f"{v:.{d}f}"  # noqa: E731
    for figure, fig in result["figures"].items():
        for r in fig["table"]:
            lam = r["reported_sd"] / r["lambda_wall"] if r["reported_sd"] and r["lambda_wall"] else None
            print(f"| {figure} | {r['wall']} | {r['strips']} | {r['length']} | {r['md_seconds']:.0f} | "
                  f"{r['found']}/{r['runs']} | {f(r['reported_sd'])} | {f(lam, 2)} | "
                  f"{f(r['scatter_sd'])} | {r['open_intervals']} |")
    plot(result, args.output.replace(".json", ".png"))


def plot(result, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figures = list(result["figures"])
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    markers = {30: "o", 15: "s", 10: "^", 6: "D"}
    colours = {("fig2", "cold"): "tab:blue", ("fig2", "hot"): "tab:red",
               ("fig5", "cold"): "tab:cyan", ("fig5", "hot"): "tab:orange"}
    for name in figures:
        for wall in ("cold", "hot"):
            for strips in (30,):
                rows = [r for r in result["figures"][name]["table"]
                        if r["wall"] == wall and r["strips"] == strips and r["reported_sd"]]
                if rows:
                    axes[0].loglog([r["md_seconds"] for r in rows], [r["reported_sd"] for r in rows],
                                   marker="o", color=colours.get((name, wall)),
                                   label=f"{name} {wall} wall: reported sd")
                    sc = [r for r in rows if r["scatter_sd"]]
                    axes[0].loglog([r["md_seconds"] for r in sc], [r["scatter_sd"] for r in sc],
                                   ls=":", marker="x", color=colours.get((name, wall)),
                                   label=f"{name} {wall} wall: scatter of the edges")
    t = np.array([10, 1e4])
    axes[0].set_xlabel("MD wall time (s, one core)")
    axes[0].set_ylabel("edge uncertainty (1 sd, units of L)")
    axes[0].set_title("(a) the edge's uncertainty against run time (30 strips)")
    axes[0].legend(fontsize=7)
    for name in figures:
        for wall in ("cold", "hot"):
            rows = [r for r in result["figures"][name]["table"] if r["wall"] == wall and r["reported_sd"]]
            lengths = sorted({r["length"] for r in rows})
            if not lengths:
                continue
            L = 8000 if 8000 in lengths else lengths[len(lengths) // 2]
            at = sorted((r for r in rows if r["length"] == L), key=lambda r: r["strips"])
            axes[1].plot([r["strips"] for r in at], [r["reported_sd"] for r in at], marker="o",
                         color=colours.get((name, wall)),
                         label=f"{name} {wall} wall, {L} collisions/particle")
    axes[1].set_xlabel("strips")
    axes[1].set_ylabel("edge uncertainty (1 sd, units of L)")
    axes[1].set_title("(b) strips against noise at a fixed run time")
    axes[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=110)
    os.replace(path + ".tmp.png", path)


if __name__ == "__main__":
    main()
