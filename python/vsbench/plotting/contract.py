"""Reading a results folder through the results contract (docs/ARCHITECTURE.md, "Results") only.

Extra columns and keys are tolerated; a missing file, a missing required column, or values
outside the contract raise ContractError, which the command line turns into exit code 2.
"""

import math
import os
import re
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from . import metrics, style
from ..manifest import ManifestError, read_manifest

# Required: the identification columns, the paper's figure metrics and the wall time; the other
# metrics of the table (metrics.py) are checked to be numeric when present.
EPISODE_COLUMNS = (["controller", "task", "magnitude", "depth", "sigma_px", "trial", "seed",
                    "outcome"]
                   + [m.name for m in metrics.ALL if m.figure or m.name == "wall_us"])
SUMMARY_KEYS = ["controller", "task", "magnitude", "depth", "sigma_px", "n", "success_rate"]
# A trajectory holds u, v, gu, gv for each of the target's points, 0..N-1 (N >= 4: the paper's
# square is 4); TRAJECTORY_COLUMNS are those of the first four and the rest.
def point_columns(n):
    return ([f"{a}{i}" for i in range(n) for a in ("u", "v")]
            + [f"g{a}{i}" for i in range(n) for a in ("u", "v")])


def point_count(traj):
    """The number of target points a trajectory holds: its u0, u1, ... columns."""
    n = 0
    while f"u{n}" in traj.columns:
        n += 1
    return n


TRAJECTORY_COLUMNS = (["iteration", "mean_error_px"] + point_columns(4)
                      + ["vx", "vy", "vz", "wx", "wy", "wz", "tx", "ty", "tz", "rx", "ry", "rz"])
JOINT_COLUMNS = [f"q{i}" for i in range(1, 7)]

# Grid coordinates are read from text and compared as numbers: round so that 0.1 written as
# "0.1" and "0.10000000000000001" fall into the same cell.
KEY_DECIMALS = 9


class ContractError(Exception):
    """The folder is not a results folder, or breaks the contract."""


@dataclass
class TrajectoryRef:
    path: str
    controller: str
    task: str
    magnitude: float
    depth: str
    sigma_px: float
    trial: int
    data: pd.DataFrame = None   # the trajectory, once read (load_results reads every one)

    @property
    def stem(self):
        return os.path.splitext(os.path.basename(self.path))[0]

    def key(self):
        """The episode without the controller (Fig. 1 compares controllers on one episode)."""
        return (self.task, self.magnitude, self.depth, self.sigma_px, self.trial)


@dataclass
class Results:
    folder: str
    manifest: dict
    episodes: pd.DataFrame
    summary: pd.DataFrame = None
    trajectories: list = field(default_factory=list)
    # poses.csv (tasks random_pose and poses): per magnitude (the pose's index) the initial
    # rotation angle (deg, the axis-angle's norm) and translation distance (m) of the camera.
    poses: pd.DataFrame = None

    @property
    def name(self):
        return str(self.manifest.get("name") or os.path.basename(os.path.normpath(self.folder)))


def _read_csv(path, what):
    try:
        df = pd.read_csv(path, dtype={"controller": str, "task": str, "depth": str,
                                      "outcome": str})
    except pd.errors.EmptyDataError:
        raise ContractError(f"{path}: empty file (expected a header and one row per {what})")
    except (pd.errors.ParserError, UnicodeDecodeError) as e:
        raise ContractError(f"{path}: not a CSV file ({e})")
    df.columns = [str(c).strip() for c in df.columns]
    return df


def _require_columns(df, columns, path):
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise ContractError(f"{path}: missing required column(s): {', '.join(missing)} "
                            f"(the results contract requires: {', '.join(columns)})")


def _require_numeric(df, columns, path):
    for c in columns:
        try:
            df[c] = pd.to_numeric(df[c], errors="raise")
        except (ValueError, TypeError):
            bad = df[c][pd.to_numeric(df[c], errors="coerce").isna() & df[c].notna()]
            first = bad.iloc[0] if len(bad) else "?"
            raise ContractError(f"{path}: column '{c}' must be numeric (found {first!r})")


