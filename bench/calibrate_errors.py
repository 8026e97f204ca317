#!/usr/bin/python3
"""Are knudsen md's standard errors right? Reported errors against the scatter of independent seeds.

    /usr/bin/python3 bench/calibrate_errors.py --build build --runs out/calibration   # runs and report
    /usr/bin/python3 bench/calibrate_errors.py --build build --runs out/calibration --report-only
    ... --seeds 4 --short-seeds 4 --more-runs DIR   # fewer long runs, short ones, earlier runs

Runs each scene (the paper's Figs. 2, 5, 7, 8c by default) with SEEDS independent long runs, each
for the scene's equilibration (longer for Figs. 5 and 8c: CALIBRATION_EQUILIBRATE below) and then
32,000 collisions per particle of collection with 16,384 blocks (and SHORT_SEEDS short ones: 5,000 + 8,000 in 4,096 blocks), and cuts from every run file
the runs of 2,000, 4,000, ..., 32,000 collisions per particle that it holds: its first stretch
of each length is exactly a run of that length (same equilibration; 1,024 blocks of the same
collision counts, knudsen md's default), the later stretches are runs of that length started
later (bench/md_error_calibration computes the engine's own results on each). Stretches whose
errors are not those of a default run (fewer than 1,024 blocks, each longer than the model's
finest scale of 16 collisions per particle) are left out.

For each scene, length and quantity it reports the ratio of the reported standard error to the
actual scatter, r = sqrt(mean reported se^2 / variance over runs), pooled over the interior
strips for profiles (sum over strips of both). r = 1 when the errors are right. Two estimates:
  - seeds: the first stretch of every seed (independent runs, the test the issue asks for);
  - stretches: every stretch of every seed (many more runs at the short lengths; consecutive
    stretches are nearly independent, their correlation over the system's relaxation time,
    tens to hundreds of collisions per particle, being small against 2,000).
The uncertainty of r (±1 sd) is a jackknife over seeds (delete one seed at a time, which keeps the
correlation between the strips of one run and between the stretches of one seed).

Writes docs/accuracy/calibration.json; bench/accuracy_vs_time.py puts the table in
docs/accuracy-vs-time.md (section 3).
"""
import argparse
import concurrent.futures
import json
import math
import os
import re
import subprocess
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LENGTHS = [2000, 4000, 8000, 16000, 32000]
DEFAULT_BLOCKS = 1024  # knudsen md's [measure] blocks
FINEST_SCALE = 16.0    # collisions per particle: the finest scale of md's errors' model (results.cpp)
PROFILE = ["nu", "T", "q", "q_kin", "q_coll", "gamma"]
GLOBAL = ["T_mean", "Z", "pressure", "collision_rate", "heat_flux_wall_low", "heat_flux_wall_high",
          "dissipation_rate"]


def scene_text(figure, seed, collect, blocks, equilibrate=None):
    text = open(os.path.join(ROOT, "examples", "paper", f"{figure}.toml")).read()
    text = re.sub(r"^seed = .*$", f"seed = {seed}", text, flags=re.M)
    text = re.sub(r"^collect = .*$", f"collect = {collect}", text, flags=re.M)
    if equilibrate is not None:
        text = re.sub(r"^equilibrate = .*$", f"equilibrate = {equilibrate}", text, flags=re.M)
    text = re.sub(r"^blocks = .*\n", "", text, flags=re.M)
    return text.replace("[measure]\n", f"[measure]\nblocks = {blocks}\n")


# Equilibration of the calibration's long runs where the scene's own is too short to reach a
# stationary state. Measured (docs/md.md, "Measurements", the errors against seeds): with 10,000
# collisions per particle of equilibration the first 2,000 of Fig. 5's collection still relax the
# same way in every seed
# (their seed-mean of T_mean lies 4.1 standard errors above the later stretches'), so the seeds
# agree better than independent stationary runs and every reported error looks too large
# (r = 1.6-1.8 for T_mean, pressure, dissipation); after 30,000 the same 8 seeds give r = 0.94-0.96.
# Fig. 8c kept r = 1.26-1.33 after 30,000 (2.3-2.7 after 10,000) and gives 0.82-1.26 after 50,000.
# The estimator is calibrated on stationary runs; the scenes keep the paper's protocol, whose
# collection (10,000-100,000) dilutes the transient below its error bar.
CALIBRATION_EQUILIBRATE = {"fig5": 30000, "fig8c": 50000}


