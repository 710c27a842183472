"""Ideal chain shapes shared by the tests of the snapshot scripts (scripts/loop_profile.py,
scripts/plectoneme_tips.py)."""

from __future__ import annotations

import math

import numpy as np

#: the semicircle of four bonds that joins a hairpin's two arms: radius b / (2 sin(pi/8)),
#: so with b = 3 nm the strands are 2R = 7.84 nm apart
SEMICIRCLE_BONDS = 4


def semicircle_radius(b: float) -> float:
    return b / (2.0 * math.sin(math.pi / (2 * SEMICIRCLE_BONDS)))


def hairpin(start: np.ndarray, arm: int, b: float) -> list[np.ndarray]:
    """The vertices after ``start`` of one ideal two-strand domain in the xy plane: out
    along +x for ``arm`` bonds, round the semicircle (centre +R in y), back along -x.  The
    semicircle's middle vertex, the apex, is the (arm + 2)-th of them (index arm + 1)."""
    pts = [np.asarray(start, float)]
    for _ in range(arm):
        pts.append(pts[-1] + [b, 0.0, 0.0])
    R = semicircle_radius(b)
    centre = pts[-1] + [0.0, R, 0.0]
    for k in range(1, SEMICIRCLE_BONDS + 1):
        a = -math.pi / 2 + k * math.pi / SEMICIRCLE_BONDS
        pts.append(centre + [R * math.cos(a), R * math.sin(a), 0.0])
    for _ in range(arm):
        pts.append(pts[-1] + [-b, 0.0, 0.0])
    return pts[1:]
