"""The camera's path in 3-D, the arm's image border, the animation and shared colour scales."""

import json
import math
import os

import numpy as np
import pytest
from matplotlib.colors import LogNorm
from matplotlib.patches import Rectangle
from PIL import Image

from conftest import run_vsplot
import synthetic
from vsplot_lib import animate, contract, figures, grids


def _ibvs(res):
    return [r for r in res.trajectories if r.controller == "ibvs"][0]


@pytest.fixture(scope="module")
def syn(synthetic_dir):
    res = contract.load_results(synthetic_dir)
    return res, grids.aggregate(res.episodes)


def test_rotation_matrix_against_first_principles():
    # A quarter turn about z takes x to y; about x takes y to z.
    assert np.allclose(figures.rotation_matrix([0, 0, math.pi / 2]) @ [1, 0, 0], [0, 1, 0])
    assert np.allclose(figures.rotation_matrix([math.pi / 2, 0, 0]) @ [0, 1, 0], [0, 0, 1])
    # Orthonormal with determinant 1 for an arbitrary axis; the axis is left fixed.
    r = np.array([0.3, -1.1, 0.7])
    R = figures.rotation_matrix(r)
    assert np.allclose(R.T @ R, np.eye(3)) and np.isclose(np.linalg.det(R), 1.0)
    assert np.allclose(R @ r, r)
    assert np.allclose(figures.rotation_matrix([0, 0, 0]), np.eye(3))


def test_camera_path_panel(syn):
    res, _ = syn
    ref = _ibvs(res)
    traj = ref.data.copy()   # a retreat of 1.2 m: the target 1.4 m away fits (drawn to scale)
    traj["tz"] = traj["tz"] - 1.2 * np.sin(np.linspace(0, np.pi, len(traj)))
    scene = contract.scene(res)
    fig = figures.trajectory_figure(traj, ref, None, scene)
    (ax,) = [a for a in figures.panel_axes(fig) if a.get_label() == "panel:path"]
    assert ax.name == "3d"
    # The path is the recorded camera position, drawn as (x, z, -y) of the goal frame.
    (path,) = [l for l in ax.get_lines() if l.get_label() == "camera path"]
    x, y, z = path.get_data_3d()
    assert np.allclose(x, traj["tx"]) and np.allclose(y, traj["tz"])
    assert np.allclose(z, -traj["ty"])
    # The goal pose at the origin, the target square at its depth: the default target.
    (goal,) = [l for l in ax.get_lines() if l.get_label() == "goal"]
    assert [float(c[0]) for c in goal.get_data_3d()] == [0.0, 0.0, 0.0]
    assert len(ax.collections) >= 1   # the target's polygon
    corners = [l for l in ax.get_lines() if l.get_marker() == "o" and
               l.get_color() in figures.POINT_COLORS]
    assert sorted(round(float(l.get_data_3d()[1][0]), 9) for l in corners) == [1.4] * 4
    # Equal axes: one cube holding the path (IBVS retreats) and, when it fits, the target.
    spans = [np.diff(lim)[0] for lim in (ax.get_xlim3d(), ax.get_ylim3d(), ax.get_zlim3d())]
    assert spans[0] == pytest.approx(spans[1]) == pytest.approx(spans[2])
    lo, hi = ax.get_ylim3d()
    assert lo <= min(traj["tz"].min(), 0) and hi >= 1.4
    fig.clf()


def _panel_span(ax, traj):
    """The fraction of the cube's side the path and the goal span (along its longest extent)."""
    P = np.vstack([traj[["tx", "tz"]].to_numpy(float), [[0.0, 0.0]]])
    side = np.diff(ax.get_xlim3d())[0]
    return float((P.max(axis=0) - P.min(axis=0)).max()) / side


def test_a_short_path_fills_the_panel_and_a_far_target_is_a_direction(syn):
    """IBVS's 0.23 m retreat at 60 deg beside a target 1.4 m away: the cube frames the path (it
    spans most of the panel, not a few pixels), the target is an arrow labelled with its
    distance; a path as long as the target is far keeps the target drawn to scale."""
    res, _ = syn
    ref = _ibvs(res)
    scene = contract.scene(res)
    short = ref.data.copy()
    short[["tx", "ty"]] = 0.0
    short["tz"] = -0.23 * np.sin(np.linspace(0, np.pi, len(short)))
    fig = figures.trajectory_figure(short, ref, None, scene)
    (ax,) = [a for a in figures.panel_axes(fig) if a.get_label() == "panel:path"]
    lo, hi = ax.get_ylim3d()
    assert lo <= short["tz"].min() and hi >= 0.0            # the limits hold the path and goal
    assert _panel_span(ax, short) >= 0.6                     # and it fills most of the cube
    assert [l for l in ax.get_lines() if l.get_label() == "target direction"]
    assert any(t.get_text() == "target 1.4 m" for t in ax.texts)
    assert not [l for l in ax.get_lines() if l.get_marker() == "o"
                and l.get_color() in figures.POINT_COLORS]  # no target points out of scale
    fig.clf()
    far = short.copy()
    far["tz"] = -1.2 * np.sin(np.linspace(0, np.pi, len(far)))
    view = figures.camera_path_extent(far, scene)
    assert view.target_inside and view.half * 2 >= 1.4 + 1.2


