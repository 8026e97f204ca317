#!/usr/bin/python3
"""knudsen's BVP solver against scipy.integrate.solve_bvp, side by side, on the same problem.

Both solve the conduction problem of paper Section 3.2 in the same variables (ln T, z, q, nu_cum)
with the same right-hand side and Jacobian: scipy calls knudsen's closures through
bench/conduction_capi.cpp, so the comparison is of the solvers, not of the physics code (and
scipy gets knudsen's fast f for free). Both start from the same first guess on the same
11-node mesh and are asked for the same tolerance: for scipy the RMS collocation residual
|y' - f| / (1 + |f|) per interval, for knudsen that and its error estimate.

A second scipy configuration is what a scipy user would write: the closure as a numpy function of
the same variables (Jenkins: eqs 7, 16, 19, 20; Garzo-Dufty: eqs 8-16, 21, 22, its dn/dx term
carried through dP/dx = 0), and no Jacobian (scipy's finite differences). Each is checked against
knudsen's right-hand side to 1e-12 before use, over states from dilute to past random close packing.

Accuracy is measured the same way for both: the largest relative error of T and nu over 2001
uniform points against a reference solution (knudsen at tol 1e-11, order 8; bench_bvp computes
knudsen's own errors against the same reference). knudsen's times come from bench_bvp (Google
Benchmark), scipy's from time.perf_counter (the median of --repetitions solves).

The machine is shared and its speed drifts by up to 2x over minutes, so the two are timed in
interleaved rounds: in each round, for every case and tolerance, bench_bvp runs that case at
every order and then scipy runs it, seconds apart. The table gives the median over the rounds of
each time, and for the speed-up the median (and the range) over the rounds of the ratio within a
round, which a drift over minutes leaves alone.

    /usr/bin/python3 bench/compare_scipy.py --build build --rounds 5 --repetitions 3

writes docs/bvp-benchmark.md (the table) and docs/bvp-accuracy-vs-time.png (the plot).
For a quick look, `--scipy-only --cases fig8a` runs only scipy (both configurations) on the
cases whose name contains fig8a and prints the rows; either option means no docs are written.
"""

import argparse
import ctypes
import json
import math
import os
import statistics
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import solve_bvp

CASES = [  # name, theory, nu_bar, e, ratio, L/d  (as in bench/bvp_benchmark.cpp)
    ("fig8a/garzo-dufty", "garzo-dufty", 0.15, 0.99, 1.0, 35.0),
    ("fig8a/jenkins", "jenkins", 0.15, 0.99, 1.0, 35.0),
    ("fig8c/garzo-dufty", "garzo-dufty", 0.025, 0.99, 1.0, 35.0),
    ("fig8c/jenkins", "jenkins", 0.025, 0.99, 1.0, 35.0),
    ("hard-e0.5/garzo-dufty", "garzo-dufty", 0.1, 0.5, 2.0, 35.0),
    ("hard-ratio100/garzo-dufty", "garzo-dufty", 0.1, 0.9, 100.0, 35.0),
]
TOLERANCES = [1e-3, 1e-6, 1e-9]
ORDERS = [4, 6, 8, 10]
SAMPLES = 2001


