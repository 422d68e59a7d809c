"""vsplot on synthetic results (deterministic failures) and on a real vsrun run.

Figures are checked through matplotlib's objects (panel counts, hatched cells, failure
markers), never by image comparison; files are checked to be valid, non-empty images.
"""

import os
import shutil
import struct

import numpy as np
import pandas as pd
import pytest

from conftest import run_vsplot
import synthetic
from vsplot_lib import contract, figures, grids, style
from vsplot_lib.main import main

PNG_SIG = b"\x89PNG\r\n\x1a\n"


def png_size(path):
    """(width, height) of a PNG from its IHDR chunk; asserts the file is a PNG."""
    with open(path, "rb") as f:
        head = f.read(33)
    assert head[:8] == PNG_SIG, f"{path}: not a PNG"
    assert head[12:16] == b"IHDR", f"{path}: no IHDR chunk"
    return struct.unpack(">II", head[16:24])


def assert_valid_png(path, min_bytes=5000):
    assert os.path.isfile(path), path
    assert os.path.getsize(path) >= min_bytes, f"{path}: only {os.path.getsize(path)} bytes"
    w, h = png_size(path)
    assert w >= 300 and h >= 200, (path, w, h)


def close(fig):
    fig.clf()


# ---- the whole command on the synthetic folder ---------------------------------------------

ANIMATION = "animation_ibvs_optical_axis_rotation_60_true_depth_0_0.gif"


def expected_synthetic_files(everything=False):
    """What the grid of synthetic.write_results() calls for. The default set: the overview, per
    depth mode the success map and the remaining-error map (both sigma and magnitude vary),
    depth lines of success and remaining error at the lowest sigma, the side-by-side comparison
    (two controllers recorded the same episode, so no single-episode figures) and the
    animation of the successful episode whose camera travels farthest (IBVS retreats); the remaining
    error map only for the first depth mode. With --all: every
    metric, depth lines at the lowest and highest sigma, every episode figure."""
    metrics = style.METRIC_NAMES if everything else ["final_error_px"]
    names = ["success_overview"]
    for d in ("true_depth", "goal_depth"):
        names += [f"{m}_noise_{d}" for m in metrics if everything or d == "true_depth"]
        names += [f"success_noise_{d}"]
    for s in (("0", "0.8") if everything else ("0",)):
        names += [f"{m}_depth_sigma{s}" for m in metrics] + [f"success_depth_sigma{s}"]
    if everything:
        names += ["episode_ibvs_optical_axis_rotation_60_true_depth_0_0",
                  "episode_2.5d_optical_axis_rotation_60_true_depth_0_0"]
    names += ["fig1_optical_axis_rotation_60_true_depth_0_0"]
    return sorted([n + ".png" for n in names] + [ANIMATION])


@pytest.fixture(scope="module")
def drawn_synthetic(synthetic_dir, tmp_path_factory):
    """The synthetic folder after `vsplot FOLDER` (run once: drawing takes seconds)."""
    dst = str(tmp_path_factory.mktemp("drawn") / "synthetic")
    shutil.copytree(synthetic_dir, dst)
    r = run_vsplot(dst, "--quiet")
    assert r.returncode == 0, r.stderr
    assert r.stdout == ""
    return dst


def assert_valid_gif(path, frames):
    from PIL import Image
    assert os.path.isfile(path), path
    with open(path, "rb") as f:
        assert f.read(6) == b"GIF89a", path
    with Image.open(path) as im:
        assert im.n_frames == frames, (path, im.n_frames)
        w, h = im.size
        assert w >= 500 and h >= 200, (path, w, h)


def test_synthetic_writes_expected_pngs_and_readme(drawn_synthetic):
    figdir = os.path.join(drawn_synthetic, "figures")
    assert sorted(os.listdir(figdir)) == expected_synthetic_files()
    for fn in os.listdir(figdir):
        if fn.endswith(".png"):
            assert_valid_png(os.path.join(figdir, fn))
    # 40 iterations, thinned to the default 24 frames.
    assert_valid_gif(os.path.join(figdir, ANIMATION), 24)
    readme = open(os.path.join(drawn_synthetic, "README.md"), encoding="utf-8").read()
    links = [l.split("](", 1)[1].rstrip(")") for l in readme.splitlines() if l.startswith("![")]
    # Every figure appears inline once, by a relative link that resolves.
    assert sorted(os.path.basename(l) for l in links) == expected_synthetic_files()
    for l in links:
        assert not os.path.isabs(l)
        assert os.path.isfile(os.path.join(drawn_synthetic, l))
    # What was run, the per-controller table and the outcome counts.
    assert "| controllers | IBVS, 2\u00bdD |" in readme
    assert "| episodes | 420 |" in readme
    assert "Outcome counts" in readme


