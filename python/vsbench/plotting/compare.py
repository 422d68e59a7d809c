"""The figure of `vsrun compare` (figures/compare.png): per grid cell, B - A in success rate and
in mean iterations against the task magnitude, a panel column per pair, a line per depth mode and
noise level, from compare.csv's columns (docs/EXTENDING.md) only.

Intervals: the 95 % interval of the paired difference in success rate, from the discordant pairs
of the cell (a_only_success, b_only_success: the Wald interval of a difference of paired
proportions), on noisy cells; a noise-free cell repeats one episode and has none.
Significance: a filled marker where the cell's paired test says p < 0.05 (McNemar's on success,
Wilcoxon's signed-rank on iterations), an open one elsewhere.
"""

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from . import grids, style

ALPHA = 0.05
Z95 = 1.959963984540054   # the standard normal's 97.5 % quantile


def paired_interval(n, a_only, b_only):
    """95 % Wald interval half-width of (b_only - a_only) / n, the paired difference in success
    rate, from the discordant counts; NaN where they are missing."""
    n, a, b = (np.asarray(x, float) for x in (n, a_only, b_only))
    var = ((a + b) - (b - a) ** 2 / n) / n ** 2
    return Z95 * np.sqrt(np.clip(var, 0.0, None))


def _series(ax, cell, col, pcol, st, with_interval):
    x = cell["magnitude"].to_numpy(float)
    y = cell[col].to_numpy(float)
    ax.plot(x, y, color=st["color"], linestyle=st["linestyle"], linewidth=1.1)
    if with_interval and {"a_only_success", "b_only_success"} <= set(cell.columns):
        h = paired_interval(cell["n"], cell["a_only_success"], cell["b_only_success"])
        ok = np.isfinite(h)
        ax.errorbar(x[ok], y[ok], yerr=h[ok], fmt="none", ecolor=st["color"], elinewidth=0.8,
                    capsize=2)
    p = cell[pcol].to_numpy(float) if pcol in cell.columns else np.full(len(x), np.nan)
    sig = np.isfinite(p) & (p < ALPHA)
    ax.plot(x[sig], y[sig], linestyle="none", marker=st["marker"], color=st["color"],
            markersize=5)
    ax.plot(x[~sig], y[~sig], linestyle="none", marker=st["marker"], markerfacecolor="white",
            markeredgecolor=st["color"], markersize=5)


def figure(table):
    """compare.csv (a DataFrame) -> the Figure."""
    pairs = list(dict.fromkeys(zip(table["a"], table["b"])))
    fig = Figure(figsize=(max(4.2 * len(pairs), 6.4), 6.2), layout="constrained")
    axes = fig.subplots(2, len(pairs), squeeze=False, sharex="col")
    styles = []
    for col, (a, b) in enumerate(pairs):
        t = table[(table["a"] == a) & (table["b"] == b)]
        task = str(t["task"].iloc[0])
        levels = sorted(set(t["sigma_px"]))
        order = {d: i for i, d in enumerate(style.order_depths(set(t["depth"])))}
        for (_, depth, sigma), cell in t.assign(_o=t["depth"].map(order)).groupby(
                ["_o", "depth", "sigma_px"], sort=True):
            st = style.depth_style(depth)
            if len(levels) > 1:   # noise levels told apart by line style
                st["linestyle"] = ["-", "--", ":", "-."][levels.index(sigma) % 4]
            cell = cell.sort_values("magnitude")
            _series(axes[0][col], cell, "d_success_rate", "mcnemar_p", st, True)
            _series(axes[1][col], cell, "d_mean_iterations", "wilcoxon_p", st, False)
            styles.append((f"{style.depth_name(depth)}, \u03c3 = {grids.fmt_num(sigma)} px", st))
        axes[0][col].set_title(f"{style.controller_name(b)} \u2212 {style.controller_name(a)}",
                               fontweight="bold")
        axes[0][col].set_ylabel("Success rate, B \u2212 A")
        axes[1][col].set_ylabel("Mean iterations, B \u2212 A")
        axes[1][col].set_xlabel(style.task_axis(task))
        for ax in axes[:, col]:
            ax.axhline(0, color="#808080", linewidth=0.8)
            ax.grid(True)
    seen = dict(styles)
    handles = [Line2D([], [], color=st["color"], linestyle=st["linestyle"], marker=st["marker"],
                      label=label) for label, st in seen.items()]
    handles += [Line2D([], [], linestyle="none", marker="o", color="#404040",
                       label=f"paired test p < {ALPHA:g}"),
                Line2D([], [], linestyle="none", marker="o", markerfacecolor="white",
                       markeredgecolor="#404040", label=f"p \u2265 {ALPHA:g}, or \u03c3 = 0 (no test)"),
                Line2D([], [], color="#404040", marker="|", linestyle="none", markersize=10,
                       label="95 % interval (paired)")]
    fig.legend(handles=handles, loc="outside lower center", frameon=False, fontsize=7,
               ncols=max(1, min(len(handles), int(fig.get_figwidth() // 3.0))))
    fig.suptitle("Paired comparison per grid cell (same seeds): B \u2212 A")
    return fig
