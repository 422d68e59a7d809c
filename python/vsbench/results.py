"""Reading a results folder into pandas: ``vsbench.load(folder)``.

The columns are the results contract (README.md, "Results"); the dtypes are fixed here rather
than guessed by pandas, so that seeds (64-bit unsigned) keep every digit, a name such as "NA"
stays the word it is (plain ``pd.read_csv`` already reads depth as strings: the depth modes are
written true_depth, goal_depth, initial_depth), and outcome
is a category with every outcome word in a fixed order (also the ones that did not occur), so
that counts and figures line up across runs.
"""

import json
import os

import numpy as np
import pandas as pd

# core/episode/outcome.cpp, in its order (the summary's n_<outcome> columns follow it too).
OUTCOMES = ["converged", "steady", "timeout", "retreat", "depth", "excursion", "joint_limit",
            "feature_lost", "unreachable", "numerical"]
OUTCOME_DTYPE = pd.CategoricalDtype(OUTCOMES)

# Grid and identity columns; every other column is a float64 metric (integers where noted).
_KEY_DTYPES = {"controller": str, "task": str, "depth": str, "magnitude": "float64",
               "sigma_px": "float64"}
EPISODE_DTYPES = {**_KEY_DTYPES, "trial": "int64", "seed": "uint64", "outcome": str,
                  "iterations": "int64", "wall_us": "int64"}
SUMMARY_DTYPES = {**_KEY_DTYPES, "n": "int64", **{f"n_{o}": "int64" for o in OUTCOMES}}


class Results:
    """One results folder: ``episodes`` and ``summary`` (DataFrames), ``manifest`` (dict),
    ``expectations`` (DataFrame or None), ``folder`` (path)."""

    def __init__(self, folder, episodes, summary, manifest, expectations):
        self.folder = folder
        self.episodes = episodes
        self.summary = summary
        self.manifest = manifest
        self.expectations = expectations

    @property
    def name(self):
        return self.manifest.get("name", os.path.basename(os.path.normpath(self.folder)))

    @property
    def target_points_m(self):
        """The target's points as vsrun wrote them (manifest.json's target.points_m): an
        N x 3 array, metres, in the target frame (the goal camera's axes, its origin
        spec.target.depth_m along the optical axis), in the order of the features (u0, v0, ...).
        ValueError when the manifest has none, or points that are not [x, y, z] numbers."""
        target = self.manifest.get("target")
        points = target.get("points_m") if isinstance(target, dict) else None
        good = isinstance(points, list) and len(points) > 0 and all(
            isinstance(p, list) and len(p) == 3
            and all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in p)
            for p in points)
        P = np.array(points, dtype=float) if good else None
        if P is None or not np.isfinite(P).all():
            raise ValueError(f"{os.path.join(self.folder, 'manifest.json')}: target.points_m is "
                             "not a list of [x, y, z] points (metres), as vsrun writes them")
        return P

    def trajectory(self, filename):
        """A recorded trajectory (trajectories/<filename>) as a DataFrame."""
        return pd.read_csv(os.path.join(self.folder, "trajectories", filename))

    def __repr__(self):
        return (f"<vsbench.Results {self.name!r}: {len(self.episodes)} episodes, "
                f"{len(self.summary) if self.summary is not None else 0} cells, {self.folder}>")


def _read(path, dtypes):
    header = pd.read_csv(path, nrows=0).columns
    # Metrics not named above are floats; "n_..." counts are integers.
    types = {c: dtypes.get(c, "int64" if c.startswith("n_") else "float64") for c in header}
    # No NA parsing: the contract writes no empty cells, and a controller or task name such as
    # "null"/"NA" must stay the word it is.
    df = pd.read_csv(path, dtype=types, keep_default_na=False, na_filter=False)
    if "outcome" in df.columns:
        unknown = sorted(set(df["outcome"]) - set(OUTCOMES))
        if unknown:
            raise ValueError(f"{path}: unknown outcome(s) {unknown} (expected one of {OUTCOMES})")
        df["outcome"] = df["outcome"].astype(OUTCOME_DTYPE)
    return df


def load(folder):
    """Reads ``folder`` (a results folder written by vsrun or vsbench.run)."""
    folder = os.fspath(folder)
    episodes_csv = os.path.join(folder, "episodes.csv")
    if not os.path.isfile(episodes_csv):
        raise FileNotFoundError(f"{folder}: not a results folder (no episodes.csv)")
    episodes = _read(episodes_csv, EPISODE_DTYPES)
    summary_csv = os.path.join(folder, "summary.csv")
    summary = _read(summary_csv, SUMMARY_DTYPES) if os.path.isfile(summary_csv) else None
    manifest = {}
    if os.path.isfile(os.path.join(folder, "manifest.json")):
        with open(os.path.join(folder, "manifest.json")) as f:
            manifest = json.load(f)
    expectations = None
    if os.path.isfile(os.path.join(folder, "expectations.csv")):
        expectations = pd.read_csv(os.path.join(folder, "expectations.csv"), dtype=str,
                                   keep_default_na=False)
    return Results(folder, episodes, summary, manifest, expectations)