def test_all_draws_every_figure(synthetic_dir, tmp_path):
    """--all: every kind (drawn by two processes; test_other_formats draws in one)."""
    dst = str(tmp_path / "all")
    shutil.copytree(synthetic_dir, dst)
    assert main([dst, "--quiet", "--all", "--jobs", "2", "--dpi", "40"]) == 0
    assert sorted(os.listdir(os.path.join(dst, "figures"))) == expected_synthetic_files(True)


def test_readme_numbers_match_episodes(drawn_synthetic):
    readme = open(os.path.join(drawn_synthetic, "README.md"), encoding="utf-8").read()
    e = pd.read_csv(os.path.join(drawn_synthetic, "episodes.csv"))
    ib = e[e["controller"] == "ibvs"]
    # ibvs fails every episode at 180 and 210 deg (2 mags x 2 depths x 5 sigma x 3 trials = 60
    # retreats) and trial 0 at 150 deg for sigma >= 0.4 (2 depths x 3 sigma = 6 timeouts).
    assert (ib["outcome"] == "retreat").sum() == 60
    assert (ib["outcome"] == "timeout").sum() == 6
    rate = 1 - 66 / len(ib)
    row = [l for l in readme.splitlines() if l.startswith("| IBVS | 210 |")]
    assert row, readme
    assert f"{rate:.1%}" in row[0]
    counts = [l for l in readme.splitlines() if l.startswith("| IBVS |") and "| 60 |" in l]
    assert counts, "outcome-count row with 60 retreats"


def test_readme_splits_converged_steady_failed(drawn_synthetic):
    """The per-controller row counts converged, steady and failed apart, and the steady episodes
    (the synthetic ones at sigma 0.8) are listed with the error they stalled at."""
    readme = open(os.path.join(drawn_synthetic, "README.md"), encoding="utf-8").read()
    e = pd.read_csv(os.path.join(drawn_synthetic, "episodes.csv"))
    for c, name in (("ibvs", "IBVS"), ("2.5d", "2\u00bdD")):
        t = e[e["controller"] == c]
        conv, steady = int((t.outcome == "converged").sum()), int((t.outcome == "steady").sum())
        assert steady > 0 and conv > 0
        cells = f"| {name} | {len(t)} | {(conv + steady) / len(t):.1%} | {conv} | {steady} | " \
                f"{len(t) - conv - steady} | all |"
        assert cells in readme, cells
    steady = e[(e.outcome == "steady") & (e.controller == "ibvs") & (e.depth == "true_depth")]
    med = steady["final_error_px"].median()
    rows = [l for l in readme.splitlines()
            if l.startswith("| IBVS | ") and f"| {style.depth_name('true_depth')} | {len(steady)} | {med:.3g} |" in l]
    assert len(rows) == 1, readme


@pytest.mark.parametrize("fmt", ["svg", "pdf"])
def test_other_formats(tmp_path, fmt):
    folder = synthetic.write_results(str(tmp_path / "small"), magnitudes=(30, 60),
                                     sigmas=(0.0, 0.4), depths=("true_depth",), trials=1,
                                     record=((30, "true_depth", 0.0, 0),))
    out = str(tmp_path / "figs")
    assert main([folder, "--quiet", "--all", "--no-animation", "--jobs", "1", "--format", fmt,
                 "--out", out]) == 0
    files = sorted(os.listdir(out))
    stems = (["success_overview", "success_noise_true_depth",
              "episode_ibvs_optical_axis_rotation_30_true_depth_0_0",
              "episode_2.5d_optical_axis_rotation_30_true_depth_0_0",
              "fig1_optical_axis_rotation_30_true_depth_0_0"]
             + [f"{m}_noise_true_depth" for m in style.METRIC_NAMES])
    assert files == sorted(f"{s}.{fmt}" for s in stems)
    readme = open(os.path.join(folder, "README.md"), encoding="utf-8").read()
    # A README next to --out links the figures relative to itself.
    assert f"(../figs/success_overview.{fmt})" in readme
    magic = {"svg": b"<?xml", "pdf": b"%PDF-"}[fmt]
    for fn in files:
        with open(os.path.join(out, fn), "rb") as f:
            assert f.read(5) == magic, fn


# ---- figure objects -----------------------------------------------------------------------

@pytest.fixture(scope="module")
def syn(synthetic_dir):
    res = contract.load_results(synthetic_dir)
    return res, grids.aggregate(res.episodes)


def hatched(ax, hatch):
    return [c for c in ax.collections if c.get_hatch() == hatch]


def centre(path, axis):
    """Centre of a rectangle path along an axis (its vertices repeat the first corner)."""
    v = path.vertices[:, axis]
    return round(float(v.min() + v.max()) / 2, 6)


