"""Executes a notebook of examples/notebooks with nbclient in a scratch folder and checks that it
ran (no cell raised) and left what it is for: a figure (image/png) and an animation (text/html
holding matplotlib's JavaScript animation).

    python run_notebook.py NOTEBOOK SCRATCH     (ctest: notebook_benchmark_your_law)

VSRUN (vsbench.vsrun_path) names the vsrun the notebook's runs use. Exit 0 when it holds, 1
otherwise, saying which cell failed or what is missing.
"""

import os
import shutil
import sys

import nbclient
import nbformat


def outputs(nb):
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            yield out


def main(notebook, scratch):
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    os.environ["VS_NOTEBOOK_OUT"] = os.path.join(scratch, "results")
    nb = nbformat.read(notebook, as_version=4)
    client = nbclient.NotebookClient(nb, timeout=900, kernel_name="python3",
                                     resources={"metadata": {"path": scratch}})
    try:
        client.execute()
    except nbclient.exceptions.CellExecutionError as e:
        print(f"{notebook}: a cell failed:\n{e}", file=sys.stderr)
        return 1
    finally:
        nbformat.write(nb, os.path.join(scratch, os.path.basename(notebook)))
    pngs = [o for o in outputs(nb) if "image/png" in o.get("data", {})]
    anims = [o for o in outputs(nb) if "Animation" in o.get("data", {}).get("text/html", "")
             and "<img" in o["data"]["text/html"]]
    missing = (["a figure (image/png output)"] if not pngs else []) + (
        ["an animation (text/html output with the JavaScript animation)"] if not anims else [])
    if missing:
        print(f"{notebook}: no {' and no '.join(missing)} among its outputs (executed copy: "
              f"{scratch})", file=sys.stderr)
        return 1
    print(f"{notebook}: ran; {len(pngs)} figures, {len(anims)} animation(s)")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print("usage: run_notebook.py NOTEBOOK SCRATCH", file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2]))
