"""Physics of the ``domains`` model: closed forms, limits, invariants (no fitted numbers)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.integrate import quad

from plectoneme.errors import ParameterError, PlectonemeWarning
from plectoneme.kirchhoff import RodSolution
from plectoneme.models import MODEL_NAMES, get_model
from plectoneme.models import domains as D
from plectoneme.plectoneme import cut_point
from plectoneme.units import KB_PN_NM_PER_K

KT = KB_PN_NM_PER_K * 300.0
KB = 205.0


@pytest.fixture(scope="module")
def model():
    return get_model("domains")


def test_registered():
    assert "domains" in MODEL_NAMES
    m = get_model("domains")
    assert {"confinement", "loop_free_energy", "diameter"} <= {s.name for s in m.specs}
    with pytest.raises(ParameterError):
        m.curve(2.0, [0.0, 1.0], {"confinement": -1.0})


# ---- the end loop: Coyne solution (Purohit Section 3) -----------------------------------


@pytest.mark.parametrize("m", [0.1, 0.3, 0.5])
def test_coyne_loop_energy_and_deficit_by_integration(m):
    """eps0 + 2 pi tau Wr = int (bending + F (1 - z)) ds = 8 sqrt(Kb F) sqrt(1 - m^2)."""
    F = 2.0
    sol = RodSolution(2 * m * m - 1, 0.0, F)
    lam = sol.lam
    deficit = 2 * quad(lambda s: 1.0 - float(sol.z(s)), 0, 60 * lam, limit=200)[0]
    energy = 2 * quad(lambda s: float(sol.bending_energy_density(s)) + F * (1 - float(sol.z(s))),
                      0, 60 * lam, limit=200)[0]
    tau = 2 * m * math.sqrt(KB * F)
    lp = D.coyne_loop(np.array([tau]), F, KB)
    assert lp["deficit"][0] == pytest.approx(deficit, rel=1e-6)
    assert lp["energy"][0] + 2 * math.pi * tau * lp["writhe"][0] == pytest.approx(energy, rel=1e-6)


def test_coyne_loop_legendre_relations():
    """Wr = -(1/2pi) d eps0/dtau and deficit = d eps0/dF (central differences)."""
    F, tau, h = 2.0, 15.0, 1e-4
    e = lambda t, f: D.coyne_loop(np.array([t]), f, KB)["energy"][0]
    lp = D.coyne_loop(np.array([tau]), F, KB)
    assert -(e(tau + h, F) - e(tau - h, F)) / (2 * h) / (2 * math.pi) == pytest.approx(
        lp["writhe"][0], rel=1e-6)
    assert (e(tau, F + h) - e(tau, F - h)) / (2 * h) == pytest.approx(lp["deficit"][0], rel=1e-6)


@pytest.mark.parametrize("m", [0.02, 0.3, 0.54])
def test_loop_cut_table_is_the_eq18_cut(m):
    sol = RodSolution(2 * m * m - 1, 0.0, 2.0)
    s1 = cut_point(sol) / sol.lam
    assert np.interp(m, D.LOOP_CUT_M, D.LOOP_CUT_S1) == pytest.approx(s1, abs=2e-4)
    assert float(D.loop_cut(np.array([m]))[0][0]) == pytest.approx(s1, abs=4e-3)


# ---- the superhelix -----------------------------------------------------------------------


def test_superhelix_is_a_minimum_and_envelope():
    tau = np.array([12.0, 18.0, 25.0])
    c, d = 0.54, 4.0
    f, w, r, al = D.superhelix(tau, KB, KT, d, c)
    A = KB / KT

    def energy(rr, aa, tt):
        return (KB * np.cos(aa) ** 4 / (2 * rr**2) + c * KT / A ** (1 / 3) / (2 * rr - d) ** (2 / 3)
                - tt * np.sin(2 * aa) / (2 * rr))

    for dr, da in ((0.02, 0), (-0.02, 0), (0, 0.01), (0, -0.01)):
        assert np.all(energy(r + dr, al + da, tau) > f)
    h = 1e-3
    fp = D.superhelix(tau + h, KB, KT, d, c)[0]
    fm = D.superhelix(tau - h, KB, KT, d, c)[0]
    np.testing.assert_allclose(-(fp - fm) / (2 * h) / (2 * math.pi), w, rtol=2e-3)
    assert np.all(2 * r > d)


@pytest.mark.parametrize("c, d, tau", [(0.562, 4.0, 9.0), (0.562, 4.0, 21.0), (0.3, 2.0, 15.0),
                                       (5.0, 4.0, 17.1), (5.0, 4.0, 30.0)])
def test_superhelix_minimum_against_a_dense_search(c, d, tau):
    """f_p is the minimum over the gap 2r - d in [2e-3, 80] nm (alpha at its optimum) to
    1e-9 pN, smooth interior minima and the bound alike (c = 5 at tau = 17 pN nm: the
    profile falls to 80 nm; the clipped stencil used to return the node before, 71 nm)."""
    A = KB / KT
    x = np.linspace(math.log(2e-3), math.log(80.0), 400001)
    g = np.exp(x)
    rr = (g + d) / 2
    k = 2 * KB / (tau * rr)
    t = np.cbrt(k + 1)
    for _ in range(30):
        t = t - (t**4 - k * t - 1) / (4 * t**3 - k)
    al = np.arctan(t)
    prof = (KB * np.cos(al) ** 4 / (2 * rr**2) + c * KT / A ** (1 / 3) / g ** (2 / 3)
            - tau * np.sin(2 * al) / (2 * rr))
    f = D.superhelix(np.array([tau]), KB, KT, d, c)[0][0]
    assert f == pytest.approx(prof.min(), abs=1e-9)
    assert f <= prof.min() + 1e-12


# ---- limits -------------------------------------------------------------------------------


@pytest.mark.parametrize("F", [1.0, 2.0, 4.0])
def test_zero_turns_is_the_worm_like_chain(F):
    """No domains at dLk = 0; extension = Bouchiat WLC + the clamped ends' kT/(2F) + the
    fixed-dLk term of eq. (D2b), -(kT/2) d ln chi0 / dF: in closed form for the
    Moroz-Nelson stretched part, chi0 = dLk/dtau at tau = 0 = L/(2 pi Kt) + L kT/(8 pi Kb S0)
    - kT/(8 pi S0^2), S0^2 = Kb F - kT^2/32 (from its w_s and w_end).  Fixing dLk = 0 removes
    the twisted chain's writhe fluctuations, whose share falls with F: the chain is longer
    than at tau = 0 (by 0.14 nm at 1 pN)."""
    model = get_model("domains", stretched="moroz-nelson")
    r = model.solve(F, [0.0])
    assert r["p_buckled"][0] < 1e-6
    z, _ = D.wlc_extension(F, KB / KT, KT)
    L, Kt = 750.0, 431.0

    def ln_chi0(f):
        x0 = KB * f - KT * KT / 32.0
        return math.log(L / (2 * math.pi * Kt) + L * KT / (8 * math.pi * KB * math.sqrt(x0))
                        - KT / (8 * math.pi * x0))

    h = 1e-4 * F
    fluct = -0.5 * KT * (ln_chi0(F + h) - ln_chi0(F - h)) / (2 * h)
    assert fluct > 0.01  # the term is there (0.018 nm at 4 pN, 0.14 nm at 1 pN)
    assert r["extension_nm"][0] == pytest.approx(L * z + 0.5 * KT / F + fluct, rel=1e-6)
    assert r["torque_pNnm"][0] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("F, L, turns", [(0.5, 750.0, [0.0, 2.0, 3.0, 3.75]),
                                         (1.0, 750.0, [0.0, 4.0, 5.25, 8.0]),
                                         (2.0, 750.0, [0.0, 6.0, 7.25, 12.0]),
                                         (2.0, 1500.0, [0.0, 13.0, 16.0])])
def test_extension_is_minus_force_derivative_of_free_energy(F, L, turns):
    """ext = -dG/dF at fixed dLk (central differences), state by state summed: the clamped
    ends' kT/(2F) with its free energy, the Gaussian term of (D2) with its partner (D2b),
    on torque nodes that do not move with F (TAU_STEP_KT), the stretched table C2 in m.  At
    dLk = 0 exact to 1e-3 nm; elsewhere to 0.15 nm (0.03%; 0.087 nm seen): the rest is the
    stretched table's own Maxwell error (its tabulated extension is not exactly -d/dF of
    its interpolated free energy).  Before (D2b) and g_end0 the difference was +0.6 to
    +4.7 nm at these points, of one sign; with them but with the Hermite table in m, of
    either sign up to 1.7 nm."""
    m = get_model("domains")
    t = np.array(turns)
    prm = {"length": L, "segment_length": 3.0}
    h = 1e-3 * F
    gp = D.solve(m.domain_params(F + h, prm), t, states=False)["free_energy"]
    gm = D.solve(m.domain_params(F - h, prm), t, states=False)["free_energy"]
    ext = D.solve(m.domain_params(F, prm), t, states=False)["extension_nm"]
    diff = ext + (gp - gm) / (2 * h)
    assert abs(diff[0]) < 1e-3
    assert np.max(np.abs(diff)) < 0.15


def test_high_force_limit(model):
    """Odijk: 1 - ext/L -> (1/2) sqrt(kT/(A F)) at large force; no buckling at small dLk
    (10 pN, the model's largest force)."""
    F = 10.0
    r = model.solve(F, [0.0, 3.0])
    odijk = 1 - 0.5 * math.sqrt(KT / (KB / KT * F))
    assert r["extension_nm"][0] / 750.0 == pytest.approx(odijk, abs=2e-3)
    assert r["p_buckled"][1] < 1e-6


def test_short_molecule_buckles_later_per_length(model):
    """Buckling needs a fixed Lk-independent domain cost: the buckling density dLk/L rises as
    L shrinks, and a very short molecule does not buckle where a long one does."""
    sig = []
    for L in (300.0, 750.0, 1500.0):
        t = np.arange(0, 14.01, 0.1) * L / 750.0
        with warnings.catch_warnings():
            # the shortest molecule is nearly all plectoneme at the top of the range
            warnings.simplefilter("ignore", PlectonemeWarning)
            c = model.curve(2.0, t, {"length": L})
        sig.append(c.transition()["buckling_turns"] / L)
    assert sig[0] > sig[1] > sig[2]


def test_symmetry_in_turns(model):
    t = np.array([-9.0, -4.0, 4.0, 9.0])
    c = model.curve(2.0, t)
    np.testing.assert_allclose(c.extension_nm[:2], c.extension_nm[2:][::-1], rtol=1e-12)
    np.testing.assert_allclose(c.torque_pNnm[:2], -c.torque_pNnm[2:][::-1], rtol=1e-12)


# ---- invariants ---------------------------------------------------------------------------


def test_linking_number_conservation(model):
    """Lk = Tw + Wr_stretched + Wr_superhelices + Wr_loops at every point."""
    t = np.array([0.0, 3.0, 6.5, 7.0, 10.0, 15.0])
    r = model.solve(2.0, t)
    total = (r["twist_turns"] + r["writhe_stretched_turns"] + r["writhe_plectoneme_turns"]
             + r["writhe_loops_turns"])
    np.testing.assert_allclose(total, t, atol=1e-9)
    # on the plateau (torque, hence twist, constant) added turns go into the superhelices
    dwp = (r["writhe_plectoneme_turns"][5] - r["writhe_plectoneme_turns"][4]) / 5.0
    assert dwp == pytest.approx(1.0, abs=0.1)


@pytest.mark.parametrize("F", [1.0, 2.0, 3.0])
def test_torque_is_derivative_of_free_energy(model, F):
    """M3 = (1/2pi) dG/dLk (central differences), across the transition."""
    t = np.array([2.0, 5.0, 6.6, 7.0, 9.0, 12.0]) * math.sqrt(F / 2.0)
    h = 1e-3
    gp = model.solve(F, t + h)["free_energy"]
    gm = model.solve(F, t - h)["free_energy"]
    torque = model.solve(F, t)["torque_pNnm"]
    np.testing.assert_allclose((gp - gm) / (2 * h) / (2 * math.pi), torque, rtol=2e-4, atol=2e-4)


def test_bimodal_extension_near_buckling(model):
    """At P(buckled) ~ 1/2 the extension distribution has two peaks (coexistence)."""
    t = np.arange(5.0, 9.0, 0.01)
    r = model.solve(2.0, t)
    i = int(np.argmin(np.abs(r["p_buckled"] - 0.5)))
    z = np.linspace(500, 720, 2201)
    pdf = D.extension_distribution(r, i, z)
    peaks = np.flatnonzero((pdf[1:-1] > pdf[:-2]) & (pdf[1:-1] > pdf[2:])) + 1
    big = peaks[pdf[peaks] > 0.1 * pdf.max()]
    assert big.size == 2
    assert z[big[1]] - z[big[0]] > 2 * r["extension_std_nm"][0]
    assert np.trapezoid(pdf, z) == pytest.approx(1.0, abs=1e-3)
    # mean and std of the mixture are the reported ones
    mean = np.trapezoid(z * pdf, z)
    assert mean == pytest.approx(r["extension_nm"][i], abs=0.05)
    sd = math.sqrt(np.trapezoid((z - mean) ** 2 * pdf, z))
    assert sd == pytest.approx(r["extension_std_nm"][i], rel=1e-3)


def test_transition_width_shrinks_with_length(model):
    """Width (turns between P = 0.1 and 0.9) per buckling turns decreases with L."""
    widths = []
    for L in (375.0, 750.0, 1500.0):
        t = np.arange(0, 40.0, 0.01) * L / 750.0
        p = model.solve(2.0, t, {"length": L})["p_buckled"]
        t1, t9 = np.interp(0.1, p, t), np.interp(0.9, p, t)
        tb = np.interp(0.5, p, t)
        widths.append((t9 - t1) / tb)
    assert widths[0] > widths[1] > widths[2] > 0


def test_hat_curve_fields_and_common_summary(model):
    t = np.linspace(0, 20, 81)
    c = model.curve(2.0, t)
    for name in ("p_buckled", "mean_domains", "extension_std_nm", "extension_buckled_nm",
                 "extension_unbuckled_nm", "free_energy"):
        assert getattr(c, name).shape == t.shape
    s = c.transition()
    assert s["buckling_turns"] == pytest.approx(c.buckling_turns)
    assert s["jump_nm"] > 0
    assert s["post_buckling_slope_nm_per_turn"] < 0
    assert s["torque_overshoot_pNnm"] > s["plateau_torque_pNnm"]
    assert np.all(np.diff(c.p_buckled) > -1e-9)  # P(buckled) grows with dLk here


# ---- what counts as buckled: the simulation's detector -----------------------------------


def test_detector_constants_are_the_simulations():
    from plectoneme.simulation.detect import DetectorSettings

    s = DetectorSettings()
    assert s.min_separation_nm == D.DETECTOR_MIN_SEPARATION_NM
    assert s.contact_distance_nm == D.DETECTOR_CONTACT_DISTANCE_NM
    assert s.min_contacts == D.DETECTOR_MIN_CONTACTS
    assert D.min_detected_contour() == D.DETECT_MIN_CONTOUR_NM == 54.0
    assert D.min_detected_contour(parity=1) == 57.0
    # more contacts asked, longer domains needed
    assert D.min_detected_contour(min_contacts=20) > D.min_detected_contour()


@pytest.mark.parametrize("n,Lp,ell", [(2, 60.0, 36.0), (3, 90.0, 30.0), (4, 50.0, 40.0),
                                      (6, 120.0, 38.0), (1, 20.0, 36.0), (1, 10.0, 36.0)])
def test_detected_domains_closed_forms_against_sampling(n, Lp, ell):
    """P(any detected), mean number detected and detected contour, Lp_i uniform on the simplex."""
    rng = np.random.default_rng(11)
    x = rng.dirichlet(np.ones(n), size=200_000) * Lp
    det = (x + ell) >= 54.0
    q, nd, cont = D.detected_domains(np.array([n]), np.array([Lp]), np.array([ell]), 54.0)
    for got, samples in ((q[0], det.any(axis=1)), (nd[0], det.sum(axis=1)),
                         (cont[0], ((x + ell) * det).sum(axis=1))):
        se = samples.std() / math.sqrt(samples.size)
        assert abs(got - samples.mean()) <= 4 * se + 1e-12


def test_buckled_state_bookkeeping(model):
    """P(buckled) <= P(any domain); the two states' extensions average to the mean; without a
    threshold every domain (curls included) counts."""
    t = np.arange(0.0, 12.0, 0.25)
    r = model.solve(2.0, t)
    assert np.all(r["p_buckled"] <= r["p_any_domain"] + 1e-12)
    p = r["p_buckled"]
    mid = (p > 1e-6) & (p < 1 - 1e-6)
    mix = p[mid] * r["extension_buckled_nm"][mid] + (1 - p[mid]) * r["extension_unbuckled_nm"][mid]
    np.testing.assert_allclose(mix, r["extension_nm"][mid], rtol=1e-10)
    r0 = model.solve(2.0, t, {"detect_min_contour": 0.0})
    np.testing.assert_allclose(r0["p_buckled"], r0["p_any_domain"], atol=1e-12)
    np.testing.assert_allclose(r0["extension_nm"], r["extension_nm"], rtol=1e-12)
    np.testing.assert_allclose(r0["torque_pNnm"], r["torque_pNnm"], rtol=1e-12)
    # the threshold moves buckling later (short domains and curls count as unbuckled)
    tb = model.curve(2.0, t).transition()["buckling_turns"]
    tb0 = model.curve(2.0, t, {"detect_min_contour": 0.0}).transition()["buckling_turns"]
    assert tb > tb0


def test_p_buckled_is_continuous_in_the_threshold(model):
    """The n = 1 step is integrated over each Lp cell: P(buckled) moves smoothly with it."""
    ps = np.array([model.solve(2.0, [6.8], {"detect_min_contour": a})["p_buckled"][0]
                   for a in np.arange(44.0, 66.0, 0.5)])
    assert np.all(np.diff(ps) <= 1e-12)          # a higher threshold never adds buckled weight
    assert np.max(np.abs(np.diff(ps))) < 0.03


def test_models_import_without_scipy():
    """The fresh-process budget (issue 11: a curve in <= 0.3 s) needs plectoneme.models and
    the domains curve not to import scipy (timings are in benchmarks/bench_domains.py)."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    import plectoneme

    env = dict(os.environ, PYTHONPATH=str(Path(plectoneme.__file__).resolve().parents[1]))
    code = ("import sys, numpy as np; from plectoneme.models import get_model; "
            "get_model('domains').curve(2.0, np.linspace(0, 30, 121)); "
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'scipy'))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env=env)
    assert out.stdout.strip() == "[]"


@pytest.mark.parametrize("end_loop, shift", [("instanton", (0.3, 1.0)),
                                             ("scaling", (0.02, 0.5))])
def test_a_curl_is_not_buckled_at_low_force(end_loop, shift):
    # at 0.5 pN the end loop alone is 73 nm of contour, beyond the 54-nm contour rule: the
    # first version counted every curl as buckled; a curl makes no contact of its own
    # (tests/simulation/test_detector_domains_model.py), so a detected domain needs
    # DETECT_MIN_SUPERHELIX_NM of superhelix. Only the observable changes.
    t = np.arange(0.0, 6.0, 0.25)
    new = get_model("domains", end_loop=end_loop).solve(0.5, t, states=False)
    old = get_model("domains", end_loop=end_loop, detector="lollipop").solve(0.5, t,
                                                                           states=False)
    for k in ("extension_nm", "torque_pNnm", "free_energy"):
        np.testing.assert_allclose(new[k], old[k], rtol=1e-12)
    rising = (old["p_buckled"] > 1e-2) & (old["p_buckled"] < 0.99)
    assert rising.sum() >= 4
    assert np.all(new["p_buckled"][rising] < old["p_buckled"][rising] - 5e-4)
    assert np.all(new["p_buckled"] <= old["p_buckled"] + 1e-12)
    # buckling (P = 1/2) moves later: with the scaling end loop 0.07 turns with the neck
    # term of eq. D4, which makes every domain, curls included, rarer at low force (0.2
    # turns without it); with the end loop from the chain (eq. D7, the default) a curl is
    # a discrete state of weight Lfree w, far more probable at 0.5 pN: 0.65 turns
    tb = [float(np.interp(0.5, r["p_buckled"], t)) for r in (new, old)]
    assert shift[0] < tb[0] - tb[1] < shift[1]
    with pytest.raises(ParameterError, match="detector must be one of"):
        get_model("domains", detector="contacts")


@pytest.mark.parametrize("F, L, top", [(0.5, 750.0, 25.0), (2.0, 750.0, 25.0),
                                       (4.0, 1500.0, 25.0), (0.5, 750.0, 3.0)])
def test_skipping_improbable_domain_numbers_changes_nothing(monkeypatch, F, L, top):
    """solve() takes n <= PRUNE_FIRST_N first and stops adding n once two blocks are below
    PRUNE everywhere: against every n up to MAX_DOMAINS, the curve agrees to 1e-9. With few
    turns (0-3 at 0.5 pN) whole blocks have no solution at any point (their loops alone
    hold more linking number): the rule must step over them (it raised before)."""
    m = get_model("domains")
    p = m.domain_params(F, {"length": L})
    t = np.linspace(0.0, top, 51)
    fast = D.solve(p, t, states=False)
    monkeypatch.setattr(D, "PRUNE_FIRST_N", D.MAX_DOMAINS)
    full = D.solve(p, t, states=False)
    for k in ("extension_nm", "torque_pNnm", "free_energy", "p_buckled", "mean_domains"):
        a, b = fast[k], full[k]
        assert np.array_equal(np.isnan(a), np.isnan(b)), k
        ok = ~np.isnan(a)
        assert np.allclose(a[ok], b[ok], rtol=1e-9, atol=1e-9), k


def test_points_in_any_order_and_repeated(model):
    """solve() works at the distinct |turns| and maps back: unsorted, repeated and mirrored
    points get exactly the values they get alone."""
    p = model.domain_params(2.0, None)
    t = np.array([9.0, -3.0, 7.25, 3.0, 9.0, 0.0, -7.25, 12.5])
    r = D.solve(p, t, states=True)
    for i, ti in enumerate(t):
        one = D.solve(p, np.array([abs(ti)]), states=False)
        for k in ("extension_nm", "torque_pNnm", "p_buckled", "extension_std_nm"):
            # (the pruned states differ: the standard deviation, a difference of sums, to 1e-9)
            assert r[k][i] == pytest.approx(one[k][0], rel=1e-9, abs=1e-12), (k, ti)
    assert r["_P"].shape == (r["_n"].size, t.size)
    assert np.allclose(r["_P"].sum(axis=0), 1.0)
    assert np.array_equal(r["_P"][:, 0], r["_P"][:, 4])


@pytest.mark.parametrize("F, t, kb, T", [(0.5, 3.9, KB, 300.0), (2.0, 7.25, KB, 300.0),
                                         (4.0, 10.5, KB, 300.0), (2.0, 6.5, 160.0, 330.0)])
def test_neck_term_weight_and_extension(F, t, kb, T):
    """Eq. (D4): the neck multiplies each state's weight by (F l0^2 / (kT lambda))^n,
    l0 = 1 nm, lambda = sqrt(Kb / F), and adds its thermodynamic partner
    kT d/dF [n ln F^(3/2)] = NECK_POWER n kT / F to the state's extension; nothing else of a
    state changes."""
    prm = {"length": 750.0, "segment_length": 3.0, "bend_modulus": kb, "temperature": T}
    kT = KB_PN_NM_PER_K * T
    # the scaling end loop, with which the neck was calibrated (both with its constants)
    with_neck = D.solve(get_model("domains", end_loop="scaling").domain_params(F, prm),
                        np.array([t]), states=True)
    without = D.solve(get_model("domains", end_loop="scaling", neck=False).domain_params(F, prm),
                      np.array([t]), states=True)
    key = {(n, lp): i for i, (n, lp) in enumerate(zip(without["_n"], without["_Lp"]))}
    both = [(i, key[(n, lp)]) for i, (n, lp) in enumerate(zip(with_neck["_n"], with_neck["_Lp"]))
            if (n, lp) in key]
    i1, i0 = np.array(both).T
    n = with_neck["_n"][i1]
    assert np.unique(n).size >= 2  # states with different numbers of domains are compared
    dz = with_neck["_ext_state"][i1, 0] - without["_ext_state"][i0, 0]
    np.testing.assert_allclose(dz, D.NECK_POWER * n * kT / F, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(with_neck["_torque_state"][i1, 0],
                               without["_torque_state"][i0, 0], rtol=1e-12)
    # F l0^2 / (kT lambda): its Kb and T dependence is the contact density's, not a^(3/2)'s
    factor = F / (kT * math.sqrt(kb / F))
    lnr = np.log(with_neck["_P"][i1, 0]) - np.log(without["_P"][i0, 0]) - n * math.log(factor)
    assert np.ptp(lnr) < 1e-9  # the same factor for every state: only the normalisation differs


def test_neck_option():
    with pytest.raises(ParameterError, match="neck must be True or False"):
        get_model("domains", neck="yes")
    # neck=False with its own calibration (confinement 0.580, loop_free_energy -1.54 kT) is
    # the model before eq. (D4): its 2 pN, 750 nm summaries as docs/models.md gave them in
    # the fourth session of 2026-12-16 (fine grid: buckling 7.19 turns, jump 53.3 nm; the
    # fixed-dLk extension term (D2b), the force-independent torque nodes and the stretched
    # table's spline in m of the second session of 2026-12-18 moved them by < 0.01 turns
    # and 0.3 nm), and as the stretched part on the whole sphere with the nearer pole's
    # writhe (2026-12-24, finding 14) moved them, by +0.017 turns and -0.95 nm: 7.21, 52.35
    # (with the continuum's superhelix, as then: the polygons of eqs. P1-P3 came after)
    s = get_model("domains", end_loop="scaling", neck=False, superhelix="continuum").curve(
        2.0, np.arange(0.0, 22.0, 0.05),
        {"segment_length": 3.0, "confinement": 0.580, "loop_free_energy": -1.54}).transition()
    assert s["buckling_turns"] == pytest.approx(7.21, abs=0.01)
    assert s["jump_nm"] == pytest.approx(52.35, abs=0.5)


def test_states_fade_out_at_the_torque_edge_continuously():
    """Eq. (D2c): at 0.5 pN, Kb = 208.28, Kt near 536.6 the straight state (P ~ 1e-3) reaches
    the end of its torque range between 4 and 4.25 turns.  Cut off at the last table node,
    it dropped out between Kt = 536.63 and 536.64 pN nm^2 at 4.25 turns: the extension
    jumped by 0.106 nm (the smooth change is 0.002) and a fit of the 0.5 pN simulation
    stopped there with a Kt 'error' of 0.0006 pN nm^2.  With the window the curve is
    continuous in the parameters, also where the window is acting.  (Since the stretched
    state of eq. W1', 2026-12-24, the range ends further out, m_valid 0.79 at 0.5 pN against
    0.70: the window is tested where a thick superhelix, d = 8 nm at 2 pN, reaches it, from
    about 17.75 turns.)"""
    m = get_model("domains")
    t = np.arange(17.6, 18.4001, 0.01)
    prm = {"diameter": 8.0}

    def run(kt: float) -> dict[str, np.ndarray]:
        return D.solve(m.domain_params(2.0, {**prm, "twist_modulus": kt}), t, states=False)

    runs = [run(kt) for kt in (431.00, 431.01, 431.02)]
    assert np.any(runs[1]["p_edge"] > 1e-4)          # the window acts at some of these points
    d1 = runs[1]["extension_nm"] - runs[0]["extension_nm"]
    d2 = runs[2]["extension_nm"] - runs[1]["extension_nm"]
    assert np.max(np.abs(d1)) < 0.01 and np.max(np.abs(d2)) < 0.01
    assert np.max(np.abs(d2 - d1)) < 1e-3              # smooth, not only small
    # far from the edge the window does nothing
    r = D.solve(m.domain_params(2.0, {}), np.array([0.0, 5.0, 7.25, 10.0]), states=False)
    assert np.all(r["p_edge"] < 1e-12)


def test_extension_has_no_steps_where_a_state_crosses_a_torque_node():
    """chi = dLk/dtau between the torque nodes is a cubic Hermite with continuous slope, so
    the states' torques and the extension of eq. (D2b), which hold chi', are continuous in
    the turns.  Interpolated linearly (before the fourth session of 2026-12-18) chi' jumped
    at every node and the extension stepped by up to 0.008 nm at 1 pN (0.006 at 2 pN) where
    a state's tau* crossed one, against 1e-6 nm of smooth change between neighbouring
    points; now what is left are kinks of the piecewise-linear Lk(tau), < 0.001 nm."""
    m = get_model("domains")
    t = np.linspace(4.3, 5.3, 401)
    for F in (1.0, 2.0):
        c = m.curve(F, t + (2.0 if F == 2.0 else 0.0), {"segment_length": 3.0})
        for arr, bound in ((c.extension_nm, 2e-3), (c.torque_pNnm, 5e-4)):
            d1 = np.diff(arr)
            dev = np.abs(d1[1:-1] - 0.5 * (d1[2:] + d1[:-2]))
            assert dev.max() < bound


def test_hat_curve_is_continuous_where_the_lp_grid_gains_a_node():
    """The Lp grid's coarse step h follows the parameters (lp_width, with the superhelix's
    writhe at the tables' edge), so its number of whole steps changes somewhere: at 1 pN,
    750 nm, segment 3 nm, near Kt = 431 pN nm^2 (from 34 to 35 at 431.7 until 2026-12-24;
    the whole number crossed is found, since it moves with the stretched state's range).  With the old grid (equal
    steps, every coarse node moving when the count changed; and h from the last torque
    node's writhe, itself a step function) the extension at 8.25 turns jumped by 0.008 nm
    in a step of 0.005 in Kb near Kb = 208.05, where the smooth change is 0.0002; now the
    nodes move continuously and a new one enters at L with zero weight."""
    from scipy.optimize import brentq
    m = get_model("domains")
    L, prm = 750.0, {"segment_length": 3.0}

    def whole_steps(kt: float) -> float:
        p = m.domain_params(1.0, {**prm, "twist_modulus": kt})
        h = min(L / D.N_LP, D.lp_width(p, D.tables(p)["w_p_edge"]))
        return (L - D.LP_FINE_MAX) / h

    lo, hi = sorted((whole_steps(425.0), whole_steps(440.0)))
    assert math.floor(hi) > lo     # a whole number of steps lies in between
    kt0 = brentq(lambda kt: whole_steps(kt) - math.floor(hi), 425.0, 440.0)
    kts = np.linspace(kt0 - 0.15, kt0 + 0.15, 31)
    z = np.array([m.curve(1.0, np.array([8.25]), {**prm, "twist_modulus": kt})
                  .extension_nm[0] for kt in kts])
    steps = np.abs(np.diff(z))
    assert steps.max() < 2.0 * np.median(steps)

def test_default_detector_is_the_fluctuating_superhelix():
    # eqs. D5-D6 (docs/models.md, "What counts as buckled"): the default model's P(buckled)
    # is that of detector="fluctuating", and it differs from the 12-nm-floor rule at 0.5 pN,
    # where the loose superhelix needs ~23 nm instead of 12 nm to give 10 contacts: fewer
    # states count as buckled, so buckling comes later
    t = np.linspace(3.0, 5.0, 21)
    default = get_model("domains").solve(0.5, t, states=False)
    fluct = get_model("domains", detector="fluctuating").solve(0.5, t, states=False)
    floor = get_model("domains", detector="superhelix").solve(0.5, t, states=False)
    np.testing.assert_array_equal(default["p_buckled"], fluct["p_buckled"])
    assert np.all(fluct["p_buckled"] <= floor["p_buckled"] + 1e-12)
    assert np.max(floor["p_buckled"] - fluct["p_buckled"]) > 0.02
    # the definition moves only the detector's quantities, not the ensemble's
    np.testing.assert_allclose(fluct["extension_nm"], floor["extension_nm"], rtol=1e-12)


def test_domains_the_detector_cannot_see_are_reported():
    # at d = 10 nm the superhelix (2r > 10 nm) has no contact within the detector's 10 nm:
    # P(buckled) = 0 although there are domains; the user is told, and detect_min_contour
    # = 0 (every domain counts) gives the transition
    t = np.linspace(0.0, 12.0, 25)
    # (the thick superhelix also puts weight at the torque range's end: warned separately)
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        c = get_model("domains").curve(2.0, t, {"diameter": 10.0})
    assert any(issubclass(w.category, PlectonemeWarning) and "does not see" in str(w.message)
               for w in rec)
    assert not np.isfinite(c.buckling_turns)
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        c0 = get_model("domains").curve(2.0, t, {"diameter": 10.0, "detect_min_contour": 0.0})
    assert not any("does not see" in str(w.message) for w in rec)
    assert np.isfinite(c0.buckling_turns)


def test_polygon_superhelix():
    """Eqs. (P1)-(P3): the simulated chain's superhelix (segment_length b > 0) is two
    b-polygons; at b = 0 it is the continuum's exactly, and the option superhelix
    "continuum" gives the discrete chain's stretched part with the continuum's superhelix
    (the model before the ninth session of 2026-12-24, with its own constants)."""
    tau = np.array([7.0, 18.3, 30.0])
    f0, w0, r0, _ = D.superhelix(tau, KB, KT, 4.0, 0.55)
    fz, wz, _, _ = D.superhelix(tau, KB, KT, 4.0, 0.55, 0.0)
    assert np.array_equal(f0, fz) and np.array_equal(w0, wz)
    f3, w3, r3, a3 = D.superhelix(tau, KB, KT, 4.0, 0.55, 3.0)
    # the chords' sag costs gap: the polygons' superhelix is wider and dearer at fixed c,
    # more so at high torque, where the gap 2r - d is small against the sag
    assert np.all(r3 > r0) and np.all(f3 > f0)
    assert np.all(np.diff(f3 - f0) > 0)
    # the vertices' closest approach 2 r - CHORD_GAMMA b^2 cos^2 / r exceeds d by the gap the
    # Odijk term balances; CHORD_GAMMA is the registry average of scripts/chord_hard_core.py
    assert D.CHORD_GAMMA == pytest.approx(0.233, abs=0.002)
    # the writhe is the envelope's: w = -(1/2 pi) d f_p / d tau, with the polygons' factor
    h = 1e-3
    fp = D.superhelix(tau + h, KB, KT, 4.0, 0.55, 3.0)[0]
    fm = D.superhelix(tau - h, KB, KT, 4.0, 0.55, 3.0)[0]
    assert w3 == pytest.approx(-(fp - fm) / (2 * h) / (2 * np.pi), rel=2e-3)
    assert np.all(D.polygon_writhe_factor(r3, a3, 3.0) > 1.0)
    # the option: identical to b = 0 in the superhelix, the stretched part still discrete
    prm = {"segment_length": 3.0, "confinement": 0.571, "loop_free_energy": 0.44}
    old = get_model("domains", superhelix="continuum")
    assert old.resolve(None)["confinement"] == pytest.approx(0.571)
    T_old = D.tables(old.domain_params(2.0, prm))
    T_new = D.tables(get_model("domains").domain_params(2.0, prm))
    spl0 = D.superhelix_spline(float(T_old["tau"][-1]), KB, KT, 4.0, 0.571)[0]
    assert T_old["f_p"] == pytest.approx(spl0(T_old["tau"]), rel=1e-12, abs=1e-12)
    assert not np.allclose(T_old["f_p"], T_new["f_p"])
    with pytest.raises(ParameterError, match="superhelix must be one of polygon, continuum"):
        get_model("domains", superhelix="helix")
