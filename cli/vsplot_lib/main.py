"""vsplot command line: vsplot RESULTS_DIR [--all] [--format png|svg|pdf] [--out DIR] ...,
and vsplot animate RESULTS_DIR --episode STEM.

Exit codes: 0 figures written; 2 bad input (not a results folder, a missing column, a bad
value: one clear message on stderr); 1 any other failure.
"""

import argparse
import multiprocessing as mp
import os
import sys
import time
from dataclasses import dataclass, field

import matplotlib

matplotlib.use("Agg")   # files only, never a display

from . import contract, figures, grids, style, summary  # noqa: E402
from .cpu import idle_cpus  # noqa: E402


def _parser():
    p = argparse.ArgumentParser(
        prog="vsplot",
        description="Draw the paper's figure kinds for a vsbench results folder and write "
                    "its one-page README.md. `vsplot animate RESULTS --episode STEM` animates "
                    "one recorded episode.")
    p.add_argument("results", help="a results folder (results/<name>)")
    p.add_argument("--all", action="store_true",
                   help="every figure kind for every metric (default: the chosen set of "
                        "docs/FIGURES.md: success rates, remaining pixel error, the recorded "
                        "episodes and one animation)")
    p.add_argument("--format", choices=["png", "svg", "pdf"], default="png",
                   help="figure file format (default png)")
    p.add_argument("--out", help="figure folder (default RESULTS/figures)")
    p.add_argument("--mean", choices=["all", "success"], default="all",
                   help="cell value: mean over all episodes (the paper's, default) or over "
                        "the successful ones only")
    p.add_argument("--scale", choices=["shared", "panel"], default="shared",
                   help="heat maps: one colour scale for every controller (default) or one "
                        "per panel")
    p.add_argument("--dpi", type=int, default=150, help="raster resolution (default 150)")
    p.add_argument("--jobs", type=int, default=0,
                   help="drawing processes (default: 1, plus 1 for each idle CPU, at most 4)")
    p.add_argument("--no-readme", action="store_true", help="do not write RESULTS/README.md")
    p.add_argument("--controllers",
                   help="comma-separated controllers to draw, in this panel order (default: "
                        "every one of the run, the paper's five first); an unknown name is an "
                        "error listing the run's")
    p.add_argument("--no-trajectories", action="store_true",
                   help="skip the figures of recorded episodes (Fig.-1 kind) and the animation")
    p.add_argument("--no-animation", action="store_true",
                   help="skip the animation (of the successful recorded episode whose camera "
                        "travels farthest from the goal; `vsplot animate` animates any)")
    p.add_argument("-q", "--quiet", action="store_true",
                   help="no summary on stdout and no line per figure on stderr")
    return p


@dataclass
class Job:
    """One figure to draw: builder(*args, **kwargs) -> Figure, saved as <stem>.<format>."""
    section: str
    stem: str
    caption: str
    builder: object
    args: tuple = ()
    kwargs: dict = field(default_factory=dict)
    cost: float = 1.0     # relative drawing time, to start the longest first
    animation: bool = False


def _noise_grid_section(p, cells, metrics, first_depth, suffix, mean, scale, everything):
    """The heat maps of one (task x sigma) grid at one depth mode: (title, [Job])."""
    tag = f"noise_{p.depth}{suffix(p.task)}"
    title = (f"Noise grid: {style.task_title(p.task)} \u00d7 \u03c3, "
             f"{style.depth_name(p.depth)} (Figs. 6-18 kind)")
    items = []
    # The default set: the remaining-error map of the first depth mode (true depth
    # when it was run), success maps of every depth mode.
    for m in (metrics if everything or p.depth == first_depth[p.task] else []):
        items.append(Job(title, f"{m}_{tag}",
                         f"{style.METRIC_TEXT[m].capitalize()} over "
                         f"{style.task_title(p.task)} and pixel noise, "
                         f"{style.depth_name(p.depth)}",
                         figures.noise_map, (cells, p.task, m, p.depth),
                         dict(mean=mean, scale=scale), cost=1.2))
    items.append(Job(title, f"success_{tag}",
                     f"Success rate over {style.task_title(p.task)} and pixel noise, "
                     f"{style.depth_name(p.depth)}",
                     figures.success_map, (cells, p.task, p.depth), cost=0.8))
    return title, items


