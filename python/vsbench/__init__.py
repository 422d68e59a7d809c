"""vsbench from Python: run specs, load results, write control laws (docs/EXTENDING.md).

    import vsbench
    res = vsbench.run("specs/examples/quickstart.yaml", out="results", force=True)
    res.summary.groupby("controller").success_rate.mean()

A control law in Python is a class with __init__(options), reset(goal), command(obs, goal)
(vsbench.law); a spec names it as `python: "file.py:Class"`.
"""

from .law import Goal, Intrinsics, Numerical, Observation, Options
from .results import OUTCOMES, Results, load
from .runner import RunError, SpecError, run, validate, vsrun_path

__all__ = ["run", "load", "validate", "Results", "Numerical", "SpecError", "RunError",
           "Goal", "Observation", "Options", "Intrinsics", "OUTCOMES", "vsrun_path"]
