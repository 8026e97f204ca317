"""knudsen.solve_bvp, sweep and solve_grid against `knudsen bvp` and the C++ library's sweep_grid
(the same library: bit for bit), the solution's attributes and its polynomial, the keywords, the
errors, the GIL released and Ctrl-C."""

import os
import subprocess
import threading
import time

import numpy as np
import pytest

import knudsen
from conftest import cli, cli_error, read_csv

FIG8A = dict(theory="garzo-dufty", nu_bar=0.15, e=0.99, ratio=1, L_over_d=35)
FIG8A_CLI = ["--theory", "garzo-dufty", "--nu-bar", "0.15", "--e", "0.99", "--ratio", "1",
             "--L-over-d", "35"]
FIG8C_CLI = ["--theory", "garzo-dufty", "--nu-bar", "0.025", "--e", "0.99", "--ratio", "1",
             "--L-over-d", "35"]


def test_the_profile_is_knudsen_bvps_bit_for_bit():
    s = knudsen.solve_bvp(**FIG8A)
    mesh = read_csv(cli("bvp", *FIG8A_CLI)[1])
    for name in ("x", "T", "nu", "q", "nu_cum"):
        assert np.array_equal(getattr(s, name), mesh[name]), name
    uniform = read_csv(cli("bvp", *FIG8A_CLI, "--points", 11)[1])
    p = s.profile(11)
    at = s(np.arange(11) / 10)  # the CLI's points: k/(N - 1)
    for name in ("x", "T", "nu", "q", "nu_cum"):
        assert np.array_equal(p[name], uniform[name]), name
        assert np.array_equal(getattr(at, name), uniform[name]), name
    assert s(0.5).T == uniform["T"][5] and isinstance(s(0.5).T, float)


def test_the_attributes_say_what_the_summary_says():
    s = knudsen.solve_bvp(**FIG8A, tol=1e-8, order=8)
    _, _, summary = cli("bvp", *FIG8A_CLI, "--tol", "1e-8", "--order", "8")
    assert s.converged is True
    assert f"mesh nodes         {s.nodes}\n" in summary
    assert f"error estimate     {s.error_estimate:.2e}" in summary
    assert f"Newton iterations  {s.newton_iterations} ({s.jacobian_evaluations} Jacobians, " \
           f"{s.continuation_steps} continuation steps)" in summary
    assert s.nodes == len(s.x) and 0 < s.error_estimate <= 1e-8
    assert s.residual_estimate <= 1e-8 and s.seconds > 0 and s.warnings == []
    assert f"q(0) = {s(0.0).q:.10g}, q(L) = {s(1.0).q:.10g}" in summary
    assert s.checks["mass_defect"] == pytest.approx(0.0, abs=1e-10)
    assert f"{s.checks['energy_defect']:.2e}" in summary
    assert s.checks["x_min_T"] == 0.5 and s.checks["min_T"] == s(0.5).T  # symmetric, T_H = T_C
    assert s.strategy in summary
    assert s.parameters == dict(FIG8A, g0="carnahan-starling", wall="no-slip",
                                jump_coefficient=None)
    again = knudsen.solve_bvp(**s.parameters, tol=1e-8, order=8)
    assert np.array_equal(again.T, s.T)
    summary_row = s.summary()
    assert summary_row["T_half"] == s(0.5).T and summary_row["nodes"] == s.nodes


def test_verify_is_the_clis_shooting_check():
    s = knudsen.solve_bvp(**FIG8A, verify=True)
    _, _, summary = cli("bvp", *FIG8A_CLI, "--verify")
    shooting = s.checks["shooting"]
    assert f"summed mismatch {shooting['sum_mismatch']:.2e}, largest " \
           f"{shooting['max_mismatch']:.2e} at x = {shooting['worst_x']:.4f}" in summary
    assert shooting["max_mismatch"] < 1e-5 and shooting["failed_intervals"] == 0
    assert knudsen.solve_bvp(**FIG8A).checks["shooting"] is None


