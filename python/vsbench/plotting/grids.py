"""Aggregation per grid cell and the choice of figure kinds for a run's grid.

A grid cell is (controller, task, magnitude, depth, sigma_px). Its value is the mean of a metric
over the cell's episodes: over all of them (the paper averages its 100 trials, failures
included: "mean all", the default), or over the successful ones only ("mean success"). The
cell's success rate decides how it is marked as a failure (docs/FIGURES.md).
"""

from dataclasses import dataclass

import numpy as np

from . import style

CELL = ["controller", "task", "magnitude", "depth", "sigma_px"]


def aggregate(episodes):
    """One row per cell: n, success_rate, converged_rate and steady_rate (its two parts: the
    error zeroed, or stalled above the threshold), mean_all_<m>, mean_success_<m>,
    std_all_<m>."""
    e = episodes.assign(_converged=episodes["outcome"].astype(str) == "converged",
                        _steady=episodes["outcome"].astype(str) == "steady")
    g = e.groupby(CELL, sort=True)
    out = g.agg(n=("success", "size"), success_rate=("success", "mean"),
                converged_rate=("_converged", "mean"), steady_rate=("_steady", "mean"))
    for m in style.METRIC_NAMES:
        out[f"mean_all_{m}"] = g[m].mean()
        out[f"std_all_{m}"] = g[m].std(ddof=0)
        out[f"mean_success_{m}"] = e[e["success"]].groupby(CELL)[m].mean()
    return out.reset_index()


@dataclass
class FigurePlan:
    kind: str        # "noise" (metric over magnitude x sigma), "depth" (lines per depth mode
                     # vs magnitude), "sigma" (lines per depth mode vs sigma, one magnitude)
    task: str
    depth: str = None      # noise maps: the depth mode they are drawn for
    sigma: float = None    # depth lines: the noise level they are drawn at
    magnitude: float = None


def _pick_sigmas(sigmas):
    """Depth lines when the noise also varies: at the lowest and the highest noise level (the
    paper's depth figures are noise-free; the highest level shows how noise changes them)."""
    s = sorted(sigmas)
    return s if len(s) <= 2 else [s[0], s[-1]]


def plan(episodes):
    """The figure kinds the grid calls for, per task (section 3.3: noise grids are 3D graphs
    over noise and magnitude, depth grids 2D graphs with one curve per depth mode)."""
    plans = []
    for task in sorted(set(episodes["task"])):
        e = episodes[episodes["task"] == task]
        mags = sorted(set(e["magnitude"]))
        sigmas = sorted(set(e["sigma_px"]))
        depths = style.order_depths(set(e["depth"]))
        noise_grid = len(sigmas) >= 2 and len(mags) >= 2
        if noise_grid:
            for d in depths:
                plans.append(FigurePlan("noise", task, depth=d))
        if len(mags) >= 2 and (len(depths) >= 2 or not noise_grid):
            for s in (_pick_sigmas(sigmas) if noise_grid else sigmas):
                plans.append(FigurePlan("depth", task, sigma=s))
        if len(mags) == 1 and len(sigmas) >= 2:
            plans.append(FigurePlan("sigma", task, magnitude=mags[0]))
        if len(mags) == 1 and len(sigmas) == 1:
            # A single cell: still a (one-point) line per depth mode, so the run has figures.
            plans.append(FigurePlan("depth", task, sigma=sigmas[0]))
    return plans


def fmt_num(x):
    """Compact text for a grid coordinate in file names and titles: 30, 0.1, -0.5."""
    s = f"{x:.6g}"
    return "0" if s == "-0" else s


def cell_table(cells, controller, task, depth=None, sigma=None, magnitude=None):
    c = cells[(cells["controller"] == controller) & (cells["task"] == task)]
    if depth is not None:
        c = c[c["depth"] == depth]
    if sigma is not None:
        c = c[np.isclose(c["sigma_px"], sigma)]
    if magnitude is not None:
        c = c[np.isclose(c["magnitude"], magnitude)]
    return c