class Conduction:
    """The conduction problem through the C interface."""

    def __init__(self, library, theory, nu_bar, e, ratio, L_over_d):
        self.lib = library
        self.handle = library.knudsen_conduction_create(
            theory.encode(), nu_bar, e, ratio, L_over_d, b"carnahan-starling")
        if not self.handle:
            raise ValueError("invalid parameters")
        self.nu_bar, self.ratio = nu_bar, ratio

    def fun(self, x, y):
        x = np.ascontiguousarray(x, dtype=float)
        y = np.ascontiguousarray(y, dtype=float)
        f = np.empty_like(y)
        self.lib.knudsen_conduction_rhs(self.handle, x.size, x.ctypes.data, y.ctypes.data,
                                        f.ctypes.data)
        return f

    def fun_jac(self, x, y):
        x = np.ascontiguousarray(x, dtype=float)
        y = np.ascontiguousarray(y, dtype=float)
        J = np.empty((4, 4, x.size))
        self.lib.knudsen_conduction_jacobian(self.handle, x.size, x.ctypes.data, y.ctypes.data,
                                             J.ctypes.data)
        return J

    def bc(self, ya, yb):  # eqs 25-28
        return np.array([ya[0], ya[3], yb[0] - math.log(self.ratio), yb[3] - self.nu_bar])

    def bc_jac(self, ya, yb):
        dya = np.zeros((4, 4))
        dyb = np.zeros((4, 4))
        dya[0, 0] = dya[1, 3] = dyb[2, 0] = dyb[3, 3] = 1.0
        return dya, dyb

    def first_guess(self, x):
        """knudsen's own first guess (elastic_guess in conduction_solve.cpp): T^{3/2} linear,
        nu proportional to 1/T with mean nu-bar, q from the effective conductivity at T = 1."""
        growth = self.ratio ** 1.5 - 1.0
        T = (1.0 + growth * x) ** (2.0 / 3.0)
        mean_inverse_T = 1.0 if abs(growth) < 1e-12 else 3.0 * ((1.0 + growth) ** (1 / 3) - 1) / growth
        scale = self.nu_bar / mean_inverse_T
        z_mean = self.lib.knudsen_conduction_z(self.handle, self.nu_bar)
        slope = self.fun(np.array([0.5]), np.array([[0.0], [z_mean], [1.0], [0.0]]))[0, 0]
        q = (1.0 / slope) * (2.0 / 3.0) * growth  # -K_eff (2/3)(R^{3/2} - 1)
        pole = self.lib.knudsen_conduction_nu(self.handle, 50.0)
        nu = np.minimum(scale / T, 0.5 * pole)
        z = np.array([self.lib.knudsen_conduction_z(self.handle, v) for v in nu])
        cumulative = scale * x if abs(growth) < 1e-12 else \
            scale * 3.0 * ((1.0 + growth * x) ** (1 / 3) - 1.0) / growth
        return np.vstack([np.log(T), z, np.full_like(x, q), cumulative])

    def physical(self, y):
        nu = np.array([self.lib.knudsen_conduction_nu(self.handle, z) for z in y[1]])
        return np.exp(y[0]), nu


class NumpyClosure:
    """A closure written in numpy, in the variables of Conduction.fun (what a scipy user would
    write): a subclass gives fun(x, y); check() compares it with knudsen's compiled rhs."""

    def __init__(self, conduction, e, L_over_d):
        self.conduction = conduction
        self.e, self.d = e, 1.0 / L_over_d

    def check(self):
        """The largest relative difference from knudsen's rhs over 2000 random states: T from
        0.05 to 150 (colder than the cold wall, hotter than ratio 100), nu from 0.0025 to 0.95
        (past random close packing); RuntimeError above 1e-12 or where either is not finite. What
        is left, about 1e-14, is the round-off of 1 - nu near nu = 0.95 amplified by
        g0 ~ (1 - nu)^-3; below random close packing it is about 3e-15."""
        rng = np.random.default_rng(1)
        m = 2000
        x = rng.uniform(0, 1, m)
        y = np.vstack([rng.uniform(-3, 5, m), rng.uniform(-6, 3, m), rng.uniform(-500, 500, m),
                       rng.uniform(0, 0.2, m)])
        ours, theirs = self.fun(x, y), self.conduction.fun(x, y)
        worst = np.max(np.abs(ours - theirs) / (1e-300 + np.abs(theirs)))
        if not worst <= 1e-12:  # NaN fails too
            raise RuntimeError(f"{type(self).__name__} differs from knudsen's rhs by {worst:.1e}")
        return worst