def test_wall_conditions_are_keywords_as_the_cli_has_options():
    s = knudsen.solve_bvp("garzo-dufty", 0.025, 0.99, 1, 35, wall="temperature-jump",
                          jump_coefficient=1.5)
    uniform = read_csv(cli("bvp", *FIG8C_CLI, "--wall", "temperature-jump",
                           "--jump-coefficient", "1.5", "--points", 21)[1])
    assert np.array_equal(s.profile(21)["T"], uniform["T"])
    jump = s.checks["cold_jump"]
    assert jump["coefficient"] == 1.5 and jump["jump"] == pytest.approx(jump["predicted"], rel=1e-6)
    assert s.summary()["C_0"] == 1.5
    kinetic = knudsen.solve_bvp("garzo-dufty", 0.025, 0.99, 1, 35, wall="temperature-jump")
    assert kinetic.parameters["jump_coefficient"] is None
    assert 1.0 < kinetic.checks["cold_jump"]["coefficient"] < 1.50404  # 1.50404/g0(nu_wall)


def test_bad_input_gives_the_clis_message_as_a_value_error():
    cases = [
        (dict(FIG8A, nu_bar=0.7), ["--nu-bar", "0.7"]),
        (dict(FIG8A, e=1.2), ["--e", "1.2"]),
        (dict(FIG8A, ratio=-1), ["--ratio", "-1"]),
        (dict(FIG8A, L_over_d=1), ["--L-over-d", "1"]),
        (dict(FIG8A, theory="enskog"), ["--theory", "enskog"]),
        (dict(FIG8A, g0="cs"), ["--g0", "cs"]),
        (dict(FIG8A, tol=0), ["--tol", "0"]),
        (dict(FIG8A, order=5), ["--order", "5"]),
        (dict(FIG8A, wall="slip"), ["--wall", "slip"]),
        (dict(FIG8A, jump_coefficient=1.0), ["--jump-coefficient", "1"]),
    ]
    for keywords, options in cases:
        args = list(FIG8A_CLI)
        for k in range(0, len(options), 2):  # the option replaced or added
            if options[k] in args:
                args[args.index(options[k]) + 1] = options[k + 1]
            else:
                args += options[k:k + 2]
        status, message = cli_error("bvp", *args)
        assert status == 2
        with pytest.raises(ValueError) as error:
            knudsen.solve_bvp(**keywords)
        assert str(error.value) == message
    with pytest.raises(ValueError, match="unknown parameter 'nu'.*did you mean"):
        knudsen.solve_bvp(**FIG8A, nu=0.1)


JUMP_CLI = ["--theory", "jenkins", "--nu-bar", "0.05", "--e", "0.99", "--ratio", "1",
            "--L-over-d", "35", "--wall", "temperature-jump"]
JUMP = dict(theory="jenkins", nu_bar=0.05, e=0.99, ratio=1, L_over_d=35, wall="temperature-jump")


def test_a_solver_that_gives_up_raises_solver_error_with_the_clis_message():
    # a jump coefficient of -50 (a fit gone wrong) has no solution
    status, message = cli_error("bvp", *JUMP_CLI, "--jump-coefficient", "-50")
    assert status == 3
    with pytest.raises(knudsen.SolverError) as error:
        knudsen.solve_bvp(**JUMP, jump_coefficient=-50)
    assert str(error.value) == message and "no solution for" in message
    assert isinstance(error.value, RuntimeError)


