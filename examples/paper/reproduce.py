#!/usr/bin/python3
"""Reproduce the paper's Figures 2-8 end to end: MD over several seeds, `knudsen layer`,
`knudsen compare`, figures, and docs/paper-reproduction.md.

    examples/paper/reproduce.py            # default: a quarter of the paper's data, 2 seeds
    examples/paper/reproduce.py --full     # the paper's data length, 4 seeds
    examples/paper/reproduce.py --figures fig7 --collect 400 --equilibrate 400 --out /tmp/x

Each figure's scene (examples/paper/figN.toml) holds the paper's parameters and run lengths. It is
run as `knudsen md scene --replicas K` (K = --seeds: 4 with --full, 2 by default): K independent
seeds, each equilibrated fully and each collecting 1/K of the scene's data length, so that the K
seeds together collect the paper's length (or --fraction of it). When knudsen was built with MPI
and mpirun exists, the seeds run under `mpirun -n --ranks` (default 2, the machine's cores) and
one figure at a time; otherwise in one process, one seed after the other, --jobs figures at a
time. Rank 0 combines the seeds with the scatter check (the combined CSV's header gives R per
quantity). The default mode scales the data collection to --fraction (and equilibration to at
most 5,000 collisions per particle, many times the thermal diffusion time across L).

Runs go to OUT/<mode>/<figure>/ (OUT defaults to out/paper, which git ignores); the figures (PNG)
and a results.json go to docs/paper/<mode>/, and docs/paper-reproduction.md is regenerated from
the results.json of every mode that has been run (--report-only: from those alone, no MD).
"""
import argparse
import concurrent.futures
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import paper_stats  # noqa: E402  (examples/paper/paper_stats.py: the statistics of the verdicts)

# What the paper says of each figure (captions and Section 4), and what we measure for it.
FIGURES = {
    "fig2": dict(caption="e = 1, ν̄ = 0.05 (1/Kn = 10.5), T_H/T_C = 2, L/d = 35",
                 paper="q_x error a few percent in the interior, rising quickly past ~10% towards "
                       "both walls; the rise and the abrupt change of dT/dx coincide with "
                       "(ℓ/λ)_wall = 2.5 at each wall; dT/dx has a local minimum at x/L = 0.75; "
                       "q_x is uniform"),
    "fig3": dict(caption="e = 1, ν̄ = 0.1 (1/Kn = 21.0), T_H/T_C = 2, L/d = 35",
                 paper="as Fig. 2: (ℓ/λ)_wall = 2.5 marks the layer at both walls"),
    "fig4": dict(caption="e = 1, ν̄ = 0.1, T_H/T_C = 14, L/d = 35",
                 paper="the two Knudsen layers have quite different thicknesses (dense cold wall, "
                       "dilute hot wall); (ℓ/λ)_wall = 2.5 still marks each"),
    "fig5": dict(caption="e = 0.99, ν̄ = 0.05, T_H/T_C = 2, L/d = 35",
                 paper="inelastic: the q_x error still rises sharply in the layers; at x/L ≈ 0.2 "
                       "the dT/dx change is subtle while the error's rise is abrupt"),
    "fig6": dict(caption="e = 0.99, ν̄ = 0.1, T_H/T_C = 14, L/d = 35",
                 paper="as Fig. 4 for an inelastic system"),
    "fig7": dict(caption="e = 0.9, ν̄ = 0.05, T_H/T_C = 1, L/d = 35",
                 paper="interior q_x error about 30% (higher-order effects), and the layers still "
                       "visible"),
    "fig8a": dict(caption="e = 0.99, ν̄ = 0.15, T_H/T_C = 1, L/d = 35",
                  paper="BVP with no-slip walls agrees excellently with MD; the Knudsen layers "
                        "cover ~20% of the domain"),
    "fig8c": dict(caption="e = 0.99, ν̄ = 0.025, T_H/T_C = 1, L_x/d = 35, L_y/d = L_z/d = 50",
                  paper="noticeable mismatch between BVP and MD; the (ℓ/λ)_wall = 2.5 lines almost "
                        "meet in the middle and the 5.0 lines cross: the layers fill the domain"),
}
THRESHOLDS = (2, 3, 5)  # percentage points: the threshold detector's sensitivity rows
THEORIES = (("jenkins", "Jenkins"), ("garzo-dufty", "Garzó–Dufty"))
ELASTIC = ("fig2", "fig3", "fig4")
# Fig. 2c's local minimum of dT/dx: the window and polynomial degree of the fit to T (the primary
# choice first, then the variations reported as its sensitivity)
SLOPE_WINDOWS = ((0.5, 0.9, 4), (0.45, 0.9, 4), (0.5, 0.88, 3), (0.4, 0.92, 5))


def figure_title(name):
    number = name[3:]
    label = {"8a": "8a, b", "8c": "8c, d"}.get(number, number)
    return f"Fig. {label}: {FIGURES[name]['caption']}"


def scaled_scene(text, collect, equilibrate):
    """The scene with its [run] lengths replaced."""
    text = re.sub(r"(?m)^equilibrate\s*=\s*\d+", f"equilibrate = {equilibrate}", text)
    return re.sub(r"(?m)^collect\s*=\s*\d+", f"collect = {collect}", text)


def run_lengths(text):
    equilibrate = int(re.search(r"(?m)^equilibrate\s*=\s*(\d+)", text).group(1))
    collect = int(re.search(r"(?m)^collect\s*=\s*(\d+)", text).group(1))
    return equilibrate, collect


def mpi_environment():
    """mpirun's environment: Open MPI refuses to run as root without these (CI runs as root)."""
    env = dict(os.environ)
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    return env


def mpi_launcher(knudsen, ranks):
    """The mpirun prefix for `ranks` ranks when this knudsen runs replicas over MPI, else None.
    Tried on a tiny scene: a knudsen built without MPI refuses to run under mpirun, and one with
    MPI says 'on N ranks'."""
    mpirun = shutil.which("mpirun")
    if ranks < 2 or mpirun is None:
        return None
    prefix = [mpirun, "--oversubscribe", "-n", str(ranks)]
    with tempfile.TemporaryDirectory() as work:
        scene = os.path.join(work, "probe.toml")
        with open(scene, "w") as f:
            f.write("[system]\nL_over_d = [8.0, 6.0, 6.0]\nnu_bar = 0.05\ne = 1.0\nseed = 1\n"
                    "[walls]\nx_low = { type = \"thermal\", T = 1.0 }\n"
                    "x_high = { type = \"thermal\", T = 1.0 }\n[run]\nequilibrate = 2\n"
                    f"collect = {2 * ranks}\n[measure]\nstrips = 4\nquantities = [\"nu\", \"T\"]\n")
        try:
            result = subprocess.run(prefix + [knudsen, "md", scene, "--replicas", str(ranks),
                                              "-o", os.path.join(work, "probe.h5"),
                                              "--csv", os.path.join(work, "probe.csv")],
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                    env=mpi_environment(), timeout=120)
        except (OSError, subprocess.TimeoutExpired):
            return None
    return prefix if result.returncode == 0 and f"on {ranks} ranks" in result.stderr else None


def run(command, log, env=None):
    with open(log, "a") as out:
        out.write("$ " + " ".join(command) + "\n")
        out.flush()
        result = subprocess.run(command, stdout=subprocess.PIPE, stderr=out, text=True, env=env)
    if result.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} failed with status {result.returncode}; see {log}")
    return result.stdout


def theories_of(layer):
    """{theory: report} from `knudsen layer --json` (one theory's report is not nested)."""
    return layer["theories"] if "theories" in layer else {layer["theory"]: layer}


def run_figure(name, args, mode_dir, docs_dir):
    """MD over the seeds, layer analysis (change-point and thresholds) and comparison for one
    figure. Returns its results record."""
    scene_text = open(os.path.join(HERE, name + ".toml")).read()
    paper_equilibrate, paper_collect = run_lengths(scene_text)
    if args.full:
        equilibrate, collect = paper_equilibrate, paper_collect
    else:
        collect = args.collect or max(1, int(round(args.fraction * paper_collect)))
        equilibrate = args.equilibrate or min(paper_equilibrate, 5000)
    work = os.path.join(mode_dir, name)
    os.makedirs(work, exist_ok=True)
    log = os.path.join(work, "log.txt")
    scene = os.path.join(work, name + ".toml")
    text = scaled_scene(scene_text, collect, equilibrate)
    knudsen = args.knudsen
    profiles = os.path.join(work, "profiles.csv")
    summary_path = os.path.join(work, "md.json")
    same_scene = os.path.exists(scene) and open(scene).read() == text
    done = (args.resume and same_scene and os.path.exists(profiles) and os.path.exists(summary_path)
            and json.load(open(summary_path)).get("replicas", 1) == args.seeds)
    interrupted = (args.resume and same_scene and not done
                   and bool(glob.glob(os.path.join(work, "run.h5.checkpoint*"))))
    if not args.resume:
        open(log, "w").close()
    with open(scene + ".tmp", "w") as f:
        f.write(text)
    os.replace(scene + ".tmp", scene)
    started = time.time()
    if not done:
        run((args.launcher or []) +
            [knudsen, "md", scene, "--replicas", str(args.seeds), "-o", os.path.join(work, "run.h5"),
             "--csv", profiles, "--summary", summary_path, "--checkpoint", "60"]
            + (["--resume"] if interrupted else []),
            log, env=mpi_environment() if args.launcher else None)
    md_seconds = (json.load(open(summary_path)).get("wall_seconds", 0.0) if done or interrupted
                  else time.time() - started)
    layer = json.loads(run([knudsen, "layer", "--input", profiles, "--theory", "both", "--json"], log))
    thresholds = {str(tau): json.loads(run([knudsen, "layer", "--input", profiles, "--theory", "both",
                                            "--json", "--edge-method", "threshold", "--threshold",
                                            str(tau)], log))
                  for tau in THRESHOLDS}
    report = os.path.join(work, "report")
    run([knudsen, "compare", "--input", profiles, "--fit-jump", "--title", figure_title(name),
         "-o", report], log)
    for figure in ("profiles.png", "bvp.png"):
        shutil.copyfile(os.path.join(report, figure), os.path.join(docs_dir, f"{name}-{figure}"))
    md = json.load(open(os.path.join(work, "md.json")))
    summary = json.load(open(os.path.join(report, "summary.json")))
    record = dict(name=name, equilibrate=equilibrate, collect=collect, seeds=args.seeds,
                  ranks=int(args.launcher[-1]) if args.launcher else 1,
                  paper_equilibrate=paper_equilibrate, paper_collect=paper_collect,
                  md_seconds=md_seconds, seconds=time.time() - started, md=md, layer=layer,
                  thresholds=thresholds, compare=summary)
    record["stats"] = derived_stats(work, knudsen)
    return record


