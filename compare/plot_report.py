#!/usr/bin/python3
"""Figures of a `knudsen compare` report, in the style of the paper's Figures 2-8.

Usage: plot_report.py REPORT_DIR

Reads REPORT_DIR/summary.json, REPORT_DIR/profiles.csv and REPORT_DIR/bvp_<theory>.csv (and,
where compare solved them, bvp_jump_<theory>.csv and bvp_jump_fitted_<theory>.csv: the full-domain
BVP with temperature-jump walls, kinetic theory's and the fitted C), and writes
  REPORT_DIR/profiles.png  (a) nu, (b) T/T_C, (c) dT/dx, (d) percent error in q_x: MD as symbols
                           with error bars, each theory's BVP solution as a line in (a) and (b),
                           each theory's q_x on MD's nu and T in (d); in (c) and (d) the detected
                           edges with their 95% intervals (bars along the top) and the interior
                           plateau with its 95% band; in (d) the points masked by the detector
                           (|q| too small for a percentage, near q = 0) as crosses, and a note;
  REPORT_DIR/bvp.png       (a) nu and (b) T/T_C from MD and from each theory's BVP (the paper's
                           Fig. 8), the temperature-jump BVPs dashed (kinetic C) and dash-dotted
                           (fitted C).
Both carry summary.json's "title" (knudsen compare --title) and, below the panels, a legend for
every line, the (l/lambda)_wall = 2.5 and 5.0 positions from both walls included.
Written to temporary names and renamed, so a failed run leaves no half-written figure.
"""
import json
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

STYLE = {  # the paper's: Jenkins thin solid red, Garzo-Dufty thick dotted black
    "jenkins": dict(color="tab:red", linestyle="-", linewidth=1.2, label="Jenkins (1998)"),
    "garzo-dufty": dict(color="black", linestyle=":", linewidth=2.2, label="Garzó & Dufty (1999)"),
}
MAX_EDGE = 0.5  # the detector tries edges up to this distance from a wall (change_point.hpp)
# The (l/lambda)_wall positions, as in the paper: 2.5 thin black, 5.0 thick blue; solid from the
# cold wall, dash-dot from the hot wall.
RULES = (("rule_2_5", "2.5", "black", 0.8), ("rule_5_0", "5.0", "tab:blue", 2.0))
WALL_STYLE = (("cold", "-"), ("hot", "-."))


def style(name, **changes):
    s = dict(STYLE.get(name, dict(color="tab:green", linestyle="-", linewidth=1.2, label=name)))
    s.update(changes)
    return s


def read_csv(path):
    with open(path) as f:
        lines = [line for line in f if line.strip() and not line.startswith("#")]
    names = [n.strip() for n in lines[0].split(",")]
    data = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    return {name: data[:, i] for i, name in enumerate(names)}


def layer_lines(ax, walls):
    for wall, dashes in WALL_STYLE:
        for key, _, colour, width in RULES:
            distance = walls[wall].get(key)
            if distance is None:
                continue
            x = distance if wall == "cold" else 1.0 - distance
            ax.axvline(x, color=colour, linestyle=dashes, linewidth=width, alpha=0.7)


def layer_line_legend(walls):
    """(handle, label) for each (l/lambda)_wall line that is drawn."""
    entries = []
    for key, value, colour, width in RULES:
        for wall, dashes in WALL_STYLE:
            if walls[wall].get(key) is not None:
                entries.append((Line2D([], [], color=colour, linestyle=dashes, linewidth=width,
                                       alpha=0.7),
                                rf"$(\ell/\lambda)_{{wall}}$ = {value} from the {wall} wall"))
    return entries


def md_points(ax, x, y, se, label="MD (± 1 standard error)"):
    ax.errorbar(x, y, yerr=se, fmt="o", markersize=4, markerfacecolor="none", color="tab:gray",
                ecolor="tab:gray", elinewidth=0.8, capsize=1.5, label=label, zorder=3)


def plateau_band(ax, model, x_from, x_to, colour):
    """The fitted interior plateau sum_k c_k (x - 1/2)^k with its pointwise 95% band (1.96 sd from
    the coefficients' covariance), between the edges."""
    if not model or "plateau" not in model or not x_to > x_from:
        return False
    c = np.asarray(model["plateau"])
    cov = np.asarray(model["plateau_covariance"])
    x = np.linspace(x_from, x_to, 100)
    basis = np.vstack([(x - 0.5) ** k for k in range(len(c))])
    centre = c @ basis
    half = 1.96 * np.sqrt(np.maximum(np.einsum("ij,ik,kj->j", basis, cov, basis), 0.0))
    ax.fill_between(x, centre - half, centre + half, color=colour, alpha=0.3, linewidth=0,
                    zorder=3.5)  # over the data's line, which it would hide under
    ax.plot(x, centre, color=colour, linewidth=0.9, linestyle="--", alpha=0.9, zorder=3.6)
    return True


