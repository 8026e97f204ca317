#!/usr/bin/python3
"""What accuracy costs: work-precision measurements of every part, in docs/accuracy-vs-time.md.

    /usr/bin/python3 bench/accuracy_vs_time.py --build build          # everything (~15 min)
    /usr/bin/python3 bench/accuracy_vs_time.py --build build --quick  # small, for a check

Measures, on this machine:
  1. BVP: error (against a converged reference) and the solver's own error estimate versus wall
     time, per collocation order and tolerance, for the paper's Figure 8 cases and two hard cases
     (from bench_bvp, Google Benchmark medians).
  2. Heat flux from profiles: the theory's q_x error from the second-order differences versus the
     strip width (profiles cut from a BVP solution, whose own q is exact), and the detected
     Knudsen-layer edge and its spread versus the noise of the input and the number of strips
     (a planted layer of known depth).
  3. MD: standard errors of T, nu, q, of the interior heat-flux error and of the Knudsen-layer
     thickness versus collisions per particle and wall time, for nu_bar = 0.05 and 0.15 between
     thermal walls at T_H/T_C = 2 (e = 1, L/d = 35); whether they fall as 1/sqrt(t); and the cost
     of each measurement when it is switched on.
and writes the guide at the top from those fits. Figures (PNG) and the raw results
(docs/accuracy/results.json) go beside the report. Every number in the report comes from this
run; rerun the command to regenerate it.
"""
import argparse
import concurrent.futures
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(command, **kw):
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    if result.returncode != 0:
        raise RuntimeError(f"{' '.join(command)}: status {result.returncode}\n{result.stderr[-2000:]}")
    return result.stdout, result.stderr


def read_csv(path):
    with open(path) as f:
        lines = [l for l in f if l.strip() and not l.startswith("#")]
    names = [n.strip() for n in lines[0].split(",")]
    data = np.array([[float(v) for v in l.split(",")] for l in lines[1:]])
    return {n: data[:, i] for i, n in enumerate(names)}


def write_csv(path, columns):
    names = list(columns)
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        for row in zip(*[columns[n] for n in names]):
            f.write(",".join(repr(float(v)) for v in row) + "\n")


def fit_power(t, y):
    """y = a t^p by least squares in logs: returns (a, p)."""
    p, log_a = np.polyfit(np.log(t), np.log(y), 1)
    return math.exp(log_a), p


# ------------------------------------------------------------------------------------------ BVP

def plot_bvp(rows, out):
    """bvp.png: (a) true error against wall time, one line per case and collocation order (colour:
    the case, marker: the order; both named in the legends), (b) the solver's estimate against
    the true error. From the rows of bvp_section (also redrawn by --report-only)."""
    from matplotlib.lines import Line2D
    cases = {}
    for r in rows:
        parts = r["name"].split("/")
        case = f"{parts[0]}/{parts[1]}"
        order = next((int(p[len("order"):]) for p in parts if p.startswith("order")), None)
        tol = next((float(p[len("tol"):]) for p in parts if p.startswith("tol")), None)
        r.update(case=case, order=order, tol=tol)
        cases.setdefault(case, []).append(r)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6))
    markers = {4: "o", 6: "s", 8: "^", 10: "D"}
    colours = {}
    for case, rs in sorted(cases.items()):
        colour = colours.setdefault(case, f"C{len(colours)}")
        for order in (4, 6, 8, 10):
            sel = sorted((r for r in rs if r["order"] == order and r["ok"]), key=lambda r: r["time_ms"])
            if sel:
                axes[0].loglog([r["time_ms"] for r in sel], [max(r["error"], 1e-16) for r in sel],
                               marker=markers[order], color=colour, linestyle="-", alpha=0.8)
        for r in rs:
            if r["ok"] and r["error"] and r["estimate"]:
                axes[1].loglog(r["error"], r["estimate"], markers[r["order"]], color=colour)
    axes[0].set_xlabel("wall time (ms)")
    axes[0].set_ylabel("true error (max relative, T and ν)")
    low, high = axes[0].get_ylim()
    axes[0].set_ylim(low / 1e3, high * 10)  # room for the legends below and above the data
    case_legend = axes[0].legend(
        [Line2D([], [], color=c) for c in colours.values()], list(colours), fontsize=6,
        loc="upper right", title="case (colour)", title_fontsize=6)
    axes[0].add_artist(case_legend)
    orders = [o for o in (4, 6, 8, 10) if any(r["order"] == o for r in rows)]
    axes[0].legend([Line2D([], [], color="gray", marker=markers[o], linestyle="-") for o in orders],
                   [f"collocation order {o}" for o in orders], fontsize=6, loc="lower left",
                   title="order (marker)", title_fontsize=6)
    tolerances = sorted({r["tol"] for r in rows if r.get("tol")}, reverse=True)
    axes[0].set_title("(a)  BVP: true error against wall time; a point per tolerance ("
                      + ", ".join(f"{t:g}" for t in tolerances) + ")", loc="left", fontsize=9)
    lo, hi = 1e-15, 1e-2
    axes[1].plot([lo, hi], [lo, hi], "k--", linewidth=0.8, label="estimate = true error")
    axes[1].set_xlabel("true error")
    axes[1].set_ylabel("the solver's error estimate")
    axes[1].legend([Line2D([], [], color="gray", marker=markers[o], linestyle="none") for o in orders]
                   + [Line2D([], [], color="black", linestyle="--", linewidth=0.8)],
                   [f"collocation order {o}" for o in orders] + ["estimate = true error"],
                   fontsize=6, loc="upper left", title="marker: order; colour: case, as in (a)",
                   title_fontsize=6)
    axes[1].set_title("(b)  above the dashed line the estimate bounds the true error", loc="left",
                      fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "bvp.png"), dpi=120)
    plt.close(fig)


