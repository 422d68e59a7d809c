"""vsbench.run / load / validate against the vsrun of this build."""

import os
import subprocess

import numpy as np
import pandas as pd
import pytest

import vsbench
from conftest import REPO, small_spec


def test_run_dict_spec_and_dtypes(tmp_path):
    res = vsbench.run(small_spec("dtypes"), out=tmp_path)
    assert res.name == "dtypes" and res.returncode == 0
    ep, sm = res.episodes, res.summary
    assert len(ep) == 2 * 3 * 2 * 2
    # `depth: [true]` alone is still a string (the results name true_depth), not a boolean.
    assert ep["depth"].dtype == object and set(ep["depth"]) == {"true_depth"}
    assert sm["depth"].dtype == object and set(sm["depth"]) == {"true_depth"}
    assert isinstance(ep["outcome"].dtype, pd.CategoricalDtype)
    assert list(ep["outcome"].cat.categories) == vsbench.OUTCOMES
    assert ep["seed"].dtype == np.uint64 and ep["iterations"].dtype == np.int64
    assert ep["magnitude"].dtype == np.float64 and ep["trial"].dtype == np.int64
    for c in ("final_error_px", "max_camera_distance_m", "max_feature_radius_px"):
        assert ep[c].dtype == np.float64
    assert sm["n"].dtype == np.int64 and sm["success_rate"].dtype == np.float64
    # The outcome words and their order are vsrun's: its summary has one n_<outcome> each.
    assert [c[2:] for c in sm.columns if c.startswith("n_")] == vsbench.OUTCOMES
    # Seeds are 64-bit unsigned: every digit survives (pandas' default would not).
    with open(os.path.join(res.folder, "episodes.csv")) as f:
        f.readline()
        assert int(f.readline().split(",")[6]) == int(ep["seed"].iloc[0])
    assert res.manifest["name"] == "dtypes"


def test_target_points_from_the_manifest(tmp_path):
    """The target's points are the ones vsrun ran: projected through the pinhole camera of
    the resolved spec they give the goal features of a recorded trajectory."""
    spec = small_spec("grid")
    spec["target"] = {"depth_m": 1.2, "square": {"half_size_m": 0.1, "n_per_side": 3}}
    spec.update(controllers=["ibvs"], gains={"ibvs": [0.1] * 6},
                noise={"sigma_px": [0], "trials": 1},
                record=[{"controller": "ibvs", "magnitude": 30, "sigma_px": 0}])
    res = vsbench.run(spec, out=tmp_path)
    P = res.target_points_m
    assert P.shape == (9, 3) and P[0].tolist() == [-0.1, -0.1, 0.0]
    cam = res.manifest["spec"]["camera"]
    f_px = cam["focal_length_m"] / cam["pixel_size_m"]
    u0, v0 = cam["principal_point_px"]
    traj = res.trajectory(sorted(os.listdir(os.path.join(res.folder, "trajectories")))[0])
    z = P[:, 2] + 1.2
    assert np.allclose(f_px * P[:, 0] / z + u0, [traj[f"gu{i}"].iloc[-1] for i in range(9)],
                       rtol=0, atol=1e-9)
    assert np.allclose(f_px * P[:, 1] / z + v0, [traj[f"gv{i}"].iloc[-1] for i in range(9)],
                       rtol=0, atol=1e-9)
    for bad in ({}, {"points_m": [[1, 2]]}, {"points_m": []}, "x"):
        res.manifest["target"] = bad
        with pytest.raises(ValueError, match="manifest.json: target.points_m"):
            res.target_points_m


def test_load_equals_read_csv(tmp_path):
    res = vsbench.run(small_spec("same", depth=[True, "goal"]), out=tmp_path)
    raw = pd.read_csv(os.path.join(res.folder, "summary.csv"))
    again = vsbench.load(res.folder)
    assert np.array_equal(again.summary["success_rate"].to_numpy(), raw["success_rate"].to_numpy())
    assert set(again.episodes["depth"]) == {"true_depth", "goal_depth"}


def test_set_overrides_and_force(tmp_path):
    spec = small_spec("over")
    res = vsbench.run(spec, out=tmp_path, set={"noise.trials": 1, "controllers": ["ibvs"]})
    assert len(res.episodes) == 3 * 2 and set(res.episodes["controller"]) == {"ibvs"}
    with pytest.raises(vsbench.SpecError, match="exists"):
        vsbench.run(spec, out=tmp_path)
    assert len(vsbench.run(spec, out=tmp_path, force=True).episodes) == 2 * 3 * 2 * 2


def test_run_spec_file(tmp_path):
    res = vsbench.run(os.path.join(REPO, "specs", "examples", "quickstart.yaml"), out=tmp_path,
                      set={"controllers": ["ibvs"], "noise.trials": 1, "depth": ["true"],
                           "record": []})
    assert res.name == "quickstart" and len(res.summary) == len(res.episodes)


def test_validate_messages_are_vsrun_validate(tmp_path, vsrun):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\ntask: {kind: optical_axis_rotation, magnitudes: [30]}\n"
                   "controllers: [ibvs]\nnoise: {trails: 3}\n")
    with pytest.raises(vsbench.SpecError) as e:
        vsbench.validate(bad)
    cli = vsrun("validate", bad)
    assert cli.returncode == 2
    assert str(e.value) == cli.stderr.strip()
    assert f"{bad}:4:" in str(e.value) and "trials" in str(e.value)
    assert vsbench.validate(small_spec("ok")) == 2 * 3 * 2 * 2


def test_validate_dict_names_dict():
    with pytest.raises(vsbench.SpecError, match=r"^<dict>:\d+:\d+: .*controllers"):
        vsbench.validate(small_spec("x", controllers=["ibvs", "nope"]))
    assert not [f for f in os.listdir(".") if f.startswith(".vsbench-spec-")]


def test_load_refuses_non_results(tmp_path):
    with pytest.raises(FileNotFoundError):
        vsbench.load(tmp_path)
    (tmp_path / "episodes.csv").write_text(
        "controller,task,magnitude,depth,sigma_px,trial,seed,outcome,iterations\n"
        "ibvs,t,30,true,0,0,1,exploded,3\n")
    with pytest.raises(ValueError, match="exploded"):
        vsbench.load(tmp_path)
def test_notebook_example_runs(tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run([os.sys.executable, os.path.join(REPO, "examples", "python", "notebook.py"),
                        "--quick", "--out", str(tmp_path)], capture_output=True, text=True,
                       env=env, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert "success rate" in p.stdout
