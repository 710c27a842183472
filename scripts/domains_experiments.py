"""Experiments on the ``domains`` model's missing terms (docs/models.md, "the jump").

    PYTHONPATH=src python scripts/domains_experiments.py wall DEGREES
    PYTHONPATH=src python scripts/domains_experiments.py lnlp ALPHA [L0_NM]
    PYTHONPATH=src python scripts/domains_experiments.py lnlpl ALPHA [L0_LAMBDA]
    PYTHONPATH=src python scripts/domains_experiments.py discrete [B_NM]
    PYTHONPATH=src python scripts/domains_experiments.py floor NM
    PYTHONPATH=src python scripts/domains_experiments.py family FORCE TORQUE
    PYTHONPATH=src python scripts/domains_experiments.py wall 100 lnlp 2   (several at once)

Each experiment changes one ingredient of the model *in this process only*, recalibrates
the two constants on the F = 2 pN, L = 750 nm reference sweep exactly as
scripts/calibrate_domains.py does (since the fourth session of 2026-12-16: with the
simulated chain's stretched part, segment_length 3 nm, in the calibration and in the
curves below), and prints the six summary quantities at 1-4 pN
(750 nm), at 0.5 pN (750 nm), 2 pN (375 nm) and 1, 2 pN (1500 nm) on a 0.05-turn grid:

* ``wall``: the stretched part's wall of eq. (W1) at DEGREES instead of 90 (the table is
  rebuilt on a coarser 60 x 70 grid, ~10 s);
* ``lnlp``: every domain pays an extra ALPHA kT ln(1 + Lp_i / L0) (L0 default 10 nm; the
  n domains of a state taken as equal shares): a size-dependent cost that keeps short
  domains short.  Not a term of the model: it tests whether such a cost is what the jump
  misses;
* ``lnlpl``: the same with the length in units of lambda = sqrt(Kb/F) (ALPHA, L0 in lambda,
  default 2), a force-scaled length;
* ``discrete`` (superseded: the model's ``segment_length`` does this from a shipped table,
  and the calibration now uses it): the stretched part's twist term from the simulator's own discrete chain
  (segment B_NM, default 3 nm: ``simulation.reference.discrete_twisted_wlc``, Kb = 205,
  300 K) instead of the continuum's W1, tabulated at each force on 50 torques (~1 min):
  the model for the simulated molecule rather than for DNA;
* ``floor``: the superhelix a detected domain needs at least (DETECT_MIN_SUPERHELIX_NM,
  default 12 nm from the simulation's detector on an ideal domain with a circular loop):
  0 is the first version's contour rule alone ("lollipop"), 24 nm about the count with no
  contact at all from the loop and its neck (an upper bracket for the loop's shape).

``family`` is not a recalibration: it prints the Coyne family (Purohit eqs. 8, 25; z2 = z3
= 1, z1 = 2 m'^2 - 1) as a path from the straight chain (m' = 1) to the end loop at the
torque TORQUE (m' = m* = TORQUE / (2 sqrt(Kb F))): for each shape m' its fixed-torque
energy eps(m'; tau) = U(m') - 2 pi tau Wr(m'), U the bending plus force energy of the loop
m', its writhe (2/pi) arccos m', extension deficit 4 lambda sqrt(1 - m'^2) and largest
tangent angle arccos(2 m'^2 - 1).  d eps/dm' = 2 pi (tau_m' - tau) Wr'(m'), so the end
loop is the top of this path (a saddle); at fixed dLk too, unless the twist's restoring
term wins, (2 pi Kt / L) |Wr'(m*)| > 2 sqrt(Kb F), i.e. L < pi Kt |Wr'| / sqrt(Kb F), about
50 nm at 2 pN (at 750 nm it is 15 times too weak).

Nothing here changes the model's defaults.
"""

from __future__ import annotations

import math
import sys
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import calibrate_domains as C