def run_seeds(args):
    """Long runs (seeds 1, 2, ...: the scene's equilibration, then 32,000 collisions per particle
    in 16,384 blocks) and short ones (seeds 11, 12, ...: 5,000 of equilibration, many thermal
    diffusion times across L, then 8,000 in 4,096 blocks), so that every length from 2,000 to
    8,000 has long + short independent runs and 16,000 and 32,000 have the long ones."""
    os.makedirs(args.runs, exist_ok=True)
    knudsen = os.path.join(args.build, "cli", "knudsen")
    jobs = []
    plan = [(s, max(LENGTHS), 16 * 1024, "long")
            for s in range(args.first_seed, args.first_seed + args.seeds)]
    plan += [(10 + s, 8000, 4096, 5000) for s in range(1, args.short_seeds + 1)]
    for seed, collect, blocks, kind in plan:
        for figure in args.figures:
            equilibrate = CALIBRATION_EQUILIBRATE.get(figure) if kind == "long" else kind
            name = os.path.join(args.runs, f"{figure}-seed{seed}")
            if os.path.exists(name + ".h5"):
                continue
            with open(name + ".toml", "w") as f:
                f.write(scene_text(figure, 1000 + seed, collect, blocks, equilibrate))
            jobs.append([knudsen, "md", name + ".toml", "-o", name + ".h5", "--checkpoint", "0"])

    def one(command):
        r = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            raise RuntimeError(f"{' '.join(command)}: {r.stderr[-1000:]}")
        return command[2]

    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        for done in pool.map(one, jobs):
            print(f"calibrate_errors: ran {done}", file=sys.stderr)


def stretches(args, figure):
    """Every stretch of every run of `figure` in the run directories whose standard errors are
    those of a default run of its length: exactly 1,024 blocks, or blocks no longer than the
    finest scale the errors' model uses (16 collisions per particle, md/src/results.cpp) — the
    model then sees the same scales (16 collisions per particle and up) built from the same sums,
    and only the jackknife's linearisation of ratios differs, by far less than the errors' own
    sampling error. (An earlier run of 32,000 with 2,048 blocks, 15.6 collisions per particle
    each, thus serves at every length.)"""
    binary = os.path.join(args.build, "bench", "md_error_calibration")
    files = sorted(os.path.join(d, f) for d in args.more_runs + [args.runs] if os.path.isdir(d)
                   for f in os.listdir(d) if f.startswith(figure + "-seed") and f.endswith(".h5"))
    out = subprocess.run([binary, ",".join(str(L) for L in LENGTHS)] + files,
                         stdout=subprocess.PIPE, text=True, check=True).stdout
    rows = [json.loads(line) for line in out.splitlines()]
    return [r for r in rows
            if r["blocks"] == DEFAULT_BLOCKS or r["length"] / r["blocks"] <= FINEST_SCALE * (1 + 1e-9)]


def ratio(values, errors, groups, rng=None):
    """r and r ± its jackknife standard error over `groups` (one label per run: its seed).

    values, errors: runs x points (NaN where undefined). Deleting one group at a time keeps the
    correlation between the strips of one run and between the stretches of one seed; unlike a
    bootstrap, it does not shrink the variance of few runs by repeating them."""
    def r_of(idx):
        v, e = values[idx], errors[idx]
        ok = np.all(np.isfinite(v), axis=0) & np.all(np.isfinite(e), axis=0)
        var = np.var(v[:, ok], axis=0, ddof=1)
        se2 = np.mean(e[:, ok] ** 2, axis=0)
        return math.sqrt(se2.sum() / var.sum()) if var.sum() > 0 else float("nan")

    r = r_of(np.arange(len(values)))
    labels = sorted(set(groups))
    G = len(labels)
    if G < 3:
        return r, float("nan"), float("nan")
    partial = np.array([r_of(np.array([i for i, h in enumerate(groups) if h != g])) for g in labels])
    se = math.sqrt((G - 1) / G * np.sum((partial - partial.mean()) ** 2))
    return r, r - se, r + se


def se_spread(errors):
    """How much one run's reported error varies from run to run: the coefficient of variation of
    se over the runs (per strip, then the median over the strips), and E[1/se²]·E[se²] (1 when
    every run reports the same; a χ² that divides each deviation by its own run's se is inflated by
    it). errors: runs x points."""
    e = np.where(np.isfinite(errors) & (errors > 0), errors, np.nan)
    ok = np.all(np.isfinite(e), axis=0)
    if not np.any(ok) or e.shape[0] < 3:
        return None
    e = e[:, ok]
    cv = np.std(e, axis=0, ddof=1) / np.mean(e, axis=0)
    inflation = np.mean(1 / e ** 2, axis=0) * np.mean(e ** 2, axis=0)
    return [float(np.median(cv)), float(np.median(inflation))]


