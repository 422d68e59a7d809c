"""Fixtures for the vsplot tests: a synthetic results folder written to the contract (failures
placed deterministically, see synthetic.py), and a small real one made by running vsrun
(VSRUN, else the newest build*/cli/vsrun of the repository; without one the tests that need it
fail, saying so)."""

import glob
import os
import shutil
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
CLI = os.path.join(REPO, "cli")
sys.path.insert(0, CLI)
sys.path.insert(0, HERE)

import matplotlib  # noqa: E402

matplotlib.use("Agg")

import synthetic  # noqa: E402

VSPLOT = os.path.join(CLI, "vsplot")


def find_vsrun():
    """VSRUN when set (ctest passes this build's binary; then it must exist), else the newest
    build*/cli/vsrun of the repository, else None."""
    env = os.environ.get("VSRUN")
    if env:
        if not os.access(env, os.X_OK):
            pytest.fail(f"VSRUN={env} is not an executable")
        return env
    cands = [p for p in glob.glob(os.path.join(REPO, "build*", "cli", "vsrun"))
             if os.access(p, os.X_OK)]
    return max(cands, key=os.path.getmtime) if cands else None


def run_vsplot(*args):
    """vsplot as a user runs it, with this interpreter (the project venv under ctest)."""
    return subprocess.run([sys.executable, VSPLOT, *args], capture_output=True, text=True,
                          timeout=600)


@pytest.fixture(scope="session")
def synthetic_dir(tmp_path_factory):
    return synthetic.write_results(str(tmp_path_factory.mktemp("synthetic") / "synthetic"))


@pytest.fixture
def fresh_synthetic(tmp_path, synthetic_dir):
    """A private copy (tests that draw or break files must not share a folder)."""
    dst = str(tmp_path / "synthetic")
    shutil.copytree(synthetic_dir, dst)
    return dst


# A small real sweep: both grids vary (3 magnitudes x 2 sigma x 2 depth modes), two
# controllers, two recorded episodes of the same task (a Fig.-1 comparison). No expectations:
# the run must exit 0.
VSRUN_SPEC = """\
name: plot_smoke
description: vsplot test, a small noise x depth grid
seed: 7
task:
  kind: optical_axis_rotation
  magnitudes: [30, 90, 150]
controllers: [ibvs, 2.5d]
depth: [true, goal]
noise:
  sigma_px: [0.0, 0.5]
  trials: 2
record:
  - {magnitude: 90, depth: true, sigma_px: 0.0}
telemetry: {enabled: false}
"""


@pytest.fixture(scope="session")
def vsrun_dir(tmp_path_factory):
    vsrun = find_vsrun()
    if vsrun is None:
        pytest.fail("no vsrun: these tests need it (ctest sets VSRUN; by hand, build "
                    "build*/cli/vsrun or set VSRUN)")
    root = tmp_path_factory.mktemp("vsrun")
    spec = root / "plot_smoke.yaml"
    spec.write_text(VSRUN_SPEC)
    r = subprocess.run([vsrun, str(spec), "--out", str(root / "out"), "--no-plots",
                        "--quiet", "--force", "--threads", "2"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, f"{vsrun} exit {r.returncode}: {r.stderr.strip()}"
    return str(root / "out" / "plot_smoke")
