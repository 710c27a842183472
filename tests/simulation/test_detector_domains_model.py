"""The domains model's definition of "buckled" against the simulation's own detector.

The model calls a domain detected when its contour (loop included) reaches 54 nm and it has
at least DETECT_MIN_SUPERHELIX_NM of superhelix (docs/models.md, "What counts as buckled").
Both numbers are checked here on ideal configurations with plectoneme.simulation.detect,
the code that classifies the simulated samples.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from plectoneme.kirchhoff import RodSolution
from plectoneme.models import domains as D
from plectoneme.simulation.detect import detect_plectonemes

B = D.DETECTOR_SEGMENT_NM


@pytest.mark.parametrize("force, torque", [(0.5, 8.3), (1.0, 13.2), (2.0, 20.5), (3.0, 27.0),
                                           (4.0, 33.0)])
def test_a_bare_coyne_curl_is_never_detected(force, torque):
    # the end loop at a buckling torque (m = tau / 2 sqrt(Kb F) = 0.41-0.58) with 300 nm of
    # tail on each side: its legs never come within the 10-nm contact distance
    m = torque / (2.0 * math.sqrt(205.0 * force))
    sol = RodSolution(2.0 * m * m - 1.0, 0.0, force)
    s = np.arange(-300.0, 300.0 + 1e-9, B)
    pos = np.asarray(sol.position(s), float)
    pos = pos.T if pos.shape[0] == 3 else pos
    assert detect_plectonemes(pos, B, writhe=False) == []
    far = np.linalg.norm(pos[:, None, :] - pos[None, :, :], axis=2)
    i, j = np.triu_indices(len(pos), 15)
    assert far[i, j].min() > D.DETECTOR_CONTACT_DISTANCE_NM


def ideal_domain(loop_length: float, K: int, r: float = 2.55, alpha_deg: float = 64.0,
                 tail: float = 120.0) -> np.ndarray:
    """A circular loop of contour ``loop_length`` between the two strands of a superhelix
    (radius r, pitch angle alpha, axis +y) of K vertices each, and straight tails."""
    al = math.radians(alpha_deg)

    def strand(u: np.ndarray, phase: float) -> np.ndarray:
        th = phase + u * math.cos(al) / r
        return np.stack([r * np.cos(th), u * math.sin(al), r * np.sin(th)], axis=-1)

    # the loop: the major arc from (-r, 0, 0) to (r, 0, 0) through -y, of length loop_length
    lo, hi = r + 1e-9, 1e4
    for _ in range(200):
        R = 0.5 * (lo + hi)
        if 2.0 * R * (math.pi - math.asin(r / R)) > loop_length:
            hi = R
        else:
            lo = R
    yc = -math.sqrt(R * R - r * r)
    a0 = math.atan2(-yc, -r)
    n = round(loop_length / B)
    ang = a0 + np.arange(n + 1) * (loop_length / n) / R
    loop = np.stack([R * np.cos(ang), yc + R * np.sin(ang), 0.0 * ang], axis=-1)
    u = np.arange(1, K + 1) * B
    t = np.arange(1, int(tail / B) + 1) * B
    body = np.concatenate([strand(u, math.pi)[::-1], loop, strand(u, 0.0)])
    pre = body[0] + np.stack([0 * t, t, 0 * t - 15.0], axis=-1)[::-1]
    post = body[-1] + np.stack([0 * t, t, 0 * t + 15.0], axis=-1)
    return np.concatenate([pre, body, post])


@pytest.mark.parametrize("loop_length", [20.0, 27.0, 37.0, 45.0, 60.0, 73.0])
def test_detector_threshold_is_the_models(loop_length):
    # the smallest detected superhelix (K vertices per strand, 2 K b of contour) against the
    # model's a = max(54 nm - l1, DETECT_MIN_SUPERHELIX_NM): within one vertex per strand
    first = next(K for K in range(30)
                 if detect_plectonemes(ideal_domain(loop_length, K), B, writhe=False))
    a = max(D.DETECT_MIN_CONTOUR_NM - loop_length, D.DETECT_MIN_SUPERHELIX_NM)
    assert abs(2 * B * first - a) <= 2 * B
    if loop_length >= D.DETECT_MIN_CONTOUR_NM:  # the contour rule alone would count a curl
        assert 2 * B * first == D.DETECT_MIN_SUPERHELIX_NM
