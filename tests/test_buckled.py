"""Section 2: finite post-buckled rods (eqs. 11-13), both readings, limits and statements."""

import math

import numpy as np
import pytest

from plectoneme.buckled import buckled_branch, solve_buckled, torque_range
from plectoneme.errors import ParameterError
from plectoneme.kirchhoff import integrate_from_solution
from plectoneme.params import RodModuli

MOD = RodModuli(205.0, 431.0)


def crit(F):
    return 2 * math.sqrt(MOD.bend_modulus * F)


@pytest.mark.parametrize("reading", ["exact", "paper"])
@pytest.mark.parametrize("F", [0.5, 1.0, 2.0])
def test_solution_satisfies_eq12(F, reading):
    L = 200.0
    for frac in (0.0, 0.3, 0.7, 0.95):
        st = solve_buckled(F, frac * crit(F), L, MOD, 1, reading)
        lam = st.lam
        # M3 lambda / Kb = sqrt((1 + z1)(1 + z3))
        assert st.torque * lam / MOD.bend_modulus == pytest.approx(
            math.sqrt((1 + st.z1) * (1 + st.z3)), abs=1e-12)
        assert st.k2 == pytest.approx((1 - st.z1) / (st.z3 - st.z1), rel=1e-12)
        sol = st.solution()
        # boundary condition (11): Z'(+-L/2) = 1
        assert sol.z(np.array([L / 2, -L / 2])) == pytest.approx([1.0, 1.0], abs=1e-10)
        # eq. (13) equals Z(L/2) - Z(-L/2) of the closed form
        assert st.extension == pytest.approx(float(sol.Z(L / 2) - sol.Z(-L / 2)), rel=1e-12)


def test_exact_buckled_shape_is_an_equilibrium_with_clamped_tangents():
    F, L = 1.0, 200.0
    st = solve_buckled(F, 0.6 * crit(F), L, MOD)
    sol = st.solution()
    s = np.linspace(-L / 2, L / 2, 41)
    ig = integrate_from_solution(sol, 0.0, s)
    assert np.max(np.abs(ig.position - sol.position(s))) < 1e-8 * st.lam
    np.testing.assert_allclose(ig.tangent[[0, -1]], [[0, 0, 1], [0, 0, 1]], atol=1e-9)
    assert ig.position[-1, 2] - ig.position[0, 2] == pytest.approx(st.extension, rel=1e-10)


@pytest.mark.parametrize("reading", ["exact", "paper"])
def test_zero_torque_is_the_planar_loop_and_long_rod_limit(reading):
    F = 1.0
    lam = math.sqrt(205.0 / F)
    st = solve_buckled(F, 0.0, 200.0, MOD, 1, reading)
    assert st.z1 == -1.0
    for L in (500.0, 2000.0, 10000.0):
        st = solve_buckled(F, 0.0, L, MOD, 1, reading)
        # 1 - zeta -> 4 lambda / L for L >> lambda (the homoclinic loop's shortening)
        assert (1 - st.zeta) == pytest.approx(4 * lam / L, rel=1e-8)


@pytest.mark.parametrize("reading", ["exact", "paper"])
def test_zeta_monotone_and_reaches_one_at_top_of_range(reading):
    for F in (0.5, 1.0, 2.0):
        br = buckled_branch(F, 200.0, MOD, 1, reading, 120)
        zeta = np.array([b.zeta for b in br])
        torque = np.array([b.torque for b in br])
        assert np.all(np.diff(torque) > 0)
        assert np.all(np.diff(zeta) > 0)  # minimal at M3 = 0, rod progressively straightened
        assert zeta[-1] == pytest.approx(1.0, abs=1e-6)


def test_paper_reading_statements_under_figures_2_and_3():
    # zeta -> 1 exactly at M3 = 2 sqrt(Kb F); z3 falls from 2/k^2 - 1 (not 2/k^2 + 1) to 1
    for F in (0.5, 1.0, 2.0):
        rng = torque_range(F, 200.0, MOD, 1, "paper")
        assert rng.max_torque == pytest.approx(crit(F), rel=1e-14)
        top = solve_buckled(F, crit(F), 200.0, MOD, 1, "paper")
        assert top.zeta == pytest.approx(1.0, abs=1e-12)
        bottom = solve_buckled(F, 0.0, 200.0, MOD, 1, "paper")
        assert bottom.z3 == pytest.approx(2 / bottom.k2 - 1, rel=1e-14)
        br = buckled_branch(F, 200.0, MOD, 1, "paper", 80)
        z3 = np.array([b.z3m1 for b in br])
        assert np.all(np.diff(z3) < 0)  # z3 decreasing monotonically with torque
        k2 = np.array([b.k2 for b in br])
        assert np.ptp(k2) < 1e-15  # k fixed by L/(2 lambda) = K(k)
    # 1 - zeta at M3 = 0 scales as F^(-1/2) (i.e. as lambda)
    d = [1 - solve_buckled(F, 0.0, 200.0, MOD, 1, "paper").zeta for F in (0.5, 2.0)]
    assert d[0] / d[1] == pytest.approx(2.0, rel=0.05)
    # Figure 3: z3 ~ 1, and z3 - 1 -> 0 as L grows
    z = [solve_buckled(1.0, 10.0, L, MOD, 1, "paper").z3m1 for L in (200.0, 500.0, 1000.0)]
    assert z[0] < 1e-4 and z[0] > z[1] > z[2] > 0


