# %% [markdown]
# # vsbench from Python (a notebook as a script: each `# %%` is a cell)
#
# Run a spec given as a dict, load the results as pandas DataFrames, look at them. In Jupyter,
# paste the cells; from a shell: `.venv/bin/python examples/python/notebook.py [--quick]`.

# %%
import argparse
import os

import vsbench

ap = argparse.ArgumentParser()
ap.add_argument("--quick", action="store_true", help="a smaller grid (the CI test)")
ap.add_argument("--out", default="results")
args, _ = ap.parse_known_args()
HERE = os.path.dirname(os.path.abspath(__file__))

# %% The paper's task 1 (rotation about the optical axis), the built-in IBVS with its three
# interaction matrices, and the mean-L law of this folder written in numpy (mean_ibvs.py).
spec = {
    "name": "notebook_mean_ibvs",
    "task": {"kind": "optical_axis_rotation", "magnitudes": {"from": 30, "to": 210, "step": 30}},
    "controllers": [
        "ibvs",
        {"name": "ibvs_desired", "law": "ibvs", "options": {"interaction": "desired"}},
        {"name": "ibvs_mean", "law": "ibvs", "options": {"interaction": "mean"}},
        {"name": "my_mean", "python": os.path.join(HERE, "mean_ibvs.py") + ":MeanIbvs"},
    ],
    "depth": [True],
    "noise": {"sigma_px": [0, 0.5], "trials": 2 if args.quick else 20},
}
vsbench.validate(spec)  # raises vsbench.SpecError with vsrun's file:line:column messages

# %%
res = vsbench.run(spec, out=args.out, force=True)
print(res)

# %% One row per episode; outcome is a category, depth a string.
print(res.episodes.groupby(["controller", "outcome"], observed=True).size().unstack(fill_value=0))

# %% Success rate against the rotation, per controller (summary.csv).
table = res.summary.pivot_table(index="magnitude", columns="controller", values="success_rate")
print("success rate by magnitude (deg):")
print(table.round(2).to_string())

# %% The same as a figure.
import matplotlib.pyplot as plt

ax = table.plot(marker="o", xlabel="rotation about the optical axis (deg)", ylabel="success rate")
ax.figure.savefig(os.path.join(res.folder, "success_rate.png"), dpi=100)
print("figure:", os.path.join(res.folder, "success_rate.png"))