def load_manifest(folder):
    """manifest.json, read by vsbench.read_manifest: the format version and the keys of vsrun's
    reader (core/results/manifest.h)."""
    path = os.path.join(folder, "manifest.json")
    if not os.path.isfile(path):
        raise ContractError(f"{folder}: not a results folder (no manifest.json)")
    try:
        manifest = read_manifest(path)
    except ManifestError as e:
        raise ContractError(str(e)) from None
    _check_target_points(manifest, path)
    return manifest


def load_episodes(folder):
    path = os.path.join(folder, "episodes.csv")
    if not os.path.isfile(path):
        raise ContractError(f"{folder}: not a results folder (no episodes.csv)")
    df = _read_csv(path, "episode")
    _require_columns(df, EPISODE_COLUMNS, path)
    if df.empty:
        raise ContractError(f"{path}: no episodes")
    _require_numeric(df, ["magnitude", "sigma_px", "trial"]
                     + [m.name for m in metrics.ALL if m.name in df.columns], path)
    bad = sorted(set(df["outcome"].astype(str)) - set(style.OUTCOMES))
    if bad:
        raise ContractError(f"{path}: unknown outcome(s) {', '.join(bad)} "
                            f"(expected one of {', '.join(style.OUTCOMES)})")
    for c in ("controller", "task", "depth", "outcome"):
        df[c] = df[c].astype(str).str.strip()
    df["magnitude"] = df["magnitude"].astype(float).round(KEY_DECIMALS)
    df["sigma_px"] = df["sigma_px"].astype(float).round(KEY_DECIMALS)
    df["success"] = df["outcome"].isin(style.SUCCESS_OUTCOMES)
    return df


def load_summary(folder):
    """summary.csv, validated when present (figures aggregate episodes.csv themselves)."""
    path = os.path.join(folder, "summary.csv")
    if not os.path.isfile(path):
        return None
    df = _read_csv(path, "grid cell")
    cols = SUMMARY_KEYS + [f"n_{o}" for o in style.OUTCOMES]
    for m in style.METRIC_NAMES:
        cols += [f"mean_{m}", f"std_{m}"]
    _require_columns(df, cols, path)
    return df


# The depth names end in _depth (true_depth, goal_depth, initial_depth).
_TRAJ_NAME = re.compile(r"^(?P<head>.+)_(?P<mag>[^_]+)_(?P<depth>[^_]+_depth)_(?P<sigma>[^_]+)"
                        r"_(?P<trial>[0-9]+)$")


def parse_trajectory_name(path, controllers, tasks):
    """<controller>_<task>_<magnitude>_<depth>_<sigma>_<trial>.csv; the controller and task are
    told apart with the names that occur in episodes.csv (task names contain underscores)."""
    stem = os.path.splitext(os.path.basename(path))[0]
    m = _TRAJ_NAME.match(stem)
    if not m:
        raise ContractError(f"{path}: trajectory file name is not "
                            "<controller>_<task>_<magnitude>_<depth>_<sigma>_<trial>.csv")
    head = m.group("head")
    controller = task = None
    for c in sorted(controllers, key=len, reverse=True):
        if head.startswith(c + "_") and head[len(c) + 1:] in tasks:
            controller, task = c, head[len(c) + 1:]
            break
    if controller is None:
        controller, _, task = head.partition("_")
    try:
        mag = round(float(m.group("mag")), KEY_DECIMALS)
        sigma = round(float(m.group("sigma")), KEY_DECIMALS)
    except ValueError:
        raise ContractError(f"{path}: magnitude and sigma in the file name must be numbers")
    return TrajectoryRef(path, controller, task, mag, m.group("depth"), sigma,
                         int(m.group("trial")))


def load_trajectory(ref):
    if ref.data is not None:
        return ref.data
    df = _read_csv(ref.path, "iteration")
    _require_columns(df, TRAJECTORY_COLUMNS, ref.path)
    n = point_count(df)
    _require_columns(df, point_columns(n), ref.path)
    cols = (TRAJECTORY_COLUMNS + [c for c in point_columns(n) if c not in TRAJECTORY_COLUMNS]
            + [q for q in JOINT_COLUMNS if q in df.columns])
    _require_numeric(df, cols, ref.path)
    return df


POSE_COLUMNS = ["magnitude", "tx_m", "ty_m", "tz_m", "theta_ux_deg", "theta_uy_deg",
                "theta_uz_deg"]


