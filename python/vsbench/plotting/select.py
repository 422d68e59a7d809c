"""Choosing from a results folder by name, for vsbench.Results: a wrong name is a ValueError
naming what there is. Needs pandas only (no matplotlib): Results.recorded and .trajectory use it.
"""

import os


def one_of(what, value, choices):
    """value when it is among choices, else ValueError listing them."""
    choices = list(choices)
    if value not in choices:
        raise ValueError(f"no {what} {value!r} in these results (there are: "
                         f"{', '.join(map(str, choices))})")
    return value


SELECTORS = ("controller", "task", "magnitude", "depth", "sigma_px", "trial")


def _matches(ref, key, value):
    have = getattr(ref, key)
    if key == "depth" and not str(value).endswith("_depth"):
        value = f"{value}_depth"   # true, goal, initial as a spec writes them
    if isinstance(have, float):
        return abs(have - float(value)) < 1e-9
    return have == value


def recorded_episode(results, episode=None, **selectors):
    """The recorded episode (a contract.TrajectoryRef) named by its stem (the name vsplot
    prints: <controller>_<task>_<mag>_<depth>_<sigma>_<trial>, with or without .csv) or picked
    by selectors (controller=, task=, magnitude=, depth=, sigma_px=, trial=): exactly one, else
    ValueError listing the recorded ones."""
    refs = results.trajectories
    if not refs:
        raise ValueError(f"{results.folder}: no recorded episodes (trajectories/*.csv; see "
                         "`record:` in docs/SPEC.md)")
    if episode is not None:
        stem = os.path.basename(os.fspath(episode))
        stem = stem[:-4] if stem.endswith(".csv") else stem
        found = [r for r in refs if r.stem == stem]
        what = repr(stem)
    else:
        unknown = sorted(set(selectors) - set(SELECTORS))
        if unknown:
            raise ValueError(f"unknown selector(s) {', '.join(unknown)} (there are: "
                             f"{', '.join(SELECTORS)})")
        found = [r for r in refs if all(_matches(r, k, v) for k, v in selectors.items())]
        what = ", ".join(f"{k}={v!r}" for k, v in selectors.items()) or "(no selector)"
    if len(found) != 1:
        head = f"no recorded episode {what}" if not found else \
            f"{len(found)} recorded episodes match {what}: name one"
        raise ValueError(f"{head} (recorded: {', '.join(r.stem for r in (found or refs))})")
    return found[0]