def test_noise_map_panels_and_failure_hatching(syn):
    _, cells = syn
    fig = figures.noise_map(cells, "optical_axis_rotation", "final_error_px", "true_depth")
    panels = figures.panel_axes(fig)
    assert [a.get_label() for a in panels] == ["panel:ibvs", "panel:2.5d"]
    assert [a.get_title() for a in panels] == ["IBVS", "2\u00bdD"]
    ib, d25 = panels
    # All failed: magnitudes 180 and 210 at every one of 5 sigma -> 10 cells.
    (failed,) = hatched(ib, style.FAILED_HATCH)
    assert len(failed.get_paths()) == 10
    # Some failed: magnitude 150 at sigma 0.4, 0.6, 0.8 (trial 0 of 3 times out).
    (partial,) = hatched(ib, style.PARTIAL_HATCH)
    assert len(partial.get_paths()) == 3
    xs = sorted({centre(p, 0) for p in partial.get_paths()})
    assert xs == [150.0]
    ys = sorted(centre(p, 1) for p in partial.get_paths())
    assert ys == [0.4, 0.6, 0.8]
    assert not hatched(d25, style.FAILED_HATCH) and not hatched(d25, style.PARTIAL_HATCH)
    assert ib.get_xlabel() == "Rotation about the optical axis (deg)"
    assert ib.get_ylabel() == "Pixel noise \u03c3 (px)"
    close(fig)


def test_noise_map_cell_values_are_means_over_episodes(syn):
    res, cells = syn
    fig = figures.noise_map(cells, "optical_axis_rotation", "iterations", "goal_depth")
    ib = figures.panel_axes(fig)[0]
    mesh = ib.collections[0]
    z = np.asarray(mesh.get_array()).reshape(5, 7)   # sigma rows x magnitude columns
    e = res.episodes
    sel = e[(e.controller == "ibvs") & (e.depth == "goal_depth") & np.isclose(e.sigma_px, 0.6)
            & np.isclose(e.magnitude, 150)]
    assert z[3, 4] == pytest.approx(sel["iterations"].mean())
    close(fig)
    # Over successful episodes only: a cell where all failed has no value (drawn grey).
    fig = figures.noise_map(cells, "optical_axis_rotation", "iterations", "goal_depth", mean="success")
    z = figures.panel_axes(fig)[0].collections[0].get_array().reshape(5, 7)
    assert np.ma.is_masked(z[0, 5]) and np.ma.is_masked(z[4, 6])
    succ = sel[sel["outcome"].isin(["converged", "steady"])]["iterations"].mean()
    assert z[3, 4] == pytest.approx(succ)
    close(fig)


def test_aggregation_matches_summary_csv(syn):
    res, cells = syn
    assert_cells_match_summary(cells, res.summary)


def assert_cells_match_summary(cells, summary):
    s = summary.copy()
    s["magnitude"] = s["magnitude"].astype(float).round(9)
    s["sigma_px"] = s["sigma_px"].astype(float).round(9)
    s["depth"] = s["depth"].astype(str)
    m = cells.merge(s, on=grids.CELL, suffixes=("", "_sum"))
    assert len(m) == len(cells) == len(s)
    assert (m["n"] == m["n_sum"]).all()
    assert np.allclose(m["success_rate"], m["success_rate_sum"])
    for k in style.METRIC_NAMES:
        assert np.allclose(m[f"mean_all_{k}"], m[f"mean_{k}"], rtol=1e-6, atol=1e-9), k
    # The outcome counts add up to n, and successes to success_rate * n.
    assert (s[[f"n_{o}" for o in style.OUTCOMES]].sum(axis=1) == s["n"]).all()
    assert np.allclose(s["n_converged"] + s["n_steady"], s["success_rate"] * s["n"])


def marker_lines(ax, marker, open_face=None):
    out = []
    for l in ax.get_lines():
        if l.get_marker() != marker or len(l.get_xdata()) == 0:
            continue
        if open_face is not None and (l.get_markerfacecolor() == "white") != open_face:
            continue
        out.append(l)
    return out


def test_depth_lines_panels_and_failure_markers(syn):
    _, cells = syn
    fig = figures.depth_lines(cells, "optical_axis_rotation", "final_error_px", sigma=0.8)
    panels = figures.panel_axes(fig)
    assert [a.get_title() for a in panels] == ["IBVS", "2\u00bdD"]
    ib, d25 = panels
    # One line per depth mode, in the depth mode's fixed colour.
    lines = [l for l in ib.get_lines() if l.get_marker() in ("None", None, "")]
    assert sorted(l.get_color() for l in lines) == sorted(
        [style.depth_style("true_depth")["color"], style.depth_style("goal_depth")["color"]])
    # All failed at 180 and 210 deg, for both depth modes: red crosses.
    crosses = marker_lines(ib, "X")
    assert sorted(x for l in crosses for x in l.get_xdata()) == [180, 180, 210, 210]
    # Some failed at 150 deg (sigma 0.8): open markers, one per depth mode.
    opened = [l for l in ib.get_lines() if l.get_markerfacecolor() == "white"
              and len(l.get_xdata())]
    assert sorted(x for l in opened for x in l.get_xdata()) == [150, 150]
    assert not marker_lines(d25, "X")
    close(fig)
    # At sigma 0 nothing at 150 deg fails (trial 0 times out only when sigma >= 0.4).
    fig = figures.depth_lines(cells, "optical_axis_rotation", "final_error_px", sigma=0.0)
    ib = figures.panel_axes(fig)[0]
    assert not [l for l in ib.get_lines() if l.get_markerfacecolor() == "white"
                and len(l.get_xdata())]
    close(fig)


