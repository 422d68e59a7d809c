"""vsbench from Python: run specs, load results, write control laws (docs/EXTENDING.md).

    import vsbench
    res = vsbench.run("specs/examples/quickstart.yaml", out="results", force=True)
    res.summary.groupby("controller").success_rate.mean()
    res.plot.success(); res.recorded; res.animate(res.recorded[0])   # figures (matplotlib)
    vsbench.read_manifest("results/quickstart/manifest.json")   # checked against vsrun's format

A control law in Python is a class with __init__(options), reset(goal), command(obs, goal)
(vsbench.law); a spec names it as `python: "file.py:Class"`.
"""

from .law import Goal, Intrinsics, Numerical, Observation, Options
from .runner import RunError, SpecError, run, validate, vsrun_path


def __getattr__(name):
    if name == "__version__":   # vsrun's version, as the build wrote it (python/contract_gen.cpp)
        from .manifest import _contract
        return _contract.VERSION
    # pandas (and the build's vsbench._contract) are imported on first use of the results API,
    # not by vsrun's embedded interpreter, which imports vsbench only for the law's types.
    if name in ("OUTCOMES", "SUCCESS_OUTCOMES", "Results", "load"):
        from . import results
        return getattr(results, name)
    if name in ("read_manifest", "ManifestError", "MANIFEST_VERSION"):
        from . import manifest
        return getattr(manifest, name)
    raise AttributeError(f"module 'vsbench' has no attribute {name!r}")

__all__ = ["run", "load", "read_manifest", "validate", "Results", "Numerical", "SpecError",
           "RunError", "ManifestError", "MANIFEST_VERSION",
           "Goal", "Observation", "Options", "Intrinsics", "OUTCOMES", "SUCCESS_OUTCOMES",
           "vsrun_path", "__version__"]


def __dir__():
    # The names loaded on first use (__getattr__) too, so that tab completion offers them.
    return sorted(set(globals()) | set(__all__))
