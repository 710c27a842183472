"""The common transition summary (curves.transition_summary): definitions of issue 10."""

import math

import numpy as np
import pytest

from plectoneme.curves import transition_summary
from plectoneme.models import get_model


def _synthetic(t, tb=7.0, width=0.3, jump=40.0, slope=-40.0, plateau=18.0, k_pre=3.0):
    """Two linear branches (unbuckled flat minus a small parabola, buckled line) and a
    logistic P(buckled) centred at tb; torque pre-buckling linear, then a plateau."""
    p = 1.0 / (1.0 + np.exp(-(t - tb) / width))
    eu = 670.0 - 0.5 * t**2
    eu_tb = 670.0 - 0.5 * tb**2
    eb = eu_tb - jump + slope * (t - tb)
    ext = (1 - p) * eu + p * eb
    tor = np.where(t < tb, k_pre * t, plateau)
    return p, eu, eb, ext, tor


def test_recovers_constructed_quantities():
    t = np.arange(0.0, 20.01, 0.25)
    p, eu, eb, ext, tor = _synthetic(t)
    s = transition_summary(t, ext, tor, p, eb, eu)
    assert s["buckling_turns"] == pytest.approx(7.0, abs=1e-9)  # symmetric logistic
    # the unbuckled branch is curved: linear interpolation between 6.75 and 7.25 errs by
    # 0.5 * 0.25^2 = 0.03 nm
    assert s["jump_nm"] == pytest.approx(40.0, abs=0.05)
    assert s["ext0_nm"] == pytest.approx(ext[0])
    # window 8..13 turns: P = 1 - O(exp(-3.3)) ... the mixture bends the line near 8
    assert s["post_buckling_slope_nm_per_turn"] == pytest.approx(-40.0, rel=0.01)
    assert s["plateau_torque_pNnm"] == pytest.approx(18.0)
    assert s["torque_overshoot_pNnm"] == pytest.approx(3.0 * 6.75)


def test_errors_propagate():
    t = np.arange(0.0, 20.01, 0.5)
    p, eu, eb, ext, tor = _synthetic(t, width=1.0)
    ones = np.ones_like(t)
    s = transition_summary(t, ext, tor, p, eb, eu, extension_err_nm=2 * ones,
                           torque_err_pNnm=0.1 * ones, p_buckled_err=0.02 * ones,
                           extension_buckled_err_nm=ones, extension_unbuckled_err_nm=ones)
    assert s["buckling_turns_err"] > 0
    assert s["jump_nm_err"] == pytest.approx(math.sqrt(2) * math.hypot(0.5, 0.5), rel=0.5)
    # window 8..13 on a 0.5-turn grid: 11 points; equal errors s give the textbook
    # s / sqrt(sum (x - mean x)^2) of a straight line's slope and s / sqrt(n) of a mean
    x = t[(t >= s["buckling_turns"] + 1 - 1e-9) & (t <= s["buckling_turns"] + 6 + 1e-9)]
    assert x.size == 11
    assert s["post_buckling_slope_nm_per_turn_err"] == pytest.approx(
        2.0 / math.sqrt(((x - x.mean()) ** 2).sum()), rel=1e-12)
    assert s["plateau_torque_pNnm_err"] == pytest.approx(0.1 / math.sqrt(11), rel=1e-12)


def test_slope_and_plateau_are_the_curves_not_the_sampling():
    """On a curved post-buckling curve the slope and plateau do not depend on the points'
    errors: a simulation whose points ran for different lengths (errors differing by 4x)
    reports what an exact curve on the same turns does (finding 20 of
    docs/domains-history.md: a 1 / err^2-weighted line moved the 0.5 pN, 750 nm slope from
    -49.9 to -52.8 nm/turn), and the errors are the points' propagated, not inflated by
    the curvature."""
    t = np.arange(0.0, 16.01, 0.5)
    p, eu, eb, ext, tor = _synthetic(t)
    ext = ext + np.where(t > 8.0, 1.5 * (t - 8.0) ** 2, 0.0)   # the slope flattens
    tor = tor + np.where(t > 8.0, 0.05 * (t - 8.0) ** 2, 0.0)  # the torque rises
    exact = transition_summary(t, ext, tor, p, eb, eu)
    rng = np.random.default_rng(5)
    ee = np.where(t < 10.0, 1.0, 4.0) * rng.uniform(0.8, 1.2, t.size)
    te = 0.05 * ee
    s = transition_summary(t, ext, tor, p, eb, eu, extension_err_nm=ee, torque_err_pNnm=te)
    for q in ("post_buckling_slope_nm_per_turn", "plateau_torque_pNnm"):
        assert s[q] == pytest.approx(exact[q], rel=1e-12)
    sel = (t >= exact["buckling_turns"] + 1 - 1e-9) & (t <= exact["buckling_turns"] + 6 + 1e-9)
    x = t[sel]
    c = (x - x.mean()) / ((x - x.mean()) ** 2).sum()
    assert s["post_buckling_slope_nm_per_turn_err"] == pytest.approx(
        math.sqrt((c**2 * ee[sel] ** 2).sum()), rel=1e-12)
    assert s["plateau_torque_pNnm_err"] == pytest.approx(
        math.sqrt((te[sel] ** 2).sum()) / sel.sum(), rel=1e-12)
    # the weighted line the summary used before would have moved with the errors
    w = 1.0 / ee[sel] ** 2
    weighted = np.polyfit(x, ext[sel], 1, w=np.sqrt(w))[0]
    assert abs(weighted - exact["post_buckling_slope_nm_per_turn"]) > 0.5