def test_success_figures_and_overview(syn):
    _, cells = syn
    fig = figures.success_map(cells, "optical_axis_rotation", "true_depth")
    assert len(figures.panel_axes(fig)) == 2
    z = figures.panel_axes(fig)[0].collections[0].get_array().reshape(5, 7)
    assert z[4, 4] == pytest.approx(2 / 3) and z[0, 4] == 1.0 and z[2, 6] == 0.0
    close(fig)
    fig = figures.success_overview(cells, "optical_axis_rotation")
    panels = figures.panel_axes(fig)
    # Small multiples: a panel per controller, titled in its colour, a line per depth mode.
    assert [a.get_label() for a in panels] == ["panel:ibvs", "panel:2.5d"]
    assert [a.title.get_color() for a in panels] == [style.controller_color("ibvs"),
                                                    style.controller_color("2.5d")]
    ib = [l for l in panels[0].get_lines()
          if l.get_color() == style.depth_style("true_depth")["color"]][0]
    # Pooled over sigma: at 150 deg 3 of 15 ibvs episodes failed.
    y = dict(zip(ib.get_xdata(), ib.get_ydata()))
    assert y[150] == pytest.approx(12 / 15) and y[180] == 0.0 and y[30] == 1.0
    # Both panels share one y axis.
    assert len({a.get_ylim() for a in panels}) == 1
    close(fig)


def _steady_bands(ax):
    from matplotlib.collections import PolyCollection
    return [c for c in ax.collections if isinstance(c, PolyCollection)
            and c.get_hatch() == style.STEADY_HATCH]


def test_steady_is_drawn_apart_from_converged(syn):
    """synthetic.py: successes at sigma >= 0.5 are steady, below converged. The overview and
    the success lines hatch the steady share (its own legend entry); the success map dots its
    cells; a run without steady episodes has neither."""
    _, cells = syn
    fig = figures.success_overview(cells, "optical_axis_rotation")
    (band, *_) = _steady_bands(figures.panel_axes(fig)[1])   # 2.5D
    # 2 of the 5 noise levels (0.6, 0.8) are steady: the band spans 0.6 .. 1.0 at 30 deg.
    ys = band.get_paths()[0].vertices[:, 1]
    assert min(ys) == pytest.approx(0.6) and max(ys) == pytest.approx(1.0)
    assert any("steady" in t.get_text() for t in fig.legends[0].get_texts())
    close(fig)
    fig = figures.success_map(cells, "optical_axis_rotation", "true_depth")
    dotted = [c for c in figures.panel_axes(fig)[1].collections
              if getattr(c, "get_hatch", lambda: None)() == style.STEADY_HATCH]
    assert len(dotted) == 1 and len(dotted[0].get_paths()) == 7 * 2   # 7 magnitudes x 0.6, 0.8
    close(fig)
    calm = cells[cells["sigma_px"] < 0.5]
    fig = figures.success_overview(calm, "optical_axis_rotation")
    assert not any(_steady_bands(a) for a in figures.panel_axes(fig))
    assert not any("steady" in t.get_text() for t in fig.legends[0].get_texts())
    close(fig)


def test_depth_line_panels_share_their_y_axis(syn):
    """The remaining error spans decades for IBVS (failures at 80 px) and not for 2.5D: every
    panel gets the same scale and range, not one chosen per panel."""
    _, cells = syn
    for metric in ("final_error_px", "iterations", "success_rate"):
        fig = figures.depth_lines(cells, "optical_axis_rotation", metric, 0.0)
        panels = figures.panel_axes(fig)
        assert len({a.get_yscale() for a in panels}) == 1, metric
        assert len({tuple(np.round(a.get_ylim(), 12)) for a in panels}) == 1, metric
        close(fig)


def test_controllers_choose_and_order_panels(syn):
    _, cells = syn
    fig = figures.depth_lines(cells, "optical_axis_rotation", "final_error_px", 0.0,
                              controllers=["2.5d", "ibvs"])
    assert [a.get_label() for a in figures.panel_axes(fig)] == ["panel:2.5d", "panel:ibvs"]
    close(fig)
    with pytest.raises(ValueError, match=r"no controller 'kd'.*there are: ibvs, 2\.5d"):
        figures.success_overview(cells, "optical_axis_rotation", controllers=["kd"])


