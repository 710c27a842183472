"""scripts/loop_profile.py: the end loop's mirror-distance profile (docs/domains-history.md,
finding 17)."""

from __future__ import annotations

import math

import _shapes
import numpy as np
import pytest
from _load import load_script


@pytest.fixture(scope="module")
def lp():
    return load_script("loop_profile")


def hairpin(b: float = 3.0, tail: int = 60, arm: int = 30) -> tuple[np.ndarray, int, float]:
    """A chain with one ideal two-strand domain: up the z axis, out along +x, round a
    semicircle of four bonds (radius R = b / (2 sin(pi/8)), the strands 2R = 7.84 nm apart),
    back along -x and up again.  Returns the vertices, the index of the semicircle's middle
    vertex (the apex) and R."""
    pts = [np.array([0.0, 0.0, 0.0])]
    for _ in range(tail):
        pts.append(pts[-1] + [0.0, 0.0, b])
    apex = len(pts) + arm + 1
    pts += _shapes.hairpin(pts[-1], arm, b)
    for _ in range(tail):
        pts.append(pts[-1] + [0.0, 0.0, b])
    pos = np.array(pts)
    assert np.allclose(np.linalg.norm(np.diff(pos, axis=0), axis=1), b)
    return pos, apex, _shapes.semicircle_radius(b)


def test_profile_of_an_ideal_domain_is_its_strand_separation(lp):
    pos, apex, R = hairpin()
    prof = lp.profile(pos)
    assert prof is not None
    # mirror pairs about the apex: the chord 2R sin(pi/4) inside the semicircle, then the
    # strands' separation 2R all along the arms (30 vertices each), then the tails part
    assert prof[0] == pytest.approx(2 * R * math.sin(math.pi / 4), rel=1e-9)
    assert np.allclose(prof[1:32], 2 * R, atol=1e-9)
    assert np.all(prof[32:] > 2 * R + 1.0)
    # the apex found is the semicircle's middle vertex: with the neighbouring vertex the
    # pairs would be offset by one bond and farther apart
    shifted = np.linalg.norm(pos[apex + 1 - 5] - pos[apex + 1 + 5])
    assert shifted > prof[4] + 1.0


def test_no_profile_without_exactly_one_domain(lp):
    straight = np.c_[np.zeros(101), np.zeros(101), 3.0 * np.arange(101)]
    assert lp.profile(straight) is None


def test_coyne_profile_is_straight_near_the_apex_and_opens_into_a_loop(lp):
    # near the apex the loop is nearly straight on the scale lambda: the mirror distance
    # is the contour between the points; the legs then swing round (distance below the
    # contour) and, past the loop, part as the straight tails (distance growing like the
    # contour again)
    F, m = 2.0, 0.5
    lam = math.sqrt(205.0 / F)
    c, d = lp.coyne_profile(F, m)
    small = c < 0.1 * lam
    assert np.allclose(d[small], c[small], rtol=0.01)
    k = lp.first_max(d)
    assert 0.5 * lam < d[k] < 3.0 * lam
    far = c > 15 * lam
    assert np.allclose(np.diff(d[far]) / np.diff(c[far]), 1.0, atol=0.01)
