"""Labels, units and the colour scheme shared by every figure (docs/FIGURES.md).

Colours are fixed per controller name and per depth mode, so the same controller or depth mode
has the same colour in every figure of every run. Names outside the tables get a colour from a
stable hash of the name (not from their position in a run), so they too stay consistent.
"""

import os
import sys
import zlib

from . import metrics

# vsplot reads the results contract through the vsbench package of this checkout
# (python/vsbench: the manifest's reader, the outcome words the build generates from the C++
# table), also when the package is not installed in the interpreter running it.
_PACKAGE_DIR = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                             os.pardir, os.pardir, "python"))
if _PACKAGE_DIR not in sys.path:
    sys.path.insert(0, _PACKAGE_DIR)
from vsbench.results import OUTCOMES as _OUTCOMES, SUCCESS_OUTCOMES as _SUCCESS  # noqa: E402

# The five metrics of the paper's section 3.2, in the paper's order of presentation, with the
# axis label (units in parentheses) used on every figure: the rows of the metric table with a
# figure position (metrics.py).
METRICS = [(m.name, m.label, m.text) for m in metrics.FIGURES]
METRIC_NAMES = [m[0] for m in METRICS]
# The metrics of the default figure set (vsplot --all draws every one): the remaining pixel
# error decides success and is the paper's first figure of every section.
DEFAULT_METRICS = ["final_error_px"]
METRIC_LABEL = {m[0]: m[1] for m in METRICS}
METRIC_TEXT = {m[0]: m[2] for m in METRICS}

# Outcome words of the contract (core/episode/outcome.h, in its order); success = converged or
# steady (paper, section 3.4).
OUTCOMES = list(_OUTCOMES)
SUCCESS_OUTCOMES = tuple(_SUCCESS)

# Controller display names and colours (colour-blind-safe Okabe-Ito palette).
CONTROLLER_NAME = {
    "ibvs": "IBVS",
    "hvs": "HVS",
    "2.5d": "2\u00bdD",
    "kd": "KD",
    "pcsh": "PC&SH",
}
CONTROLLER_COLOR = {
    "ibvs": "#0072B2",   # blue
    "hvs": "#E69F00",    # orange
    "2.5d": "#009E73",   # bluish green
    "kd": "#CC79A7",     # reddish purple
    "pcsh": "#D55E00",   # vermillion
}
# For controllers the table does not know (picked by a stable hash of the name).
EXTRA_COLORS = ["#56B4E9", "#F0E442", "#000000", "#8C564B", "#7F7F7F", "#17BECF", "#BCBD22",
                "#9467BD"]

# Depth-estimation modes (section 3.3): colour, marker and line style, fixed.
# Keys: the results' names (docs/RESULTS.md), which a spec writes true | goal | initial.
DEPTH_NAME = {"true_depth": "true depth", "goal_depth": "goal depth (constant)",
              "initial_depth": "initial depth (constant)"}
DEPTH_STYLE = {
    "true_depth": {"color": "#000000", "marker": "o", "linestyle": "-"},
    "goal_depth": {"color": "#0072B2", "marker": "s", "linestyle": "--"},
    "initial_depth": {"color": "#D55E00", "marker": "^", "linestyle": "-."},
}
EXTRA_MARKERS = ["D", "v", "P", "*", "h"]

# What a task's magnitude means (core/scene/task.h): axis label with units.
TASK_AXIS = {
    "optical_axis_rotation": "Rotation about the optical axis (deg)",
    "optical_axis_translation": "Translation along the optical axis (m)",
    "camera_y_rotation": "Rotation about the camera y axis (deg)",
    "feature_rotation": "Feature point rotation (deg)",
    "pose": "Task magnitude",
}
TASK_TITLE = {
    "optical_axis_rotation": "optical axis rotation",
    "optical_axis_translation": "optical axis translation",
    "camera_y_rotation": "rotation about the camera y axis",
    "feature_rotation": "feature point rotation",
    "pose": "explicit pose",
}

SIGMA_LABEL = "Pixel noise \u03c3 (px)"
SUCCESS_LABEL = "Success rate"

# How failures are drawn (docs/FIGURES.md).
PARTIAL_HATCH = "////"     # some episodes of the cell failed
FAILED_HATCH = "xxxx"      # every episode of the cell failed
HATCH_COLOR = "#FFFFFF"    # hatch strokes, on a dark outline
FAILED_MARKER_COLOR = "#C00000"
SUCCESS_CMAP = "RdYlGn"    # success-rate maps: red = all failed, green = all succeeded
METRIC_CMAP = "viridis"


def _stable_index(name, n):
    return zlib.crc32(name.encode("utf-8")) % n


def controller_name(c):
    return CONTROLLER_NAME.get(c, c)


def controller_color(c):
    if c in CONTROLLER_COLOR:
        return CONTROLLER_COLOR[c]
    return EXTRA_COLORS[_stable_index(c, len(EXTRA_COLORS))]


def depth_name(d):
    return DEPTH_NAME.get(d, f"{d} depth")


def depth_style(d):
    if d in DEPTH_STYLE:
        return dict(DEPTH_STYLE[d])
    return {"color": EXTRA_COLORS[_stable_index(d, len(EXTRA_COLORS))],
            "marker": EXTRA_MARKERS[_stable_index(d, len(EXTRA_MARKERS))], "linestyle": ":"}


def task_axis(t):
    return TASK_AXIS.get(t, f"{t} magnitude")


def magnitude_text(t, m):
    """A magnitude with its unit: degrees for rotations, metres for the translation task."""
    from .grids import fmt_num
    if t == "optical_axis_translation":
        return f"{fmt_num(m)} m"
    if t in TASK_AXIS and t != "pose":
        return f"{fmt_num(m)}\u00b0"
    return fmt_num(m)


def task_title(t):
    return TASK_TITLE.get(t, t.replace("_", " "))


def order_controllers(names):
    """The paper's order (IBVS, HVS, 2.5D, KD, PC&SH), then others alphabetically."""
    known = [c for c in CONTROLLER_NAME if c in names]
    return known + sorted(c for c in set(names) if c not in CONTROLLER_NAME)


def order_depths(names):
    known = [d for d in DEPTH_STYLE if d in names]
    return known + sorted(d for d in set(names) if d not in DEPTH_STYLE)


def apply_rcparams(mpl):
    """Paper-like defaults: serif text, thin lines, light grid."""
    mpl.rcParams.update({
        "font.family": "DejaVu Serif",
        "font.size": 9,
        "axes.titlesize": 10,
        "axes.labelsize": 9,
        "legend.fontsize": 8,
        "xtick.labelsize": 8,
        "ytick.labelsize": 8,
        "axes.grid": False,
        "grid.alpha": 0.3,
        "grid.linewidth": 0.5,
        "lines.linewidth": 1.3,
        "lines.markersize": 4.5,
        "axes.spines.top": False,
        "axes.spines.right": False,
        "savefig.dpi": 150,
        "hatch.linewidth": 0.6,
        "svg.fonttype": "none",
        "pdf.fonttype": 42,
    })
