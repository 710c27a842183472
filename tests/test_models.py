"""Models side by side (issue #5): limits, symmetry, the trap ensemble, the CLI."""

import json
import math
import warnings

import numpy as np
import pytest

from plectoneme.cli import main
from plectoneme.errors import ModelConsistencyWarning, ParameterError, PlectonemeWarning
from plectoneme.models import MODEL_NAMES, get_model, trap_curve
from plectoneme.units import KB_PN_NM_PER_K

kT = KB_PN_NM_PER_K * 300.0
Kb, Kt, L = 205.0, 431.0, 750.0
TURNS = np.linspace(-25.0, 25.0, 101)


@pytest.mark.parametrize("name", MODEL_NAMES)
def test_extension_even_torque_odd(name):
    with warnings.catch_warnings():
        # domains: |turns| > 22.5 leave the molecule nearly all plectoneme (no-solution)
        warnings.simplefilter("ignore", PlectonemeWarning)
        c = get_model(name).curve(2.0, TURNS)
    ext, tor = c.extension_nm, c.torque_pNnm
    np.testing.assert_allclose(ext, ext[::-1], rtol=1e-12, equal_nan=True)
    np.testing.assert_allclose(tor, -tor[::-1], rtol=1e-12, atol=1e-12, equal_nan=True)


@pytest.mark.parametrize("F", [1.0, 2.0, 3.0])
def test_marko_pre_buckling_agrees_with_moroz_nelson_to_first_order(F):
    eps = Kt * kT / (4 * Kb * math.sqrt(Kb * F))  # thermal softening parameter
    n = np.array([1.0, 2.0])
    mk = get_model("marko2007").curve(F, n).torque_pNnm
    mn = get_model("moroz-nelson").curve(F, n).torque_pNnm
    np.testing.assert_allclose(mk / mn, 1.0, atol=2 * eps**2)
    assert abs(mk[0] / mn[0] - 1) > 0.1 * eps**2  # and they differ at second order


@pytest.mark.parametrize("F", [1.0, 3.0])
def test_zero_turns_is_the_worm_like_chain(F):
    odijk = get_model("wlc").curve(F, [0.0], {"form": 1}).extension_nm[0]
    ms = get_model("wlc").curve(F, [0.0]).extension_nm[0]
    mk = get_model("marko2007").curve(F, [0.0]).extension_nm[0]
    mn = get_model("moroz-nelson").curve(F, [0.0]).extension_nm[0]
    assert mk == pytest.approx(odijk, rel=1e-14)  # Marko's xi is the Odijk form
    assert odijk == pytest.approx(L * (1 - kT / (2 * math.sqrt(Kb * F))), rel=1e-14)
    assert ms == pytest.approx(odijk, rel=0.01)  # Marko-Siggia interpolation, high force
    # Moroz-Nelson: Odijk plus the finite-length term kT / F (and the tiny 1/32 term)
    assert mn - odijk == pytest.approx(kT / F, rel=0.05)


def test_marko_closed_forms():
    m = get_model("marko2007")
    F = 2.0
    p = m.resolve({})
    k = m.constants(F, p)
    turns = np.linspace(0, 30, 301)
    c = m.curve(F, turns)
    assert c.buckling_turns == pytest.approx(k["sigma_s"] * L / 3.57, rel=1e-14)
    assert c.jump_nm == 0.0
    assert c.post_buckling_slope_nm_per_turn == pytest.approx(
        -k["xi"] * 3.57 / (k["sigma_p"] - k["sigma_s"]), rel=1e-9)
    assert c.plateau_torque_pNnm == pytest.approx(k["tau"], rel=1e-12)
    # kT P ~ 99 pN nm^2 at 300 K with P = 24 nm (issue #5)
    assert kT * p["plectoneme_twist_persistence"] == pytest.approx(99.4, abs=0.1)
    # fully plectonemic beyond sigma_p: extension 0, torque kT P omega0 sigma
    far = m.curve(F, [k["sigma_p"] * L / 3.57 * 1.2])
    assert far.extension_nm[0] == 0.0
    assert far.torque_pNnm[0] == pytest.approx(
        kT * 24.0 * (2 * math.pi / 3.57) * 1.2 * k["sigma_p"], rel=1e-12)


