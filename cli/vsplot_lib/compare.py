"""The figure of `vsrun compare` (figures/compare.png; drawn by vsbench.plotting.compare): per
grid cell, B - A in success rate (with its paired 95 % interval) and in mean iterations against
the task magnitude, one line per depth mode and noise level, filled markers where the paired
test says p < 0.05.

    python -m vsplot_lib.compare COMPARE_FOLDER

Reads only compare.csv (written by vsrun compare, columns in docs/EXTENDING.md).
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import pandas as pd  # noqa: E402
from vsbench.plotting import style  # noqa: E402
from vsbench.plotting.compare import figure  # noqa: E402


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print("usage: python -m vsplot_lib.compare COMPARE_FOLDER", file=sys.stderr)
        return 2
    folder = Path(argv[0])
    table = pd.read_csv(folder / "compare.csv", dtype={"a": str, "b": str, "depth": str})
    if table.empty:
        print(f"{folder}/compare.csv: no cells", file=sys.stderr)
        return 2
    (folder / "figures").mkdir(exist_ok=True)
    style.apply_rcparams(matplotlib)
    style.run_style_of({}, set(table["a"]) | set(table["b"]))
    figure(table).savefig(folder / "figures" / "compare.png", dpi=130)
    return 0


if __name__ == "__main__":
    sys.exit(main())
