"""Cubic Hermite interpolation with numpy only (the physics cores' shared interpolant)."""

from __future__ import annotations

import numpy as np


class CubicHermite:
    """Cubic Hermite interpolant on increasing nodes with given values and slopes
    (the same curve as scipy.interpolate.CubicHermiteSpline, without importing scipy).
    ``h(t)`` is the value, ``h(t, 1)`` the first derivative; outside the nodes the end
    cells' cubics are continued."""

    def __init__(self, x: np.ndarray, y: np.ndarray, dy: np.ndarray):
        self.x, self.y, self.dy = (np.asarray(a, float) for a in (x, y, dy))

    def __call__(self, t: np.ndarray, nu: int = 0) -> np.ndarray:
        x, y, dy = self.x, self.y, self.dy
        t = np.asarray(t, float)
        i = np.clip(np.searchsorted(x, t, side="right") - 1, 0, x.size - 2)
        h = x[i + 1] - x[i]
        s = (t - x[i]) / h
        y0, y1, m0, m1 = y[i], y[i + 1], dy[i] * h, dy[i + 1] * h
        if nu == 0:
            return ((2 * s**3 - 3 * s**2 + 1) * y0 + (s**3 - 2 * s**2 + s) * m0
                    + (-2 * s**3 + 3 * s**2) * y1 + (s**3 - s**2) * m1)
        if nu == 1:
            return ((6 * s**2 - 6 * s) * y0 + (3 * s**2 - 4 * s + 1) * m0
                    + (-6 * s**2 + 6 * s) * y1 + (3 * s**2 - 2 * s) * m1) / h
        raise ValueError("nu must be 0 or 1")
