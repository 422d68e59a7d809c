"""What a plain pd.read_csv makes of a real run's episodes.csv and summary.csv: the dtypes
docs/RESULTS.md states, checked with pandas itself."""

import os
import subprocess

import pandas as pd
import pytest

from conftest import VSRUN_SPEC, find_vsrun

from vsplot_lib import style

TEXT = ["controller", "task", "depth", "outcome"]


def test_episodes_dtypes(vsrun_dir):
    e = pd.read_csv(os.path.join(vsrun_dir, "episodes.csv"))
    assert set(TEXT) <= set(e.columns)
    for c in TEXT:
        assert e[c].dtype == object and all(isinstance(v, str) for v in e[c]), c
    # Two depth modes run: strings, selectable by their name.
    assert set(e["depth"]) == {"true_depth", "goal_depth"}
    assert len(e[e["depth"] == "true_depth"]) == len(e) // 2
    assert e["magnitude"].dtype == "int64"          # the grid's magnitudes are whole degrees
    assert e["sigma_px"].dtype == "float64"
    for c in ("trial", "iterations", "wall_us"):
        assert e[c].dtype == "int64", c
    assert e["seed"].dtype in ("uint64", "int64")
    for c in style.METRIC_NAMES + ["final_true_error_px"]:
        if c != "iterations":
            whole = all(float(v).is_integer() for v in e[c])
            assert e[c].dtype == ("int64" if whole else "float64"), c


def test_summary_dtypes(vsrun_dir):
    s = pd.read_csv(os.path.join(vsrun_dir, "summary.csv"))
    assert s["depth"].dtype == object
    assert s["n"].dtype == "int64"
    for o in style.OUTCOMES:
        assert s[f"n_{o}"].dtype == "int64", o
    # Numbers are written in their shortest form ("1", "44", "0.5"): a column whose every value
    # is whole reads as int64, else float64 (docs/RESULTS.md).
    for c in ["success_rate"] + [f"{k}_{m}" for m in style.METRIC_NAMES for k in ("mean", "std")]:
        whole = all(float(v).is_integer() for v in s[c])
        assert s[c].dtype == ("int64" if whole else "float64"), c
    assert s["mean_final_error_px"].dtype == "float64"   # errors are never all whole


def test_depth_true_alone_is_still_a_string(tmp_path):
    """A real run of `depth: [true]` only: plain pd.read_csv, no options, gives the depth
    column of episodes.csv and summary.csv as strings (were the bare word `true` written, pandas
    would read the column as booleans and e[e.depth == ...] would select nothing)."""
    vsrun = find_vsrun()
    if vsrun is None:
        pytest.fail("no vsrun: these tests need it (ctest sets VSRUN; by hand, build "
                    "build*/cli/vsrun or set VSRUN)")
    spec = tmp_path / "only_true.yaml"
    spec.write_text(VSRUN_SPEC.replace("name: plot_smoke", "name: only_true")
                    .replace("depth: [true, goal]", "depth: [true]"))
    r = subprocess.run([vsrun, str(spec), "--out", str(tmp_path), "--no-plots", "--quiet"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    for table in ("episodes.csv", "summary.csv"):
        d = pd.read_csv(tmp_path / "only_true" / table)
        assert len(d) > 0
        assert d["depth"].dtype == object and (d["depth"] == "true_depth").all(), table
        assert len(d[d.depth == "true_depth"]) == len(d)
