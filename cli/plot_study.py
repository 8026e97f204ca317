"""The map figures of `knudsen study` (embedded in the executable, run on DIR after the study):
the layer edge in units of lambda_wall against Kn = 1/(6 nu_bar L/d) and e, per wall and theory,
the interior heat-flux error of each theory, and the MD-vs-BVP mismatch; as maps (colour and the
value at each point) and as lines against Kn with their one-sd error bars."""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

directory = sys.argv[1]
study = json.load(open(os.path.join(directory, "study.json")))
points = [p["row"] for p in study["points"]]
theories = study["theories"]
axes = list(study["axes"])
walls = ["cold", "hot"]
# besides Kn (from nu_bar and L/d), the axis drawn upwards in the maps and the one telling the lines
# apart: e when it varies, else the first other varying axis
others = [a for a in axes if a not in ("nu_bar", "L_over_d")]
second = "e" if "e" in others else (others[0] if others else None)
label = {"e": "e", "ratio": "$T_H/T_C$", "nu_bar": r"$\bar\nu$", "L_over_d": "L/d"}


def value(p, key):
    v = p.get(key)
    return float("nan") if v is None else float(v)


def group_key(p):
    return tuple((a, p[a]) for a in others)


def group_label(key):
    return ", ".join(f"{label.get(a, a)} = {v:g}" for a, v in key) or "all points"


def lines(ax, key, ylabel):
    groups = {}
    for p in points:
        groups.setdefault(group_key(p), []).append(p)
    for g, members in sorted(groups.items()):
        members.sort(key=lambda p: p["Kn"])
        x = [p["Kn"] for p in members]
        y = [value(p, key) for p in members]
        e = [value(p, key + "_se") if key + "_se" in p else 0.0 for p in members]
        e = [0.0 if math.isnan(v) else v for v in e]
        ax.errorbar(x, y, yerr=e, marker="o", capsize=3, label=group_label(g))
    ax.set_xscale("log")
    ax.set_xlabel(r"Kn = $1/(6\bar\nu L/d)$")
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)


def colour_map(ax, fig, key, title, unit):
    x = [p["Kn"] for p in points]
    y = [p[second] if second else 0.0 for p in points]
    v = [value(p, key) for p in points]
    s = [value(p, key + "_se") if key + "_se" in p else float("nan") for p in points]
    shown = [i for i in range(len(v)) if not math.isnan(v[i])]
    missing = [i for i in range(len(v)) if math.isnan(v[i])]
    if shown:
        sc = ax.scatter([x[i] for i in shown], [y[i] for i in shown], c=[v[i] for i in shown],
                        s=500, marker="s", cmap="viridis")
        fig.colorbar(sc, ax=ax, label=unit)
    if missing:
        ax.scatter([x[i] for i in missing], [y[i] for i in missing], s=500, marker="s",
                   facecolors="none", edgecolors="grey")
    for i in range(len(v)):
        text = "—" if math.isnan(v[i]) else (f"{v[i]:.2g}" if math.isnan(s[i]) else f"{v[i]:.2g}\n±{s[i]:.1g}")
        ax.annotate(text, (x[i], y[i]), ha="center", va="center", fontsize=6, color="white"
                    if not math.isnan(v[i]) else "grey")
    ax.set_xscale("log")
    ax.set_xlabel(r"Kn = $1/(6\bar\nu L/d)$")
    ax.set_ylabel(label.get(second, second) if second else "")
    ax.set_title(title, fontsize=9)
    if len(set(x)) > 1:
        lo, hi = min(x), max(x)
        ax.set_xlim(lo / 1.4, hi * 1.4)
    if second and len(set(y)) > 1:
        span = max(y) - min(y)
        ax.set_ylim(min(y) - 0.15 * span, max(y) + 0.15 * span)


def save(fig, name):
    fig.tight_layout()
    fig.savefig(os.path.join(directory, name), dpi=130)
    plt.close(fig)


title = f"{os.path.basename(study['study'])}: {len(points)} points, {study['replicas']} replicas each"
if "layer" in study["analyses"]:
    fig, grid = plt.subplots(len(theories), 2, figsize=(11, 4.2 * len(theories)), squeeze=False)
    for r, t in enumerate(theories):
        for c, w in enumerate(walls):
            colour_map(grid[r][c], fig, f"layer_edge_lambda_{w}_{t}",
                       f"{t}: Knudsen layer at the {w} wall (heat-flux error edge)",
                       r"edge from the wall / $\lambda_{wall}$")
    fig.suptitle(title + r"; $\lambda_{wall} = d/(6\nu_{wall})$", fontsize=10)
    save(fig, "layer-map.png")
    fig, grid = plt.subplots(len(theories), 2, figsize=(11, 4 * len(theories)), squeeze=False)
    for r, t in enumerate(theories):
        for c, w in enumerate(walls):
            lines(grid[r][c], f"layer_edge_lambda_{w}_{t}", r"layer edge / $\lambda_{wall}$")
            grid[r][c].set_title(f"{t}: {w} wall", fontsize=9)
    grid[0][0].legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    save(fig, "layer-edges.png")
if "compare" in study["analyses"]:
    fig, grid = plt.subplots(1, len(theories), figsize=(5.5 * len(theories), 4.2), squeeze=False)
    for c, t in enumerate(theories):
        colour_map(grid[0][c], fig, f"interior_error_percent_{t}",
                   f"{t}: interior heat-flux error", "100 (q_theory - q)/q, %")
    fig.suptitle(title, fontsize=10)
    save(fig, "interior-error-map.png")
    fig, grid = plt.subplots(1, len(theories), figsize=(5.5 * len(theories), 4), squeeze=False)
    for c, t in enumerate(theories):
        lines(grid[0][c], f"interior_error_percent_{t}", "interior heat-flux error, %")
        grid[0][c].axhline(0, color="k", lw=0.8)
        grid[0][c].set_title(t, fontsize=9)
    grid[0][0].legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    save(fig, "interior-error.png")
if "bvp" in study["analyses"]:
    fig, grid = plt.subplots(1, 2, figsize=(11, 4), squeeze=False)
    for c, q in enumerate(["T", "nu"]):
        ax = grid[0][c]
        for t in theories:
            members = sorted(points, key=lambda p: p["Kn"])
            groups = {}
            for p in members:
                groups.setdefault(group_key(p), []).append(p)
            for g, ms in sorted(groups.items()):
                ax.plot([p["Kn"] for p in ms], [value(p, f"bvp_{q}_rms_error_percent_{t}") for p in ms],
                        marker="o", label=f"{t}, {group_label(g)}")
        ax.set_xscale("log")
        ax.set_xlabel(r"Kn = $1/(6\bar\nu L/d)$")
        ax.set_ylabel(f"rms of 100 (BVP - MD)/MD in {'T' if q == 'T' else 'nu'}, %")
        ax.grid(True, which="both", alpha=0.3)
    grid[0][0].legend(fontsize=6)
    fig.suptitle(title + ": MD against the BVP on the reduced domain", fontsize=10)
    save(fig, "bvp-mismatch.png")