def bvp_section(args, out):
    binary = os.path.join(args.build, "bench", "bench_bvp")
    repetitions = 3 if args.quick else 7
    # the collocation runs only (NAME/orderK/tolT), not bench_bvp's multiple shooting
    stdout, _ = run([binary, f"--benchmark_repetitions={repetitions}",
                     "--benchmark_report_aggregates_only=true", "--benchmark_format=json",
                     "--benchmark_filter=" + ("fig8" if args.quick else "") + ".*/order[0-9]+/"])
    data = json.loads(stdout)
    rows = []
    for b in data["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        # names like "fig8a/garzo-dufty/order6/tol1e-06" (see bench/bvp_benchmark.cpp)
        name = b["run_name"]
        rows.append(dict(name=name, time_ms=b["real_time"] * {"ns": 1e-6, "us": 1e-3, "ms": 1}[b["time_unit"]],
                         error=b.get("error"), estimate=b.get("estimate"), ok=b.get("ok", 1),
                         nodes=b.get("nodes")))
    plot_bvp(rows, out)
    honest = [r for r in rows if r["ok"] and r["error"] is not None and r["estimate"] is not None]
    bounded = sum(1 for r in honest if r["estimate"] >= r["error"])
    return dict(rows=rows, bounded=bounded, compared=len(honest), repetitions=repetitions)


# ------------------------------------------------------------------------- heat flux from profiles

def strip_profile(knudsen, work, theory, nu_bar, e, ratio, strips):
    """A BVP solution (tol 1e-10) at the centres of the interior strips of `strips` strips."""
    path = os.path.join(work, f"bvp-{theory}-{e}-{strips}.csv")
    run([knudsen, "bvp", "--theory", theory, "--nu-bar", str(nu_bar), "--e", str(e), "--ratio",
         str(ratio), "--L-over-d", "35", "--tol", "1e-10", "--points", str(2 * strips + 1), "-o", path])
    b = read_csv(path)
    keep = [k for k in range(len(b["x"])) if k % 2 == 1 and 3 <= k <= 2 * strips - 3]
    return {"x": b["x"][keep], "nu": b["nu"][keep], "T": b["T"][keep], "q": b["q"][keep]}


def flux_error(knudsen, work, profile, theory, e):
    path = os.path.join(work, "p.csv")
    write_csv(path, profile)
    out, _ = run([knudsen, "flux", "--theory", theory, "--e", str(e), "--L-over-d", "35", "--input", path])
    lines = [l for l in out.splitlines() if l and not l.startswith("#")]
    names = lines[0].split(",")
    column = names.index("q_error_percent")
    return np.array([float(l.split(",")[column]) for l in lines[1:]])


def layer(knudsen, work, profile, e=1.0, theory="jenkins"):
    path = os.path.join(work, "l.csv")
    write_csv(path, profile)
    out, _ = run([knudsen, "layer", "--theory", theory, "--e", str(e), "--L-over-d", "35",
                  "--input", path, "--json"])
    return json.loads(out)


def profiles_section(args, out, work):
    knudsen = args.knudsen
    # (a) the differences' error vs strip width, on BVP solutions
    widths = []
    strip_counts = [10, 15, 20, 30, 45, 60, 90] if not args.quick else [10, 20, 30]
    for theory, e, ratio in (("jenkins", 1.0, 2.0), ("garzo-dufty", 0.9, 2.0)):
        for strips in strip_counts:
            p = strip_profile(knudsen, work, theory, 0.1, e, ratio, strips)
            err = flux_error(knudsen, work, p, theory, e)
            big = np.abs(p["q"]) >= 0.2 * np.max(np.abs(p["q"]))  # away from q = 0
            # The interior (fixed x in [0.25, 0.75]) and the two end points, apart: the end points
            # (one-sided differences) move towards the walls as the strips narrow.
            interior = big & (np.abs(p["x"] - 0.5) <= 0.25)
            ends = big & ((p["x"] == p["x"][0]) | (p["x"] == p["x"][-1]))
            widths.append(dict(theory=theory, e=e, strips=strips, width=1.0 / strips,
                               max_error=float(np.max(np.abs(err[interior]))),
                               end_error=float(np.max(np.abs(err[ends]))) if ends.any() else None))
    # (b) the planted layer: the theory off by 50% e^{-s/0.05} near the cold wall (edge at
    # 0.05 ln 10 = 0.115 for the 5-point threshold), noise of q at several levels
    rng = np.random.default_rng(7)
    noise_rows = []
    draws = 10 if args.quick else 40
    for strips in ([30] if args.quick else [20, 30, 45, 60]):
        base = strip_profile(knudsen, work, "jenkins", 0.05, 1.0, 2.0, strips)
        s = base["x"]
        q_true = base["q"] / (1.0 + 0.5 * np.exp(-s / 0.05))
        for level in ([0.01, 0.03] if args.quick else [0.0025, 0.005, 0.01, 0.02, 0.03, 0.04]):
            edges, uncertainties, found = [], [], 0
            for _ in range(draws):
                p = dict(base)
                p["q"] = q_true + level * np.abs(q_true) * rng.standard_normal(len(s))
                p["q_se"] = level * np.abs(q_true)
                j = layer(knudsen, work, p)
                cold = j["walls"]["cold"]
                if cold["error_edge"] is not None:
                    found += 1
                    edges.append(cold["error_edge"])
                    uncertainties.append(cold["error_edge_uncertainty"])
            noise_rows.append(dict(strips=strips, noise=level, found=found, draws=draws,
                                   mean=float(np.mean(edges)) if edges else None,
                                   spread=float(np.std(edges, ddof=1)) if len(edges) > 1 else None,
                                   reported=float(np.median(uncertainties)) if uncertainties else None))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for theory in ("jenkins", "garzo-dufty"):
        rows = [w for w in widths if w["theory"] == theory]
        axes[0].loglog([w["width"] for w in rows], [w["max_error"] for w in rows], "o-",
                       label=f"{theory}, e = {rows[0]['e']:g}")
    w0 = widths[0]["width"]
    axes[0].loglog([w0, w0 / 9], [widths[0]["max_error"], widths[0]["max_error"] / 81], "k--",
                   linewidth=0.8, label="slope 2")
    axes[0].set_xlabel("strip width Δx/L")
    axes[0].set_ylabel("largest |q_theory − q| / |q| for 0.25 ≤ x ≤ 0.75 (%)")
    axes[0].set_title("differences' error on a BVP solution (ν̄ = 0.1, ratio 2)", fontsize=9)
    axes[0].legend(fontsize=8)
    for strips in sorted({r["strips"] for r in noise_rows}):
        rows = [r for r in noise_rows if r["strips"] == strips and r["spread"] is not None]
        axes[1].plot([100 * r["noise"] for r in rows], [r["spread"] for r in rows], "o-",
                     label=f"{strips} strips: spread over draws")
        axes[1].plot([100 * r["noise"] for r in rows], [r["reported"] for r in rows], "x:",
                     label=f"{strips} strips: reported uncertainty")
    axes[1].set_xlabel("noise in q (% of q, per strip)")
    axes[1].set_ylabel("layer edge spread (L)")
    axes[1].set_title("planted layer, edge at 0.115 L", fontsize=9)
    axes[1].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "profiles.png"), dpi=120)
    plt.close(fig)
    slopes = {}
    for theory in ("jenkins", "garzo-dufty"):
        rows = [w for w in widths if w["theory"] == theory]
        slopes[theory] = fit_power([w["width"] for w in rows], [w["max_error"] for w in rows])[1]
    return dict(widths=widths, noise=noise_rows, slopes=slopes)


