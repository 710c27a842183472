"""The domains model's range: clear refusals outside it, no garbage inside it."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from plectoneme import twisted_wlc as W
from plectoneme.errors import ParameterError, PlectonemeWarning
from plectoneme.models import domains as D
from plectoneme.models import get_model
from plectoneme.units import KB_PN_NM_PER_K

KT = KB_PN_NM_PER_K * 300.0


@pytest.fixture(scope="module")
def model():
    return get_model("domains")


@pytest.mark.parametrize("force, length, match", [
    (0.1, 750.0, "force must be >= 0.209 pN"),
    (20.0, 750.0, "force must be <= 10 pN"),
    (0.5, 100.0, "length must be >= 12 lambda = 243 nm"),
])
def test_refused_outside_the_range(model, force, length, match):
    with pytest.raises(ParameterError, match=match):
        model.curve(force, [0.0, 1.0], {"length": length})



@pytest.mark.parametrize("params, bound", [
    ({"temperature": 1.0}, W.A_MAX),           # a cold chain leaves the table first
    ({"segment_length": 10.0, "bend_modulus": 1000.0},
     W.stretch_range(10.0)[1]),               # the discrete chain's table is shorter
])
def test_refused_beyond_the_stretched_table_naming_force_and_temperature(model, params, bound):
    # a = Kb F / kT^2 beyond the stretched chain's table: the error names the largest force
    # at these moduli and temperature, and the smallest temperature at this force, both of
    # which put a back on the table's edge
    F = 2.0 if "segment_length" not in params else 8.0
    with pytest.raises(ParameterError) as err:
        model.curve(F, [0.0, 1.0], params)
    msg = str(err.value)
    assert "force must be <=" in msg and "temperature >=" in msg
    Kb = float(params.get("bend_modulus", 205.0))
    T = float(params.get("temperature", 300.0))
    f_max = float(msg.split("force must be <= ")[1].split(" pN")[0])
    t_min = float(msg.split("temperature >= ")[1].split(" K")[0])
    kT = KB_PN_NM_PER_K * T
    assert f_max == pytest.approx(bound * kT * kT / Kb, rel=2e-3)
    assert KB_PN_NM_PER_K ** 2 * t_min ** 2 * bound / Kb == pytest.approx(F, rel=1e-2)  # 3 digits

def test_diameter_below_the_hard_core_range_is_refused(model):
    # d -> 0 let the superhelix collapse (r -> 0, writhe per length diverging): at d = 0
    # the curve had been flat at 630 nm with 2.5 pN nm of torque from 5 turns on
    with pytest.raises(ParameterError, match=r"diameter must lie in \[1, 20\] nm"):
        model.curve(2.0, [0.0, 1.0], {"diameter": 0.5})


def test_plateau_torque_rises_with_the_hard_core(model):
    # a thicker superhelix needs a larger torque to hold its writhe, and its lower writhe
    # per length makes the post-buckling slope steeper (Marko-Siggia; here d = 1-7 nm)
    # (at d = 7 nm the plateau torque is beyond the end loop's eq.-18 cut, m > 0.56, which
    # the model says; with the scaling end loop, the default until the fourth session of
    # 2026-12-24, d = 8 nm was inside the window, but with the chain's end loop (eq. D7)
    # it buckles at 11 turns and nears the stretched state's limit from 15.25, inside it)
    t = np.arange(0.0, 17.0 + 1e-9, 0.25)
    rows = [model.curve(2.0, t, {"diameter": d}).transition() for d in (1.0, 2.0, 4.0)]
    with pytest.warns(PlectonemeWarning, match="beyond m = 0.56"):   # its plateau: m 0.6
        rows.append(model.curve(2.0, t, {"diameter": 7.0}).transition())
    plateau = [r["plateau_torque_pNnm"] for r in rows]
    slope = [r["post_buckling_slope_nm_per_turn"] for r in rows]
    assert all(np.isfinite(plateau)) and all(np.diff(plateau) > 1.0)
    assert all(np.diff(slope) < -2.0)


@pytest.mark.parametrize("force, length", [
    (0.25, 750.0), (0.3, 750.0), (0.3, 3000.0), (0.5, 375.0), (1.0, 200.0), (1.0, 3000.0),
    (2.0, 375.0), (4.0, 10000.0), (10.0, 750.0),
])
def test_hat_curves_are_monotonic_and_bounded(model, force, length):
    # for turns >= 0 the mean extension never rises with the turns (beyond 1 nm per
    # quarter turn), never exceeds L and the torque is never negative; points outside the
    # model's range are NaN and announced (before: a 175-nm spike at 0.3 pN, 3 turns, from a
    # state whose Lk(tau) was flattened by the convexity guard)
    t = np.arange(0.0, length / 750.0 * (8.0 * math.sqrt(force) + 8.0) + 1e-9, 0.25)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", PlectonemeWarning)
        c = model.curve(force, t, {"length": length})
    z = c.extension_nm
    good = np.isfinite(z)
    assert good.sum() >= 5
    assert np.all(np.diff(z[good]) < 1.0)
    assert np.nanmax(z) < length
    assert np.nanmin(c.torque_pNnm) > -1e-9
    nan_states = [s for s, g in zip(c.state, good) if not g]
    assert all(s == "no-solution" for s in nan_states)
    if not good.all():
        assert any("reported as no-solution" in str(w.message) for w in caught)


def test_out_of_range_points_warn_and_are_nan(model):
    t = np.arange(0.0, 20.01, 1.0)
    with pytest.warns(PlectonemeWarning, match=f"less than {D.MIN_FREE_LAMBDAS:g} lambda"):
        c = model.curve(0.5, t)
    assert np.isnan(c.extension_nm[-1]) and c.state[-1] == "no-solution"
    assert np.isfinite(c.extension_nm[:10]).all()


def test_reference_conditions_are_inside_the_range(model):
    # the validated conditions (1-4 pN at 750 nm over the simulated turns, docs/data) have
    # no excluded point
    for F, top in ((1.0, 12.0), (2.0, 16.0), (3.0, 19.0), (4.0, 20.0)):
        with warnings.catch_warnings():
            warnings.simplefilter("error", PlectonemeWarning)
            c = model.curve(F, np.arange(0.0, top + 0.01, 0.25))
        assert np.isfinite(c.extension_nm).all()


def test_stretched_state_torque_limit():
    # the ground state of W1' leaves its forward well for the equator's (half of it beyond
    # the barrier top) at m = 0.73-0.79 for a >= 20 (a sharp crossover: 99% beyond the
    # barrier at m = 0.8, a = 100), earlier and more gradually at small a (0.61 at a = 0.25,
    # where thermal spread alone puts tangents past theta* ~ pi/2); at m = 0.5 there is no
    # barrier and nothing counts as beyond it
    t = W._table()
    assert 0.6 < t["m_valid"].min() and t["m_valid"].max() < 0.8
    big = np.exp(t["x"]) >= 20.0
    assert 0.72 < t["m_valid"][big].min()
    assert np.abs(np.diff(t["m_valid"])).max() < 0.02   # no step in the force
    assert W.beyond_barrier(24.0, 0.5) == 0.0
    assert W.beyond_barrier(100.0, 0.8) > 0.95
    m = W.max_torque(2.0, 205.0, KT) / (2 * math.sqrt(205.0 * 2.0))
    assert W.beyond_barrier(24.0, m - 0.01) < W.MAX_BEYOND_BARRIER < W.beyond_barrier(24.0, m + 0.01)
    # the model's torque grid stops there: at its last node (multiples of TAU_STEP_KT kT)
    # at or below that limit
    p = get_model("domains").domain_params(2.0, None)
    top, limit = D.tables(p)["tau"][-1], W.max_torque(2.0, 205.0, KT)
    assert limit - D.TAU_STEP_KT * KT < top <= limit


def test_points_in_blocks_equal_one_block(model, monkeypatch):
    # per-point results do not depend on how the points are split into blocks
    t = np.arange(0.0, 12.0, 0.25)
    whole = model.solve(2.0, t, with_division=False, states=True)
    monkeypatch.setattr(D, "BLOCK_ENTRIES", 1000)  # a few points per block
    parts = model.solve(2.0, t, with_division=False, states=False)
    assert "_P" not in parts
    for k in ("extension_nm", "torque_pNnm", "free_energy", "p_buckled", "extension_std_nm"):
        np.testing.assert_allclose(parts[k], whole[k], rtol=1e-9, atol=1e-9)


def test_per_state_arrays_are_refused_beyond_their_budget(model, monkeypatch):
    monkeypatch.setattr(D, "MAX_STATE_ENTRIES", 10_000)
    with pytest.raises(ParameterError, match="states=False"):
        model.solve(2.0, np.arange(0.0, 20.0, 0.01))
    # HatCurve does not need them: any number of points
    assert np.isfinite(model.curve(2.0, np.arange(0.0, 5.0, 0.01)).extension_nm).all()


def test_long_molecule_plateau_is_smooth(model):
    # the Lp quadrature resolves the plateau's Gaussian in Lp at any length (lp_width):
    # with fixed L/40 steps (250 nm at 10 um, against a 63-nm wide Gaussian) the plateau
    # torque oscillated by 0.4 pN nm with a period of 6 turns
    t = np.arange(84.0, 92.0, 0.25)
    c = model.curve(2.0, t, {"length": 10000.0})
    assert np.ptp(c.torque_pNnm) < 0.05
    assert np.all(np.diff(c.extension_nm) < 0) and np.abs(np.diff(c.extension_nm, 2)).max() < 0.5


def test_summaries_converged_in_the_torque_step(monkeypatch):
    # halving the tables' torque step changes the 1 pN transition by < 0.05 nm of jump and
    # < 0.005 pN nm of overshoot (with the stretched table's Hermite in m, before the
    # spline, the jump moved by 1-2 nm between such steps: docs/models.md, "Fixed dLk")
    grid = np.arange(3.0, 9.0, 0.05)
    prm = {"segment_length": 3.0}
    out = []
    for step in (D.TAU_STEP_KT, D.TAU_STEP_KT / 2):
        monkeypatch.setattr(D, "TAU_STEP_KT", step)
        D._prepared.cache_clear()
        out.append(get_model("domains").curve(1.0, grid, prm).transition())
    D._prepared.cache_clear()
    assert out[1]["jump_nm"] == pytest.approx(out[0]["jump_nm"], abs=0.05)
    assert out[1]["torque_overshoot_pNnm"] == pytest.approx(out[0]["torque_overshoot_pNnm"], abs=5e-3)
    assert out[1]["buckling_turns"] == pytest.approx(out[0]["buckling_turns"], abs=2e-3)


def test_no_solution_warning_counts_each_point_once(model):
    # before, the points capped at MAX_DOMAINS were also counted as "need a torque beyond the
    # stretched state's range" (7 + 1 + 7 for 8 NaN points at loop_free_energy -40 kT)
    import re
    t = np.arange(0.0, 20.01, 1.0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", PlectonemeWarning)
        c = model.curve(2.0, t, {"loop_free_energy": -40.0})
    msg = " ".join(str(w.message) for w in caught if "no-solution" in str(w.message))
    counts = [int(k) for k in re.findall(r"(\d+) point\(s\)", msg)]
    assert sum(counts) == int(np.isnan(c.extension_nm).sum()) > 0


def test_summary_reason_says_why_there_is_no_buckling(model):
    from plectoneme.curves import grid_summary
    # a grid that stops before buckling: not "the model has no buckling"
    _, why = grid_summary(model.curve(2.0, [0.0, 1.0, 2.0, 3.0]), 750.0)
    assert why["buckling_turns"] == "no buckled point on the grid of 0 to 3 turns"
    # a superhelix too costly to be detected before the range ends (d = 20 nm)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PlectonemeWarning)
        c = model.curve(2.0, np.arange(0.0, 20.01, 1.0), {"diameter": 20.0})
    _, why = grid_summary(c, 750.0)
    assert why["buckling_turns"].startswith("no buckled point before the model's range ends")
    _, why = grid_summary(get_model("wlc").curve(2.0, [0.0, 1.0, 2.0]), 750.0)
    assert why["buckling_turns"] == "the model has no buckling"
    # an analytic buckling point off the grid: before it or beyond it (before, a grid of
    # 20-25 turns at 2 pN was told "buckling lies beyond the grid": it lies before)
    marko = get_model("marko2007")
    _, why = grid_summary(marko.curve(2.0, np.arange(20.0, 25.01, 1.0)), 750.0)
    assert why["buckling_turns"] == "buckling lies before the grid of 20 to 25 turns"
    _, why = grid_summary(marko.curve(2.0, np.arange(0.0, 3.01, 1.0)), 750.0)
    assert why["buckling_turns"].endswith("lies beyond the grid of 0 to 3 turns")


def test_points_at_the_end_of_the_torque_range_are_reported():
    """A thick superhelix has a plateau torque near the stretched state's limit: states
    inside the fade of eq. (D2c) carry weight there and the result depends on where the
    range is cut.  Points with p_edge above P_EDGE_WARN get a warning of their own and are
    kept (d = 6 nm at 3 pN, the simulated chain: buckled from 10.5 turns, its plateau in
    the fade); above P_EDGE_MAX they are out of range (no-solution, NaN; d = 8 nm at 4 pN,
    which reaches the limit before it buckles).  At the simulation's d = 4 nm, 2 pN,
    0-16 turns nothing is said."""
    m = get_model("domains")
    t = np.arange(0.0, 30.01, 0.25)
    prm = {"diameter": 6.0, "segment_length": 3.0}
    r = m.solve(3.0, t, prm, with_division=False, states=False)
    pe = np.nan_to_num(r["p_edge"])
    kept = (pe > D.P_EDGE_WARN) & (pe <= D.P_EDGE_MAX) & r["ok"] \
        & (r["free_lambdas"] >= D.MIN_FREE_LAMBDAS) & (r["p_max_domains"] <= D.MAX_DOMAINS_WEIGHT)
    assert kept.sum() >= 10
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        c = m.curve(3.0, t, prm)
    texts = [str(w.message) for w in rec if issubclass(w.category, PlectonemeWarning)]
    assert any("depend on where the range is cut" in x for x in texts)
    assert np.all(np.isfinite(c.extension_nm[kept]))
    r = m.solve(4.0, t, {"diameter": 8.0}, with_division=False, states=False)
    pe = np.nan_to_num(r["p_edge"])
    over = (pe > D.P_EDGE_MAX) & r["ok"] & (r["free_lambdas"] >= D.MIN_FREE_LAMBDAS) \
        & (r["p_max_domains"] <= D.MAX_DOMAINS_WEIGHT)
    assert over.any()
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        c = m.curve(4.0, t, {"diameter": 8.0})
    texts = [str(w.message) for w in rec if issubclass(w.category, PlectonemeWarning)]
    assert any("more than 10% of their weight" in x and "no-solution" in x for x in texts)
    assert np.all(np.isnan(c.extension_nm[over]))
    assert all(c.state[i] == "no-solution" for i in np.flatnonzero(over))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        m.curve(2.0, np.arange(0.0, 16.01, 0.25))


def test_unphysical_points_are_reported_not_returned():
    # the last guard of _mark_out_of_range: a point whose mean extension is outside (0, L]
    # or whose torque is negative is no-solution, with a warning that says so, whatever
    # produced it (here planted in an otherwise valid result)
    n = 5
    t = np.arange(n, dtype=float)
    r = {"ok": np.ones(n, bool), "free_lambdas": np.full(n, 10.0),
         "p_max_domains": np.zeros(n), "p_edge": np.zeros(n),
         "extension_nm": np.array([700.0, 690.0, -25.0, 800.0, 650.0]),
         "torque_pNnm": np.array([0.0, 3.0, 6.0, 9.0, -2.0]),
         "p_buckled": np.zeros(n)}
    with pytest.warns(PlectonemeWarning, match="3 point\\(s\\) from 2 turns came out unphysical"):
        D._mark_out_of_range(r, t, 2.0, 205.0, 750.0)
    assert np.isfinite(r["extension_nm"][:2]).all() and np.isnan(r["extension_nm"][2:]).all()
    assert np.isnan(r["p_buckled"][2:]).all() and not r["ok"][2:].any()


def test_domains_beyond_the_loop_cut_are_warned(model):
    # the end loop's eq.-18 cut exists up to m = 0.56; beyond it its length is held at the
    # last value.  Where the domains that carry a point sit there (high force: the plateau of
    # DNA is at m = 0.57 at 6 pN), the curve says so; at 2 pN nothing is said
    t = np.arange(0.0, 30.0, 0.5)
    with pytest.warns(PlectonemeWarning, match="beyond m = 0.56"):
        c = model.curve(6.0, t)
    assert np.isfinite(c.extension_nm).sum() > 40
    with warnings.catch_warnings():
        warnings.simplefilter("error", PlectonemeWarning)
        model.curve(2.0, np.arange(0.0, 16.01, 0.5))


def test_linking_number_skewness_vanishes_at_zero_turns_and_is_small_in_range(model):
    """Eq. (D2d): the skewness of a state's linking number at fixed torque, sqrt(kT/2pi)
    chi'/chi^(3/2), is zero at dLk = 0 (chi is even in the torque) and small wherever the
    model is validated (DNA, d = 4 nm, 0.5-5 pN, the simulated chain), so the guard on it
    removes nothing there; the susceptibility ratio of eq. (D2e) is 1 at zero turns."""
    for F, top in ((0.5, 10.0), (2.0, 16.0), (5.0, 22.0)):
        r = model.solve(F, np.arange(0.0, top + 0.01, 0.5), {"segment_length": 3.0},
                        with_division=False, states=False)
        assert r["lk_skewness"][0] < 1e-9
        assert abs(r["susceptibility_ratio"][0] - 1.0) < 1e-9
        assert np.nanmax(r["lk_skewness"]) < 0.5 * D.LK_SKEW_MAX
        assert np.nanmax(r["susceptibility_ratio"]) < 0.2 * D.SUSCEPTIBILITY_RATIO_MAX


def test_collapse_of_the_stretched_state_before_buckling_is_no_solution(model):
    """At 10 pN with Kb = Kt = 300 pN nm^2 and a thick superhelix (d = 10 nm) the straight
    state reaches its torque limit (m ~ 0.75) before it buckles: its Lk(tau) turns sharply
    (skewness up to 1.5) and then its tangents cross into the equator well of eq. (W1')
    (extension susceptibility up to ~1900 times its zero-torque value, negative at one
    point), and the hat curve had risen by 45 nm with no warning (scripts/domains_fuzz.py).
    Those points are now no-solution with a warning that names the two measures."""
    prm = {"bend_modulus": 300.0, "twist_modulus": 300.0, "diameter": 10.0}
    t = np.arange(28.0, 40.01, 0.5)
    r = model.solve(10.0, t, prm, with_division=False, states=False)
    bad = ~((r["lk_skewness"] <= D.LK_SKEW_MAX) & (r["susceptibility_ratio"] > 0)
            & (r["susceptibility_ratio"] <= D.SUSCEPTIBILITY_RATIO_MAX))
    assert bad.sum() >= 5
    assert np.nanmax(r["lk_skewness"]) > 1.0 and np.nanmin(r["susceptibility_ratio"]) < 0
    with pytest.warns(PlectonemeWarning, match="skewed by more than 0.25.*susceptibility"):
        c = model.curve(10.0, t, prm)
    assert np.all(np.isnan(c.extension_nm[bad]))
    good = np.isfinite(c.extension_nm)
    before = good & (t < t[bad][0])
    assert before.sum() >= 6 and np.all(np.diff(c.extension_nm[before]) < 0)
