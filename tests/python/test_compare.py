"""knudsen.heat_flux and knudsen.layer give what `knudsen flux` and `knudsen layer --json` give,
for a profile as a path, a dict, a numpy structured array or a DataFrame, and fail as they fail."""

import json
import warnings

import numpy as np
import pandas as pd
import pytest

import knudsen
from conftest import SAMPLE, cli, cli_error, read_csv


def as_dict(path):
    return {k: np.array(v) for k, v in read_csv(open(path).read()).items()}


def every_form(path):
    columns = as_dict(path)
    structured = np.zeros(len(columns["x"]), dtype=[(name, float) for name in columns])
    for name, values in columns.items():
        structured[name] = values
    return [str(path), path, columns, structured, pd.DataFrame(columns)]


def test_heat_flux_is_knudsen_flux_column_for_column():
    for theory in ("jenkins", "garzo-dufty"):
        expected = read_csv(cli("flux", "--theory", theory, "--e", "0.9", "--L-over-d", "35",
                                "--input", SAMPLE)[1])
        for profile in every_form(SAMPLE):
            got = knudsen.heat_flux(profile, theory, 0.9, 35)
            assert list(got) == list(expected)
            for name in expected:
                assert np.array_equal(got[name], expected[name]), (theory, type(profile), name)


def test_heat_flux_warns_as_the_cli_does(tmp):
    columns = as_dict(SAMPLE)
    columns["q"][3] = 0.0
    columns["dTdx"] = np.zeros_like(columns["x"])  # recomputed, not copied
    path = tmp / "zero.csv"
    pd.DataFrame(columns).to_csv(path, index=False)
    _, _, err = cli("flux", "--theory", "jenkins", "--e", "1", "--L-over-d", "35", "--input", path)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        got = knudsen.heat_flux(path, "jenkins", 1, 35)
    messages = [str(w.message).replace("knudsen.heat_flux: ", "") for w in caught]
    assert len(messages) == 2
    for m in messages:
        assert f"knudsen flux: warning: {m}" in err
    assert np.isnan(got["q_error_percent"][3])


def test_heat_flux_bad_input_is_the_clis_message(tmp):
    bad = tmp / "bad.csv"
    bad.write_text("x,nu,T\n0.1,0.1,1\n0.2,0.1,1\n0.3,0.9,1\n")
    status, message = cli_error("flux", "--theory", "jenkins", "--e", "1", "--L-over-d", "35",
                                "--input", bad)
    assert status == 2 and "bad.csv:4" in message
    with pytest.raises(ValueError) as error:
        knudsen.heat_flux(bad, "jenkins", 1, 35)
    assert str(error.value) == message
    with pytest.raises(ValueError, match=r"profile: missing column 'T'"):
        knudsen.heat_flux({"x": [0.1, 0.2, 0.3], "nu": [0.1, 0.1, 0.1]}, "jenkins", 1, 35)
    with pytest.raises(ValueError, match=r"profile, row 2: column 'nu': nu = 0.9 is outside"):
        knudsen.heat_flux({"x": [0.1, 0.2, 0.3], "nu": [0.1, 0.9, 0.1], "T": [1, 1, 1]},
                          "jenkins", 1, 35)
    with pytest.raises(ValueError, match="column 'T' is not a one-dimensional array"):
        knudsen.heat_flux({"x": [0.1, 0.2, 0.3], "nu": [0.1, 0.1, 0.1], "T": ["a", "b", "c"]},
                          "jenkins", 1, 35)
    with pytest.raises(ValueError, match="expected a path"):
        knudsen.heat_flux(42, "jenkins", 1, 35)
    with pytest.raises(ValueError, match="unknown theory"):
        knudsen.heat_flux(SAMPLE, "enskog", 1, 35)


def test_layer_is_knudsen_layer_json_key_for_key():
    for theory in ("jenkins", "both"):
        expected = json.loads(cli("layer", "--theory", theory, "--e", "1", "--L-over-d", "35",
                                  "--input", SAMPLE, "--json")[1])
        got = knudsen.layer(str(SAMPLE), theory=theory, e=1, L_over_d=35)
        assert got == expected
        for profile in every_form(SAMPLE)[2:]:  # in memory: "input" names no file
            in_memory = knudsen.layer(profile, theory=theory, e=1, L_over_d=35)
            assert in_memory["input"] == "profile"
            assert dict(in_memory, input=str(SAMPLE)) == expected
    expected = json.loads(cli("layer", "--theory", "jenkins", "--e", "1", "--L-over-d", "35",
                              "--input", SAMPLE, "--json", "--threshold", "2",
                              "--dTdx-threshold", "0.1")[1])
    assert knudsen.layer(str(SAMPLE), theory="jenkins", e=1, L_over_d=35, threshold=2,
                         dTdx_threshold=0.1) == expected