# ------------------------------------------------------------------------------------------- MD

SCENE = """[system]
L_over_d = [35.0, 35.0, 35.0]
nu_bar = {nu_bar}
e = 1.0
seed = {seed}
[walls]
x_low  = {{ type = "thermal", T = 1.0 }}
x_high = {{ type = "thermal", T = 2.0 }}
[run]
equilibrate = {equilibrate}
collect = {collect}
[measure]
strips = 30
quantities = [{quantities}]
series_every = 0
"""


def md_run(knudsen, work, nu_bar, collect, equilibrate, quantities='"nu", "T", "q", "gamma", "Z"', seed=1):
    tag = f"{nu_bar}-{collect}-{seed}-{abs(hash(quantities)) % 10**6}"
    scene = os.path.join(work, f"md-{tag}.toml")
    with open(scene, "w") as f:
        f.write(SCENE.format(nu_bar=nu_bar, seed=seed, equilibrate=equilibrate, collect=collect,
                             quantities=quantities))
    csv = os.path.join(work, f"md-{tag}.csv")
    summary = os.path.join(work, f"md-{tag}.json")
    run([knudsen, "md", scene, "-o", os.path.join(work, f"md-{tag}.h5"), "--csv", csv,
         "--summary", summary, "--checkpoint", "0"])
    return csv, json.load(open(summary))


def md_row(knudsen, work, nu_bar, collect, equilibrate, seed=1):
    """One run and what the report needs of it."""
    csv, summary = md_run(knudsen, work, nu_bar, collect, equilibrate, seed=seed)
    p = read_csv(csv)
    interior = (p["x"] > 0.25) & (p["x"] < 0.75)
    j = json.loads(run([knudsen, "layer", "--input", csv, "--theory", "jenkins", "--json"])[0])
    collect_seconds = summary["wall_seconds"] * collect / (collect + equilibrate)
    row = dict(collect=collect, seed=seed, seconds=collect_seconds, N=summary["N"],
               rate=summary["collisions_per_second"],
               T_se=float(np.median(p["T_se"][interior] / p["T"][interior])),
               nu_se=float(np.median(p["nu_se"][interior] / p["nu"][interior])),
               q_se=float(np.median(np.abs(p["q_se"][interior] / p["q"][interior]))),
               interior_error=j.get("interior_error_percent"),
               interior_error_se=j.get("interior_error_uncertainty"),
               failure=j.get("error_edge_failure"),
               profile={k: p[k][interior].tolist() for k in ("T", "T_se", "nu", "nu_se", "q", "q_se")})
    for wall in ("cold", "hot"):
        w = j["walls"][wall]
        lam = w["lambda_wall"]
        row[f"{wall}_edge"] = w["error_edge"]
        row[f"{wall}_edge_se_lambda"] = (w["error_edge_uncertainty"] / lam
                                         if w["error_edge"] is not None and lam else None)
    return row


def seed_scatter(rows):
    """Whether the block-averaged standard errors are honest: the standard deviation of each
    interior strip's value over independent seeds, over the mean reported standard error, median
    over the strips (1 when honest; below 1, the reported errors are too large; above, too small)."""
    out = {}
    for q in ("T", "nu", "q"):
        values = np.array([r["profile"][q] for r in rows])
        errors = np.array([r["profile"][q + "_se"] for r in rows])
        out[q] = float(np.median(values.std(axis=0, ddof=1) / errors.mean(axis=0)))
    return out