def test_a_sweep_is_knudsen_bvp_sweeps_point_for_point():
    values = [0.9 + (1.0 - 0.9) * k / 20 for k in range(21)]  # the CLI's FROM + (TO - FROM) k/(N - 1)
    swept = knudsen.sweep("e", values, theory="garzo-dufty", nu_bar=0.05, ratio=2, L_over_d=35)
    rows = read_csv(cli("bvp", "--theory", "garzo-dufty", "--nu-bar", "0.05", "--ratio", "2",
                        "--L-over-d", "35", "--sweep", "e=0.9:1.0:21")[1])
    assert len(swept) == 21
    for k, s in enumerate(swept):
        summary = s.summary()
        assert s.parameters["e"] == rows["e"][k]
        for name in ("nodes", "error_estimate", "T_0", "T_half", "T_1", "nu_0", "nu_half", "nu_1",
                     "q_0", "q_1", "mass_defect"):
            assert summary[name] == rows[name][k], (k, name)
    assert swept[5].strategy == "extrapolated from the 3 neighbouring solutions"
    # the CLI's spelling of the name works too, and the swept keyword may be absent
    other = knudsen.sweep("nu-bar", [0.05, 0.06], theory="jenkins", e=0.9, ratio=2, L_over_d=35)
    assert [s.parameters["nu_bar"] for s in other] == [0.05, 0.06]


def test_sweep_failures_raise_at_the_end_or_are_kept():
    with pytest.raises(ValueError, match="e is required"):
        knudsen.sweep("nu_bar", [0.1], theory="jenkins", ratio=1, L_over_d=35)
    with pytest.raises(ValueError, match=r"--e \(coefficient of restitution\) must be in"):
        knudsen.sweep("e", [0.9, 1.1], theory="jenkins", nu_bar=0.1, ratio=1, L_over_d=35)
    with pytest.raises(ValueError, match="unknown parameter 'x'"):
        knudsen.sweep("x", [0.9], theory="jenkins", nu_bar=0.1, ratio=1, L_over_d=35)
    status, message = cli_error("bvp", *JUMP_CLI, "--sweep", "jump-coefficient=1:-50:2")
    assert status == 3
    with pytest.raises(knudsen.SolverError) as error:
        knudsen.sweep("jump_coefficient", [1, -50], **JUMP)
    assert str(error.value) == message
    partial = error.value.partial
    assert partial[0] is not None and partial[1] is None
    kept = knudsen.sweep("jump_coefficient", [1, -50], **JUMP, errors="keep")
    assert kept[1] is None and np.array_equal(kept[0].T, partial[0].T)
    with pytest.raises(ValueError, match="errors must be 'raise' or 'keep'"):
        knudsen.sweep("e", [0.9], theory="jenkins", nu_bar=0.1, ratio=1, L_over_d=35,
                      errors="ignore")


def test_a_grid_is_rows_of_sweeps_and_agrees_with_single_solves():
    rows, columns = [0.05, 0.1, 0.15], [0.9, 0.95, 1.0]
    case = dict(theory="garzo-dufty", ratio=2, L_over_d=35)
    g = knudsen.solve_grid("nu_bar", rows, "e", columns, **case, solutions=True)
    assert g.T_half.shape == (3, 3) and g.converged.all() and g.failures == []
    assert (g.row_name, g.column_name) == ("nu_bar", "e")
    # row 0 starts from scratch: it is knudsen.sweep along e, bit for bit
    first = knudsen.sweep("e", columns, nu_bar=0.05, **case)
    assert [s.summary()["T_half"] for s in first] == list(g.T_half[0])
    for i, nu_bar in enumerate(rows):
        for j, e in enumerate(columns):
            single = knudsen.solve_bvp(nu_bar=nu_bar, e=e, **case)
            kept = g.solutions[i][j]
            assert kept.parameters["nu_bar"] == nu_bar and kept.parameters["e"] == e
            assert g.T_half[i, j] == kept(0.5).T
            # two solutions of one problem differ by at most their error estimates, in ln T
            bound = single.error_estimate + kept.error_estimate
            ln = np.log(single(0.5).T)
            assert abs(np.log(g.T_half[i, j]) - ln) <= bound * (1 + abs(ln))
    assert g.C_0.shape == (3, 3) and np.isnan(g.C_0).all()  # no-slip walls


