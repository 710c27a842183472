"""Every registered model checked against itself (issues 12.1 and 13.9).

Iterates ``models.base.REGISTRY``, so a model added later is covered without editing
this file: property tests (hypothesis) over force, length, moduli and temperature, and
the torque against (1/2 pi) dG/dn by central differences where the model claims it (in
the manner of pylake's ``verify_derivative``).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from plectoneme.errors import ParameterError, PlectonemeWarning
from plectoneme.models import get_model
from plectoneme.models.base import REGISTRY
from plectoneme.params import RodModuli
from plectoneme.thermal import eq27_min_force, eq27_min_stretch

MODELS = sorted(REGISTRY)

forces = st.floats(0.02, 20.0)
lengths = st.floats(30.0, 5000.0)
bend = st.floats(40.0, 600.0)
twist = st.floats(80.0, 1200.0)
temps = st.floats(250.0, 350.0)
turn_lists = st.lists(st.floats(0.0, 40.0), min_size=1, max_size=6)

SETTINGS = settings(max_examples=25, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])


def _curve(name, F, turns, params):
    """The model's curve, or None where the model refuses the parameters (one clear error)."""
    try:
        with warnings.catch_warnings():
            # domains announces its no-solution points (tested in test_domains_range.py)
            warnings.simplefilter("ignore", PlectonemeWarning)
            return get_model(name).curve(F, np.asarray(turns, float), params)
    except ParameterError as exc:
        assert str(exc)  # refused with a message, never a crash
        return None


@pytest.mark.parametrize("name", MODELS)
@SETTINGS
@given(F=forces, L=lengths, Kb=bend, Kt=twist, T=temps, turns=turn_lists)
def test_extension_within_zero_and_length_and_symmetric(name, F, L, Kb, Kt, T, turns):
    params = {"length": L, "bend_modulus": Kb, "twist_modulus": Kt, "temperature": T}
    t = np.array(sorted(set(turns)))
    c = _curve(name, F, np.concatenate([t, -t]), params)
    if c is None:
        return
    n = t.size
    ext, tor = c.extension_nm, c.torque_pNnm
    ok = np.isfinite(ext)
    assert np.all(ext[ok] >= 0.0), (ext, c.state)
    assert np.all(ext[ok] <= L * (1 + 1e-12)), (ext, L, c.state)
    assert [s == "no-solution" for s in c.state] == list(~ok)
    # extension even, torque odd in turns
    np.testing.assert_allclose(ext[n:], ext[:n], rtol=1e-9, atol=1e-9 * L, equal_nan=True)
    np.testing.assert_allclose(tor[n:], -tor[:n], rtol=1e-9, atol=1e-9, equal_nan=True)


@pytest.mark.parametrize("name", [m for m in MODELS if get_model(m).extension_non_increasing])
@SETTINGS
@given(F=forces, L=lengths, Kb=bend, Kt=twist, T=temps, turns=turn_lists)
def test_extension_non_increasing_in_turns(name, F, L, Kb, Kt, T, turns):
    params = {"length": L, "bend_modulus": Kb, "twist_modulus": Kt, "temperature": T}
    t = np.array(sorted(set(turns)))
    c = _curve(name, F, t, params)
    if c is None:
        return
    e = c.extension_nm[np.isfinite(c.extension_nm)]
    assert np.all(np.diff(e) <= 1e-9 * L), (t, c.extension_nm, c.state)


def test_issue_12_1_low_force_short_molecule_is_refused_not_longer_than_l():
    """plectoneme curve --force 0.05 --turns 0,0.1 --length 50 gave 99.6 and 122.2 nm."""
    for name in ("purohit2008", "moroz-nelson"):
        with pytest.raises(ParameterError, match=r"force must be >= 1\.30\d* pN .*length 50 nm"):
            get_model(name).curve(0.05, [0.0, 0.1], {"length": 50.0})
        with pytest.raises(ParameterError, match=r"force must be >= 0\.07\d* pN"):
            get_model(name).curve(0.05, [0.0, 0.1], {"length": 200.0})