def load_poses(folder):
    """poses.csv when present: magnitude, rotation_deg and translation_m per pose."""
    path = os.path.join(folder, "poses.csv")
    if not os.path.isfile(path):
        return None
    df = _read_csv(path, "pose")
    _require_columns(df, POSE_COLUMNS, path)
    _require_numeric(df, POSE_COLUMNS, path)
    return pd.DataFrame({
        "magnitude": df["magnitude"].astype(float).round(KEY_DECIMALS),
        "rotation_deg": np.sqrt((df[["theta_ux_deg", "theta_uy_deg", "theta_uz_deg"]] ** 2)
                                .sum(axis=1)),
        "translation_m": np.sqrt((df[["tx_m", "ty_m", "tz_m"]] ** 2).sum(axis=1))})


def load_results(folder):
    if not os.path.isdir(folder):
        raise ContractError(f"{folder}: no such folder")
    manifest = load_manifest(folder)
    episodes = load_episodes(folder)
    summary = load_summary(folder)
    trajs = []
    tdir = os.path.join(folder, "trajectories")
    if os.path.isdir(tdir):
        controllers = set(episodes["controller"])
        tasks = set(episodes["task"])
        for fn in sorted(os.listdir(tdir)):
            if fn.endswith(".csv"):
                ref = parse_trajectory_name(os.path.join(tdir, fn), controllers, tasks)
                # Read now, so that a broken file is refused before any figure is written.
                ref.data = load_trajectory(ref)
                n = point_count(ref.data)
                if n != len(manifest["target"]["points_m"]):
                    raise ContractError(
                        f"{ref.path}: {n} points, but {folder}/manifest.json's target has "
                        f"{len(manifest['target']['points_m'])}: not the results of one run")
                trajs.append(ref)
    # The names and colours of this run's laws, for every figure drawn from it (style.RunStyle).
    style.run_style_of(manifest, set(episodes["controller"]))
    return Results(folder=folder, manifest=manifest, episodes=episodes, summary=summary,
                   trajectories=trajs, poses=load_poses(folder))


def scene(results):
    """The target and the image of the run, for the episode figures: the target's points as
    vsrun wrote them (manifest.json's target.points_m, checked by load_manifest), where the
    resolved spec places them (target.depth_m) and whether they are the paper's square (no
    target.square, circle or points); the image size of the resolved spec."""
    from .figures import Scene
    spec = results.manifest.get("spec") if isinstance(results.manifest.get("spec"), dict) else {}
    target = spec.get("target") if isinstance(spec.get("target"), dict) else {}
    camera = spec.get("camera") if isinstance(spec.get("camera"), dict) else {}
    size = camera.get("image_size_px") or [0, 0]
    try:
        return Scene(depth_m=float(target.get("depth_m", 1.4)),
                     image_size_px=(int(size[0]), int(size[1])),
                     points_target_m=np.array(results.manifest["target"]["points_m"], float),
                     paper_square=not any(k in target for k in ("square", "circle", "points")))
    except (TypeError, ValueError, IndexError):
        raise ContractError(f"{results.folder}/manifest.json: spec.target.depth_m or "
                            "spec.camera.image_size_px is not numeric")


def _check_target_points(manifest, path):
    """manifest.json's target.points_m: the target's points (target frame, metres, the
    features' order), at least one, each three finite numbers."""
    target = manifest.get("target")
    points = target.get("points_m") if isinstance(target, dict) else None
    good = isinstance(points, list) and len(points) > 0
    for p in points if good else []:
        good = (isinstance(p, list) and len(p) == 3
                and all(isinstance(c, (int, float)) and not isinstance(c, bool)
                        and math.isfinite(c) for c in p))
        if not good:
            break
    if not good:
        raise ContractError(f"{path}: target.points_m is not a list of [x, y, z] points (metres), "
                            "as vsrun writes the target's points")


def episode_row(results, ref):
    """The episodes.csv row of a recorded trajectory, or None."""
    e = results.episodes
    sel = e[(e["controller"] == ref.controller) & (e["task"] == ref.task)
            & np.isclose(e["magnitude"], ref.magnitude) & (e["depth"] == ref.depth)
            & np.isclose(e["sigma_px"], ref.sigma_px) & (e["trial"] == ref.trial)]
    return None if sel.empty else sel.iloc[0]
