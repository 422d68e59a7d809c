"""The cheapest possible Python law: what the bridge itself costs per iteration (docs/PERFORMANCE.md)."""

import numpy as np


class ConstantTwist:
    def __init__(self, options):
        self.twist = np.array([0.0, 0.0, 1e-4, 0.0, 0.0, 0.0])

    def command(self, obs, goal):
        return self.twist
