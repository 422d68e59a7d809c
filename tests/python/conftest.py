import os
import subprocess

import pytest

import vsbench

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.fixture
def vsrun():
    """Runs the vsrun of this build; returns the CompletedProcess."""
    def run(*args, cwd=None):
        return subprocess.run([vsbench.vsrun_path(), *map(str, args)], capture_output=True,
                              text=True, cwd=cwd)
    return run


def small_spec(name, **fields):
    """Task 1 on a few magnitudes, explicit gains (no tuning): a run of a fraction of a second."""
    spec = {"name": name,
            "task": {"kind": "optical_axis_rotation", "magnitudes": [30, 90, 150]},
            "controllers": ["ibvs", "pcsh"],
            "depth": [True],
            "noise": {"sigma_px": [0, 0.5], "trials": 2},
            "gains": {"ibvs": [0.1] * 6, "pcsh": [0.1] * 6},
            "telemetry": {"enabled": False}}
    spec.update(fields)
    return spec
