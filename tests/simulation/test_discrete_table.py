"""The discrete chain's table (simulation.discrete_table) and its use in the domains model.

The table holds the simulator's discrete chain (segment b) in the variables of the W1 table;
``twisted_wlc.twist_part(..., segment_length=b)`` interpolates it.  Checked here: the
shipped file against its builder, the interpolation off the nodes against fresh transfer
matrix eigenvalues, thermodynamic consistency, the discrete chain's writhe deficit against
the continuum (docs/simulation.md, "Exact transfer matrices": 22% at b = 3 nm, 2 pN,
16 pN nm), and the domains model's pre-buckling torque against the reference sweep.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from plectoneme import twisted_wlc as W
from plectoneme.errors import ParameterError
from plectoneme.models import get_model
from plectoneme.simulation.discrete_table import B_OVER_A, GAUGE, WALL_COS
from plectoneme.simulation.reference import discrete_twisted_ln_lambda
from plectoneme.units import KB_PN_NM_PER_K

KT = KB_PN_NM_PER_K * 300.0
KB = 205.0
DATA = Path(__file__).resolve().parents[2] / "docs" / "data"


def _direct_f(F: float, tau: float, b: float, Kb: float = KB) -> float:
    ln_lambda, _ = discrete_twisted_ln_lambda(b, Kb, 300.0, wall_cos=WALL_COS, gauge=GAUGE)
    return -(KT / b) * (ln_lambda(F, tau) - ln_lambda(F, 0.0))


def test_shipped_table_matches_its_builder():
    t = W._discrete_table()
    assert np.allclose(t["b_over_A"], B_OVER_A)
    # the whole sphere with the nearer pole's writhe (docs/domains-history.md, finding 14)
    assert float(t["wall_cos"]) == WALL_COS == -1.0 and str(t["gauge"]) == GAUGE == "nearer"
    k, i, j = 2, 20, 30          # slice b/A = 0.0606, one node
    boa = float(t["b_over_A"][k])
    b = 3.0
    Kb = b / boa * KT
    a = math.exp(float(t["x"][i]))
    F = a * KT * KT / Kb
    tau = 2.0 * float(t["m"][j]) * math.sqrt(a) * KT
    want = _direct_f(F, tau, b, Kb) * Kb / KT**2
    assert t["delta"][k, i, j] == pytest.approx(want, rel=1e-10, abs=1e-13)
    # the slope and extension fields are the builder's differences of delta
    for q in range(t["b_over_A"].size):
        f = W.fields_from_delta(t["x"], t["m"], t["delta"][q])
        for key in ("delta_m", "zeta", "zeta_m"):
            np.testing.assert_allclose(t[key][q], f[key], rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("F, tau, b", [(2.0, 16.0, 3.0), (0.8, 7.3, 3.0), (3.3, 24.0, 3.4)])
def test_interpolation_against_direct_eigenvalues(F, tau, b):
    # off the nodes in ln a and m and (b = 3.4 nm) between two slices in b/A
    t = W.twist_part(F, np.array([tau]), KB, KT, segment_length=b)
    assert t["f"][0] == pytest.approx(_direct_f(F, tau, b), rel=2e-3)
    h = 0.05
    w = -(_direct_f(F, tau + h, b) - _direct_f(F, tau - h, b)) / (2 * h) / (2 * math.pi)
    assert t["w"][0] == pytest.approx(w, rel=5e-3)
    hF = 0.01 * F
    zeta = -(_direct_f(F + hF, tau, b) - _direct_f(F - hF, tau, b)) / (2 * hF)
    assert t["zeta"][0] == pytest.approx(zeta, rel=1e-2)


def test_table_is_thermodynamically_consistent():
    F, tau, b = 1.7, np.array([3.3, 11.1, 17.9]), 3.0
    t = W.twist_part(F, tau, KB, KT, b)
    h = 1e-4
    dfdF = (W.twist_part(F + h, tau, KB, KT, b)["f"] - W.twist_part(F - h, tau, KB, KT, b)["f"]) \
        / (2 * h)
    dfdt = (W.twist_part(F, tau + h, KB, KT, b)["f"] - W.twist_part(F, tau - h, KB, KT, b)["f"]) \
        / (2 * h)
    np.testing.assert_allclose(t["zeta"], -dfdF, rtol=3e-3)
    np.testing.assert_allclose(t["w"], -dfdt / (2 * math.pi), rtol=3e-3)


def test_discrete_chain_carries_less_writhe():
    # docs/simulation.md: 22% less writhe than the continuum at b = 3 nm, 2 pN, 16 pN nm,
    # the deficit linear in b (11% at 1.5 nm: here 3 nm against 2.5 nm, the table's range)
    tau = np.array([16.0])
    w0 = W.twist_part(2.0, tau, KB, KT)["w"][0]
    w3 = W.twist_part(2.0, tau, KB, KT, 3.0)["w"][0]
    w25 = W.twist_part(2.0, tau, KB, KT, 2.5)["w"][0]
    assert 1.0 - w3 / w0 == pytest.approx(0.22, abs=0.02)
    assert (1.0 - w25 / w0) / (1.0 - w3 / w0) == pytest.approx(2.5 / 3.0, abs=0.05)


def test_out_of_range_is_refused():
    lo, hi = W.discrete_range(KB, KT)
    assert lo < 3.0 < hi
    with pytest.raises(ParameterError, match="segment_length"):
        W.twist_part(2.0, np.array([5.0]), KB, KT, segment_length=hi * 1.5)
    m = get_model("domains")
    with pytest.raises(ParameterError, match="segment_length must be 0"):
        m.curve(2.0, [0.0, 5.0], {"segment_length": 0.5})
    with pytest.raises(ParameterError, match="stretched='exact'"):
        get_model("domains", stretched="moroz-nelson").curve(2.0, [0.0], {"segment_length": 3.0})


def test_domains_pre_buckling_torque_is_the_simulations():
    # before any domain forms, the domains model with the simulated chain's stretched part
    # (b = 3 nm) has the reference sweep's torque to < 1% at 1-4 pN; the continuum is 2-3%
    # below it (docs/simulation.md): the difference is the discreteness, not the model
    m = get_model("domains")
    for name, turns in (("F1_L750", 3.0), ("F2_L750", 6.0), ("F4_L750", 8.0)):
        with open(DATA / f"{name}_points.csv") as fh:
            rows = {float(r["turns"]): r for r in csv.DictReader(fh)}
        r = rows[turns]
        F = float(r["force_pN"])
        sim = float(r["torque_pNnm"])
        disc = m.curve(F, [turns], {"segment_length": 3.0}).torque_pNnm[0]
        cont = m.curve(F, [turns]).torque_pNnm[0]
        assert abs(disc / sim - 1.0) < 0.01, (name, disc, sim)
        assert cont < disc


@pytest.mark.parametrize("end_loop, rel", [("scaling", 0.03), ("instanton", 0.07)])
def test_pre_buckling_writhe_at_low_force_is_the_simulations(end_loop, rel):
    """docs/domains-history.md, finding 14: with the stretched part on the whole sphere and each bond's
    writhe from the nearer pole, the domains model holds the simulated molecule's writhe
    before buckling at 0.5 pN (reference sweep docs/data/F0.5_L750_points.csv: 0.540 and
    0.622 turns at 2.5 and 2.75 turns), where the forward hemisphere's bare stretched part
    (the definition until 2026-12-24) holds 14-18% less.  With the scaling end loop the
    loops carry < 1.5% of it (within 3%); with the end loop from the chain (eq. D7, the
    default) the curls carry 6-11% and the total is 3.7% and 6.2% high (0.560, 0.661): its
    curls are too frequent before buckling at 0.5 pN (docs/models.md, "domains", at a
    glance)."""
    with open(DATA / "F0.5_L750_points.csv") as fh:
        rows = {float(r["turns"]): r for r in csv.DictReader(fh)}
    m = get_model("domains", end_loop=end_loop)
    turns = np.array([2.5, 2.75])
    res = m.solve(0.5, turns, {"segment_length": 3.0}, with_division=True)
    model = (np.asarray(res["writhe_stretched_turns"]) + res["writhe_loops_turns"]
             + res["writhe_plectoneme_turns"])
    hemi, _ = discrete_twisted_ln_lambda(3.0, KB, 300.0)     # the old definition, bare
    for t, wm in zip(turns, model):
        r = rows[float(t)]
        assert float(r["p_buckled"]) < 0.02
        sim, tau = float(r["writhe_turns"]), float(r["torque_pNnm"])
        assert wm == pytest.approx(sim, rel=rel)
        if end_loop == "instanton":
            assert wm > sim  # the curls' excess, not noise
        h = 0.01
        w_hemi = (750.0 / 3.0) * KT * (hemi(0.5, tau + h) - hemi(0.5, tau - h)) / (2 * h) / (
            2 * math.pi)
        assert w_hemi < 0.87 * sim


def test_coarse_chain_collapse_limits_the_torque_range():
    """The discrete chain's own limit (``discrete_table.collapse_m_valid``, stored as the
    table's m_valid): the coarse chain (b/A = 0.1) collapses into its equator band from
    m ~ 0.6 at a = 30-60, the simulated chain (b/A = 0.06) not before 0.66 at a <= 48, and
    ``max_torque`` takes the lower of it and the continuum's.  At 5 pN, Kb = 120 pN nm^2,
    280 K (b/A = 0.097) the hat curve had been erratic without a warning (extension
    -25203 nm at 19 turns); now every point is physical or no-solution, and said so."""
    import warnings

    from plectoneme.errors import PlectonemeWarning
    from plectoneme.simulation.discrete_table import collapse_m_valid

    t = W._discrete_table()
    a = np.exp(t["x"])
    for k, boa in enumerate(t["b_over_A"]):
        mv = collapse_m_valid(t["x"], t["m"], t["delta_m"][k])
        np.testing.assert_allclose(t["m_valid"][k], mv)
    k06 = int(np.argmin(abs(t["b_over_A"] - 0.0606)))
    assert t["m_valid"][k06][(a >= 5) & (a <= 48)].min() >= 0.66
    assert t["m_valid"][-1][(a >= 30) & (a <= 60)].max() <= 0.64
    kT = KB_PN_NM_PER_K * 280.0
    assert W.max_torque(5.0, 120.0, kT, 3.0) < W.max_torque(5.0, 120.0, kT)
    prm = {"length": 750.0, "bend_modulus": 120.0, "twist_modulus": 300.0,
           "temperature": 280.0, "segment_length": 3.0}
    turns = np.arange(0.0, 28.01, 0.5)
    # the default end loop (eq. D7) is the chain's own, which this coarse a chain does not
    # have at 5 pN (b / lambda = 0.61): refused, naming the force's range
    from plectoneme.errors import ParameterError
    with pytest.raises(ParameterError, match=r"force must be in \[.*\] pN for end_loop"):
        get_model("domains").curve(5.0, turns, prm)
    m = get_model("domains", end_loop="scaling")
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        c = m.curve(5.0, turns, prm)
    ok = np.isfinite(c.extension_nm)
    assert np.all((c.extension_nm[ok] > 0) & (c.extension_nm[ok] <= 750.0))
    assert np.all(c.torque_pNnm[ok] >= 0) and np.all(np.diff(c.extension_nm[ok]) < 1.0)
    assert (~ok).any() and any(issubclass(w.category, PlectonemeWarning) for w in rec)
