"""Laws with faults, each chosen by options.params["fault"] (tests/python/test_python_laws.py)."""

import ctypes
import os
import sys
import time

import numpy as np

import vsbench


class Faulty:
    def __init__(self, options):
        self.fault = options.params.get("fault", "none")
        self.after = int(options.params.get("after", 2))
        self.sleep_s = float(options.params.get("sleep_s", 0))
        self.gains = options.gains
        if self.fault == "init":
            raise RuntimeError("broken constructor")
        if options.params.get("beta", 0) < 0:
            raise ValueError(f"beta must be >= 0, got {options.params['beta']}")
        if self.fault == "init_sleep":
            print("faulty: sleeping in __init__", file=sys.stderr, flush=True)
            time.sleep(600)  # an __init__ that an interrupt does not break

    def reset(self, goal):
        if self.fault == "reset":
            {}["missing key"]

    def command(self, obs, goal):
        if self.sleep_s:
            time.sleep(self.sleep_s)  # a slow law: the resume test interrupts it halfway
        if self.fault == "spin" and obs.iteration >= self.after:
            print("faulty: spinning", file=sys.stderr, flush=True)
            while True:  # pure Python: the interrupt's KeyboardInterrupt reaches it
                pass
        if self.fault == "sleep" and obs.iteration >= self.after:
            print("faulty: sleeping in command", file=sys.stderr, flush=True)
            time.sleep(600)  # time.sleep: the interrupt's KeyboardInterrupt waits for its end
        if obs.iteration < self.after:
            # A plain proportional law on the image error, so that the episode moves.
            e = (obs.px - goal.px).mean(axis=0) / 780.0
            return [-e[0], -e[1], 0.0, 0.0, 0.0, 0.0]
        if self.fault == "none_return":
            return None
        if self.fault == "numerical":
            raise vsbench.Numerical("no command")
        if self.fault == "raise":
            return self.helper(obs)
        if self.fault == "shape":
            return np.zeros(5)
        if self.fault == "nan":
            return [0.0, float("nan"), 0.0, 0.0, 0.0, 0.0]
        if self.fault == "text":
            return "fast"
        if self.fault == "column":
            return np.zeros((6, 1))
        if self.fault == "row":
            return np.zeros((1, 6))
        if self.fault == "matrix":
            return np.zeros((2, 3))
        if self.fault == "exit":
            os._exit(0)
        if self.fault == "fork":
            os.fork()
        if self.fault == "segv":
            ctypes.string_at(0)  # reads address 0: SIGSEGV
        return np.zeros(6)

    def helper(self, obs):
        raise ValueError(f"a bug at iteration {obs.iteration}")


class Params:
    """Scales a constant twist by its `beta` option and checks what it was given."""

    def __init__(self, options):
        p = options.params
        assert p == {"beta": 0.5, "name": "x", "list": [1, 2]}, p
        assert options.gains.shape == (6,) and abs(options.intrinsics.focal_px - 780.0) < 1e-9
        self.beta = p["beta"]

    def command(self, obs, goal):
        assert obs.px.shape == (4, 2) and obs.z_hat_m.shape == (4,) and goal.normal.shape == (3,)
        assert not goal.px.flags.writeable
        return np.full(6, 1e-4) * self.beta
