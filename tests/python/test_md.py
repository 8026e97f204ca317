"""knudsen.md.run and md.load: `knudsen md`'s results bit for bit, a scene as a path, TOML text or
a dict, the GIL released while it runs, Ctrl-C ending it with a checkpoint from which it resumes
bit for bit, and bad scenes as ValueError."""

import _thread
import os
import signal
import subprocess
import sys
import threading
import time
import tomllib

import numpy as np
import pytest

import knudsen
from conftest import SOURCE, cli, read_csv

# A small system between thermal walls (about 0.2 s): e = 0.9, nu_bar = 0.1, 4 strips of data.
SCENE = """
[system]
L_over_d = [16, 8, 8]
nu_bar = 0.1
e = 0.9
seed = 7
[walls]
x_low = { type = "thermal", T = 1.0 }
x_high = { type = "thermal", T = 2.0 }
[run]
equilibrate = 50
collect = 200
[measure]
strips = 10
quantities = ["nu", "T", "q", "gamma", "Z"]
series_every = 20
blocks = 8
"""
TIME_DEPENDENT = {"wall_seconds", "collisions_per_second"}  # of the summary


def same_profiles(a, b):
    assert list(a) == list(b)
    for name in a:
        assert np.array_equal(a[name], b[name]), name


def test_a_run_is_knudsen_mds_bit_for_bit(tmp):
    scene = tmp / "small.toml"
    scene.write_text(SCENE)
    cli("md", scene, "-o", tmp / "cli.h5", "--csv", tmp / "cli.csv", "--series", tmp / "s.csv",
        "--summary", tmp / "summary.json")
    result = knudsen.md.run(scene, progress=False, output=tmp / "py.h5")
    for name in ("x", "nu", "T", "q", "T_se", "q_se", "nu_se"):  # numpy arrays, *_se included
        assert isinstance(result.profiles[name], np.ndarray) and result.profiles[name].ndim == 1
    assert isinstance(result.series["T"], np.ndarray) and isinstance(result.summary, dict)
    same_profiles(result.profiles, read_csv((tmp / "cli.csv").read_text()))
    same_profiles(result.series, read_csv((tmp / "s.csv").read_text()))
    import json
    expected = json.load(open(tmp / "summary.json"))
    for key in set(expected) - TIME_DEPENDENT:
        assert result.summary[key] == expected[key], key
    assert result.scene == SCENE and result.path == str(tmp / "py.h5")
    loaded = knudsen.md.load(tmp / "py.h5")
    same_profiles(loaded.profiles, result.profiles)
    same_profiles(loaded.series, result.series)
    assert loaded.summary == result.summary and loaded.scene == SCENE
    same_profiles(knudsen.md.load(tmp / "cli.h5").profiles, result.profiles)
    # what md.run returns, knudsen.layer reads
    layer = knudsen.layer(result.profiles, theory="jenkins", e=0.9, L_over_d=16)
    assert layer["walls"]["cold"]["rule_2_5"] > 0


def test_a_scene_as_toml_text_or_as_a_dict_runs_the_same(tmp):
    scene = tmp / "small.toml"
    scene.write_text(SCENE)
    from_file = knudsen.md.run(scene, progress=False)
    from_text = knudsen.md.run(SCENE, progress=False)
    from_dict = knudsen.md.run(tomllib.loads(SCENE), progress=False)
    same_profiles(from_text.profiles, from_file.profiles)
    same_profiles(from_dict.profiles, from_file.profiles)
    assert tomllib.loads(from_dict.scene) == tomllib.loads(SCENE)


def test_bad_scenes_are_value_errors_naming_the_key(tmp):
    scene = tomllib.loads(SCENE)
    scene["system"]["e"] = 1.5
    with pytest.raises(ValueError, match=r"system\.e"):
        knudsen.md.run(scene, progress=False)
    scene = tomllib.loads(SCENE)
    scene["run"]["colect"] = 5
    with pytest.raises(ValueError, match="colect"):
        knudsen.md.run(scene, progress=False)
    bad = tmp / "bad.toml"
    bad.write_text(SCENE.replace("nu_bar = 0.1", "nu_bar = -0.1"))
    status = cli("md", bad, "-o", tmp / "x.h5", check=False)
    with pytest.raises(ValueError) as error:
        knudsen.md.run(bad, progress=False)
    assert str(error.value) in status[2]
    with pytest.raises(ValueError, match="cannot|no such|not"):
        knudsen.md.run(tmp / "missing.toml", progress=False)
    with pytest.raises(ValueError, match="not a TOML value"):
        knudsen.md.run({"system": {"e": object()}}, progress=False)
    with pytest.raises(ValueError):
        knudsen.md.load(tmp / "bad.toml")


