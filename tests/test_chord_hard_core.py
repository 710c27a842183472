"""scripts/chord_hard_core.py: the polygon strands' closest approach in a superhelix (eqs. H1-H3,
docs/domains-history.md finding 26)."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))

import chord_hard_core as H

R, ALPHA = 2.59, math.radians(64.4)  # the model's superhelix at 2 pN's plateau torque


def test_sag_small_chord_limit() -> None:
    # eq. (H1): s -> b^2 cos^2(alpha) / (8 r) as b -> 0
    for b in (0.5, 1.0, 3.0):
        approx = b * b * math.cos(ALPHA) ** 2 / (8 * R)
        assert H.sag(R, ALPHA, b) == pytest.approx(approx, rel=0.02 * b * b)


def test_continuum_limit_has_no_gap_change() -> None:
    # the continuous helices' closest approach is 2 r: a short chord changes it by ~b^2
    assert abs(H.polygon_gap(R, ALPHA, 0.05, 0.0)) < 1e-4
    assert H.polygon_gap(R, ALPHA, 3.0, 0.0) > 100 * abs(H.polygon_gap(R, ALPHA, 0.05, 0.0))


def test_registry_law() -> None:
    # vertices facing (Delta = 0): both chords' midpoints face each other, delta = 2 s; half a
    # segment apart: less, between eq. (H2)'s parallel-strand 1.5 s and 2 s (the strands
    # cross at 2 (90 deg - alpha), so their closest points are not at one height)
    for b in (1.0, 3.0):
        s = H.sag(R, ALPHA, b)
        assert H.polygon_gap(R, ALPHA, b, 0.0) == pytest.approx(2 * s, rel=2e-3)
        staggered = H.polygon_gap(R, ALPHA, b, 0.5)
        assert 1.5 * s < staggered < 1.7 * s
        assert H.polygon_gap(R, ALPHA, b, 0.25) == pytest.approx(
            0.5 * (2 * s + staggered), rel=0.15)


def test_registry_average_gamma() -> None:
    # eq. (H3): gamma = <delta> r / (b^2 cos^2 alpha) has a small-chord limit (the same at
    # b = 0.5 and 1 nm to 0.1%), above (H2)'s 0.229 by the crossing angle, and is 0.233 at
    # the simulator's b = 3 nm (the number domains_experiments chord uses)
    def gamma(b: float) -> float:
        mean, pairs = H.registry_average(R, ALPHA, b)
        assert len(pairs) == 11
        return mean * R / (b * b * math.cos(ALPHA) ** 2)

    g05, g1, g3 = gamma(0.5), gamma(1.0), gamma(3.0)
    assert g05 == pytest.approx(g1, rel=1e-3)
    assert 0.2292 < g1 < 0.24
    assert g3 == pytest.approx(0.233, rel=5e-3)


def test_cli_rejects_bad_segment() -> None:
    with pytest.raises(SystemExit):
        H.main(["--segment", "0"])


def test_polygon_writhe_law() -> None:
    # eq. (P3): the polygons' writhe per length over the continuum's is 1 + (b kappa)^2 / 6
    # (domains.polygon_writhe_factor), from the simulator's own pair solid angle; a fine
    # polygon is the continuum
    import numpy as np

    from plectoneme.models import domains as D

    assert H.polygon_writhe_ratio(R, ALPHA, 0.25, periods=8) == pytest.approx(1.0, abs=3e-4)
    law = float(D.polygon_writhe_factor(np.array(R), np.array(ALPHA), 3.0))
    assert law - 1 == pytest.approx(0.0078, rel=0.02)
    assert H.polygon_writhe_ratio(R, ALPHA, 3.0, periods=8) - 1 == pytest.approx(law - 1,
                                                                                rel=0.05)
