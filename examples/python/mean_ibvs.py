"""IBVS with the mean interaction matrix, as a Python law (docs/EXTENDING.md).

The paper's IBVS (section 2.3, eq. 7) evaluates the interaction matrix at the current features
and depth estimates, L(s, Z^); this law uses the mean of that and the goal's,

    [v; w] = -Gamma L_m^+ (s - s*),    L_m = 0.5 (L(s, Z^) + L(s*, Z*)),

(Malis' mean of the two Jacobians), in normalized image coordinates of the intrinsics the law
is given. vsbench's built-in `ibvs` computes the same with `options: {interaction: mean}`;
tests/python/test_mean_ibvs.py runs the two side by side.
"""

import numpy as np

import vsbench


def interaction_matrix(xy, z):
    """The stacked 2N x 6 interaction matrix of normalized points xy (N, 2) at depths z (N,):
    eq. (6) of the paper, rows 2i and 2i+1 for point i, twist (v, w) in the camera frame."""
    x, y = xy[:, 0], xy[:, 1]
    iz = 1.0 / z
    zero = np.zeros_like(x)
    rows_x = np.stack([-iz, zero, x * iz, x * y, -(1.0 + x * x), y], axis=1)
    rows_y = np.stack([zero, -iz, y * iz, 1.0 + y * y, -x * y, -x], axis=1)
    return np.stack([rows_x, rows_y], axis=1).reshape(-1, 6)


class MeanIbvs:
    def __init__(self, options):
        self.gains = options.gains
        self.K = options.intrinsics

    def reset(self, goal):
        self.xy_goal = self.K.normalize(goal.px)
        self.L_goal = interaction_matrix(self.xy_goal, goal.z_m)

    def command(self, obs, goal):
        xy = self.K.normalize(obs.px)
        if not np.all(np.isfinite(xy)) or not np.all(obs.z_hat_m > 0):
            raise vsbench.Numerical("features not finite or a point behind the camera")
        L = 0.5 * (interaction_matrix(xy, obs.z_hat_m) + self.L_goal)
        error = (xy - self.xy_goal).reshape(-1)      # (x0, y0, x1, y1, ...) like L's rows
        u, *_ = np.linalg.lstsq(L, error, rcond=None)  # L^+ e (minimum norm if rank-deficient)
        twist = -self.gains * u
        return twist if np.all(np.isfinite(twist)) else None
