"""Labels, units and the colour scheme shared by every figure (docs/FIGURES.md).

The five laws and the depth modes have fixed colours, the same in every figure of every run.
Every other law of a run gets a colour of the palette no other law of the run holds (RunStyle:
the one its name hashes to when free, so it mostly keeps it across runs).
"""

import zlib

from . import metrics
from .. import manifest as _manifest  # noqa: F401  first: what to do when the build has not run
from .._contract import OUTCOMES as _OUTCOMES, SUCCESS_OUTCOMES as _SUCCESS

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
# The colours of every other law of a run, after the five's: Okabe-Ito's remaining three, then
# distinct hues of Tableau 20 and Paul Tol's palettes, none close to the five's or to another.
# A run of up to 5 + len(EXTRA_COLORS) = 16 laws gets no colour twice (assign_colors).
EXTRA_COLORS = ["#56B4E9", "#F0E442", "#000000", "#8C564B", "#7F7F7F", "#17BECF", "#BCBD22",
                "#9467BD", "#882255", "#44AA99", "#999933", "#AA4499"]
PALETTE = list(CONTROLLER_COLOR.values()) + EXTRA_COLORS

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
STEADY_HATCH = "...."      # successes that are steady: the error stalled above the threshold
FAILED_HATCH = "xxxx"      # every episode of the cell failed
HATCH_COLOR = "#FFFFFF"    # hatch strokes, on a dark outline
FAILED_MARKER_COLOR = "#C00000"
SUCCESS_CMAP = "RdYlGn"    # success-rate maps: red = all failed, green = all succeeded
METRIC_CMAP = "viridis"


def _stable_index(name, n):
    return zlib.crc32(name.encode("utf-8")) % n


class RunStyle:
    """The names and colours of one run's laws: the five keep theirs (CONTROLLER_NAME,
    CONTROLLER_COLOR); every other law takes the EXTRA_COLORS entry its name hashes to, or the
    next one no law of the run holds, so no two laws of a run share a colour (while the palette
    lasts) and a law keeps its colour across runs unless another claimed it first.
    display_names / colors: the spec's own (a name or a colour per law), taking precedence."""

    def __init__(self, controllers=(), display_names=None, colors=None):
        self.names = dict(display_names or {})
        self.colors = dict(colors or {})
        self.order = []
        taken = {self.colors[c] for c in self.colors} | {
            CONTROLLER_COLOR[c] for c in controllers if c in CONTROLLER_COLOR}
        for c in sorted(set(controllers) - set(self.colors) - set(CONTROLLER_COLOR)):
            free = [k for k in EXTRA_COLORS if k not in taken] or EXTRA_COLORS
            start = _stable_index(c, len(EXTRA_COLORS))
            pick = next((EXTRA_COLORS[(start + i) % len(EXTRA_COLORS)]
                         for i in range(len(EXTRA_COLORS))
                         if EXTRA_COLORS[(start + i) % len(EXTRA_COLORS)] in free), free[0])
            self.colors[c] = pick
            taken.add(pick)

    def name(self, c):
        return self.names.get(c) or CONTROLLER_NAME.get(c, c)

    def color(self, c):
        if c in self.colors:
            return self.colors[c]
        if c in CONTROLLER_COLOR:
            return CONTROLLER_COLOR[c]
        return EXTRA_COLORS[_stable_index(c, len(EXTRA_COLORS))]


# The run being drawn (set_run): every figure's names and colours come from it.
_RUN = RunStyle()


def set_run(controllers, display_names=None, colors=None):
    """Take the names and colours of the run's laws (vsplot and Results.plot call it once a
    results folder is read, before drawing): RunStyle."""
    global _RUN
    _RUN = RunStyle(controllers, display_names, colors)
    return _RUN


def run_style_of(manifest, controllers):
    """The RunStyle of a results folder's laws. The spec's own names and colours per entry
    (display_name:, color:) would be read here from manifest["spec"]["controllers"]."""
    return set_run(controllers)


def controller_name(c):
    return _RUN.name(c)


def controller_color(c):
    return _RUN.color(c)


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
    """The order chosen for the run (prefer_order: vsplot --controllers), then the paper's
    (IBVS, HVS, 2.5D, KD, PC&SH), then the others alphabetically."""
    first = [c for c in _RUN.order if c in names]
    known = [c for c in CONTROLLER_NAME if c in names and c not in first]
    return first + known + sorted(c for c in set(names) if c not in CONTROLLER_NAME
                                  and c not in first)


def prefer_order(controllers):
    """Draw these controllers first, in this order, in every figure of the run."""
    _RUN.order = list(controllers)


def choose_controllers(available, requested=None):
    """The controllers a figure draws, in its panel order: `requested` as given (a name or a
    list of names), or every one of `available` in order_controllers' order. ValueError naming
    the controllers there are when a requested one is not among them."""
    if requested is None or (not isinstance(requested, str) and len(requested) == 0):
        return order_controllers(available)
    requested = [requested] if isinstance(requested, str) else list(requested)
    unknown = [c for c in requested if c not in available]
    if unknown:
        raise ValueError(f"no controller {', '.join(map(repr, unknown))} in these results "
                         f"(there are: {', '.join(order_controllers(available))})")
    return list(dict.fromkeys(requested))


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
