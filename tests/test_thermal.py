"""Section 4: fluctuating rods, both closures, the readings of docs/paper-notes.md."""

import json
import math

import numpy as np
import pytest

from plectoneme.cli import main
from plectoneme.errors import NoSolutionError, ParameterError
from plectoneme.kirchhoff import RodSolution
from plectoneme.params import RodModuli
from plectoneme.plectoneme import _SCALED, _radial, closure_residual, solve_plectoneme
from plectoneme.plectoneme import buckling_turns as t0_buckling_turns
from plectoneme.thermal import (
    ThermalModel,
    fluctuation_density,
    geometry_table,
    hat_curve,
    moroz_nelson_torque,
    moroz_nelson_zeta,
    solve_thermal,
)
from plectoneme.units import KB_PN_NM_PER_K

MOD = RodModuli(205.0, 431.0)
L = 750.0
kT = KB_PN_NM_PER_K * 300.0


def edges(model):
    tb = model.buckling_turns_torque
    return solve_thermal(model, tb * (1 - 1e-9)), solve_thermal(model, tb * (1 + 1e-9))


def test_moroz_nelson_zero_twist_is_the_wlc():
    for F in (0.5, 1.0, 2.0, 5.0):
        z = moroz_nelson_zeta(F, 0.0, L, MOD, 300.0)
        wlc = 1 - kT / (2 * math.sqrt(MOD.bend_modulus * F)) + kT / (F * L)
        # the -1/32 in eq. (27) is a correction of relative order (kT)^2 / (Kb F)
        assert abs(z - wlc) < 0.01 * kT**2 / (MOD.bend_modulus * F)
    assert moroz_nelson_zeta(1.0, 0.0, L, MOD, 0.0) == 1.0


def test_pre_buckling_torque_linear_with_softened_stiffness():
    for F in (1.0, 3.0):
        m = ThermalModel(F, L, MOD)
        turns = np.linspace(0.5, 0.95 * m.buckling_turns_torque, 6)
        M = np.array([solve_thermal(m, float(n)).torque for n in turns])
        k = 2 * math.pi / (L / MOD.twist_modulus
                           + L * kT / (4 * MOD.bend_modulus * math.sqrt(MOD.bend_modulus * F)))
        np.testing.assert_allclose(M / turns, k, rtol=1e-13)
        assert k < 2 * math.pi * MOD.twist_modulus / L  # softened by the fluctuations
    assert moroz_nelson_torque(1.0, 3.0, L, MOD, 0.0) == pytest.approx(
        2 * math.pi * MOD.twist_modulus * 3.0 / L)


def test_buckling_delay_is_sqrt2_L_kT_over_8_pi_Kb():
    delay = math.sqrt(2) * L * kT / (8 * math.pi * MOD.bend_modulus)
    for F in (1.0, 2.0, 3.0):
        m = ThermalModel(F, L, MOD)
        assert m.buckling_turns_torque - t0_buckling_turns(F, L, MOD) == pytest.approx(delay,
                                                                                      rel=1e-12)


# Numbers of "an independent reading" quoted in issue #4 (L = 750 nm, Kb = 205, Kt = 431,
# T = 300 K, free-energy closure with the defaults), and its constant-torque jumps.
ISSUE4 = {1.0: (6.46, 645.5, 214.0, 12.7, 21.0),
          2.0: (8.78, 675.3, 212.0, 17.9, 16.0),
          3.0: (10.57, 688.7, 210.0, 21.9, 13.0)}


@pytest.mark.parametrize("F", [1.0, 2.0, 3.0])
def test_reproduces_the_independent_reading_of_issue_4(F):
    tb, ext0, jump, plateau, ct_jump = ISSUE4[F]
    m = ThermalModel(F, L, MOD)
    assert m.buckling_turns_torque == pytest.approx(tb, abs=0.006)
    assert solve_thermal(m, 0.0).extension_nm == pytest.approx(ext0, abs=0.06)
    a, b = edges(m)
    assert a.extension_nm - b.extension_nm == pytest.approx(jump, abs=0.6)
    assert abs(b.torque) == pytest.approx(plateau, abs=0.06)
    a, b = edges(ThermalModel(F, L, MOD, closure="constant-torque"))
    assert a.extension_nm - b.extension_nm == pytest.approx(ct_jump, abs=0.6)