class NumpyJenkins(NumpyClosure):
    """Jenkins (1998) with Carnahan-Starling in numpy: the same equations as Conduction.fun."""

    def fun(self, x, y):
        theta, z, q = y[0], y[1], y[2]
        T = np.exp(theta)
        sigma = 1.0 / (1.0 + np.exp(-z))
        nu, nu_z = sigma, sigma * (1.0 - sigma)  # pole 1
        d, pi = self.d, math.pi
        g0 = (2 - nu) / (2 * (1 - nu) ** 3)  # eq 16
        dg0 = (5 - 2 * nu) / (2 * (1 - nu) ** 4)
        n = 6 * nu / (pi * d ** 3)
        K = 75 / (64 * d ** 2 * math.sqrt(pi)) * np.sqrt(T) * (  # eq 7
            1 / g0 + 24 * nu / 5 + 144 / 25 * (1 + 32 / (9 * pi)) * nu ** 2 * g0)
        P_T = n * (1 + 4 * nu * g0)  # eq 19: P = n T (1 + 4 nu g0)
        P_nu = 6 / (pi * d ** 3) * T * (1 + 8 * nu * g0 + 4 * nu ** 2 * dg0)
        gamma = 24 * nu * g0 / (d * math.sqrt(pi)) * (1 - self.e) * n * T ** 1.5  # eq 20
        return np.vstack([-q / (T * K), P_T / P_nu * q / (K * nu_z), -gamma, nu])


class NumpyGarzoDufty(NumpyClosure):
    """Garzo & Dufty (1999) with Carnahan-Starling in numpy: the same equations as Conduction.fun.
    q = -K dT/dx - M dn/dx (eq 8) with dn/dx = -(6/(pi d^3)) (P_T/P_nu) dT/dx from dP/dx = 0
    (eq 17), so q = -A dT/dx with A = K - (6/(pi d^3)) M P_T/P_nu."""

    def fun(self, x, y):
        theta, z, q = y[0], y[1], y[2]
        T = np.exp(theta)
        sigma = 1.0 / (1.0 + np.exp(-z))
        nu, nu_z = sigma, sigma * (1.0 - sigma)  # pole 1
        e, d, pi = self.e, self.d, math.pi
        g0 = (2 - nu) / (2 * (1 - nu) ** 3)  # eq 16
        dg0 = (5 - 2 * nu) / (2 * (1 - nu) ** 4)
        c = 32 * (1 - e) * (1 - 2 * e ** 2) / (81 - 17 * e + 30 * e ** 2 * (1 - e))  # eq 13
        zeta = 5 / 12 * (1 - e ** 2) * (1 + 3 / 32 * c) * g0  # eq 11
        nu_k = (1 + e) / 3 * (1 + 33 / 16 * (1 - e) + (19 - 3 * e) / 1024 * c) * g0  # eq 10
        p = 1 + 2 * (1 + e) * nu * g0  # eq 12
        dp = 2 * (1 + e) * (g0 + nu * dg0)
        kappa_k = 2 / 3 * (1 + (1 + p) * c / 2 + 3 / 5 * (1 + e) ** 2 * nu * g0 * (  # eq 9
            2 * e - 1 + ((1 + e) / 2 - 5 / (3 * (1 + e))) * c)) / (nu_k - 2 * zeta)
        # eqs 14-15, with n d ln g0/dn = nu g0'/g0 (not nu g0') and
        # (p*/3)(1 + n d ln p*/dn) c* = (c*/3)(p* + nu dp*/dnu)
        n_dln_g0 = nu * dg0 / g0
        mu_k = 2 * ((1 + n_dln_g0) * zeta * kappa_k + c / 3 * (p + nu * dp)
                    - 4 / 5 * (1 + e) * (e * (1 - e) + (4 / 3 + e * (1 - e)) * c / 4) * nu * g0
                    * (1 + n_dln_g0 / 2)) / (2 * nu_k - 3 * zeta)
        collisional = 1 + 6 / 5 * (1 + e) * nu * g0
        K = 75 / (64 * d ** 2 * math.sqrt(pi)) * np.sqrt(T) * (  # eq 8, dT/dx term
            kappa_k * collisional + 256 / (25 * pi) * (1 + e) * (1 + 7 / 32 * c) * nu ** 2 * g0)
        M = 25 * math.sqrt(pi) / 128 * d * T ** 1.5 * mu_k * collisional / nu  # eq 8, dn/dx term
        dn_dnu = 6 / (pi * d ** 3)
        n = dn_dnu * nu
        P_T = n * p  # eq 21: P = n T p*
        P_nu = dn_dnu * T * (p + nu * dp)
        # eq 22
        gamma = 12 * nu * g0 / (d * math.sqrt(pi)) * (1 - e ** 2) * (1 + 3 / 32 * c) * n * T ** 1.5
        r = P_T / P_nu  # eq 17: dnu/dx = -r dT/dx
        A = K - dn_dnu * M * r
        return np.vstack([-q / (T * A), r * q / (A * nu_z), -gamma, nu])