def test_eq27_domain_edges():
    """At u_min the finite-size term just stops making zeta rise (paper-notes, eq. 27)."""
    m = RodModuli()
    kT = 0.0138065 * 300.0
    A = m.bend_modulus / kT
    for L in (50.0, 200.0, 750.0, 5000.0):
        u = eq27_min_stretch(L, m, 300.0)
        zeta = 1 - 0.5 / math.sqrt(u - 1 / 32) + A / (L * u)
        dzeta = 0.25 * (u - 1 / 32) ** -1.5 - A / (L * u * u)
        assert 0.0 <= zeta <= 1.0 and dzeta >= -1e-9
        assert u >= 0.125
        # just below u_min, one of the three conditions fails
        v = u * (1 - 1e-6)
        zv = 1 - 0.5 / math.sqrt(v - 1 / 32) + A / (L * v)
        dv = 0.25 * (v - 1 / 32) ** -1.5 - A / (L * v * v)
        assert v < 0.125 or zv < 0 or dv < 0
    assert eq27_min_force(50.0, m, 300.0) == pytest.approx(1.304, rel=1e-3)
    assert eq27_min_force(750.0, m, 300.0) < 0.02
    assert eq27_min_stretch(50.0, m, 0.0) == 0.0


# ----------------------------------------------------------------------------------------
# torque = (1/2 pi) dG/dn (issue 13.9)
# ----------------------------------------------------------------------------------------

#: (force, turns) points away from transitions: straight, and (where the model has one)
#: in the coexistence / plectonemic regime
POINTS = [(1.0, 1.5), (2.0, 3.0), (2.0, -2.5), (3.0, 5.0), (1.0, 9.0), (2.0, 12.0)]


#: the central difference's step in turns: 1e-4 (with 1e-3 the truncation error of the
#: domains curve, whose G'' varies on the scale of its Lp quadrature, reached 1.1e-4 at
#: 1 pN, 9 turns; at 1e-4 it is 9e-8, the round-off ~1e-9)
H_TURNS = 1e-4


def _derivative_mismatch(name: str, F: float, n: float, h: float = H_TURNS) -> float | None:
    m = get_model(name)
    grid = np.array([n - h, n, n + h])
    c = m.curve(F, grid)
    G = m.free_energy(F, grid)
    if not (np.all(np.isfinite(G)) and np.isfinite(c.torque_pNnm[1])) or \
            len(set(c.state)) > 1:
        return None  # no solution, or a transition inside the stencil
    dG = (G[2] - G[0]) / (2 * h)
    tau = c.torque_pNnm[1]
    return abs(dG / (2 * math.pi) - tau) / max(abs(tau), 1e-6)


@pytest.mark.parametrize("name", MODELS)
def test_torque_is_free_energy_derivative_where_claimed(name):
    m = get_model(name)
    if not m.has_free_energy:
        with pytest.raises(ParameterError, match="no free energy"):
            m.free_energy(2.0, np.array([1.0]))
        return
    checked = [x for F, n in POINTS if (x := _derivative_mismatch(name, F, n)) is not None]
    assert checked, "no point to check"
    if m.torque_is_free_energy_derivative:
        assert max(checked) < 1e-4, checked
    else:
        # the flag is honest: the mismatch is real (purohit2008: 5-13 % before buckling)
        assert m.torque_derivative_note
        assert max(checked) > 0.01, checked


def test_has_free_energy_is_read_by_the_trap():
    from plectoneme.models import trap_curve
    from plectoneme.models.base import Model

    class NoG(Model):
        name = "no-g"
        has_free_energy = False

    with pytest.raises(ParameterError, match="no free energy"):
        trap_curve(NoG(), 2.0, [1.0], 10.0)