def test_comparison_panels_share_one_cube(syn):
    res, _ = syn
    refs = [r for r in res.trajectories if r.magnitude == 60]
    items = [(r, r.data, None) for r in refs]
    fig = figures.comparison_figure(items, contract.scene(res))
    cubes = {tuple(np.round(np.concatenate([a.get_xlim3d(), a.get_ylim3d(), a.get_zlim3d()]), 9))
             for a in figures.panel_axes(fig) if a.name == "3d"}
    assert len(cubes) == 1
    fig.clf()


def test_titles_break_between_phrases():
    t = "Contrasting performance: optical axis rotation 60\u00b0, true depth, \u03c3 = 0 px, trial 0"
    lines = figures.wrap_phrases(t, 80)
    assert lines == ["Contrasting performance: optical axis rotation 60\u00b0,",
                     "true depth, \u03c3 = 0 px, trial 0"]
    assert figures.wrap_phrases("short", 80) == ["short"]


def test_arm_image_plane_draws_the_image_border(tmp_path):
    folder = synthetic.write_results(str(tmp_path / "arm"), controllers=("ibvs",),
                                     magnitudes=(30, 60), sigmas=(0.0,), depths=("true_depth",),
                                     trials=1, record=((30, "true_depth", 0.0, 0),), joints=True)
    res = contract.load_results(folder)
    (ref,) = res.trajectories
    for scene, borders in ((figures.Scene(image_size_px=(640, 480)), 1), (figures.Scene(), 0)):
        fig = figures.trajectory_figure(ref.data, ref, None, scene)
        img = figures.panel_axes(fig)[0]
        rects = [p for p in img.patches if isinstance(p, Rectangle)
                 and p.get_label() == "image border"]
        assert len(rects) == borders
        if borders:
            (r,) = rects
            assert (r.get_x(), r.get_y(), r.get_width(), r.get_height()) == (-0.5, -0.5, 640, 480)
        fig.clf()


def test_scene_from_manifest(tmp_path):
    folder = synthetic.write_results(str(tmp_path / "s"), controllers=("ibvs",),
                                     magnitudes=(30, 60), sigmas=(0.0,), depths=("true_depth",),
                                     trials=1, record=((30, "true_depth", 0.0, 0),))
    res = contract.load_results(folder)
    res.manifest["spec"]["target"] = {"half_size_m": 0.0254, "depth_m": 0.6}
    res.manifest["spec"]["camera"] = {"image_size_px": [640, 480]}
    h = 0.0254
    res.manifest["target"] = {"points_m": [[-h, -h, 0], [h, -h, 0], [h, h, 0], [-h, h, 0]]}
    sc = contract.scene(res)
    assert (sc.depth_m, sc.image_size_px, sc.is_paper_square()) == (0.6, (640, 480), True)
    assert sc.target_goal()[2].tolist() == [0.0254, 0.0254, 0.6]   # bottom-right corner
    res.manifest["spec"]["target"] = {"depth_m": 0.6, "circle": {"n": 4}}
    assert not contract.scene(res).is_paper_square()
    manifest = os.path.join(folder, "manifest.json")
    with open(manifest) as f:
        good = json.load(f)
    # Points vsrun could not have written: none, not a list, a point of two coordinates, a
    # coordinate that is not a number (or is not finite), no points at all.
    for bad in (None, {}, {"points_m": []}, {"points_m": [[1, 2]]}, {"points_m": [[1, 2, "x"]]},
                {"points_m": [[1, 2, True]]}, {"points_m": [1, 2, 3]}, {"points_m": "[[1,2,3]]"},
                {"points_m": [[0, 0, float("nan")]]}, "points"):
        m = dict(good)
        if bad is None:
            del m["target"]
        else:
            m["target"] = bad
        with open(manifest, "w") as f:
            json.dump(m, f)
        with pytest.raises(contract.ContractError, match="manifest.json"):
            contract.load_results(folder)
        if bad is None or bad == {"points_m": [[1, 2]]}:   # the command line: exit 2
            r = run_vsplot(folder)
            assert r.returncode == 2 and "manifest.json" in r.stderr, (bad, r.stderr)
    # Points of another target than the trajectories' (3 here, 4 in every trajectory).
    m = dict(good, target={"points_m": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]})
    with open(manifest, "w") as f:
        json.dump(m, f)
    with pytest.raises(contract.ContractError, match="manifest.json's target has 3"):
        contract.load_results(folder)


