"""The domains model's end loop from the discrete chain (eq. D7, ``end_loop="instanton"``;
docs/models.md, "The end loop from the chain"; docs/domains-history.md, finding 18)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import plectoneme.models.domains as D
from plectoneme import loop_weight as W
from plectoneme.errors import ParameterError, PlectonemeWarning
from plectoneme.models import get_model

T300 = 300.0
KT = W.KB_PN_NM_PER_K * T300


@pytest.fixture(scope="module")
def model():
    return get_model("domains", neck=False, end_loop="instanton")


def test_table_is_the_direct_computation_off_its_nodes():
    # the shipped table (cubic in ln a, linear in b/A between slices, quadratic in m)
    # against the 15 loops of direct_prefactor at a force and a modulus off every node
    F, Kb = 1.3, 212.0
    c0, c1 = W.loop_prefactor(F, Kb, T300, 3.0)
    d0, d1 = W.direct_prefactor(F, Kb, T300, 3.0)
    m = np.array([0.42, 0.5, 0.58])
    assert np.max(np.abs(np.polyval(c0, m) - np.polyval(d0, m))) < 0.01
    assert np.max(np.abs(np.polyval(c1, m) - np.polyval(d1, m))) < 0.05


def test_end_loop_weight_is_the_chains_gaussian_weight():
    # eq. (D7): exp(-C/kT) = w lambda exp(-loop_free_energy), w the loop's weight per nm of
    # chain (loop_weight.curl: its energy, determinant and zero modes) at the state's own m
    F, Kb, b = 2.0, 205.0, 3.0
    p = D.DomainParams(F, 750.0, Kb, 431.0, T300, 4.0, 0.57, 0.43, 54.0, "exact",
                       "fluctuating", b, False, "instanton")
    T = D.tables(p)
    lam = math.sqrt(Kb / F)
    for m in (0.45, 0.52):
        tau = 2 * m * math.sqrt(Kb * F)
        C = float(np.interp(tau, T["tau"], T["C"]))
        r = W.curl(F, m, kb=Kb, T=T300, b=b)
        ln_w = r["ln_weight_per_bond"] - math.log(b)
        assert -C / KT + 0.43 - math.log(lam) == pytest.approx(ln_w, abs=0.01)
        # its linking number is the loop's writhe plus (kT/2pi) dQ/dtau: within 0.1 turn
        # of the discrete loop's own writhe
        c = float(np.interp(tau, T["tau"], T["c"]))
        assert abs(c - r["writhe"]) < 0.12


@pytest.mark.parametrize("F, turns", [(0.5, [0.0, 3.0, 4.0]), (2.0, [0.0, 6.0, 7.25, 12.0])])
def test_extension_is_minus_force_derivative_of_free_energy(model, F, turns):
    # as for the default end loop (tests/test_domains.py): the curls' discrete weight and
    # the loop's computed weight carry their own extensions (kT d ln w / dF at fixed tau)
    t = np.array(turns)
    prm = {"length": 750.0, "segment_length": 3.0}
    h = 1e-3 * F
    gp = D.solve(model.domain_params(F + h, prm), t, states=False)["free_energy"]
    gm = D.solve(model.domain_params(F - h, prm), t, states=False)["free_energy"]
    ext = D.solve(model.domain_params(F, prm), t, states=False)["extension_nm"]
    diff = ext + (gp - gm) / (2 * h)
    assert abs(diff[0]) < 1e-3
    assert np.max(np.abs(diff)) < 0.2


def test_torque_is_the_free_energy_slope(model):
    prm = {"length": 750.0, "segment_length": 3.0}
    t = np.array([4.0, 7.25, 10.0])
    dt = 1e-3
    p = model.domain_params(2.0, prm)
    g = [D.solve(p, t + s, states=False)["free_energy"] for s in (dt, -dt)]
    tq = D.solve(p, t, states=False)["torque_pNnm"]
    assert np.allclose((g[0] - g[1]) / (2 * dt) / (2 * math.pi), tq, rtol=2e-4, atol=1e-4)


def test_curls_are_the_contact_free_loops_at_low_force(model):
    # finding 17: at 0.5 pN, 4 turns the simulation's unbuckled samples are mostly
    # contact-free loops (500-524 nm); with the chain's end loop the model's curls carry a
    # quarter of the weight there (the scaling end loop's: 1.4%) and the unbuckled state's
    # extension is within 10 nm of the simulation's 519.3 nm (the scaling one: 543.6)
    r = model.solve(0.5, [4.0], {"length": 750.0, "segment_length": 3.0})
    P, n, Lp, q = r["_P"][:, 0], r["_n"], r["_Lp"], r["_detected_state"][:, 0]
    curl = (n == 1) & (Lp == 0)
    assert 0.1 < P[curl].sum() < 0.5
    assert abs(r["extension_unbuckled_nm"][0] - 519.3) < 10.0
    assert q[curl].max() == 0.0  # a curl is never detected


def test_refusals():
    with pytest.raises(ParameterError, match="end_loop"):
        get_model("domains", end_loop="coyne")
    m = get_model("domains", neck=False, end_loop="instanton")
    with pytest.raises(ParameterError, match="force"):  # b = 3 nm against lambda = 2.9 nm
        m.curve(25.0, [0.0, 5.0], {"length": 750.0, "segment_length": 3.0})
    with pytest.raises(ParameterError, match="segment_length"):  # b/A = 0.15: no slice
        m.curve(2.0, [0.0, 5.0], {"length": 750.0, "segment_length": 7.5})


def test_continuum_is_the_limit_of_the_slices():
    # Q per lambda, ln(w lambda) + eps0/kT, of the slices b/A = 0.04, 0.05, 0.06 (q_bond - ln
    # (b/lambda)), extrapolated quadratically to b = 0, against the continuum's table
    # (Richardson from b = lambda/12, lambda/24) at a = 5 and 10, where b/lambda <= 0.2 (at
    # larger a the slices' b/lambda grows and the lattice pins the loop: at a = 40 the
    # b/A = 0.04 slice is 0.17 above the continuum at m = 0.4)
    t = W._table()
    for a in (5.0, 10.0):
        la = math.log(a)
        vals = []
        for i in range(3):
            v, _ = W._slice_values(i, la)
            x = t["slices"][i]
            vals.append(v - math.log(x * math.sqrt(a)))
        xs = t["slices"][:3]
        ext = np.array([np.polyval(np.polyfit(xs, [v[k] for v in vals], 2), 0.0)
                        for k in range(len(W.PREFACTOR_M))])
        c = t["q_lambda_continuum"]
        ok = np.isfinite(c[:, 0])
        from scipy.interpolate import CubicSpline
        cont = CubicSpline(t["ln_a_continuum"][ok], c[ok], axis=0)(la)
        assert np.max(np.abs(ext - cont)) < 0.03


def test_defaults_are_the_options_own_calibration(model):
    assert model.defaults()["confinement"] == D.INSTANTON_CONSTANTS[False]["confinement"]
    assert model.defaults()["loop_free_energy"] == D.INSTANTON_CONSTANTS[False]["loop_free_energy"]
    # the default model is this option (fourth session of 2026-12-24); the scaling end loop
    # keeps its own constants, with and without the neck, and the neck follows the end loop
    assert get_model("domains").defaults() == model.defaults()
    assert get_model("domains").options["neck"] is False
    assert D.DEFAULT_CONFINEMENT == D.INSTANTON_CONSTANTS[False]["confinement"]
    for neck in (None, True, False):
        sc = get_model("domains", end_loop="scaling", neck=neck)
        assert sc.defaults()["confinement"] == D.SCALING_CONFINEMENT
        assert sc.defaults()["loop_free_energy"] == D.SCALING_LOOP_FREE_ENERGY_KT
        assert sc.options["neck"] is (neck is not False)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PlectonemeWarning)
        c = model.curve(2.0, np.arange(0.0, 14.0, 0.25), {"length": 750.0, "segment_length": 3.0})
    assert np.all(np.isfinite(c.extension_nm)) and np.all(np.diff(c.extension_nm[20:]) < 0)


def test_linking_number_conservation(model):
    # Lk = Tw + Wr_stretched + Wr_superhelices + Wr_loops, the loops' share being the
    # table's c of eq. (D7) and the stretched part's writhe over L - Lp (the loop's weight
    # is relative to the straight chain over its own contour)
    t = np.array([0.0, 3.0, 7.0, 7.25, 10.0])
    r = model.solve(2.0, t, {"length": 750.0, "segment_length": 3.0})
    total = (r["twist_turns"] + r["writhe_stretched_turns"] + r["writhe_plectoneme_turns"]
             + r["writhe_loops_turns"])
    np.testing.assert_allclose(total, t, atol=1e-6)


def test_continuum_weight_is_a_scaling_law():
    # in the continuum the loop's weight per lambda is sqrt(a) times a function of m (the
    # two zero modes' Jacobians, a^(1/4) each): w = e^c(m) (F/kT) exp(-eps0/kT) per nm
    t = W._table()
    la, q = t["ln_a_continuum"], t["q_lambda_continuum"]
    for k in range(q.shape[1]):
        slope, icpt = np.polyfit(la, q[:, k], 1)
        assert slope == pytest.approx(0.5, abs=0.002)
        assert np.max(np.abs(q[:, k] - (slope * la + icpt))) < 0.005


def test_command_line_end_loop(tmp_path):
    # plectoneme curve/fit --end-loop instanton: the end loop with neck off and its
    # constants, recorded in the JSON's parameters; refused for any other model
    import json
    import subprocess
    import sys

    run = [sys.executable, "-m", "plectoneme", "curve", "--force", "2", "--turns", "0:10:1",
           "--segment-length", "3", "--json"]
    out = subprocess.run(run + ["--model", "domains", "--end-loop", "instanton"],
                         capture_output=True, text=True, check=True)
    prm = json.loads(out.stdout)["parameters"]
    assert prm["end_loop"] == "instanton" and prm["neck"] is False
    assert prm["confinement"] == D.INSTANTON_CONSTANTS[False]["confinement"]
    # the default end loop is this one; --end-loop scaling is the model before, with the
    # neck and its own constants
    out = subprocess.run(run + ["--model", "domains"], capture_output=True, text=True,
                         check=True)
    assert json.loads(out.stdout)["parameters"] == prm
    out = subprocess.run(run + ["--model", "domains", "--end-loop", "scaling"],
                         capture_output=True, text=True, check=True)
    sc = json.loads(out.stdout)["parameters"]
    assert sc["end_loop"] == "scaling" and sc["neck"] is True
    assert sc["loop_free_energy"] == D.SCALING_LOOP_FREE_ENERGY_KT
    bad = subprocess.run(run + ["--model", "marko2007", "--end-loop", "instanton"],
                         capture_output=True, text=True, check=False)
    assert bad.returncode != 0 and "--end-loop applies to domains only" in bad.stderr


def _fixed_lk_curvature(F: float, L: float, m: float, Kb: float = 205.0, Kt: float = 431.0,
                        h: float = 1e-3) -> float:
    """d^2/dm'^2 at m' = m of the fixed-dLk energy along the Coyne family (Purohit eq. 25):
    U(m') + 2 pi^2 (Kt/L) (dLk - Wr(m'))^2, U = eps0 + 2 pi tau_m' Wr the loop's bending
    and force energy, dLk such that the loop m is stationary (its torque is the twist's)."""
    q = math.sqrt(Kb * F)

    def U(mp: float) -> float:
        tau = 2.0 * mp * q
        lp = D.coyne_loop(np.array([tau]), F, Kb)
        return float(lp["energy"][0] + 2.0 * math.pi * tau * lp["writhe"][0])

    def wr(mp: float) -> float:
        return 2.0 / math.pi * math.acos(mp)

    dlk = wr(m) + 2.0 * m * q * L / (2.0 * math.pi * Kt)   # Tw = tau L / (2 pi Kt)

    def E(mp: float) -> float:
        return U(mp) + 2.0 * math.pi ** 2 * Kt / L * (dlk - wr(mp)) ** 2

    assert abs(E(m + h) - E(m - h)) / (2 * h) < 1e-4 * abs(U(m))  # stationary at m
    return (E(m + h) - 2.0 * E(m) + E(m - h)) / h ** 2


@pytest.mark.parametrize("F", [0.4, 2.0, 5.0])
def test_the_curl_is_a_saddle_at_fixed_linking_number(F):
    # eq. (D7'), finding 22: along the Coyne family the end loop is the top of the path at
    # fixed dLk unless L < L_c = pi Kt |dWr/dm| / sqrt(Kb F); at the model's smallest length
    # (12 lambda) and the default moduli it is a saddle, so its state is half its Gaussian
    Kb, Kt = 205.0, 431.0
    lam = math.sqrt(Kb / F)
    for m in (0.4, 0.5, 0.56):
        lc = math.pi * Kt * (2.0 / math.pi) / math.sqrt(1.0 - m * m) / math.sqrt(Kb * F)
        assert lc < D.MIN_LENGTH_LAMBDAS * lam
        assert _fixed_lk_curvature(F, D.MIN_LENGTH_LAMBDAS * lam, m) < 0.0
        assert _fixed_lk_curvature(F, 1.05 * lc, m) < 0.0 < _fixed_lk_curvature(F, 0.95 * lc, m)


def test_curl_state_is_half_the_chains_gaussian_weight(monkeypatch):
    # eq. (D7'): the node Lp = 0 of n = 1 holds the domains' first half cell and the curl;
    # the curl's part is CURL_SHARE = 1/2 of the chain's Gaussian weight Lfree w
    p = D.DomainParams(0.75, 750.0, 205.0, 431.0, T300, 4.0, 0.57, 0.43, 54.0, "exact",
                       "fluctuating", 3.0, False, "instanton")
    lam = math.sqrt(205.0 / 0.75)
    assert D.CURL_SHARE == 0.5

    def node(share: float) -> float:
        monkeypatch.setattr(D, "CURL_SHARE", share)
        n, Lp, lnw, *_ = D._states(p, lam)
        return float(np.exp(lnw[(n == 1) & (Lp == 0)][0]))

    half, full, none = node(0.5), node(1.0), node(1e-300)
    assert half - none == pytest.approx(0.5 * (full - none), rel=1e-12)
    assert half - none > 0.5 * none   # the curl is a sizeable part of the node


def test_command_line_superhelix():
    # plectoneme curve --superhelix continuum: the simulated chain's stretched part with the
    # continuum's superhelix and that model's own constants (the model before eqs. P1-P3),
    # recorded in the JSON's parameters; the default is the polygons'; refused elsewhere
    import json
    import subprocess
    import sys

    run = [sys.executable, "-m", "plectoneme", "curve", "--force", "2", "--turns", "6:9:0.5",
           "--segment-length", "3", "--json"]
    new = json.loads(subprocess.run(run + ["--model", "domains"], capture_output=True,
                                    text=True, check=True).stdout)
    old = json.loads(subprocess.run(run + ["--model", "domains", "--superhelix", "continuum"],
                                    capture_output=True, text=True, check=True).stdout)
    assert new["parameters"]["superhelix"] == "polygon"
    assert old["parameters"]["superhelix"] == "continuum"
    assert old["parameters"]["confinement"] == D.CONTINUUM_SUPERHELIX_CONSTANTS[
        ("instanton", False)]["confinement"]
    assert new["parameters"]["confinement"] == D.INSTANTON_CONSTANTS[False]["confinement"]
    assert new["curves"] != old["curves"]
    bad = subprocess.run(run + ["--model", "marko2007", "--superhelix", "continuum"],
                         capture_output=True, text=True, check=False)
    assert bad.returncode != 0 and "--superhelix applies to domains only" in bad.stderr