import plectoneme.models.domains as D
import plectoneme.twisted_wlc as W
from plectoneme.models import get_model

DATA = Path(__file__).resolve().parents[1] / "docs" / "data" / "F2_L750_points.csv"
QUANT = ("buckling_turns", "jump_nm", "post_buckling_slope_nm_per_turn",
         "plateau_torque_pNnm", "torque_overshoot_pNnm")


def use_wall(degrees: float) -> None:
    wall = degrees * math.pi / 180.0
    x = np.linspace(math.log(W.A_MIN), math.log(W.A_MAX), 60)
    m = np.linspace(0.0, W.M_MAX, 70)
    d = np.empty((x.size, m.size))
    for i, xi in enumerate(x):
        a = math.exp(xi)
        e0 = W.ground_state(a, 0.0, wall)
        for j, mj in enumerate(m):
            d[i, j] = W.ground_state(a, 2 * mj * math.sqrt(a), wall) - e0
    # the stretched state's range (max_torque) stays that of the shipped table
    table = {"x": x, "m": m, **W.fields_from_delta(x, m, d),
             "m_valid": np.interp(x, W._table()["x"], W._table()["m_valid"]),
             "wall": np.array(W.WALL),
             "n_theta": np.array(W.N_THETA)}
    W._table = lambda: table  # type: ignore[assignment]


def use_lnlp(alpha: float, l0: float, per_lambda: bool = False) -> None:
    orig = D._states

    def states(p, lam, *args):  # type: ignore[no-untyped-def]
        n, Lp, lnW, lfree, lo, hi = orig(p, lam, *args)
        share = np.where(n > 0, Lp / np.maximum(n, 1.0), 0.0)
        scale = l0 * lam if per_lambda else l0   # lnlpl: L0 in units of lambda = sqrt(Kb/F)
        return n, Lp, lnW - alpha * n * np.log1p(share / scale), lfree, lo, hi

    D._states = states  # type: ignore[assignment]


def use_discrete(b: float) -> None:
    import functools

    from scipy.interpolate import CubicSpline

    from plectoneme.simulation.reference import discrete_twisted_ln_lambda
    from plectoneme.units import KB_PN_NM_PER_K

    # free energy per length at (F, tau) of the discrete chain relative to tau = 0, from the
    # largest eigenvalue of discrete_twisted_wlc's transfer matrix
    kT = KB_PN_NM_PER_K * 300.0
    kb = 205.0
    ln_lambda, _ = discrete_twisted_ln_lambda(b, kb, 300.0)

    @functools.cache
    def spline(F: float) -> CubicSpline:
        taus = np.linspace(0.0, 0.97 * 2 * math.sqrt(kb * F), 50)
        l0 = ln_lambda(F, 0.0)
        g = np.array([-(kT / b) * (ln_lambda(F, t) - l0) for t in taus])
        return CubicSpline(taus, g, bc_type=((1, 0.0), "not-a-knot"))

    def twist_part(force, tau, Kb, kT_, *_):  # type: ignore[no-untyped-def]
        tau = np.asarray(tau, dtype=float)
        h = 0.02 * force
        f0 = spline(round(force, 9))(np.abs(tau))
        fp = spline(round(force + h, 9))(np.abs(tau))
        fm = spline(round(force - h, 9))(np.abs(tau))
        d0 = spline(round(force, 9))(np.abs(tau), 1)
        return {"f": f0, "w": -np.sign(tau) * d0 / (2 * math.pi), "zeta": -(fp - fm) / (2 * h),
                "dzeta_dF": -(fp - 2 * f0 + fm) / h**2}

    D.twist_part = twist_part  # type: ignore[assignment]
    D.max_torque = lambda F, Kb, kT_: 0.75 * 2 * math.sqrt(Kb * F)  # type: ignore[assignment]