NUMPY_CLOSURES = {"jenkins": NumpyJenkins, "garzo-dufty": NumpyGarzoDufty}


def load_library(build):
    library = ctypes.CDLL(os.path.join(build, "bench", "libknudsen_conduction_capi.so"))
    library.knudsen_conduction_create.restype = ctypes.c_void_p
    library.knudsen_conduction_create.argtypes = [ctypes.c_char_p] + [ctypes.c_double] * 4 + [
        ctypes.c_char_p]
    for name in ("knudsen_conduction_rhs", "knudsen_conduction_jacobian"):
        getattr(library, name).argtypes = [ctypes.c_void_p, ctypes.c_int] + [ctypes.c_void_p] * 3
    for name in ("knudsen_conduction_nu", "knudsen_conduction_z"):
        getattr(library, name).restype = ctypes.c_double
        getattr(library, name).argtypes = [ctypes.c_void_p, ctypes.c_double]
    return library


def reference(build, case, work):
    """T and nu at SAMPLES uniform points: knudsen at tol 1e-11, order 8."""
    name, theory, nu_bar, e, ratio, L = case
    path = os.path.join(work, name.replace("/", "-") + "-reference.csv")
    subprocess.run([os.path.join(build, "cli", "knudsen"), "bvp", "--theory", theory,
                    "--nu-bar", str(nu_bar), "--e", str(e), "--ratio", str(ratio),
                    "--L-over-d", str(L), "--tol", "1e-11", "--order", "8",
                    "--points", str(SAMPLES), "-o", path],
                   check=True, stderr=subprocess.DEVNULL)
    with open(path) as table:
        lines = [line for line in table if not line.startswith("#")]
    header = lines[0].strip().split(",")
    data = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    return data[:, header.index("T")], data[:, header.index("nu")]


def run_scipy(problem, tol, exact, repetitions, fun=None):
    """scipy on the problem; with `fun` (a numpy closure) instead of knudsen's, and no Jacobian."""
    x0 = np.linspace(0.0, 1.0, 11)
    y0 = problem.first_guess(x0)
    times, result = [], None
    for _ in range(repetitions):
        start = time.perf_counter()
        if fun is None:
            result = solve_bvp(problem.fun, problem.bc, x0, y0, fun_jac=problem.fun_jac,
                               bc_jac=problem.bc_jac, tol=tol, max_nodes=1_000_000)
        else:
            result = solve_bvp(fun, problem.bc, x0, y0, tol=tol, max_nodes=1_000_000)
        times.append(time.perf_counter() - start)
        if not result.success:
            break
    row = {"time_us": 1e6 * statistics.median(times), "ok": bool(result.success),
           "nodes": int(result.x.size), "message": result.message}
    if result.success:
        T, nu = problem.physical(result.sol(np.linspace(0.0, 1.0, SAMPLES)))
        row["error"] = float(max(np.max(np.abs(T - exact[0]) / exact[0]),
                                 np.max(np.abs(nu - exact[1]) / exact[1])))
    return row


