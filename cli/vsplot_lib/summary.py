"""results/<name>/README.md: a one-page summary of a run, written with its figures.

What was run (from manifest.json), success rate and mean metrics per controller, the outcome
counts, and the figures inline (relative links into figures/).
"""

import os

from . import grids, style


def _spec_get(spec, *path, default=None):
    cur = spec
    for p in path:
        if not isinstance(cur, dict) or p not in cur:
            return default
        cur = cur[p]
    return cur


def _axis_text(values, unit=""):
    v = sorted(values)
    if len(v) == 1:
        return f"{grids.fmt_num(v[0])}{unit}"
    if len(v) > 4:
        steps = {round(b - a, 9) for a, b in zip(v, v[1:])}
        if len(steps) == 1:
            return (f"{grids.fmt_num(v[0])} to {grids.fmt_num(v[-1])}{unit} "
                    f"in steps of {grids.fmt_num(steps.pop())} ({len(v)} values)")
        return f"{grids.fmt_num(v[0])} to {grids.fmt_num(v[-1])}{unit} ({len(v)} values)"
    return ", ".join(grids.fmt_num(x) for x in v) + unit


def _fmt(x, digits=3):
    if x != x:   # NaN
        return "\u2014"
    if abs(x) >= 1000:
        return f"{x:.0f}"
    return f"{x:.{digits}g}"


def _unit(task):
    return " m" if task == "optical_axis_translation" else " deg"


def _expectations_section(folder):
    """The spec's expectations (expectations.csv, written by vsrun) as a table, if any."""
    path = os.path.join(folder, "expectations.csv")
    if not os.path.exists(path):
        return []
    import csv
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return []
    count = {v: sum(r.get("verdict") == v for r in rows) for v in ("pass", "fail", "known_difference")}
    out = ["## The paper's findings (expectations)", "",
           f"{count['pass']} hold, {count['fail']} fail, {count['known_difference']} known "
           "differences (see expectations.csv).", "",
           "| section | claim | verdict | measured |", "|---|---|---|---|"]
    for r in rows:
        cells = [r.get("paper", ""), r.get("claim", ""), r.get("verdict", "").replace("_", " "),
                 r.get("measured", "")]
        out.append("| " + " | ".join(c.replace("|", "\\|").replace("\n", " ") for c in cells) + " |")
    out.append("")
    return out


def _heading_section(name, spec):
    """Title, the spec's description and the paper sections it reproduces."""
    lines = [f"# {name}", ""]
    desc = _spec_get(spec, "description")
    if desc:
        lines += [str(desc).strip(), ""]
    paper = _spec_get(spec, "paper")
    if paper:
        lines += [f"Paper section(s) {paper} of Gans, Hutchinson & Corke (IJRR 2003).", ""]
    return lines


def _halting_row(halt):
    """The halting conditions of section 3.2 as one table row, or none if the spec sets none."""
    if not isinstance(halt, dict) or not halt:
        return []
    h = []
    if "converged_px" in halt:
        h.append(f"success below {grids.fmt_num(halt['converged_px'])} px "
                 f"({halt.get('converged_on', 'mean')} error)")
    if "steady_px" in halt:
        h.append(f"steady within {grids.fmt_num(halt['steady_px'])} px over "
                 f"{halt.get('steady_window', '?')} iterations")
    if "max_iterations" in halt:
        h.append(f"timeout {halt['max_iterations']} iterations")
    if "retreat_m" in halt:
        h.append(f"retreat > {grids.fmt_num(halt['retreat_m'])} m")
    if "excursion_px" in halt:
        h.append(f"excursion > {grids.fmt_num(halt['excursion_px'])} px")
    if not h:
        return []
    return ["| halting (sec. 3.2) | " + "; ".join(h) + " |"]


