"""Cubic Hermite and clamped cubic-spline interpolation with numpy only (the physics cores'
shared interpolants)."""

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


def clamped_spline_slopes(x: np.ndarray, y: np.ndarray, d0: float, dn: float) -> np.ndarray:
    """Node slopes of the clamped cubic spline through (x, y) with end slopes d0, dn: the
    C2 interpolant, as ``CubicHermite(x, y, clamped_spline_slopes(x, y, d0, dn))``
    (scipy.interpolate.CubicSpline with bc_type=((1, d0), (1, dn)), without scipy).
    Continuity of the second derivative at each interior node i:
    h_i s_(i-1) + 2 (h_(i-1) + h_i) s_i + h_(i-1) s_(i+1)
    = 3 [h_i (y_i - y_(i-1)) / h_(i-1) + h_(i-1) (y_(i+1) - y_i) / h_i]."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    n = x.size
    if n < 3:
        raise ValueError("a clamped spline needs at least 3 nodes")
    h = np.diff(x)
    a = np.zeros((n, n))
    r = np.empty(n)
    a[0, 0] = a[-1, -1] = 1.0
    r[0], r[-1] = d0, dn
    i = np.arange(1, n - 1)
    a[i, i - 1] = h[i]
    a[i, i] = 2.0 * (h[i - 1] + h[i])
    a[i, i + 1] = h[i - 1]
    r[i] = 3.0 * (h[i] * (y[i] - y[i - 1]) / h[i - 1] + h[i - 1] * (y[i + 1] - y[i]) / h[i])
    return np.linalg.solve(a, r)
