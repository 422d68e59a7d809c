"""Python laws (`python:` entries) run by vsrun: outcomes, errors, threads, shards, resume."""

import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import time

import numpy as np
import pandas as pd
import pytest

import vsbench
import vsbench.runner
from conftest import REPO

LAWS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "laws")
MEAN_IBVS = os.path.join(REPO, "examples", "python", "mean_ibvs.py")


def write_spec(folder, name, controllers, extra=""):
    """A task-1 spec with these `controllers:` lines (YAML text), in folder/<name>.yaml."""
    text = (f"name: {name}\n"
            "task: {kind: optical_axis_rotation, magnitudes: [30, 90, 150, 190]}\n"
            "controllers:\n" + "".join(f"  - {c}\n" for c in controllers) +
            "depth: [true]\n"
            "noise: {sigma_px: [0, 0.5], trials: 3}\n"
            "telemetry: {enabled: false}\n" + extra)
    path = os.path.join(folder, name + ".yaml")
    with open(path, "w") as f:
        f.write(text)
    return path


def faulty(fault, **more):
    opts = ", ".join([f"fault: {fault}"] + [f"{k}: {v}" for k, v in more.items()])
    return "{name: law, python: \"" + os.path.join(LAWS, "faulty.py") + ":Faulty\", options: {" + opts + "}}"


def episodes_but_wall(path):
    df = pd.read_csv(path, dtype=str)
    return df.drop(columns=["wall_us"])


def nothing_written(out):
    return not os.path.exists(out) or not [f for f in os.listdir(out)]


def compare_mean_laws(tmp_path, vsrun):
    """The numpy law of examples/ against ibvs with interaction: mean on a task-1 grid with
    noise and the three depth modes, gains tuned for each by simulation. Returns the two
    episode tables, aligned by cell and trial."""
    spec = tmp_path / "mean.yaml"
    spec.write_text(
        "name: mean\n"
        "task: {kind: optical_axis_rotation, magnitudes: {from: 30, to: 210, step: 30}}\n"
        "controllers:\n"
        "  - {name: builtin, law: ibvs, options: {interaction: mean}}\n"
        f"  - {{name: numpy, python: \"{MEAN_IBVS}:MeanIbvs\"}}\n"
        "depth: [true, goal, initial]\n"
        "noise: {sigma_px: [0, 0.4, 0.8], trials: 4}\n"
        "telemetry: {enabled: false}\n")
    p = vsrun(spec, "--out", tmp_path / "out", "--no-plots", "-q", "--threads", 2)
    assert p.returncode == 0, p.stderr
    res = vsbench.load(tmp_path / "out" / "mean")
    g = res.manifest["gains"]
    assert np.allclose(g["builtin"]["gains"], g["numpy"]["gains"], rtol=0, atol=1e-12)
    ep = res.episodes
    key = ["magnitude", "depth", "sigma_px", "trial"]
    a = ep[ep.controller == "builtin"].set_index(key).sort_index()
    b = ep[ep.controller == "numpy"].set_index(key).sort_index()
    assert len(a) == len(b) == 7 * 3 * 3 * 4 and (a["seed"] == b["seed"]).all()
    return a, b


def test_mean_ibvs_in_numpy_matches_builtin_mean(tmp_path, vsrun):
    """With true depth: the same outcome in every episode, the same iteration count in at
    least 99% of them (floating-point order may flip a borderline halt).

    With goal or initial depth the two agree only up to the conditioning of L: at multiples
    of 90 deg the mean interaction matrix is nearly singular, the built-in law's normal
    equations (core/control/least_squares.h) and numpy's SVD then differ by ~1e-7 in the
    first twist, and the noisy, wrong-depth dynamics amplify that (docs/EXTENDING.md gives
    the numbers). There the outcomes must still agree in 99% of the episodes."""
    a, b = compare_mean_laws(tmp_path, vsrun)
    true = a.index.get_level_values("depth") == "true_depth"
    same_outcome = a["outcome"] == b["outcome"]
    same_iterations = a["iterations"] == b["iterations"]
    print(f"true depth: {int((~same_outcome[true]).sum())} outcomes and "
          f"{int((~same_iterations[true]).sum())} iteration counts differ of {int(true.sum())}; "
          f"goal/initial: {int((~same_outcome[~true]).sum())} and "
          f"{int((~same_iterations[~true]).sum())} of {int((~true).sum())}")
    assert same_outcome[true].all(), pd.concat([a.outcome, b.outcome], axis=1)[true & ~same_outcome]
    assert same_iterations[true].mean() >= 0.99
    assert same_outcome[~true].mean() >= 0.99
    both = true & a["outcome"].isin(["converged", "steady"]).to_numpy() & same_iterations
    assert np.allclose(a.loc[both, "final_error_px"], b.loc[both, "final_error_px"], rtol=1e-6, atol=1e-9)