def md_section(args, out, work):
    knudsen = args.knudsen
    if args.quick:
        ladders = {0.05: [500, 1000, 2000], 0.15: [500, 1000, 2000]}
        replica_lengths, seeds, equilibrate = [1000], 3, 500
    else:  # long enough that the layer edges and the interior error are resolved at 3+ lengths
        ladders = {0.05: [1000, 2000, 4000, 8000, 16000, 32000, 64000],
                   0.15: [1000, 2000, 4000, 8000, 16000, 32000]}
        replica_lengths, seeds, equilibrate = [2000, 8000], 4, 2000

    def system(nu_bar):
        rows = [md_row(knudsen, work, nu_bar, c, equilibrate) for c in ladders[nu_bar]]
        replicas = {}
        for length in replica_lengths:
            same = [r for r in rows if r["collect"] == length][:1]
            same += [md_row(knudsen, work, nu_bar, length, equilibrate, seed=s)
                     for s in range(2, seeds + 1)]
            replicas[str(length)] = seed_scatter(same)
        return dict(nu_bar=nu_bar, rows=rows, seed_scatter=replicas, seeds=seeds)


    # the two systems side by side, one core each (each run is single-threaded)
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        systems = list(pool.map(system, (0.05, 0.15)))
    for s_ in systems:
        for r in s_["rows"]:
            r.pop("profile", None)
    # cost of each measurement (nu_bar = 0.05), median of repeats of short runs
    repeats = 1 if args.quick else 3
    short = 200 if args.quick else 1000
    sets = [("none", ""), ("nu", '"nu"'), ("nu, T", '"nu", "T"'), ("nu, T, q", '"nu", "T", "q"'),
            ("nu, T, q, gamma", '"nu", "T", "q", "gamma"'), ("all (+ Z)", '"nu", "T", "q", "gamma", "Z"')]
    costs = []
    for label, quantities in sets:
        rates = [md_run(knudsen, work, 0.05, short, 100, quantities, seed=s)[1]["collisions_per_second"]
                 for s in range(1, repeats + 1)]
        costs.append(dict(measurements=label, rate=statistics.median(rates), rates=rates))
    # fits: se = a t^p
    fits = {}
    for system in systems:
        rows = system["rows"]
        t = [r["seconds"] for r in rows]
        for key in ("T_se", "nu_se", "q_se", "interior_error_se", "cold_edge_se_lambda", "hot_edge_se_lambda"):
            pts = [(r["seconds"], r[key]) for r in rows if r.get(key)]
            if len(pts) >= 3:
                a, p = fit_power([x for x, _ in pts], [y for _, y in pts])
                fits[f"{system['nu_bar']}/{key}"] = dict(a=a, p=p)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for k, system in enumerate(systems):
        rows = system["rows"]
        t = [r["seconds"] for r in rows]
        for key, label, marker in (("T_se", "T (relative)", "o"), ("nu_se", "ν (relative)", "s"),
                                   ("q_se", "q (relative)", "^")):
            axes[k].loglog(t, [r[key] for r in rows], marker + "-", label=label)
        pts = [(r["seconds"], r["interior_error_se"] / 100) for r in rows if r.get("interior_error_se")]
        if pts:
            axes[k].loglog(*zip(*pts), "d-", label="interior q error (points / 100)")
        t0, t1 = t[0], t[-1]
        y0 = rows[0]["T_se"]
        axes[k].loglog([t0, t1], [y0, y0 * math.sqrt(t0 / t1)], "k--", linewidth=0.8, label="1/√t")
        axes[k].set_xlabel("wall time of data collection (s, one core)")
        axes[k].set_ylabel("standard error (median over interior strips)")
        axes[k].set_title(f"MD, ν̄ = {system['nu_bar']}, walls 1:2, e = 1, N = {rows[0]['N']}", fontsize=9)
        axes[k].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "md.png"), dpi=120)
    plt.close(fig)
    return dict(systems=systems, costs=costs, fits=fits, equilibrate=equilibrate, short=short, estimator="model",
                repeats=repeats, parallel=2)


# ----------------------------------------------------------------------------------------- report

def needed_seconds(fit, target):
    """Seconds of data collection for a standard error `target` from se = a t^p (p < 0)."""
    if not fit or fit["p"] >= 0:
        return None
    return (target / fit["a"]) ** (1.0 / fit["p"])


CALIBRATION_PROFILE = ["nu", "T", "q", "q_kin", "q_coll", "gamma"]
CALIBRATION_GLOBAL = ["T_mean", "Z", "pressure", "collision_rate", "heat_flux_wall_low",
                      "heat_flux_wall_high", "dissipation_rate"]


