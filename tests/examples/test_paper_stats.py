"""examples/paper/paper_stats.py: the statistics behind reproduce.py's verdicts, on synthetic data
with a known answer (fast: a few seconds)."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.environ.get("KNUDSEN_SOURCE_DIR", os.path.join(
    os.path.dirname(__file__), "..", "..")), "examples", "paper"))
import paper_stats  # noqa: E402

HEADER = """\
# knudsen md fig7.toml: N = 4094, nu_bar = 0.0499968, e = 0.9, L/d = [35, 35, 35], seed = 1
# knudsen combine: mean of 4 independent runs (replica 000 (seed 1), replica 001 (seed 2), replica 002 (seed 3), replica 003 (seed 4))
# knudsen combine: nu: R = 0.742 +- 0.099 (chi2 = 15.43, dof = 28; significant below R = 0.682 and above R = 1.239): nu_se not scaled
# knudsen combine: q: R = 0.195 +- 0.106 (chi2 = 1.063, dof = 28, effective dof = 1.7; significant below R = 0.000 and above R = 1.786): q_se not scaled
# knudsen combine: T: R = 1.5 +- 0.2 (chi2 = 63, dof = 28; significant below R = 0.682 and above R = 1.239): T_se multiplied by 1.5
# knudsen combine: gamma: scatter not checked: every strip has a zero gamma_se in some run
x,nu,T,q,nu_se,T_se,q_se
0.05,0.03,0.59,891,0.0002,0.003,2.1
"""


def test_scatter_check_reads_the_combined_header(tmp_path):
    path = tmp_path / "p.csv"
    path.write_text(HEADER)
    s = paper_stats.scatter_check(str(path))
    assert s["runs"] == 4
    assert set(s["quantities"]) == {"nu", "q", "T"}  # gamma was not checked
    q = s["quantities"]["q"]
    assert (q["R"], q["R_se"], q["chi2"], q["dof"], q["dof_eff"], q["scaled"]) == \
        (0.195, 0.106, 1.063, 28, 1.7, False)
    assert s["quantities"]["nu"]["scaled"] is False and s["quantities"]["T"]["R"] == 1.5
    assert s["quantities"]["T"]["dof_eff"] == 28  # no effective dof: the strips' own count
    plain = tmp_path / "plain.csv"
    plain.write_text("# knudsen md scene.toml\nx,T,T_se\n0.5,1,0.1\n")
    assert paper_stats.scatter_check(str(plain)) == {"runs": None, "quantities": {}}


def test_uniformity_rejects_at_its_stated_rate_and_finds_a_trend():
    rng = np.random.default_rng(7)
    x = np.linspace(0.05, 0.95, 28)
    se = 1.0 + x  # unequal errors: the weighted mean matters
    draws = 2000
    results = [paper_stats.uniformity(-950 + se * rng.standard_normal(28), se) for _ in range(draws)]
    # 1% expected: 20 of 2000, binomial sd 4.5; 5 sd either side
    rejected = sum(u["p_value"] < 0.01 for u in results)
    assert 0 < rejected < 43, rejected
    outlier = sum(u["max_p_value"] < 0.01 for u in results)  # the largest |z| of 28: also 1%
    assert 0 < outlier < 43, outlier
    spike = np.zeros(28)
    spike[3] = 5 * se[3]  # one point 5 sd off: p for the largest of 28 is about 1.6e-5
    u = paper_stats.uniformity(spike, se)
    assert u["max_index"] == 3 and u["max_p_value"] < 1e-4, u
    # the chi2 over all 28 dilutes it (chi2 ~ 23.6 for 27): why the row gives both
    assert u["p_value"] > 0.5 and abs(u["p_value_without_max"] - 1) < 1e-9, u  # the rest is flat
    u = paper_stats.uniformity(np.full(28, 3.0), se)
    assert abs(u["mean"] - 3.0) < 1e-12 and u["chi2"] < 1e-20 and u["dof"] == 27
    assert abs(u["mean_se"] - np.sum(1 / se**2) ** -0.5) < 1e-12
    # a trend of +-3 standard errors across the profile is found in nearly every draw
    found = sum(paper_stats.uniformity(6 * (x - 0.5) * se / 0.9 + se * rng.standard_normal(28),
                                       se)["p_value"] < 0.01 for _ in range(200))
    assert found > 190, found


def test_slope_minimum_covers_a_planted_minimum():
    """T' = a + b (x - x0)^2 has its minimum at x0; strips like Fig. 2's, noise like its T_se."""
    x = np.arange(1.5, 29, 1.0) / 30
    x0, se = 0.72, np.full(len(x), 3e-4)
    truth = 1.0 + 0.8 * x + 4 / 3 * (x - x0) ** 3  # T' = 0.8 + 4 (x - x0)^2
    rng = np.random.default_rng(3)
    covered, medians, shares, profiles = 0, [], [], 80
    for _ in range(profiles):
        f = paper_stats.slope_minimum(x, truth + se * rng.standard_normal(len(x)), se, 0.5, 0.9,
                                      degree=4, draws=1000, seed=int(rng.integers(1 << 30)))
        shares.append(f["share_inside"])
        covered += f["interval_95"][0] <= x0 <= f["interval_95"][1]
        medians.append(f["median"])
    assert np.mean(shares) > 0.95, np.mean(shares)
    # 95% expected: 76 of 80, binomial sd 1.9
    assert covered >= 70, covered
    assert abs(np.mean(medians) - x0) < 0.01, np.mean(medians)
    # no minimum: T' falls steadily (T concave) -> the draws put it on the window's end
    f = paper_stats.slope_minimum(x, 1.0 + x - 0.3 * x**2 + se * rng.standard_normal(len(x)), se,
                                  0.5, 0.9, degree=4, draws=1000)
    assert f["share_inside"] < 0.5 and f["share_at_low"] < 0.05, f  # its minimum: the hot end
    # T' rising all through the window: the minimum is on its low (cold) end
    f = paper_stats.slope_minimum(x, 1.0 + x + 2 * x**3 + se * rng.standard_normal(len(x)), se,
                                  0.5, 0.9, degree=4, draws=1000)
    assert f["share_at_low"] > 0.9, f
    assert "failure" in paper_stats.slope_minimum(x[:5], truth[:5], se[:5], 0.5, 0.9)


def test_inside_interval_has_three_outcomes():
    assert paper_stats.inside_interval(-1.3, 0.2, -5, 5) == "agrees"
    assert paper_stats.inside_interval(-4.7, 0.2, -5, 5) == "inconclusive"
    assert paper_stats.inside_interval(-6.0, 0.2, -5, 5) == "differs"
    assert paper_stats.inside_interval(21.0, 0.6, 20, 40) == "inconclusive"
    assert paper_stats.inside_interval(None, 0.6, 20, 40) == "no value"
    d, s, z = paper_stats.difference(6.0, 0.3, 1.4, 0.4)
    assert abs(d - 4.6) < 1e-12 and abs(s - 0.5) < 1e-12 and abs(z - 9.2) < 1e-12