def _line_section(p, cells, metrics, suffix, mean):
    """The line plots of one depth-lines plan (one line per depth mode at one sigma, against
    the magnitude) or one noise-lines plan (against sigma at one magnitude): (title, [Job])."""
    if p.kind == "depth":
        tag = f"depth_sigma{grids.fmt_num(p.sigma)}{suffix(p.task)}"
        cond = f"\u03c3 = {grids.fmt_num(p.sigma)} px"
        kw = dict(sigma=p.sigma)
        title = (f"Depth estimation: {style.task_title(p.task)}, {cond} "
                 f"(Figs. 19-40 kind)")
    else:
        tag = f"sigma_mag{grids.fmt_num(p.magnitude)}{suffix(p.task)}"
        cond = f"magnitude {grids.fmt_num(p.magnitude)}"
        kw = dict(xaxis="sigma", sigma=None, magnitude=p.magnitude)
        title = f"Noise at one magnitude: {style.task_title(p.task)}, {cond}"
    items = []
    for m in metrics + ["success_rate"]:
        name = "success" if m == "success_rate" else m
        text = "success rate" if m == "success_rate" else style.METRIC_TEXT[m]
        items.append(Job(title, f"{name}_{tag}",
                         f"{text.capitalize()}, one line per depth mode, {cond}",
                         figures.depth_lines, (cells, p.task, m),
                         dict(mean=mean, **kw), cost=1.0))
    return title, items


def _grid_sections(plans, cells, suffix, mean, scale, everything):
    """One section per grid plan: heat maps for noise grids, line plots for the others."""
    metrics = style.METRIC_NAMES if everything else style.DEFAULT_METRICS
    first_sigma = {}
    for p in plans:
        if p.kind == "depth":
            first_sigma.setdefault(p.task, p.sigma)
    first_depth = {}
    for p in plans:
        if p.kind == "noise":
            first_depth.setdefault(p.task, p.depth)
    sections = []
    for p in plans:
        if p.kind == "noise":
            sections.append(_noise_grid_section(p, cells, metrics, first_depth, suffix,
                                                mean, scale, everything))
            continue
        if p.kind == "depth" and not everything and p.sigma != first_sigma[p.task]:
            continue   # the default set: depth lines at the lowest noise level only
        sections.append(_line_section(p, cells, metrics, suffix, mean))
    return sections


def _recorded_episode_sections(results, scene, everything, animation):
    """Fig.-1 figures of the recorded episodes: controllers side by side where several ran
    the same episode, each episode on its own, and one animation."""
    order = {c: i for i, c in enumerate(style.order_controllers(
        {r.controller for r in results.trajectories}))}
    groups = {}
    for ref in results.trajectories:
        groups.setdefault(ref.key(), []).append(ref)
    comps, eps, compared = [], [], set()
    sec_c = "Recorded episodes, controllers side by side (Fig. 1 kind)"
    sec_e = "Recorded episodes (Fig. 1 kind, with the camera's path)"
    for key, refs in sorted(groups.items(), key=lambda kv: str(kv[0])):
        if len(refs) < 2:
            continue
        refs.sort(key=lambda r: order[r.controller])
        task, mag, depth, sigma, trial = key
        items = [(r, r.data, contract.episode_row(results, r)) for r in refs]
        compared.update(r.stem for r in refs)
        comps.append(Job(sec_c, f"fig1_{task}_{grids.fmt_num(mag)}_{depth}_"
                                f"{grids.fmt_num(sigma)}_{trial}",
                         "Contrasting performance (Fig. 1 kind): "
                         + figures._episode_caption(refs[0], None),
                         figures.comparison_figure, (items, scene), cost=1.5 + 0.7 * len(refs)))
    for ref in results.trajectories:
        if not everything and ref.stem in compared:
            continue   # the default set: shown in its comparison figure already
        row = contract.episode_row(results, ref)
        eps.append(Job(sec_e, f"episode_{ref.stem}",
                       f"{style.controller_name(ref.controller)}: "
                       f"{figures._episode_caption(ref, row)}",
                       figures.trajectory_figure, (ref.data, ref, row, scene), cost=1.2))
    sections = [(sec_c, comps), (sec_e, eps)]
    if animation:
        ref = animated_episode(results)
        sections.append(("An animated episode", [Job(
            "An animated episode", f"animation_{ref.stem}",
            f"{style.controller_name(ref.controller)}: "
            f"{figures._episode_caption(ref, contract.episode_row(results, ref))}",
            None, (ref,), dict(scene=scene, row=contract.episode_row(results, ref), mp4=False),
            cost=4.0, animation=True)]))
    return sections


# Tasks whose magnitude is a pose's index (poses.csv gives each pose's rotation and translation).
POSE_TASKS = ("random_pose", "poses")


