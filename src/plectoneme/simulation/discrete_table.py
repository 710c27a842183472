"""The simulated chain's stretched, twisted state as a table for the ``domains`` model.

The simulator's molecule is a discrete chain (segment b, the ``--segment-length`` of
``plectoneme simulate``), and a discrete chain carries less thermal writhe than the
continuum of eq. (W1) (docs/simulation.md, "Exact transfer matrices": 22% less at b = 3 nm):
its short-wavelength modes are cut at b.  ``reference.discrete_twisted_ln_lambda`` gives
the discrete chain's free energy per length exactly (its transfer matrix, the forward
hemisphere as in W1); this module tabulates it in the variables of ``twisted_wlc``'s table,

    Delta(x, m; b/A) = -(A/b) [ln Lambda(a, u) - ln Lambda(a, 0)],   x = ln a,  u = 2 m sqrt(a),

a = Kb F / kT^2, u = tau / kT, A = Kb / kT (the chain depends on a, u and A/b only: its joint
stiffness is matched to A, its force per segment is a b / A and its writhe weight u), so
that f_tw = (kT^2/Kb) Delta as for W1, with the same fields (slopes in m, the extension
<cos theta> and its slope) on slices of b/A.  ``plectoneme.twisted_wlc.twist_part(...,
segment_length=b)`` interpolates it (numpy only, in the physics core); this module, which
needs the simulator's reference code, only builds it:

    python -m plectoneme.simulation.discrete_table --write-table   (about 10 minutes)
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

from ..twisted_wlc import DISCRETE_TABLE, fields_from_delta, save_table
from ..units import KB_PN_NM_PER_K
from .reference import discrete_twisted_ln_lambda

#: slices in b / A (A / b = 25, 20, 16.5, 13.3, 10): Kb = 205 pN nm^2 at 300 K with b = 3 nm
#: is b/A = 0.0606; the range holds b = 3 nm for Kb from 125 to 310 pN nm^2
B_OVER_A = (0.04, 0.05, 0.0606, 0.075, 0.1)
#: the transfer matrix's domain and writhe (docs/domains-history.md, finding 14): the whole sphere,
#: each bond's writhe from the nearer pole (until 2026-12-24: the forward hemisphere,
#: wall_cos = 0, with the north pole's)
WALL_COS, GAUGE = -1.0, "nearer"
#: nodes: x = ln a on [0, ln 400] (F from 0.08 to 33 pN at Kb = 205), m on [0, 0.9]
X_MIN, X_MAX, N_X = 0.0, math.log(400.0), 36
M_MAX, N_M = 0.9, 46


def slice_delta(x: np.ndarray, m: np.ndarray, b_over_A: float,
                wall_cos: float = WALL_COS, gauge: str = GAUGE) -> np.ndarray:
    """Delta(x, m) of one slice b/A on the nodes (b = 3 nm, 300 K; ``wall_cos`` the
    transfer matrix's domain and ``gauge`` its writhe's pole, WALL_COS and GAUGE for the
    table, other values for experiments: ``reference.discrete_twisted_ln_lambda``)."""
    kT = KB_PN_NM_PER_K * 300.0
    b = 3.0
    A = b / b_over_A
    Kb = A * kT
    ln_lambda, _ = discrete_twisted_ln_lambda(b, Kb, 300.0, wall_cos=wall_cos, gauge=gauge)
    d = np.empty((x.size, m.size))
    for i, xi in enumerate(x):
        a = math.exp(xi)
        F = a * kT * kT / Kb
        l0 = ln_lambda(F, 0.0)
        for j, mj in enumerate(m):
            d[i, j] = -(A / b) * (ln_lambda(F, 2.0 * mj * math.sqrt(a) * kT) - l0)
    return d


#: the coarse chain's collapse (``collapse_m_valid``): its writhe susceptibility, relative to
#: its own at zero torque, may grow at most this many times as much as the continuum's
COLLAPSE_FACTOR = 2.0


def collapse_m_valid(x: np.ndarray, m: np.ndarray, delta_m: np.ndarray) -> np.ndarray:
    """The discrete chain's own limit of the stretched state on the nodes x = ln a of one
    slice (``delta_m`` its d Delta/dm on the nodes): the last m node before the chain's writhe
    susceptibility d^2 Delta/dm^2, relative to its value at m = 0, grows more than
    COLLAPSE_FACTOR times as much as the continuum's (eq. W1', ``twisted_wlc``'s table at the
    same a and m), M_MAX if it never does (m > 0.3 only).  Without excluded volume the
    whole-sphere chain eventually collapses into its equator band (a flat solenoid), and a
    coarse chain does so sooner than the continuum and much more sharply: at b/A = 0.1 and
    a = 30-60 (4-8 pN at Kb = 124) from m ~ 0.6, near the plateau torque, where its table,
    interpolated in m across the jump, gave erratic hat curves (scripts/domains_fuzz.py).
    At b/A = 0.06 (the simulated chain) and a <= 48 the limit is 0.66-0.9, above every
    torque the validation uses."""
    from ..twisted_wlc import _table

    t = _table()
    out = np.empty(x.size)
    for i, xa in enumerate(x):
        k = int(np.clip(np.searchsorted(t["x"], xa) - 1, 0, t["x"].size - 2))
        w = (xa - t["x"][k]) / (t["x"][k + 1] - t["x"][k])
        c_dm = (1.0 - w) * t["delta_m"][k] + w * t["delta_m"][k + 1]
        c_d2 = np.gradient(c_dm, t["m"])
        d2 = np.gradient(delta_m[i], m)
        ratio = (d2 / d2[0]) / np.interp(m, t["m"], c_d2 / c_d2[0])
        j = np.flatnonzero((ratio > COLLAPSE_FACTOR) & (m > 0.3))
        out[i] = m[j[0] - 1] if j.size else M_MAX
    return out


def build_table(n_x: int = N_X, n_m: int = N_M, progress: bool = True) -> dict[str, np.ndarray]:
    """Delta, d Delta/dm, zeta = -(d Delta / da at fixed u) and d zeta/dm on the nodes of
    every slice (second-order differences on the node grid, as for a table of W1 built from
    eigenvalues alone), stacked along the first axis."""
    x = np.linspace(X_MIN, X_MAX, n_x)
    m = np.linspace(0.0, M_MAX, n_m)
    fields: dict[str, list[np.ndarray]] = {"delta": [], "delta_m": [], "zeta": [], "zeta_m": []}
    t0 = time.time()
    m_valid = []
    for k, boa in enumerate(B_OVER_A):
        for key, v in fields_from_delta(x, m, slice_delta(x, m, boa)).items():
            fields[key].append(v)
        m_valid.append(collapse_m_valid(x, m, fields["delta_m"][-1]))
        if progress:
            print(f"slice {k + 1}/{len(B_OVER_A)} (b/A = {boa:g}) done, "
                  f"{time.time() - t0:.0f} s", file=sys.stderr, flush=True)
    return {"x": x, "m": m, "b_over_A": np.array(B_OVER_A),
            "wall_cos": np.array(WALL_COS), "gauge": np.array(GAUGE),
            "m_valid": np.stack(m_valid),
            **{key: np.stack(v) for key, v in fields.items()}}


def write_table(path: Path = DISCRETE_TABLE) -> Path:
    return save_table(path, build_table())


if __name__ == "__main__":  # pragma: no cover - maintenance command
    if "--write-table" in sys.argv:
        i = sys.argv.index("--write-table")
        out = sys.argv[i + 1] if len(sys.argv) > i + 1 else None
        print(write_table(Path(out)) if out else write_table())
    else:
        print("usage: python -m plectoneme.simulation.discrete_table --write-table")
