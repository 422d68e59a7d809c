"""vsbench from Python: run specs, load results, write control laws (docs/EXTENDING.md).

    import vsbench
    res = vsbench.run("specs/examples/quickstart.yaml", out="results", force=True)
    res.summary.groupby("controller").success_rate.mean()

A control law in Python is a class with __init__(options), reset(goal), command(obs, goal)
(vsbench.law); a spec names it as `python: "file.py:Class"`.
"""

from .law import Goal, Intrinsics, Numerical, Observation, Options
from .runner import RunError, SpecError, run, validate, vsrun_path


def __getattr__(name):
    # pandas is imported on first use of the results API, not by vsrun's embedded
    # interpreter, which imports vsbench only for the law's types.
    if name in ("OUTCOMES", "Results", "load"):
        from . import results
        return getattr(results, name)
    raise AttributeError(f"module 'vsbench' has no attribute {name!r}")

__all__ = ["run", "load", "validate", "Results", "Numerical", "SpecError", "RunError",
           "Goal", "Observation", "Options", "Intrinsics", "OUTCOMES", "vsrun_path"]