def test_heat_maps_share_one_scale_by_default(syn):
    _, cells = syn
    fig = figures.noise_map(cells, "optical_axis_rotation", "final_error_px", "true_depth")
    meshes = [a.collections[0] for a in figures.panel_axes(fig)]
    norms = {(m.norm.vmin, m.norm.vmax, type(m.norm)) for m in meshes}
    assert len(norms) == 1
    # The scale covers both controllers' values; IBVS's failures (thousands of px) next to
    # 2.5D's converged cells (below 1 px): logarithmic.
    allz = np.concatenate([np.asarray(m.get_array()).ravel() for m in meshes])
    (vmin, vmax, kind), = norms
    assert kind is LogNorm and vmax == pytest.approx(np.nanmax(allz))
    # One colour bar for the figure (axes = panels + 1).
    assert len(fig.axes) == len(meshes) + 1
    fig.clf()
    fig = figures.noise_map(cells, "optical_axis_rotation", "final_error_px", "true_depth",
                            scale="panel")
    meshes = [a.collections[0] for a in figures.panel_axes(fig)]
    assert len({(m.norm.vmin, m.norm.vmax) for m in meshes}) == 2
    assert len(fig.axes) == 2 * len(meshes)   # a colour bar per panel
    fig.clf()


@pytest.mark.parametrize("rows,cap,frames", [(40, 24, 24), (10, 24, 10), (300, 7, 7)])
def test_frame_iterations(rows, cap, frames):
    it = animate.frame_iterations(rows, cap)
    assert len(it) == frames and it[0] == 0 and it[-1] == rows - 1
    assert it == sorted(set(it))


@pytest.mark.filterwarnings("ignore:Animation was deleted")
def test_animate_writes_a_gif_with_one_frame_per_shown_iteration(fresh_synthetic):
    stem = "ibvs_optical_axis_rotation_60_true_depth_0_0"
    r = run_vsplot("animate", fresh_synthetic, "--episode", stem, "--frames", "9", "--no-mp4",
                   "--dpi", "50")
    assert r.returncode == 0, r.stderr
    path = os.path.join(fresh_synthetic, "figures", f"animation_{stem}.gif")
    assert r.stdout.strip() == f"vsplot animate: wrote {path}"
    with Image.open(path) as im:
        assert im.n_frames == 9
        # Frames differ: the features move (first and last frame are not the same picture).
        im.seek(0)
        first = np.asarray(im.convert("RGB"), dtype=int)
        im.seek(8)
        last = np.asarray(im.convert("RGB"), dtype=int)
    assert np.abs(first - last).sum() > 0
    # The animation's panels: image plane, camera in 3-D, the error curve at full length.
    ref = [t for t in contract.load_results(fresh_synthetic).trajectories if t.stem == stem][0]
    fig, anim, rows = animate.build(ref, max_frames=9)
    anim._func(len(rows) - 1)
    err = [a for a in fig.axes if a.get_label() == "panel:error"][0]
    xs = max((len(l.get_xdata()) for l in err.get_lines()), default=0)
    assert xs == len(ref.data)
    anim._func(0)   # and a frame can be drawn again from the start


def test_animate_bad_input(fresh_synthetic):
    # Two episodes recorded: --episode is needed, and the message lists them.
    r = run_vsplot("animate", fresh_synthetic)
    assert r.returncode == 2 and "--episode is needed" in r.stderr
    assert "ibvs_optical_axis_rotation_60_true_depth_0_0" in r.stderr
    r = run_vsplot("animate", fresh_synthetic, "--episode", "nope")
    assert r.returncode == 2 and "no recorded episode nope" in r.stderr
    r = run_vsplot("animate", fresh_synthetic, "--episode", "x", "--frames", "0")
    assert r.returncode == 2 and "Traceback" not in r.stderr


