"""The end loop's Gaussian weight on the discrete chain: the Coyne loop as a saddle at fixed
force and torque, its fluctuation determinant and zero modes (docs/domains-history.md,
findings 16 and 18; docs/models.md, "domains", eq. D7).

The chain is the simulator's (bonds of b nm, joint stiffness kappa matched to the
persistence length Kb/kT, docs/simulation.md 2a; tangents clamped along z at both ends of
a window of W lambda), its energy at fixed torque tau with the twist integrated out

    E = kT kappa sum_i (1 - t_i . t_{i+1}) - F b sum_i t_z,i - tau sum_i Omega(z, t_i, t_{i+1})

(Omega the Fuller solid angle of each bond pair, 2 pi Wr = sum Omega; exact for the loop,
whose tangents never reach -z).  The continuum Coyne loop (Purohit eqs. 8, 25: t_z = 1 -
2 (1 - m^2) sech^2(sqrt(1 - m^2) s / lambda), phi' = tau / (Kb (1 + t_z))) is refined to
the discrete stationary point by Newton's method, and the Hessian in each tangent's plane
gives, in the instanton form,

    Z_curl / Z_straight = exp(-dE/kT) sqrt(det H0 / |det' H|) (2 pi kT)^(-1)
                          x (2 pi |d t / d alpha|) x (N_pos |d t / d j|)

per position of the loop (N_pos = 1: a weight per bond), the two zero modes (rotation
about z, translation along the chain) by their collective coordinates, the one negative
mode (the loop's growth into a plectoneme, a saddle at fixed torque) by its modulus.

Core module: numpy only (the simulation imports ``langevin`` and ``matched_kappa`` from
here).
"""

from __future__ import annotations

import functools
import math
from pathlib import Path

import numpy as np

from .errors import ParameterError
from .interp import CubicHermite, clamped_spline_slopes
from .units import KB_PN_NM_PER_K


def langevin(k: float) -> float:
    """<cos theta> = coth k - 1/k of the weight exp(k cos theta) on the sphere."""
    if k < 1e-4:
        return k / 3.0
    return 1.0 / math.tanh(k) - 1.0 / k



def matched_kappa(persistence_nm: float, segment_length: float) -> float:
    """The joint stiffness kappa (in kT) whose discrete persistence length is ``persistence_nm``.

    Solves coth k - 1/k = exp(-b / P) by Newton's method on the monotonic Langevin
    function (d/dk = 1/k^2 - 1/sinh^2 k > 0); converges to 1e-14 relative.
    """
    target = math.exp(-segment_length / persistence_nm)
    k = 1.0 / max(1.0 - target, 1e-300)  # large-k asymptote coth ~ 1
    for _ in range(100):
        f = langevin(k) - target
        df = 1.0 / k**2 - 1.0 / math.sinh(k) ** 2 if k < 300 else 1.0 / k**2
        step = f / df
        k_new = k - step
        if k_new <= 0:
            k_new = k / 2
        if abs(k_new - k) <= 1e-14 * k:
            return k_new
        k = k_new
    raise RuntimeError(f"matched_kappa did not converge for P = {persistence_nm}, b = {segment_length}")