def calibration_lines(accuracy_dir):
    """Section 3a from accuracy/calibration.json (bench/calibrate_errors.py), if present."""
    path = os.path.join(accuracy_dir, "calibration.json")
    if not os.path.exists(path):
        return []
    c = json.load(open(path))
    L = ["### 3a. Are the standard errors right? Reported against the scatter of independent seeds", ""]
    L.append("From `/usr/bin/python3 bench/calibrate_errors.py --build build --runs out/calibration` "
             "(accuracy/calibration.json): each scene run with independent seeds, each for the "
             "scene's equilibration (Figs. 5 and 8c: 30,000 and 50,000 collisions per particle, "
             "`CALIBRATION_EQUILIBRATE` in the script: after the scenes' 10,000 their first stretch "
             "still relaxes alike in every seed, docs/md.md) and then 32,000 collisions per particle "
             "with 16,384 blocks; from "
             "every run the stretches of 2,000 … 32,000 collisions per particle are cut, the first of "
             "each length being exactly a run of that length with the default 1,024 blocks, and the "
             "engine's own `compute_results` gives each stretch's values and errors "
             "(bench/md_error_calibration). Cell: r = √(mean reported se² / variance over the runs), "
             "pooled over the interior strips for profiles; 1 when the errors are right, the issue's "
             "goal 0.8–1.25. In brackets r ± its standard error, a jackknife over seeds (deleting one seed at a time keeps "
             "the correlation between the strips of one run). **seeds**: the first stretch of each "
             "seed (independent runs of that length); **stretches**: every stretch of every seed "
             "(at the short lengths many more runs; consecutive stretches are nearly independent, the "
             "system's correlation times being tens to hundreds of collisions per particle).")
    L.append("")

    def verdict(v):
        """inside 0.8–1.25; consistent (outside, but its ±1 sd interval reaches the range); outside"""
        r, lo, hi = v
        if 0.8 <= r <= 1.25:
            return "inside"
        if math.isfinite(lo) and math.isfinite(hi) and lo <= 1.25 and hi >= 0.8:
            return "consistent"
        return "outside"

    def cell(v):
        if v is None:
            return "—"
        r, lo, hi = v
        flag = {"inside": "", "consistent": " (?)", "outside": " ⚠"}[verdict(v)]
        return f"{r:.2f} [{lo:.2f}–{hi:.2f}]{flag}"

    for title, names in (("profiles (interior strips)", CALIBRATION_PROFILE),
                         ("global quantities", CALIBRATION_GLOBAL)):
        L.append(f"**{title}**")
        L.append("")
        L.append("| scene | collisions per particle | runs | " + " | ".join(names) + " |")
        L.append("|---|---|---|" + "---|" * len(names))
        for figure, fig in c["figures"].items():
            for length, entry in fig["table"].items():
                for method in ("seeds", "stretches"):
                    cellset = entry.get(method)
                    if not cellset or (method == "stretches" and cellset["runs"] == entry.get("seeds", {}).get("runs")):
                        continue
                    L.append(f"| {figure} ({fig['seeds']} seeds) | {int(length):,} ({method}) | "
                             f"{cellset['runs']} | " + " | ".join(cell(cellset.get(q)) for q in names) + " |")
        L.append("")
    counts = {}  # over the cells of the tables above (a stretches row equal to its seeds row: once)
    for fig in c["figures"].values():
        for entry in fig["table"].values():
            for method, cellset in entry.items():
                if method == "stretches" and cellset["runs"] == entry.get("seeds", {}).get("runs"):
                    continue
                for q, v in cellset.items():
                    if not isinstance(v, list) or q not in CALIBRATION_PROFILE + CALIBRATION_GLOBAL:
                        continue
                    key = (method, "profile" if q in CALIBRATION_PROFILE else "global")
                    counts.setdefault(key, {"inside": 0, "consistent": 0, "outside": 0})
                    counts[key][verdict(v)] += 1
    L.append("Cells by verdict: *inside* 0.8–1.25; *consistent* (?): outside, but within one "
             "standard error of the range (with 8–10 seeds a single global quantity's r has a "
             "sampling spread of about ±25%, so one seed-row cell cannot settle it); *outside* ⚠: "
             "its ±1 sd interval misses the range.")
    L.append("")
    L.append("| cells | inside | consistent (?) | outside ⚠ |")
    L.append("|---|---|---|---|")
    for (method, kind), n in sorted(counts.items()):
        L.append(f"| {kind}, {method} | {n['inside']} | {n['consistent']} | {n['outside']} |")
    L.append("")
    position_names = ["nu", "T", "q"]
    rows = []
    for figure, fig in c["figures"].items():
        for length, entry in fig["table"].items():
            bp = (entry.get("stretches") or {}).get("by_position")
            if not bp or int(length) > 8000:
                continue
            rows.append(f"| {figure} | {int(length):,} | {entry['stretches']['runs']} | " + " | ".join(
                "—" if not bp.get(q) else f"{cell(bp[q]['outer'])} / {cell(bp[q]['middle'])}"
                for q in position_names) + " |")
    if rows:
        L.append("**Where in the box.** r over the outer thirds of the interior strips (next to the "
                 "walls) / over the central third, from every stretch (the lengths with the most "
                 "runs). A pooled r of 1 can hide errors too small in the middle and too large near "
                 "the walls, and the interior heat-flux error and the layer's plateau are read from "
                 "the middle. (Before q's errors came from the energy balance, md/src/results.cpp, "
                 "Fig. 2's q at 2,000 read 0.93 / 0.74, Fig. 5's 0.92 / 0.73, Fig. 7's 0.92 / 0.84.)")
        L.append("")
        L.append("| scene | collisions per particle | runs | " + " | ".join(position_names) + " |")
        L.append("|---|---|---|" + "---|" * len(position_names))
        L += rows
        L.append("")
    batch_names = ["T_mean", "pressure", "collision_rate", "heat_flux_wall_low",
                   "heat_flux_wall_high", "dissipation_rate"]
    rows = []
    for figure, fig in c["figures"].items():
        for length, entry in fig["table"].items():
            cellset = entry.get("stretches") or {}
            bm = cellset.get("batch_means")
            if not bm:
                continue
            rows.append(f"| {figure} | {int(length):,} | {cellset['runs']} | " + " | ".join(
                "—" if q not in bm or q not in cellset else f"{cellset[q][0]:.2f} / {bm[q][0]:.2f}"
                for q in batch_names) + " |")
    if rows:
        L.append("**The model against batch means.** r of the reported errors / r of classical "
                 "batch means on the same stretches (16 batches, se = sd/4; "
                 "bench/md_error_calibration), at the lengths whose batches (1,000 and 2,000 "
                 "collisions per particle) outlast the systems' correlation times. Where the two "
                 "agree and both miss 1, the runs' own fluctuations and their scatter disagree: "
                 "the data, not the model.")
        L.append("")
        L.append("| scene | collisions per particle | runs | " + " | ".join(batch_names) + " |")
        L.append("|---|---|---|" + "---|" * len(batch_names))
        L += rows
        L.append("")
    spread_names = ["nu", "T", "q", "q_coll", "T_mean", "Z", "heat_flux_wall_low"]
    rows = []
    for figure, fig in c["figures"].items():
        for length, entry in fig["table"].items():
            sp = (entry.get("seeds") or {}).get("se_spread")
            if not sp:
                continue
            rows.append(f"| {figure} | {int(length):,} | {entry['seeds']['runs']} | " + " | ".join(
                "—" if not sp.get(q) else f"{100 * sp[q][0]:.0f}% ({sp[q][1]:.2f})"
                for q in spread_names) + " |")
    if rows:
        L.append("**How much one run's error bar varies from run to run.** The coefficient of "
                 "variation of the reported se over the seeds' independent runs (median over the "
                 "interior strips), and in brackets E[1/se²]·E[se²] — 1 when every run reports the "
                 "same; a χ² dividing each deviation by its own run's se is inflated by it, which is "
                 "why `knudsen combine` pools the runs' variances before dividing (docs/md.md). r "
                 "above says whether the errors are right on average; this says how far one run's "
                 "can be off.")
        L.append("")
        L.append("| scene | collisions per particle | runs | " + " | ".join(spread_names) + " |")
        L.append("|---|---|---|" + "---|" * len(spread_names))
        L += rows
        L.append("")
    return L