def analyse(args):
    rng = np.random.default_rng(20261221)
    results = {"lengths": LENGTHS, "figures": {}}
    for figure in args.figures:
        rows = stretches(args, figure)
        if not rows:
            continue
        seeds = sorted({r["seed"] for r in rows})
        interior = [i for i, w in enumerate(rows[0]["wall_adjacent"]) if not w]
        fig = {"seeds": len(seeds), "table": {},
               "runs": sorted({(r["file"].split("/")[-1], r["seed"]) for r in rows})}
        for L in LENGTHS:
            at = [r for r in rows if r["length"] == L]
            if not at:
                continue
            entry = {}
            for method, runs in (("seeds", [r for r in at if r["stretch"] == 0]), ("stretches", at)):
                if len(runs) < 3:
                    continue
                groups = [r["seed"] for r in runs] if method == "seeds" else [r["seed"] for r in runs]
                if method == "seeds":  # each run its own group
                    groups = list(range(len(runs)))
                cell = {"runs": len(runs), "se_spread": {}}
                for q in PROFILE + ["energy_balance_residual"]:
                    if q not in runs[0]["strips"]:
                        continue
                    v = np.array([[np.nan if x is None else x for x in r["strips"][q][0]] for r in runs])[:, interior]
                    e = np.array([[np.nan if x is None else x for x in r["strips"][q][1]] for r in runs])[:, interior]
                    if not np.any(np.nan_to_num(e) > 0):
                        continue
                    cell[q] = ratio(v, e, groups, rng)
                    cell["se_spread"][q] = se_spread(e)
                    if method == "stretches":
                        cell.setdefault("by_position", {})[q] = by_position(v, e, groups, rng)
                for q in GLOBAL:
                    if runs[0]["global"].get(q) is None:
                        continue
                    v = np.array([[r["global"][q][0]] for r in runs], dtype=float)
                    e = np.array([[np.nan if r["global"][q][1] is None else r["global"][q][1]] for r in runs])
                    cell[q] = ratio(v, e, groups, rng)
                    cell["se_spread"][q] = se_spread(e)
                    # the same runs' classical batch means (16 batches, md_error_calibration):
                    # model-free where the batches (L/16) outlast every correlation
                    if L >= 16000 and all((r.get("batch_means") or {}).get(q) for r in runs):
                        b = np.array([[r["batch_means"][q]] for r in runs])
                        cell.setdefault("batch_means", {})[q] = ratio(v, b, groups, rng)
                entry[method] = cell
            fig["table"][str(L)] = entry
        fig["persistence"] = persistence(rows)
        fig["onset"] = onset(rows)
        results["figures"][figure] = fig
    return results


def by_position(values, errors, groups, rng):
    """r where in the box: over the outer thirds of the interior strips (next to the walls) and
    over the central third, each pooled as in ratio(). A pooled r of 1 can hide errors too small
    in the middle and too large near the walls; the interior heat-flux error and the layer's
    plateau are read from the middle strips."""
    n = values.shape[1]
    third = n // 3
    middle = np.arange(third, n - third)
    outer = np.concatenate([np.arange(0, third), np.arange(n - third, n)])
    return {"outer": ratio(values[:, outer], errors[:, outer], groups, rng),
            "middle": ratio(values[:, middle], errors[:, middle], groups, rng)}


def persistence(rows):
    """Does each seed keep its own offset over its whole run? For the seeds with both halves of
    the longest length (two stretches of 16,000 of a 32,000 run), per global quantity: the
    correlation of the halves' values across the seeds, the spread of the halves' difference
    (sd/√2: one half's scatter about its seed's mean), the mean reported se of a half, and the sd
    of the seeds' means. Independent halves: correlation ~0, and the seed means spread by about
    se/√2; a mode slower than the run: a positive correlation, halves closer than their errors."""
    half = max(LENGTHS) // 2
    by_seed = {}
    for r in rows:
        if r["length"] == half and r["stretch"] in (0, 1):
            by_seed.setdefault(r["seed"], {})[r["stretch"]] = r["global"]
    pairs = [v for v in by_seed.values() if len(v) == 2]
    if len(pairs) < 4:
        return None
    out = {"seeds": len(pairs), "half_length": half}
    for q in GLOBAL:
        if any(p[k].get(q) is None or p[k][q][1] is None for p in pairs for k in (0, 1)):
            continue
        a = np.array([[p[0][q][0], p[1][q][0]] for p in pairs])
        se = float(np.mean([[p[0][q][1], p[1][q][1]] for p in pairs]))
        out[q] = {"correlation": float(np.corrcoef(a[:, 0], a[:, 1])[0, 1]),
                  "half_scatter": float(np.std(a[:, 0] - a[:, 1], ddof=1) / math.sqrt(2.0)),
                  "half_se": se, "seed_mean_sd": float(np.std(a.mean(axis=1), ddof=1))}
    return out


