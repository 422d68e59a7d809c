"""The metrics of an episode, read from the one table that declares them (core/episode/metrics.csv,
which also generates the C++ result, the results tables and the LCM episode_t message).
"""

import csv
import os
from dataclasses import dataclass

TABLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir,
                     os.pardir, "core", "episode", "metrics.csv")


@dataclass(frozen=True)
class Metric:
    name: str          # episodes.csv column
    type: str          # int | int64 | real
    unit: str          # px, m, deg, us or "" (a count)
    accumulate: str    # commands | wall_clock | final | max | sum
    summary: str       # mean_std (summary.csv has mean_ and std_ columns) | none
    figure: int        # position among the paper's figure metrics (section 3.2), 0 for none
    label: str         # axis label, with the unit
    text: str          # what it is, in words


def _read(path=TABLE):
    with open(path, encoding="utf-8", newline="") as f:
        rows = [line for line in f if line.strip() and not line.startswith("#")]
    return [Metric(name=r["name"], type=r["type"], unit=r["unit"], accumulate=r["accumulate"],
                   summary=r["summary"], figure=int(r["figure"] or 0), label=r["label"],
                   text=r["text"])
            for r in csv.DictReader(rows)]


ALL = _read()                                          # in episodes.csv column order
SUMMARISED = [m for m in ALL if m.summary == "mean_std"]
FIGURES = sorted((m for m in ALL if m.figure), key=lambda m: m.figure)   # the paper's order
