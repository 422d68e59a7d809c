"""Figure builders. Each returns a matplotlib Figure (the caller saves and closes it); the axes
that are panels carry the label "panel:<name>" so tests can count them (colour bars and legends
are not panels): see panel_axes().

Kinds (paper, section 4): noise maps over magnitude x sigma, one panel per controller (Figs.
6-18); lines per depth mode vs magnitude, one panel per controller (Figs. 19-40); success-rate
companions of both; Fig.-1-style episode figures (image-plane feature trajectories, feature
error and camera twist vs iteration).
"""

import math
import re
import textwrap
from dataclasses import dataclass

import matplotlib
from matplotlib.collections import PatchCollection
from matplotlib.colors import LogNorm, Normalize
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle
from matplotlib.ticker import MaxNLocator
from mpl_toolkits.mplot3d.art3d import Poly3DCollection
import numpy as np

from . import grids, style
from .contract import point_count

PANEL_W, PANEL_H = 3.3, 2.6   # inches per panel
MIN_W = 6.4                   # inches, smallest figure width


def panel_axes(fig):
    return [a for a in fig.axes if str(a.get_label()).startswith("panel:")]


def _grid_shape(n, max_cols=3):
    cols = min(n, max_cols)
    return int(math.ceil(n / cols)), cols