def frames(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors orthogonal to each tangent (rows)."""
    a = np.where(np.abs(t[:, 2:3]) < 0.9, np.array([[0.0, 0.0, 1.0]]), np.array([[1.0, 0.0, 0.0]]))
    e1 = np.cross(t, a)
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    e2 = np.cross(t, e1)
    return e1, e2


def omega(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Signed solid angle of the spherical triangle (z, a, b) (Van Oosterom-Strackee)."""
    num = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    den = 1.0 + a[..., 2] + b[..., 2] + (a * b).sum(axis=-1)
    return 2.0 * np.arctan2(num, den)


class Chain:
    def __init__(self, force: float, tau: float, kb: float, kT: float, b: float, n: int):
        self.F, self.tau, self.kT, self.b, self.n = force, tau, kT, b, n
        self.kappa = matched_kappa(kb / kT, b)
        self.z = np.array([0.0, 0.0, 1.0])

    def full(self, t: np.ndarray) -> np.ndarray:
        return np.vstack([self.z, t, self.z])

    def pair(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return (self.kT * self.kappa * (1.0 - (a * b).sum(axis=-1))
                - self.tau * omega(a, b))

    def site(self, a: np.ndarray) -> np.ndarray:
        return -self.F * self.b * a[..., 2]

    def energy(self, t: np.ndarray) -> float:
        T = self.full(t)
        return float(self.pair(T[:-1], T[1:]).sum() + self.site(t).sum())

    def local(self, t: np.ndarray, h: float = 1e-4):
        """Gradient (n, 2) and the block-tridiagonal Hessian (2n x 2n, dense) in the
        coordinates t_i(x, y) = normalise(t_i + x e1_i + y e2_i), by central differences of
        the pair and site terms (each touches at most two tangents)."""
        n = self.n
        e1, e2 = frames(t)
        E = np.stack([e1, e2], axis=1)  # (n, 2, 3)

        def moved(idx_vec, d):  # tangents of the bonds moved by d (k, 2)
            v = t[idx_vec] + d[:, 0:1] * E[idx_vec, 0] + d[:, 1:2] * E[idx_vec, 1]
            return v / np.linalg.norm(v, axis=1, keepdims=True)

        H = np.zeros((2 * n, 2 * n))
        g = np.zeros((n, 2))
        # site terms: 2x2 per bond
        idx = np.arange(n)
        for p in range(2):
            for q in range(2):
                acc = np.zeros(n)
                for sp, sq in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
                    d = np.zeros((n, 2))
                    d[:, p] += sp * h
                    d[:, q] += sq * h
                    acc = acc + sp * sq * self.site(moved(idx, d))
                H[2 * idx + p, 2 * idx + q] += acc / (4 * h * h)
            d = np.zeros((n, 2))
            d[:, p] = h
            gp = self.site(moved(idx, d))
            d[:, p] = -h
            g[:, p] += (gp - self.site(moved(idx, d))) / (2 * h)
        # pair terms: bonds (i-1, i) for i = 0..n, with the clamped ends fixed
        Tfull = self.full(t)
        left = np.arange(-1, n)   # index of the first tangent of the pair (-1: clamp)
        right = np.arange(0, n + 1)

        def pair_at(dl, dr):
            a = Tfull[left + 1].copy()
            bb = Tfull[right + 1].copy()
            ml = (left >= 0)
            mr = (right < n)
            if ml.any():
                a[ml] = moved(left[ml], dl[ml])
            if mr.any():
                bb[mr] = moved(right[mr], dr[mr])
            return self.pair(a, bb)

        m = n + 1
        coords = [("l", 0), ("l", 1), ("r", 0), ("r", 1)]

        def disp(which):
            dl = np.zeros((m, 2))
            dr = np.zeros((m, 2))
            for (side, c), s in which:
                (dl if side == "l" else dr)[:, c] += s
            return dl, dr

        def gidx(side, c):
            k = left if side == "l" else right
            return k, (k >= 0) & (k < n), 2 * np.clip(k, 0, n - 1) + c

        for (sa, ca) in coords:
            dl, dr = disp([((sa, ca), h)])
            ep = pair_at(dl, dr)
            dl, dr = disp([((sa, ca), -h)])
            em = pair_at(dl, dr)
            k, ok, _ = gidx(sa, ca)
            np.add.at(g[:, ca], k[ok], ((ep - em) / (2 * h))[ok])
            for (sb, cb) in coords:
                acc = np.zeros(m)
                for s1, s2 in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
                    dl, dr = disp([((sa, ca), s1 * h), ((sb, cb), s2 * h)])
                    acc = acc + s1 * s2 * pair_at(dl, dr)
                val = acc / (4 * h * h)
                _, oka, ia = gidx(sa, ca)
                _, okb, ib = gidx(sb, cb)
                ok2 = oka & okb
                np.add.at(H, (ia[ok2], ib[ok2]), val[ok2])
        return g.reshape(-1), H, E

    def newton(self, t: np.ndarray, tol: float = 1e-8, it: int = 60) -> tuple[np.ndarray, float]:
        """Newton's method on the gradient; returns the iterate of smallest gradient (pN nm
        per radian), stopping at tol or after three steps without improvement below 1e-6 (the
        central differences' noise floor, ~1e-8-1e-7)."""
        best = (t, math.inf)
        stale = 0
        for _ in range(it):
            g, H, E = self.local(t)
            gn = float(np.abs(g).max())
            if gn < best[1]:
                best, stale = (t, gn), 0
            elif best[1] < 1e-6:  # at the noise floor
                stale += 1
            if gn < tol or stale >= 3:
                return best
            # the rotation about z is an exact zero mode: a least-squares step
            d = np.linalg.lstsq(H, -g, rcond=1e-10)[0].reshape(-1, 2)
            step = np.abs(d).max()
            if step > 0.3:
                d *= 0.3 / step
            v = t + d[:, 0:1] * E[:, 0] + d[:, 1:2] * E[:, 1]
            t = v / np.linalg.norm(v, axis=1, keepdims=True)
        return best


def coyne_guess(n: int, b: float, lam: float, m: float, kb: float, tau: float, sign: float) -> np.ndarray:
    s = (np.arange(n) + 0.5 - n / 2) * b
    q = math.sqrt(1.0 - m * m)
    tz = 1.0 - 2.0 * q * q / np.cosh(q * s / lam) ** 2
    dphi = sign * tau / (kb * (1.0 + tz))
    phi = np.cumsum(dphi) * b
    st = np.sqrt(np.clip(1.0 - tz * tz, 0.0, None))
    return np.stack([st * np.cos(phi), st * np.sin(phi), tz], axis=1)


def curl(force: float, m: float, kb: float = 205.0, T: float = 300.0, b: float = 3.0,
         window: float = 24.0, zero_tol: float = 1e-3) -> dict:
    """The stationary loop at (force, m = tau / (2 sqrt(kb F))) on the chain of segment b in a
    window of ``window`` lambda, and its Gaussian weight (module docstring)."""
    kT = KB_PN_NM_PER_K * T
    lam = math.sqrt(kb / force)
    tau = 2.0 * m * math.sqrt(kb * force)
    n = round(window * lam / b)
    ch = Chain(force, tau, kb, kT, b, n)
    best = None
    for sign in (1.0, -1.0):
        t, gn = ch.newton(coyne_guess(n, b, lam, m, kb, tau, sign))
        e = ch.energy(t)
        if gn < 1e-6 and (best is None or e < best[1]):
            best = (t, e, gn)
            break  # the loop of the torque's handedness (the other sign is a fallback)
    if best is None:
        raise RuntimeError(f"no stationary loop at F = {force} pN, m = {m}")
    t, e, gn = best
    t0 = np.tile(ch.z, (n, 1))
    e0 = ch.energy(t0)
    _, H, E = ch.local(t)
    _, H0, _ = ch.local(t0)
    w = np.linalg.eigvalsh(0.5 * (H + H.T))
    w0 = np.linalg.eigvalsh(0.5 * (H0 + H0.T))
    # the zero modes' generators in the same coordinates
    rot = np.cross(np.array([0.0, 0.0, 1.0]), t)               # d t / d alpha
    Tf = np.vstack([ch.z, t, ch.z])
    tr = 0.5 * (Tf[2:] - Tf[:-2])                               # d t / d j (one bond)
    gen = [np.stack([(v * E[:, 0]).sum(1), (v * E[:, 1]).sum(1)], 1).reshape(-1) for v in (rot, tr)]
    # the two zero modes: the two smallest |eigenvalues| (rotation about z exactly, the
    # translation up to the lattice's and the window's small breaking of it)
    zero = sorted(int(k) for k in np.argsort(np.abs(w))[:2])
    if np.abs(w[zero]).max() > zero_tol * np.sort(np.abs(w))[2]:
        raise RuntimeError(f"no clean zero modes at F = {force} pN, m = {m}: {w[zero]}")
    keep = np.ones(w.size, bool)
    keep[zero] = False
    neg = w[keep] < 0
    ln_ratio = 0.5 * (np.log(w0).sum() - np.log(np.abs(w[keep])).sum())
    jac = math.log(2.0 * math.pi * np.linalg.norm(gen[0])) + math.log(np.linalg.norm(gen[1]))
    lnw = -(e - e0) / kT + ln_ratio - math.log(2.0 * math.pi * kT) + jac
    wr = float(omega(Tf[:-1], Tf[1:]).sum() / (2 * math.pi))
    eps0 = 8.0 * math.sqrt(kb * force) * (math.sqrt(1 - m * m) - m * math.acos(m))
    return {"force_pN": force, "m": m, "tau_pNnm": tau, "a": kb * force / kT ** 2,
            "b_over_lambda": b / lam, "bonds": n, "dE_kT": (e - e0) / kT,
            "eps0_continuum_kT": eps0 / kT, "writhe": wr,
            "writhe_continuum": 2.0 / math.pi * math.acos(m),
            "negative_modes": int(neg.sum()), "zero_mode_eigs": [float(w[k]) for k in zero],
            "ln_det_ratio": float(ln_ratio), "ln_jacobians": float(jac),
            "ln_weight_per_bond": float(lnw), "grad": gn}


#: the m nodes of the end loop's prefactor (loop_prefactor): where the b = 3 nm chain's
#: stationary loop exists with clean zero modes at 0.5-5 pN
PREFACTOR_M = (0.40, 0.45, 0.50, 0.55, 0.60)
#: the relative force step of the prefactor's force derivative at fixed m
PREFACTOR_FORCE_STEP = 0.02
#: window sizes (in lambda) tried in turn: Newton from the Coyne shape can miss at one
WINDOWS = (24.0, 20.0, 28.0, 16.0)
#: the two zero modes' eigenvalues relative to the next (curl's zero_tol): 1e-3, then, where
#: the lattice pins the loop (b/lambda above ~0.45: the translation is no longer free), up
#: to this, the translation still taken as a zero mode by its collective coordinate
ZERO_TOL_PINNED = 0.05


def ln_prefactor(force: float, m: float, kb: float, T: float, b: float) -> float:
    """Q = ln w + eps0/kT: the end loop's Gaussian weight per nm of chain (``curl``) without
    the continuum Coyne loop's Boltzmann factor exp(-eps0/kT) (Purohit eq. 25), at m.
    Raises ParameterError if no window gives the stationary loop.  b = 0: the continuum
    (Richardson's extrapolation, ``_q_lambda_continuum``)."""
    if b == 0:
        kT = KB_PN_NM_PER_K * T
        q = _q_lambda_continuum(kb * force / (kT * kT), m)
        if math.isfinite(q):
            return q - 0.5 * math.log(kb / force)
        raise ParameterError(f"end_loop 'instanton': the continuum has no stationary end loop "
                             f"at force {force:g} pN, m = {m:g}")
    q = _q_bond_any(force, m, kb, T, b)
    if math.isfinite(q):
        return q - math.log(b)
    raise ParameterError(
        f"end_loop 'instanton': the discrete chain (segment {b:g} nm) has no stationary end "
        f"loop at force {force:g} pN, m = {m:g} (b / lambda = {b * math.sqrt(force / kb):.2f}; "
        "the loop needs b well below lambda = sqrt(Kb/F)): use a lower force or "
        "end_loop 'scaling'")


@functools.lru_cache(maxsize=256)
def direct_prefactor(force: float, kb: float, T: float, b: float) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients (highest power first) of Q(m) at ``force``, a quadratic least-squares fit
    in m to PREFACTOR_M, and of dQ/d ln F at fixed m (the same fits at F (1 +- 0.02), a
    central difference), computed directly: 15 loops, ~1-5 s at b = 3 nm (the check of
    ``loop_prefactor``, which reads the table)."""
    rows = []
    h = PREFACTOR_FORCE_STEP
    for f in (force * (1.0 - h), force, force * (1.0 + h)):
        q = [ln_prefactor(f, m, kb, T, b) for m in PREFACTOR_M]
        rows.append(np.polyfit(PREFACTOR_M, q, 2))
    c = np.array(rows)
    return c[1], (c[2] - c[0]) / (math.log1p(h) - math.log1p(-h))


# ----------------------------------------------------------------------------------------
# the table: Q per bond as a function of (ln a, m) on slices b/A (docs/models.md, eq. D7)
# ----------------------------------------------------------------------------------------

#: the shipped table (``python -m plectoneme.loop_weight --write-table``, a few minutes)
TABLE_PATH = Path(__file__).with_name("loop_prefactor_table.npz")
#: its slices b / A (A = Kb/kT; the simulated chain, b = 3 nm at Kb = 205 pN nm^2 and 300 K,
#: is b/A = 0.061) and its grid in ln a, a = Kb F / kT^2 (the loop exists up to b/lambda =
#: (b/A) sqrt(a) of about 0.6; beyond, the slice's nodes are NaN)
TABLE_SLICES = (0.04, 0.05, 0.06, 0.07, 0.08, 0.10)
TABLE_LN_A = tuple(float(x) for x in np.round(np.arange(math.log(2.0), math.log(260.0), 0.2), 6))
#: the continuum's grid in ln a (b -> 0: Richardson's b^2 extrapolation from b = lambda/12
#: and lambda/24), and those two segments in units of lambda
CONTINUUM_LN_A = tuple(float(x) for x in np.round(np.arange(math.log(0.5), math.log(1100.0), 0.25), 6))
CONTINUUM_STEPS = (12.0, 24.0)


def _q_bond(a: float, m: float, x: float) -> float:
    """Q per bond, ln w_bond + eps0/kT, of the chain with b/A = x at a, m (kT = 1 units:
    Kb = A, b = x A, F = a / A; dimensionless, so any unit system gives the same)."""
    A = 100.0
    T = 1.0 / KB_PN_NM_PER_K
    b = x * A
    F = a / A
    return _q_bond_any(F, m, A, T, b)


def _q_bond_any(force: float, m: float, kb: float, T: float, b: float) -> float:
    """Q per bond, ln w_bond + eps0/kT, from the first window (WINDOWS) and zero-mode
    tolerance (1e-3, then ZERO_TOL_PINNED) that gives the stationary loop; NaN if none."""
    for tol in (1e-3, ZERO_TOL_PINNED):
        for window in WINDOWS:
            try:
                r = curl(force, m, kb=kb, T=T, b=b, window=window, zero_tol=tol)
            except RuntimeError:
                continue
            return float(r["ln_weight_per_bond"] + r["eps0_continuum_kT"])
    return math.nan


def _q_lambda_continuum(a: float, m: float) -> float:
    """Q per lambda of the continuum, ln(w lambda) + eps0/kT, by Richardson's b^2
    extrapolation from the chains of b = lambda/12 and lambda/24 (NaN if either has no
    stationary loop)."""
    A = 100.0
    lam = A / math.sqrt(a)
    q = []
    for k in CONTINUUM_STEPS:
        b = lam / k
        v = _q_bond(a, m, b / A)
        q.append(v - math.log(b) + math.log(lam))
    r = (CONTINUUM_STEPS[1] / CONTINUUM_STEPS[0]) ** 2
    return (r * q[1] - q[0]) / (r - 1.0)


def write_table(path: Path = TABLE_PATH, progress: bool = True,
                slices: np.ndarray | None = None) -> None:
    """Compute and save the table (``slices``: the discrete slices' q_bond already computed,
    e.g. from the shipped table, to redo the continuum only)."""
    ln_a = np.array(TABLE_LN_A)
    q = np.full((len(TABLE_SLICES), ln_a.size, len(PREFACTOR_M)), np.nan)
    for i, x in enumerate(TABLE_SLICES if slices is None else ()):
        for j, la in enumerate(ln_a):
            row = [_q_bond(math.exp(la), m, x) for m in PREFACTOR_M]
            if not np.all(np.isfinite(row)):
                break                        # the loop is gone at this b/lambda and beyond
            q[i, j] = row
        if progress:
            print(f"slice b/A = {x:g}: {int(np.isfinite(q[i, :, 0]).sum())} of {ln_a.size} "
                  "nodes in ln a", flush=True)
    if slices is not None:
        q = slices
    ln_c = np.array(CONTINUUM_LN_A)
    qc = np.full((ln_c.size, len(PREFACTOR_M)), np.nan)
    for j, la in enumerate(ln_c):
        row = [_q_lambda_continuum(math.exp(la), m) for m in PREFACTOR_M]
        if np.all(np.isfinite(row)):
            qc[j] = row
        if progress and j % 5 == 0:
            print(f"continuum: ln a = {la:.2f} ({j + 1} of {ln_c.size})", flush=True)
    np.savez(path, slices=np.array(TABLE_SLICES), ln_a=ln_a, m=np.array(PREFACTOR_M), q_bond=q,
             ln_a_continuum=ln_c, q_lambda_continuum=qc)


@functools.lru_cache(maxsize=1)
def _table() -> dict[str, np.ndarray]:
    with np.load(TABLE_PATH) as z:
        return {k: z[k] for k in z.files}


def _end_slope(x: np.ndarray, y: np.ndarray) -> float:
    """Second-order one-sided slope at x[0] (uniform nodes)."""
    return float((-3.0 * y[0] + 4.0 * y[1] - y[2]) / (x[2] - x[0]))


@functools.lru_cache(maxsize=16)
def _splines(key: str, i: int) -> tuple[np.ndarray, list[CubicHermite]] | None:
    """Clamped cubic splines in ln a (numpy only: plectoneme.interp), one per m node, over
    the finite nodes of table ``key`` (slice i of q_bond, or the continuum with i = -1)."""
    t = _table()
    q = t["q_bond"][i] if key == "slice" else t["q_lambda_continuum"]
    x = t["ln_a"] if key == "slice" else t["ln_a_continuum"]
    ok = np.isfinite(q[:, 0])
    x, q = x[ok], q[ok]
    if x.size < 4:
        return None
    sp = []
    for k in range(q.shape[1]):
        y = q[:, k]
        d = clamped_spline_slopes(x, y, _end_slope(x, y), -_end_slope(x[::-1], y[::-1]))
        sp.append(CubicHermite(x, y, d))
    return x, sp


def _spline_values(key: str, i: int, la: float) -> tuple[np.ndarray, np.ndarray] | None:
    s = _splines(key, i)
    if s is None or not s[0][0] <= la <= s[0][-1]:
        return None
    x = np.array(la, float)
    return (np.array([f(x) for f in s[1]], float), np.array([f(x, 1) for f in s[1]], float))


def _slice_values(i: int, la: float) -> tuple[np.ndarray, np.ndarray] | None:
    """Q per bond at the m nodes and its ln a derivative on slice i at ln a (clamped cubic
    spline in ln a over the slice's finite nodes); None outside them."""
    return _spline_values("slice", i, la)


@functools.lru_cache(maxsize=1024)
def loop_prefactor(force: float, kb: float, T: float, b: float) -> tuple[np.ndarray, np.ndarray]:
    """``direct_prefactor`` from the shipped table: the quadratic fits in m of Q (per nm) and of
    dQ/d ln F at fixed m, the slices interpolated linearly in b/A.  ParameterError outside
    the table (b/A outside the slices, or a beyond where the loop exists)."""
    kT = KB_PN_NM_PER_K * T
    a = kb * force / (kT * kT)
    x = b * kT / kb
    t = _table()
    if b == 0:
        return _continuum_prefactor(force, kb, kT, a)
    sl = t["slices"]
    if not sl[0] <= x <= sl[-1]:
        raise ParameterError(
            f"segment_length must give b / (Kb/kT) in [{sl[0]:g}, {sl[-1]:g}] for "
            f"end_loop='instanton' (the end loop's table), got {x:.4g} (b = {b:g} nm)")
    k = min(int(np.searchsorted(sl, x, side="right")) - 1, sl.size - 2)
    w = (x - sl[k]) / (sl[k + 1] - sl[k])
    la = math.log(a)
    lo, hi = _slice_values(k, la), _slice_values(k + 1, la)
    if lo is None or hi is None:
        f_max = kT * kT * math.exp(min(
            float(t["ln_a"][np.isfinite(t["q_bond"][k + s][:, 0])].max()) for s in (0, 1))) / kb
        f_min = kT * kT * math.exp(float(t["ln_a"][0])) / kb
        raise ParameterError(
            f"force must be in [{f_min:.3g}, {f_max:.3g}] pN for end_loop='instanton' at "
            f"segment {b:g} nm, Kb {kb:g} pN nm^2, {T:g} K (the discrete chain's end loop: "
            f"beyond, b is too large against lambda = sqrt(Kb/F); end_loop 'scaling' has "
            f"no such bound), got {force:g}")
    q = (1.0 - w) * lo[0] + w * hi[0] - math.log(b)
    dq = (1.0 - w) * lo[1] + w * hi[1]
    return np.polyfit(PREFACTOR_M, q, 2), np.polyfit(PREFACTOR_M, dq, 2)


def _continuum_prefactor(force: float, kb: float, kT: float, a: float
                         ) -> tuple[np.ndarray, np.ndarray]:
    """The continuum's Q per nm, q_lambda - ln lambda, and dQ/d ln F = dq/d ln a + 1/2, as
    quadratics in m (clamped cubic spline in ln a over the table's finite nodes)."""
    t = _table()
    q = t["q_lambda_continuum"]
    ok = np.isfinite(q[:, 0])
    x = t["ln_a_continuum"][ok]
    la = math.log(a)
    vals = _spline_values("continuum", -1, la)
    if vals is None:
        lo, hi = (kT * kT * math.exp(float(v)) / kb for v in (x[0], x[-1]))
        raise ParameterError(
            f"force must be in [{lo:.3g}, {hi:.3g}] pN for end_loop='instanton' in the "
            f"continuum at Kb {kb:g} pN nm^2 (the end loop's table: Kb F / kT^2 in "
            f"[{math.exp(float(x[0])):.3g}, {math.exp(float(x[-1])):.3g}]; end_loop "
            f"'scaling' has no such bound), got {force:g}")
    val = vals[0] - 0.5 * math.log(kb / force)
    der = vals[1] + 0.5
    return np.polyfit(PREFACTOR_M, val, 2), np.polyfit(PREFACTOR_M, der, 2)


if __name__ == "__main__":
    import sys

    if sys.argv[1:] == ["--write-table"]:
        write_table()
    else:
        print("usage: python -m plectoneme.loop_weight --write-table")