def test_low_temperature_recovers_section_3():
    F = 2.0
    st0 = solve_plectoneme(F, t0_buckling_turns(F, L, MOD) * (1 + 1e-12), L, MOD)
    st1 = solve_plectoneme(F, t0_buckling_turns(F, L, MOD) + 2, L, MOD)
    m = ThermalModel(F, L, MOD, temperature=0.01)
    a, b = edges(m)
    c = solve_thermal(m, m.buckling_turns_torque + 2)
    assert a.extension_nm - b.extension_nm == pytest.approx(L - st0.extension_nm, rel=1e-3)
    assert (c.extension_nm - b.extension_nm) / 2 == pytest.approx(
        (st1.extension_nm - st0.extension_nm) / 2, rel=1e-3)
    assert b.torque == pytest.approx(st0.torque, rel=1e-4)
    # with eq. (35) as printed the T -> 0 limit is not Section 3 (jump near 140 nm)
    mp = ThermalModel(F, L, MOD, temperature=0.01, helix_energy="printed")
    a, b = edges(mp)
    assert a.extension_nm - b.extension_nm == pytest.approx(140.0, abs=1.0)
    # temperature 0 is Section 3 itself
    t0 = solve_thermal(ThermalModel(F, L, MOD, temperature=0.0), 10.0)
    assert t0.extension_nm == solve_plectoneme(F, 10.0, L, MOD).extension_nm


def test_torque_at_buckling_jumps_or_not_as_each_closure_implies():
    for F in (1.0, 3.0):
        Mc = math.sqrt(2 * MOD.bend_modulus * F)
        a, b = edges(ThermalModel(F, L, MOD))
        assert a.torque == pytest.approx(Mc, rel=1e-8) and b.torque < 0.9 * Mc  # drops
        a, b = edges(ThermalModel(F, L, MOD, closure="constant-torque"))
        assert b.torque == pytest.approx(a.torque, rel=1e-8)  # continuous
        fe = edges(ThermalModel(F, L, MOD))
        ct = edges(ThermalModel(F, L, MOD, closure="constant-torque"))
        assert (ct[0].extension_nm - ct[1].extension_nm) < (fe[0].extension_nm - fe[1].extension_nm)


@pytest.mark.parametrize("closure", ["free-energy", "constant-torque"])
def test_equations_28_to_33_hold_at_the_solution(closure):
    m = ThermalModel(2.0, L, MOD, closure=closure)
    pt = solve_thermal(m, 12.0)
    assert pt.state == "plectoneme"
    sol = RodSolution(pt.z1, pt.z3m1, 1.0, _SCALED)
    lam = m.lam
    assert abs(_radial(sol, pt.s1_nm / lam)) < 1e-6  # eq. (28), in units of lambda
    if closure == "free-energy":
        assert abs(closure_residual(pt.z1, pt.z3m1, "rod-torsion")) < 1e-6  # eq. (29)
        mu = math.sqrt((1 + pt.z1) * (2 + pt.z3m1))
    else:
        mu = math.sqrt(2.0)
    assert abs(pt.torque) * lam / MOD.bend_modulus == pytest.approx(mu, rel=1e-12)  # eq. (30)
    from plectoneme.elliptic import ellipk_p

    assert sol.c * pt.L1_nm / (2 * lam) == pytest.approx(ellipk_p(sol.p), rel=1e-12)  # (31)
    assert abs(pt.residuals["eq32"]) < 1e-10 and abs(pt.residuals["eq33"]) < 1e-12


def test_constant_torque_cannot_satisfy_eq29():
    """At M3 lambda/Kb = sqrt(2) the rod-torsion closure's left side is >= 1.5 > 1."""
    tab = geometry_table("constant-torque")
    for x in np.linspace(tab.x_min, tab.x_max, 7):
        g = tab(float(x))
        mu = math.sqrt(2.0)
        lhs = 1.5 * mu * math.sqrt(2 * mu * mu * (1 - g.z_s1) + mu * mu / 4)
        assert lhs >= 1.5
    with pytest.raises(NoSolutionError):
        closure_residual(0.0, 1e-6, "rod-torsion")  # z1 from eq. (30) near 0: no min cut


def test_geometry_fixed_by_z3_m_and_Lf_linear_in_turns():
    m = ThermalModel(2.0, L, MOD)
    g = geometry_table("free-energy")(-3.0)
    p = [m.at_geometry(g, n) for n in (10.0, 11.0, 12.0)]
    assert p[0].torque == p[1].torque == p[2].torque
    assert p[2].helix_turns - p[1].helix_turns == pytest.approx(p[1].helix_turns - p[0].helix_turns)
    assert p[2].Lf_nm - p[1].Lf_nm == pytest.approx(p[1].Lf_nm - p[0].Lf_nm)