def run_knudsen(build, name, tol):
    """One bench_bvp run of one case at one tolerance, every order: the collocation runs only
    (NAME/orderK/tolT), not its multiple shooting."""
    pattern = "^" + name.replace(".", "\\.") + f"/order[0-9]+/tol{tol:.0e}$"
    out = subprocess.run([os.path.join(build, "bench", "bench_bvp"), "--benchmark_format=json",
                          "--benchmark_filter=" + pattern],
                         check=True, capture_output=True, text=True).stdout
    rows = {}
    for benchmark in json.loads(out)["benchmarks"]:
        name, order, tol = benchmark["run_name"].rsplit("/", 2)
        if not order.startswith("order"):
            continue
        assert benchmark["time_unit"] == "us"
        rows[(name, int(order[len("order"):]), float(tol[len("tol"):]))] = {
            "time_us": benchmark["real_time"], "ok": benchmark["ok"] > 0.5,
            "nodes": int(benchmark.get("nodes", 0)), "error": benchmark.get("error")}
    return rows


def median_rows(rounds):
    """Per key: the first round's row (nodes, error), with the median time over the rounds and
    ok only if every round converged."""
    merged = {}
    for key in rounds[0]:
        rows = [r[key] for r in rounds if key in r]
        row = dict(rows[0])
        row["ok"] = all(r["ok"] for r in rows)
        row["time_us"] = statistics.median(r["time_us"] for r in rows)
        merged[key] = row
    return merged


def fastest_orders(knudsen):
    """Per (case, tol): the order whose median time over the rounds is the least (converged)."""
    fastest = {}
    for (name, order, tol), row in knudsen.items():
        best = fastest.get((name, tol))
        if row["ok"] and (best is None or row["time_us"] < knudsen[(name, best, tol)]["time_us"]):
            fastest[(name, tol)] = order
    return fastest


def speedups(knudsen_rounds, peer_rounds, order_of):
    """Per (case, tol): the ratio of the peer's time to knudsen's at the order order_of(case, tol)
    within each round; their median, least and largest."""
    result = {}
    for key in peer_rounds[0]:
        ratios = []
        order = order_of(key)
        if order is None:
            continue
        for ours, theirs in zip(knudsen_rounds, peer_rounds):
            mine, peer = ours.get((key[0], order, key[1])), theirs.get(key)
            if mine and peer and mine["ok"] and peer["ok"]:
                ratios.append(peer["time_us"] / mine["time_us"])
        if ratios:
            result[key] = (statistics.median(ratios), min(ratios), max(ratios))
    return result


def format_time(us):
    return f"{us / 1000:.2f} ms" if us >= 1000 else f"{us:.0f} µs"


