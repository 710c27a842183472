"""The domains model's definition of "buckled" against the simulation's own detector.

The model calls a domain detected when its contour (loop included) reaches 54 nm and it has
at least DETECT_MIN_SUPERHELIX_NM of superhelix (docs/models.md, "What counts as buckled").
Both numbers are checked here on ideal configurations with plectoneme.simulation.detect,
the code that classifies the simulated samples.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from plectoneme.kirchhoff import RodSolution
from plectoneme.models import domains as D
from plectoneme.simulation.detect import detect_plectonemes

B = D.DETECTOR_SEGMENT_NM


@pytest.mark.parametrize("force, torque", [(0.5, 8.3), (1.0, 13.2), (2.0, 20.5), (3.0, 27.0),
                                           (4.0, 33.0)])
def test_a_bare_coyne_curl_is_never_detected(force, torque):
    # the end loop at a buckling torque (m = tau / 2 sqrt(Kb F) = 0.41-0.58) with 300 nm of
    # tail on each side: its legs never come within the 10-nm contact distance
    m = torque / (2.0 * math.sqrt(205.0 * force))
    sol = RodSolution(2.0 * m * m - 1.0, 0.0, force)
    s = np.arange(-300.0, 300.0 + 1e-9, B)
    pos = np.asarray(sol.position(s), float)
    pos = pos.T if pos.shape[0] == 3 else pos
    assert detect_plectonemes(pos, B, writhe=False) == []
    far = np.linalg.norm(pos[:, None, :] - pos[None, :, :], axis=2)
    i, j = np.triu_indices(len(pos), 15)
    assert far[i, j].min() > D.DETECTOR_CONTACT_DISTANCE_NM


def ideal_domain(loop_length: float, K: int, r: float = 2.55, alpha_deg: float = 64.0,
                 tail: float = 120.0) -> np.ndarray:
    """A circular loop of contour ``loop_length`` between the two strands of a superhelix
    (radius r, pitch angle alpha, axis +y) of K vertices each, and straight tails."""
    al = math.radians(alpha_deg)

    def strand(u: np.ndarray, phase: float) -> np.ndarray:
        th = phase + u * math.cos(al) / r
        return np.stack([r * np.cos(th), u * math.sin(al), r * np.sin(th)], axis=-1)

    # the loop: the major arc from (-r, 0, 0) to (r, 0, 0) through -y, of length loop_length
    lo, hi = r + 1e-9, 1e4
    for _ in range(200):
        R = 0.5 * (lo + hi)
        if 2.0 * R * (math.pi - math.asin(r / R)) > loop_length:
            hi = R
        else:
            lo = R
    yc = -math.sqrt(R * R - r * r)
    a0 = math.atan2(-yc, -r)
    n = round(loop_length / B)
    ang = a0 + np.arange(n + 1) * (loop_length / n) / R
    loop = np.stack([R * np.cos(ang), yc + R * np.sin(ang), 0.0 * ang], axis=-1)
    u = np.arange(1, K + 1) * B
    t = np.arange(1, int(tail / B) + 1) * B
    body = np.concatenate([strand(u, math.pi)[::-1], loop, strand(u, 0.0)])
    pre = body[0] + np.stack([0 * t, t, 0 * t - 15.0], axis=-1)[::-1]
    post = body[-1] + np.stack([0 * t, t, 0 * t + 15.0], axis=-1)
    return np.concatenate([pre, body, post])


@pytest.mark.parametrize("loop_length", [20.0, 27.0, 37.0, 45.0, 60.0, 73.0])
def test_detector_threshold_is_the_models(loop_length):
    # the smallest detected superhelix (K vertices per strand, 2 K b of contour) against the
    # model's a = max(54 nm - l1, DETECT_MIN_SUPERHELIX_NM): within one vertex per strand
    first = next(K for K in range(30)
                 if detect_plectonemes(ideal_domain(loop_length, K), B, writhe=False))
    a = max(D.DETECT_MIN_CONTOUR_NM - loop_length, D.DETECT_MIN_SUPERHELIX_NM)
    assert abs(2 * B * first - a) <= 2 * B
    if loop_length >= D.DETECT_MIN_CONTOUR_NM:  # the contour rule alone would count a curl
        assert 2 * B * first == D.DETECT_MIN_SUPERHELIX_NM


# ---------------------------------------------------------------------------------------
# the fluctuating superhelix (eqs. D5-D6, detector "fluctuating")
# ---------------------------------------------------------------------------------------

KT = 4.114  # pN nm at 298 K (the default temperature)
KB = 50.0 * KT  # the default bend modulus, 50 nm persistence length
DIAM = 4.0  # the default diameter, nm


def _superhelix_at(force: float, torque: float) -> tuple[float, float, float, float]:
    _, _, r, al = D.superhelix(np.array([torque]), KB, KT, DIAM, D.DEFAULT_CONFINEMENT)
    sig = D.superhelix_fluctuation(np.array([torque]), r, KB, KT, DIAM, D.DEFAULT_CONFINEMENT)
    l1 = D.coyne_loop(np.array([torque]), force, KB)["length"]
    return float(r[0]), float(al[0]), float(sig[0]), float(l1[0])


def fluctuating_domain(K: int, r: float, alpha: float, sigma: float, loop_length: float,
                       rng: np.random.Generator) -> np.ndarray:
    """Two strands of K vertices of a superhelix whose separation x(u) is a Gaussian field
    with the spectrum of eq. (D5) (rms sigma), joined by an end loop of contour
    ``loop_length`` that makes no contact (its vertices far from everything), and tails."""
    n, du = 4096, B / 4.0
    q = 2.0 * np.pi * np.fft.rfftfreq(n, du)
    kappa = 0.5 * KB
    # the stiffness k of eq. (D5) from its rms: sigma^2 = kT / (2 sqrt 2 k^(3/4) kappa^(1/4))
    k = (KT / (2.0 * math.sqrt(2.0) * max(sigma, 1e-9) ** 2 * kappa**0.25)) ** (4.0 / 3.0)
    amp = np.sqrt(1.0 / (k + kappa * q**4))
    field = np.fft.irfft((rng.normal(size=q.size) + 1j * rng.normal(size=q.size)) * amp, n)
    field *= sigma / field.std() if sigma > 0 else 0.0
    u = np.arange(1, K + 1) * B
    start = int(rng.integers(0, n - int(u[-1] / du) - 2))
    x = np.maximum(2.0 * r + field[start + np.rint(u / du).astype(int)], DIAM)
    ca, sa = math.cos(alpha), math.sin(alpha)
    th = u * ca / r
    s1 = np.stack([-x / 2 * np.cos(th), u * sa, -x / 2 * np.sin(th)], axis=-1)
    s2 = np.stack([x / 2 * np.cos(th), u * sa, x / 2 * np.sin(th)], axis=-1)
    m = round(loop_length / B) + 1  # the loop's vertices between the strands' u = 0 ends
    loop = np.stack([200.0 + np.arange(m) * B, -300.0 + 0 * np.arange(m), 0 * np.arange(m)], -1)
    t = np.arange(40) * B
    pre = np.stack([-500.0 - t[::-1], 500.0 + 0 * t, 0 * t], axis=-1)
    post = np.stack([900.0 + t, 800.0 + 0 * t, 0 * t], axis=-1)
    return np.concatenate([pre, s1[::-1], loop, s2, post])


def test_separation_rms_is_the_spectrum_integral():
    # eq. (D5) against a direct quadrature of kT / (k + kappa q^4), with k = 2 f''(x*) from
    # an independent difference of superhelix()'s own minimised energy in x = 2r
    from scipy.integrate import quad

    for torque in (7.3, 18.0, 29.3):
        _, _, r, _ = D.superhelix(np.array([torque]), KB, KT, DIAM, D.DEFAULT_CONFINEMENT)
        x0 = 2.0 * float(r[0])
        conf = D.DEFAULT_CONFINEMENT * KT / (KB / KT) ** (1.0 / 3.0)

        def fx(x: float, conf: float = conf, torque: float = torque) -> float:
            a = np.linspace(0.75, 1.565, 40001)  # alpha by brute force, not _best_alpha
            e = (KB * np.cos(a) ** 4 / (2 * (x / 2) ** 2) + conf / (x - DIAM) ** (2 / 3)
                 - torque * np.sin(2 * a) / x)
            return float(e.min())

        h = 0.02
        k = 2.0 * (fx(x0 + h) - 2 * fx(x0) + fx(x0 - h)) / h**2
        var = KT / np.pi * quad(lambda qq, k=k: 1.0 / (k + 0.5 * KB * qq**4), 0, np.inf)[0]
        sig = D.superhelix_fluctuation(np.array([torque]), r, KB, KT, DIAM,
                                       D.DEFAULT_CONFINEMENT)[0]
        assert sig == pytest.approx(math.sqrt(var), rel=0.02)


def test_separation_rms_has_the_simulated_force_dependence():
    # the simulated superhelices' spread (docs/figures/anatomy/superhelix_geometry.json,
    # finding 10 of docs/domains-history.md: interquartile range / 1.349 of the strands' separation in
    # detected domains, 3.81, 1.86, 0.96, 0.59 nm at 0.5, 1, 2, 4 pN) falls 6.5-fold over
    # 0.5-4 pN; eq. (D5), no constant of its own, falls as much and is 0.65-0.85 of it (the
    # fast, in-tube fluctuations are the confinement term's, not in D5)
    import json
    from pathlib import Path

    rows = json.loads((Path(__file__).parents[2] / "docs/figures/anatomy/"
                       "superhelix_geometry.json").read_text())
    ratios = []
    for row in rows:
        if row["domains"] < 100:
            continue
        q1, q3 = row["separation_quartiles_nm"]
        torque = row["model"]["torque_pNnm"]
        _, _, r, _ = D.superhelix(np.array([torque]), KB, KT, DIAM, D.DEFAULT_CONFINEMENT)
        sig = D.superhelix_fluctuation(np.array([torque]), r, KB, KT, DIAM,
                                       D.DEFAULT_CONFINEMENT)[0]
        ratios.append(sig / ((q3 - q1) / 1.349))
    assert len(ratios) == 4
    assert 0.6 < min(ratios) and max(ratios) < 0.9


@pytest.mark.parametrize("force, torque", [(0.5, 7.3), (1.0, 11.2), (2.0, 18.0), (4.0, 29.3)])
def test_fluctuating_threshold_is_where_the_detector_sets_in(force, torque):
    # eq. (D6)'s threshold 2 b K* against the simulation's detector on domains sampled with
    # the fluctuations of eq. (D5): the detector finds at most 20% of the domains one vertex
    # per strand below ceil(K*) and at least 60% at ceil(K*) (0.72 at 0.5 pN, 1.0 at 1-4
    # pN); without fluctuations, exactly from ceil(K*)
    r, al, sig, l1 = _superhelix_at(force, torque)
    K_star = D.fluctuating_threshold(np.array([r]), al, sig, l1, DIAM)[0] / (2 * B)
    K_first = math.ceil(K_star - 1e-9)
    rng = np.random.default_rng(7)

    def p_det(K: int, s: float, n: int = 120) -> float:
        return sum(bool(detect_plectonemes(fluctuating_domain(K, r, al, s, l1, rng), B,
                                           writhe=False)) for _ in range(n)) / n

    assert p_det(K_first - 1, sig) <= 0.2
    assert p_det(K_first, sig) >= 0.6
    K0 = math.ceil(D.fluctuating_threshold(np.array([r]), al, 0.0, l1, DIAM)[0] / (2 * B) - 1e-9)
    assert p_det(K0 - 1, 0.0, 1) == 0.0 and p_det(K0, 0.0, 1) == 1.0