def edge_bars(ax, walls, key, colour, height, x):
    """Each wall's edge `key` as a marker with its 95% interval, along the top of the panel
    (height in axes fraction); an open end dotted to the largest edge tried, with an arrow; a wall
    without an edge says so there, with the test's p-value. Returns the interior between the
    edges (or the points nearest the walls) and whether an edge was drawn."""
    bounds = {"cold": float(np.min(x)), "hot": float(np.max(x))}
    drawn = said = False
    transform = ax.get_xaxis_transform()
    for wall in ("cold", "hot"):
        w = walls.get(wall, {})
        edge = w.get(key)
        if edge is None:
            if key in w:  # examined, none found
                p = w.get(key + "_p_value")
                ax.text(0.015 if wall == "cold" else 0.985, height,
                        "no layer" + (f" (p = {p:.2g})" if p is not None else ""), color=colour,
                        fontsize=7, ha="left" if wall == "cold" else "right", va="center",
                        transform=ax.transAxes, zorder=4)
                said = True
            continue
        low, high = w.get(key + "_interval") or (None, None)
        to_x = (lambda s: s) if wall == "cold" else (lambda s: 1.0 - s)
        bounds[wall] = to_x(edge)
        ax.plot([to_x(edge)], [height], marker="v", color=colour, markersize=5, transform=transform,
                clip_on=False, zorder=4)
        ax.plot([to_x(low if low is not None else edge), to_x(high if high is not None else edge)],
                [height, height], color=colour, linewidth=1.6, transform=transform, zorder=4,
                solid_capstyle="butt")
        for end in (low, high):
            if end is not None:
                ax.plot([to_x(end)], [height], marker="|", color=colour, markersize=7,
                        transform=transform, zorder=4)
        if high is None:  # the data do not bound it: open towards the interior
            ax.plot([to_x(edge), to_x(MAX_EDGE)], [height, height], color=colour, linewidth=1.2,
                    linestyle=":", transform=transform, zorder=4)
            ax.plot([to_x(MAX_EDGE)], [height], marker=">" if wall == "cold" else "<",
                    color=colour, markersize=5, transform=transform, zorder=4)
        drawn = True
    return bounds, drawn, drawn or said


def masked_points(ax, x, y, masked_x, colour):
    """Points the detector left out (|q| too small for a percentage) as crosses, without error
    bars; those beyond the axis drawn at its edge as triangles. Call after the limits are set."""
    if not masked_x:
        return False, False
    keep = np.array([np.any(np.isclose(xi, masked_x, atol=1e-9)) for xi in x])
    low, high = ax.get_ylim()
    beyond = False
    for xi, yi in zip(x[keep], y[keep]):
        if not np.isfinite(yi):
            continue
        if low <= yi <= high:
            ax.plot(xi, yi, "x", color=colour, markersize=6, zorder=4)
        else:
            beyond = True
            ax.plot(xi, high if yi > high else low, "^" if yi > high else "v", color=colour,
                    markersize=5, markerfacecolor="none", zorder=4, clip_on=False)
    return True, beyond


def save(fig, path):
    temporary = path + ".tmp.png"
    fig.savefig(temporary, dpi=130)
    plt.close(fig)
    os.replace(temporary, path)


def finish(fig, title, columns, note=None):
    """The figure's title, its legend below the panels (one list of (handle, label) per column)
    and a note under it; the panels take the rest of the height."""
    rows = max(len(column) for column in columns)
    handles, labels = [], []
    for column in columns:
        padded = column + [(Line2D([], [], linestyle="none"), "")] * (rows - len(column))
        handles += [h for h, _ in padded]
        labels += [label for _, label in padded]
    height = fig.get_figheight()
    row = 0.18 / height  # a legend row of 7.5-point text, as a share of the height
    below = (0.25 / height if note else 0.0) + 0.01
    fig.legend(handles, labels, loc="lower center", ncol=len(columns), fontsize=7.5,
               frameon=False, bbox_to_anchor=(0.5, below))
    if note:
        fig.text(0.5, 0.01, note, ha="center", va="bottom", fontsize=7.5, wrap=True)
    fig.suptitle(title, fontsize=10)  # tight_layout keeps room for it
    fig.tight_layout(rect=(0, below + rows * row + 0.01, 1, 1))


