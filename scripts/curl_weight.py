"""The curl's Gaussian weight on the simulated chain: the Coyne loop as a saddle of the
discrete chain at fixed force and torque, and its fluctuation determinant.

    PYTHONPATH=src python scripts/curl_weight.py [--force F ...] [--m M ...] [--json OUT]

The chain is the simulator's (bonds of b = 3 nm, joint stiffness kappa matched to the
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

per position of the loop (N_pos = 1 here: a weight per bond), the two zero modes (rotation
about z, translation along the chain) by their collective coordinates, the one negative
mode (the loop's growth into a plectoneme, a saddle at fixed torque) by its modulus.
A diagnostic of finding 15 (docs/domains-history.md), not part of the model.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from plectoneme.simulation.model import matched_kappa
from plectoneme.units import KB_PN_NM_PER_K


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
                acc = 0.0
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
                acc = 0.0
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
         window: float = 24.0) -> dict:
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
    T = np.vstack([ch.z, t, ch.z])
    tr = 0.5 * (T[2:] - T[:-2])                                 # d t / d j (one bond)
    gen = [np.stack([(v * E[:, 0]).sum(1), (v * E[:, 1]).sum(1)], 1).reshape(-1) for v in (rot, tr)]
    # the two zero modes: the two smallest |eigenvalues| (rotation about z exactly, the
    # translation up to the lattice's and the window's small breaking of it)
    zero = sorted(int(k) for k in np.argsort(np.abs(w))[:2])
    if np.abs(w[zero]).max() > 1e-3 * np.sort(np.abs(w))[2]:
        raise RuntimeError(f"no clean zero modes at F = {force} pN, m = {m}: {w[zero]}")
    keep = np.ones(w.size, bool)
    keep[zero] = False
    neg = w[keep] < 0
    ln_ratio = 0.5 * (np.log(w0).sum() - np.log(np.abs(w[keep])).sum())
    jac = math.log(2.0 * math.pi * np.linalg.norm(gen[0])) + math.log(np.linalg.norm(gen[1]))
    lnw = -(e - e0) / kT + ln_ratio - math.log(2.0 * math.pi * kT) + jac
    wr = float(omega(T[:-1], T[1:]).sum() / (2 * math.pi))
    eps0 = 8.0 * math.sqrt(kb * force) * (math.sqrt(1 - m * m) - m * math.acos(m))
    return {"force_pN": force, "m": m, "tau_pNnm": tau, "a": kb * force / kT ** 2,
            "b_over_lambda": b / lam, "bonds": n, "dE_kT": (e - e0) / kT,
            "eps0_continuum_kT": eps0 / kT, "writhe": wr,
            "writhe_continuum": 2.0 / math.pi * math.acos(m),
            "negative_modes": int(neg.sum()), "zero_mode_eigs": [float(w[k]) for k in zero],
            "ln_det_ratio": float(ln_ratio), "ln_jacobians": float(jac),
            "ln_weight_per_bond": float(lnw), "grad": gn}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], allow_abbrev=False)
    ap.add_argument("--force", type=float, nargs="+", default=[0.5, 1.0, 2.0, 4.0])
    ap.add_argument("--m", type=float, nargs="+", default=[0.45])
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    rows = []
    for F in a.force:
        for m in a.m:
            r = curl(F, m)
            rows.append(r)
            print(f"F {F:g} pN, m {m:g}: a {r['a']:.1f}, b/lambda {r['b_over_lambda']:.2f}, "
                  f"dE {r['dE_kT']:.3f} kT (continuum {r['eps0_continuum_kT']:.3f}), Wr "
                  f"{r['writhe']:.3f} ({r['writhe_continuum']:.3f}), negative modes "
                  f"{r['negative_modes']}, zero-mode eigs {r['zero_mode_eigs']}, ln det ratio "
                  f"{r['ln_det_ratio']:.3f}, ln J {r['ln_jacobians']:.3f}, ln weight/bond "
                  f"{r['ln_weight_per_bond']:.3f}", flush=True)
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(rows, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
