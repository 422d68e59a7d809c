#!/usr/bin/env python3
"""The homography study's numbers as a markdown table, one row per results folder, sigma and
method: over every pose and trial of that sigma, the median and mean of the errors of
homography.csv (docs/RESULTS.md has the columns), and the failures.

    scripts/homography_study_table.py RESULTS_DIR [RESULTS_DIR ...] [--methods linear,refined,refined_transfer]

Standard library only; docs/CONTROLLERS.md (homography study) quotes its output.
"""
import argparse
import csv
import os
import statistics
import sys


def rows_of(folder):
    with open(os.path.join(folder, "homography.csv"), newline="") as f:
        return list(csv.DictReader(f))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folders", nargs="+")
    ap.add_argument("--methods", default="linear,refined,refined_transfer")
    a = ap.parse_args(argv)
    methods = a.methods.split(",")
    cols = [("transfer_error_px", "transfer px"), ("true_transfer_error_px", "true transfer px"),
            ("rotation_error_deg", "rotation deg"), ("translation_error", "translation (t/d)"),
            ("normal_error_deg", "normal deg")]
    head = ["study", "sigma px", "method", "failed"] + [
        f"{name} median / mean" for _, name in cols]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for folder in a.folders:
        rows = rows_of(folder)
        study = os.path.basename(os.path.normpath(folder))
        for sigma in sorted({r["sigma_px"] for r in rows}, key=float):
            for m in methods:
                sel = [r for r in rows if r["sigma_px"] == sigma and r["method"] == m]
                if not sel:
                    continue
                ok = [r for r in sel if r["failed"] == "0"]
                cells = [study, sigma, m, f"{len(sel) - len(ok)}/{len(sel)}"]
                for key, _ in cols:
                    v = [float(r[key]) for r in ok]
                    cells.append(f"{statistics.median(v):.3g} / {statistics.fmean(v):.3g}"
                                 if v else "-")
                print("| " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