def profiles_figure(report, summary, md, theories, walls, title):
    x = md["x"]
    zeros = np.zeros_like(x)
    fig, axes = plt.subplots(2, 2, figsize=(10, 8.8), sharex=True)
    (a, b), (c, d) = axes
    md_points(a, x, md["nu"], md.get("nu_se", zeros))
    a.set_ylabel(r"$\nu$")
    md_points(b, x, md["T"], md.get("T_se", zeros))
    b.set_ylabel(r"$T/T_C$")
    md_points(c, x, md["dTdx"], md.get("dTdx_se", zeros))
    c.set_ylabel(r"$dT/dx$  ($T_C/L$)")
    for name in theories:
        bvp_path = os.path.join(report, "bvp_" + name + ".csv")
        if os.path.exists(bvp_path):
            bvp = read_csv(bvp_path)
            label = f"{style(name)['label']}: BVP solution"
            a.plot(bvp["x"], bvp["nu"], **style(name, label=label))
            b.plot(bvp["x"], bvp["T"], **style(name, label=label))
    results = summary.get("results", {})
    layers = {name: results.get(name, {}).get("layers", {}) for name in theories}

    # (c): the dT/dx edges and plateau (from the measured dT/dx alone: one theory's report holds
    # them, the same in every theory's)
    detected = band = marked_c = False
    first = next((layers[n] for n in theories if layers[n]), {})
    if first:
        bounds, detected, marked_c = edge_bars(c, first.get("walls", {}), "dTdx_edge", "tab:gray", 0.95, x)
        band = plateau_band(c, first.get("dTdx_model"), bounds["cold"], bounds["hot"], "tab:gray")

    # (d): each theory's q_x error on MD's nu and T, its edges, plateau and masked points
    masked_any = beyond_any = False
    shown = []
    for k, name in enumerate(theories):
        column = "q_error_percent_" + name
        if column not in md:
            continue
        layer = layers.get(name, {})
        masked_x = layer.get("error_masked_x") or []
        y = np.array(md[column], dtype=float)
        se = np.array(md.get("q_error_se_" + name, zeros), dtype=float)
        keep = np.array([not np.any(np.isclose(xi, masked_x, atol=1e-9)) for xi in x])
        shown.append((name, y, keep, masked_x))
        s = style(name, label=f"(d) {style(name)['label']}: its $q_x$ on MD's $\\nu$, $T$")
        s.pop("linestyle")
        d.errorbar(x, np.where(keep, y, np.nan), yerr=np.where(keep, se, np.nan), fmt="-o",
                   markersize=3, capsize=1.5, zorder=3, **s)
        if layer:
            colour = style(name)["color"]
            bounds, found, _ = edge_bars(d, layer.get("walls", {}), "error_edge", colour,
                                      0.95 - 0.05 * k, x)
            detected |= found
            band |= plateau_band(d, layer.get("error_model"), bounds["cold"], bounds["hot"],
                                 colour)
    d.axhline(0.0, color="gray", linewidth=0.6)
    d.set_ylabel(r"error in $q_x$ (%)")
    if shown:
        values = np.concatenate([np.where(keep, y, np.nan) for _, y, keep, _ in shown])
        errors = np.concatenate([np.asarray(md.get("q_error_se_" + n, zeros)) for n, *_ in shown])
        if np.isfinite(values + errors).any():  # else every point is masked: matplotlib's limits
            top, bottom = np.nanmax(values + errors), np.nanmin(values - errors)
            span = max(top - bottom, 1e-9)
            d.set_ylim(bottom - 0.05 * span, top + 0.2 * span)  # room for the edges along the top
        for name, y, _, masked_x in shown:
            masked, beyond = masked_points(d, x, y, masked_x, style(name)["color"])
            masked_any |= masked
            beyond_any |= beyond
    else:
        d.text(0.5, 0.5, "no measured heat flux", ha="center", transform=d.transAxes)
    if marked_c:  # room for the edges along the top
        low, high = c.get_ylim()
        c.set_ylim(low, high + 0.12 * (high - low))
    for ax, label in zip(axes.flat, "abcd"):
        layer_lines(ax, walls)
        ax.set_xlim(0, 1)
        ax.set_title(f"({label})", loc="left", fontsize=10)
    c.set_xlabel(r"$x/L$")
    d.set_xlabel(r"$x/L$")
    a.legend(fontsize=7.5)

    detection = [(h, label) for h, label in zip(*d.get_legend_handles_labels())]
    if detected:
        detection.append((Line2D([], [], color="dimgray", marker="v", markersize=5, linewidth=1.6),
                          "detected edge, its 95% interval (grey: of dT/dx; dotted: open)"))
    if band:
        detection.append(((Patch(color="dimgray", alpha=0.3),
                           Line2D([], [], color="dimgray", linestyle="--", linewidth=0.9)),
                          "interior plateau (fitted), its 95% band"))
    note = None
    if masked_any:
        detection.append((Line2D([], [], color="dimgray", marker="x", linestyle="none"),
                          "masked: |q| too small for a percentage"))
        note = ("(d) Crosses: points where |q| is too small for a meaningful percentage (near the "
                "crossing of q = 0), masked: the detector leaves them out"
                + ("; triangles: masked points beyond the axis." if beyond_any else "."))
    finish(fig, title, [layer_line_legend(walls), detection], note)
    save(fig, os.path.join(report, "profiles.png"))


