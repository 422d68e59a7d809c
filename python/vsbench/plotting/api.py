"""vsbench.Results.plot, .animate, .recorded and .trajectory: the figures of vsplot, drawn from
Python. Every figure is the one vsplot writes (the same builder of vsbench.plotting.figures), and
every method returns a matplotlib Figure (shown inline by a notebook, saved with fig.savefig).

Wrong input (a controller, episode, metric or depth mode the results do not have) is a
ValueError naming what there is.
"""

import os

from . import animate as _animate
from . import contract, figures, grids, select, style
from .select import one_of as _one_of


class Figures:
    """A results folder as vsplot reads it (checked against the results contract): cells
    aggregated from episodes.csv, the recorded trajectories, the scene."""

    def __init__(self, results):
        """results: a contract.Results (contract.load_results)."""
        self.results = results
        self.activate()
        self.cells = grids.aggregate(self.results.episodes)
        self.scene = contract.scene(self.results)
        style.apply_rcparams(__import__("matplotlib"))

    def activate(self):
        """Draw with this run's names and colours (style.RunStyle: one run's at a time)."""
        style.run_style_of(self.results.manifest, set(self.results.episodes["controller"]))

    # -- choosing -------------------------------------------------------------------------
    def controllers(self, controllers=None):
        return style.choose_controllers(set(self.results.episodes["controller"]), controllers)

    def task(self, task=None):
        tasks = sorted(set(self.results.episodes["task"]))
        return tasks[0] if task is None and len(tasks) == 1 else _one_of("task", task, tasks)

    def depth(self, depth=None):
        depths = style.order_depths(set(self.results.episodes["depth"]))
        if depth is None:
            return depths[0]
        name = depth if str(depth).endswith("_depth") else f"{depth}_depth"
        return _one_of("depth mode", name, depths)

    def sigma(self, sigma=None):
        sigmas = sorted(set(self.results.episodes["sigma_px"]))
        if sigma is None:
            return sigmas[0]
        match = [s for s in sigmas if abs(s - float(sigma)) < 1e-9]
        return _one_of("noise level sigma_px", match[0] if match else float(sigma), sigmas)

    @property
    def recorded(self):
        return [r.stem for r in self.results.trajectories]

    def ref(self, episode=None, **selectors):
        return select.recorded_episode(self.results, episode, **selectors)


class Plot:
    """Results.plot: the figure kinds of vsplot. Each method returns a matplotlib Figure and takes
    controllers= (a name or a list: which panels, in this order; default every controller of the
    run, the paper's five first)."""

    def __init__(self, figs):
        self._f = figs
        figs.activate()

    def success(self, task=None, controllers=None):
        """Success rate vs magnitude, a panel per controller, a line per depth mode, the steady
        part of the successes hatched (vsplot's success_overview)."""
        f = self._f
        return figures.success_overview(f.cells, f.task(task), controllers=f.controllers(controllers))

    def heatmap(self, metric="final_error_px", depth=None, task=None, controllers=None,
                mean="all", scale="shared"):
        """A metric (or "success_rate") over magnitude x pixel noise, a panel per controller
        (vsplot's <metric>_noise_<depth>, success_noise_<depth>)."""
        f = self._f
        ctrls, task, depth = f.controllers(controllers), f.task(task), f.depth(depth)
        if metric == "success_rate":
            return figures.success_map(f.cells, task, depth, controllers=ctrls)
        _one_of("metric", metric, style.METRIC_NAMES + ["success_rate"])
        _one_of("mean", mean, ["all", "success"])
        return figures.noise_map(f.cells, task, metric, depth, mean=mean, controllers=ctrls,
                                 scale=scale)

    def depth_lines(self, metric="final_error_px", sigma=None, task=None, controllers=None,
                    mean="all"):
        """A metric (or "success_rate") vs magnitude, a line per depth mode, a panel per
        controller, one y axis for all (vsplot's <metric>_depth_sigma<s>)."""
        f = self._f
        _one_of("metric", metric, style.METRIC_NAMES + ["success_rate"])
        _one_of("mean", mean, ["all", "success"])
        return figures.depth_lines(f.cells, f.task(task), metric, f.sigma(sigma), mean=mean,
                                   controllers=f.controllers(controllers))

    def episode(self, episode=None, controllers=None, **selectors):
        """One recorded episode (Fig. 1 kind: image plane, camera path in 3-D, error, twist), by
        its stem or selectors; with controllers= the same episode of each of them side by side
        (vsplot's fig1_...)."""
        f = self._f
        ref = f.ref(episode, **selectors)
        if controllers is None:
            row = contract.episode_row(f.results, ref)
            return figures.trajectory_figure(ref.data, ref, row, f.scene)
        items = []
        for c in f.controllers(controllers):
            other = [r for r in f.results.trajectories
                     if r.controller == c and r.key() == ref.key()]
            if not other:
                raise ValueError(f"{c} did not record episode {ref.stem[len(ref.controller) + 1:]}"
                                 f" (recorded: {', '.join(f.recorded)})")
            items.append((other[0], other[0].data, contract.episode_row(f.results, other[0])))
        return figures.comparison_figure(items, f.scene)


def _in_notebook():
    try:
        from IPython import get_ipython
    except ImportError:
        return False
    shell = get_ipython()
    return shell is not None and shell.__class__.__name__ == "ZMQInteractiveShell"


def animate(figs, episode=None, path=None, frames=_animate.DEFAULT_FRAMES,
            fps=_animate.DEFAULT_FPS, dpi=_animate.DEFAULT_DPI, html=None, **selectors):
    """One recorded episode animated. In a notebook (or html=True): an IPython HTML object with
    the JavaScript animation (shown inline); from a script: writes a GIF (path, default
    <results>/figures/animation_<stem>.gif) and returns its path."""
    ref = figs.ref(episode, **selectors)
    figs.activate()
    row = contract.episode_row(figs.results, ref)
    if html is None:
        html = path is None and _in_notebook()
    if html:
        from IPython.display import HTML
        fig, anim, _ = _animate.build(ref, figs.scene, frames, row)
        fig.set_dpi(dpi)
        return HTML(anim.to_jshtml(fps=fps, default_mode="once"))
    path = os.fspath(path) if path is not None else os.path.join(
        figs.results.folder, "figures", f"animation_{ref.stem}.gif")
    out, name = os.path.split(os.path.abspath(path))
    stem = name[:-4] if name.endswith(".gif") else name
    return _animate.write(ref, out, stem, figs.scene, max_frames=frames, fps=fps, dpi=dpi,
                          row=row, mp4=False)[0]
