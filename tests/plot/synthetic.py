"""A synthetic results folder written to the results contract (docs/ARCHITECTURE.md, "Results").

Failures are placed deterministically so the tests can check how they are drawn:
- ibvs: every episode with magnitude >= FAIL_ALL_FROM fails (outcome "retreat");
  at magnitude == FAIL_SOME_AT, trial 0 fails ("timeout") when sigma_px >= 0.4.
- every other controller succeeds everywhere.
Metric values follow smooth made-up laws; they are not physics, only plausible shapes.

Run as a script to write a demo folder: python synthetic.py OUTDIR
"""

import csv
import json
import math
import os
import sys

OUTCOMES = ["converged", "steady", "timeout", "retreat", "depth", "excursion", "joint_limit",
            "feature_lost", "unreachable", "numerical"]
METRICS = ["iterations", "final_error_px", "max_feature_radius_px", "max_camera_distance_m",
           "max_camera_rotation_deg"]
EPISODE_HEADER = ["controller", "task", "magnitude", "depth", "sigma_px", "trial", "seed",
                  "outcome", "iterations", "final_error_px", "max_feature_radius_px",
                  "max_camera_distance_m", "max_camera_rotation_deg", "wall_us",
                  "final_true_error_px"]   # an extra column: readers must tolerate it
FAIL_ALL_FROM = 180.0
FAIL_SOME_AT = 150.0
F_PX = 780.0
HALF = 0.1
Z_GOAL = 1.4


def fmt(x):
    s = f"{x:.6g}"
    return "0" if s == "-0" else s


def episode(controller, task, mag, depth, sigma, trial):
    fail_all = controller == "ibvs" and mag >= FAIL_ALL_FROM
    fail_some = controller == "ibvs" and mag == FAIL_SOME_AT and trial == 0 and sigma >= 0.4
    k = {"ibvs": 1.0, "2.5d": 1.3, "hvs": 1.1, "kd": 1.2, "pcsh": 0.9}.get(controller, 1.0)
    dk = {"true_depth": 1.0, "goal_depth": 1.15, "initial_depth": 1.6}.get(depth, 1.0)
    jitter = 0.03 * math.sin(1.7 * trial + mag)
    if fail_all:
        return dict(outcome="retreat", iterations=12 + trial, final_error_px=79.0 + mag / 10,
                    max_feature_radius_px=95.0, max_camera_distance_m=10.2,
                    max_camera_rotation_deg=mag)
    if fail_some:
        return dict(outcome="timeout", iterations=300, final_error_px=4.0 + sigma,
                    max_feature_radius_px=110.0, max_camera_distance_m=2.5,
                    max_camera_rotation_deg=mag)
    it = round(k * dk * (25 + mag / 6) * (1 + 1.5 * sigma) * (1 + jitter))
    return dict(outcome="converged" if sigma < 0.5 else "steady", iterations=it,
                final_error_px=0.5 + 0.4 * sigma + abs(jitter),
                max_feature_radius_px=79.2 + (mag / 10) * k,
                max_camera_distance_m=(0.002 if controller != "ibvs" else 0.01) * mag * dk,
                max_camera_rotation_deg=mag * (1 + jitter / 10))


def trajectory_rows(mag_deg, controller, n=40, joints=False):
    """Goal = square of corners (+-HALF, +-HALF) at Z_GOAL; start = goal rotated by mag about
    the optical axis; the rotation decays exponentially (IBVS also retreats and returns)."""
    goal = [(-HALF, -HALF), (HALF, -HALF), (HALF, HALF), (-HALF, HALF)]
    rows = []
    tau = 8.0
    for it in range(n):
        a = math.radians(mag_deg) * math.exp(-it / tau)
        tz = (0.4 * math.radians(mag_deg) * math.exp(-it / tau) * (1 - math.exp(-it / 3))
              if controller == "ibvs" else 0.0)
        z = Z_GOAL + tz
        feats = []
        for (x, y) in goal:
            xr = math.cos(a) * x - math.sin(a) * y
            yr = math.sin(a) * x + math.cos(a) * y
            feats += [F_PX * xr / z, F_PX * yr / z]
        gfeats = []
        for (x, y) in goal:
            gfeats += [F_PX * x / Z_GOAL, F_PX * y / Z_GOAL]
        err = sum(math.hypot(feats[2 * i] - gfeats[2 * i], feats[2 * i + 1] - gfeats[2 * i + 1])
                  for i in range(4)) / 4
        wz = -a / tau
        row = [it, err] + feats + gfeats + [0.0, 0.0, -tz / tau, 0.0, 0.0, wz,
                                            0.0, 0.0, -tz, 0.0, 0.0, a]
        if joints:
            row += [0.1 * j * math.exp(-it / tau) for j in range(1, 7)]
        rows.append(row)
    return rows


