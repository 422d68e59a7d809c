#!/usr/bin/env python3
"""How `gains: auto` depends on its tuning displacement (docs/SIMULATION.md, "Gains").

For each (translation_m, rotation_deg) pair, runs the paper's specs (every one has
`gains: auto`) with `gains: {auto: {translation_m, rotation_deg}}` set to it and prints one table row: the
tuned gains (Tz and wz of each law; the rest are in each run's manifest.json), the mean iterations
of each law on each task (depth specs, true depth, no noise, successful runs), IBVS's first
failing angle on task 1 and its retreat at 150 deg (true depth), and how many findings hold.

A finding "holds" when its check passes, whatever the spec's `status` says: every
`status: known_difference` is run as `expected` (reason removed) in a temporary copy.
Bounded to finish in minutes on two loaded cores: the noise specs run with `noise.trials`
reduced (default 3 instead of 100) and the `*_refined` controller entries (refined homography)
and the homography study are left out, so the counts are of this reduced set and can differ from the full report by the findings
that sit near a threshold. The experiments' specs (work cell) are included.

    scripts/gain_sensitivity.py [--vsrun build/cli/vsrun] [--trials 3] [--threads 2]
                                [--pairs 0.1:10,0.25:22.5,0.5:45,1:90] [--out /tmp/gain_sensitivity]
"""
import argparse
import csv
import glob
import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAWS = ["ibvs", "hvs", "2.5d", "kd", "pcsh"]
DEPTH_SPECS = {  # task -> spec stem (noise-free, every depth mode)
    "t1": "sec4_5_optical_axis_rotation_depth",
    "t2": "sec4_6_optical_axis_translation_depth",
    "t3": "sec4_7_camera_y_rotation_depth",
    "t4": "sec4_8_feature_rotation_depth",
}


def all_expected(text):
    """The spec with every known difference checked as an expected finding."""
    out, skip_indent = [], None
    for line in text.splitlines():
        indent = len(line) - len(line.lstrip())
        if skip_indent is not None:
            if line.strip() and indent <= skip_indent:
                skip_indent = None
            else:
                continue
        if re.match(r"\s*reason:", line):
            skip_indent = indent
            continue
        out.append(re.sub(r"^(\s*)status:\s*known_difference\s*$", r"\1status: expected", line))
    return "\n".join(out) + "\n"


def without_refined_entries(text):
    """The spec without its `*_refined` controller entries (one line each, `- {name: ..._refined, ...}`)."""
    return "\n".join(l for l in text.splitlines()
                     if not re.match(r"\s*- \{name: \S+_refined,", l)) + "\n"


def run(vsrun, spec, out, sets, threads):
    cmd = [vsrun, spec, "--out", out, "--force", "--no-plots", "--no-telemetry", "--quiet",
           "--threads", str(threads)]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if r.returncode not in (0, 3):
        sys.exit(f"gain_sensitivity: {' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()}")


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--vsrun", default=os.path.join(ROOT, "build", "cli", "vsrun"))
    ap.add_argument("--trials", type=int, default=3)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--pairs", default="0.1:10,0.25:22.5,0.5:45,1:90")
    ap.add_argument("--out", default="/tmp/gain_sensitivity")
    a = ap.parse_args()
    pairs = [tuple(float(x) for x in p.split(":")) for p in a.pairs.split(",")]

    specs_dir = os.path.join(a.out, "specs")
    os.makedirs(specs_dir, exist_ok=True)
    stems = []
    for spec in sorted(glob.glob(os.path.join(ROOT, "specs", "paper", "sec*.yaml"))):
        stem = os.path.basename(spec)[:-5]
        with open(spec) as f:
            text = without_refined_entries(all_expected(f.read()))
        with open(os.path.join(specs_dir, stem + ".yaml"), "w") as f:
            f.write(text)
        stems.append(stem)

    header = ["disp_m", "disp_deg"] + [f"{l}_Tz,wz" for l in LAWS] + \
             [f"{l}_it_{t}" for t in DEPTH_SPECS for l in LAWS] + \
             ["ibvs_t1_first_fail_deg", "ibvs_t1_retreat150_m", "findings_held", "findings"]
    print("\t".join(header), flush=True)
    for tm, rd in pairs:
        out = os.path.join(a.out, f"d{tm:g}m_{rd:g}deg")
        sets = [f"gains={{auto: {{translation_m: {tm}, rotation_deg: {rd}}}}}"]
        held = total = 0
        for stem in stems:
            spec = os.path.join(specs_dir, stem + ".yaml")
            extra = [f"noise.trials={a.trials}"] if "_noise" in stem else []
            run(a.vsrun, spec, out, sets + extra, a.threads)
            for r in rows(os.path.join(out, stem, "expectations.csv")):
                total += 1
                held += r["verdict"] == "pass"
        gains = json.load(open(os.path.join(out, DEPTH_SPECS["t1"], "manifest.json")))["gains"]
        cells = [f"{tm:g}", f"{rd:g}"]
        cells += [f"{gains[l]['gains'][2]:.3f},{gains[l]['gains'][5]:.3f}" for l in LAWS]
        for t, stem in DEPTH_SPECS.items():
            ep = [r for r in rows(os.path.join(out, stem, "episodes.csv"))
                  if r["depth"] == "true" and r["outcome"] in ("converged", "steady")]
            for l in LAWS:
                it = [int(r["iterations"]) for r in ep if r["controller"] == l]
                cells.append(f"{sum(it) / len(it):.1f}" if it else "-")
        t1 = [r for r in rows(os.path.join(out, DEPTH_SPECS["t1"], "episodes.csv"))
              if r["controller"] == "ibvs" and r["depth"] == "true"]
        t1.sort(key=lambda r: float(r["magnitude"]))
        fails = [float(r["magnitude"]) for r in t1 if r["outcome"] not in ("converged", "steady")]
        at150 = [float(r["max_camera_distance_m"]) for r in t1 if float(r["magnitude"]) == 150]
        cells += [f"{fails[0]:g}" if fails else "none", f"{at150[0]:.2f}" if at150 else "-",
                  str(held), str(total)]
        print("\t".join(cells), flush=True)


if __name__ == "__main__":
    main()