def test_layer_reads_e_and_L_over_d_from_a_knudsen_md_profile(tmp):
    scene = tmp / "tiny.toml"
    scene.write_text((SAMPLE.parents[1] / "paper/fig7.toml").read_text()
                     .replace("equilibrate = 10000", "equilibrate = 20")
                     .replace("collect = 10000", "collect = 400"))  # 3 s: a run long enough for its layers to show
    cli("md", scene, "-o", tmp / "tiny.h5", "--csv", tmp / "tiny.csv")
    for path in (tmp / "tiny.h5", tmp / "tiny.csv"):
        expected = json.loads(cli("layer", "--input", path, "--json")[1])
        got = knudsen.layer(path)
        assert got == expected and got["e"] == 0.9 and got["L_over_d"] == 35
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        knudsen.layer(tmp / "tiny.csv", e=0.95)
    assert any("differs from the 0.9" in str(w.message) for w in caught)
    status, message = cli_error("layer", "--input", SAMPLE)  # a CSV that does not say e
    with pytest.raises(ValueError) as error:
        knudsen.layer(str(SAMPLE))
    assert str(error.value) == message
    with pytest.raises(ValueError, match="--threshold must be positive"):
        knudsen.layer(SAMPLE, e=1, L_over_d=35, threshold=-1)
    # the detector's keywords are the command's options
    for options, keywords in ((("--edge-method", "threshold", "--threshold", "3"),
                               dict(edge_method="threshold", threshold=3)),
                              (("--onset-power", "3"), dict(onset_power=3)),
                              (("--onset-power-max", "4"), dict(onset_power_max=4))):
        expected = json.loads(cli("layer", "--input", tmp / "tiny.csv", "--json", *options)[1])
        assert knudsen.layer(tmp / "tiny.csv", **keywords) == expected
    with pytest.raises(ValueError, match="belong to --edge-method threshold"):
        knudsen.layer(tmp / "tiny.csv", edge_method="change-point", threshold=3)
    # the edges' method and 95% interval: the change-point model by default (the md profile gives
    # standard errors), an interval that holds its edge; the threshold one's is edge ± 1.96 sd
    walls = lambda got: [got["theories"][t]["walls"][w]  # noqa: E731
                         for t in ("jenkins", "garzo-dufty") for w in ("cold", "hot")]
    found = 0
    for method, keywords in (("change-point", {}), ("threshold", dict(threshold=5))):
        for wall in walls(knudsen.layer(tmp / "tiny.csv", **keywords)):
            for name in ("error_edge", "dTdx_edge"):
                assert wall[name + "_method"] == method
                edge, interval = wall[name], wall[name + "_interval"]
                if edge is None:
                    assert interval is None
                    continue
                found += 1
                low, high = interval
                assert low <= edge and (high is None or edge <= high)
                sd = wall[name + "_uncertainty"]
                if method == "threshold" and sd is not None:
                    assert interval == pytest.approx([edge - 1.96 * sd, edge + 1.96 * sd])
    assert found > 0
    # a profile without standard errors falls back to the threshold detector and says so
    for wall in walls(knudsen.layer(SAMPLE, e=1, L_over_d=35)):
        assert wall["error_edge_method"] == "threshold"
        assert "no standard errors" in wall["error_edge_note"]


def test_the_input_options_are_keywords_as_the_commands_have_them(tmp):
    """The sample profile written with x in units of d (and q with it): the keywords the commands'
    input options are (x_unit, map, ...) read it as `knudsen flux --x-unit d` reads it, and
    without them it is refused with the same message."""
    columns = as_dict(SAMPLE)
    in_d = {"x": columns["x"] * 35, "nu": columns["nu"], "T": columns["T"],
            "q": columns["q"] * 35.0 ** -3}
    path = tmp / "d.csv"
    pd.DataFrame(in_d).to_csv(path, index=False)
    base = ("--theory", "jenkins", "--e", "1", "--L-over-d", "35", "--input", path)
    expected = read_csv(cli("flux", *base, "--x-unit", "d")[1])
    for profile in (path, pd.DataFrame(in_d)):
        got = knudsen.heat_flux(profile, "jenkins", 1, 35, x_unit="d")
        for name in expected:
            assert np.array_equal(got[name], expected[name]), name
    status, message = cli_error("flux", *base)
    with pytest.raises(ValueError) as error:
        knudsen.heat_flux(path, "jenkins", 1, 35)
    assert status == 2 and str(error.value) == message
    layer = json.loads(cli("layer", *base, "--x-unit", "d", "--json")[1])
    assert knudsen.layer(path, theory="jenkins", e=1, L_over_d=35, x_unit="d") == layer
    renamed = pd.DataFrame({"pos": columns["x"], "phi": columns["nu"], "Temp": columns["T"]})
    direct = knudsen.heat_flux(SAMPLE, "jenkins", 1, 35)
    mapped = knudsen.heat_flux(renamed, "jenkins", 1, 35, map={"x": "pos", "nu": "phi", "T": "Temp"})
    assert np.array_equal(mapped["q_theory"], direct["q_theory"])
    with pytest.raises(ValueError, match="unknown heat_flux keyword 'x_units'.*did you mean 'x_unit'"):
        knudsen.heat_flux(SAMPLE, "jenkins", 1, 35, x_units="d")
