"""Python laws (`python:` entries) run by vsrun: outcomes, errors, threads, shards, resume."""

import os
import shutil
import signal
import subprocess
import time

import numpy as np
import pandas as pd
import pytest

import vsbench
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
    ("init", ["__init__(options) raised", "RuntimeError: broken constructor"]),
    ("reset", ["reset(goal) raised", "KeyError: 'missing key'"]),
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
    otherwise be about 1 in 250."""
    spec = write_spec(tmp_path, "busy", [faulty("none"), "{name: law2, python: \"" +
                                         os.path.join(LAWS, "faulty.py") + ":Faulty\", "
                                         "options: {fault: none}}"])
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