def _pose_section(results, cells, task, suffix, mean, everything):
    """Per noise level, the success rate (and the default set's metrics, every one with --all)
    of each pose at its initial rotation angle and translation distance."""
    title = "Initial poses: rotation angle and translation distance (poses.csv)"
    metrics = ["success_rate"] + (style.METRIC_NAMES if everything else style.DEFAULT_METRICS)
    items = []
    for sigma in sorted(set(cells[cells["task"] == task]["sigma_px"])):
        for m in metrics:
            name = "success" if m == "success_rate" else m
            text = "success rate" if m == "success_rate" else style.METRIC_TEXT[m]
            items.append(Job(title, f"{name}_poses_sigma{grids.fmt_num(sigma)}{suffix(task)}",
                             f"{text.capitalize()} per initial pose (rotation angle, translation "
                             f"distance), \u03c3 = {grids.fmt_num(sigma)} px",
                             figures.pose_map, (cells, results.poses, task, sigma),
                             dict(metric=m, mean=mean), cost=0.8))
    return title, items


def plan_jobs(results, cells, mean="all", scale="shared", everything=False,
              trajectories=True, animation=True, controllers=None):
    """The figures of a run, grouped in README sections: [(section, [Job])]. Without
    `everything`, the chosen default set (docs/FIGURES.md). controllers: those drawn, in panel
    order (style.choose_controllers: ValueError for one the run does not have)."""
    chosen = style.choose_controllers(set(results.episodes["controller"]), controllers)
    if controllers:
        cells = cells[cells["controller"].isin(chosen)]
        results = contract.Results(results.folder, results.manifest, results.episodes[
            results.episodes["controller"].isin(chosen)], results.summary,
            [r for r in results.trajectories if r.controller in chosen], results.poses)
        style.prefer_order(chosen)
    tasks = sorted(set(results.episodes["task"]))
    pose_tasks = [t for t in tasks if t in POSE_TASKS and results.poses is not None]
    plans = [p for p in grids.plan(results.episodes) if p.task not in pose_tasks]
    suffix = (lambda t: f"_{t}") if len(tasks) > 1 else (lambda t: "")
    scene = contract.scene(results)
    over = [Job("Success rate", f"success_overview{suffix(t)}",
                f"Success rate per controller, {style.task_title(t)}",
                figures.success_overview, (cells, t), cost=0.6)
            for t in tasks if t not in pose_tasks]   # a pose's index is no axis: _pose_section
    sections = [("Success rate", over)]
    sections += _grid_sections(plans, cells, suffix, mean, scale, everything)
    for t in pose_tasks:
        sections.append(_pose_section(results, cells, t, suffix, mean, everything))
    if trajectories and results.trajectories:
        sections += _recorded_episode_sections(results, scene, everything, animation)
    return sections


def animated_episode(results):
    """The recorded episode the default set animates: a successful one (converged or steady,
    so the features reach the goal on screen; any when none succeeded) whose camera travels
    farthest from the goal (so the 3-D panel has something to show; ties by file name)."""
    def travel(ref):
        return float((ref.data[["tx", "ty", "tz"]] ** 2).sum(axis=1).max() ** 0.5)

    def succeeded(ref):
        row = contract.episode_row(results, ref)
        return row is not None and row["outcome"] in style.SUCCESS_OUTCOMES
    return sorted(results.trajectories, key=lambda r: (not succeeded(r), -travel(r), r.stem))[0]


class _Writer:
    def __init__(self, out, fmt, dpi, readme_dir):
        self.out, self.fmt, self.dpi, self.readme_dir = out, fmt, dpi, readme_dir

    def path(self, stem, fmt=None):
        return os.path.join(self.out, f"{stem}.{fmt or self.fmt}")

    def save(self, fig, stem):
        """Write fig as <stem>.<format>, laid out and drawn once. (Figure.savefig with a layout
        engine draws twice, the first time only to lay out; the layout, tick and text
        measuring dominate a figure's cost, not the rasterising.)"""
        path = self.path(stem)
        tmp = os.path.join(self.out, f".{stem}.tmp.{self.fmt}")
        if self.fmt == "png":
            from matplotlib.backends.backend_agg import FigureCanvasAgg
            from PIL import Image
            fig.set_dpi(self.dpi)
            canvas = FigureCanvasAgg(fig)
            canvas.draw()
            Image.frombuffer("RGBA", canvas.get_width_height(), canvas.buffer_rgba(),
                             "raw", "RGBA", 0, 1).save(tmp, format="png")
        else:
            fig.savefig(tmp, format=self.fmt, dpi=self.dpi)
        os.replace(tmp, path)
        return path


# The jobs of the running draw, for the worker processes (inherited by fork, never pickled).
_JOBS = []
_WRITER = None


def _run_job(k):
    job = _JOBS[k]
    if job.animation:
        from . import animate
        (ref,) = job.args
        paths = animate.write(ref, _WRITER.out, job.stem, **job.kwargs)
        return k, paths
    fig = job.builder(*job.args, **job.kwargs)
    return k, [_WRITER.save(fig, job.stem)]