def test_a_grid_is_the_libraries_sweep_grid_bit_for_bit():
    """knudsen.solve_grid against conduction::sweep_grid called from C++ (grid_reference): the
    same points in the same order from the same neighbours, so every summary number is equal."""
    out = subprocess.run([os.environ["KNUDSEN_GRID_REFERENCE"]], capture_output=True, text=True,
                         check=True).stdout
    g = knudsen.solve_grid("nu_bar", [0.05, 0.1, 0.15], "e", [0.9, 0.95, 1.0],
                           theory="garzo-dufty", ratio=2, L_over_d=35)
    names = ["nodes", "error_estimate", "T_0", "T_half", "T_1", "nu_0", "nu_half", "nu_1", "q_0",
             "q_1", "mass_defect"]
    lines = out.splitlines()
    assert len(lines) == 9
    for line in lines:
        i, j, *numbers = line.split()
        for name, value in zip(names, numbers, strict=True):
            assert getattr(g, name)[int(i), int(j)] == float(value), (i, j, name)


def test_solves_release_the_gil():
    """A map of 64 points takes tens of milliseconds; a Python thread counting meanwhile
    gets through at least a quarter of what it does alone in the same time (with the GIL held
    it would get nothing: there is no Python code to switch to inside the solve)."""
    def count_for(seconds, stop=None):
        n, end = 0, time.perf_counter() + seconds
        while time.perf_counter() < end and not (stop and stop.is_set()):
            n += 1
        return n

    done = threading.Event()
    started = []

    def solve():
        started.append(time.perf_counter())
        knudsen.solve_grid("nu_bar", np.linspace(0.05, 0.15, 8), "e", np.linspace(0.9, 1, 8),
                           theory="garzo-dufty", ratio=2, L_over_d=35)
        started.append(time.perf_counter())
        done.set()

    thread = threading.Thread(target=solve)
    thread.start()
    counted = count_for(60, stop=done)
    thread.join()
    duration = started[1] - started[0]
    alone = count_for(duration)
    assert counted > 0.25 * alone, (counted, alone, duration)


def test_ctrl_c_stops_a_sweep_and_a_map():
    """Ctrl-C (here _thread.interrupt_main from a timer, what the SIGINT handler does) ends a
    sweep of 3000 points and a map of 10^4 (seconds each) within a few tenths of a second: both
    look for it every tenth of a second between points, without the GIL in between."""
    import _thread
    long_runs = [
        lambda: knudsen.sweep("nu_bar", np.linspace(0.05, 0.3, 3000), theory="garzo-dufty",
                              e=0.9, ratio=2, L_over_d=35),
        lambda: knudsen.solve_grid("nu_bar", np.linspace(0.05, 0.15, 100), "e",
                                   np.linspace(0.9, 1, 100), theory="garzo-dufty", ratio=2,
                                   L_over_d=35),
    ]
    for run in long_runs:
        timer = threading.Timer(0.1, _thread.interrupt_main)
        start = time.perf_counter()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            run()
        elapsed = time.perf_counter() - start
        timer.join()
        assert elapsed < 2.0, elapsed


def test_help_reads_well():
    for text in (knudsen.solve_bvp.__doc__, knudsen.sweep.__doc__, knudsen.Solution.__doc__):
        assert "T_C" in text or "units" in text
    assert "Returns a knudsen.Solution" in knudsen.solve_bvp.__doc__
    # help() on a class lists every attribute with its line of documentation
    for cls in (knudsen.Closure, knudsen.Solution, knudsen.Grid, knudsen.md.RunResult):
        for name, member in vars(cls).items():
            if not name.startswith("_"):
                doc = getattr(member, "__doc__", None)
                assert doc and len(doc.strip()) > 15, (cls.__name__, name)
    for name in ("q", "q_0", "q_1"):
        owner = knudsen.Solution if name == "q" else knudsen.Grid
        assert "T_C^(3/2)/L^3" in vars(owner)[name].__doc__, name