def test_same_bytes_on_any_thread_count_shards_and_merge(tmp_path, vsrun):
    spec = write_spec(tmp_path, "threads", ["ibvs", f"{{name: mean, python: \"{MEAN_IBVS}:MeanIbvs\"}}"],
                      "gains: {auto: false, ibvs: 0.1, mean: [0.12, 0.12, 0.1, 0.1, 0.1, 0.1]}\n")
    runs = {}
    for threads in (1, 2, 3):
        out = tmp_path / f"t{threads}"
        p = vsrun(spec, "--out", out, "--no-plots", "-q", "--threads", threads)
        assert p.returncode == 0, p.stderr
        runs[threads] = episodes_but_wall(out / "threads" / "episodes.csv")
    pd.testing.assert_frame_equal(runs[1], runs[2])
    pd.testing.assert_frame_equal(runs[1], runs[3])
    out = tmp_path / "sharded"
    for k in (1, 2):
        p = vsrun(spec, "--out", out, "--no-plots", "-q", "--threads", 2, "--shard", f"{k}/2")
        assert p.returncode == 0, p.stderr
    p = vsrun("merge", out / "threads")
    assert p.returncode == 0, p.stderr
    pd.testing.assert_frame_equal(runs[1], episodes_but_wall(out / "threads" / "episodes.csv"))


def test_law_source_is_part_of_the_spec(tmp_path, vsrun):
    """The source of a Python law is in the spec's hash: a shard run with an edited law file is
    another spec (merge refuses it), and the manifest names the file and its sha256."""
    law = tmp_path / "law.py"
    shutil.copy(MEAN_IBVS, law)
    spec = write_spec(tmp_path, "code", [f"{{name: mean, python: \"{law}:MeanIbvs\"}}"],
                      "gains: {auto: false, mean: 0.1}\n")
    out = tmp_path / "sharded"
    p = vsrun(spec, "--out", out, "--no-plots", "-q", "--shard", "1/2")
    assert p.returncode == 0, p.stderr
    manifest = (out / "code" / "shards" / "1-of-2" / "manifest.json").read_text()
    assert str(law.resolve()) in manifest and '"law_code"' in manifest
    law.write_text(law.read_text() + "\n# the same law, other bytes\n")
    p = vsrun(spec, "--out", out, "--no-plots", "-q", "--shard", "2/2")
    assert p.returncode == 0, p.stderr
    p = vsrun("merge", out / "code", "--no-plots")
    assert p.returncode == 2, p.stderr
    assert "shards/2-of-2 is from a different spec than shards/1-of-2" in p.stderr
    assert "the same law code" in p.stderr
    assert sorted(os.listdir(out / "code")) == ["shards"]


