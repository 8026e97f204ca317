#!/usr/bin/python3
"""Reproduce the paper's Figures 2-8 end to end: MD, `knudsen layer`, `knudsen compare`, figures,
and docs/paper-reproduction.md.

    examples/paper/reproduce.py            # default lengths (a fraction of the paper's), minutes
    examples/paper/reproduce.py --full     # the paper's run lengths
    examples/paper/reproduce.py --figures fig7 --collect 200 --out /tmp/x   # a quick check

Each figure's scene (examples/paper/figN.toml) holds the paper's parameters and run lengths; the
default mode scales the data collection to --fraction of it (and equilibration to at most 5,000
collisions per particle, many times the thermal diffusion time across L). Runs go to
OUT/<mode>/<figure>/ (OUT defaults to out/paper, which git ignores); the figures (PNG) and a
results.json go to docs/paper/<mode>/, and docs/paper-reproduction.md is regenerated from the
results.json of every mode that has been run. MD runs go --jobs at a time (default: the number
of cores).
"""
import argparse
import concurrent.futures
import json
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

# What the paper says of each figure (captions and Section 4), and what we measure for it.
FIGURES = {
    "fig2": dict(caption="e = 1, ν̄ = 0.05 (1/Kn = 10.5), T_H/T_C = 2, L/d = 35",
                 paper="q_x error a few percent in the interior, rising quickly past ~10% towards "
                       "both walls; the rise and the abrupt change of dT/dx coincide with "
                       "(ℓ/λ)_wall = 2.5 at each wall"),
    "fig3": dict(caption="e = 1, ν̄ = 0.1 (1/Kn = 21.0), T_H/T_C = 2, L/d = 35",
                 paper="as Fig. 2: (ℓ/λ)_wall = 2.5 marks the layer at both walls"),
    "fig4": dict(caption="e = 1, ν̄ = 0.1, T_H/T_C = 14, L/d = 35",
                 paper="the two Knudsen layers have quite different thicknesses (dense cold wall, "
                       "dilute hot wall); (ℓ/λ)_wall = 2.5 still marks each"),
    "fig5": dict(caption="e = 0.99, ν̄ = 0.05, T_H/T_C = 2, L/d = 35",
                 paper="inelastic: the q_x error still rises sharply in the layers; the dT/dx "
                       "change at x/L ≈ 0.2 is subtle"),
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


def scaled_scene(text, collect, equilibrate):
    """The scene with its [run] lengths replaced."""
    text = re.sub(r"(?m)^equilibrate\s*=\s*\d+", f"equilibrate = {equilibrate}", text)
    return re.sub(r"(?m)^collect\s*=\s*\d+", f"collect = {collect}", text)


def run_lengths(text):
    equilibrate = int(re.search(r"(?m)^equilibrate\s*=\s*(\d+)", text).group(1))
    collect = int(re.search(r"(?m)^collect\s*=\s*(\d+)", text).group(1))
    return equilibrate, collect


def run(command, log):
    with open(log, "a") as out:
        out.write("$ " + " ".join(command) + "\n")
        out.flush()
        result = subprocess.run(command, stdout=subprocess.PIPE, stderr=out, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} failed with status {result.returncode}; see {log}")
    return result.stdout


def run_figure(name, args, mode_dir, docs_dir):
    """MD, layer analysis and comparison for one figure. Returns its results record."""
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
    open(log, "w").close()
    scene = os.path.join(work, name + ".toml")
    with open(scene, "w") as f:
        f.write(scaled_scene(scene_text, collect, equilibrate))
    knudsen = args.knudsen
    started = time.time()
    run([knudsen, "md", scene, "-o", os.path.join(work, "run.h5"), "--csv",
         os.path.join(work, "profiles.csv"), "--summary", os.path.join(work, "md.json"),
         "--checkpoint", "60"], log)
    md_seconds = time.time() - started
    layer = json.loads(run([knudsen, "layer", "--input", os.path.join(work, "profiles.csv"),
                            "--theory", "both", "--json"], log))
    report = os.path.join(work, "report")
    run([knudsen, "compare", "--input", os.path.join(work, "profiles.csv"), "-o", report], log)
    for figure in ("profiles.png", "bvp.png"):
        shutil.copyfile(os.path.join(report, figure), os.path.join(docs_dir, f"{name}-{figure}"))
    md = json.load(open(os.path.join(work, "md.json")))
    summary = json.load(open(os.path.join(report, "summary.json")))
    return dict(name=name, equilibrate=equilibrate, collect=collect,
                paper_equilibrate=paper_equilibrate, paper_collect=paper_collect,
                md_seconds=md_seconds, seconds=time.time() - started, md=md, layer=layer,
                compare=summary)


# ---------------------------------------------------------------- the report

def fmt(value, digits=3, unit=""):
    return "—" if value is None else f"{value:.{digits}f}{unit}"


def edge_cell(wall):
    if wall.get("error_edge") is None:
        note = wall.get("error_edge_note", "")
        return "none" + (f" ({note.split(':')[0]})" if note else "")
    return (f"{wall['error_edge']:.3f} ± {wall['error_edge_uncertainty']:.3f} "
            f"({wall['error_edge_lambda']:.1f} λ)")


def figure_section(record, mode):
    name = record["name"]
    info = FIGURES[name]
    md = record["md"]
    lines = [f"### {name}: {info['caption']}", ""]
    lines.append(f"**Paper:** {info['paper']}.")
    lines.append("")
    lines.append(f"Run ({mode}): {record['collect']:,} collisions per particle collected after "
                 f"{record['equilibrate']:,} (paper: {record['paper_collect']:,} after "
                 f"{record['paper_equilibrate']:,}); N = {md['N']:,}; MD {record['md_seconds']:.0f} s "
                 f"at {md['collisions_per_second'] / 1e6:.2f} M collisions/s; warnings: "
                 f"{'; '.join(md.get('warnings', [])) or 'none'}.")
    lines.append("")
    lines.append(f"![{name}: nu, T, dT/dx, q error](paper/{mode}/{name}-profiles.png)")
    lines.append("")
    theories = record["layer"]["theories"]
    lines.append("| wall | heat-flux error edge, x/L from wall (in λ_wall): Jenkins | Garzó–Dufty | "
                 "(ℓ/λ)_wall = 2.5 | 5.0 | dT/dx edge |")
    lines.append("|---|---|---|---|---|---|")
    for wall in ("cold", "hot"):
        j = theories["jenkins"]["walls"][wall]
        g = theories["garzo-dufty"]["walls"][wall]
        dTdx = j.get("dTdx_edge")
        lines.append(f"| {wall} | {edge_cell(j)} | {edge_cell(g)} | {fmt(j['rule_2_5'])} | "
                     f"{fmt(j['rule_5_0'])} | "
                     f"{fmt(dTdx) + ' ± ' + fmt(j['dTdx_edge_uncertainty']) if dTdx is not None else 'none'} |")
    lines.append("")
    interior = [f"{label} {fmt(theories[key].get('interior_error_percent'), 1, '%')}"
                for key, label in (("jenkins", "Jenkins"), ("garzo-dufty", "Garzó–Dufty"))]
    share = theories["jenkins"].get("layer_share")
    method = {"error_edge": "heat-flux error edges", "rule_2_5": "2.5 λ_wall rule"}.get(
        theories["jenkins"].get("layer_share_method"), "—")
    lines.append(f"Interior heat-flux error: {', '.join(interior)}. The two layers cover "
                 f"{fmt(share and 100 * share, 0, '%')} of the domain (from the {method}).")
    failures = {t: r.get("error_edge_failure") for t, r in theories.items() if r.get("error_edge_failure")}
    for t, why in failures.items():
        lines.append(f"No error edge from {t}: {why}.")
    lines.append("")
    if name.startswith("fig8"):
        lines.append(f"![{name}: MD vs BVP](paper/{mode}/{name}-bvp.png)")
        lines.append("")
        lines.append("| theory | ν: max / RMS error | T: max / RMS error |")
        lines.append("|---|---|---|")
        for t, r in record["compare"]["results"].items():
            b = r["bvp"]
            lines.append(f"| {t} | {b['nu_max_error_percent']:.2f}% / {b['nu_rms_error_percent']:.2f}% | "
                         f"{b['T_max_error_percent']:.2f}% / {b['T_rms_error_percent']:.2f}% |")
        lines.append("")
    return lines


def write_report(docs):
    modes = [m for m in ("default", "full")
             if os.path.exists(os.path.join(docs, "paper", m, "results.json"))]
    results = {m: json.load(open(os.path.join(docs, "paper", m, "results.json"))) for m in modes}
    lines = ["# Reproducing the paper's Figures 2–8",
             "",
             "Generated by `examples/paper/reproduce.py` (default lengths) and "
             "`examples/paper/reproduce.py --full` (the paper's lengths); do not edit by hand.",
             "Every number below comes from those runs; rerun either command to regenerate it.",
             "Distances are from the wall in units of L; λ_wall = d/(6 ν̄_wall); the error-edge "
             "uncertainty is one standard deviation (docs/knudsen-layer.md).",
             ""]
    lines.append("## Run times (measured on this machine)")
    lines.append("")
    lines.append("| mode | collisions per particle | wall time | MD jobs at a time |")
    lines.append("|---|---|---|---|")
    for m in modes:
        r = results[m]
        lines.append(f"| {m} | {r['lengths']} | {r['seconds'] / 60:.1f} min | {r['jobs']} |")
    lines.append("")
    for m in modes:
        r = results[m]
        lines.append(f"## {m.capitalize()} lengths")
        lines.append("")
        if r.get("failures"):
            lines.append("**Failures:** " + "; ".join(r["failures"]))
            lines.append("")
        for record in r["figures"]:
            lines += figure_section(record, m)
    path = os.path.join(docs, "paper-reproduction.md")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(path + ".tmp", path)
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--full", action="store_true", help="the paper's run lengths")
    parser.add_argument("--fraction", type=float, default=0.25,
                        help="default mode: share of the paper's data collection (default 0.25)")
    parser.add_argument("--collect", type=int, help="collisions per particle to collect (overrides)")
    parser.add_argument("--equilibrate", type=int, help="collisions per particle to equilibrate")
    parser.add_argument("--figures", nargs="+", default=list(FIGURES), choices=list(FIGURES))
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--knudsen", default=os.path.join(ROOT, "build", "cli", "knudsen"))
    parser.add_argument("--out", default=os.path.join(ROOT, "out", "paper"),
                        help="where the runs go (default out/paper)")
    parser.add_argument("--docs", default=os.path.join(ROOT, "docs"),
                        help="where the report and figures go (default docs/)")
    args = parser.parse_args()
    if not os.access(args.knudsen, os.X_OK):
        sys.exit(f"reproduce.py: no knudsen executable at {args.knudsen}; build first "
                 "(bash scripts/build.sh) or pass --knudsen")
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
    results = dict(mode=mode, lengths=lengths, jobs=args.jobs, seconds=time.time() - started,
                   figures=[records[n] for n in args.figures if n in records], failures=failures)
    with open(os.path.join(docs_dir, "results.json.tmp"), "w") as f:
        json.dump(results, f, indent=1)
    os.replace(os.path.join(docs_dir, "results.json.tmp"), os.path.join(docs_dir, "results.json"))
    path = write_report(args.docs)
    print(f"reproduce.py: wrote {path} ({(time.time() - started) / 60:.1f} min)")
    if failures:
        sys.exit("reproduce.py: failed: " + "; ".join(failures))


if __name__ == "__main__":
    main()