def test_thirteen_laws_get_thirteen_colours_and_the_five_keep_theirs():
    laws = ["ibvs", "hvs", "2.5d", "kd", "pcsh", "2.5d_refined", "kd_refined", "corke_ibvs",
            "lm_ibvs", "ibvs_desired", "ibvs_mean", "hvs_refined", "my_law"]
    run = style.RunStyle(laws)
    assert len({run.color(c) for c in laws}) == 13
    assert [run.color(c) for c in laws[:5]] == [style.CONTROLLER_COLOR[c] for c in laws[:5]]
    assert len(style.PALETTE) >= 13 and len(set(style.PALETTE)) == len(style.PALETTE)
    # A spec's own names and colours win; variant names are shown as given.
    run = style.RunStyle(laws, display_names={"my_law": "Mine"}, colors={"kd_refined": "#123456"})
    assert run.name("my_law") == "Mine" and run.name("2.5d_refined") == "2.5d_refined"
    assert run.color("kd_refined") == "#123456"
    assert len({run.color(c) for c in laws}) == 13


def test_panel_count_scales_with_controllers(tmp_path):
    folder = synthetic.write_results(str(tmp_path / "five"),
                                     controllers=("ibvs", "hvs", "2.5d", "kd", "pcsh"),
                                     magnitudes=(30, 90, 150), sigmas=(0.0, 0.5), depths=("true_depth",),
                                     trials=1, record=())
    res = contract.load_results(folder)
    cells = grids.aggregate(res.episodes)
    for fig in (figures.noise_map(cells, "optical_axis_rotation", "iterations", "true_depth"),
                figures.success_map(cells, "optical_axis_rotation", "true_depth")):
        panels = figures.panel_axes(fig)
        assert [a.get_title() for a in panels] == ["IBVS", "HVS", "2\u00bdD", "KD", "PC&SH"]
        assert [a.title.get_color() for a in panels] == [
            style.controller_color(c) for c in ("ibvs", "hvs", "2.5d", "kd", "pcsh")]
        close(fig)


def test_trajectory_figures(syn, tmp_path):
    res, _ = syn
    refs = {r.controller: r for r in res.trajectories}
    assert set(refs) == {"ibvs", "2.5d"}
    ref = refs["ibvs"]
    traj = contract.load_trajectory(ref)
    fig = figures.trajectory_figure(traj, ref, contract.episode_row(res, ref))
    panels = figures.panel_axes(fig)
    assert [a.get_label() for a in panels] == ["panel:image", "panel:path", "panel:error",
                                               "panel:v", "panel:w"]
    for a in panels:
        assert a.has_data(), a.get_label()   # every panel draws something
    img = panels[0]
    assert img.yaxis_inverted()   # image convention, v down
    # Start markers at the first measured features, goal stars at the goal features.
    starts = [l for l in img.get_lines() if l.get_marker() == "o" and len(l.get_xdata()) == 1]
    assert sorted((float(l.get_xdata()[0]), float(l.get_ydata()[0])) for l in starts) == sorted(
        (traj[f"u{i}"].iloc[0], traj[f"v{i}"].iloc[0]) for i in range(4))
    goals = [l for l in img.get_lines() if l.get_marker() == "*" and len(l.get_xdata()) == 1]
    assert len(goals) == 4
    assert "converged" in fig._suptitle.get_text()
    close(fig)
    items = [(refs[c], contract.load_trajectory(refs[c]), None) for c in ("ibvs", "2.5d")]
    fig = figures.comparison_figure(items)
    panels = figures.panel_axes(fig)
    assert len(panels) == 10
    # The two 3-D panels share one cube, so their paths compare by length.
    cubes = [(a.get_xlim3d(), a.get_ylim3d(), a.get_zlim3d()) for a in panels
             if a.get_label().endswith(":path")]
    assert len(cubes) == 2 and cubes[0] == cubes[1]
    close(fig)


def test_arm_trajectory_has_joint_panel(tmp_path):
    folder = synthetic.write_results(str(tmp_path / "arm"), controllers=("ibvs",),
                                     magnitudes=(30, 60), sigmas=(0.0,), depths=("true_depth",),
                                     trials=1, record=((30, "true_depth", 0.0, 0),), joints=True)
    res = contract.load_results(folder)
    (ref,) = res.trajectories
    fig = figures.trajectory_figure(contract.load_trajectory(ref), ref)
    assert [a.get_label() for a in figures.panel_axes(fig)][-1] == "panel:q"
    assert len(figures.panel_axes(fig)) == 6
    close(fig)


# ---- which figures for which grid ---------------------------------------------------------

