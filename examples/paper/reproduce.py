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
    run([knudsen, "compare", "--input", os.path.join(work, "profiles.csv"), "--fit-jump", "-o", report],
        log)
    for figure in ("profiles.png", "bvp.png"):
        shutil.copyfile(os.path.join(report, figure), os.path.join(docs_dir, f"{name}-{figure}"))
    md = json.load(open(os.path.join(work, "md.json")))
    summary = json.load(open(os.path.join(report, "summary.json")))
    return dict(name=name, equilibrate=equilibrate, collect=collect,
                paper_equilibrate=paper_equilibrate, paper_collect=paper_collect,
                md_seconds=md_seconds, seconds=time.time() - started, md=md, layer=layer,
                compare=summary, bvp_mismatch=bvp_mismatch(report))


def read_csv(path):
    """A knudsen CSV (# comments, a header line) as a dict of float columns."""
    with open(path) as f:
        rows = [line.strip().split(",") for line in f if line.strip() and not line.startswith("#")]
    header, data = rows[0], rows[1:]
    return {name: [float(r[k]) if r[k] not in ("", "nan") else float("nan") for r in data]
            for k, name in enumerate(header)}


def bvp_mismatch(report_dir):
    """How far the BVP is from MD in shape, for each theory: the largest |MD - BVP| of nu and T
    as a share of the MD profile's range (max - min), and the RMS of (MD - BVP)/standard error
    (1 when the two agree within the noise). The relative errors of `knudsen compare` hide a
    mismatch in a nearly flat profile (Fig. 8c: T varies by 4%); these show it."""
    table = read_csv(os.path.join(report_dir, "profiles.csv"))
    out = {}
    for theory in sorted({c.split("_bvp_")[1] for c in table if "_bvp_" in c}):
        record = {}
        for q in ("nu", "T"):
            md, se, bvp = table[q], table[q + "_se"], table[f"{q}_bvp_{theory}"]
            points = [(m, s, b) for m, s, b in zip(md, se, bvp)
                      if all(v == v for v in (m, s, b)) and s > 0]
            values = [m for m, _, _ in points]
            spread = max(values) - min(values)
            record[q + "_max_over_range"] = max(abs(m - b) for m, _, b in points) / spread
            record[q + "_rms_in_se"] = (sum(((m - b) / s) ** 2 for m, s, b in points)
                                        / len(points)) ** 0.5
            record[q + "_below_fraction"] = sum(m < b for m, _, b in points) / len(points)
            record[q + "_min_over_max"] = min(values) / max(values)
        out[theory] = record
    return out


# ---------------------------------------------------------------- the report

def fmt(value, digits=3, unit=""):
    return "—" if value is None else f"{value:.{digits}f}{unit}"


def edge_cell(wall):
    if wall.get("error_edge") is None:
        note = wall.get("error_edge_note", "")
        return "none" + (f" ({note.split(':')[0]})" if note else "")
    sd = wall.get("error_edge_uncertainty")
    if sd is None:  # an open interval: show it
        low, high = (wall.get("error_edge_interval") or [None, None])[:2]
        spread = f"95%: {fmt(low)}–{fmt(high)}"
    else:
        spread = f"± {sd:.3f}"
    return f"{wall['error_edge']:.3f} {spread} ({wall['error_edge_lambda']:.1f} λ)"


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
        lines.append("| theory | ν: max / RMS relative error | T: max / RMS relative error | "
                     "ν: max \\|ΔMD−BVP\\| / range of ν, RMS of Δ/σ | T: the same |")
        lines.append("|---|---|---|---|---|")
        for t, r in record["compare"]["results"].items():
            b = r["bvp"]
            m = record.get("bvp_mismatch", {}).get(t)
            shape = (["—", "—"] if m is None else
                     [f"{100 * m[q + '_max_over_range']:.0f}%, {m[q + '_rms_in_se']:.1f}σ"
                      for q in ("nu", "T")])
            lines.append(f"| {t} | {b['nu_max_error_percent']:.2f}% / {b['nu_rms_error_percent']:.2f}% | "
                         f"{b['T_max_error_percent']:.2f}% / {b['T_rms_error_percent']:.2f}% | "
                         f"{shape[0]} | {shape[1]} |")
        lines.append("")
    return lines