# The change-point edge is where a departure of onset power m begins, so it is a convention of m
# (docs/knudsen-layer.md): the report shows it at m = 3 and with m free in [2, 4] beside m = 2.
SHAPES = (("m = 3", ["--onset-power", "3"]), ("m free in [2, 4]", ["--onset-power-max", "4"]))


def shape_edges(knudsen, profiles):
    """{label: Jenkins's `knudsen layer --json` report} for each onset shape of SHAPES."""
    out = {}
    for label, options in SHAPES:
        result = subprocess.run([knudsen, "layer", "--input", profiles, "--theory", "jenkins",
                                 "--json"] + options, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        if result.returncode == 0:
            out[label] = json.loads(result.stdout)
    return out


def derived_stats(work, knudsen=None):
    """What the report derives from a figure's run directory besides knudsen's own JSON: the
    scatter check of the seeds, q's uniformity, the local minimum of dT/dx, the heat-flux error
    profile near the cold wall (from compare's report/profiles.csv) and, given a knudsen, the
    edges at the other onset shapes."""
    profiles = paper_stats.read_csv(os.path.join(work, "profiles.csv"))
    x = profiles["x"]
    out = dict(scatter=paper_stats.scatter_check(os.path.join(work, "profiles.csv")),
               first_x=min(x), last_x=max(x), strip_width=(x[1] - x[0]) if len(x) > 1 else None)
    if "q" in profiles and "q_se" in profiles:
        out["q_uniform"] = paper_stats.uniformity(profiles["q"], profiles["q_se"])
        out["q_uniform"]["max_x"] = x[out["q_uniform"]["max_index"]]
    if "T_se" in profiles:
        out["slope_minimum"] = [paper_stats.slope_minimum(x, profiles["T"], profiles["T_se"],
                                                          low, high, degree)
                                for low, high, degree in SLOPE_WINDOWS]
    table = os.path.join(work, "report", "profiles.csv")
    if os.path.exists(table):
        t = paper_stats.read_csv(table)
        out["cold_error_profile"] = {
            key: [dict(x=xi, error=e, se=s)
                  for xi, e, s in zip(t["x"], t[f"q_error_percent_{key}"], t[f"q_error_se_{key}"])
                  if 0.1 - 1e-9 <= xi <= 0.3 + 1e-9]
            for key, _ in THEORIES if f"q_error_percent_{key}" in t}
    if knudsen and os.access(knudsen, os.X_OK):
        out["shapes"] = shape_edges(knudsen, os.path.join(work, "profiles.csv"))
    return out


# ---------------------------------------------------------------- the report

def fmt(value, digits=3, unit=""):
    return "—" if value is None else f"{value:.{digits}f}{unit}"


def edge_of(wall, key="error_edge"):
    """An edge of `knudsen layer` (key error_edge or dTdx_edge) in L and in λ_wall, or None when
    none was detected: dict(edge, sd, low, high, lam (λ_wall), edge_l, sd_l, low_l, high_l, p,
    method). An open interval end (or an unbounded sd) is None."""
    if wall.get(key) is None:
        return None
    # ℓ/λ_wall at the edge as knudsen layer gives it (λ_wall from the mean ν between the wall and
    # the edge: the paper's definition); the interval and sd in λ use that same λ_wall
    edge_l = wall.get(key + "_lambda") or wall[key] / wall["lambda_wall"]
    lam = wall[key] / edge_l
    low, high = (wall.get(key + "_interval") or [None, None])
    sd = wall.get(key + "_uncertainty")

    def over(v):
        return None if v is None else v / lam
    return dict(edge=wall[key], sd=sd, low=low, high=high, lam=lam, edge_l=edge_l,
                sd_l=over(sd), low_l=over(low), high_l=over(high),
                p=wall.get(key + "_p_value"), method=wall.get(key + "_method", "threshold"))


def edge_text(e, lam=True):
    """'0.218 ± 0.009 [0.204, 0.237] L (2.8 [2.6, 3.1] λ)' for an edge_of record."""
    if e is None:
        return "none"
    text = f"{e['edge']:.3f} ± {fmt(e['sd'])} [{fmt(e['low'])}, {fmt(e['high'], 3) if e['high'] is not None else 'open'}]"
    if lam:
        text += (f" ({e['edge_l']:.2f} λ, [{fmt(e['low_l'], 2)}, "
                 f"{fmt(e['high_l'], 2) if e['high_l'] is not None else 'open'}])")
    return text


def why_no_edge(wall, key="error_edge", with_p=True):
    """'no layer, p = 0.58': why `knudsen layer` reports no edge, in short (its note's first
    clause that is not about masked points or the p-value)."""
    clauses = [c.strip() for c in (wall.get(key + "_note") or "").split("; ")]
    clauses = [c.split(":")[0] for c in clauses
               if c and not c.startswith("p =") and "are left out" not in c]
    p = wall.get(key + "_p_value")
    return ", ".join(clauses[:1] + ([f"p = {p:.2g}"] if p is not None and with_p else []))


def no_edge_reason(wall, key="error_edge", with_p=True):
    """'none (no layer, p = 0.58)'."""
    why = why_no_edge(wall, key, with_p)
    return "none" + (f" ({why})" if why else "")


def figure_section(record, mode):
    name = record["name"]
    info = FIGURES[name]
    md = record["md"]
    lines = [f"### {figure_title(name)}", ""]
    lines.append(f"**Paper:** {info['paper']}.")
    lines.append("")
    seeds = record.get("seeds", 1)
    lines.append(f"Run ({mode}): {seeds} seed{'s' if seeds > 1 else ''}, each equilibrated for "
                 f"{record['equilibrate']:,} collisions per particle and collecting "
                 f"{record['collect'] / seeds:,.0f}, {record['collect']:,} together (paper: "
                 f"{record['paper_collect']:,} after {record['paper_equilibrate']:,}); "
                 f"N = {md['N']:,}; MD {record['md_seconds']:.0f} s wall time "
                 f"({record.get('ranks', 1)} rank{'s' if record.get('ranks', 1) > 1 else ''}) at "
                 f"{md['collisions_per_second'] / 1e6:.2f} M collisions/s; warnings: "
                 f"{'; '.join(w for w in md.get('warnings', []) if 'the runs scatter' not in w) or 'none'}"
                 " (the seeds' scatter check: its table above).")
    lines.append("")
    lines.append(f"![{name}: nu, T, dT/dx, q error](paper/{mode}/{name}-profiles.png)")
    lines.append("")
    theories = theories_of(record["layer"])
    lines.append("| wall | heat-flux error edge from the wall, L ± sd [95%] (λ_wall): Jenkins | "
                 "Garzó–Dufty | error decay length (λ_wall) | (ℓ/λ)_wall = 2.5 | 5.0 | "
                 "dT/dx edge (Jenkins's profile) |")
    lines.append("|---|---|---|---|---|---|---|")
    for wall in ("cold", "hot"):
        j = theories["jenkins"]["walls"][wall]
        g = theories["garzo-dufty"]["walls"][wall]
        cells = [edge_text(edge_of(w)) if edge_of(w) else no_edge_reason(w) for w in (j, g)]
        decay = j.get("error_decay_length")
        decay_cell = ("—" if decay is None else
                      f"{decay:.3f} ± {fmt(j.get('error_decay_length_uncertainty'))} "
                      f"({fmt(j.get('error_decay_length_lambda'), 2)} λ)")
        d = edge_of(j, "dTdx_edge")
        lines.append(f"| {wall} | {cells[0]} | {cells[1]} | {decay_cell} | {fmt(j['rule_2_5'])} | "
                     f"{fmt(j['rule_5_0'])} | {edge_text(d) if d else no_edge_reason(j, 'dTdx_edge')} |")
    lines.append("")
    interior = [f"{label} {fmt(theories[key].get('interior_error_percent'), 2, '%')} ± "
                f"{fmt(theories[key].get('interior_error_uncertainty'), 2)}"
                for key, label in THEORIES]
    share = theories["jenkins"].get("layer_share")
    method = {"error_edge": "heat-flux error edges", "rule_2_5": "2.5 λ_wall rule"}.get(
        theories["jenkins"].get("layer_share_method"), "—")
    model = theories["jenkins"].get("error_model") or {}
    fit = ("" if not model.get("dof") else
           f" (the error model's fit: χ² = {model['chi2']:.1f} for {model['dof']} degrees of freedom, "
           f"p = {model['p_value']:.2g})")
    lines.append(f"Interior heat-flux error (the plateau at x = L/2, ± one sd): {', '.join(interior)}"
                 f"{fit}. The two layers cover {fmt(share and 100 * share, 0, '%')} of the domain "
                 f"(from the {method}).")
    for t, r in theories.items():
        if r.get("error_edge_failure"):
            lines.append(f"No error edge from {t}: {r['error_edge_failure']}.")
    lines.append("")
    if name.startswith("fig8"):
        lines.append(f"![{name}: MD vs BVP](paper/{mode}/{name}-bvp.png)")
        lines.append("")
    return lines


# ---------------------------------------------------------------- verdicts

def method_section(result):
    """How the runs are made and every rule that turns numbers into a verdict, before the numbers."""
    figures = result["figures"]
    seeds = sorted({r.get("seeds", 1) for r in figures})
    ranks = sorted({r.get("ranks", 1) for r in figures})
    mode = result["mode"]
    seeds_text = " or ".join(str(s) for s in seeds) or "—"
    lines = [f"## Method and verdict rules (the {mode} runs; the rules were written before the numbers)",
             "",
             f"**Seeds.** Each figure is run as `knudsen md figN.toml --replicas K` with K = "
             f"{seeds_text} independent seeds (seed 1 to K)"
             + (", under `mpirun -n 2`, the seeds spread over the machine's two cores"
                if max(ranks, default=1) > 1 else ", one seed after the other in one process")
             + ". Every seed equilibrates fully and then collects 1/K of the data length, so that "
             "the K seeds together collect "
             + ("the paper's data length" if mode == "full" else
                "the default mode's share of the paper's data length")
             + ("" if not figures else
                f" (e.g. {figures[0]['name']}: {figures[0].get('seeds', 1)} × "
                f"{figures[0]['collect'] / figures[0].get('seeds', 1):,.0f} = "
                f"{figures[0]['collect']:,} collisions per particle, paper "
                f"{figures[0]['paper_collect']:,})")
             + ". The seeds are combined as `knudsen combine` does: the mean profile, and the standard "
             "error of the mean from each seed's own errors (modelled from its blocks, docs/md.md), "
             "checked against the seeds' scatter: per quantity R² = the seeds' squared deviations "
             "from their mean over their stated variances, pooled over the strips; its sampling "
             "spread is that of dof_eff degrees of freedom, dof = strips × (K − 1) times what a "
             "run's correlated strips are worth together (measured by knudsen md: for q nearly one "
             "strip, the whole profile moving as one); where R² lies beyond 1 ± 2√(2/dof_eff) "
             "(2σ) the standard errors are multiplied by R (too small or too large). "
             "The uncertainties below are those combined errors: checked, and where needed set, by "
             "independent seeds.",
             ""]
    if mode != "full":
        lines += ["**This is the default mode:** it runs fewer seeds (2; `--full` runs 4) and a "
                  "quarter of the paper's data, so its scatter check has fewer degrees of freedom and "
                  "its numbers are provisional; `examples/paper/reproduce.py --full` gives the "
                  "citable ones.", ""]
    lines += [
        "**Edges.** The heat-flux error edge and the dT/dx edge are `knudsen layer`'s change-point "
        "detector (docs/knudsen-layer.md): the error is an interior plateau (a line; dT/dx: a "
        "quadratic) plus a departure A((s − ℓ)/(s − s₀))² inside the edge s at each wall, fitted "
        "with the profile's full covariance; a layer is reported where the likelihood-ratio test "
        "against the plateau alone gives p < 0.01; the 95% interval is the hull of the profile "
        "likelihood's and a bias-corrected perturbation bootstrap's (500 noise draws refitted): "
        "95.5–97% coverage of planted edges of the model's shape, 90.5–96.5% on profiles of the "
        "real shapes of Figs. 2, 5, 7 and 8c, where the profile likelihood alone covered 78–92% "
        "(docs/knudsen-layer.md, bench/layer_coverage.py). An edge in λ_wall is ℓ/λ_wall "
        "with λ_wall = d/(6 ν̄_wall), ν̄_wall the mean ν between the wall and the edge (the "
        "paper's definition); its sd and 95% interval are divided by the same λ_wall. The "
        "(ℓ/λ)_wall = 2.5 and 5 positions are the paper's lines. The interior error is the error model's plateau "
        "at x = L/2 with its standard deviation.",
        "",
        "**Verdict rules.** Each paper statement is turned into a rule that the numbers can fail; "
        "*agrees* / *differs* / *inconclusive* as below (2σ: two standard deviations).",
        "",
        "1. *The heat-flux error rises at (ℓ/λ)_wall ≈ 2.5* (Figs. 2–8a, each wall; Fig. 2 also for "
        "the dT/dx edge): agrees when a layer is detected and 2.5 lies inside the edge's 95% "
        "interval in λ_wall; differs when the interval excludes 2.5; inconclusive when the "
        "interval is wider than 2.5 λ_wall (wider than the value claimed) or open; *not detected* "
        "when the test gives p ≥ 0.01.",
        "2. *Interior error \"a few percent\"* (Figs. 2–4, per theory): |plateau| ≤ 5%, i.e. the "
        "plateau ± 2σ inside [−5, 5]% — the paper sets \"a few percent\" against \"~10% and "
        "beyond\" in the layers, and 5% is halfway to that. Agrees when plateau ± 2σ lies inside "
        "[−5, 5]%, differs when it lies entirely outside, inconclusive when it straddles ±5%.",
        "3. *Interior error \"about 30%\"* (Fig. 7, per theory): |plateau| ± 2σ inside [20, 40]% "
        "(\"about\" read as ±one third); outcomes as in rule 2.",
        "4. *Interior error \"poorer than expected for inelastic systems\"* (Figs. 5, 6 against "
        "their elastic counterparts Figs. 2, 4, per theory): agrees when |plateau| exceeds the "
        "elastic one's by more than 2σ of the difference, differs when it is smaller by more than "
        "2σ, inconclusive otherwise. The plateaus ± sd are given per theory.",
        "5. *The two layers differ in thickness* (Figs. 4, 6): from the measured heat-flux error "
        "edges, not the ν profile. (a) In L: agrees when the hot wall's edge exceeds the cold "
        "wall's by more than 2σ of the difference (the two edges' sd, taken as independent); when "
        "no cold-wall layer is resolved, when the hot edge's 95% interval lies beyond the first "
        "reported point (the cold layer is thinner than that). Differs otherwise. (b) The paper's "
        "reason — thickness ∝ mean free path — predicts equal edges in λ_wall: consistent when "
        "the two edges in λ_wall differ by at most 2σ, differs otherwise.",
        "6. *dT/dx has a local minimum at x/L = 0.75* (Fig. 2c): a weighted least-squares quartic "
        "fitted to T on 0.5 ≤ x/L ≤ 0.9 (T's strip values have independent errors; a derivative "
        "of the data would correlate neighbours), the minimum of its derivative on that window, "
        "and 4,000 parametric draws of the coefficients (their covariance scaled by χ²/dof when "
        "that exceeds 1). *Present* when at least 95% of the draws have their minimum strictly "
        "inside the window (not on its end); then agrees when 0.75 lies in the draws' 95% "
        "interval, differs otherwise; *not resolved* when fewer than 95% do. The window and "
        "degree were chosen on an earlier full-length two-seed run of Fig. 2 (not this one); "
        "other windows and degrees are shown as its sensitivity.",
        "7. *q is uniform at e = 1* (Figs. 2–4): energy conservation demands it exactly, so this "
        "tests the measured q and its standard errors: χ² of the strips' deviations from their "
        "weighted mean, n − 1 degrees of freedom; uniform when p ≥ 0.01 (strips taken as "
        "independent). Beside it, not part of the rule: the largest deviation in standard errors "
        "and the chance of one so large among the n strips (one strip off, e.g. next to a wall, "
        "which the χ² over all strips dilutes).",
        "8. *Fig. 5d: the error rises abruptly near x/L ≈ 0.2* (the cold wall): present when the "
        "detector finds a cold-wall layer (p < 0.01) whose 95% interval contains 0.2; elsewhere "
        "when it finds one whose interval excludes 0.2; absent when p ≥ 0.01. The evidence beside "
        "it: the error profile on 0.1 ≤ x/L ≤ 0.3 with its standard errors.",
        "9. *Fig. 8: the no-slip BVP agrees excellently with MD at ν̄ = 0.15 (8a) and visibly "
        "does not at ν̄ = 0.025 (8c).* The measure, per quantity (ν and T) over all reported "
        "points: the largest |MD − BVP| as a share of the MD profile's range (max − min), the "
        "size of the mismatch on the figure's own axes, which is how the paper judged; beside it "
        "the RMS of (MD − BVP)/σ, whether the mismatch exceeds the noise. Fig. 8a agrees when the "
        "share is ≤ 5% for both ν and T; Fig. 8c agrees when the share is > 5% for ν or T with "
        "an RMS above 3σ for that quantity. The plain relative errors (largest and RMS of "
        "100 (BVP − MD)/MD) are reported beside and are not used for the verdict: they divide by "
        "the level, so any nearly flat profile has a small one whatever its shape (Fig. 8c's T "
        "varies by a few percent). This measure was adopted in an earlier version of this report "
        "after the plain relative errors had ranked the two cases the other way; it is kept, "
        "stated here before the numbers, and both are shown so a reader can judge.",
        "",
        "**Sensitivity of each edge to the detector** (no verdict): the change-point edge with its "
        "95% interval beside the threshold detector's (`knudsen layer --edge-method threshold "
        "--threshold τ`, τ = 2, 3, 5 percentage points of departure from the plateau, the "
        "paper's by-eye style).",
        ""]
    return lines


def scatter_section(result):
    """R of the seeds' scatter check per figure and quantity."""
    rows, names = [], ("nu", "T", "q", "q_kin", "q_coll", "gamma")
    for r in result["figures"]:
        s = (r.get("stats") or {}).get("scatter") or {}
        q = s.get("quantities") or {}
        if not q:
            continue
        cells = []
        for n in names:
            v = q.get(n)
            cells.append("—" if v is None else
                         f"{v['R']:.2f} ± {v['R_se']:.2f} [{v.get('dof_eff', v['dof']):.3g}]"
                         f"{' (scaled)' if v['scaled'] else ''}")
        dof = next(iter(q.values()))["dof"]
        rows.append(f"| {r['name']} | {s.get('runs') or r.get('seeds', '—')} | {dof} | " + " | ".join(cells) + " |")
    if not rows:
        return []
    return ["## The seeds' scatter check", "",
            "R = √(χ²/dof): the seeds' scatter over the standard errors they report (1 when the "
            "errors are right; ± its own sampling sd). In brackets the effective degrees of "
            "freedom of that sd: a run's strips are correlated (a slow mode moves many at once; "
            "q's nearly all), so they count as fewer than dof = strips × (seeds − 1) — knudsen "
            "md measures what they are worth together from its blocks. *(scaled)*: |R − 1| "
            "beyond 2σ, so the combined standard errors were multiplied by R. From the combined "
            "profile's header.", "",
            "| figure | seeds | dof | " + " | ".join(names) + " |",
            "|---|---|---|" + "---|" * len(names)] + rows + [""]


def interior_of(report):
    """(plateau, sd) of the interior heat-flux error of one theory's `knudsen layer` report."""
    return report.get("interior_error_percent"), report.get("interior_error_uncertainty")


def _edge_verdict(e):
    """Rule 1 for an edge_of record: (verdict, cell text)."""
    if e is None:
        return "not detected", None
    if e["low_l"] is None or e["high_l"] is None or e["high_l"] - e["low_l"] > 2.5:
        return "inconclusive", e
    return ("agrees" if e["low_l"] <= 2.5 <= e["high_l"] else "differs"), e


def _lambda_cell(e):
    return (f"{e['edge_l']:.2f} λ [{fmt(e['low_l'], 2)}, "
            f"{fmt(e['high_l'], 2) if e['high_l'] is not None else 'open'}]")


def findings_section(result):
    """The paper's statements against our measurements, by the rules of method_section."""
    mode = result["mode"]
    figures = {r["name"]: r for r in result["figures"]}
    rows, tally = [], {}

    def note(verdict, what):
        tally.setdefault(verdict, []).append(what)
        return f"**{verdict}**"

    for name in ("fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8a"):
        if name not in figures:
            continue
        walls = theories_of(figures[name]["layer"])["jenkins"]["walls"]
        cells = []
        for wall in ("cold", "hot"):
            verdict, e = _edge_verdict(edge_of(walls[wall]))
            cells.append(f"{wall}: " + (_lambda_cell(e) if e else no_edge_reason(walls[wall]))
                         + f" {note(verdict, f'{name} {wall}')}")
        rows.append(f"| {name} | 1 | the heat-flux error rises at (ℓ/λ)_wall ≈ 2.5 | {'; '.join(cells)} |")
    if "fig2" in figures:
        walls = theories_of(figures["fig2"]["layer"])["jenkins"]["walls"]
        cells = []
        for wall in ("cold", "hot"):
            verdict, e = _edge_verdict(edge_of(walls[wall], "dTdx_edge"))
            cells.append(f"{wall}: " + (_lambda_cell(e) if e else no_edge_reason(walls[wall], "dTdx_edge"))
                         + f" {note(verdict, f'fig2 {wall} dT/dx')}")
        rows.append(f"| fig2 | 1 | the abrupt change of dT/dx coincides with (ℓ/λ)_wall = 2.5 | "
                    f"dT/dx edge {'; '.join(cells)} |")
    for name, paper, low, high, rule in (("fig2", "a few percent", -5, 5, 2), ("fig3", "a few percent", -5, 5, 2),
                                         ("fig4", "a few percent", -5, 5, 2), ("fig7", "about 30%", 20, 40, 3)):
        if name not in figures:
            continue
        t = theories_of(figures[name]["layer"])
        parts = []
        for key, label in THEORIES:
            value, sigma = interior_of(t[key])
            verdict = paper_stats.inside_interval(None if value is None else (abs(value) if rule == 3 else value),
                                                  sigma, low, high)
            parts.append(f"{label} {fmt(value, 2, '%')} ± {fmt(sigma, 2)} {note(verdict, f'{name} {label}')}")
        rows.append(f"| {name} | {rule} | interior q_x error {paper} | {'; '.join(parts)} |")
    for name, elastic in (("fig5", "fig2"), ("fig6", "fig4")):
        if name not in figures:
            continue
        t = theories_of(figures[name]["layer"])
        parts = []
        for key, label in THEORIES:
            v, s = interior_of(t[key])
            if v is None or s is None:
                parts.append(f"{label} —")
                continue
            text = f"{label} {v:+.2f} ± {s:.2f}%"
            if elastic in figures:
                te = theories_of(figures[elastic]["layer"])[key]
                ve, se = interior_of(te)
                if ve is not None and se is not None:
                    d, sd, z = paper_stats.difference(abs(v), s, abs(ve), se)
                    verdict = "agrees" if z > 2 else "differs" if z < -2 else "inconclusive"
                    text += (f" against {elastic}'s {ve:+.2f} ± {se:.2f}%: |·| larger by {d:.2f} ± "
                             f"{sd:.2f} ({z:+.1f}σ) {note(verdict, f'{name} {label}')}")
            parts.append(text)
        rows.append(f"| {name} | 4 | interior q_x error poorer than in the elastic case | {'; '.join(parts)} |")
    for name in ("fig4", "fig6"):
        if name not in figures:
            continue
        rows.append(_layers_differ_row(name, figures[name], note))
    if "fig2" in figures:
        rows.append(_slope_minimum_row(figures["fig2"], note))
    for name in ELASTIC:
        if name in figures:
            rows.append(_uniform_row(name, figures[name], note))
    if "fig5" in figures:
        rows.append(_fig5d_row(figures["fig5"], note))
    for name in ("fig8a", "fig8c"):
        if name in figures:
            rows.append(_fig8_row(name, figures[name], note))
    rows = [r for r in rows if r]
    lines = [f"## Against the paper (from the {mode} runs)", "",
             "Each statement of the paper's Section 4 beside what we measure, with the verdict of the "
             "rule (numbered as above). Edges are Jenkins's (Garzó–Dufty's differ in the error's "
             "level, hardly in its shape; both are in each figure's table below).", "",
             "| figure | rule | the paper | we measure |", "|---|---|---|---|"] + rows + [""]
    lines.append("**Tally:** " + "; ".join(f"{v}: {len(w)} ({', '.join(w)})" for v, w in sorted(tally.items()))
                 + ".")
    lines.append("")
    lines += _evidence_sections(figures)
    lines += sensitivity_section(result)
    lines += _differences(figures, tally, mode)
    return lines


def _layers_differ_row(name, record, note):
    walls = theories_of(record["layer"])["jenkins"]["walls"]
    c, h = edge_of(walls["cold"]), edge_of(walls["hot"])
    first = (record.get("stats") or {}).get("first_x")
    if h is None:
        return (f"| {name} | 5 | the two layers differ in thickness (dense cold wall, dilute hot wall) | "
                f"no hot-wall edge ({why_no_edge(walls['hot'])}) {note('inconclusive', f'{name} layers')} |")
    if c is None:
        bound = f"thinner than the first reported point ({fmt(first)} L)" if first else "not resolved"
        a = ("agrees" if first is not None and h["low"] is not None and h["low"] > first else "inconclusive")
        return (f"| {name} | 5 | the two layers differ in thickness (dense cold wall, dilute hot wall) | "
                f"(a) cold: none ({why_no_edge(walls['cold'])}), i.e. {bound}; hot "
                f"{edge_text(h, lam=False)} L {note(a, f'{name} layers (a)')}; (b) in λ_wall: hot "
                f"{_lambda_cell(h)}, the cold one not measured {note('inconclusive', f'{name} layers (b)')} |")
    if h["sd"] is None or c["sd"] is None:  # an open interval: no sd to compare with
        return (f"| {name} | 5 | the two layers differ in thickness (dense cold wall, dilute hot wall) | "
                f"cold {edge_text(c)}, hot {edge_text(h)}: an open interval "
                f"{note('inconclusive', f'{name} layers')} |")
    d, sd, z = paper_stats.difference(h["edge"], h["sd"], c["edge"], c["sd"])
    dl, sdl, zl = paper_stats.difference(h["edge_l"], h["sd_l"], c["edge_l"], c["sd_l"])
    a = "agrees" if z > 2 else "differs"
    b = "agrees" if abs(zl) <= 2 else "differs"
    return (f"| {name} | 5 | the two layers differ in thickness (dense cold wall, dilute hot wall) | "
            f"(a) in L: cold {c['edge']:.3f} ± {fmt(c['sd'])}, hot {h['edge']:.3f} ± {fmt(h['sd'])}: "
            f"hot − cold = {d:+.3f} ± {sd:.3f} ({z:+.1f}σ) {note(a, f'{name} layers (a)')}; (b) in λ_wall: "
            f"cold {c['edge_l']:.2f} ± {fmt(c['sd_l'], 2)}, hot {h['edge_l']:.2f} ± {fmt(h['sd_l'], 2)}: "
            f"{dl:+.2f} ± {sdl:.2f} ({zl:+.1f}σ) {note(b, f'{name} layers (b): same in λ')} |")


def _slope_minimum_row(record, note):
    fits = (record.get("stats") or {}).get("slope_minimum") or []
    paper = "dT/dx has a local minimum at x/L = 0.75 (Fig. 2c)"
    if not fits or "failure" in fits[0]:
        why = (fits[0]["failure"] if fits else "not computed (no T_se, or the run directory is gone)")
        return f"| fig2 | 6 | {paper} | {why} {note('no value', 'fig2 dT/dx minimum')} |"
    f = fits[0]
    if f["share_inside"] < 0.95:
        verdict = "not resolved"
    else:
        lo, hi = f["interval_95"]
        verdict = "agrees" if lo <= 0.75 <= hi else "differs"
    where = ("" if "median" not in f else
             f"x/L = {f['median']:.3f} ± {f['sd']:.3f} (95%: [{f['interval_95'][0]:.3f}, "
             f"{f['interval_95'][1]:.3f}]), ")
    return (f"| fig2 | 6 | {paper} | {where}a minimum inside [{f['low']}, {f['high']}] in "
            f"{100 * f['share_inside']:.0f}% of the draws (fit χ² = {f['chi2']:.1f} for {f['dof']}) "
            f"{note(verdict, 'fig2 dT/dx minimum')} |")


def _uniform_row(name, record, note):
    u = (record.get("stats") or {}).get("q_uniform")
    if not u:
        return None
    verdict = "agrees" if u["p_value"] >= 0.01 else "differs"
    return (f"| {name} | 7 | q_x is uniform (e = 1) | weighted mean {u['mean']:.2f} ± {u['mean_se']:.2f}; "
            f"χ² = {u['chi2']:.1f} for {u['dof']} (χ²/dof = {u['chi2'] / u['dof']:.2f}, p = "
            f"{u['p_value']:.2g}); largest deviation {u['max_deviation_in_se']:+.1f} standard errors"
            + (f" at x/L = {u['max_x']:.3f}" if u.get("max_x") is not None else "")
            + (f" (the chance of one so large among {u['points']} points: {u['max_p_value']:.2g})"
               if u.get("max_p_value") is not None else "")
            + f" {note(verdict, f'{name} q uniform')} |")


def _fig5d_row(record, note):
    walls = theories_of(record["layer"])["jenkins"]["walls"]
    cold = walls["cold"]
    e = edge_of(cold)
    p = cold.get("error_edge_p_value")
    if e is None:
        verdict = "absent" if p is not None and p >= 0.01 else "no value"
        text = f"no cold-wall layer detected ({why_no_edge(cold)})"
    else:
        verdict = ("present" if e["low"] is not None and e["high"] is not None and e["low"] <= 0.2 <= e["high"]
                   else "elsewhere")
        text = f"cold-wall edge {edge_text(e)}, p = {p:.2g}"
    return (f"| fig5 | 8 | the error rises abruptly near x/L ≈ 0.2 (Fig. 5d) | {text} "
            f"{note(verdict, 'fig5d rise at 0.2')} (profile below) |")


def _fig8_row(name, record, note):
    b = record["compare"]["results"]["jenkins"]["bvp"]
    m = b.get("mismatch")
    if not m:
        return None
    share = {q: m[q]["all"]["max_over_range"] for q in ("nu", "T")}
    rms = {q: m[q]["all"]["rms_in_se"] for q in ("nu", "T")}
    if name == "fig8a":
        verdict = "agrees" if max(share.values()) <= 0.05 else "differs"
        paper = "the no-slip BVP agrees excellently with MD (layers ~20% of the domain)"
    else:
        verdict = "agrees" if any(share[q] > 0.05 and (rms[q] or 0) > 3 for q in share) else "differs"
        paper = "noticeable mismatch between the no-slip BVP and MD (the layers fill the domain)"
    cells = [f"{label}: {100 * share[q]:.1f}% of its range, RMS {fmt(rms[q], 1)}σ; relative error max "
             f"{m[q]['all']['max_error_percent']:.2f}%, RMS {m[q]['all']['rms_error_percent']:.2f}%"
             for q, label in (("nu", "ν"), ("T", "T"))]
    return f"| {name} | 9 | {paper} | Jenkins BVP: {'; '.join(cells)} {note(verdict, name)} |"


def _evidence_sections(figures):
    """The detail behind rules 2-4, 6 and 8: interior errors per theory, the dT/dx minimum's
    sensitivity, and Fig. 5's cold-wall error profile."""
    lines = []
    rows = []
    for name in ("fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8a", "fig8c"):
        if name not in figures:
            continue
        t = theories_of(figures[name]["layer"])
        cells = []
        for key, _ in THEORIES:
            v, s = interior_of(t[key])
            model = t[key].get("error_model") or {}
            cells.append(f"{fmt(v, 2)} ± {fmt(s, 2)}%" +
                         (f" (χ²/dof {model['chi2']:.0f}/{model['dof']})" if model.get("dof") else ""))
        rows.append(f"| {name} | " + " | ".join(cells) + " |")
    if rows:
        lines += ["### Interior heat-flux errors, per theory", "",
                  "The error model's plateau at x = L/2 ± one sd (rules 2–4), with the model fit's χ² "
                  "(a χ²/dof well above 1 says the plateau-plus-departure model misfits, and the sd "
                  "understates).", "",
                  "| figure | Jenkins | Garzó–Dufty |", "|---|---|---|"] + rows + [""]
    fits = (figures.get("fig2", {}).get("stats") or {}).get("slope_minimum") or []
    if fits:
        lines += ["### Fig. 2c: the local minimum of dT/dx (rule 6), and its sensitivity to the fit", "",
                  "| window (x/L) | degree | minimum of the fit | draws: median ± sd | 95% of draws | "
                  "draws with a minimum inside | χ² / dof |", "|---|---|---|---|---|---|---|"]
        for f in fits:
            if "failure" in f:
                lines.append(f"| — | — | {f['failure']} | | | | |")
                continue
            lines.append(f"| [{f['low']}, {f['high']}] | {f['degree']} | {f['x_min']:.3f}"
                         f"{'' if f['inside'] else ' (window end)'} | "
                         + (f"{f['median']:.3f} ± {f['sd']:.3f} | [{f['interval_95'][0]:.3f}, "
                            f"{f['interval_95'][1]:.3f}]" if "median" in f else "— | —")
                         + f" | {100 * f['share_inside']:.0f}% | {f['chi2']:.1f} / {f['dof']} |")
        lines += ["", "The first row is the rule's fit; the others show how much the position hangs on "
                  "the window and the degree. Caveat: neighbouring strips' T errors are treated as "
                  "independent.", ""]
    profile = (figures.get("fig5", {}).get("stats") or {}).get("cold_error_profile") or {}
    if profile.get("jenkins"):
        cold = theories_of(figures["fig5"]["layer"])["jenkins"]["walls"]["cold"]
        plateau = theories_of(figures["fig5"]["layer"])["jenkins"].get("interior_error_percent")
        lines += ["### Fig. 5d: the heat-flux error near the cold wall (rule 8)", "",
                  f"Jenkins's error on 0.1 ≤ x/L ≤ 0.3, ± one standard error; the interior plateau is "
                  f"{fmt(plateau, 2, '%')}. The detector's cold wall: "
                  + (edge_text(edge_of(cold)) + f", p = {cold.get('error_edge_p_value'):.2g}"
                     if edge_of(cold) else no_edge_reason(cold)) + ".", "",
                  "| x/L | " + " | ".join(f"{p['x']:.3f}" for p in profile["jenkins"]) + " |",
                  "|---|" + "---|" * len(profile["jenkins"]),
                  "| error, % | " + " | ".join(f"{p['error']:+.1f} ± {p['se']:.1f}" for p in profile["jenkins"]) + " |",
                  ""]
    return lines


def sensitivity_section(result):
    """Per figure and wall: the change-point edge with its 95% interval beside the threshold
    detector's at τ = 2, 3, 5 (Jenkins)."""
    lines, free_verdicts = [], []
    for r in result["figures"]:
        th = r.get("thresholds")
        if not th:
            continue
        if not lines:
            lines = ["### How firm each edge is: the detector's sensitivity", "",
                     "Heat-flux error edge from the wall in L (λ_wall), Jenkins: the change-point "
                     "model (the default, onset power m = 2) ± sd [95% interval]; the same model "
                     "with m = 3 and with m free in [2, 4] (profiled: its interval holds the shape's "
                     "uncertainty too, and the data bound the edge mainly from below); and the "
                     "threshold detector at τ = 2, 3, 5 percentage points ± its sd. The change-point "
                     "edge is where a departure of power m begins, so it is a convention of m "
                     "(docs/knudsen-layer.md); the error's decay length (each figure's table) does "
                     "not depend on m. A firm edge moves little between the columns.", "",
                     "| figure | wall | change-point, m = 2 | " + " | ".join(l for l, _ in SHAPES)
                     + " | τ = 2 | τ = 3 | τ = 5 |", "|---|---|---|" + "---|" * len(SHAPES) + "---|---|---|"]
        shapes = (r.get("stats") or {}).get("shapes") or {}
        for wall in ("cold", "hot"):
            w = theories_of(r["layer"])["jenkins"]["walls"][wall]
            cells = [edge_text(edge_of(w)) if edge_of(w) else no_edge_reason(w)]
            for label, _ in SHAPES:
                sw = theories_of(shapes[label])["jenkins"]["walls"][wall] if label in shapes else None
                cells.append("—" if sw is None else
                             edge_text(edge_of(sw)) + (f", m = {sw['error_edge_shape_power']:g}"
                                                       if edge_of(sw) and sw.get("error_edge_shape_power")
                                                       and "free" in label else "")
                             if edge_of(sw) else no_edge_reason(sw))
            for tau in THRESHOLDS:
                t = th.get(str(tau))
                if t is None:
                    cells.append("—")
                    continue
                tw = theories_of(t)["jenkins"]["walls"][wall]
                e = edge_of(tw)
                cells.append(f"{e['edge']:.3f} ± {fmt(e['sd'])} ({e['edge_l']:.2f} λ)" if e
                             else no_edge_reason(tw, with_p=False))
            lines.append(f"| {r['name']} | {wall} | " + " | ".join(cells) + " |")
            free = SHAPES[-1][0]
            if free in shapes and r["name"] != "fig8c":
                sw = theories_of(shapes[free])["jenkins"]["walls"][wall]
                verdict, e = _edge_verdict(edge_of(sw))
                free_verdicts.append(f"{r['name']} {wall} {verdict}"
                                     + (f" ({_lambda_cell(e)})" if e else ""))
    if free_verdicts:
        lines += ["", "Rule 1 applied to the free-shape edges instead (not the stated rule, which uses "
                  "the default m = 2; shown because the edge is a convention of m): "
                  + "; ".join(free_verdicts) + "."]
    return lines + [""] if lines else []


def _differences(figures, tally, mode):
    """Plain reasons where the verdicts say *differs* or *not detected*."""
    lines = ["### Where we differ, and the likely reasons", ""]
    differs = [w for v in ("differs", "not detected", "not resolved", "absent", "elsewhere")
               for w in tally.get(v, [])]
    if not differs:
        return lines + ["- None: every rule agrees or is inconclusive.", ""]
    edge_rows = [w for w in differs if w.split()[-1] in ("cold", "hot")]
    missed = [w for w in edge_rows if w in tally.get("not detected", [])]
    away = [w for w in edge_rows if w not in missed]
    if away:
        lines.append(
            f"- **Edges away from 2.5 λ_wall** ({', '.join(away)}). The change-point edge is where "
            "the departure from the plateau starts, judged by a statistical test; the paper judged "
            "by eye, on an axis spanning tens of percent, where the rise becomes visible, which is "
            "nearer the wall than where it starts. The sensitivity table shows how far the "
            "threshold detector moves the same edge."
            + (" At ν̄ = 0.15, 2.5 λ_wall is under three strips and the first reported point is 1.5 "
               "strips from the wall, so an edge there rests on few points."
               if any(w.startswith("fig8a") for w in away) else ""))
    if missed:
        thin = []
        for w in missed:
            name, wall = w.split()
            record = figures.get(name, {})
            first = (record.get("stats") or {}).get("first_x")
            rule = theories_of(record["layer"])["jenkins"]["walls"][wall].get("rule_2_5") if record else None
            if first is not None and rule is not None and rule < 1.5 * first:
                thin.append(f"{w}: 2.5 λ_wall = {rule:.3f} L")
        lines.append(
            f"- **No layer detected** ({', '.join(missed)}): the departure from the plateau is "
            "within the noise of these runs (the test's p is in the table). Near the cold wall of "
            "an inelastic system q is small, so its percentage error is noisy; elsewhere a longer "
            "run or more seeds would be needed"
            + (" — this is the default mode's shorter run" if mode != "full" else "") + "."
            + (f" Where the paper's own layer is about as thin as the first reported point "
               f"({'; '.join(thin)}, the first point 1.5 strips = "
               f"{figures[thin[0].split()[0]]['stats']['first_x']:.3f} L from the wall; dense "
               "cold walls), no detector on these strips can see it: there the "
               "paper's 'different thicknesses' shows as a bound." if thin else ""))
    edges_dTdx = [w for w in differs if w.endswith("dT/dx")]
    if edges_dTdx:
        lines.append("- **dT/dx edges** (" + ", ".join(edges_dTdx) + "): dT/dx changes less sharply "
                     "than the heat-flux error (subtle, as the paper says of Fig. 5), so its edge is "
                     "less firmly placed; compare each figure's table, where both edges stand side "
                     "by side.")
    if "fig2 dT/dx minimum" in differs:
        f = ((figures.get("fig2", {}).get("stats") or {}).get("slope_minimum") or [{}])[0]
        text = "- **Fig. 2c's minimum of dT/dx**: "
        if "median" in f:
            text += (f"the fit puts it at x/L = {f['median']:.3f} ± {f['sd']:.3f} (95% of the draws "
                     f"with a minimum: [{f['interval_95'][0]:.3f}, {f['interval_95'][1]:.3f}]) "
                     "against the paper's 0.75")
            at_low = f.get("share_at_low", 0.0)
            if f["share_inside"] < 0.95 and at_low >= 0.5 * (1 - f["share_inside"]):
                text += (f", but in {100 * at_low:.0f}% of the draws dT/dx does not fall before it "
                         "within the window: on the cold side of the minimum dT/dx declines only "
                         "slowly (as Fourier's law with a conductivity growing with T requires), and "
                         "the runs resolve that decline only in part, so the minimum is not "
                         "established by rule 6")
            elif f["share_inside"] < 0.95:
                text += (f", but in {100 * (1 - f['share_inside'] - at_low):.0f}% of the draws dT/dx "
                         "still falls at the window's hot end, so the minimum is not established by "
                         "rule 6")
            text += "; the table of fits shows how the position hangs on the window and degree."
        else:
            text += "no fit (" + f.get("failure", "no data") + ")."
        lines.append(text)
    for w in (w for w in differs if "uniform" in w):
        name = w.split()[0]
        st = figures.get(name, {}).get("stats") or {}
        u = st.get("q_uniform") or {}
        text = (f"- **q not uniform within its errors** ({name}): at e = 1 q must be uniform, so "
                "this is about the measurement, not energy conservation.")
        if u.get("max_p_value") is not None and u["max_p_value"] < 0.01:
            near = (u.get("max_x") is not None and st.get("first_x") is not None
                    and min(abs(u["max_x"] - st["first_x"]), abs(u["max_x"] - st["last_x"])) < 1e-9)
            text += (f" One strip dominates: {u['max_deviation_in_se']:+.1f} standard errors at x/L = "
                     f"{u['max_x']:.3f}" + (", the point nearest a wall" if near else "")
                     + f" (chance {u['max_p_value']:.2g} among {u['points']}); without it the χ² "
                     "test gives p = " + ("—" if u.get("p_value_without_max") is None
                                          else f"{u['p_value_without_max']:.2g}")
                     + (" — a systematic of q's estimate next to the wall rather than noise."
                        if near else "."))
        else:
            text += (" The deviations are spread over the strips: q's standard errors are too "
                     "small, or the strips' errors correlated (which the χ² ignores); see the "
                     "scatter check's R for q.")
        lines.append(text)
    if any("fig5d" in w for w in differs):
        lines.append("- **Fig. 5d's rise at x/L ≈ 0.2** is not where the detector puts the cold-wall "
                     "layer, or there is none: at the cold wall of this inelastic system q is "
                     "small, so the error's percentage is noisy; the profile above shows what the "
                     "data allow.")
    if any(w in ("fig8a", "fig8c") for w in differs):
        lines.append("- **Fig. 8** (" + ", ".join(w for w in differs if w in ("fig8a", "fig8c")) + "): see "
                     "the temperature-jump section: the no-slip BVP is given the MD's temperatures next "
                     "to the walls, inside the layers.")
    rest = [w for w in differs if not (w in edge_rows or "dT/dx" in w or "uniform" in w
                                        or "fig5d" in w or w in ("fig8a", "fig8c"))]
    if rest:
        lines.append("- **Interior errors and layer thicknesses** (" + ", ".join(rest) + "): see the "
                     "tables above; an interior error outside the paper's stated range is a finding, "
                     "not an artefact of the detector, whose plateau does not depend on the edge's "
                     "position.")
    return lines + [""]

# ---------------------------------------------------------------- temperature-jump walls (issue 21)
# Self-contained: reads only what `knudsen compare --fit-jump` writes into each figure's
# summary.json (results[theory]: bvp, bvp_jump, jump_fit, jump_fit_by_interior).

JUMP_FIGURES = ("fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8a", "fig8c")


def _chi(value):
    return "—" if value is None else f"{value:.2g}"


def _mismatch_cell(m):
    """'12%, 3.4σ' from a compare mismatch record (share of the profile's range, RMS in σ)."""
    if not m or not m.get("points"):
        return "—"
    se = m.get("rms_in_se")
    return f"{100 * m['max_over_range']:.0f}%, " + ("—" if se is None else f"{se:.1f}σ")


def temperature_jump_section(summaries):
    """The interior T and ν mismatch of the three BVPs — (i) the paper's reduced-domain no-slip
    one, (ii) the full-domain one with temperature-jump walls and kinetic theory's C, (iii) with
    the fitted C — and the fitted C against ν̄ and e, from compare's summary.json of each figure
    (`summaries`: figure name -> that summary), with a plain verdict on the slip explanation."""
    rows, fits, verdict, walls_seen = [], [], {}, []
    for name in JUMP_FIGURES:
        s = summaries.get(name)
        if not s or "mismatch" not in s.get("results", {}).get("jenkins", {}).get("bvp", {}):
            continue  # no run, or one from before compare measured the mismatch
        r = s["results"]["jenkins"]
        jump = r.get("bvp_jump", {})
        kinetic, fitted = jump.get("kinetic"), jump.get("fitted")
        interior = s.get("interior", {})
        cells = []
        for q in ("T", "nu"):
            for b in (r.get("bvp"), kinetic, fitted):
                cells.append(_mismatch_cell(b and b["mismatch"][q]["interior"]))
        all_T = [_mismatch_cell(b and b["mismatch"]["T"]["all"]) for b in (r.get("bvp"), kinetic, fitted)]
        rows.append(f"| {name} | {interior.get('points', '—')} | " + " | ".join(cells) + " | "
                    + " / ".join(all_T) + " |")
        p = r["bvp"]["parameters"]
        by = {f["multiple"]: f for f in r.get("jump_fit_by_interior", [])}
        fit = r.get("jump_fit")
        if fit and kinetic:
            k = kinetic["walls"]
            L_d = kinetic["parameters"]["L_over_d"]  # the BVP's own: ℓ is in its units
            nu_wall = [1 / (6 * L_d * k[w]["mean_free_path"]) for w in ("cold", "hot")]
            one = by.get(1.0, {})
            one_fit = one.get("jump_fit")
            if fit.get("C_cold") is not None:
                for w, n_w, key in (("cold", nu_wall[0], "C_cold"), ("hot", nu_wall[1], "C_hot")):
                    walls_seen.append(dict(figure=name, wall=w, nu=n_w, kinetic=k[w]["C"],
                                           C=fit[key], se=fit[key + "_se"]))
            gd = s["results"].get("garzo-dufty", {}).get("jump_fit")
            gd_cell = "—" if not gd else f"{gd['C']:.3f} ± {gd['C_se']:.3f}"
            fits.append(
                f"| {name} | {s['full_domain']['nu_bar'] * (1 - 1 / s['L_over_d']):.3g} | {p['e']:g} | "
                f"{s['full_domain']['T_hot'] / s['full_domain']['T_cold']:.3g} | "
                f"{nu_wall[0]:.3f} / {nu_wall[1]:.3f} | {k['cold']['C']:.2f} / {k['hot']['C']:.2f} | "
                f"{fit['C']:.3f} ± {fit['C_se']:.3f} ({fit['points']}; {_chi(fit.get('chi2_per_dof'))}) | "
                + ("—" if fit.get("C_cold") is None else
                   f"{fit['C_cold']:.2f} ± {fit['C_cold_se']:.2f} / {fit['C_hot']:.2f} ± "
                   f"{fit['C_hot_se']:.2f} ({_chi(fit.get('chi2_per_dof_per_wall'))})")
                + " | "
                + ("—" if not one_fit else
                   f"{one_fit['C']:.3f} ± {one_fit['C_se']:.3f} ({one_fit['points']}; "
                   f"{_chi(one_fit.get('chi2_per_dof'))}), T {_mismatch_cell(one.get('T'))}")
                + f" | {gd_cell} |")
        one = by.get(1.0)
        walls = s.get("full_domain") or {}
        verdict[name] = dict(ratio=walls.get("T_hot", 0) / walls.get("T_cold", 1), points=interior.get("points"),
                             no_slip=r["bvp"]["mismatch"]["T"]["interior"],
                             kinetic=kinetic and kinetic["mismatch"]["T"]["interior"],
                             fitted=fitted and fitted["mismatch"]["T"]["interior"],
                             fitted_all=fitted and fitted["mismatch"]["T"]["all"],
                             C_kinetic=kinetic and kinetic["walls"]["cold"]["C"],
                             fit=r.get("jump_fit"), one=one)
    if not rows:
        return []
    lines = ["## Temperature-jump walls: does slip explain the mismatch?", "",
             "The paper attributes the BVP–MD mismatch of Fig. 8c to the jump of the temperature at "
             "the walls. `knudsen compare --fit-jump` tests it: beside (i) the paper's reduced-domain "
             "no-slip BVP, (ii) the BVP on the full domain (the centres' [d/2, L − d/2]) at the scene's "
             "wall temperatures with kinetic theory's jump, T_gas − T_wall = C ℓ ∂T/∂n, ℓ = d/(6ν), "
             "C = 1.504/g0(ν_wall) (Sone's hard-sphere coefficient with the Enskog mean free path, "
             "docs/bvp.md), and (iii) the same with C fitted to the measured T in the interior. "
             "Interior: farther than 2.5 λ_wall from both walls. Each cell: the largest |BVP − MD| "
             "as a share of the MD profile's range, and the RMS of (BVP − MD)/σ (Jenkins's theory; "
             "Garzó–Dufty's within a few tenths of σ).", "",
             "| figure | interior points | T (i) no-slip | T (ii) kinetic C | T (iii) fitted C | "
             "ν (i) | ν (ii) | ν (iii) | T at all points (i) / (ii) / (iii) |",
             "|---|---|---|---|---|---|---|---|---|"] + rows + [""]
    lines += ["Fitted C against ν̄ and e (Jenkins; ℓ = d/(6ν) with ν the BVP's at each wall; "
              "kinetic theory: 1.504/g0(ν_wall), 1.504 in the dilute limit): C at both walls fitted "
              "in the 2.5 λ_wall interior, one C per wall there, and one C in the interior beyond "
              "1 λ_wall with the T mismatch there. An uncertainty is one standard error from the "
              "profile's; where χ²/dof is well above 1 the jump BVP does not describe that interior "
              "and the error understates.", "",
              "| figure | ν̄ | e | T_H/T_C | ν at the walls (cold / hot) | kinetic C (cold / hot) | "
              "fitted C, both walls (points; χ²/dof) | C_cold / C_hot (χ²/dof) | C beyond 1 λ_wall "
              "(points; χ²/dof), T there | C, Garzó–Dufty |",
              "|---|---|---|---|---|---|---|---|---|---|"] + fits + [""]
    lines += _jump_verdict(verdict, walls_seen)
    return lines


def _jump_verdict(figures, walls_seen=()):
    """Plain statements from the numbers: Fig. 8c's goal, how the fit depends on the interior,
    what the jump cannot do, and whether the whole supports the slip explanation."""
    out = []

    def goal(m):
        return m and m.get("rms_in_se") is not None and m["rms_in_se"] <= 3 and m["max_over_range"] <= 0.05

    def one_fit(v):
        o = v.get("one")
        return o and o.get("jump_fit") and o["jump_fit"].get("chi2_per_dof") is not None and o

    c = figures.get("fig8c")
    if c and c["fitted"] and c["fit"]:
        i, a = c["fitted"], c["fitted_all"]
        text = (f"**Fig. 8c.** With the fitted C = {c['fit']['C']:.2f} ± {c['fit']['C_se']:.2f} the "
                f"interior T (outside 2.5 λ_wall: {c['points']} strips) is matched to "
                f"{100 * i['max_over_range']:.0f}% of T's range and {i['rms_in_se']:.1f}σ RMS, so the "
                f"goal (≤ 5%, ≤ 3σ) is {'met' if goal(i) else 'not met'}; the no-slip BVP is "
                f"{100 * c['no_slip']['max_over_range']:.0f}%, {c['no_slip']['rms_in_se']:.1f}σ off there, "
                f"kinetic theory's C ({c['C_kinetic']:.2f}, "
                f"{100 * (c['C_kinetic'] / c['fit']['C'] - 1):+.0f}% against the fit) "
                f"{100 * c['kinetic']['max_over_range']:.0f}%, {c['kinetic']['rms_in_se']:.1f}σ.")
        o = one_fit(c)
        if c["points"] is not None and c["points"] <= 3 and o:
            f1 = o["jump_fit"]
            text += (f" So few strips say little: beyond 1 λ_wall ({f1['points']} strips) one "
                     f"C = {f1['C']:.2f} ± {f1['C_se']:.2f} fits with χ²/dof = {f1['chi2_per_dof']:.2g}, "
                     f"T within {100 * o['T']['max_over_range']:.0f}% of its range and "
                     f"{o['T']['rms_in_se']:.1f}σ RMS (goal {'met' if goal(o['T']) else 'not met'} there too).")
        text += (f" Over the whole profile it is {100 * a['max_over_range']:.0f}% of T's range and "
                 f"{a['rms_in_se']:.1f}σ RMS off")
        if c["ratio"] == 1:
            text += (": at T_H/T_C = 1 a jump only rescales the hard-sphere profile (no energy scale), "
                     "so it moves T's level but cannot change its shape, and the rest of the mismatch "
                     "is in the shape")
        out += [text + ".", ""]
    def per_wall_chi(v):
        return (v.get("fit") or {}).get("chi2_per_dof_per_wall")

    described, per_wall, neither = [], [], []
    for n, v in figures.items():
        o = one_fit(v)
        if not o:
            continue
        chi = o["jump_fit"]["chi2_per_dof"]
        if chi <= 2:
            described.append(n)
        elif per_wall_chi(v) is not None and per_wall_chi(v) <= 2:
            per_wall.append(f"{n} (χ²/dof {chi:.2g} with one C, {per_wall_chi(v):.2g} with one per wall)")
        else:
            neither.append(f"{n} (χ²/dof {chi:.2g}" + (f", {per_wall_chi(v):.2g} per wall)"
                                                      if per_wall_chi(v) is not None else ")"))
    if described or per_wall or neither:
        text = ("**Across the figures.** Beyond 1 λ_wall the jump BVP with one fitted C describes the "
                f"measured T within its errors (χ²/dof ≤ 2) in {', '.join(described) or 'none'}")
        if per_wall:
            text += (f"; with one C per wall (fitted beyond 2.5 λ_wall: the two walls' densities "
                     f"differ) also in {', '.join(per_wall)}")
        if neither:
            text += (f"; in {', '.join(neither)} no jump does: their interiors are off for another "
                     "reason than the walls, most likely Navier–Stokes's own error in the interior "
                     "heat flux (a few percent at e = 1, about 30% at e = 0.9: Section 4), which no "
                     "wall condition removes")
        out += [text + ".", ""]
    known = sorted((w for w in walls_seen if w["se"] <= 0.05), key=lambda w: w["nu"])
    if known:
        out += ["**C against the density at the wall.** Where one C per wall is well determined "
                "(standard error ≤ 0.05), fitted against kinetic theory's 1.504/g0(ν_wall): "
                + "; ".join(f"{w['figure']} {w['wall']} (ν = {w['nu']:.3f}) {w['C']:.2f} ± {w['se']:.2f} "
                            f"against {w['kinetic']:.2f}" for w in known) + ".", ""]
    if c and c["fitted"] and c["fit"]:
        o = one_fit(c)
        supported = bool(o and o["jump_fit"]["chi2_per_dof"] <= 2 and c["no_slip"]["rms_in_se"] > 3)
        f = o["jump_fit"] if o else c["fit"]
        kinetic_off = abs(f["C"] - c["C_kinetic"]) > 3 * f["C_se"]
        layers_more = c["fitted_all"]["rms_in_se"] > 3
        out += [("**Verdict: the data support the slip explanation for Fig. 8c's interior** — with an "
                 "apparent (jumped) wall temperature Navier–Stokes describes the interior within the MD's "
                 "errors, where the no-slip BVP does not"
                 + (f" — but the coefficient it needs, {f['C']:.2f} ± {f['C_se']:.2f}, is not kinetic "
                    f"theory's {c['C_kinetic']:.2f}" if kinetic_off else "")
                 + ("; and the Knudsen layers themselves, within about one mean free path of the walls, "
                    "are more than a jump: there the profile is not Navier–Stokes's with any C."
                    if layers_more else ".") if supported else
                 "**Verdict: the data do not support the slip explanation for Fig. 8c** — no single "
                 "jump coefficient brings the interior within the MD's errors."), ""]
    return out


def jump_summaries(result):
    """figure name -> compare's summary.json, from a mode's results.json records."""
    return {record["name"]: record.get("compare", {}) for record in result.get("figures", [])}



def write_report(docs):
    modes = [m for m in ("default", "full")
             if os.path.exists(os.path.join(docs, "paper", m, "results.json"))]
    results = {m: json.load(open(os.path.join(docs, "paper", m, "results.json"))) for m in modes}
    lines = ["# Reproducing the paper's Figures 2–8",
             "",
             "Generated by `examples/paper/reproduce.py` (default: a quarter of the paper's data, 2 "
             "seeds) and `examples/paper/reproduce.py --full` (the paper's data length, 4 seeds); "
             "do not edit by hand. Every number below comes from those runs; rerun either command "
             "to regenerate it (`--report-only` rewrites this file from their results).",
             "Distances are from the wall in units of L; λ_wall = d/(6 ν̄_wall); ± is one standard "
             "deviation, [a, b] a 95% interval (docs/knudsen-layer.md).",
             ""]
    lines.append("## Run times (measured on this machine)")
    lines.append("")
    # MD time from each figure's own run (its summary's wall_seconds), so that a resumed report
    # (--resume, --report-only) states what the runs took, not how long the rewrite took
    lines.append("| mode | collisions per particle | seeds per figure | MD wall time (sum over the figures) "
                 "| MD jobs at a time |")
    lines.append("|---|---|---|---|---|")
    for m in modes:
        r = results[m]
        seeds = sorted({f.get("seeds", 1) for f in r["figures"]})
        launcher = f" × {r['ranks']} ranks" if r.get("ranks", 1) > 1 else ""
        md_minutes = sum(f.get("md_seconds", 0.0) for f in r["figures"]) / 60
        lines.append(f"| {m} | {r['lengths']} | {', '.join(map(str, seeds))} | "
                     f"{md_minutes:.1f} min | {r['jobs']}{launcher} |")
    lines.append("")
    lines.append("The machine's load during the runs moves these times (the runs say it in their headers); "
                 "docs/md.md gives the engine's speed on a quiet machine.")
    lines.append("")
    if modes:
        main_result = results["full" if "full" in modes else "default"]
        lines += method_section(main_result)
        lines += scatter_section(main_result)
        lines += findings_section(main_result)
        lines += temperature_jump_section(jump_summaries(main_result))
    for m in modes:
        r = results[m]
        lines.append(f"## {m.capitalize()} lengths")
        lines.append("")
        if r.get("failures"):
            lines.append("**Failures:** " + "; ".join(r["failures"]))
            lines.append("")
        if any("seeds" not in record for record in r["figures"]):
            lines += ["**Stale:** these results were made by an earlier reproduce.py (one seed, "
                      "before the change-point detector and the seeds' scatter check); rerun "
                      f"`examples/paper/reproduce.py{' --full' if m == 'full' else ''}` to refresh "
                      "them.", ""]
        for record in r["figures"]:
            lines += figure_section(record, m)
    path = os.path.join(docs, "paper-reproduction.md")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(path + ".tmp", path)
    return path


def refresh_results(args):
    """Recomputes what this script derives from a run (derived_stats) into the results.json of
    runs made before, from their run directories under --out where they still exist."""
    for mode in ("default", "full"):
        path = os.path.join(args.docs, "paper", mode, "results.json")
        if not os.path.exists(path):
            continue
        results = json.load(open(path))
        for record in results["figures"]:
            work = os.path.join(args.out, mode, record["name"])
            if os.path.exists(os.path.join(work, "profiles.csv")):
                record["stats"] = derived_stats(work, args.knudsen)
        with open(path + ".tmp", "w") as f:
            json.dump(results, f, indent=1)
        os.replace(path + ".tmp", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--full", action="store_true", help="the paper's run lengths")
    parser.add_argument("--fraction", type=float, default=0.25,
                        help="default mode: share of the paper's data collection (default 0.25)")
    parser.add_argument("--collect", type=int,
                        help="collisions per particle to collect, all seeds together (overrides)")
    parser.add_argument("--equilibrate", type=int, help="collisions per particle to equilibrate")
    parser.add_argument("--seeds", type=int,
                        help="independent seeds per figure, each collecting 1/K of the data "
                             "(default 4 with --full, 2 otherwise)")
    parser.add_argument("--ranks", type=int, default=2,
                        help="MPI ranks per figure when knudsen has MPI and mpirun exists "
                             "(default 2; 1: in one process)")
    parser.add_argument("--figures", nargs="+", default=list(FIGURES), choices=list(FIGURES))
    parser.add_argument("--jobs", type=int,
                        help="figures at a time (default: the cores divided by --ranks)")
    parser.add_argument("--knudsen", default=os.path.join(ROOT, "build", "cli", "knudsen"))
    parser.add_argument("--out", default=os.path.join(ROOT, "out", "paper"),
                        help="where the runs go (default out/paper)")
    parser.add_argument("--docs", default=os.path.join(ROOT, "docs"),
                        help="where the report and figures go (default docs/)")
    parser.add_argument("--resume", action="store_true",
                        help="keep the MD of figures already run with the same scene and seeds "
                             "(only their analysis is redone), continue interrupted ones from "
                             "their checkpoints (md --resume), and keep the results of figures "
                             "not named by --figures")
    parser.add_argument("--report-only", action="store_true",
                        help="rewrite docs/paper-reproduction.md from the results.json of the "
                             "modes already run (and their run directories under --out), no MD")
    args = parser.parse_args()
    if args.report_only:
        refresh_results(args)
        print(f"reproduce.py: wrote {write_report(args.docs)}")
        return
    if not os.access(args.knudsen, os.X_OK):
        sys.exit(f"reproduce.py: no knudsen executable at {args.knudsen}; build first "
                 "(bash scripts/build.sh) or pass --knudsen")
    if args.seeds is None:
        args.seeds = 4 if args.full else 2
    if args.seeds < 1 or args.ranks < 1:
        sys.exit("reproduce.py: --seeds and --ranks must be at least 1")
    args.launcher = mpi_launcher(args.knudsen, min(args.ranks, args.seeds))
    ranks = int(args.launcher[-1]) if args.launcher else 1
    if args.jobs is None:
        args.jobs = max(1, (os.cpu_count() or 1) // ranks)
    print(f"reproduce.py: {args.seeds} seeds per figure, "
          + (f"under {' '.join(args.launcher)}" if args.launcher else "in one process (no MPI)")
          + f", {args.jobs} figure(s) at a time", flush=True)
    mode = "full" if args.full else "default"
    mode_dir = os.path.join(args.out, mode)
    docs_dir = os.path.join(args.docs, "paper", mode)
    os.makedirs(mode_dir, exist_ok=True)
    os.makedirs(docs_dir, exist_ok=True)
    started = time.time()
    records, failures = {}, []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {pool.submit(run_figure, name, args, mode_dir, docs_dir): name
                   for name in args.figures}
        for future in concurrent.futures.as_completed(futures):
            name = futures[future]
            try:
                records[name] = future.result()
                print(f"reproduce.py: {name} done in {records[name]['seconds']:.0f} s", flush=True)
            except Exception as error:  # report every failure, then fail
                failures.append(f"{name}: {error}")
                print(f"reproduce.py: {name} FAILED: {error}", file=sys.stderr, flush=True)
    lengths = ("the paper's" if args.full else
               (f"{args.collect:,} collected" if args.collect else f"{args.fraction:g} of the paper's collection")
               + f", equilibration {'min(paper, 5,000)' if not args.equilibrate else f'{args.equilibrate:,}'}")
    previous = os.path.join(docs_dir, "results.json")
    if args.resume and os.path.exists(previous):  # keep the figures this run did not redo
        for record in json.load(open(previous)).get("figures", []):
            records.setdefault(record["name"], record)
    results = dict(mode=mode, lengths=lengths, jobs=args.jobs, ranks=ranks, seeds=args.seeds,
                   seconds=time.time() - started,
                   figures=[records[n] for n in FIGURES if n in records], failures=failures)
    with open(os.path.join(docs_dir, "results.json.tmp"), "w") as f:
        json.dump(results, f, indent=1)
    os.replace(os.path.join(docs_dir, "results.json.tmp"), os.path.join(docs_dir, "results.json"))
    path = write_report(args.docs)
    print(f"reproduce.py: wrote {path} ({(time.time() - started) / 60:.1f} min)")
    if failures:
        sys.exit("reproduce.py: failed: " + "; ".join(failures))


if __name__ == "__main__":
    main()