@pytest.mark.parametrize("mags,sigmas,depths,kinds", [
    ((30, 60), (0.0, 0.4), ("true_depth",), ["noise"]),                     # noise grid only
    ((30, 60), (0.0,), ("true_depth", "goal_depth", "initial_depth"), ["depth"]),      # depth grid only
    ((30, 60), (0.0, 0.4), ("true_depth", "goal_depth"), ["noise", "noise", "depth", "depth"]),   # both
    ((30, 60), (0.0,), ("true_depth",), ["depth"]),                          # magnitude only
    ((90,), (0.0, 0.4, 0.8), ("true_depth", "goal_depth"), ["sigma"]),             # noise at one magnitude
    ((90,), (0.0,), ("true_depth",), ["depth"]),                             # a single cell
])
def test_plan_by_grid(tmp_path, mags, sigmas, depths, kinds):
    folder = synthetic.write_results(str(tmp_path / "g"), controllers=("ibvs",), magnitudes=mags,
                                     sigmas=sigmas, depths=depths, trials=1, record=())
    plans = grids.plan(contract.load_results(folder).episodes)
    assert [p.kind for p in plans] == kinds
    if len(mags) == 1:
        # The paths the other tests do not draw: lines vs sigma, and a single cell.
        assert main([folder, "--quiet", "--all", "--dpi", "50"]) == 0
        assert len(os.listdir(os.path.join(folder, "figures"))) == 1 + 6
        # The default set: the overview, remaining error and success rate.
        shutil.rmtree(os.path.join(folder, "figures"))
        assert main([folder, "--quiet", "--dpi", "50"]) == 0
        assert sorted(os.listdir(os.path.join(folder, "figures"))) == sorted(
            [f"{n}_{figures_tag(mags, sigmas)}.png" for n in ("final_error_px", "success")]
            + ["success_overview.png"])


def figures_tag(mags, sigmas):
    return (f"sigma_mag{grids.fmt_num(mags[0])}" if len(sigmas) > 1
            else f"depth_sigma{grids.fmt_num(sigmas[0])}")


def test_depth_modes_and_controllers_have_fixed_distinct_styles():
    cols = [style.controller_color(c) for c in ("ibvs", "hvs", "2.5d", "kd", "pcsh")]
    assert len(set(cols)) == 5
    ds = [style.depth_style(d) for d in ("true_depth", "goal_depth", "initial_depth")]
    assert len({d["color"] for d in ds}) == 3 and len({d["marker"] for d in ds}) == 3
    # Unknown names: the colour the name hashes to when no other law of the run holds it.
    assert style.RunStyle(["my_ctrl"]).color("my_ctrl") == style.RunStyle(
        ["my_ctrl", "ibvs"]).color("my_ctrl")
    assert style.order_controllers({"pcsh", "zz", "ibvs", "aa"}) == ["ibvs", "pcsh", "aa", "zz"]


def test_colour_scales():
    from matplotlib.colors import LogNorm
    # Converged cells near 1 px, failed ones at thousands: logarithmic.
    n = figures._norm(np.array([0.8, 0.9, 2900.0]))
    assert isinstance(n, LogNorm) and (n.vmin, n.vmax) == (0.8, 2900.0)
    # No translation up to rounding (1e-16 m) next to real values: not a 15-decade log scale.
    n = figures._norm(np.array([1e-16, 3e-17, 0.02, 0.05]))
    assert not isinstance(n, LogNorm) and n.vmin == 0.0
    # Exactly zero everywhere: a plain [0, 1] scale.
    n = figures._norm(np.zeros(4))
    assert (n.vmin, n.vmax) == (0, 1)
    # Scatter of 0.7 % around 0.84 px is not stretched over the whole colour bar.
    n = figures._norm(np.array([0.836, 0.842]))
    assert n.vmax - n.vmin == pytest.approx(0.0842)


def test_trajectory_name_parsing():
    p = contract.parse_trajectory_name(
        "x/2.5d_optical_axis_translation_-0.5_initial_depth_0.2_3.csv",
        {"2.5d", "ibvs"}, {"optical_axis_translation"})
    assert (p.controller, p.task, p.magnitude, p.depth, p.sigma_px, p.trial) == (
        "2.5d", "optical_axis_translation", -0.5, "initial_depth", 0.2, 3)
    with pytest.raises(contract.ContractError):
        contract.parse_trajectory_name("x/garbage.csv", {"ibvs"}, {"pose"})


# ---- bad input: exit code 2, one clear message --------------------------------------------

def test_not_a_results_folder(tmp_path):
    r = run_vsplot(str(tmp_path))
    assert r.returncode == 2
    assert "not a results folder (no manifest.json)" in r.stderr
    r = run_vsplot(str(tmp_path / "missing"))
    assert r.returncode == 2 and "no such folder" in r.stderr
    (tmp_path / "manifest.json").write_text("{}")
    r = run_vsplot(str(tmp_path))
    assert r.returncode == 2 and "manifest.json: no manifest_version" in r.stderr
    assert "Traceback" not in r.stderr


def test_missing_episodes_csv(fresh_synthetic):
    os.remove(os.path.join(fresh_synthetic, "episodes.csv"))
    r = run_vsplot(fresh_synthetic)
    assert r.returncode == 2 and "no episodes.csv" in r.stderr