def layer_cost_lines(accuracy_dir):
    """Section 3b from accuracy/layer-cost.json (bench/layer_cost.py), if present."""
    path = os.path.join(accuracy_dir, "layer-cost.json")
    if not os.path.exists(path):
        return []
    c = json.load(open(path))
    L = ["### 3b. What a Knudsen-layer edge costs", "", "![layer edge cost](accuracy/layer-cost.png)", ""]
    L.append("From `/usr/bin/python3 bench/layer_cost.py --build build --runs out/calibration` "
             "(accuracy/layer-cost.json): the stretches of section 3a's runs through `knudsen layer "
             "--theory jenkins` (the change-point detector), also with 2 or 3 adjacent strips "
             "merged (15 and 10 strips of the same collisions; finer strips would need new runs). MD time = pair collisions of the "
             "stretch / the engine's speed measured on this machine for the scene "
             + ", ".join(f"({k}: {v['speed'] / 1e6:.2f} M pair collisions/s, N = {v['N']:,}; "
                         f"{v.get('speed_source', 'measured')})" for k, v in c["figures"].items())
             + "; every row is a set of runs of that length, nothing extrapolated. "
             "*reported sd*: the median of the detector's 1-sd edge uncertainties (where its interval "
             "is closed); *scatter*: the standard deviation of the detected edges over the runs.")
    L.append("")
    L.append("| scene | wall | strips | collisions per particle | MD time | edges found | reported sd (L) | "
             "reported sd (λ_wall) | scatter of edges (L) | open intervals |")
    L.append("|---|---|---|---|---|---|---|---|---|---|")
    f = lambda v, d=3: "—" if v is None else f"{v:.{d}f}"  # noqa: E731
    for figure, fig in c["figures"].items():
        for r in fig["table"]:
            lam = (r["reported_sd"] / r["lambda_wall"]) if r["reported_sd"] and r["lambda_wall"] else None
            L.append(f"| {figure} | {r['wall']} | {r['strips']} | {r['length']:,} | {r['md_seconds']:.0f} s | "
                     f"{r['found']}/{r['runs']} | {f(r['reported_sd'])} | {f(lam, 2)} | "
                     f"{f(r['scatter_sd'])} | {r['open_intervals']} |")
    L.append("")
    return L