def test_the_gil_is_released_while_it_runs():
    """A Python thread counting while md.run runs gets through at least a quarter of what it
    counts alone in the same time; with the GIL held it would count only in the brief moments
    between the run's chunks (progress and Ctrl-C checks, ten a second)."""
    def count_for(seconds, stop=None):
        n, end = 0, time.perf_counter() + seconds
        while time.perf_counter() < end and not (stop and stop.is_set()):
            n += 1
        return n

    done, span = threading.Event(), []

    def run():
        span.append(time.perf_counter())
        knudsen.md.run(SCENE, progress=False)
        span.append(time.perf_counter())
        done.set()

    thread = threading.Thread(target=run)
    thread.start()
    counted = count_for(120, stop=done)
    thread.join()
    alone = count_for(span[1] - span[0])
    assert counted > 0.25 * alone, (counted, alone, span[1] - span[0])


def test_ctrl_c_stops_with_a_checkpoint_and_resume_continues_bit_for_bit(tmp, capfd):
    scene = SCENE.replace("collect = 200", "collect = 2000")  # about 2 s
    checkpoint = tmp / "run.checkpoint"
    full = knudsen.md.run(scene, progress=False, checkpoint=tmp / "other.checkpoint")
    interrupted = []

    def progress(done, total, rate):  # Ctrl-C a fifth of the way in
        if done > 0.2 * total and not interrupted:
            interrupted.append(done)
            _thread.interrupt_main()

    with pytest.raises(KeyboardInterrupt):
        knudsen.md.run(scene, progress=progress, checkpoint=checkpoint)
    assert interrupted and checkpoint.exists()
    assert f"checkpoint written to '{checkpoint}': continue with resume=True" in capfd.readouterr().err
    resumed = knudsen.md.run(scene, progress=False, checkpoint=checkpoint, resume=True)
    same_profiles(resumed.profiles, full.profiles)
    assert not checkpoint.exists()  # removed once the run completes
    with pytest.raises(ValueError, match="--resume: no checkpoint"):
        knudsen.md.run(scene, progress=False, checkpoint=checkpoint, resume=True)


def test_a_real_sigint_stops_a_script_with_a_checkpoint(tmp):
    """Ctrl-C as a terminal sends it: SIGINT to a Python process inside md.run (not the simulated
    interrupt above). The script ends within a fraction of a second with KeyboardInterrupt (Python
    then exits by SIGINT, as a process Ctrl-C killed), the checkpoint written and named."""
    scene = tmp / "long.toml"
    scene.write_text(SCENE.replace("collect = 200", "collect = 100000"))  # minutes: never finishes
    script = (
        "import knudsen\n"
        "def progress(done, total, rate):\n"
        "    print('running', flush=True)\n"
        f"knudsen.md.run({str(scene)!r}, progress=progress, checkpoint={str(tmp / 'run.checkpoint')!r})\n"
        "print('finished', flush=True)\n")
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=os.environ)
    try:
        assert child.stdout.readline() == "running\n"  # inside the run, past its start
        start = time.perf_counter()
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=60)
    finally:
        child.kill()  # if it went on running
        child.wait()
    assert time.perf_counter() - start < 5  # the run looks for it ten times a second
    assert "finished" not in out
    assert child.returncode == -signal.SIGINT and err.rstrip().endswith("KeyboardInterrupt"), err
    assert f"checkpoint written to '{tmp / 'run.checkpoint'}': continue with resume=True" in err
    assert (tmp / "run.checkpoint").exists()


def test_progress_line(capfd):
    knudsen.md.run(SCENE, progress=True)
    err = capfd.readouterr().err
    assert "knudsen.md: [" in err and "collisions/particle" in err