def edge_in_lambda(wall, method="error_edge"):
    """(edge, sigma) of `method` (error_edge or dTdx_edge) in units of lambda_wall, or None."""
    if wall.get(method) is None:
        return None
    sd = wall.get(method + "_uncertainty")  # None: the interval is open (unbounded)
    return wall[method] / wall["lambda_wall"], (float("inf") if sd is None else sd / wall["lambda_wall"])


def findings_section(result):
    """The paper's statements against our measurements, with a verdict from the uncertainties,
    and the likely reasons where they differ. Verdicts: within 2 sigma is agreement."""
    mode = result["mode"]
    figures = {r["name"]: r for r in result["figures"]}
    rows, below, above, unresolved, noisy_wall = [], [], [], [], []
    for name in ("fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8a"):
        if name not in figures:
            continue
        walls = figures[name]["layer"]["theories"]["jenkins"]["walls"]
        cells = []
        for wall in ("cold", "hot"):
            found = edge_in_lambda(walls[wall])
            if found is None:
                note = walls[wall].get("error_edge_note", "") or "no edge"
                cells.append(f"{wall}: none ({note.split(':')[0].split('(')[0].strip()})")
                (noisy_wall if "noise" in note else unresolved).append(f"{name} {wall}")
                continue
            edge, sigma = found
            verdict = "agrees" if abs(edge - 2.5) <= 2 * sigma else "differs"
            if verdict == "differs":
                (below if edge < 2.5 else above).append(f"{name} {wall} ({edge:.1f} ± {sigma:.1f} λ)")
            cells.append(f"{wall}: {edge:.1f} ± {sigma:.1f} λ ({verdict})")
        rows.append(f"| {name} | the heat-flux error rises at (ℓ/λ)_wall ≈ 2.5 | "
                    f"{'; '.join(cells)} |")
    dTdx_near = []
    for name in ("fig2", "fig5"):
        if name not in figures:
            continue
        walls = figures[name]["layer"]["theories"]["jenkins"]["walls"]
        cells = []
        for wall in ("cold", "hot"):
            w = walls[wall]
            found = edge_in_lambda(w, "dTdx_edge")
            if found is None:
                cells.append(f"{wall}: none")
                continue
            edge, sigma = found
            if name != "fig2":  # the paper gives no position for Fig. 5, only "subtle"
                cells.append(f"{wall}: {edge:.1f} ± {sigma:.1f} λ = {w['dTdx_edge']:.2f} L")
                continue
            verdict = "agrees" if abs(edge - 2.5) <= 2 * sigma else "differs"
            if verdict == "differs":
                dTdx_near.append(f"{name} {wall} ({edge:.1f} ± {sigma:.1f} λ)")
            cells.append(f"{wall}: {edge:.1f} ± {sigma:.1f} λ ({verdict})")
        paper = ("the abrupt change of dT/dx coincides with (ℓ/λ)_wall = 2.5" if name == "fig2" else
                 "the change of dT/dx (at x/L ≈ 0.2) is subtle in an inelastic system")
        rows.append(f"| {name} | {paper} | dT/dx edge {'; '.join(cells)} |")
    interior = []
    # the paper gives magnitudes: |error| in [low, high] percent, within 2 sigma
    for name, paper, low, high in (("fig2", "a few percent", 0, 5), ("fig3", "a few percent", 0, 5),
                                   ("fig4", "a few percent", 0, 5), ("fig7", "about 30%", 20, 40)):
        if name not in figures:
            continue
        t = figures[name]["layer"]["theories"]
        parts, ok = [], True
        for key, label in (("jenkins", "Jenkins"), ("garzo-dufty", "Garzó–Dufty")):
            value, sigma = t[key].get("interior_error_percent"), t[key].get("interior_error_uncertainty")
            if value is None:
                parts.append(f"{label} —")
                ok = False
                continue
            sigma = sigma or 0.0
            ok = ok and low - 2 * sigma <= abs(value) <= high + 2 * sigma
            parts.append(f"{label} {value:+.1f} ± {sigma:.1f}%")
        interior.append(name)
        rows.append(f"| {name} | interior q_x error {paper} | {', '.join(parts)} "
                    f"({'agrees' if ok else 'differs'}) |")
    for name in ("fig4", "fig6"):
        if name not in figures:
            continue
        walls = figures[name]["layer"]["theories"]["jenkins"]["walls"]
        c, h = walls["cold"], walls["hot"]
        rows.append(f"| {name} | the two layers differ in thickness (dense cold wall, dilute hot "
                    f"wall) | 2.5 λ rule: cold {c['rule_2_5']:.3f} L, hot {h['rule_2_5']:.3f} L; "
                    f"error edge: cold {fmt(c.get('error_edge'))}, hot {fmt(h.get('error_edge'))} "
                    f"({'agrees' if h['rule_2_5'] > 2 * c['rule_2_5'] else 'differs'}) |")
    mismatch = {}
    for name, paper in (("fig8a", "BVP agrees excellently with MD; layers ~20% of the domain"),
                        ("fig8c", "noticeable BVP–MD mismatch; the layers fill the domain")):
        if name not in figures:
            continue
        r = figures[name]
        walls = r["layer"]["theories"]["jenkins"]["walls"]
        rule_share = min(1.0, (walls["cold"]["rule_2_5"] or 1) + (walls["hot"]["rule_2_5"] or 1))
        m = r.get("bvp_mismatch", {}).get("jenkins")
        b = r["compare"]["results"]["jenkins"]["bvp"]
        mismatch[name] = m
        shape = ("" if m is None else
                 f"; largest T mismatch {100 * m['T_max_over_range']:.0f}% of T's range, "
                 f"RMS {m['T_rms_in_se']:.1f} standard errors")
        rows.append(f"| {name} | {paper} | layers {100 * rule_share:.0f}% by the 2.5 λ rule; "
                    f"Jenkins BVP: T max error {b['T_max_error_percent']:.1f}%{shape} |")
    lines = [f"## Against the paper (from the {mode} runs)", "",
             "Each statement of the paper's Section 4 beside what we measure; an edge or an error "
             "*agrees* when it lies within two standard deviations of the paper's value. Edges are "
             "Jenkins's (Garzó–Dufty's are the same to the digits shown: both use the measured "
             "profiles, and the edge depends on the error's shape, not its level).", "",
             "| figure | the paper | we measure |", "|---|---|---|"] + rows + [""]
    lines += ["### Where we differ, and the likely reasons", ""]
    if below:
        lines.append(
            f"- **Error edges nearer the wall than 2.5 λ_wall** ({', '.join(below)}). Our edge is "
            "where the error comes back within τ = 5 percentage points of the interior plateau "
            "(docs/knudsen-layer.md), i.e. where the layer's excess has nearly died out; the "
            "paper judged by eye that its 2.5 λ_wall lines coincide with the rise, drawn on an "
            "axis spanning tens of percent, i.e. with where the rise becomes visible. The two agree within "
            "about one mean free path. A lower threshold moves the edge outwards but needs "
            "longer runs to stay above the noise (try `knudsen layer --input "
            f"out/paper/{mode}/fig2/profiles.csv --theory jenkins --e 1 --L-over-d 35 "
            "--threshold 3`; at 2 the edges become marginal).")
    if above:
        lines.append(
            f"- **Error edges farther from the wall than 2.5 λ_wall** ({', '.join(above)}). At "
            "ν̄ = 0.15, 2.5 λ_wall = 2.5 d/(6ν) is about 3 d, under three strips of 1.17 d, and "
            "the first reported point is already 1.5 strips from the wall: the edge is placed "
            "from two or three points, one of them a one-sided difference, so its position in λ "
            "is coarse. Likely also: structure on the scale of d next to a hard wall (spheres "
            "stacking against it) enters the error there, and that is not the kinetic layer the "
            "2.5 λ rule describes.")
    if dTdx_near:
        lines.append(
            f"- **The dT/dx edge sits nearer the wall than 2.5 λ_wall** ({', '.join(dTdx_near)}). "
            "Our dT/dx detector marks where the slope departs from the interior line by 20% of "
            "the interior's largest |dT/dx| (`--dTdx-threshold 0.2`), chosen so that it stays "
            "above the noise of a second-order difference; the slope starts to bend earlier, by "
            "less than that. Read by eye, as the paper did, panel (c) of our figures bends "
            "farther out. The heat-flux error edge is the criterion the paper itself "
            "recommends, and the one to trust (docs/knudsen-layer.md).")
    if noisy_wall:
        lines.append(
            f"- **No edge where the noise at the wall exceeds the threshold** "
            f"({', '.join(noisy_wall)}). The derivative at the point nearest the wall is "
            "one-sided, with about 3.6 times the noise of the centred ones, and the percent error "
            "divides by q, which at the cold wall of an inelastic system is small (the heat flux "
            "has mostly been dissipated on its way from the hot wall); where that noise exceeds "
            "the threshold and the departure is not significant the detector refuses rather than "
            "guessing. The paper's runs "
            "were "
            + ("the same length" if mode == "full" else "four times longer")
            + ", and its figures show this wall's error without an uncertainty.")
    if unresolved:
        lines.append(
            f"- **Layer thinner than the first reported point** ({', '.join(unresolved)}): the "
            "strips adjacent to the walls are left out, as in the paper, so the first reported "
            "point is 1.5 strips (0.05 L) from the wall; a layer thinner than that (the dense "
            "cold wall of a steep temperature ratio, 2.5 λ_wall ≈ 0.06 L) cannot be resolved "
            "by any detector on these strips. This is the paper's 'different thickness at the "
            "two walls', seen as a bound.")
    if "fig8a" in mismatch and "fig8c" in mismatch and mismatch["fig8a"] and mismatch["fig8c"]:
        a, c = mismatch["fig8a"], mismatch["fig8c"]
        lines.append(
            "- **Fig. 8: the relative errors alone would invert the paper's conclusion.** The "
            "largest relative T error is larger in the dense case, because T varies far more "
            f"there (the dissipation at ν̄ = 0.15 cools the centre to "
            f"{100 * a.get('T_min_over_max', float('nan')):.0f}% of the temperature next to the "
            f"walls, against {100 * c.get('T_min_over_max', float('nan')):.0f}% at ν̄ = 0.025) "
            "and the error is divided by a small T. Measured against each profile's own "
            "variation the paper's finding holds: the T mismatch is "
            f"{100 * a['T_max_over_range']:.0f}% of T's range in Fig. 8a and "
            f"{100 * c['T_max_over_range']:.0f}% in Fig. 8c. Both are statistically significant "
            f"({a['T_rms_in_se']:.1f} and {c['T_rms_in_se']:.1f} standard errors RMS: the MD "
            "noise is small), so 'excellent agreement' is about size, not a test. "
            + (f"In the dilute system the MD temperature lies below the no-slip BVP at "
               f"{100 * c.get('T_below_fraction', 0):.0f}% of the points: "
               if c.get("T_below_fraction", 0) > 0.5 else "In the dilute system: ")
            + "the wall temperatures the BVP is given are the MD values next to the walls, inside "
            "the Knudsen layers, where the temperature jumps; a slip condition (the paper's "
            "conclusion) would give the BVP the extrapolated, apparent values instead.")
    if not (below or above or noisy_wall or unresolved):
        lines.append("- None beyond the statistical uncertainty.")
    lines.append("")
    return lines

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
        if not s or "jenkins" not in s.get("results", {}):
            continue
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
    if modes:
        lines += findings_section(results["full" if "full" in modes else "default"])
        lines += temperature_jump_section(jump_summaries(results["full" if "full" in modes else "default"]))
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


def refresh_results(args):
    """Adds what later versions of this script derive from a run (bvp_mismatch) to the
    results.json of runs made before, from their report directories under --out."""
    for mode in ("default", "full"):
        path = os.path.join(args.docs, "paper", mode, "results.json")
        if not os.path.exists(path):
            continue
        results = json.load(open(path))
        for record in results["figures"]:
            report = os.path.join(args.out, mode, record["name"], "report")
            if "bvp_mismatch" not in record and os.path.exists(os.path.join(report, "profiles.csv")):
                record["bvp_mismatch"] = bvp_mismatch(report)
        with open(path + ".tmp", "w") as f:
            json.dump(results, f, indent=1)
        os.replace(path + ".tmp", path)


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