def default_jobs(cpus=None, idle=None):
    """Drawing processes: this one, and one more for each CPU the machine leaves idle, at most
    the CPUs this process may use and 4. A figure takes a quarter to one second; on a busy
    machine a second process gains no wall time and costs CPU (docs/PERFORMANCE.md, "Figures")."""
    if cpus is None:
        try:
            cpus = len(os.sched_getaffinity(0))
        except AttributeError:
            cpus = os.cpu_count() or 1
    if idle is None:
        idle = idle_cpus()
    return max(1, min(cpus, 4, 1 + int(idle + 0.25)))


def draw_jobs(sections, out, fmt="png", dpi=150, jobs=0, readme_dir=None, log=None,
              progress=None):
    """Draw every job of sections; returns [(section, [(path rel. to readme_dir, caption)])] and
    the paths written. With jobs > 1, forked processes draw the figures, longest first.
    progress(text): called with a line as each figure is written."""
    global _JOBS, _WRITER
    log = log or (lambda s: None)
    progress = progress or (lambda s: None)
    os.makedirs(out, exist_ok=True)
    _WRITER = _Writer(out, fmt, dpi, readme_dir or out)
    _JOBS = [j for _, items in sections for j in items]
    jobs = jobs or default_jobs()
    order = sorted(range(len(_JOBS)), key=lambda k: -_JOBS[k].cost)
    done = {}
    if jobs > 1 and len(_JOBS) > 1 and "fork" in mp.get_all_start_methods():
        with mp.get_context("fork").Pool(min(jobs, len(_JOBS))) as pool:
            for k, paths in pool.imap_unordered(_run_job, order):
                done[k] = paths
                progress(f"vsplot: [{len(done)}/{len(_JOBS)}] {os.path.basename(paths[0])}")
    else:
        for k in order:
            done[k] = _run_job(k)[1]
            progress(f"vsplot: [{len(done)}/{len(_JOBS)}] {os.path.basename(done[k][0])}")
    written, out_sections, k = [], [], 0
    for title, items in sections:
        rels = []
        for job in items:
            paths = done[k]
            k += 1
            written += paths
            rels.append((os.path.relpath(paths[0], _WRITER.readme_dir), job.caption))
        if items:
            log(f"  {title}: {len(items)} figure{'s' if len(items) != 1 else ''}")
        out_sections.append((title, rels))
    return out_sections, written


def draw_all(results, out, fmt="png", mean="all", dpi=150, trajectories=True, log=None,
             everything=True, scale="shared", animation=False, jobs=1, controllers=None,
             progress=None):
    """Draw the figures for the run; returns [(section, [(path rel. to results, caption)])] and
    the paths written."""
    cells = grids.aggregate(results.episodes)
    sections = plan_jobs(results, cells, mean=mean, scale=scale, everything=everything,
                         trajectories=trajectories, animation=animation,
                         controllers=controllers)
    return draw_jobs(sections, out, fmt=fmt, dpi=dpi, jobs=jobs, readme_dir=results.folder,
                     log=log, progress=progress)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] == "animate":
        from . import animate
        return animate.main(argv[1:])
    if argv and argv[0] == "card":
        from . import card
        return card.main(argv[1:])
    args = _parser().parse_args(argv)
    t0 = time.time()
    log = (lambda s: None) if args.quiet else (lambda s: print(s, flush=True))
    progress = (lambda s: None) if args.quiet else (
        lambda s: print(s, file=sys.stderr, flush=True))
    controllers = [c.strip() for c in args.controllers.split(",") if c.strip()] \
        if args.controllers else None
    try:
        results = contract.load_results(args.results)
        out = args.out or os.path.join(args.results, "figures")
        style.apply_rcparams(matplotlib)
        log(f"vsplot: {results.name}: {len(results.episodes)} episodes, "
            f"{len(results.trajectories)} recorded")
        sections, written = draw_all(
            results, out, fmt=args.format, mean=args.mean, dpi=args.dpi,
            trajectories=not args.no_trajectories, log=log, everything=args.all,
            scale=args.scale, animation=not (args.no_animation or args.no_trajectories),
            jobs=args.jobs, controllers=controllers, progress=progress)
        if not args.no_readme:
            summary.write_readme(results, sections, os.path.join(args.results, "README.md"),
                                 mean=args.mean)
    except (contract.ContractError, ValueError) as e:
        print(f"vsplot: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"vsplot: error: {e}", file=sys.stderr)
        return 1
    log(f"vsplot: wrote {len(written)} files to {out} in {time.time() - t0:.1f} s"
        + ("" if args.no_readme else f", and {os.path.join(args.results, 'README.md')}")
        + ("" if args.all else " (vsplot --all: every figure)"))
    return 0