def write_table(path, knudsen, scipy, scipy_numpy, ratios, fastest, command, rounds, load):
    lines = [
        "# knudsen bvp against scipy.integrate.solve_bvp",
        "",
        "Generated by `" + command + f"` on this machine (2 cores, the other one shared with "
        f"other work; 1-minute load average {load[0]:.2f} at the start of the run and "
        f"{load[1]:.2f} at its end, the run itself counting about 1 — a busy other core "
        "slows scipy more than knudsen and so flatters the ratios, see docs/bvp.md): "
        f"{rounds} interleaved rounds, each timing, for every case and tolerance in turn, knudsen "
        "(bench_bvp, every order) and then scipy, seconds apart; times are medians over the "
        "rounds. Same problem, variables, Jacobian, first guess "
        "and initial mesh for both (see the script's docstring). *error*: the largest relative "
        "error of T and ν over 2001 points against knudsen at tol 1e-11, order 8. *scipy*: "
        "solve_bvp calling knudsen's compiled right-hand side and Jacobian; *scipy, numpy f*: "
        "solve_bvp with the case's closure (Jenkins or Garzó–Dufty) written in numpy and no "
        "Jacobian. *speed-up*: scipy's time over knudsen's at the same tolerance within a round, "
        "the median over the rounds (in brackets the least and the largest), for each scipy "
        "column: against knudsen's default order 6, and against its fastest order for that case "
        "and tolerance (the order of least median time, named).",
        "",
        "| case | tol | " + " | ".join(f"knudsen order {order}" for order in ORDERS) +
        " | scipy | speed-up, order 6 | speed-up, fastest order | scipy, numpy f | "
        "speed-up, order 6 | speed-up, fastest order |",
        "|---|---|" + "---|" * len(ORDERS) + "---|---|---|---|---|---|",
    ]

    def cell(row):
        if row is None or not row["ok"]:
            return "failed" + (f" ({row['message']})" if row and "message" in row else "")
        return f"{format_time(row['time_us'])}, err {row['error']:.1e}, {row['nodes']} nodes"

    for case in CASES:
        for tol in TOLERANCES:
            ours = [knudsen.get((case[0], order, tol)) for order in ORDERS]
            row = f"| {case[0]} | {tol:.0e} | " + " | ".join(cell(r) for r in ours)
            for peer, (at_six, at_fastest) in zip((scipy, scipy_numpy), ratios):
                theirs = peer.get((case[0], tol))
                if theirs is None:
                    row += " | — | — | —"
                    continue
                row += f" | {cell(theirs)}"
                for ratio, label in ((at_six, ""),
                                     (at_fastest, f" at order {fastest.get((case[0], tol))}")):
                    speedup = "—"
                    if (case[0], tol) in ratio:
                        middle, least, largest = ratio[(case[0], tol)]
                        speedup = f"{middle:.0f}× ({least:.0f}–{largest:.0f}){label}"
                    row += f" | {speedup}"
            lines.append(row + " |")
    lines.append("")
    with open(path, "w") as out:
        out.write("\n".join(lines))