def test_marko_end_loop_energy_gives_a_jump():
    m = get_model("marko2007")
    base = m.curve(2.0, np.linspace(0, 30, 121))
    loop = m.curve(2.0, np.linspace(0, 30, 121), {"end_loop_energy": 20 * kT})
    assert loop.jump_nm > 50.0 and loop.buckling_turns > base.buckling_turns
    small = m.curve(2.0, np.linspace(0, 30, 121), {"end_loop_energy": 1e-6})
    assert small.jump_nm < 0.1 and small.buckling_turns == pytest.approx(base.buckling_turns,
                                                                         abs=1e-3)
    # the free energy is the minimum of the two phases: never above the stretched one
    assert np.all(np.diff(loop.free_energy[loop.turns >= 0]) >= -1e-9)


@pytest.mark.parametrize("name", ["marko2007", "moroz-nelson", "wlc"])
def test_trap_balances_torque_and_has_both_limits(name):
    m = get_model(name)
    applied = np.linspace(0.0, 8.0, 17)
    c, n_mol = trap_curve(m, 2.0, applied, 40.0)
    trap_torque = 40.0 * 2 * math.pi * (applied - n_mol)
    ok = np.isfinite(c.torque_pNnm)
    np.testing.assert_allclose(c.torque_pNnm[ok], trap_torque[ok], atol=0.05)
    assert np.all(n_mol[1:] < applied[1:])  # the trap winds up, the molecule lags
    stiff, n_stiff = trap_curve(m, 2.0, applied, 1e9)
    np.testing.assert_allclose(n_stiff, applied, atol=1e-3)  # hard apparatus: fixed turns
    fixed = m.curve(2.0, applied)
    np.testing.assert_allclose(stiff.extension_nm, fixed.extension_nm, rtol=1e-4,
                               equal_nan=True)
    _soft, n_soft = trap_curve(m, 2.0, applied, 0.5)
    assert np.all(np.abs(n_soft) < np.abs(n_mol) + 1e-9)  # softer trap: fewer molecule turns


@pytest.mark.parametrize("name, turns", [("moroz-nelson", np.arange(10.0, 20.01, 2.0)),
                                         ("domains", np.arange(18.0, 30.01, 2.0))])
def test_trap_beyond_the_models_range_is_no_solution(name, turns):
    # where the molecule's turns would sit at the end of the model's range there is no
    # balance of torques; before, those points repeated the edge's values (moroz-nelson at
    # 2 pN, k = 10: "straight" at 13.5 nm of 750 nm, its torque 40 against the trap's 855)
    m = get_model(name)
    with pytest.warns(PlectonemeWarning, match="no balance of molecule and trap"):
        c, n_mol = trap_curve(m, 2.0, turns, 10.0)
    good = np.isfinite(c.torque_pNnm)
    assert good.any() and not good.all()
    assert all((s == "no-solution") != g for s, g in zip(c.state, good))
    assert np.all(np.isnan(n_mol[~good])) and np.all(np.isnan(c.extension_nm[~good]))
    trap_torque = 10.0 * 2 * math.pi * (turns - n_mol)
    np.testing.assert_allclose(c.torque_pNnm[good], trap_torque[good], rtol=0.02)


def test_soft_trap_is_fixed_torque_for_marko():
    """k -> 0: the molecule's turns are those of the fixed-torque ensemble at the trap torque."""
    m = get_model("marko2007")
    k = 0.2
    applied = np.linspace(0.0, 15.0, 16)
    _c, n_mol = trap_curve(m, 2.0, applied, k, step=0.002)
    tau_trap = k * 2 * math.pi * (applied - n_mol)
    p = m.resolve({})
    kk = m.constants(2.0, p)
    Ks = kT * kk["Cs"]
    below = tau_trap < 0.95 * kk["tau"]
    np.testing.assert_allclose(n_mol[below], tau_trap[below] * L / (2 * math.pi * Ks),
                               atol=3e-3)


