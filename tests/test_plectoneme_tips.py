"""scripts/plectoneme_tips.py: the end loops of simulated plectonemes (docs/domains-history.md,
finding 19)."""

from __future__ import annotations

import _shapes
import numpy as np
import pytest
from _load import load_script

B = 3.0


@pytest.fixture(scope="module")
def tips():
    return load_script("plectoneme_tips")


def _chain(n_hairpins: int, arm: int = 40, tail: int = 40) -> np.ndarray:
    pts = [np.zeros(3)]
    for _ in range(tail):
        pts.append(pts[-1] + [0.0, 0.0, B])
    for _ in range(n_hairpins):
        pts += _shapes.hairpin(pts[-1], arm, B)
        for _ in range(tail):   # far from the last hairpin before the next one
            pts.append(pts[-1] + [0.0, 0.0, B])
    pos = np.array(pts)
    assert np.allclose(np.linalg.norm(np.diff(pos, axis=0), axis=1), B)
    return pos


def test_a_straight_chain_has_no_contact_group(tips):
    pos = np.cumsum(np.tile([0.0, 0.0, B], (200, 1)), axis=0)
    assert tips.groups(pos, B) == []


@pytest.mark.parametrize("n", [1, 2])
def test_each_ideal_hairpin_is_one_group_with_one_tip(tips, n):
    g = tips.groups(_chain(n), B)
    assert len(g) == n
    for x in g:
        # the contacts reach down to the criterion's 45 nm (15 bonds): the loop is the tip
        assert 45.0 <= x["min_sep_nm"] < 50.0
        # 40-bond arms, strands 7.84 nm apart: each vertex has up to five partners within
        # 10 nm (offsets of up to two bonds), from 15 bonds apart to the arms' roots
        assert 3 * (40 + 2 - 15) < x["contacts"] <= 5 * (40 + 2)
        assert x["first"] < x["apex"] < x["last"]