TRAJ_HEADER = (["iteration", "mean_error_px"]
               + [f"{a}{i}" for i in range(4) for a in ("u", "v")]
               + [f"g{a}{i}" for i in range(4) for a in ("u", "v")]
               + ["vx", "vy", "vz", "wx", "wy", "wz", "tx", "ty", "tz", "rx", "ry", "rz"])


def write_results(folder, controllers=("ibvs", "2.5d"), task="optical_axis_rotation",
                  magnitudes=(30, 60, 90, 120, 150, 180, 210), sigmas=(0.0, 0.2, 0.4, 0.6, 0.8),
                  depths=("true_depth", "goal_depth"), trials=3, record=((60, "true_depth", 0.0, 0),),
                  joints=False, name="synthetic"):
    os.makedirs(os.path.join(folder, "trajectories"), exist_ok=True)
    eps = []
    for c in controllers:
        for m in magnitudes:
            for d in depths:
                for s in sigmas:
                    for t in range(trials):
                        r = episode(c, task, float(m), d, float(s), t)
                        r.update(controller=c, task=task, magnitude=fmt(m), depth=d,
                                 sigma_px=fmt(s), trial=t, seed=2003 + t, wall_us=150,
                                 final_true_error_px=r["final_error_px"] * 0.9)
                        r["_m"], r["_s"] = float(m), float(s)
                        eps.append(r)
    with open(os.path.join(folder, "episodes.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(EPISODE_HEADER)
        for r in eps:
            w.writerow([r[k] for k in EPISODE_HEADER])
    # summary.csv, one row per cell, as the contract describes.
    head = ["controller", "task", "magnitude", "depth", "sigma_px", "n", "success_rate"]
    for mname in METRICS:
        head += [f"mean_{mname}", f"std_{mname}"]
    head += [f"n_{o}" for o in OUTCOMES]
    cells = {}
    for r in eps:
        cells.setdefault((r["controller"], r["task"], r["magnitude"], r["depth"], r["sigma_px"]),
                         []).append(r)
    with open(os.path.join(folder, "summary.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(head)
        for key, rs in cells.items():
            n = len(rs)
            succ = sum(r["outcome"] in ("converged", "steady") for r in rs) / n
            row = list(key) + [n, succ]
            for mname in METRICS:
                v = [float(r[mname]) for r in rs]
                mu = sum(v) / n
                row += [mu, math.sqrt(sum((x - mu) ** 2 for x in v) / n)]
            row += [sum(r["outcome"] == o for r in rs) for o in OUTCOMES]
            w.writerow(row)
    for c in controllers:
        for (m, d, s, t) in record:
            rows = trajectory_rows(float(m), c, joints=joints)
            header = TRAJ_HEADER + ([f"q{j}" for j in range(1, 7)] if joints else [])
            fn = f"{c}_{task}_{fmt(m)}_{d}_{fmt(s)}_{t}.csv"
            with open(os.path.join(folder, "trajectories", fn), "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(header)
                w.writerows(rows)
    manifest = {
        "name": name,
        "spec": {"name": name, "paper": "4.1", "description": "Synthetic results for vsplot tests.",
                 "task": {"kind": task, "magnitudes": list(magnitudes)},
                 "controllers": list(controllers), "depth": list(depths),
                 "noise": {"sigma_px": list(sigmas), "trials": trials},
                 "plant": {"kind": "kinematic"}, "seed": 2003},
        "spec_sha256": "0" * 64,
        "version": "0.1.0-synthetic",
        "gains": {c: [0.1, 0.1, 0.1, 0.08, 0.08, 0.08] for c in controllers},
        "threads": 2,
        "episodes": len(eps),
        "wall_s": 0.5,
        # The paper's square of the default target (half side 0.1 m), as vsrun writes it.
        "target": {"points_m": [[-0.1, -0.1, 0.0], [0.1, -0.1, 0.0], [0.1, 0.1, 0.0],
                                [-0.1, 0.1, 0.0]]},
    }
    with open(os.path.join(folder, "manifest.json"), "w") as f:
        json.dump(manifest, f, indent=2)
    return folder


if __name__ == "__main__":
    write_results(sys.argv[1])