def onset(rows):
    """Are the first stretches (right after the equilibration) independent stationary runs like
    the later ones? Per length up to 8,000 and global quantity: the first stretches' scatter over
    the seeds against the later stretches' scatter (their ratio and the one-sided F-test's p-value
    for "the first scatter less": the seeds still share their start), and the distance of the
    first stretches' mean from the later ones' in the first mean's standard errors (a transient
    all seeds share). The "seeds" rows of the table use the first stretches alone."""
    from scipy import stats
    out = {}
    for L in [L for L in LENGTHS if L <= 8000]:
        first = [r["global"] for r in rows if r["length"] == L and r["stretch"] == 0]
        later = [r["global"] for r in rows if r["length"] == L and r["stretch"] > 0]
        if len(first) < 4 or len(later) < 4:
            continue
        entry = {"first": len(first), "later": len(later)}
        for q in GLOBAL:
            f = [g[q][0] for g in first if g.get(q) is not None]
            l = [g[q][0] for g in later if g.get(q) is not None]
            if len(f) < 4 or len(l) < 4:
                continue
            sf, sl = float(np.std(f, ddof=1)), float(np.std(l, ddof=1))
            if not sl > 0:
                continue
            p = float(stats.f.cdf((sf / sl) ** 2, len(f) - 1, len(l) - 1))
            z = float((np.mean(f) - np.mean(l)) / (sl / math.sqrt(len(f))))
            entry[q] = {"scatter_ratio": sf / sl, "p_less": p, "mean_offset_se": z}
        out[str(L)] = entry
    return out or None


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--runs", default=os.path.join(ROOT, "out", "calibration"))
    parser.add_argument("--more-runs", nargs="*", default=[],
                        help="further directories of run files (figN-seedS.h5) to analyse")
    parser.add_argument("--figures", nargs="+", default=["fig2", "fig5", "fig7", "fig8c"])
    parser.add_argument("--seeds", type=int, default=8, help="long runs per scene")
    parser.add_argument("--first-seed", type=int, default=1,
                        help="the first long run's number (its scene seed is 1000 + it)")
    parser.add_argument("--short-seeds", type=int, default=0, help="short runs per scene")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--report-only", action="store_true", help="analyse the existing run files")
    parser.add_argument("--output", default=os.path.join(ROOT, "docs", "accuracy", "calibration.json"))
    args = parser.parse_args()
    if not args.report_only:
        run_seeds(args)
    results = analyse(args)
    with open(args.output + ".tmp", "w") as f:
        json.dump(results, f, indent=1)
    os.replace(args.output + ".tmp", args.output)
    for figure, fig in results["figures"].items():
        if fig.get("persistence"):
            p = fig["persistence"]
            print(f"{figure}: persistence over the two halves ({p['half_length']} each) of "
                  f"{p['seeds']} seeds:")
            for q, v in p.items():
                if isinstance(v, dict):
                    print(f"  {q}: correlation {v['correlation']:+.2f}, half scatter "
                          f"{v['half_scatter']:.3g} against its se {v['half_se']:.3g}, seed means' "
                          f"sd {v['seed_mean_sd']:.3g}")
        for L, entry in (fig.get("onset") or {}).items():
            parts = [f"{q} {v['scatter_ratio']:.2f} (p {v['p_less']:.3f}, mean {v['mean_offset_se']:+.1f} se)"
                     for q, v in entry.items() if isinstance(v, dict)]
            print(f"{figure}: first stretches of {L} ({entry['first']}) against later ones "
                  f"({entry['later']}), scatter ratio: " + ", ".join(parts))
        for L, entry in fig["table"].items():
            cell = entry.get("stretches") or {}
            if cell.get("batch_means"):
                parts = [f"{q} {cell[q][0]:.2f} / {v[0]:.2f}" for q, v in cell["batch_means"].items()]
                print(f"{figure}: {L} stretches, r of the model / of batch means of {int(L) // 16}: "
                      + ", ".join(parts))
        print(f"{figure} ({fig['seeds']} seeds): reported/actual")
        for L, entry in fig["table"].items():
            for method, cell in entry.items():
                parts = [f"{q} {v[0]:.2f}" for q, v in cell.items() if q not in ("runs", "se_spread", "by_position", "batch_means")]
                print(f"  {L:>6} {method:9s} ({cell['runs']:3d} runs): " + ", ".join(parts))


if __name__ == "__main__":
    main()