def _what_was_run_section(m, e, spec, ctrls):
    """The run's grid (tasks, controllers, depths, noise, trials), plant, seed, halting and
    the manifest's bookkeeping, as a two-column table."""
    lines = ["## What was run", "", "| | |", "|---|---|"]
    tasks = sorted(set(e["task"]))
    for t in tasks:
        mags = set(e[e["task"] == t]["magnitude"])
        lines.append(f"| task | {style.task_title(t)}: {_axis_text(mags, _unit(t))} |")
    lines.append("| controllers | " + ", ".join(style.controller_name(c) for c in ctrls) + " |")
    lines.append("| depth estimation | " + ", ".join(
        style.depth_name(d) for d in style.order_depths(set(e["depth"]))) + " |")
    lines.append(f"| pixel noise \u03c3 | {_axis_text(set(e['sigma_px']), ' px')} |")
    trials = int(e["trial"].max()) + 1 if len(e) else 0
    lines.append(f"| trials per cell | {trials} |")
    plant = _spec_get(spec, "plant")
    if isinstance(plant, dict):
        plant = plant.get("kind", plant)
    if plant:
        lines.append(f"| plant | {plant} |")
    seed = _spec_get(spec, "seed")
    if seed is not None:
        lines.append(f"| seed | {seed} |")
    lines += _halting_row(_spec_get(spec, "halt"))
    lines.append(f"| episodes | {m.get('episodes')} |")
    wall = m.get("wall_s")
    lines.append(f"| threads, wall time | {m.get('threads')}, "
                 f"{_fmt(float(wall)) if isinstance(wall, (int, float)) else wall} s |")
    lines.append(f"| vsbench version | {m.get('version')} |")
    sha = str(m.get("spec_sha256", ""))
    lines.append(f"| spec sha256 | `{sha[:16]}\u2026` (full value in manifest.json) |")
    lines.append("")
    return lines


def _gains_section(gains):
    """Each controller's gain diagonal and where it came from, if the manifest has gains."""
    if not isinstance(gains, dict) or not gains:
        return []
    lines = ["Gains (diagonal of the 6x6 gain matrix: Tx, Ty, Tz, \u03c9x, \u03c9y, \u03c9z):",
             "", "| controller | gains | source |", "|---|---|---|"]
    for c in style.order_controllers(set(gains)):
        g, source = gains[c], ""
        if isinstance(g, dict):   # {"source": "auto"|"explicit", "gains": [6 values], ...}
            source = str(g.get("source", ""))
            g = g.get("gains", g)
        gtxt = (", ".join(_fmt(float(x), 4) for x in g) if isinstance(g, list)
                else str(g))
        lines.append(f"| {style.controller_name(c)} | {gtxt} | {source} |")
    lines.append("")
    return lines


def _per_controller_section(e, ctrls):
    """Success rate and mean metrics of each controller, over all and over successful episodes."""
    lines = ["## Results per controller", "",
             "Success = converged or steady (section 3.4), and split: converged (the error fell "
             "below the success threshold), steady (the error stopped changing above it: a "
             "stall the paper counts as success), failed (any other outcome). Means over all "
             "episodes (failures included, as the paper averages its trials), and in the second "
             "row of each controller over its successful episodes only.", ""]
    head = ["controller", "episodes", "success rate", "converged", "steady", "failed",
            "mean over"] + [style.METRIC_LABEL[k] for k in style.METRIC_NAMES]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for c in ctrls:
        t = e[e["controller"] == c]
        ok = t[t["success"]]
        converged = int((t["outcome"] == "converged").sum())
        steady = int((t["outcome"] == "steady").sum())
        row = [style.controller_name(c), str(len(t)), f"{t['success'].mean():.1%}",
               str(converged), str(steady), str(len(t) - converged - steady), "all"]
        row += [_fmt(float(t[k].mean())) for k in style.METRIC_NAMES]
        lines.append("| " + " | ".join(row) + " |")
        row = ["", "", "", "", "", "", f"{len(ok)} successful"]
        row += [_fmt(float(ok[k].mean())) if len(ok) else "\u2014" for k in style.METRIC_NAMES]
        lines.append("| " + " | ".join(row) + " |")
    lines.append("")
    return lines