def test_default_animation_is_a_successful_episode_travelling_farthest(tmp_path):
    """IBVS at 180 deg retreats farthest but fails (synthetic.py), so the default set animates
    IBVS at 60 deg (successful, and it travels farther than 2.5D); with only failures recorded,
    the farthest of them."""
    from vsplot_lib.main import animated_episode
    folder = str(tmp_path / "r")
    synthetic.write_results(folder, record=((60, "true_depth", 0.0, 0), (180, "true_depth", 0.0, 0)))
    res = contract.load_results(folder)
    travel = {r.stem: float((r.data[["tx", "ty", "tz"]] ** 2).sum(axis=1).max() ** 0.5)
              for r in res.trajectories}
    far = "ibvs_optical_axis_rotation_180_true_depth_0_0"
    ok = "ibvs_optical_axis_rotation_60_true_depth_0_0"
    assert max(travel, key=travel.get) == far
    assert contract.episode_row(res, next(r for r in res.trajectories if r.stem == far))[
        "outcome"] == "retreat"
    assert animated_episode(res).stem == ok
    res.trajectories = [r for r in res.trajectories if r.stem == far
                        or r.stem.startswith("2.5d_") and "_60_" in r.stem]
    # 2.5D at 60 succeeds but its camera does not move: still preferred to the failure.
    assert animated_episode(res).stem.startswith("2.5d_optical_axis_rotation_60")
    res.trajectories = [r for r in res.trajectories if r.stem == far]
    assert animated_episode(res).stem == far


N_POINT_SPEC = """name: {name}
target: {target}
camera: {{image_size_px: [640, 480], principal_point_px: [319.5, 239.5]}}
task: {{kind: feature_rotation, magnitudes: [30]}}
controllers: [ibvs]
depth: [true]
noise: {{sigma_px: [0.0], trials: 1}}
record: [{{controller: ibvs, magnitude: 30, depth: true, sigma_px: 0.0}}]
telemetry: {{enabled: false}}
"""


@pytest.mark.parametrize("name,target,n", [
    ("grid", "{square: {half_size_m: 0.1, n_per_side: 3}}", 9),
    ("circle", "{circle: {radius_m: 0.08, n: 8}}", 8),
    ("points", "{points: [[-0.1, -0.1, 0], [0.1, -0.1, 0], [0.1, 0.1, 0], [-0.1, 0.1, 0], "
               "[0, 0, 0.05]]}", 5),
])
def test_a_target_of_n_points_is_drawn_with_every_point(tmp_path, name, target, n):
    """vsrun's N-point trajectories: every point's path in the image plane and every target
    point in 3-D, where vsrun's own goal image says it is (the scene's points projected through
    the manifest's pinhole camera give the trajectory's goal features)."""
    import subprocess
    from conftest import find_vsrun
    vsrun = find_vsrun()
    if vsrun is None:
        pytest.fail("no vsrun: this test needs it (ctest sets VSRUN)")
    spec = tmp_path / f"{name}.yaml"
    spec.write_text(N_POINT_SPEC.format(name=name, target=target))
    out = tmp_path / "out"
    subprocess.run([vsrun, str(spec), "--out", str(out), "--quiet", "--no-plots",
                    "--no-telemetry"], check=True)
    res = contract.load_results(str(out / name))
    (ref,) = res.trajectories
    traj = ref.data
    assert contract.point_count(traj) == n
    scene = contract.scene(res)
    assert not scene.is_paper_square()
    # The points are vsrun's (manifest.json's target.points_m), not recomputed here.
    assert np.array_equal(scene.points_target_m, np.array(res.manifest["target"]["points_m"]))
    P = scene.target_goal()
    assert P.shape == (n, 3)
    cam = res.manifest["spec"]["camera"]
    f_px = cam["focal_length_m"] / cam["pixel_size_m"]
    u0, v0 = cam["principal_point_px"]
    last = traj.iloc[-1]
    for i in range(n):
        assert f_px * P[i, 0] / P[i, 2] + u0 == pytest.approx(last[f"gu{i}"], abs=1e-9)
        assert f_px * P[i, 1] / P[i, 2] + v0 == pytest.approx(last[f"gv{i}"], abs=1e-9)
    fig = figures.trajectory_figure(traj, ref, None, scene)
    img = figures.panel_axes(fig)[0]
    (path,) = [a for a in figures.panel_axes(fig) if a.get_label() == "panel:path"]
    colors = figures.point_colors(n)
    assert len(set(colors)) == n
    # One path per point, through the recorded features.
    paths = [l for l in img.get_lines() if l.get_linestyle() == "-" and l.get_color() in colors
             and len(l.get_xdata()) == len(traj)]
    assert len(paths) == n
    for i in range(n):
        (p,) = [l for l in paths if l.get_color() == colors[i]]
        assert np.allclose(p.get_xdata(), traj[f"u{i}"]) and np.allclose(p.get_ydata(), traj[f"v{i}"])
    # Every target point in the 3-D view, as (x, z, -y) of the goal frame.
    dots = [l for l in path.get_lines() if l.get_marker() == "o" and l.get_color() in colors]
    assert len(dots) == n
    for i in range(n):
        (d,) = [l for l in dots if l.get_color() == colors[i]]
        x, y, z = (float(c[0]) for c in d.get_data_3d())
        assert (x, y, z) == pytest.approx((P[i, 0], P[i, 2], -P[i, 1]))
    fig.clf()
