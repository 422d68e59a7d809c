"""What a Python control law is given and may raise (docs/EXTENDING.md, "Your own law in Python").

A law is a class with ``__init__(self, options)``, optionally ``reset(self, goal)``, and
``command(self, obs, goal)`` returning the camera twist (Tx, Ty, Tz, wx, wy, wz) for this
iteration: metres and radians per iteration, camera frame, exactly as the built-in laws. vsrun
calls it through its embedded interpreter (cli/python_bridge/); the objects below are what it
passes. Arrays are float64 numpy arrays, made fresh for each call (keeping one is safe).
"""

import numpy as np


class Numerical(Exception):
    """Raised by a law that finds no command (singular system, degenerate features).

    The episode ends with outcome ``numerical``, as for the built-in laws; returning ``None``
    from ``command`` does the same. Any other exception stops the run (exit 1).
    """


class Intrinsics:
    """The intrinsics the law believes (the spec's camera, or its calibration error)."""

    __slots__ = ("focal_px", "u0_px", "v0_px")

    def __init__(self, focal_px, u0_px, v0_px):
        self.focal_px = float(focal_px)
        self.u0_px = float(u0_px)
        self.v0_px = float(v0_px)

    def normalize(self, px):
        """Normalized image coordinates (x, y) = (X/Z, Y/Z) of pixels, shape (N, 2)."""
        px = np.asarray(px, dtype=float)
        return (px - (self.u0_px, self.v0_px)) / self.focal_px

    def __repr__(self):
        return f"Intrinsics(focal_px={self.focal_px}, u0_px={self.u0_px}, v0_px={self.v0_px})"


class Options:
    """What ``__init__`` gets: the gains, the believed intrinsics, the entry's own options."""

    __slots__ = ("gains", "intrinsics", "params")

    def __init__(self, gains, intrinsics, params):
        self.gains = gains            # (6,) Gamma diagonal, (Tx, Ty, Tz, wx, wy, wz)
        self.intrinsics = intrinsics  # Intrinsics
        self.params = params          # dict: the entry's `options:` as written in the spec

    def __repr__(self):
        return f"Options(gains={self.gains!r}, intrinsics={self.intrinsics!r}, params={self.params!r})"


class Goal:
    """The goal image, fixed for an episode (``reset`` and every ``command`` get the same one)."""

    __slots__ = ("px", "z_m", "normal", "distance_m")

    def __init__(self, px, z_m, normal, distance_m):
        self.px = px                  # (N, 2) goal features s*, pixels
        self.z_m = z_m                # (N,) goal depth Z* of each point, metres
        self.normal = normal          # (3,) plane normal n*, goal camera frame
        self.distance_m = distance_m  # d*: goal camera to the plane, metres


class Observation:
    """One iteration's measurement."""

    __slots__ = ("px", "z_hat_m", "d_hat_m", "iteration")

    def __init__(self, px, z_hat_m, d_hat_m, iteration):
        self.px = px                  # (N, 2) measured features s (noisy), pixels
        self.z_hat_m = z_hat_m        # (N,) depth estimate of each point (the episode's depth mode)
        self.d_hat_m = d_hat_m        # plane-distance estimate d^, metres
        self.iteration = iteration    # 0 at the initial pose