def test_resume_after_interrupt(tmp_path, vsrun):
    """SIGINT halfway (exit 130, journal kept), then --resume: the same episodes as one run."""
    slow = f"{{name: slow, python: \"{os.path.join(LAWS, 'faulty.py')}:Faulty\", options: {{fault: none, after: 1000000, sleep_s: 0.002}}}}"
    spec = write_spec(tmp_path, "resume", ["ibvs", slow], "gains: {auto: false, ibvs: 0.1, slow: 0.1}\n")
    p = vsrun(spec, "--out", tmp_path / "whole", "--no-plots", "-q", "--threads", 2)
    assert p.returncode == 0, p.stderr
    out = tmp_path / "parts"
    proc = subprocess.Popen([vsbench.vsrun_path(), spec, "--out", out, "--no-plots", "-q",
                             "--threads", "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    journal = out / ".resume.journal"
    deadline = time.time() + 60
    while time.time() < deadline and proc.poll() is None:
        if journal.exists() and journal.read_text().count("\n") > 10:
            break
        time.sleep(0.01)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    p = vsrun(spec, "--out", out, "--no-plots", "-q", "--threads", 2, "--resume")
    assert p.returncode == 0, p.stderr
    pd.testing.assert_frame_equal(episodes_but_wall(tmp_path / "whole" / "resume" / "episodes.csv"),
                                  episodes_but_wall(out / "resume" / "episodes.csv"))


@pytest.mark.parametrize("fault", ["none_return", "numerical"])
def test_none_or_numerical_is_outcome_numerical(tmp_path, vsrun, fault):
    spec = write_spec(tmp_path, "num", [faulty(fault, after=3)], "gains: {auto: false, law: 0.1}\n")
    p = vsrun(spec, "--out", tmp_path / "out", "--no-plots", "-q", "--threads", 2)
    assert p.returncode == 0, p.stderr
    ep = vsbench.load(tmp_path / "out" / "num").episodes
    assert (ep["outcome"] == "numerical").all() and (ep["iterations"] == 3).all()


@pytest.mark.parametrize("fault,words", [
    ("raise", ["command(obs, goal) raised", "Traceback", "faulty.py\", line", "in helper",
               "ValueError: a bug at iteration 2"]),
    ("shape", ["returned ndarray of shape (5,)", "expected 6 numbers"]),
    ("text", ["returned str", "expected 6 numbers"]),
    ("nan", ["non-finite twist", "at iteration 2"]),
])
@pytest.mark.parametrize("threads", [1, 2])
def test_law_bug_stops_the_run(tmp_path, vsrun, fault, words, threads):
    spec = write_spec(tmp_path, "bug", ["ibvs", faulty(fault)], "gains: {auto: false, ibvs: 0.1, law: 0.1}\n")
    out = tmp_path / "out"
    p = vsrun(spec, "--out", out, "--no-plots", "-q", "--threads", threads)
    assert p.returncode == 1, p.stderr
    # The entry's position in the spec: controllers[1] is line 5, its map starts at column 5.
    assert f"{spec}:5:5: controller 'law' (python: " in p.stderr, p.stderr
    for w in words:
        assert w in p.stderr, p.stderr
    assert nothing_written(out), os.listdir(out)


def test_gain_tuning_with_a_bug_stops_the_run(tmp_path, vsrun):
    spec = write_spec(tmp_path, "tune", ["ibvs", faulty("raise")])
    out = tmp_path / "out"
    p = vsrun(spec, "--out", out, "--no-plots", "-q", "--threads", 2)
    assert p.returncode == 1 and "ValueError: a bug" in p.stderr, p.stderr
    assert nothing_written(out)


def test_python_laws_on_threads_that_compete_for_the_cpu_do_not_deadlock(tmp_path):
    """The first numpy array a run makes sets up pybind11's handle on numpy's C API (a
    function-local static, by an import that lets the GIL go). Made first by two tuning threads
    at once it deadlocked: one waited on the static's guard holding the GIL, the other inside
    the import for the GIL. The stall needs a thread switch during that import, so the CPU is
    kept busy by other processes; with the deadlock about half of such runs never ended (5 of
    10 with three busy processes on two cores), so 8 runs that all end within 60 s would
    otherwise be about 1 in 250. The two laws are the example mean-interaction IBVS, which
    `gains: auto` can tune on every DOF (a law that returns no rotation is refused before
    the sweep), so that both tuning threads call into Python at once."""
    mean_ibvs = os.path.join(os.path.dirname(LAWS), "..", "..", "examples", "python", "mean_ibvs.py")
    spec = write_spec(tmp_path, "busy", ["{name: law, python: \"" + mean_ibvs + ":MeanIbvs\"}",
                                         "{name: law2, python: \"" + mean_ibvs + ":MeanIbvs\"}"])
    burners = [subprocess.Popen(["/bin/sh", "-c", "while :; do :; done"]) for _ in range(3)]
    try:
        for k in range(8):
            out = tmp_path / f"out{k}"
            try:
                p = subprocess.run([vsbench.vsrun_path(), spec, "--out", str(out), "--no-plots",
                                    "-q", "--threads", "2", "--set", "noise.trials=1"],
                                   capture_output=True, text=True, timeout=60)
            except subprocess.TimeoutExpired:
                pytest.fail(f"run {k} of 8 did not end within 60 s (a deadlock)")
            assert p.returncode == 0, p.stderr
    finally:
        for b in burners:
            b.kill()
            b.wait()


@pytest.mark.parametrize("target,message", [
    ("nowhere.py:Law", "no such file"),
    (os.path.join(LAWS, "faulty.py") + ":Nope", "has no class 'Nope' (it has: Faulty, Params)"),
    ("laws.faulty:Nope", "has no class 'Nope'"),
    ("no_such_package.mod:Law", "ModuleNotFoundError"),
    ("faulty", "'faulty' names no class"),
])
def test_bad_python_entry_is_a_spec_error(tmp_path, vsrun, target, message):
    shutil.copytree(LAWS, tmp_path / "laws")
    spec = write_spec(tmp_path, "bad", ["ibvs", "{name: law, python: \"" + target + "\"}"])
    p = vsrun(spec, "--out", tmp_path / "out", "--no-plots", "-q")
    assert p.returncode == 2, p.stderr
    assert f"{spec}:5:" in p.stderr and "python" in p.stderr and message in p.stderr, p.stderr
    assert nothing_written(tmp_path / "out")
    v = vsrun("validate", spec)
    assert v.returncode == 2 and message in v.stderr


def test_params_and_module_form_relative_to_the_spec(tmp_path, vsrun):
    shutil.copytree(LAWS, tmp_path / "laws")
    entries = ["{name: a, python: \"laws/faulty.py:Params\", options: {beta: 0.5, name: x, list: [1, 2]}}",
               "{name: b, python: \"laws.faulty:Params\", options: {beta: 0.5, name: x, list: [1, 2]}}"]
    spec = write_spec(tmp_path, "params", entries, "gains: {auto: false, a: 0.1, b: 0.1}\n")
    p = vsrun(spec, "--out", tmp_path / "out", "--no-plots", "-q", cwd="/")
    assert p.returncode == 0, p.stderr
    res = vsbench.load(tmp_path / "out" / "params")
    assert set(res.episodes["controller"]) == {"a", "b"}
    # The resolved spec keeps each entry as written.
    text = (tmp_path / "out" / "params" / "resolved_spec.yaml").read_text()
    assert "laws/faulty.py:Params" in text and "laws.faulty:Params" in text and "beta" in text


def test_python_law_on_a_nine_point_grid(tmp_path, vsrun):
    """A target of N points reaches a Python law as (N, 2) pixel and (N,) depth arrays: the
    numpy mean-IBVS of examples/ on a 3 x 3 grid ends each episode as the built-in law does."""
    spec = write_spec(tmp_path, "grid", [
        "{name: builtin, law: ibvs, options: {interaction: mean}}",
        f"{{name: numpy, python: \"{MEAN_IBVS}:MeanIbvs\"}}"],
        "target: {square: {n_per_side: 3}}\n"
        "gains: {auto: false, builtin: 0.15, numpy: 0.15}\n"
        "record: [{controller: numpy, magnitude: 90, sigma_px: 0.5, trial: 0}]\n")
    p = vsrun(spec, "--out", tmp_path / "out", "--no-plots", "-q", "--threads", 2)
    assert p.returncode == 0, p.stderr
    ep = vsbench.load(tmp_path / "out" / "grid").episodes
    key = ["magnitude", "depth", "sigma_px", "trial"]
    a = ep[ep.controller == "builtin"].set_index(key).sort_index()
    b = ep[ep.controller == "numpy"].set_index(key).sort_index()
    assert len(a) == len(b) == 4 * 2 * 3
    assert (a["outcome"] == b["outcome"]).all(), pd.concat([a.outcome, b.outcome], axis=1)
    assert (a["outcome"] == "converged").sum() >= 3 * 2 * 3  # 30, 90, 150 deg at least
    same = a["iterations"] == b["iterations"]
    assert same.mean() >= 0.9
    assert np.allclose(a.loc[same, "final_error_px"], b.loc[same, "final_error_px"], rtol=1e-6, atol=1e-9)
    (traj,) = (tmp_path / "out" / "grid" / "trajectories").glob("numpy_*.csv")
    cols = pd.read_csv(traj, nrows=1).columns
    assert "u8" in cols and "gv8" in cols and "u9" not in cols


# --- Failing early and saying where (a law's errors name the entry, the episode, the iteration).

@pytest.mark.parametrize("fault,more,words", [
    ("none", {"beta": -1}, ["__init__(options) raised", "ValueError: beta must be >= 0, got -1"]),
    ("init", {}, ["__init__(options) raised", "RuntimeError: broken constructor"]),
    ("reset", {}, ["reset(goal) raised", "KeyError: 'missing key'"]),
])
def test_option_refused_in_init_or_reset_is_a_spec_error_at_validate(tmp_path, vsrun, fault, more, words):
    """One instance is built with the entry's options and reset on the goal before anything
    runs: an exception there is a spec error at the entry's options, in validate and a run."""
    spec = write_spec(tmp_path, "opt", ["ibvs", faulty(fault, **more)])
    for args in (["validate", spec], [spec, "--out", tmp_path / "out", "--no-plots", "-q"]):
        p = vsrun(*args)
        assert p.returncode == 2, p.stderr
        assert f"{spec}:5:5: controllers[1].options: the class refuses its options" in p.stderr, p.stderr
        for w in words:
            assert w in p.stderr, p.stderr
    assert nothing_written(tmp_path / "out")


@pytest.mark.parametrize("gains,where", [
    ("gains: {auto: false, ibvs: 0.1, law: 0.1}\n",
     r"in episode \(task optical_axis_rotation, magnitude (30|90|150|190), depth true_depth, "
     r"sigma_px (0|0\.5), trial [0-2], seed \d+\) at iteration 7 "),
    ("", r"while tuning DOF (Tx|Ty|Tz|wx|wy|wz) \(gains: auto\) at iteration 7 "),
])
def test_exception_in_command_names_episode_and_iteration(tmp_path, vsrun, gains, where):
    """An exception at iteration 7, in the sweep and in the gain tuning."""
    spec = write_spec(tmp_path, "where", ["ibvs", faulty("raise", after=7)], gains)
    p = vsrun(spec, "--out", tmp_path / "out", "--no-plots", "-q", "--threads", 1)
    assert p.returncode == 1, p.stderr
    assert re.search(r"controller 'law' \(python: [^)]*\): command\(obs, goal\) raised an "
                     r"exception " + where, p.stderr), p.stderr
    assert "ValueError: a bug at iteration 7" in p.stderr
    assert nothing_written(tmp_path / "out")


@pytest.mark.parametrize("fault,ok", [("column", True), ("row", True), ("matrix", False)])
def test_a_row_or_column_of_six_is_a_twist(tmp_path, vsrun, fault, ok):
    spec = write_spec(tmp_path, "shape", [faulty(fault)], "gains: {auto: false, law: 0.1}\n")
    p = vsrun(spec, "--out", tmp_path / "out", "--no-plots", "-q")
    assert p.returncode == (0 if ok else 1), p.stderr
    if not ok:
        assert "returned ndarray of shape (2, 3)" in p.stderr, p.stderr


def test_segfault_in_a_law_prints_one_line_and_vsbench_run_passes_it_on(tmp_path):
    spec = {"name": "segv", "task": {"kind": "optical_axis_rotation", "magnitudes": [30]},
            "controllers": [{"name": "law", "python": os.path.join(LAWS, "faulty.py") + ":Faulty",
                             "options": {"fault": "segv"}}],
            "depth": [True], "noise": {"sigma_px": [0.5], "trials": 1},
            "gains": {"auto": False, "law": 0.1}, "telemetry": {"enabled": False}}
    with pytest.raises(vsbench.RunError) as e:
        vsbench.run(spec, out=tmp_path / "out", threads=1)
    text = str(e.value)
    assert "vsrun died of SIGSEGV" in text, text
    assert ("controller 'law' (python: " in text and " in command(obs, goal) in episode (task "
            "optical_axis_rotation, magnitude 30, depth true_depth, sigma_px 0.5, trial 0, seed "
            in text and "at iteration 2: the law crashed (SIGSEGV)" in text), text
    # No results; the staging folder of the dead run is removed by the next run's start.
    assert not (tmp_path / "out" / "segv").exists()


def test_missing_class_gets_a_did_you_mean(tmp_path, vsrun):
    spec = write_spec(tmp_path, "dym", ["{name: law, python: \"" + os.path.join(LAWS, "faulty.py") + ":Faulti\"}"])
    p = vsrun("validate", spec)
    assert p.returncode == 2, p.stderr
    assert "has no class 'Faulti', did you mean 'Faulty'? (it has: Faulty, Params)" in p.stderr, p.stderr


def test_import_error_names_the_interpreter_and_how_to_choose_another(tmp_path, vsrun):
    spec = write_spec(tmp_path, "imp", ["{name: law, python: \"no_such_package.mod:Law\"}"])
    p = vsrun("validate", spec)
    assert p.returncode == 2, p.stderr
    assert "ModuleNotFoundError" in p.stderr and "(imported by python 3." in p.stderr, p.stderr
    assert "$VSBENCH_PYTHON" in p.stderr and "set VSBENCH_PYTHON to its python" in p.stderr


@pytest.mark.parametrize("fault,words", [
    ("exit", "os._exit() is refused in a law run by vsrun"),
    ("fork", "os.fork() is refused in a law run by vsrun"),
])
def test_exit_and_fork_raise_naming_the_law(tmp_path, vsrun, fault, words):
    spec = write_spec(tmp_path, "proc", ["ibvs", faulty(fault)], "gains: {auto: false, ibvs: 0.1, law: 0.1}\n")
    p = vsrun(spec, "--out", tmp_path / "out", "--no-plots", "-q", "--threads", 2)
    assert p.returncode == 1, p.stderr
    assert words in p.stderr and "RuntimeError: " in p.stderr, p.stderr
    assert f"{spec}:5:5: controller 'law' (python: " in p.stderr
    assert nothing_written(tmp_path / "out")


# --- Code in a spec is named before it runs.

def test_validate_names_the_code_before_importing_it(tmp_path, vsrun):
    law = os.path.join(LAWS, "marks_import.py")
    spec = write_spec(tmp_path, "named", ["ibvs", f"{{name: m, python: \"{law}:Marks\"}}"])
    p = vsrun("validate", spec)
    assert p.returncode == 0, p.stderr
    sha = hashlib.sha256(open(law, "rb").read()).hexdigest()
    line = f"  controllers[1] 'm': python {law}:Marks -> {os.path.realpath(law)} sha256 {sha}"
    assert line in p.stderr, p.stderr
    assert p.stderr.index(line) < p.stderr.index("marks_import: imported"), p.stderr


def test_no_external_refuses_and_runs_nothing(tmp_path):
    law = os.path.join(LAWS, "marks_import.py")
    spec = write_spec(tmp_path, "refused", ["ibvs", f"{{name: m, python: \"{law}:Marks\"}}"])
    mark = tmp_path / "imported"
    env = dict(os.environ, VSBENCH_TEST_MARK=str(mark))
    for args in (["validate", spec, "--no-external"],
                 [spec, "--no-external", "--out", tmp_path / "out", "--no-plots", "-q"]):
        p = subprocess.run([vsbench.vsrun_path(), *map(str, args)], capture_output=True, text=True, env=env)
        assert p.returncode == 2, p.stderr
        assert (f"{spec}:5:5: controllers[1].python: '{law}:Marks' is code from outside vsbench, "
                "refused by --no-external") in p.stderr, p.stderr
    assert not mark.exists() and nothing_written(tmp_path / "out")
    p = subprocess.run([vsbench.vsrun_path(), "validate", str(spec)], capture_output=True, text=True, env=env)
    assert p.returncode == 0 and mark.exists(), p.stderr  # without the flag it is imported


def test_law_file_that_is_a_fifo_is_refused_without_blocking(tmp_path, vsrun):
    os.mkfifo(tmp_path / "fifo.py")
    spec = write_spec(tmp_path, "fifo", ["{name: f, python: \"fifo.py:F\"}"])
    p = subprocess.run([vsbench.vsrun_path(), "validate", str(spec)], capture_output=True, text=True, timeout=30)
    assert p.returncode == 2, p.stderr
    assert "controllers[0].python: cannot import '" in p.stderr and "not a regular file" in p.stderr, p.stderr


def test_set_appends_a_law_whose_path_is_the_spec_folders(tmp_path, vsrun):
    shutil.copytree(LAWS, tmp_path / "laws")
    spec = write_spec(tmp_path, "appended", ["ibvs"], "gains: {auto: false, ibvs: 0.1, p: 0.1}\n")
    p = vsrun(spec, "--out", tmp_path / "out", "--no-plots", "-q", "--set",
              'controllers+=[{name: p, python: "laws/faulty.py:Params", options: {beta: 0.5, name: x, list: [1, 2]}}]',
              cwd="/")
    assert p.returncode == 0, p.stderr
    assert set(vsbench.load(tmp_path / "out" / "appended").episodes["controller"]) == {"ibvs", "p"}


# --- Interrupts reach Python laws; a law that does not let them through ends in 0.3 s.

def interrupt(args, sig, ready, tmp_path):
    """Starts vsrun with `args`, waits until `ready(stderr so far)`, sends `sig`; returns
    (exit code, stderr, seconds from the signal to the exit)."""
    log = tmp_path / "stderr.txt"
    with open(log, "w") as f:
        proc = subprocess.Popen([vsbench.vsrun_path(), *map(str, args)], stdout=subprocess.DEVNULL,
                                stderr=f)
    deadline = time.time() + 60
    while time.time() < deadline and proc.poll() is None and not ready(log.read_text()):
        time.sleep(0.02)
    time.sleep(0.1)  # inside the law's call by now
    t0 = time.time()
    proc.send_signal(sig)
    proc.wait(timeout=30)
    return proc.returncode, log.read_text(), time.time() - t0


def staging_left(out):
    return [f for f in os.listdir(out) if ".tmp-" in f] if os.path.exists(out) else []


@pytest.mark.parametrize("where", ["import", "init", "command"])
@pytest.mark.parametrize("sig,code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_law_that_ignores_the_interrupt_ends_within_the_grace_period(tmp_path, where, sig, code):
    """A law that sleeps (which an asynchronous KeyboardInterrupt does not break) in its
    module's import, in __init__ (of the instance vsrun tries before the run) or in command."""
    entry = {"import": "{name: law, python: \"" + os.path.join(LAWS, "slow_import.py") + ":Slow\"}",
             "init": faulty("init_sleep"), "command": faulty("sleep", after=3)}[where]
    spec = write_spec(tmp_path, "stuck", ["ibvs", entry], "gains: {auto: false, ibvs: 0.1, law: 0.1}\n")
    out = tmp_path / "out"
    rc, err, elapsed = interrupt([spec, "--out", out, "--no-plots", "-q", "--threads", 2], sig,
                                 lambda e: "slow_import: importing" in e or "faulty: sleeping" in e,
                                 tmp_path)
    print(f"{where}: exit {rc} {elapsed:.2f} s after the signal")
    assert rc == code, err
    assert "inside a Python law that did not return within 0.3 s" in err, err
    assert "controller 'law'" in err and {"import": "while importing it",
                                          "init": "in __init__(options)",
                                          "command": "in command(obs, goal) in episode"}[where] in err, err
    assert elapsed < 5, elapsed  # 0.3 s of grace, on a loaded machine
    assert staging_left(out) == [], os.listdir(out)
    assert not os.path.exists(out / "stuck")


def test_validate_exits_130_when_an_import_is_interrupted(tmp_path):
    entry = "{name: law, python: \"" + os.path.join(LAWS, "slow_import.py") + ":Slow\"}"
    spec = write_spec(tmp_path, "vstuck", [entry])
    rc, err, _ = interrupt(["validate", spec], signal.SIGINT, lambda e: "slow_import: importing" in e,
                           tmp_path)
    assert rc == 130, err
    assert "while importing it" in err


def test_a_busy_law_is_interrupted_and_the_run_resumes(tmp_path, vsrun):
    """KeyboardInterrupt reaches a law that loops in Python: the run ends as any interrupted
    run does (exit 130, the journal kept), and --resume finishes it."""
    spec = write_spec(tmp_path, "spin", ["ibvs", faulty("spin", after=3)],
                      "gains: {auto: false, ibvs: 0.1, law: 0.1}\n")
    out = tmp_path / "out"
    rc, err, elapsed = interrupt([spec, "--out", out, "--no-plots", "-q", "--threads", 2],
                                 signal.SIGINT, lambda e: "faulty: spinning" in e, tmp_path)
    assert rc == 130, err
    assert "interrupted after" in err and "did not return" not in err, err
    assert elapsed < 5, elapsed
    assert staging_left(out) == [] and (out / ".spin.journal").exists()


CELL = '''
import numpy as np

SCALE_PX = 780.0


def image_error(obs, goal):
    return (obs.px - goal.px).mean(axis=0) / SCALE_PX


class CellLaw:
    def __init__(self, options):
        self.k = options.params.get("k", 1.0)

    def command(self, obs, goal):
        e = image_error(obs, goal)
        return np.array([-self.k * e[0], -self.k * e[1], 0.0, 0.0, 0.0, 0.0])
'''


def test_run_takes_a_class_defined_in_a_notebook_cell(tmp_path, monkeypatch):
    """A class of __main__ (as a notebook cell defines it) that uses a function and a constant
    of the cell: vsbench.run(laws=...) writes it to a module file, pickled by value, and vsrun
    runs it beside the spec's laws; the same class twice is the same file."""
    pytest.importorskip("cloudpickle")
    monkeypatch.chdir(tmp_path)
    cell = {"__name__": "__main__"}
    exec(compile(CELL, "<cell 3>", "exec"), cell)
    law = cell["CellLaw"]
    assert law.__module__ == "__main__"
    spec = {"name": "cell", "task": {"kind": "optical_axis_rotation", "magnitudes": [30, 90]},
            "controllers": ["ibvs"], "depth": [True], "noise": {"sigma_px": [0, 0.5], "trials": 2},
            "gains": {"auto": False, "ibvs": 0.1, "mine": 0.1}, "telemetry": {"enabled": False}}
    res = vsbench.run(spec, out=tmp_path / "out", laws={"mine": (law, {"k": 0.5})}, threads=2)
    assert set(res.episodes["controller"]) == {"ibvs", "mine"}
    files = os.listdir(tmp_path / vsbench.runner.LAW_FOLDER)
    assert len(files) == 1 and files[0].startswith("CellLaw_") and files[0].endswith(".py"), files
    path = str(tmp_path / vsbench.runner.LAW_FOLDER / files[0])
    assert path in (tmp_path / "out" / "cell" / "resolved_spec.yaml").read_text()
    assert path in json.dumps(res.manifest["law_code"])
    # A spec file takes the class too (as --set 'controllers+=[...]'), the same file again.
    (tmp_path / "cell.json").write_text(json.dumps(spec))
    assert vsbench.validate(str(tmp_path / "cell.json"), laws={"mine": law}) == 2 * 2 * 2 * 2
    assert os.listdir(tmp_path / vsbench.runner.LAW_FOLDER) == files