def test_not_determined_on_a_short_grid():
    """Buckling beyond the grid and a plateau window with < 3 points are NaN, not numbers."""
    t = np.arange(0.0, 3.01, 1.0)
    p, eu, eb, ext, tor = _synthetic(t)
    s = transition_summary(t, ext, tor, p, eb, eu)
    for k in ("buckling_turns", "jump_nm", "post_buckling_slope_nm_per_turn",
              "plateau_torque_pNnm"):
        assert math.isnan(s[k]) and math.isnan(s[k + "_err"])
    t = np.arange(0.0, 9.01, 1.0)  # buckles at 7, window 8..13 has two points
    p, eu, eb, ext, tor = _synthetic(t)
    s = transition_summary(t, ext, tor, p, eb, eu)
    assert math.isfinite(s["buckling_turns"])
    assert math.isnan(s["post_buckling_slope_nm_per_turn"])


def test_analytic_model_summary_matches_its_own():
    """For a model with P in {0, 1} the common summary agrees with the model's exact one to
    the grid resolution (buckling at the midpoint of the bracketing grid points)."""
    t = np.arange(0.0, 20.01, 0.25)
    c = get_model("purohit2008").curve(2.0, t)
    s = c.transition()
    assert abs(s["buckling_turns"] - c.buckling_turns) <= 0.125 + 1e-12
    assert s["jump_nm"] == pytest.approx(c.jump_nm, rel=0.05)
    assert s["plateau_torque_pNnm"] == pytest.approx(c.plateau_torque_pNnm, rel=0.01)
    m = get_model("marko2007").curve(2.0, t).transition()
    assert abs(m["jump_nm"]) < 2.0  # continuous transition: no jump beyond grid error


def test_rejects_misaligned_or_unsorted():
    t = np.arange(5.0)
    with pytest.raises(ValueError):
        transition_summary(t, t[:-1], t, t, t, t)
    with pytest.raises(ValueError):
        transition_summary(t[::-1], t, t, t, t, t)


def test_unknown_errors_stay_unknown():
    # errors given as NaN (a one-chain simulation has no scatter) make every error that rests
    # on them NaN, never 0 (before, NaN became 0.0 and the summary had zero error bars);
    # errors not given at all (a model's curve) are exact, 0
    t = np.arange(0.0, 20.01, 0.25)
    p, eu, eb, ext, tor = _synthetic(t)
    nan = np.full(t.size, np.nan)
    s = transition_summary(t, ext, tor, p, eb, eu, extension_err_nm=nan, torque_err_pNnm=nan,
                           p_buckled_err=nan, extension_buckled_err_nm=nan,
                           extension_unbuckled_err_nm=nan)
    exact = transition_summary(t, ext, tor, p, eb, eu)
    for q in ("ext0_nm", "buckling_turns", "jump_nm", "post_buckling_slope_nm_per_turn",
              "plateau_torque_pNnm", "torque_overshoot_pNnm"):
        assert s[q] == pytest.approx(exact[q])            # the values do not change
        assert math.isnan(s[q + "_err"]) and exact[q + "_err"] == 0.0
    # one unknown error in the slope's window: the slope's error is unknown
    e = np.full(t.size, 0.5)
    e[np.argmin(np.abs(t - 10.0))] = np.nan
    s = transition_summary(t, ext, tor, p, eb, eu, extension_err_nm=e)
    assert math.isnan(s["post_buckling_slope_nm_per_turn_err"])
    assert s["ext0_nm_err"] == 0.5