def test_purohit_in_a_stiff_trap_is_fixed_turns():
    m = get_model("purohit2008")
    applied = np.array([0.0, 4.0, 7.0])
    with pytest.warns(ModelConsistencyWarning, match="5-13 %"):
        _c, n = trap_curve(m, 2.0, applied, 1e9, step=0.01)
    np.testing.assert_allclose(n, applied, atol=0.011)


def test_bad_model_and_parameters():
    with pytest.raises(ParameterError, match="model must be one of"):
        get_model("magic")
    with pytest.raises(ParameterError, match=r"bend_modulus must lie in \[1, 10000\]"):
        get_model("marko2007").curve(2.0, [0.0], {"bend_modulus": -3})
    with pytest.raises(ParameterError, match="no parameter"):
        get_model("wlc").curve(2.0, [0.0], {"plectoneme_twist_persistence": 3})
    # marko2007's own range, by the option's name and its bound (it said only "marko2007
    # needs g = F - sqrt(kT F / A) > 0 and C_s > P")
    with pytest.raises(ParameterError, match=r"force must be > 0.08369 pN for marko2007"):
        get_model("marko2007").curve(0.01, [0.0])
    get_model("marko2007").curve(0.085, [0.0, 1.0])      # just above it
    with pytest.raises(ParameterError, match=r"plectoneme_twist_persistence must be < C"):
        get_model("marko2007").curve(2.0, [0.0], {"plectoneme_twist_persistence": 1000})
    with pytest.raises(ParameterError, match="trap_stiffness"):
        trap_curve(get_model("wlc"), 2.0, [1.0], 0.0)


@pytest.mark.parametrize("name", MODEL_NAMES)
@pytest.mark.parametrize("turns, message", [
    (["a", "b"], "turns must be numbers"),
    ([True, 1.0], "turns must be numbers, got a boolean"),
    ([[0.0, 1.0]], "non-empty 1-D"),
    ([], "non-empty 1-D"),
    ([0.0, float("nan")], "finite"),
    ([0.0, float("inf")], "finite"),
])
def test_every_model_refuses_bad_turns_by_name(name, turns, message):
    # one check for every model (params.as_turns): before, a string in the turns reached
    # numpy and came back as "could not convert string to float", naming nothing
    with pytest.raises(ParameterError, match=message):
        get_model(name).curve(2.0, turns)


@pytest.mark.parametrize("name", MODEL_NAMES)
@pytest.mark.parametrize("temperature", [1e-300, 1e-100, 1e-10, 0.0])
def test_temperatures_near_zero_are_refused_by_name(name, temperature):
    # before, 1e-300 and 1e-100 K crashed four models (OverflowError, ZeroDivisionError,
    # "Failed to converge", a brentq sign error) and 1e-10 K gave domains "out of memory";
    # 0 K is the athermal rod of Sections 2-3, which only purohit2008 has
    m = get_model(name)
    if name == "purohit2008" and temperature == 0.0:
        c = m.curve(2.0, [0.0, 10.0], {"temperature": 0.0})
        assert c.extension_nm[0] == 750.0
        return
    with pytest.raises(ParameterError, match=r"temperature must be (0 K or )?in \[0.001, 1000\] K"):
        m.curve(2.0, [0.0, 10.0], {"temperature": temperature})


