"""vsbench.Results' figures from Python: plot.*, animate, recorded, trajectory; vsbench's
public names and version."""

import os
import re

import matplotlib
from matplotlib.figure import Figure
import pytest

import vsbench
from vsplot_lib import figures

STEM = "ibvs_optical_axis_rotation_60_true_depth_0_0"


@pytest.fixture(scope="module")
def res(synthetic_dir):
    return vsbench.load(synthetic_dir)


def test_public_api_and_version():
    names = dir(vsbench)
    for name in ("load", "run", "Results", "read_manifest", "__version__"):
        assert name in names
    cmake = open(os.path.join(os.path.dirname(__file__), os.pardir, os.pardir,
                              "CMakeLists.txt")).read()
    assert vsbench.__version__ == re.search(r"project\(vsbench VERSION ([0-9.]+)", cmake).group(1)


def test_recorded_and_trajectory_by_name_or_selectors(res):
    assert sorted(res.recorded) == sorted([STEM, "2.5d_optical_axis_rotation_60_true_depth_0_0"])
    a = res.trajectory(STEM)
    b = res.trajectory(STEM + ".csv")
    c = res.trajectory(controller="ibvs", magnitude=60, depth="true")
    assert a.equals(b) and a.equals(c) and len(a) > 1 and "mean_error_px" in a.columns
    with pytest.raises(ValueError) as e:
        res.trajectory("ibvs_60")
    assert "no recorded episode 'ibvs_60'" in str(e.value) and STEM in str(e.value)
    with pytest.raises(ValueError, match="2 recorded episodes match magnitude=60"):
        res.trajectory(magnitude=60)
    with pytest.raises(ValueError, match="unknown selector"):
        res.trajectory(speed=3)


def test_plot_methods_return_figures_with_the_panels_asked_for(res):
    for fig, panels in ((res.plot.success(), ["panel:ibvs", "panel:2.5d"]),
                        (res.plot.heatmap("final_error_px", depth="true",
                                          controllers=["2.5d"]), ["panel:2.5d"]),
                        (res.plot.heatmap("success_rate"), ["panel:ibvs", "panel:2.5d"]),
                        (res.plot.depth_lines("iterations", controllers=["2.5d", "ibvs"]),
                         ["panel:2.5d", "panel:ibvs"])):
        assert isinstance(fig, Figure)
        assert [a.get_label() for a in figures.panel_axes(fig)] == panels
    fig = res.plot.episode(STEM)
    assert "panel:path" in [a.get_label() for a in figures.panel_axes(fig)]
    fig = res.plot.episode(STEM, controllers=["2.5d", "ibvs"])
    assert [a.get_label() for a in figures.panel_axes(fig)][:2] == ["panel:2.5d:image",
                                                                    "panel:ibvs:image"]


def test_plot_errors_name_what_exists(res):
    with pytest.raises(ValueError, match=r"no controller 'kd' in these results \(there are: "
                                         r"ibvs, 2\.5d\)"):
        res.plot.success(controllers=["ibvs", "kd"])
    with pytest.raises(ValueError, match="no metric 'speed'.*final_error_px"):
        res.plot.heatmap("speed")
    with pytest.raises(ValueError, match="no depth mode 'initial_depth'.*true_depth, goal_depth"):
        res.plot.heatmap(depth="initial")
    with pytest.raises(ValueError, match="no recorded episode 'nope'"):
        res.plot.episode("nope")


def test_animate_writes_a_gif_from_a_script_and_html_for_a_notebook(res, tmp_path):
    path = res.animate(STEM, path=str(tmp_path / "a.gif"), frames=3, dpi=40)
    assert path == str(tmp_path / "a.gif") and os.path.getsize(path) > 0
    html = res.animate(STEM, html=True, frames=3, dpi=40)
    assert "<img" in html.data and "animation" in html.data.lower()


def test_a_results_folder_of_another_format_is_a_value_error(tmp_path, synthetic_dir):
    import json
    import shutil
    folder = str(tmp_path / "old")
    shutil.copytree(synthetic_dir, folder)
    m = json.load(open(os.path.join(folder, "manifest.json")))
    m["manifest_version"] = 1
    json.dump(m, open(os.path.join(folder, "manifest.json"), "w"))
    with pytest.raises(ValueError, match="manifest_version 1"):
        vsbench.load(folder)

