"""Statistics behind the verdicts of examples/paper/reproduce.py (docs/paper-reproduction.md).

Small functions a referee can check line by line; each is tested on synthetic data with a known
answer in tests/examples/test_paper_stats.py. The Knudsen-layer edges themselves come from
`knudsen layer` (compare/change_point.*); nothing here re-implements them.
"""
import math
import re

import numpy as np
from scipy import stats

# One line of `knudsen combine`'s (and `knudsen md --replicas`'s) scatter check in a profile
# header, e.g.
# "# knudsen combine: q: R = 1.001 +- 0.498 (chi2 = 28.08, dof = 28, effective dof = 2.02;
#  significant below R = 0.000 and above R = 1.728): q_se not scaled"
# (effective dof: the degrees of freedom of R's spread, fewer than dof when the strips' errors are
# correlated or the runs' errors differ; absent when it equals dof)
_SCATTER = re.compile(
    r"^# knudsen combine: (?P<name>\w+): R = (?P<R>[-+0-9.eE]+) \+- (?P<R_se>[-+0-9.eE]+) "
    r"\(chi2 = (?P<chi2>[-+0-9.eE]+), dof = (?P<dof>\d+)"
    r"(?:, effective dof = (?P<dof_eff>[-+0-9.eE]+))?; significant below R = "
    r"(?P<low>[-+0-9.eE]+) and above R = (?P<high>[-+0-9.eE]+)\): \w+ (?P<action>.*)$")
_RUNS = re.compile(r"^# knudsen combine: mean of (?P<runs>\d+) independent runs")


def read_csv(path):
    """A knudsen CSV (# comments, a header line) as a dict of float columns."""
    with open(path) as f:
        rows = [line.strip().split(",") for line in f if line.strip() and not line.startswith("#")]
    header, data = rows[0], rows[1:]
    return {name: [float(r[k]) if r[k] not in ("", "nan") else float("nan") for r in data]
            for k, name in enumerate(header)}


def scatter_check(path):
    """The scatter check a combined profile's header records: {"runs": K, "quantities": {name:
    {R, R_se, chi2, dof, dof_eff, low, high, scaled}}}; scaled is True when the standard errors were
    multiplied by R (the seeds' scatter differs from the errors beyond 2 sigma). Quantities the
    check skipped are absent; runs is None for a profile that was not combined."""
    out = {"runs": None, "quantities": {}}
    with open(path) as f:
        for line in f:
            if not line.startswith("#"):
                break
            line = line.rstrip("\n")
            m = _RUNS.match(line)
            if m:
                out["runs"] = int(m.group("runs"))
            m = _SCATTER.match(line)
            if m:
                out["quantities"][m.group("name")] = dict(
                    R=float(m.group("R")), R_se=float(m.group("R_se")), chi2=float(m.group("chi2")),
                    dof=int(m.group("dof")),
                    dof_eff=float(m.group("dof_eff") or m.group("dof")),
                    low=float(m.group("low")), high=float(m.group("high")),
                    scaled=m.group("action").startswith("multiplied"))
    return out


def uniformity(values, se):
    """Is a profile constant within its standard errors? The weighted mean, chi2 of the
    deviations from it with n - 1 degrees of freedom, the p-value (upper tail), and the largest
    deviation in standard errors with its index. Treats the points as independent."""
    v, s = np.asarray(values, float), np.asarray(se, float)
    ok = np.isfinite(v) & np.isfinite(s) & (s > 0)
    v, s = v[ok], s[ok]
    w = 1 / s**2
    mean = float(np.sum(w * v) / np.sum(w))
    z = (v - mean) / s
    chi2 = float(np.sum(z**2))
    dof = len(v) - 1
    k = int(np.argmax(np.abs(z)))
    # the chance that the largest of n independent |z| is at least this large (Sidak)
    tail = 2 * stats.norm.sf(abs(z[k]))
    return dict(mean=mean, mean_se=float(np.sum(w) ** -0.5), chi2=chi2, dof=dof,
                p_value=float(stats.chi2.sf(chi2, dof)), max_deviation_in_se=float(z[k]),
                max_p_value=float(-np.expm1(len(v) * np.log1p(-tail))),
                max_index=int(np.flatnonzero(ok)[k]), points=len(v),
                p_value_without_max=(float(stats.chi2.sf(*_chi2_about_mean(np.delete(v, k),
                                                                            np.delete(s, k))))
                                     if len(v) > 2 else None))