def test_curve_cli_models(capsys):
    rc = main(["curve", "--force", "1", "2", "--turns", "0:20:1", "--model", "marko2007",
               "--json"])
    d = json.loads(capsys.readouterr().out)
    assert rc == 0 and d["parameters"]["model"] == "marko2007"
    for c in d["curves"]:
        for k in ("buckling_turns", "jump_nm", "post_buckling_slope_nm_per_turn",
                  "plateau_torque_pNnm"):
            assert c[k] is not None
    rc = main(["curve", "--force", "2", "--turns", "0:10:1", "--model", "marko2007",
               "--trap-stiffness", "100", "--json"])
    d = json.loads(capsys.readouterr().out)
    assert len(d["curves"][0]["molecule_turns"]) == 11
    rc = main(["curve", "--force", "2", "--turns", "0:10:1", "--model", "wlc",
               "--end-loop-energy", "5"])
    assert rc == 2 and "no parameter" in capsys.readouterr().err


def test_fit_command_is_wired(tmp_path, capsys):
    from plectoneme.fitting import simulate_hat_data, write_hat_data

    d = simulate_hat_data("marko2007", [1.0, 2.0], np.linspace(0, 20, 30),
                          {"bend_modulus": 190.0, "twist_modulus": 410.0}, noise_nm=2.0, seed=3)
    write_hat_data(d, tmp_path / "d.csv")
    rc = main(["fit", str(tmp_path / "d.csv"), "--model", "marko2007", "--free",
               "bend_modulus,twist_modulus", "--json", "--plot", str(tmp_path / "f.png")])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0 and (tmp_path / "f.png").exists()
    for k in ("model", "parameters", "covariance", "reduced_chi2", "aic", "n_points"):
        assert k in out
    p = out["parameters"]["bend_modulus"]
    assert abs(p["value"] - 190.0) < 3 * p["stderr"] and p["unit"] == "pN nm^2"


def test_trap_keeps_the_models_warnings_for_its_balanced_points():
    # domains at 2 pN, 750 nm in a stiff trap: the applied turns beyond the model's range
    # have no balance (reported as such), and balanced points that the model warns about
    # (d = 10 nm: a superhelix the detector cannot see, the model's own warning) are still
    # reported by the model; before, every model warning was dropped once one point had no
    # balance.  (Until 2026-12-24 the test used d = 8 nm, whose balanced points then sat at
    # the edge of the stretched state's torque range; with eq. W1' the range reaches further.
    # From the second session of 2026-12-24 the trap's 12 applied turns, whose balance sits
    # where the straight state collapses (eqs. D2d-D2e), have no balance either; 10 has.)
    m = get_model("domains")
    turns = np.array([0.0, 4.0, 8.0, 10.0, 30.0])
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        c, n_mol = trap_curve(m, 2.0, turns, 50.0, params={"diameter": 10.0})
    msgs = [str(w.message) for w in rec if issubclass(w.category, PlectonemeWarning)]
    assert any("no balance of molecule and trap" in s for s in msgs)
    assert any("does not see" in s for s in msgs)  # the model's own, for balanced points
    assert c.state[-1] == "no-solution" and np.isnan(n_mol[-1])
    assert np.all(np.isfinite(c.extension_nm[:-1]))


def test_get_model_refuses_options_the_model_does_not_take():
    # a misspelt or misplaced option is an error naming what the model takes (it was
    # dropped silently: get_model("domains", end_lop="scaling") gave the default model)
    from plectoneme.models import MODEL_OPTIONS

    with pytest.raises(ParameterError, match=r"model domains takes the options stretched, "
                                             r"detector, neck, end_loop, superhelix; got end_lop"):
        get_model("domains", end_lop="scaling")
    with pytest.raises(ParameterError, match="model marko2007 takes no options; got closure"):
        get_model("marko2007", closure="constant-torque")
    with pytest.raises(ParameterError, match="got neck"):
        get_model("purohit2008", neck=False)
    # every listed option is the constructor's: each model accepts its own defaults
    import inspect

    from plectoneme.models import REGISTRY
    for name, opts in MODEL_OPTIONS.items():
        sig = inspect.signature(REGISTRY[name].__init__)
        assert set(opts) == set(sig.parameters) - {"self"}
        m = get_model(name, **{k: sig.parameters[k].default for k in opts})
        assert m.options == get_model(name).options
