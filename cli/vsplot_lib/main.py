"""vsplot command line: vsplot RESULTS_DIR [--format png|svg|pdf] [--out DIR] ...

Exit codes: 0 figures written; 2 bad input (not a results folder, a missing column, a bad
value: one clear message on stderr); 1 any other failure.
"""

import argparse
import os
import sys
import time

import matplotlib

matplotlib.use("Agg")   # files only, never a display

from . import contract, figures, grids, style, summary  # noqa: E402


def _parser():
    p = argparse.ArgumentParser(
        prog="vsplot",
        description="Draw the paper's figure kinds for a vsbench results folder and write "
                    "its one-page README.md.")
    p.add_argument("results", help="a results folder (results/<name>)")
    p.add_argument("--format", choices=["png", "svg", "pdf"], default="png",
                   help="figure file format (default png)")
    p.add_argument("--out", help="figure folder (default RESULTS/figures)")
    p.add_argument("--mean", choices=["all", "success"], default="all",
                   help="cell value: mean over all episodes (the paper's, default) or over "
                        "the successful ones only")
    p.add_argument("--dpi", type=int, default=150, help="raster resolution (default 150)")
    p.add_argument("--no-readme", action="store_true", help="do not write RESULTS/README.md")
    p.add_argument("--no-trajectories", action="store_true",
                   help="skip the Fig.-1 figures of recorded episodes")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress on stdout")
    return p


class _Writer:
    def __init__(self, out, fmt, dpi, readme_dir):
        self.out, self.fmt, self.dpi, self.readme_dir = out, fmt, dpi, readme_dir
        self.written = []

    def save(self, fig, stem):
        path = os.path.join(self.out, f"{stem}.{self.fmt}")
        tmp = os.path.join(self.out, f".{stem}.tmp.{self.fmt}")
        fig.savefig(tmp, format=self.fmt, dpi=self.dpi)
        os.replace(tmp, path)
        self.written.append(path)
        return os.path.relpath(path, self.readme_dir)


def draw_all(results, out, fmt="png", mean="all", dpi=150, trajectories=True, log=None):
    """Draw every figure for the run; returns [(section, [(path rel. to results, caption)])]."""
    log = log or (lambda s: None)
    os.makedirs(out, exist_ok=True)
    w = _Writer(out, fmt, dpi, results.folder)
    cells = grids.aggregate(results.episodes)
    plans = grids.plan(results.episodes)
    tasks = sorted(set(results.episodes["task"]))
    suffix = (lambda t: f"_{t}") if len(tasks) > 1 else (lambda t: "")
    sections = []

    over = []
    for t in tasks:
        fig = figures.success_overview(cells, t)
        over.append((w.save(fig, f"success_overview{suffix(t)}"),
                     f"Success rate per controller, {style.task_title(t)}"))
    sections.append(("Success rate", over))

    for p in plans:
        items = []
        if p.kind == "noise":
            tag = f"noise_{p.depth}{suffix(p.task)}"
            title = (f"Noise grid: {style.task_title(p.task)} \u00d7 \u03c3, "
                     f"{style.depth_name(p.depth)} (Figs. 6-18 kind)")
            for m in style.METRIC_NAMES:
                fig = figures.noise_map(cells, p.task, m, p.depth, mean=mean)
                items.append((w.save(fig, f"{m}_{tag}"),
                              f"{style.METRIC_TEXT[m].capitalize()} over "
                              f"{style.task_title(p.task)} and pixel noise, "
                              f"{style.depth_name(p.depth)}"))
            fig = figures.success_map(cells, p.task, p.depth)
            items.append((w.save(fig, f"success_{tag}"),
                          f"Success rate over {style.task_title(p.task)} and pixel noise, "
                          f"{style.depth_name(p.depth)}"))
        else:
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
            for m in style.METRIC_NAMES + ["success_rate"]:
                fig = figures.depth_lines(cells, p.task, m, mean=mean, **kw)
                name = "success" if m == "success_rate" else m
                text = "success rate" if m == "success_rate" else style.METRIC_TEXT[m]
                items.append((w.save(fig, f"{name}_{tag}"),
                              f"{text.capitalize()}, one line per depth mode, {cond}"))
        log(f"  {title}: {len(items)} figures")
        sections.append((title, items))

    if trajectories and results.trajectories:
        eps, comps, groups = [], [], {}
        for ref in results.trajectories:
            traj = contract.load_trajectory(ref)
            row = contract.episode_row(results, ref)
            fig = figures.trajectory_figure(traj, ref, row)
            eps.append((w.save(fig, f"episode_{ref.stem}"),
                        f"{style.controller_name(ref.controller)}: "
                        f"{figures._episode_caption(ref, row)}"))
            groups.setdefault(ref.key(), []).append((ref, traj, row))
        order = {c: i for i, c in enumerate(style.order_controllers(
            {r.controller for r in results.trajectories}))}
        for key, items in sorted(groups.items(), key=lambda kv: str(kv[0])):
            if len(items) < 2:
                continue
            items.sort(key=lambda it: order[it[0].controller])
            task, mag, depth, sigma, trial = key
            stem = (f"fig1_{task}_{grids.fmt_num(mag)}_{depth}_{grids.fmt_num(sigma)}_{trial}")
            fig = figures.comparison_figure(items)
            comps.append((w.save(fig, stem), "Contrasting performance (Fig. 1 kind): "
                          + figures._episode_caption(items[0][0], None)))
        sections.append(("Recorded episodes, controllers side by side (Fig. 1 kind)", comps))
        sections.append(("Recorded episodes (Fig. 1 kind)", eps))
        log(f"  recorded episodes: {len(eps)} figures, {len(comps)} comparisons")
    return sections, w.written


def main(argv=None):
    args = _parser().parse_args(argv)
    t0 = time.time()
    log = (lambda s: None) if args.quiet else (lambda s: print(s, flush=True))
    try:
        results = contract.load_results(args.results)
        out = args.out or os.path.join(args.results, "figures")
        style.apply_rcparams(matplotlib)
        log(f"vsplot: {results.name}: {len(results.episodes)} episodes, "
            f"{len(results.trajectories)} recorded")
        sections, written = draw_all(results, out, fmt=args.format, mean=args.mean,
                                     dpi=args.dpi, trajectories=not args.no_trajectories,
                                     log=log)
        if not args.no_readme:
            summary.write_readme(results, sections, os.path.join(args.results, "README.md"),
                                 mean=args.mean)
    except contract.ContractError as e:
        print(f"vsplot: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"vsplot: error: {e}", file=sys.stderr)
        return 1
    log(f"vsplot: wrote {len(written)} figures to {out} in {time.time() - t0:.1f} s"
        + ("" if args.no_readme else f", and {os.path.join(args.results, 'README.md')}"))
    return 0