def _panel_grid(n, extra_h=0.0, panel_w=PANEL_W, panel_h=PANEL_H, max_cols=3):
    rows, cols = _grid_shape(n, max_cols)
    # At least MIN_W wide, so that one-controller runs keep a readable title and legend.
    fig = Figure(figsize=(max(panel_w * cols, MIN_W), panel_h * rows + extra_h),
                 layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    for a in axes[n:]:
        a.remove()
    return fig, list(axes[:n])


def _legend_cols(fig, n, entry_in=2.1):
    """Legend columns that fit the figure's width (about entry_in inches per entry)."""
    return max(1, min(n, int(fig.get_figwidth() // entry_in)))


def _edges(centres):
    """Cell edges for pcolormesh from (possibly non-uniform) sorted cell centres."""
    c = np.asarray(centres, float)
    if len(c) == 1:
        h = 0.5 if c[0] == 0 else abs(c[0]) * 0.05
        return np.array([c[0] - h, c[0] + h])
    mid = (c[:-1] + c[1:]) / 2
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])


def _norm(values):
    """Linear colour scale, or logarithmic when positive values span more than two decades
    (failed runs reach thousands of pixels while converged ones stay below one)."""
    v = values[np.isfinite(values)]
    if v.size == 0:
        return Normalize(0, 1)
    lo, hi = float(v.min()), float(v.max())
    if hi <= 1e-9:
        return Normalize(0, 1)   # zero up to rounding everywhere
    if lo >= 0:
        # Rounding-level values (1e-16 m of translation when there is none) count as zero:
        # they must not stretch a log scale over 15 decades.
        pos = v[v > 1e-9 * hi]
        if hi / float(pos.min()) > 1e2:
            return LogNorm(float(pos.min()), hi, clip=True)
        if lo <= 1e-9 * hi:
            lo = 0.0
    # A colour range narrower than 10 % of the values would paint trial-to-trial scatter as
    # structure: widen it about its centre (never below zero for these non-negative metrics).
    span = max(hi - lo, 0.1 * max(abs(hi), abs(lo)), 1e-9)
    if span > hi - lo:
        mid = (hi + lo) / 2
        lo2 = mid - span / 2
        if lo >= 0 > lo2:
            lo2 = 0.0
        return Normalize(lo2, lo2 + span)
    return Normalize(lo, hi)


def _pack(phrases, width):
    lines, cur = [], ""
    for ph in phrases:
        if cur and len(cur) + len(ph) > width:
            lines.append(cur.rstrip())
            cur = ph.lstrip()
        else:
            cur += ph
    lines.append(cur.rstrip())
    return [w for line in lines for w in (textwrap.wrap(line, width) or [""])]


def wrap_phrases(text, width):
    """Lines of at most `width` characters, broken between phrases (after ", ", ": " or before
    " \u2014 ") rather than inside one, so that "trial 0" or "\u03c3 = 0 px" never splits, and
    as even in length as the fewest lines allow; a phrase longer than a line is wrapped by
    words."""
    phrases = re.split(r"(?<=, )|(?<=: )|(?= \u2014 )", text)
    fewest = len(_pack(phrases, width))
    for w in range(-(-len(text) // fewest), width):
        lines = _pack(phrases, w)
        if len(lines) <= fewest:
            return lines
    return _pack(phrases, width)


def _suptitle(fig, text, **kw):
    """Figure title wrapped to the figure's width (about 12.5 characters per inch at 10 pt)."""
    width = max(int(fig.get_figwidth() * 12.5), 30)
    fig.suptitle("\n".join(wrap_phrases(text, width)), **kw)


def _title(ax, controller):
    ax.set_title(style.controller_name(controller), color=style.controller_color(controller),
                 fontweight="bold")
    ax.set_label(f"panel:{controller}")


def _grid_values(results_cells, controller, task, value, depth, mags, sigmas):
    c = grids.cell_table(results_cells, controller, task, depth=depth)
    p = c.pivot_table(values=value, index="sigma_px", columns="magnitude", aggfunc="first",
                      dropna=False)
    p = p.reindex(index=sigmas, columns=mags)
    return p.to_numpy(float)


def _map_axes(ax, task, xe, ye, sigmas):
    ax.set_xlim(xe[0], xe[-1])
    ax.set_ylim(ye[0], ye[-1])
    if len(sigmas) <= 12:
        # Ticks on the noise levels that were run: the cells are those levels, not a range.
        ax.set_yticks(sigmas, [grids.fmt_num(v) for v in sigmas])
    ax.set_xlabel(style.task_axis(task))
    ax.set_ylabel(style.SIGMA_LABEL)


def _failure_overlay(ax, xe, ye, sr):
    """Hatch every cell with success rate < 1: '////' when some episodes failed, 'xxxx' over a
    white veil when all failed, so failures read as failures and not just as large values."""
    partial, failed = [], []
    for i in range(sr.shape[0]):
        for j in range(sr.shape[1]):
            r = sr[i, j]
            if not np.isfinite(r) or r >= 1.0:
                continue
            rect = Rectangle((xe[j], ye[i]), xe[j + 1] - xe[j], ye[i + 1] - ye[i])
            (failed if r <= 0.0 else partial).append(rect)
    if partial:
        # A light veil keeps the black hatch visible on dark colours.
        ax.add_collection(PatchCollection(partial, facecolor=(1, 1, 1, 0.2), edgecolor="#000000",
                                          hatch=style.PARTIAL_HATCH, linewidth=0))
    if failed:
        ax.add_collection(PatchCollection(failed, facecolor=(1, 1, 1, 0.45),
                                          edgecolor="#000000", hatch=style.FAILED_HATCH,
                                          linewidth=0.0))


def _steady_cells(ax, xe, ye, steady):
    """Dot every cell where some of the successes are steady (the error stalled above the
    threshold): a success map otherwise paints them green like converged ones."""
    cells = [Rectangle((xe[j], ye[i]), xe[j + 1] - xe[j], ye[i + 1] - ye[i])
             for i in range(steady.shape[0]) for j in range(steady.shape[1])
             if np.isfinite(steady[i, j]) and steady[i, j] > 0]
    if cells:
        ax.add_collection(PatchCollection(cells, facecolor="none", edgecolor="#000000",
                                          hatch=style.STEADY_HATCH, linewidth=0.0))
    return bool(cells)


def _failure_legend_handles(partial, failed, grey):
    h = []
    if partial:
        h.append(Patch(facecolor=(1, 1, 1, 0.2), edgecolor="#000000", hatch=style.PARTIAL_HATCH,
                       label="some episodes failed"))
    if failed:
        h.append(Patch(facecolor=(1, 1, 1, 0.45), edgecolor="#000000", hatch=style.FAILED_HATCH,
                       label="all episodes failed"))
    if grey:
        h.append(Patch(facecolor="#D9D9D9", edgecolor="#808080", label="no successful episode"))
    return h


def noise_map(cells, task, metric, depth, mean="all", controllers=None, scale="shared"):
    """Metric over magnitude x sigma, one panel per controller (Figs. 6-18). scale="shared":
    one colour scale (and one colour bar) for every panel, so that controllers compare by
    colour; "panel": each panel its own scale, as each panel of the paper has its own z axis.
    Log or linear is chosen by _norm over the values the scale covers."""
    c = cells[(cells["task"] == task) & (cells["depth"] == depth)]
    controllers = style.choose_controllers(set(c["controller"]), controllers)
    mags = sorted(set(c["magnitude"]))
    sigmas = sorted(set(c["sigma_px"]))
    xe, ye = _edges(mags), _edges(sigmas)
    fig, axes = _panel_grid(len(controllers), extra_h=0.5)
    value = f"mean_{mean}_{metric}"
    zs = {ctrl: _grid_values(cells, ctrl, task, value, depth, mags, sigmas) for ctrl in controllers}
    shared = _norm(np.concatenate([z.ravel() for z in zs.values()])) if scale == "shared" else None
    any_part = any_fail = False
    mesh = None
    for ax, ctrl in zip(axes, controllers):
        z = zs[ctrl]
        sr = _grid_values(cells, ctrl, task, "success_rate", depth, mags, sigmas)
        r = np.nan_to_num(sr, nan=1.0)
        any_part |= bool(np.any((r > 0) & (r < 1)))
        any_fail |= bool(np.any(r <= 0))
        ax.set_facecolor("#D9D9D9")   # cells without a value (mean over successes, none)
        mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(z), cmap=style.METRIC_CMAP,
                             norm=shared if shared is not None else _norm(z), shading="flat",
                             rasterized=True)
        _failure_overlay(ax, xe, ye, sr)
        if shared is None:
            cb = fig.colorbar(mesh, ax=ax, pad=0.02, fraction=0.06)
            cb.set_label(style.METRIC_LABEL[metric])
            cb.ax.tick_params(labelsize=7)
        _map_axes(ax, task, xe, ye, sigmas)
        _title(ax, ctrl)
    if shared is not None and mesh is not None:
        cb = fig.colorbar(mesh, ax=axes, pad=0.02, fraction=0.04)
        cb.set_label(style.METRIC_LABEL[metric] + (" (log scale)" if isinstance(shared, LogNorm)
                                                   else ""))
    which = "" if mean == "all" else " (successful episodes only)"
    _suptitle(fig, f"{style.METRIC_TEXT[metric].capitalize()}: {style.task_title(task)} "
                 f"\u00d7 noise, {style.depth_name(depth)}{which}")
    handles = _failure_legend_handles(any_part, any_fail, any_fail and mean == "success")
    if handles:
        fig.legend(handles=handles, loc="outside lower center",
                   ncols=_legend_cols(fig, len(handles)), frameon=False)
    return fig


def success_map(cells, task, depth, controllers=None):
    """Success rate over magnitude x sigma, one panel per controller."""
    c = cells[(cells["task"] == task) & (cells["depth"] == depth)]
    controllers = style.choose_controllers(set(c["controller"]), controllers)
    mags = sorted(set(c["magnitude"]))
    sigmas = sorted(set(c["sigma_px"]))
    xe, ye = _edges(mags), _edges(sigmas)
    fig, axes = _panel_grid(len(controllers), extra_h=0.45)
    mesh = None
    any_steady = False
    for ax, ctrl in zip(axes, controllers):
        sr = _grid_values(cells, ctrl, task, "success_rate", depth, mags, sigmas)
        ax.set_facecolor("#D9D9D9")
        mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(sr), cmap=style.SUCCESS_CMAP,
                             vmin=0.0, vmax=1.0, shading="flat", rasterized=True)
        steady = _grid_values(cells, ctrl, task, "steady_rate", depth, mags, sigmas)
        any_steady |= _steady_cells(ax, xe, ye, steady)
        _map_axes(ax, task, xe, ye, sigmas)
        _title(ax, ctrl)
    cb = fig.colorbar(mesh, ax=axes, pad=0.02, fraction=0.04)
    cb.set_label(style.SUCCESS_LABEL + " (converged or steady)")
    if any_steady:
        fig.legend(handles=[Patch(facecolor="none", edgecolor="#000000",
                                  hatch=style.STEADY_HATCH, linewidth=0.0,
                                  label="some successes steady (error not zeroed)")],
                   loc="outside lower center", frameon=False)
    _suptitle(fig, f"Success rate: {style.task_title(task)} \u00d7 noise, "
                 f"{style.depth_name(depth)}")
    return fig


def y_axis_of(values, zero_top=1.0):
    """One y axis for every panel of a line figure, so that the controllers compare: (scale,
    (bottom, top)). Log when the positive values span more than two decades; otherwise linear
    from zero (the metrics are non-negative, and a zoomed axis would magnify scatter). Values
    all zero up to rounding (HVS, KD and PC&SH do not translate during a pure optical-axis
    rotation) get [0, zero_top] instead of a 1e-17 scale."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if not v.size:
        return "linear", (0.0, zero_top)
    hi = float(v.max())
    if hi <= 1e-9 * max(zero_top, 1.0):
        return "linear", (0.0, zero_top)
    pos = v[v > 1e-9 * hi]   # as in _norm: rounding-level values count as zero
    if v.min() >= 0 and hi / float(pos.min()) > 1e2:
        return "log", (float(pos.min()) / 1.5, hi * 1.5)
    if v.min() >= 0:
        return "linear", (0.0, hi * 1.05)
    span = hi - float(v.min())
    return "linear", (float(v.min()) - 0.05 * span, hi + 0.05 * span)


def _share_y(axes, scale, limits):
    for ax in axes:
        ax.set_yscale(scale)
        ax.set_ylim(*limits)
    for ax in axes[1:]:
        ax.sharey(axes[0])


def _steady_band(ax, x, converged, success, color):
    """The successes that are steady (the error stalled above the threshold, not zeroed): the
    band between the converged rate and the success rate, hatched in a light shade."""
    x, lo, hi = (np.asarray(a, float) for a in (x, converged, success))
    if not np.any(hi - lo > 1e-12):
        return False
    ax.fill_between(x, lo, hi, facecolor=matplotlib.colors.to_rgba(color, 0.15),
                    edgecolor=matplotlib.colors.to_rgba(color, 0.7), hatch=style.STEADY_HATCH,
                    linewidth=0.0, step=None, label="steady")
    return True


def _steady_handle():
    return Patch(facecolor=(0.5, 0.5, 0.5, 0.15), edgecolor=(0.3, 0.3, 0.3, 0.7),
                 hatch=style.STEADY_HATCH, linewidth=0.0,
                 label="steady (success, error not zeroed)")


def _line_markers(ax, x, y, sr, st):
    """Markers by cell state: filled = all episodes succeeded, open = some failed, red cross =
    all failed."""
    x, y, sr = np.asarray(x, float), np.asarray(y, float), np.asarray(sr, float)
    ok, part, fail = sr >= 1.0, (sr > 0.0) & (sr < 1.0), sr <= 0.0
    ax.plot(x[ok], y[ok], linestyle="none", marker=st["marker"], color=st["color"],
            markersize=4)
    ax.plot(x[part], y[part], linestyle="none", marker=st["marker"], markerfacecolor="white",
            markeredgecolor=st["color"], markersize=5, markeredgewidth=1.0)
    ax.plot(x[fail], y[fail], linestyle="none", marker="X", markerfacecolor=style.FAILED_MARKER_COLOR,
            markeredgecolor="white", markeredgewidth=0.5, markersize=7, zorder=5)
    return bool(part.any()), bool(fail.any())


def _line_legend(fig, depths, any_part, any_fail, single=False, any_steady=False):
    handles = []
    if not single:
        for d in depths:
            st = style.depth_style(d)
            handles.append(Line2D([], [], color=st["color"], linestyle=st["linestyle"],
                                  marker=st["marker"], label=style.depth_name(d)))
    if any_part:
        handles.append(Line2D([], [], linestyle="none", marker="o", markerfacecolor="white",
                              markeredgecolor="#404040", label="some episodes failed"))
    if any_fail:
        handles.append(Line2D([], [], linestyle="none", marker="X",
                              markerfacecolor=style.FAILED_MARKER_COLOR, markeredgecolor="white",
                              markersize=7, label="all episodes failed"))
    if any_steady:
        handles.append(_steady_handle())
    if handles:
        fig.legend(handles=handles, loc="outside lower center",
                   ncols=_legend_cols(fig, len(handles)), frameon=False)


def depth_lines(cells, task, metric, sigma, mean="all", controllers=None, xaxis="magnitude",
                magnitude=None):
    """Metric vs magnitude, one line per depth mode, one panel per controller (Figs. 19-40).
    With xaxis="sigma": metric vs noise at one magnitude."""
    c = cells[cells["task"] == task]
    if xaxis == "magnitude":
        c = c[np.isclose(c["sigma_px"], sigma)]
    else:
        c = c[np.isclose(c["magnitude"], magnitude)]
    controllers = style.choose_controllers(set(c["controller"]), controllers)
    depths = style.order_depths(set(c["depth"]))
    fig, axes = _panel_grid(len(controllers), extra_h=0.45)
    value = f"mean_{mean}_{metric}" if metric != "success_rate" else "success_rate"
    any_part = any_fail = any_steady = False
    xcol = "magnitude" if xaxis == "magnitude" else "sigma_px"
    for ax, ctrl in zip(axes, controllers):
        for d in depths:
            t = c[(c["controller"] == ctrl) & (c["depth"] == d)].sort_values(xcol)
            if t.empty:
                continue
            st = style.depth_style(d)
            if metric == "success_rate":
                any_steady |= _steady_band(ax, t[xcol], t["converged_rate"], t[value],
                                           st["color"])
            ax.plot(t[xcol], t[value], color=st["color"], linestyle=st["linestyle"],
                    linewidth=1.2)
            p, f = _line_markers(ax, t[xcol], t[value], t["success_rate"], st)
            any_part |= p
            any_fail |= f
        ax.grid(True)
        ax.set_xlabel(style.task_axis(task) if xaxis == "magnitude" else style.SIGMA_LABEL)
        ax.set_ylabel(style.METRIC_LABEL.get(metric, style.SUCCESS_LABEL))
        _title(ax, ctrl)
    # One y axis (kind and range) for every panel: the controllers compare by height.
    shown = c[c["controller"].isin(controllers)][value].to_numpy(float)
    _share_y(axes, *(("linear", (-0.05, 1.05)) if metric == "success_rate"
                     else y_axis_of(shown)))
    what = (style.METRIC_TEXT[metric] if metric != "success_rate" else "success rate")
    if xaxis == "magnitude":
        cond = f"\u03c3 = {grids.fmt_num(sigma)} px"
        vs = style.task_title(task)
    else:
        cond = f"magnitude {grids.fmt_num(magnitude)}"
        vs = "pixel noise"
    which = "" if metric == "success_rate" or mean == "all" else ", successful episodes only"
    _suptitle(fig, f"{what.capitalize()} vs. {vs} with differing depth estimation "
                 f"({cond}{which})")
    _line_legend(fig, depths, any_part, any_fail, any_steady=any_steady)
    return fig


def success_overview(cells, task, controllers=None):
    """Success rate vs magnitude, one panel per controller (small multiples sharing both axes,
    readable with a dozen laws), one line per depth mode, the noise levels of the run pooled;
    the steady part of the successes hatched (_steady_band)."""
    c = cells[cells["task"] == task].copy()
    controllers = style.choose_controllers(set(c["controller"]), controllers)
    depths = style.order_depths(set(c["depth"]))
    cols = 4 if len(controllers) > 6 else 3
    fig, axes = _panel_grid(len(controllers), extra_h=0.45, panel_w=2.6, panel_h=2.0,
                            max_cols=cols)
    for k in ("success", "converged"):
        c[k] = c[f"{k}_rate"] * c["n"]
    any_steady = False
    for ax, ctrl in zip(axes, controllers):
        for d in depths:
            t = c[(c["controller"] == ctrl) & (c["depth"] == d)]
            if t.empty:
                continue
            g = t.groupby("magnitude")[["success", "converged", "n"]].sum()
            st = style.depth_style(d)
            any_steady |= _steady_band(ax, g.index, g["converged"] / g["n"],
                                       g["success"] / g["n"], st["color"])
            ax.plot(g.index, g["success"] / g["n"], color=st["color"],
                    linestyle=st["linestyle"], marker=st["marker"], markersize=3)
        ax.grid(True)
        ax.set_xlabel(style.task_axis(task), fontsize=7)
        ax.set_ylabel(style.SUCCESS_LABEL, fontsize=7)
        _title(ax, ctrl)
    _share_y(axes, "linear", (-0.05, 1.05))
    for ax in axes[1:]:
        ax.sharex(axes[0])
    handles = [Line2D([], [], color=style.depth_style(d)["color"], marker=style.depth_style(d)[
        "marker"], linestyle=style.depth_style(d)["linestyle"], markersize=3,
        label=style.depth_name(d)) for d in depths]
    if any_steady:
        handles.append(_steady_handle())
    fig.legend(handles=handles, loc="outside lower center",
               ncols=_legend_cols(fig, len(handles), entry_in=2.6), frameon=False)
    nsig = len(set(c["sigma_px"]))
    _suptitle(fig, f"Success rate per controller: {style.task_title(task)}"
                 + (f" (all {nsig} noise levels pooled)" if nsig > 1 else ""))
    return fig


def pose_map(cells, poses, task, sigma, metric="success_rate", mean="all", controllers=None):
    """Random or listed poses: each pose at its initial rotation angle (x, deg) and translation
    distance (y, m) from poses.csv, coloured by the success rate (or a metric's mean) over its
    episodes at this noise level (depth modes and trials pooled), a panel per controller; a
    pose where every episode failed is a red cross. The pose's index means nothing."""
    c = cells[(cells["task"] == task) & np.isclose(cells["sigma_px"], sigma)]
    controllers = style.choose_controllers(set(c["controller"]), controllers)
    fig, axes = _panel_grid(len(controllers), extra_h=0.5)
    value = "success_rate" if metric == "success_rate" else f"mean_{mean}_{metric}"
    c = c.assign(_v=c[value] * c["n"], _s=c["success_rate"] * c["n"])
    per = c.groupby(["controller", "magnitude"])[["_v", "_s", "n"]].sum().reset_index()
    per = per.merge(poses, on="magnitude", how="inner")
    per["value"], per["sr"] = per["_v"] / per["n"], per["_s"] / per["n"]
    if metric == "success_rate":
        norm, cmap, label = Normalize(0, 1), style.SUCCESS_CMAP, style.SUCCESS_LABEL
    else:
        norm, cmap, label = _norm(per["value"].to_numpy(float)), style.METRIC_CMAP, \
            style.METRIC_LABEL[metric]
    sc = None
    for ax, ctrl in zip(axes, controllers):
        t = per[per["controller"] == ctrl]
        ok = t[t["sr"] > 0]
        sc = ax.scatter(ok["rotation_deg"], ok["translation_m"], c=ok["value"], cmap=cmap,
                        norm=norm, s=22, edgecolors="#404040", linewidths=0.4)
        bad = t[t["sr"] <= 0]
        ax.plot(bad["rotation_deg"], bad["translation_m"], linestyle="none", marker="X",
                markerfacecolor=style.FAILED_MARKER_COLOR, markeredgecolor="white",
                markeredgewidth=0.5, markersize=7)
        ax.set_xlabel("Initial rotation angle (deg)")
        ax.set_ylabel("Initial translation (m)")
        ax.grid(True)
        _title(ax, ctrl)
    if sc is not None:
        fig.colorbar(sc, ax=axes, pad=0.02, fraction=0.04).set_label(label)
    fig.legend(handles=[Line2D([], [], linestyle="none", marker="X",
                               markerfacecolor=style.FAILED_MARKER_COLOR,
                               markeredgecolor="white", markersize=7,
                               label="every episode of the pose failed")],
               loc="outside lower center", frameon=False)
    what = "Success rate" if metric == "success_rate" else style.METRIC_TEXT[metric].capitalize()
    _suptitle(fig, f"{what} per initial pose: rotation angle and translation distance, "
                   f"\u03c3 = {grids.fmt_num(sigma)} px")
    return fig


# --- Fig. 1: one recorded episode -------------------------------------------------------

POINT_COLORS = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a"]


def point_colors(n):
    """One colour per target point: the paper's four keep theirs; a target of more points takes
    n evenly spaced colours of a perceptually ordered colormap, so neighbours differ."""
    if n <= len(POINT_COLORS):
        return POINT_COLORS[:n]
    cmap = matplotlib.colormaps["viridis"]
    return [matplotlib.colors.to_hex(cmap(k / (n - 1))) for k in range(n)]
TWIST_COLORS = {"x": "#0072B2", "y": "#D55E00", "z": "#009E73"}
TWIST_ZERO = 1e-9        # m or rad per iteration: below this a twist component is zero
TWIST_ZERO_AXIS = 0.01   # the axis half-range then shown


@dataclass
class Scene:
    """What the figures of an episode need to know of the set-up (contract.scene: manifest.json):
    the target's points and the image the features live in."""
    depth_m: float = 1.4
    image_size_px: tuple = (0, 0)     # (0, 0): the paper's infinite image plane
    # The target's points, N x 3 in the target frame (metres), in the order of the features, as
    # vsrun wrote them (manifest.json's target.points_m); None: no target is drawn.
    points_target_m: np.ndarray = None
    paper_square: bool = False        # the paper's four corners: drawn as a square

    def target_goal(self):
        """The target's points in the goal frame, N x 3, metres, in the order of the features
        (the target frame's origin is depth_m along the goal camera's optical axis)."""
        if self.points_target_m is None:
            return np.zeros((0, 3))
        return np.asarray(self.points_target_m, float) + np.array([0.0, 0.0, self.depth_m])

    def is_paper_square(self):
        return self.paper_square and self.points_target_m is not None


def _image_plane(ax, traj, scene=None):
    n = point_count(traj)
    colors = point_colors(n)
    for i in range(n):
        u, v = traj[f"u{i}"].to_numpy(), traj[f"v{i}"].to_numpy()
        ax.plot(u, v, color=colors[i], linewidth=1.0)
        ax.plot(u[0], v[0], marker="o", markerfacecolor="white", markeredgecolor=colors[i],
                linestyle="none", markersize=5)
        ax.plot(traj[f"gu{i}"].iloc[-1], traj[f"gv{i}"].iloc[-1], marker="*",
                color="#000000", linestyle="none", markersize=7)
    # The initial and goal squares (point order 0-1-2-3 is the square's corner order); a
    # target of other points has no outline its order would draw (a grid's rows zigzag).
    if n == 4 and (scene is None or scene.is_paper_square()):
        for prefix, row, st in (("", 0, ":"), ("g", -1, "-")):
            us = [traj[f"{prefix}u{i}"].iloc[row] for i in (0, 1, 2, 3, 0)]
            vs = [traj[f"{prefix}v{i}"].iloc[row] for i in (0, 1, 2, 3, 0)]
            ax.plot(us, vs, color="#808080", linestyle=st, linewidth=0.7)
    w, h = scene.image_size_px if scene is not None else (0, 0)
    if w > 0 and h > 0:
        # A finite image (the arm's camera): its border, pixel centres at integers (OpenCV).
        ax.add_patch(Rectangle((-0.5, -0.5), w, h, fill=False, edgecolor="#000000",
                               linewidth=1.0, label="image border"))
        ax.text(w - 0.5, -0.5, f"{w}\u00d7{h} px ", ha="right", va="bottom", fontsize=6,
                color="#404040")
    ax.legend(handles=[Line2D([], [], marker="o", linestyle="none", markerfacecolor="white",
                              markeredgecolor="#404040", label="start"),
                       Line2D([], [], marker="*", linestyle="none", color="#000000",
                              markersize=7, label="goal")],
              loc="upper right", fontsize=7, frameon=True, framealpha=0.8, handletextpad=0.2,
              borderpad=0.3)
    ax.set_aspect("equal", adjustable="datalim")
    ax.invert_yaxis()   # image convention: v grows downward
    ax.set_xlabel("u (px)")
    ax.set_ylabel("v (px)")
    ax.grid(True)


def rotation_matrix(theta_u):
    """R from the axis-angle vector theta*u (Rodrigues' formula; numpy has no rotation type
    and the figures need nothing else of one)."""
    r = np.asarray(theta_u, float)
    t = float(np.linalg.norm(r))
    if t < 1e-12:
        return np.eye(3)
    k = r / t
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(t) * K + (1 - math.cos(t)) * (K @ K)


# The 3-D view shows the goal frame turned so that "up" is the image's up: (x, z, -y) of the
# goal camera (x right, y down, z along the optical axis towards the target).
def _view(p):
    p = np.asarray(p, float)
    return p[..., 0], p[..., 2], -p[..., 1]


FRAME_COLORS = ("#D55E00", "#009E73", "#0072B2")   # camera x, y, z (the optical axis)


def _frame_segments(origin, R, length):
    return [np.array([origin, origin + length * R[:, k]]) for k in range(3)]


PATH_MIN_HALF_M = 0.05   # the smallest cube (half side): a path that hardly moves stays a point
TARGET_FITS = 2.5        # the target is drawn to scale while the cube holding it is at most
                         # this many times the path's: the path then spans 40 % of the panel


@dataclass
class PathView:
    """The cube a 3-D camera-path panel shows (goal frame, metres) and whether the target is in
    it, drawn to scale, or outside it, drawn as a marked direction."""
    centre: np.ndarray
    half: float
    target_inside: bool


def camera_path_extent(trajs, scene):
    """The cube that frames the camera's path and the goal (one cube for several paths, so that
    they compare by length), and the target when it fits (TARGET_FITS): otherwise a 0.23 m
    retreat beside a target 1.4 m away would be a few pixels."""
    if not isinstance(trajs, (list, tuple)):
        trajs = [trajs]
    path = np.vstack([t[["tx", "ty", "tz"]].to_numpy(float) for t in trajs] + [np.zeros((1, 3))])

    def cube(pts):
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        return (lo + hi) / 2, max(float((hi - lo).max()) / 2 * 1.15, PATH_MIN_HALF_M)
    centre, half = cube(path)
    tgt = scene.target_goal() if scene is not None else np.zeros((0, 3))
    if len(tgt):
        c2, h2 = cube(np.vstack([path, tgt]))
        if h2 <= TARGET_FITS * half:
            return PathView(c2, h2, True)
        return PathView(centre, half, False)
    return PathView(centre, half, True)


def _target_direction(ax, scene, view):
    """The target outside the cube: a dashed arrow from the goal towards its centre, ending at
    the cube's face, labelled with its distance."""
    c = scene.target_goal().mean(axis=0)
    dist = float(np.linalg.norm(c))
    if dist <= 0:
        return
    d = c / dist
    end = d * view.half * 0.9
    ax.plot(*_view(np.array([np.zeros(3), end])), color="#606060", linestyle="--", linewidth=1.0,
            label="target direction")
    ax.quiver(*_view(end * 0.8), *_view(end * 0.2), color="#606060", arrow_length_ratio=0.9,
              linewidth=1.0)
    ax.text(*_view(end), f"target {dist:.3g} m", fontsize=6, color="#404040", ha="center",
            va="bottom")


def _target_to_scale(ax, scene):
    tgt = scene.target_goal()
    if scene.is_paper_square():
        ax.add_collection3d(Poly3DCollection([list(zip(*_view(tgt)))], facecolor="#BBBBBB",
                                             edgecolor="#606060", alpha=0.5, linewidth=0.6))
    colors = point_colors(len(tgt))
    for i in range(len(tgt)):
        ax.plot(*[[c] for c in _view(tgt[i])], marker="o", color=colors[i],
                linestyle="none", markersize=4)


def _set_cube(ax, view):
    cx, cy, cz = _view(view.centre)
    ax.set_xlim(cx - view.half, cx + view.half)
    ax.set_ylim(cy - view.half, cy + view.half)
    ax.set_zlim(cz - view.half, cz + view.half)
    ax.set_box_aspect((1, 1, 1), zoom=1.1)   # the cube fills the panel: readable in print


def _camera_path(ax, traj, scene, n_frames=6, upto=None, view=None):
    """The camera's path in the goal frame with its orientation every few iterations, the goal
    pose (black frame, star) and the target (to scale, corners in the image plane's point
    colours, or as a direction: camera_path_extent); equal axes, so a retreat looks as long as
    it is. view: the cube (default: this path's)."""
    scene = scene or Scene()
    P = traj[["tx", "ty", "tz"]].to_numpy(float)
    TU = traj[["rx", "ry", "rz"]].to_numpy(float)
    n = len(P) if upto is None else max(1, min(upto, len(P)))
    view = view or camera_path_extent(traj, scene)
    L = 0.15 * view.half
    if view.target_inside:
        _target_to_scale(ax, scene)
    else:
        _target_direction(ax, scene, view)
    for seg in _frame_segments(np.zeros(3), np.eye(3), L):
        ax.plot(*_view(seg), color="#000000", linewidth=1.6)
    ax.plot([0], [0], [0], marker="*", color="#000000", linestyle="none", markersize=9,
            label="goal")
    ax.plot(*_view(P[:n]), color="#202020", linewidth=1.8, label="camera path")
    ax.plot(*[[c] for c in _view(P[0])], marker="o", markerfacecolor="white",
            markeredgecolor="#202020", linestyle="none", markersize=5, label="start")
    idx = sorted(set(np.linspace(0, n - 1, n_frames).round().astype(int).tolist()))
    for i in idx:
        for k, seg in enumerate(_frame_segments(P[i], rotation_matrix(TU[i]), L)):
            ax.plot(*_view(seg), color=FRAME_COLORS[k], linewidth=0.9)
    _set_cube(ax, view)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(3))
    ax.set_xlabel("x (m)", labelpad=-6, fontsize=7)
    ax.set_ylabel("z (m)", labelpad=-6, fontsize=7)
    ax.set_zlabel("\u2212y (m)", labelpad=-6, fontsize=7)
    ax.tick_params(labelsize=6, pad=-3)
    ax.view_init(elev=18, azim=-55)
    ax.legend(handles=[Line2D([], [], color="#202020", linewidth=1.8, label="camera path"),
                       Line2D([], [], marker="*", linestyle="none", color="#000000",
                              label="goal pose"),
                       Line2D([], [], color=FRAME_COLORS[2], label="optical axis")],
              loc="upper left", fontsize=6, frameon=False, handlelength=1.2, borderpad=0.1)


def _error_is_wide(e):
    e = np.asarray(e, float)
    return bool(e.size and np.all(e > 0) and e.max() / max(e.min(), 1e-12) > 1e3)


def _error(ax, traj, threshold=1.0, log=None):
    e = traj["mean_error_px"].to_numpy(float)
    ax.plot(traj["iteration"], e, color="#000000")
    ax.axhline(threshold, color="#808080", linestyle="--", linewidth=0.8)
    if _error_is_wide(e) if log is None else log:
        ax.set_yscale("log")
    ax.set_xlabel("Iteration")
    ax.set_ylabel("Mean feature error (px)")
    ax.grid(True)


def _twist_peak(traj, kind):
    cols = ["vx", "vy", "vz"] if kind == "v" else ["wx", "wy", "wz"]
    v = np.abs(traj[cols].to_numpy(float))
    return float(np.nanmax(v)) if v.size else 0.0


def _twist(ax, traj, kind, zero_axis=True):
    cols = ["vx", "vy", "vz"] if kind == "v" else ["wx", "wy", "wz"]
    for c in cols:
        ax.plot(traj["iteration"], traj[c], color=TWIST_COLORS[c[1]], label=c)
    ax.axhline(0, color="#808080", linewidth=0.5)
    if zero_axis and not _twist_peak(traj, kind) > TWIST_ZERO:
        # Rounding-level values (1e-17): show them as the zero they are, not magnified.
        ax.set_ylim(-TWIST_ZERO_AXIS, TWIST_ZERO_AXIS)
    ax.set_xlabel("Iteration")
    ax.set_ylabel("Translational velocity (m/iter)" if kind == "v"
                  else "Angular velocity (rad/iter)")
    ax.legend(loc="best", ncols=3, frameon=False)
    ax.grid(True)


def _joints(ax, traj, qcols):
    cmap = matplotlib.colormaps["tab10"]
    for k, q in enumerate(qcols):
        ax.plot(traj["iteration"], traj[q], color=cmap(k), label=q)
    ax.set_xlabel("Iteration")
    ax.set_ylabel("Joint angle (rad)")
    ax.legend(loc="best", ncols=3, frameon=False, fontsize=7)
    ax.grid(True)


def _episode_caption(ref, row):
    s = (f"{style.task_title(ref.task)} {style.magnitude_text(ref.task, ref.magnitude)}, "
         f"{style.depth_name(ref.depth)}, \u03c3 = {grids.fmt_num(ref.sigma_px)} px, "
         f"trial {ref.trial}")
    return s


def trajectory_figure(traj, ref, row=None, scene=None):
    """Fig. 1 for one recorded episode: image-plane trajectories (start o, goal *), the
    camera's path in 3-D next to them, mean error, translational and angular twist vs
    iteration; joint angles too on the arm."""
    qcols = [q for q in [f"q{i}" for i in range(1, 7)] if q in traj.columns]
    labels = ["image", "path", "error", "v", "w"] + (["q"] if qcols else [])
    titles = ["Feature trajectories", "Camera path (goal frame)", "Feature error",
              "Camera translational velocity", "Camera angular velocity", "Joint angles"]
    n = len(labels)
    fig = Figure(figsize=(3.0 * n + 0.6, 3.4), layout="constrained")
    gs = fig.add_gridspec(1, n, width_ratios=[1.2 if lab == "path" else 1 for lab in labels])
    axes = [fig.add_subplot(gs[0, k], projection="3d" if lab == "path" else None)
            for k, lab in enumerate(labels)]
    _image_plane(axes[0], traj, scene)
    _camera_path(axes[1], traj, scene)
    _error(axes[2], traj)
    _twist(axes[3], traj, "v")
    _twist(axes[4], traj, "w")
    if qcols:
        _joints(axes[5], traj, qcols)
    for a, lab, t in zip(axes, labels, titles):
        a.set_title(t)
        a.set_label(f"panel:{lab}")
    outcome = ""
    if row is not None:
        outcome = (f" \u2014 {row['outcome']} after {int(row['iterations'])} iterations, "
                   f"final error {float(row['final_error_px']):.3g} px")
    name = style.controller_name(ref.controller)
    _suptitle(fig, f"{name}: {_episode_caption(ref, row)}{outcome}",
                 color=style.controller_color(ref.controller))
    return fig


COMPARISON_ROWS = ["image", "path", "error", "v", "w"]


def comparison_figure(items, scene=None):
    """Fig. 1 proper: the same episode under several controllers, one column per controller,
    rows: image plane, camera path in 3-D (the paper's argument about IBVS's retreat, 4.1, is
    about this path), feature error, translational, angular velocity. items: [(ref, traj,
    row)] sorted in controller order."""
    n = len(items)
    rows = len(COMPARISON_ROWS)
    fig = Figure(figsize=(max(3.2 * n, MIN_W), 12.5), layout="constrained")
    axes = np.empty((rows, n), dtype=object)
    for i, lab in enumerate(COMPARISON_ROWS):
        for j in range(n):
            axes[i, j] = fig.add_subplot(rows, n, i * n + j + 1,
                                         projection="3d" if lab == "path" else None)
    # Error and velocity rows share their y axis, so the controllers compare at a glance; the
    # 3-D panels share one cube, so their paths compare by length.
    for i in (2, 3, 4):
        for j in range(1, n):
            axes[i, j].sharey(axes[i, 0])
    log = any(_error_is_wide(t["mean_error_px"]) for _, t, _ in items)
    view = camera_path_extent([t for _, t, _ in items], scene or Scene())
    for j, (ref, traj, row) in enumerate(items):
        _image_plane(axes[0, j], traj, scene)
        _camera_path(axes[1, j], traj, scene, view=view)
        _error(axes[2, j], traj, log=log)
        _twist(axes[3, j], traj, "v", zero_axis=False)
        _twist(axes[4, j], traj, "w", zero_axis=False)
        head = style.controller_name(ref.controller)
        if row is not None:
            head += f"\n{row['outcome']}, {int(row['iterations'])} it."
        axes[0, j].set_title(head, color=style.controller_color(ref.controller),
                             fontweight="bold")
        for i, lab in enumerate(COMPARISON_ROWS):
            axes[i, j].set_label(f"panel:{ref.controller}:{lab}")
    for i, kind in ((3, "v"), (4, "w")):
        if not max(_twist_peak(t, kind) for _, t, _ in items) > TWIST_ZERO:
            axes[i, 0].set_ylim(-TWIST_ZERO_AXIS, TWIST_ZERO_AXIS)
    _suptitle(fig, f"Contrasting performance: {_episode_caption(items[0][0], None)}")
    return fig