def coyne_family(force: float, tau: float, Kb: float = 205.0, T: float = 300.0) -> list[dict]:
    """The Coyne family m' in [m*, 1) at force and torque tau (see the module docstring)."""
    from plectoneme.units import KB_PN_NM_PER_K

    kT = KB_PN_NM_PER_K * T
    q = math.sqrt(Kb * force)
    lam = math.sqrt(Kb / force)

    def eps0(m: float) -> float:  # fixed-torque energy of the loop m at its own torque
        return 8.0 * q * (math.sqrt(1.0 - m * m) - m * math.acos(m))

    def wr(m: float) -> float:
        return 2.0 / math.pi * math.acos(m)

    ms = tau / (2.0 * q)
    rows = []
    for mp in sorted({ms, 0.6, 0.65, 1.0 / math.sqrt(2.0), 0.8, 0.9}):
        if mp < ms:
            continue
        U = eps0(mp) + 2.0 * math.pi * (2.0 * mp * q) * wr(mp)
        e = U - 2.0 * math.pi * tau * wr(mp)
        dz = 4.0 * lam * math.sqrt(1.0 - mp * mp)
        rows.append({"m": mp, "eps_kT": e / kT, "writhe": wr(mp), "deficit_nm": dz,
                     "nm_per_turn": dz / wr(mp),
                     "theta_max_deg": math.degrees(math.acos(2.0 * mp * mp - 1.0))})
    return rows


def main(argv: list[str]) -> int:
    if argv and argv[0] == "family" and len(argv) == 3:
        for r in coyne_family(float(argv[1]), float(argv[2])):
            print(f"m' = {r['m']:.3f}: eps {r['eps_kT']:.2f} kT, writhe {r['writhe']:.3f}, "
                  f"deficit {r['deficit_nm']:.1f} nm ({r['nm_per_turn']:.1f} nm/turn), "
                  f"largest tangent angle {r['theta_max_deg']:.0f} deg")
        return 0
    # one experiment or several in a row (e.g. ``wall 100 lnlp 2 10``): each takes its
    # numbers up to the next experiment's name
    known = ("wall", "lnlp", "lnlpl", "discrete", "floor")
    if not argv or argv[0] not in known:
        print(__doc__)
        return 2
    i = 0
    while i < len(argv):
        name, j = argv[i], i + 1
        while j < len(argv) and argv[j] not in known:
            j += 1
        args = [float(a) for a in argv[i + 1:j]]
        if name != "discrete" and not args:
            print(__doc__)
            return 2
        if name == "wall":
            use_wall(args[0])
        elif name == "floor":
            D.DETECT_MIN_SUPERHELIX_NM = args[0]
        elif name == "lnlp":
            use_lnlp(args[0], args[1] if len(args) > 1 else 10.0)
        elif name == "lnlpl":
            use_lnlp(args[0], args[1] if len(args) > 1 else 2.0, per_lambda=True)
        else:
            use_discrete(args[0] if args else 3.0)
        i = j
    D._prepared.cache_clear()  # the tables of any earlier solve are stale now
    r = C.calibrate(C.read_table(DATA))
    print(f"{' '.join(argv)}: confinement {r['confinement']:.4f}, loop_free_energy "
          f"{r['loop_free_energy_kT']:.3f} kT, chi2/dof {r['chi2_dof']:.2f}")
    prm = {"confinement": r["confinement"], "loop_free_energy": r["loop_free_energy_kT"]}
    model = get_model("domains")
    for F, L in ((1.0, 750.0), (2.0, 750.0), (3.0, 750.0), (4.0, 750.0), (0.5, 750.0),
                 (2.0, 375.0), (1.0, 1500.0), (2.0, 1500.0)):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            s = model.curve(F, np.arange(0.0, 22.0 * L / 750.0, 0.05),
                            dict(prm, length=L, segment_length=C.SIMULATION_SEGMENT_NM)
                            ).transition()
        print(f"  F = {F:g} pN, L = {L:g} nm: " + ", ".join(f"{q} {s[q]:.2f}" for q in QUANT))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
