"""The discrete chain's twisted transfer matrix (simulation.reference.discrete_twisted_wlc).

Two checks: its continuum limit is the continuum's eq. W1 (plectoneme.twisted_wlc), and it
reproduces the simulator's pre-buckling torque of the reference data set (docs/data), which
the continuum does not: the b = 3 nm chain carries 20-30% less writhe than the continuum,
so its torque at given turns is ~2.8% higher (docs/simulation.md, "Discreteness").
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from plectoneme import twisted_wlc as W
from plectoneme.errors import ParameterError
from plectoneme.simulation.reference import discrete_twisted_wlc
from plectoneme.units import KB_PN_NM_PER_K

KT = KB_PN_NM_PER_K * 300.0
DATA = Path(__file__).resolve().parents[2] / "docs" / "data"


def test_continuum_limit():
    # the writhe deficit of the discrete chain is linear in b: halving b halves it, and the
    # linear extrapolation to b = 0 is the continuum's W1 (2 pN, 16 pN nm)
    wc = W.twist_part(2.0, np.array([16.0]), 205.0, KT)["w"][0]
    r3 = discrete_twisted_wlc(2.0, 16.0, segment_length=3.0)["writhe_per_nm"] / wc
    r15 = discrete_twisted_wlc(2.0, 16.0, segment_length=1.5)["writhe_per_nm"] / wc
    assert 0.70 < r3 < 0.85
    assert (1 - r3) / (1 - r15) == pytest.approx(2.0, rel=0.1)
    assert 2 * r15 - r3 == pytest.approx(1.0, abs=0.01)


def test_untwisted_extension_is_the_discrete_wlc():
    # at zero torque the bulk extension per length is the free discrete chain's: between
    # the Marko-Siggia interpolation's and 1 (2 pN: 0.90)
    d = discrete_twisted_wlc(2.0, 0.0)
    assert d["writhe_per_nm"] == pytest.approx(0.0, abs=1e-12)
    assert 0.88 < d["relative_extension"] < 0.92


def _torque_at(F: float, turns: float, writhe) -> float:
    L, Kt = 750.0, 431.0
    return brentq(lambda t: t * L / (2 * math.pi * Kt) + L * writhe(t) - turns,
                  0.5, 0.7 * 2 * math.sqrt(205.0 * F))


@pytest.mark.parametrize("F, turns", [(1.0, 3.0), (2.0, 4.0), (2.0, 6.0), (3.0, 8.0), (4.0, 9.0)])
def test_reproduces_the_simulated_pre_buckling_torque(F, turns):
    with open(DATA / f"F{F:g}_L750_points.csv") as fh:
        row = next(r for r in csv.DictReader(fh) if float(r["turns"]) == turns)
    assert float(row["p_buckled"]) < 0.01
    sim = float(row["torque_pNnm"])
    disc = _torque_at(F, turns, lambda t: discrete_twisted_wlc(F, t)["writhe_per_nm"])
    cont = _torque_at(F, turns, lambda t: W.twist_part(F, np.array([t]), 205.0, KT)["w"][0])
    assert disc == pytest.approx(sim, rel=0.005)     # ends and fixed-Lk effects: < 0.5%
    assert cont < sim * 0.985                        # the continuum is 2-3% low


def test_bad_input():
    with pytest.raises(ParameterError, match="force"):
        discrete_twisted_wlc(-1.0, 1.0)
    with pytest.raises(ParameterError, match="bending"):
        discrete_twisted_wlc(1.0, 1.0, bending="gauss")


def test_wall_of_the_transfer_matrix():
    """wall_cos (an experiment's knob; default 0, the forward hemisphere): a wall further
    back admits more configurations, all with positive weight, so the largest eigenvalue
    grows, and more at higher torque (the admitted tangents carry writhe); at zero torque
    and high force the backward tangents are negligible."""
    from plectoneme.simulation.reference import discrete_twisted_ln_lambda

    ll90, _ = discrete_twisted_ln_lambda(3.0, 205.0, 300.0, quadrature=60, azimuths=96)
    ll110, _ = discrete_twisted_ln_lambda(3.0, 205.0, 300.0, quadrature=60, azimuths=96,
                                          wall_cos=math.cos(math.radians(110.0)))
    d_tau = [ll110(1.0, t) - ll90(1.0, t) for t in (0.0, 8.0, 14.0)]
    assert all(d >= -1e-12 for d in d_tau)
    assert d_tau[0] < d_tau[1] < d_tau[2]
    assert ll110(4.0, 0.0) - ll90(4.0, 0.0) < 1e-6
    with pytest.raises(ParameterError, match="wall_cos"):
        discrete_twisted_ln_lambda(3.0, 205.0, 300.0, wall_cos=-1.0)
