"""Fixtures for the vsplot tests: a synthetic results folder written to the contract (failures
placed deterministically, see synthetic.py), and a small real one made by running vsrun when
the binary exists (VSRUN, else the newest build*/cli/vsrun of the repository)."""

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


def find_vsruns():
    """VSRUN alone when set (ctest passes this build's binary); else every build*/cli/vsrun of
    the repository, newest first (a half-built tree of another build dir may not run)."""
    env = os.environ.get("VSRUN")
    if env:
        return [env] if os.access(env, os.X_OK) else []
    cands = [p for p in glob.glob(os.path.join(REPO, "build*", "cli", "vsrun"))
             if os.access(p, os.X_OK)]
    return sorted(cands, key=os.path.getmtime, reverse=True)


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
# controllers, two recorded episodes of the same task (a Fig.-1 comparison).
VSRUN_SPEC = """\
name: plot_smoke
description: vsplot test, a small noise x depth grid
seed: 7
task:
  kind: optical_axis_rotation
  magnitudes: [30, 90, 150]
controllers: [ibvs, {other}]
depth: [true, goal]
noise:
  sigma_px: [0.0, 0.5]
  trials: 2
record:
  - {{magnitude: 90, depth: true, sigma_px: 0.0}}
telemetry: {{enabled: false}}
"""


@pytest.fixture(scope="session")
def vsrun_dir(tmp_path_factory):
    vsruns = find_vsruns()
    if not vsruns:
        pytest.skip("vsrun not built (set VSRUN or build build*/cli/vsrun)")
    root = tmp_path_factory.mktemp("vsrun")
    errors = []
    for vsrun in vsruns:
        # A second controller when the build has one (the registry grows while others work).
        for other in ("2.5d", "hvs", "kd", "pcsh", None):
            spec = root / "plot_smoke.yaml"
            text = VSRUN_SPEC.format(other=other) if other else VSRUN_SPEC.format(
                other="ibvs").replace("[ibvs, ibvs]", "[ibvs]")
            spec.write_text(text)
            r = subprocess.run([vsrun, str(spec), "--out", str(root / "out"), "--no-plots",
                                "--quiet", "--force", "--threads", "2"],
                               capture_output=True, text=True, timeout=600)
            if r.returncode in (0, 3):
                return str(root / "out" / "plot_smoke")
            errors.append(f"{vsrun} ({other}): rc={r.returncode} {r.stderr.strip()[:300]}")
            if r.returncode < 0 or r.returncode > 3:
                break   # crashed: this binary will not run any spec
    pytest.fail("vsrun could not run the test spec:\n" + "\n".join(errors))