def plot(path, knudsen, scipy, scipy_numpy):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, axes = plt.subplots(2, 3, figsize=(15, 9), sharex=False)
    styles = {4: ("o-", "tab:blue"), 6: ("s-", "tab:green"), 8: ("^-", "tab:purple"),
              10: ("P-", "tab:brown")}
    for axis, case in zip(axes.flat, CASES):
        for order in ORDERS:
            points = [knudsen[(case[0], order, tol)] for tol in TOLERANCES
                      if knudsen.get((case[0], order, tol), {}).get("ok")]
            marker, colour = styles[order]
            axis.loglog([p["time_us"] / 1000 for p in points],
                        [max(p["error"], 1e-16) for p in points], marker, color=colour,
                        label=f"knudsen order {order}")
        points = [scipy[(case[0], tol)] for tol in TOLERANCES
                  if scipy.get((case[0], tol), {}).get("ok")]
        if points:
            axis.loglog([p["time_us"] / 1000 for p in points],
                        [max(p["error"], 1e-16) for p in points], "D--", color="tab:red",
                        label="scipy solve_bvp (order 4)")
        else:
            axis.text(0.5, 0.5, "scipy solve_bvp failed\nat every tolerance",
                      transform=axis.transAxes, ha="center", color="tab:red")
        points = [scipy_numpy[(case[0], tol)] for tol in TOLERANCES
                  if scipy_numpy.get((case[0], tol), {}).get("ok")]
        if points:
            axis.loglog([p["time_us"] / 1000 for p in points],
                        [max(p["error"], 1e-16) for p in points], "v:", color="tab:orange",
                        label="scipy solve_bvp, numpy f, no Jacobian")
        axis.set_title(case[0])
        axis.set_xlabel("wall time per solve [ms]")
        axis.set_ylabel("max relative error of T, ν")
        axis.grid(True, which="both", alpha=0.3)
        axis.legend(fontsize=8)
    figure.suptitle("Conduction problem (paper Sec. 3.2): accuracy against time at tol 1e-3, 1e-6, "
                    "1e-9 (median of repeated runs)")
    figure.tight_layout()
    figure.savefig(path, dpi=110)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--docs", default="docs")
    parser.add_argument("--rounds", type=int, default=5,
                        help="interleaved rounds of knudsen then scipy")
    parser.add_argument("--repetitions", type=int, default=3,
                        help="scipy solves per case and round (their median)")
    parser.add_argument("--cases", default="",
                        help="only the cases whose name contains this (writes no docs)")
    parser.add_argument("--scipy-only", action="store_true",
                        help="run only scipy, print its rows (writes no docs)")
    args = parser.parse_args()
    command = "/usr/bin/python3 bench/compare_scipy.py " + " ".join(sys.argv[1:])
    library = load_library(args.build)
    work = os.path.join(args.build, "bench", "compare-scipy")
    os.makedirs(work, exist_ok=True)

    cases = []
    for case in CASES:
        if args.cases not in case[0]:
            continue
        exact = reference(args.build, case, work)
        problem = Conduction(library, *case[1:])
        numpy_closure = NUMPY_CLOSURES[case[1]](problem, case[3], case[5])
        worst = numpy_closure.check()
        print(f"numpy closure {case[0]}: largest relative difference from knudsen's rhs "
              f"{worst:.1e}", file=sys.stderr)
        cases.append((case, exact, problem, numpy_closure))
    knudsen_rounds, scipy_rounds, numpy_rounds = [], [], []
    load_at_start = os.getloadavg()[0]
    writes_docs = not (args.scipy_only or args.cases)
    for round_index in range(args.rounds):
        ours, scipy, scipy_numpy = {}, {}, {}
        for case, exact, problem, numpy_closure in cases:
            for tol in TOLERANCES:
                # knudsen just before scipy on the same case, seconds apart: the machine's speed
                # drifts over minutes, and a ratio is taken within a (case, tol, round)
                if writes_docs:  # knudsen's times go into the docs only
                    ours.update(run_knudsen(args.build, case[0], tol))
                row = run_scipy(problem, tol, exact, args.repetitions)
                scipy[(case[0], tol)] = row
                print(f"round {round_index + 1}: scipy {case[0]} tol {tol:.0e}: {row}",
                      file=sys.stderr)
                row = run_scipy(problem, tol, exact, args.repetitions, fun=numpy_closure.fun)
                scipy_numpy[(case[0], tol)] = row
                print(f"round {round_index + 1}: scipy+numpy {case[0]} tol {tol:.0e}: {row}",
                      file=sys.stderr)
        if writes_docs:
            knudsen_rounds.append(ours)
        scipy_rounds.append(scipy)
        numpy_rounds.append(scipy_numpy)
    scipy, scipy_numpy = median_rows(scipy_rounds), median_rows(numpy_rounds)

    if not writes_docs:  # the docs come from full runs only
        return
    load = (load_at_start, os.getloadavg()[0])
    knudsen = median_rows(knudsen_rounds)
    fastest = fastest_orders(knudsen)
    ratios = tuple((speedups(knudsen_rounds, peer, lambda key: 6),
                    speedups(knudsen_rounds, peer, fastest.get))
                   for peer in (scipy_rounds, numpy_rounds))
    os.makedirs(args.docs, exist_ok=True)
    write_table(os.path.join(args.docs, "bvp-benchmark.md"), knudsen, scipy, scipy_numpy, ratios,
                fastest, command, args.rounds, load)
    plot(os.path.join(args.docs, "bvp-accuracy-vs-time.png"), knudsen, scipy, scipy_numpy)
    with open(os.path.join(work, "results.json"), "w") as out:
        json.dump({"rounds": args.rounds,
                   "knudsen": {"/".join(map(str, k)): v for k, v in knudsen.items()},
                   "scipy": {"/".join(map(str, k)): v for k, v in scipy.items()},
                   "scipy_numpy": {"/".join(map(str, k)): v for k, v in scipy_numpy.items()}},
                  out, indent=1)


if __name__ == "__main__":
    main()