def test_missing_column(fresh_synthetic):
    path = os.path.join(fresh_synthetic, "episodes.csv")
    pd.read_csv(path).drop(columns=["max_camera_rotation_deg"]).to_csv(path, index=False)
    r = run_vsplot(fresh_synthetic)
    assert r.returncode == 2
    assert "episodes.csv: missing required column(s): max_camera_rotation_deg" in r.stderr
    assert "Traceback" not in r.stderr
    assert not os.path.exists(os.path.join(fresh_synthetic, "figures"))


def test_bad_values(fresh_synthetic):
    path = os.path.join(fresh_synthetic, "episodes.csv")
    e = pd.read_csv(path)
    e.loc[3, "outcome"] = "exploded"
    e.to_csv(path, index=False)
    r = run_vsplot(fresh_synthetic)
    assert r.returncode == 2 and "unknown outcome(s) exploded" in r.stderr
    e.loc[3, "outcome"] = "converged"
    e["iterations"] = e["iterations"].astype(object)
    e.loc[5, "iterations"] = "many"
    e.to_csv(path, index=False)
    r = run_vsplot(fresh_synthetic)
    assert r.returncode == 2 and "column 'iterations' must be numeric" in r.stderr


def test_bad_trajectory_and_summary(fresh_synthetic):
    tdir = os.path.join(fresh_synthetic, "trajectories")
    fn = sorted(os.listdir(tdir))[0]
    pd.read_csv(os.path.join(tdir, fn)).drop(columns=["wz"]).to_csv(os.path.join(tdir, fn),
                                                                    index=False)
    r = run_vsplot(fresh_synthetic)
    assert r.returncode == 2 and f"{fn}: missing required column(s): wz" in r.stderr
    assert not os.path.exists(os.path.join(fresh_synthetic, "figures"))   # refused up front
    os.remove(os.path.join(tdir, fn))
    spath = os.path.join(fresh_synthetic, "summary.csv")
    pd.read_csv(spath).drop(columns=["n_numerical"]).to_csv(spath, index=False)
    r = run_vsplot(fresh_synthetic)
    assert r.returncode == 2 and "summary.csv: missing required column(s): n_numerical" in r.stderr


def test_usage_error_is_exit_2():
    r = run_vsplot()
    assert r.returncode == 2 and "usage" in r.stderr
    r = run_vsplot("x", "--format", "jpg")
    assert r.returncode == 2


# ---- a real run ---------------------------------------------------------------------------

def test_vsrun_results(vsrun_dir, tmp_path):
    res = contract.load_results(vsrun_dir)
    e = res.episodes
    ctrls = style.order_controllers(set(e["controller"]))
    # The grid of the test spec: 3 magnitudes x 2 depth modes x 2 sigma x 2 trials.
    assert len(e) == len(ctrls) * 3 * 2 * 2 * 2 == res.manifest["episodes"]
    assert_cells_match_summary(grids.aggregate(e), res.summary)
    plans = grids.plan(e)
    assert [p.kind for p in plans] == ["noise", "noise", "depth", "depth"]

    r = run_vsplot(vsrun_dir, "--quiet")
    assert r.returncode == 0, r.stderr
    figdir = os.path.join(vsrun_dir, "figures")
    names = sorted(os.listdir(figdir))
    # The default set for this grid (docs/FIGURES.md).
    expected = ["success_overview.png"]
    expected += ["final_error_px_noise_true_depth.png", "success_noise_true_depth.png",
                 "success_noise_goal_depth.png"]
    expected += ["final_error_px_depth_sigma0.png", "success_depth_sigma0.png",
                 "fig1_optical_axis_rotation_90_true_depth_0_0.png"]
    gifs = [n for n in names if n.endswith(".gif")]
    assert len(gifs) == 1 and gifs[0].startswith("animation_")
    assert names == sorted(expected + gifs)
    assert len(res.trajectories) == len(ctrls)   # the record entry matches every controller
    for fn in names:
        if fn.endswith(".png"):
            assert_valid_png(os.path.join(figdir, fn))
    cells = grids.aggregate(e)
    for m in style.METRIC_NAMES:
        fig = figures.noise_map(cells, "optical_axis_rotation", m, "true_depth")
        assert len(figures.panel_axes(fig)) == len(ctrls)
        close(fig)
        fig = figures.depth_lines(cells, "optical_axis_rotation", m, sigma=0.0)
        assert len(figures.panel_axes(fig)) == len(ctrls)
        close(fig)
    for ref in res.trajectories:
        traj = contract.load_trajectory(ref)
        row = contract.episode_row(res, ref)
        assert row is not None
        assert len(traj) >= 1
        # The trajectory ends where the episode row says it does (same episode).
        assert traj["mean_error_px"].iloc[-1] == pytest.approx(row["final_error_px"], rel=1e-6,
                                                                abs=1e-9) or \
            len(traj) in (int(row["iterations"]), int(row["iterations"]) + 1)
        fig = figures.trajectory_figure(traj, ref, row, contract.scene(res))
        assert len(figures.panel_axes(fig)) == 5
        close(fig)
    readme = open(os.path.join(vsrun_dir, "README.md"), encoding="utf-8").read()
    assert f"| episodes | {len(e)} |" in readme
    assert "| controllers | " + ", ".join(style.controller_name(c) for c in ctrls) in readme