def report(results, path, quick):
    b, p, m = results["bvp"], results["profiles"], results["md"]
    L = []
    L.append("# What accuracy costs")
    L.append("")
    measured = results.get("measured", {})
    when = (", ".join(f"{k} {v}" for k, v in measured.items()) if measured else results["date"])
    L.append(f"Generated by `/usr/bin/python3 bench/accuracy_vs_time.py --build build{' --quick' if quick else ''}` "
             f"on this machine (measured: {when}; load average at start {results['load']:.2f}); do not "
             "edit by hand. Figures and raw numbers (`accuracy/results.json`) beside this file.")
    L.append("")
    L.append("## Guide: how long to run")
    L.append("")
    L.append("Data-collection time on one core, from the fits of the MD standard errors below "
             "(se = a·t^p) at the paper's L/d = 35 between walls 1:2 at e = 1; add the equilibration "
             "(a few thousand collisions per particle). With N cores, N independent runs (different "
             "seeds) each 1/N as long give the same standard errors when averaged with `knudsen combine`, "
             "as long as each run's own errors are right; where they are too small (T on short runs), "
             "combine scales them up to the runs' scatter (docs/md.md). "
             "The layer-edge and interior-error uncertainties are propagated from the profiles' "
             "reported standard errors, which section 3 tests against the scatter of independent "
             "seeds (T's are too small on short runs, q's too large).")
    L.append("")
    if m.get("estimator") != "model":
        L.append("*The fits below are of runs measured with the previous standard-error estimator "
                 "(section 3c): its q errors were too large by about 1.5–2.6×, so the q rows "
                 "overstate the time a q target needs by about that factor squared; section 3a "
                 "calibrates the current estimator.*")
        L.append("")
    L.append("| goal | ν̄ = 0.05 | ν̄ = 0.15 |")
    L.append("|---|---|---|")

    def cell(nu, key, target, scale=1.0):
        rows = next(s for s in m["systems"] if s["nu_bar"] == nu)["rows"]
        fit = m["fits"].get(f"{nu}/{key}")
        t = needed_seconds(fit, target)
        how = ""
        if t is None:  # fewer than 3 resolved lengths: 1/sqrt(t) from the longest that has one
            have = [r for r in rows if r.get(key)]
            if not have:
                return f"not resolved up to {rows[-1]['collect']:,} collisions per particle"
            last = have[-1]
            t = last["seconds"] * (last[key] / target) ** 2
            how = f"; 1/√t from the {last['collect']:,} run, the only resolved length" if len(have) == 1 \
                else "; 1/√t from the longest resolved run"
        first = next((r for r in rows if r.get(key)), None)
        if first is not None and first[key] <= target and t < first["seconds"]:
            # the fit would extrapolate below the shortest run that resolved the quantity at all
            return (f"≤ {first['seconds'] / 60:.1f} min ({first['collect']:,} collisions per particle, "
                    "the shortest run that resolves it, already meets the goal)")
        rate, N = rows[-1]["rate"], rows[-1]["N"]
        cpp = t * rate * 2 / N
        return f"{t / 60:.1f} min ({cpp:,.0f} collisions per particle{how})"

    for key, label, target in (("cold_edge_se_lambda", "layer thickness ±0.5 λ_wall, cold wall", 0.5),
                               ("hot_edge_se_lambda", "layer thickness ±0.5 λ_wall, hot wall", 0.5),
                               ("interior_error_se", "interior heat-flux error ±1 percentage point", 1.0),
                               ("T_se", "T to 0.1% per strip", 1e-3),
                               ("q_se", "q to 1% per strip", 1e-2)):
        L.append(f"| {label} | {cell(0.05, key, target)} | {cell(0.15, key, target)} |")
    L.append("")
    L.append("The layer thickness's uncertainty includes the resolution of the strips "
             "(Δx/√12 = 0.0096 L for 30 strips, 0.1 λ_wall at ν̄ = 0.05): below that, more "
             "strips, not more time, are needed (section 2).")
    L.append("")

    L.append("## 1. The boundary-value solver")
    L.append("")
    L.append(f"`build/bench/bench_bvp` medians of {b['repetitions']} repetitions; true error = largest "
             "relative error of T and ν against knudsen at tol 1e-11, order 8. The solver's own estimate "
             f"bounds the true error in {b['bounded']} of {b['compared']} solves.")
    L.append("")
    L.append("![BVP error vs time](accuracy/bvp.png)")
    L.append("")
    L.append("| case | order | tol | time | nodes | true error | estimate |")
    L.append("|---|---|---|---|---|---|---|")
    for r in sorted(b["rows"], key=lambda r: (r["case"], r["order"] or 0, -(r["tol"] or 0))):
        L.append(f"| {r['case']} | {r['order']} | {r['tol']:.0e} | {r['time_ms']:.3f} ms | "
                 f"{r['nodes'] if r['nodes'] is not None else '—'} | "
                 f"{r['error']:.1e} | {r['estimate']:.1e} |" if r["ok"] else
                 f"| {r['case']} | {r['order']} | {r['tol']:.0e} | failed | | | |")
    L.append("")
    L.append("Against scipy's solve_bvp side by side: `docs/bvp-benchmark.md`.")
    L.append("")

    L.append("## 2. Heat flux from profiles")
    L.append("")
    L.append("![profiles](accuracy/profiles.png)")
    L.append("")
    L.append("Left: BVP solutions (tol 1e-10, their own q exact) cut at the centres of the interior "
             "strips; the theory's q from the second-order differences is off by the tabulated "
             "largest error for 0.25 ≤ x ≤ 0.75 (away from q = 0), and at the two end points "
             "(one-sided differences, closer to the walls as strips narrow). Fitted slope (interior): " +
             ", ".join(f"{t} {s:.2f}" for t, s in p["slopes"].items()) + " (2 expected).")
    L.append("")
    L.append("| theory | e | strips | Δx/L | largest error, interior | at the end points |")
    L.append("|---|---|---|---|---|---|")
    for w in p["widths"]:
        end = "—" if w["end_error"] is None else f"{w['end_error']:.2e}%"
        L.append(f"| {w['theory']} | {w['e']} | {w['strips']} | {w['width']:.4f} | {w['max_error']:.2e}% | {end} |")
    L.append("")
    L.append("Right: a planted layer (the theory off by 50% e^{−s/0.05} near the cold wall; the 5-point "
             "threshold is crossed at 0.115 L) with Gaussian noise in q at the given level, re-drawn "
             "many times: the spread of the detected edge and the median reported uncertainty.")
    L.append("")
    L.append("| strips | noise in q | found | mean edge | spread (sd) | reported uncertainty |")
    L.append("|---|---|---|---|---|---|")
    for r in p["noise"]:
        f = lambda v: "—" if v is None else f"{v:.4f}"
        L.append(f"| {r['strips']} | {100 * r['noise']:.2f}% | {r['found']}/{r['draws']} | {f(r['mean'])} | "
                 f"{f(r['spread'])} | {f(r['reported'])} |")
    L.append("")

    L.append("## 3. Molecular dynamics")
    L.append("")
    L += calibration_lines(os.path.join(os.path.dirname(path), "accuracy"))
    L += layer_cost_lines(os.path.join(os.path.dirname(path), "accuracy"))
    L.append("### 3c. Standard errors against run length")
    L.append("")
    if m.get("estimator") != "model":
        L.append("*These rows were measured with the previous estimator (block averaging with the "
                 "blocking analysis' largest error, before commit f7628be), whose q errors were too "
                 "large and short runs' T errors too small — section 3a calibrates the current one. "
                 "`bench/accuracy_vs_time.py --sections md` refreshes them (about 20 minutes of one "
                 "core).*")
        L.append("")
    L.append("![MD standard errors](accuracy/md.png)")
    L.append("")
    L.append(f"Runs between thermal walls 1:2, e = 1, L/d = 35, 30 strips, all measurements (the two "
             "systems' runs side by side, one core each), "
             f"{m['equilibrate']:,} collisions per particle of equilibration then the tabulated "
             "collection; standard errors from the engine's block averaging (median over the interior "
             "strips, relative), the interior heat-flux error's and the layer edges' from "
             "`knudsen layer` (Jenkins).")
    L.append("")
    for system in m["systems"]:
        L.append(f"**ν̄ = {system['nu_bar']}** (N = {system['rows'][0]['N']:,})")
        L.append("")
        L.append("| collisions per particle | collection time | T se | ν se | q se | interior q error | edge se cold | edge se hot |")
        L.append("|---|---|---|---|---|---|---|---|")
        for r in system["rows"]:
            ie = ("—" if r["interior_error"] is None else
                  f"{r['interior_error']:+.1f} ± {r['interior_error_se']:.1f}%")
            ec = "—" if r["cold_edge_se_lambda"] is None else f"{r['cold_edge_se_lambda']:.2f} λ"
            eh = "—" if r["hot_edge_se_lambda"] is None else f"{r['hot_edge_se_lambda']:.2f} λ"
            L.append(f"| {r['collect']:,} | {r['seconds']:.1f} s | {100 * r['T_se']:.3f}% | "
                     f"{100 * r['nu_se']:.3f}% | {100 * r['q_se']:.2f}% | {ie} | {ec} | {eh} |")
        L.append("")
    L.append("Fitted exponents p of se ∝ t^p (−0.5 for independent samples):")
    L.append("")
    L.append("| quantity | ν̄ = 0.05 | ν̄ = 0.15 |")
    L.append("|---|---|---|")
    for key in ("T_se", "nu_se", "q_se", "interior_error_se", "cold_edge_se_lambda", "hot_edge_se_lambda"):
        cells = [f"{m['fits'][f'{nu}/{key}']['p']:.2f}" if f"{nu}/{key}" in m["fits"] else "—"
                 for nu in (0.05, 0.15)]
        L.append(f"| {key} | {cells[0]} | {cells[1]} |")
    L.append("")
    L.append("Are the reported standard errors honest? The standard deviation of each interior strip's "
             f"value over {m['systems'][0]['seeds']} independent seeds, divided by the mean reported "
             "standard error (median over the strips; 1 when honest, with a sampling uncertainty of "
             f"about {100 / math.sqrt(2 * (m['systems'][0]['seeds'] - 1)):.0f}% per strip):")
    L.append("")
    L.append("| system | collisions per particle | T | ν | q |")
    L.append("|---|---|---|---|---|")
    for system in m["systems"]:
        for length, r in system["seed_scatter"].items():
            L.append(f"| ν̄ = {system['nu_bar']} | {int(length):,} | {r['T']:.2f} | {r['nu']:.2f} | "
                     f"{r['q']:.2f} |")
    L.append("")
    slopes = {key: [m["fits"].get(f"{nu}/{key}", {}).get("p") for nu in (0.05, 0.15)]
              for key in ("T_se", "nu_se", "q_se")}
    def listed(key):
        return ", ".join(f"{p:.2f}" for p in slopes[key] if p is not None)

    def ratios(q):
        return ", ".join(f"{r[q]:.2f}" for s_ in m["systems"] for r in s_["seed_scatter"].values())

    L.append(f"Reading the exponents (−0.5 for independent blocks) with the seed-scatter ratios: "
             f"T and ν fall as t^({listed('T_se')}) and t^({listed('nu_se')}), with ratios "
             f"{ratios('T')} (T) and {ratios('nu')} (ν): an exponent shallower than −0.5 with "
             "ratios above 1 means the blocks of the short runs are shorter than the slowest "
             "relaxation (thermal diffusion across L), so block averaging underestimates the error "
             f"there. q falls as t^({listed('q_se')}) with ratios {ratios('q')}: ratios below 1 "
             "mean the reported q errors are too *large*. The flux in a strip carries large "
             "fluctuations whose time integral is bounded (the energy held between the strip and a "
             "wall), so consecutive blocks are anti-correlated; block averaging, which assumes "
             "independent blocks, overestimates the error, and its estimate falls as 1/t until "
             "the 1/√t part takes over. That is conservative, not wrong: the layer-edge and "
             "interior-error uncertainties derived from q_se are too wide, never too narrow, on "
             "short runs. Trust T and ν errors from runs of at least a few thousand collisions "
             "per particle; for q, the scatter of independent seeds is the better measure.")
    L.append("")
    L.append(f"Cost of each measurement (ν̄ = 0.05, walls 1:2, e = 1; median of {m['repeats']} runs of "
             f"{m['short']:,} collisions per particle; the machine's load moves these by tens of "
             "per cent — `bench/md_instructions.sh` gives load-independent instruction counts):")
    L.append("")
    L.append("| measurements on | pair collisions/s | relative |")
    L.append("|---|---|---|")
    base = m["costs"][0]["rate"]
    for c in m["costs"]:
        L.append(f"| {c['measurements']} | {c['rate'] / 1e6:.3f} M | {c['rate'] / base:.2f} |")
    L.append("")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(L) + "\n")
    os.replace(path + ".tmp", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--quick", action="store_true", help="small sizes, to check the script")
    parser.add_argument("--docs", default=os.path.join(ROOT, "docs"))
    parser.add_argument("--sections", nargs="+", default=["bvp", "profiles", "md"],
                        choices=["bvp", "profiles", "md"],
                        help="measure only these; the others are taken from the last results.json")
    parser.add_argument("--report-only", action="store_true",
                        help="rewrite the report from the last results.json, measuring nothing")
    args = parser.parse_args()
    if args.report_only:
        results = json.load(open(os.path.join(args.docs, "accuracy", "results.json")))
        if "bvp" in results:
            plot_bvp(results["bvp"]["rows"], os.path.join(args.docs, "accuracy"))
        path = os.path.join(args.docs, "accuracy-vs-time.md")
        report(results, path, args.quick)
        print(f"accuracy_vs_time.py: wrote {path}")
        return
    args.knudsen = os.path.join(args.build, "cli", "knudsen")
    out = os.path.join(args.docs, "accuracy")
    os.makedirs(out, exist_ok=True)
    started = time.time()
    results = dict(date=time.strftime("%Y-%m-%d %H:%M"), load=os.getloadavg()[0])
    previous = os.path.join(out, "results.json")
    if set(args.sections) != {"bvp", "profiles", "md"}:
        if not os.path.exists(previous):
            sys.exit(f"accuracy_vs_time.py: --sections needs an earlier {previous}")
        earlier = json.load(open(previous))
        earlier.setdefault("measured", {k: earlier["date"] for k in ("bvp", "profiles", "md")})
        results = dict(earlier, date=results["date"], load=results["load"])
    sections = dict(bvp=lambda work: bvp_section(args, out),
                    profiles=lambda work: profiles_section(args, out, work),
                    md=lambda work: md_section(args, out, work))
    with tempfile.TemporaryDirectory() as work:
        for name in args.sections:
            results[name] = sections[name](work)
            results.setdefault("measured", {})[name] = time.strftime("%Y-%m-%d %H:%M")
            print(f"accuracy_vs_time.py: {name} done ({time.time() - started:.0f} s)", flush=True)
    results["seconds"] = time.time() - started
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    path = os.path.join(args.docs, "accuracy-vs-time.md")
    report(results, path, args.quick)
    print(f"accuracy_vs_time.py: wrote {path} in {results['seconds'] / 60:.1f} min")


if __name__ == "__main__":
    main()