def _chi2_about_mean(v, s):
    """(chi2 of v about its weighted mean, its degrees of freedom)."""
    w = 1 / s**2
    return float(np.sum(w * (v - np.sum(w * v) / np.sum(w)) ** 2)), len(v) - 1


def slope_minimum(x, T, T_se, low, high, degree=4, draws=4000, seed=1):
    """Where dT/dx has a local minimum inside [low, high]: a weighted least-squares polynomial of
    `degree` fitted to T on the window (T's strip values have independent errors; a derivative
    of the data would correlate neighbours), the minimum of its derivative on the window, and
    its uncertainty from `draws` parametric draws of the coefficients (their covariance scaled up
    by chi2/dof when that exceeds 1). A draw whose minimum falls on the window's end has none
    inside. Returns x_min (of the fit), the draws' median, 68% and 95% intervals (of the draws
    with a minimum inside), share_inside, share_at_low (draws with the minimum on the window's low
    end: dT/dx rising all through it), chi2, dof, points."""
    x, T, s = (np.asarray(a, float) for a in (x, T, T_se))
    m = (x >= low - 1e-12) & (x <= high + 1e-12) & np.isfinite(T) & (s > 0)
    x, T, s = x[m], T[m], s[m]
    if len(x) < degree + 3:
        return dict(failure=f"{len(x)} points in [{low}, {high}] for a degree-{degree} fit")
    centre = 0.5 * (low + high)
    A = np.vander(x - centre, degree + 1, increasing=True) / s[:, None]
    coefficients, *_ = np.linalg.lstsq(A, T / s, rcond=None)
    chi2 = float(np.sum((A @ coefficients - T / s) ** 2))
    dof = len(x) - degree - 1
    covariance = np.linalg.inv(A.T @ A) * max(1.0, chi2 / dof)
    grid = np.linspace(low, high, 2001) - centre
    # T' on the grid for coefficient vectors c (columns): sum_k k c_k u^(k-1)
    slope_basis = np.vander(grid, degree + 1, increasing=True)[:, :-1] * np.arange(1, degree + 1)

    def minima(c):
        k = np.argmin(slope_basis @ c[1:], axis=0)
        return grid[k] + centre, (k > 0) & (k < len(grid) - 1), k == 0

    x_min, inside, _ = (v[0] for v in minima(coefficients[:, None]))
    rng = np.random.default_rng(seed)
    xd, ind, at_low = minima(rng.multivariate_normal(coefficients, covariance, size=draws).T)
    xs = xd[ind]
    share = len(xs) / draws
    # share_at_low: draws whose dT/dx rises over the whole window (no fall before the minimum)
    out = dict(x_min=float(x_min), inside=bool(inside), share_inside=share,
               share_at_low=float(np.mean(at_low)), chi2=chi2, dof=dof,
               points=len(x), low=low, high=high, degree=degree)
    if len(xs):
        out.update(median=float(np.median(xs)), sd=float(np.std(xs)),
                   interval_68=[float(v) for v in np.percentile(xs, [16, 84])],
                   interval_95=[float(v) for v in np.percentile(xs, [2.5, 97.5])])
    return out


def inside_interval(value, sd, low, high, k=2.0):
    """Verdict of "value lies in [low, high]" with uncertainty: 'agrees' when value +- k sd lies
    inside, 'differs' when it lies entirely outside, 'inconclusive' when it straddles an end."""
    if value is None or sd is None or not math.isfinite(value) or not math.isfinite(sd):
        return "no value"
    lo, hi = value - k * sd, value + k * sd
    if low <= lo and hi <= high:
        return "agrees"
    if hi < low or lo > high:
        return "differs"
    return "inconclusive"


def difference(a, sa, b, sb):
    """(a - b, its standard error, the difference in standard errors) for independent a and b."""
    d, s = a - b, math.hypot(sa, sb)
    return d, s, (d / s if s > 0 else float("inf"))
