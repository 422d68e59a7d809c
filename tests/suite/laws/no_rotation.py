"""IBVS that returns no rotation: a law `gains: auto` cannot tune on any rotation DOF (the
camera never turns, whatever the gain), for tests/suite/gain_tuning_cli.sh."""

import numpy as np


def _interaction(xy, z):
    x, y = xy[:, 0], xy[:, 1]
    iz = 1.0 / z
    zero = np.zeros_like(x)
    rows_x = np.stack([-iz, zero, x * iz, x * y, -(1.0 + x * x), y], axis=1)
    rows_y = np.stack([zero, -iz, y * iz, 1.0 + y * y, -x * y, -x], axis=1)
    return np.stack([rows_x, rows_y], axis=1).reshape(-1, 6)


class NoRotation:
    def __init__(self, options):
        self.gains = options.gains
        self.K = options.intrinsics

    def reset(self, goal):
        self.xy_goal = self.K.normalize(goal.px)

    def command(self, obs, goal):
        xy = self.K.normalize(obs.px)
        u, *_ = np.linalg.lstsq(_interaction(xy, obs.z_hat_m), (xy - self.xy_goal).reshape(-1), rcond=None)
        twist = -self.gains * u
        twist[3:] = 0.0
        return twist