def test_exact_branch_buckles_above_two_sqrt_kbf_for_finite_length():
    for F in (0.5, 1.0, 2.0):
        lam = math.sqrt(205.0 / F)
        for L in (200.0, 1000.0):
            rng = torque_range(F, L, MOD, 1, "exact")
            expected = crit(F) * math.sqrt(1 + (math.pi * lam / L) ** 2)
            assert rng.max_torque == pytest.approx(expected, rel=1e-9)
            assert rng.max_torque > crit(F)
    # z3 -> 1 as L grows at fixed F (exact reading, at fixed scaled torque)
    z = [solve_buckled(1.0, 0.5 * crit(1.0), L, MOD).z3m1 for L in (200.0, 500.0, 1000.0)]
    assert z[0] > z[1] > z[2] > 0


def test_every_length_scales_with_lambda():
    a = solve_buckled(1.0, 0.4 * crit(1.0), 300.0, MOD)
    b = solve_buckled(4.0, 0.4 * crit(4.0), 150.0, MOD)  # same L / lambda, same scaled torque
    assert a.zeta == pytest.approx(b.zeta, rel=1e-12)
    assert a.z1 == pytest.approx(b.z1, abs=1e-12)


def test_higher_branch():
    st = solve_buckled(1.0, 10.0, 600.0, MOD, branch=2)
    sol = st.solution()
    # 2n - 1 = 3 half-waves: z = 1 at the ends and at +-L/6 (u = +-K)
    assert sol.z(np.array([600.0 / 6, 300.0])) == pytest.approx([1.0, 1.0], abs=1e-10)


@pytest.mark.parametrize("kw,match", [
    ({"force": 0.0, "torque": 1.0, "length": 200.0}, "force"),
    ({"force": 1.0, "torque": 1.0, "length": -5.0}, "length"),
    ({"force": 1.0, "torque": float("nan"), "length": 200.0}, "torque"),
    ({"force": 1.0, "torque": 40.0, "length": 200.0}, r"torque must lie in \[-29.35"),
    ({"force": 1.0, "torque": 1.0, "length": 200.0, "branch": 0}, "branch"),
    ({"force": 1.0, "torque": 1.0, "length": 200.0, "reading": "printed"}, "reading"),
    ({"force": 1.0, "torque": 1.0, "length": 40.0, "reading": "paper"}, "length"),
])
def test_bad_inputs(kw, match):
    with pytest.raises(ParameterError, match=match):
        solve_buckled(moduli=MOD, **kw)


def test_negative_torque_mirror():
    a = solve_buckled(1.0, 12.0, 200.0, MOD)
    b = solve_buckled(1.0, -12.0, 200.0, MOD)
    assert a.zeta == b.zeta and b.torque == -12.0


@pytest.mark.parametrize("force,branch", [(1e-6, 1), (1e-3, 1), (0.05, 1), (0.3, 2)])
def test_paper_reading_below_the_branch_names_force_and_length_with_their_ranges(force, branch):
    """L / (2 lambda) > (2n-1) pi/2 binds force and length: the message gives both bounds
    (it said "length: ..." even when the force was the one too small)."""
    L, j = 200.0, 2 * branch - 1
    f_min = MOD.bend_modulus * (j * math.pi / L) ** 2
    l_min = j * math.pi * math.sqrt(MOD.bend_modulus / force)
    with pytest.raises(ParameterError) as info:
        solve_buckled(force, 0.1, L, MOD, branch, "paper")
    msg = str(info.value)
    assert not msg.startswith("length:")
    assert msg.startswith("force must be > ") and " pN at length 200 nm, or length > " in msg
    f_bound = float(msg.split("force must be > ")[1].split(" pN")[0])
    bound = float(msg.split("or length > ")[1].split(" nm")[0])
    # the bounds shown are rounded up (6 digits): never below the true ones
    assert f_min <= f_bound <= f_min * (1 + 1e-5) and l_min <= bound <= l_min * (1 + 1e-5)
    assert f"branch {branch}" in msg and f"got force {force!r} pN" in msg
    # just above both bounds the rod has a solution
    assert solve_buckled(f_bound * 1.001, 0.0, L, MOD, branch, "paper").zeta < 1.0
    assert solve_buckled(force, 0.0, bound * 1.001, MOD, branch, "paper").zeta < 1.0