def _steady_section(e, ctrls):
    """Where episodes ended steady, with the error they stalled at: halting tests convergence
    first, so a steady episode's final error is at or above the success threshold."""
    steady = e[e["outcome"] == "steady"]
    if not len(steady):
        return []
    lines = ["Steady episodes (counted as successes, but the error was not zeroed): the mean "
             "point error they stalled at, px.", "",
             "| controller | task | depth | steady | final error px: median | min | max | "
             "magnitudes |", "|---|---|---|---|---|---|---|---|"]
    for c in ctrls:
        for (task, depth), g in steady[steady["controller"] == c].groupby(["task", "depth"]):
            err = g["final_error_px"].astype(float)
            mags = sorted(set(g["magnitude"]))
            lines.append(f"| {style.controller_name(c)} | {style.task_title(task)} | "
                         f"{style.depth_name(depth)} | {len(g)} | {_fmt(float(err.median()))} | "
                         f"{_fmt(float(err.min()))} | {_fmt(float(err.max()))} | "
                         f"{_axis_text(mags, _unit(task))} |")
    lines.append("")
    return lines


def _success_by_depth_section(e, ctrls):
    """Success rate of each controller under each depth estimate, if the run has several."""
    depths = style.order_depths(set(e["depth"]))
    if len(depths) <= 1:
        return []
    lines = ["Success rate by depth estimation:", "",
             "| controller | " + " | ".join(style.depth_name(d) for d in depths) + " |",
             "|---|" + "---|" * len(depths)]
    for c in ctrls:
        t = e[e["controller"] == c]
        lines.append(f"| {style.controller_name(c)} | " + " | ".join(
            f"{t[t['depth'] == d]['success'].mean():.1%}" if (t["depth"] == d).any()
            else "\u2014" for d in depths) + " |")
    lines.append("")
    return lines


def _outcome_counts_section(e, ctrls):
    """How many episodes of each controller ended in each outcome that occurs in the run."""
    present = [o for o in style.OUTCOMES if (e["outcome"] == o).any()]
    lines = ["Outcome counts:", "",
             "| controller | " + " | ".join(present) + " |", "|---|" + "---|" * len(present)]
    for c in ctrls:
        t = e[e["controller"] == c]
        lines.append(f"| {style.controller_name(c)} | "
                     + " | ".join(str(int((t["outcome"] == o).sum())) for o in present) + " |")
    lines.append("")
    return lines


def _figures_section(figures):
    """The figures inline (PDFs as links), under one heading per section that has any."""
    if not figures:
        return []
    lines = ["## Figures", "",
             "Hatched cells (////) and open markers: some episodes of the cell failed; "
             "cross-hatched cells (xxxx) and red crosses: all failed "
             "(see docs/FIGURES.md in the vsbench repository).", ""]
    for section, items in figures:
        if not items:
            continue
        lines += [f"### {section}", ""]
        for rel, caption in items:
            if rel.endswith(".pdf"):
                lines += [f"[{caption}]({rel})", ""]
            else:
                lines += [f"![{caption}]({rel})", "", f"*{caption}*", ""]
    return lines


def write_readme(results, figures, path, mean="all"):
    """figures: list of (section title, [(file relative to the README, caption)])."""
    m, e = results.manifest, results.episodes
    spec = m.get("spec") if isinstance(m.get("spec"), dict) else {}
    ctrls = style.order_controllers(set(e["controller"]))
    lines = _heading_section(results.name, spec)
    lines += _what_was_run_section(m, e, spec, ctrls)
    lines += _gains_section(m.get("gains"))
    lines += _per_controller_section(e, ctrls)
    lines += _steady_section(e, ctrls)
    lines += _success_by_depth_section(e, ctrls)
    lines += _outcome_counts_section(e, ctrls)
    lines += _expectations_section(results.folder)
    lines += _figures_section(figures)
    text = "\n".join(lines).rstrip() + "\n"
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)
    return text