def test_printed_eq37_is_not_thermodynamically_consistent():
    """-d/dF of (G_flc - F zeta) should be zeta (length-independent part of eq. 27)."""
    F, h = 1.5, 1e-5

    def zeta_inf(F):
        P2 = MOD.bend_modulus * F / kT**2
        return 1 - 0.5 / math.sqrt(P2 - 1 / 32)

    for form, consistent in (("moroz-nelson", True), ("printed", False)):
        g = lambda F, form=form: fluctuation_density(F, 0.0, MOD, 300.0, form) - F * zeta_inf(F)
        minus_dgdF = -(g(F + h) - g(F - h)) / (2 * h)
        assert (abs(minus_dgdF - zeta_inf(F)) < 1e-6) == consistent


def test_hat_curve_symmetry_summary_and_no_extrapolation():
    m = ThermalModel(2.0, L, MOD)
    turns = np.array([-12.0, -4.0, 0.0, 4.0, 12.0])
    c = hat_curve(m, turns)
    assert c.extension_nm[0] == c.extension_nm[-1] and c.extension_nm[1] == c.extension_nm[3]
    assert c.torque_pNnm[0] == -c.torque_pNnm[-1] and c.torque_pNnm[2] == 0.0
    c = hat_curve(m, np.arange(0, 40.01, 0.5))
    assert "no-solution" in c.state
    bad = [i for i, s in enumerate(c.state) if s == "no-solution"]
    assert np.all(np.isnan(c.extension_nm[bad]))
    assert c.post_buckling_slope_nm_per_turn == pytest.approx(-61.9, abs=0.5)


def test_bad_inputs():
    with pytest.raises(ParameterError, match="force"):
        ThermalModel(0.0)
    with pytest.raises(ParameterError, match="temperature"):
        ThermalModel(1.0, temperature=-1.0)
    with pytest.raises(ParameterError, match="closure"):
        ThermalModel(1.0, closure="magic")
    with pytest.raises(ParameterError, match="turns"):
        solve_thermal(ThermalModel(1.0), float("nan"))


def test_curve_cli_contract(capsys, tmp_path):
    rc = main(["curve", "--model", "purohit2008", "--force", "1", "2", "--turns", "0:12:4",
               "--json", "--plot", str(tmp_path / "c.png")])
    d = json.loads(capsys.readouterr().out)
    assert rc == 0 and (tmp_path / "c.png").exists()
    assert set(d) == {"parameters", "curves"} and len(d["curves"]) == 2
    c = d["curves"][1]
    for k in ("force_pN", "turns", "extension_nm", "torque_pNnm", "buckled", "buckling_turns",
              "jump_nm", "post_buckling_slope_nm_per_turn", "plateau_torque_pNnm"):
        assert k in c
    assert c["turns"] == [0.0, 4.0, 8.0, 12.0] and c["buckled"] == [False, False, False, True]
    assert c["post_buckling_slope_nm_per_turn"] is None  # one buckled point: no slope (null)
    rc = main(["curve", "--force", "2", "--turns", "0:4:1", "--csv", str(tmp_path / "c.csv")])
    assert rc == 0 and len((tmp_path / "c.csv").read_text().splitlines()) == 6
    rc = main(["curve", "--force", "2", "--turns", "0:4:-1"])
    assert rc == 2 and "STEP must be > 0" in capsys.readouterr().err
    rc = main(["curve", "--model", "purohit2008", "--force", "2", "--turns", "0:4:1",
               "--temperature", "0", "--json"])
    d = json.loads(capsys.readouterr().out)
    assert d["curves"][0]["extension_nm"][0] == L


def test_shipped_geometry_tables_equal_a_fresh_build():
    """The package ships the parameter-independent table nodes (issue 13, item 10); they must
    be exactly what the solver gives today (regenerate with
    ``python -m plectoneme.thermal --write-tables`` after a change, bumping TABLE_VERSION)."""
    import numpy as np

    from plectoneme import thermal

    for closure in thermal.CLOSURES:
        shipped = thermal.load_shipped_nodes(closure)
        assert shipped is not None, "geometry_tables.npz missing or stale"
        fresh = thermal.build_geometry_nodes(closure)
        assert set(shipped) == set(fresh)
        for k in fresh:
            # 1e-7, not 1e-12: the rows come from root finding and quadrature, whose last
            # digits follow the numpy/scipy build (4.7e-9 seen with numpy 2.4.6 and scipy
            # 1.17.1 against the build the tables were written with); a stale table after a
            # change of the physics differs by far more
            np.testing.assert_allclose(shipped[k], fresh[k], rtol=1e-7, atol=0, err_msg=k)
        a = thermal.GeometryTable(closure)
        b = thermal.GeometryTable(closure, shipped=False)
        x = np.linspace(a.x_min, a.x_max, 37)
        np.testing.assert_allclose(a.arrays(x).radius, b.arrays(x).radius, rtol=1e-12)