def test_default_jobs_draw_in_parallel_only_on_idle_cpus():
    from vsplot_lib.main import default_jobs, idle_cpus
    assert default_jobs(cpus=2, idle=1.0) == 2     # an idle 2-CPU machine (vsplot on one)
    assert default_jobs(cpus=2, idle=0.8) == 2
    assert default_jobs(cpus=2, idle=0.5) == 1
    assert default_jobs(cpus=2, idle=0.0) == 1     # a busy machine: one process
    assert default_jobs(cpus=16, idle=15.0) == 4   # at most 4
    assert default_jobs(cpus=1, idle=1.0) == 1     # at most the CPUs it may use
    assert 0.0 <= idle_cpus() <= os.cpu_count()
    assert 1 <= default_jobs() <= 4


def test_idle_cpu_window_starts_before_the_heavy_imports():
    # The idle-CPU sample must span matplotlib's and pandas' imports (half a second), or the
    # window is too short and default_jobs() falls back to a load average that still counts the
    # sweep vsrun has just run (one drawing process on an idle machine).
    import subprocess
    import sys
    cli = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "cli")
    src = open(os.path.join(cli, "vsplot"), encoding="utf-8").read()
    assert src.index("import vsplot_lib.cpu") < src.index("import matplotlib")
    probe = ("import sys; sys.path.insert(0, sys.argv[1]); import vsplot_lib.cpu; "
             "heavy = [m for m in ('matplotlib', 'pandas', 'numpy') if m in sys.modules]; "
             "sys.exit(1 if heavy or vsplot_lib.cpu._AT_START is None else 0)")
    assert subprocess.run([sys.executable, "-c", probe, cli]).returncode == 0


def test_random_poses_are_drawn_against_rotation_and_translation(tmp_path):
    """A random-pose run (task random_pose, magnitude = the pose's index) with poses.csv: its
    figures place each pose at its initial rotation angle and translation distance, not at its
    index, and the noise-grid and depth-line kinds over the index are not drawn."""
    folder = synthetic.write_results(str(tmp_path / "rp"), controllers=("ibvs",),
                                     task="random_pose", magnitudes=(0, 1, 2), sigmas=(0.0, 0.5),
                                     depths=("true_depth",), trials=1, record=())
    with open(os.path.join(folder, "poses.csv"), "w") as f:
        f.write("magnitude,tx_m,ty_m,tz_m,theta_ux_deg,theta_uy_deg,theta_uz_deg,redraws\n"
                "0,0.3,0,0.4,0,0,10,0\n1,0,0.1,0,30,40,0,1\n2,0,0,0.2,0,0,-20,0\n")
    res = contract.load_results(folder)
    cells = grids.aggregate(res.episodes)
    fig = figures.pose_map(cells, res.poses, "random_pose", 0.0)
    (ax,) = figures.panel_axes(fig)
    xy = sorted(map(tuple, np.round(ax.collections[0].get_offsets(), 9)))
    assert xy == [(10.0, 0.5), (20.0, 0.2), (50.0, 0.1)]
    assert ax.get_xlabel() == "Initial rotation angle (deg)"
    close(fig)
    from vsplot_lib.main import plan_jobs
    stems = [j.stem for _, items in plan_jobs(res, cells) for j in items]
    assert "success_poses_sigma0" in stems and "final_error_px_poses_sigma0.5" in stems
    assert not [s for s in stems if "_noise_" in s or "_depth_sigma" in s or "overview" in s]


def test_controllers_option_and_progress_lines(fresh_synthetic):
    r = run_vsplot(fresh_synthetic, "--controllers", "ibvs,kd", "--no-readme")
    assert r.returncode == 2 and "no controller 'kd'" in r.stderr and "ibvs, 2.5d" in r.stderr
    assert "Traceback" not in r.stderr
    r = run_vsplot(fresh_synthetic, "--controllers", "2.5d", "--no-readme", "--no-trajectories")
    assert r.returncode == 0, r.stderr
    lines = r.stderr.strip().splitlines()
    assert lines and all(l.startswith("vsplot: [") for l in lines)
    n = int(lines[0].split("/")[1].split("]")[0])
    assert len(lines) == n and lines[-1].startswith(f"vsplot: [{n}/{n}] ")
    fig = os.path.join(fresh_synthetic, "figures", "success_overview.png")
    assert os.path.isfile(fig)
    r = run_vsplot(fresh_synthetic, "--no-readme", "--no-trajectories", "--quiet")
    assert r.returncode == 0 and r.stderr == "" and r.stdout == ""
