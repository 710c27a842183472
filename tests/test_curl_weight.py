"""scripts/curl_weight.py: the Coyne loop as a stationary point of the simulated chain at
fixed force and torque, and its Gaussian weight (docs/domains-history.md, finding 16)."""

from __future__ import annotations

import math

import pytest
from _load import load_script


@pytest.fixture(scope="module")
def cw():
    return load_script("curl_weight")


_LOOPS: list = []


def loops(cw):
    """The 2 pN, m = 0.5 loop at b = 3, 1.5, 0.75 nm (computed once)."""
    if not _LOOPS:
        _LOOPS.extend(cw.curl(2.0, 0.5, b=b, window=16.0) for b in (3.0, 1.5, 0.75))
    return _LOOPS


def test_discrete_loop_tends_to_the_coyne_closed_form(cw):
    # Purohit eqs. 8, 25 (the localizing solution, z1 = 2 m^2 - 1): eps0 = 8 sqrt(Kb F)
    # [sqrt(1 - m^2) - m arccos m], Wr = (2/pi) arccos m.  The chain's stationary loop,
    # found by Newton's method from the continuum shape, approaches both linearly in b
    # (2 pN, m = 0.5: 13.72, 13.60, 13.51 kT at b = 3, 1.5, 0.75 nm against 13.39)
    r = loops(cw)
    e = [x["dE_kT"] - x["eps0_continuum_kT"] for x in r]
    assert 0 < e[2] < e[1] < e[0] < 0.05 * r[0]["eps0_continuum_kT"]
    assert abs(e[1] / e[0] - 0.5) < 0.15 and abs(e[2] / e[1] - 0.5) < 0.15
    for x in r:
        assert abs(x["writhe"] - 2.0 / math.pi * math.acos(0.5)) < 0.015
        # a saddle at fixed torque (the loop grows into a plectoneme or shrinks back), with
        # the two zero modes of rotation about z and translation along the chain
        assert x["negative_modes"] == 1
        assert max(abs(v) for v in x["zero_mode_eigs"]) < 1e-3


def test_weight_per_length_converges_in_the_segment_and_the_window(cw):
    # the per-bond weight scales with b (one position per bond), the weight per nm has a
    # continuum limit; the clamped ends of the window do not matter at 16 lambda
    per_nm = loops(cw)
    v = [x["ln_weight_per_bond"] - math.log(x["b_over_lambda"] * math.sqrt(205.0 / 2.0))
         for x in per_nm]
    assert abs(v[0] - v[1]) < 0.1 and abs(v[1] - v[2]) < 0.5 * abs(v[0] - v[1]) + 0.02
    a, b = cw.curl(0.5, 0.45, window=16.0), cw.curl(0.5, 0.45, window=24.0)
    assert abs(a["ln_weight_per_bond"] - b["ln_weight_per_bond"]) < 1e-3
