"""The figure of `vsrun compare`: per grid cell, B - A in success rate and in mean iterations,
against the task magnitude, one line per depth mode and noise level (figures/compare.png).

    python -m vsplot_lib.compare COMPARE_FOLDER

Reads only compare.csv (written by vsrun compare, columns in docs/EXTENDING.md).
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402


def figure(table: pd.DataFrame):
    pairs = list(dict.fromkeys(zip(table["a"], table["b"])))
    fig, axes = plt.subplots(2, len(pairs), figsize=(5.5 * len(pairs), 6.5), squeeze=False,
                             sharex="col")
    for col, (a, b) in enumerate(pairs):
        t = table[(table["a"] == a) & (table["b"] == b)]
        for (depth, sigma), cell in t.groupby(["depth", "sigma_px"], sort=True):
            cell = cell.sort_values("magnitude")
            label = f"depth {depth}, sigma {sigma:g} px"
            axes[0][col].plot(cell["magnitude"], cell["d_success_rate"], marker="o", label=label)
            axes[1][col].plot(cell["magnitude"], cell["d_mean_iterations"], marker="o", label=label)
        axes[0][col].set_title(f"B = {b}  minus  A = {a}")
        axes[0][col].set_ylabel("success rate, B - A")
        axes[1][col].set_ylabel("mean iterations, B - A")
        axes[1][col].set_xlabel(f"magnitude ({t['task'].iloc[0]})")
        for ax in axes[:, col]:
            ax.axhline(0, color="0.5", lw=0.8)
            ax.grid(True, alpha=0.3)
        axes[0][col].legend(fontsize=7)
    fig.tight_layout()
    return fig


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
    figure(table).savefig(folder / "figures" / "compare.png", dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