def bvp_figure(report, summary, md, theories, walls, title):
    x = md["x"]
    zeros = np.zeros_like(x)
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 5.4))
    md_points(left, x, md["nu"], md.get("nu_se", zeros))
    md_points(right, x, md["T"], md.get("T_se", zeros))
    results = summary.get("results", {})
    for name in theories:
        bvp_path = os.path.join(report, "bvp_" + name + ".csv")
        if os.path.exists(bvp_path):
            bvp = read_csv(bvp_path)
            s = style(name, label=f"{style(name)['label']}: BVP solution, the paper's (reduced "
                                  "domain, no-slip walls)")
            left.plot(bvp["x"], bvp["nu"], **s)
            right.plot(bvp["x"], bvp["T"], **s)
        result = results.get(name, {})
        kinetic = result.get("bvp_jump", {}).get("kinetic", {}).get("walls", {})
        fit = result.get("jump_fit") or {}
        what = {
            "bvp_jump_": "kinetic C"
            + (f" = {kinetic['cold']['C']:.2f} (cold), {kinetic['hot']['C']:.2f} (hot)"
               if "cold" in kinetic and "hot" in kinetic else ""),
            "bvp_jump_fitted_": "fitted C"
            + (f" = {fit['C']:.3f} ± {fit['C_se']:.3f}" if "C" in fit and "C_se" in fit else ""),
        }
        for prefix, dashes in (("bvp_jump_", "--"), ("bvp_jump_fitted_", "-.")):
            path = os.path.join(report, prefix + name + ".csv")
            if not os.path.exists(path):
                continue
            jump = read_csv(path)
            s = style(name, linestyle=dashes, linewidth=1.0,
                      label=f"{style(name)['label']}: BVP solution, full domain, "
                      f"temperature-jump walls, {what[prefix]}")
            left.plot(jump["x"], jump["nu"], **s)
            right.plot(jump["x"], jump["T"], **s)
    for ax, label in ((left, "a"), (right, "b")):
        layer_lines(ax, walls)
        ax.set_xlim(0, 1)
        ax.set_xlabel(r"$x/L$")
        ax.set_title(f"({label})", loc="left", fontsize=10)
    left.set_ylabel(r"$\nu$")
    right.set_ylabel(r"$T/T_C$")
    lines = list(zip(*left.get_legend_handles_labels()))
    share = summary.get("layer_share")
    if share is not None:  # compare's summary gives the first theory's
        first = theories[0] if theories else ""
        method = results.get(first, {}).get("layers", {}).get("layer_share_method")
        how = {"error_edge": f" (to {style(first)['label']}'s $q_x$ error edges)",
               "rule_2_5": r" (to 2.5 $\lambda_{wall}$ from each wall: an edge is missing)"}
        title += f"\nKnudsen layers{how.get(method, '')}: {share:.0%} of the domain"
    finish(fig, title, [lines, layer_line_legend(walls)])
    save(fig, os.path.join(report, "bvp.png"))


def main(report):
    summary = json.load(open(os.path.join(report, "summary.json")))
    md = read_csv(os.path.join(report, "profiles.csv"))
    theories = summary["theories"]
    walls = summary["walls"]
    title = textwrap.fill(summary.get("title", ""), 130)  # the default names the input's header
    profiles_figure(report, summary, md, theories, walls, title)
    bvp_figure(report, summary, md, theories, walls, title)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
