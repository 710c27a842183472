"""Experiments on the ``domains`` model's missing terms (docs/models.md, "the jump").

    PYTHONPATH=src python scripts/domains_experiments.py wall DEGREES
    PYTHONPATH=src python scripts/domains_experiments.py lnlp ALPHA [L0_NM]
    PYTHONPATH=src python scripts/domains_experiments.py lnlpl ALPHA [L0_LAMBDA]
    PYTHONPATH=src python scripts/domains_experiments.py discrete [B_NM]
    PYTHONPATH=src python scripts/domains_experiments.py dwall DEGREES
    PYTHONPATH=src python scripts/domains_experiments.py dgauge DEGREES
    PYTHONPATH=src python scripts/domains_experiments.py dbarrier MODE
    PYTHONPATH=src python scripts/domains_experiments.py curls MODE
    PYTHONPATH=src python scripts/domains_experiments.py instanton M | install M
    PYTHONPATH=src python scripts/domains_experiments.py floor NM
    PYTHONPATH=src python scripts/domains_experiments.py family FORCE TORQUE
    PYTHONPATH=src python scripts/domains_experiments.py measure POWER
    PYTHONPATH=src python scripts/domains_experiments.py fitp [DATA_DIR]
    PYTHONPATH=src python scripts/domains_experiments.py needed [DATA_DIR] [--no-neck] [--instanton M]
    PYTHONPATH=src python scripts/domains_experiments.py curlshare S [DATA_DIR]
    PYTHONPATH=src python scripts/domains_experiments.py fshift DELTA_PN [DATA_DIR]
    PYTHONPATH=src python scripts/domains_experiments.py chord GAMMA [B_NM] [DATA_DIR] [--slit] [--polygon]
    PYTHONPATH=src python scripts/domains_experiments.py wall 100 lnlp 2   (several at once)

Each experiment changes one ingredient of the model *in this process only*, recalibrates
the two constants on the F = 2 pN, L = 750 nm reference sweep exactly as
scripts/calibrate_domains.py does (since the fourth session of 2026-12-16: with the
simulated chain's stretched part, segment_length 3 nm, in the calibration and in the
curves below), and prints the six summary quantities at 1-4 pN
(750 nm), at 0.5 pN (750 nm), 2 pN (375 nm) and 1, 2 pN (1500 nm) on a 0.05-turn grid:

* ``wall``: the stretched part's wall of eq. (W1) at DEGREES instead of 90 (the table is
  rebuilt on a coarser 60 x 70 grid, ~10 s); refused since the experiments use the
  simulated chain (its discrete table has the forward hemisphere built in);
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

* ``dwall``: the same for the simulated chain (its discrete table's b = 3 nm slice rebuilt
  with the tangents kept at theta <= DEGREES and the north pole's writhe, ~1-2 min; ``dwall
  90`` is the model until 2026-12-24, the forward-hemisphere wall);
* ``dgauge``: the slice rebuilt with each bond's writhe from the nearer pole and the tangents
  kept at theta <= DEGREES (180: the whole sphere, the model since 2026-12-24, eq. W1',
  finding 14);
* ``dbarrier``: the same slice rebuilt with the wall at the top of the barrier of eq. (W1),
  cos(theta*) = 2 m - 1, which moves with the torque (MODE 1: at every torque; MODE 0:
  only where it lies beyond the forward hemisphere).  A negative result (docs/models.md,
  finding 8): a wall that moves inward as the torque grows removes writhe-carrying
  configurations, so Lk(tau) is not monotone and the torque curves break;
* ``curls``: curls (n = 1, Lp = 0, the loop alone) without the neck's contact factor
  (D4) and its extension; MODE 0 as the first cell of the Lp integral, MODE 1 as a discrete
  state with weight Lfree / lambda (docs/domains-history.md, finding 9);
* ``instanton``: curls (n = 1, Lp = 0) as a discrete state with the Gaussian weight of
  the Coyne loop on the simulated chain (``scripts/curl_weight.py``: its energy, its
  fluctuation determinant and its two zero modes; an absolute weight per length, no
  loop_free_energy and no neck factor), evaluated at m = M (the torque's m at which the
  weight is taken; its slope in the torque, <= 0.09 turns of writhe per curl at 0.5 pN,
  is left out), its extension partner kT d ln w / dF from F (1 +- 0.05); detected and
  undetected domains with Lp > 0 keep the model's weight (finding 16);
* ``install``: as ``instanton``, and every domain with a superhelix carries the same
  computed weight for its end loop in place of the model's exp(-C/kT)/lambda (the neck
  factor, the Lp measure 1/lambda and loop_free_energy, now the junction's constant, kept;
  finding 17; the weight at the state's own torque, without the neck, is the model's option
  ``end_loop="instanton"``, eq. D7, finding 18);
* ``noneck 1``: the model without the neck term (eq. D4) for every domain (with
  ``instanton``: the curls' weight derived, the domains' as before eq. D4);
* ``geo``: instead of the neck term, each domain gives back DZ nm of extension with free
  energy -F DZ (a force-independent offset);
* ``measure``: W_n's measure lambda^(-POWER n) instead of lambda^(-2n) (the two zero-mode
  scales, domains.MEASURE_LAMBDA_POWER): a domain free energy -kT (POWER - 2)/2 ln F more,
  with its thermodynamic partner, the extension kT (POWER - 2)/(2F) more per domain.

``fitp`` (on the model without the neck term, eq. D4, whose exponent it measures) fits the
power together with the two constants on the calibration sweep alone
(F = 2 pN, L = 750 nm, the calibration's objective), prints the chi^2 profile in the
power, then the validation table of every condition in DATA_DIR (default docs/data) with
the three fitted numbers.  ``needed`` is not a model either: for each condition of
DATA_DIR, the loop_free_energy at which the default model buckles (P(buckled) = 1/2)
where the simulation does, i.e. the domain free energy that condition asks for, and the
jump and overshoot there (``--no-neck``: for the model before eq. D4, with its own
constants 0.580, -1.54 kT).

``curlshare`` sets the share of the Coyne loop's Gaussian weight that is the curl's state
(eq. D7', ``domains.CURL_SHARE``: 1/2 in the model since the sixth session of 2026-12-24,
1 before it, 0 for no curl state), recalibrates the two constants as above and prints the
validation table of every condition in DATA_DIR (default docs/data) with its misses
(docs/domains-history.md, finding 22).

``chord`` gives the superhelix the hard core of the simulated chain: its strands are
polygons of B_NM-long chords (default 3 nm, the simulator's segment) whose midpoints sag
toward the superhelix axis, i.e. toward the partner strand, by s = b^2 cos^2(alpha) / (8 r)
each, and the simulator's excluded volume is a segment-segment distance >= d.  At a given
vertex radius r the gap of the Odijk term is then 2 r - d - GAMMA b^2 cos^2(alpha) / r:
GAMMA = 1/6 is the sag of both strands averaged along a chord (4 s / 3), 3/16 the largest
sag with the vertices of the two strands half a segment apart (1.5 s, the registry the
strands prefer), 1/4 with vertices facing (2 s); scripts/chord_hard_core.py computes it
exactly, 0.233 averaged over the registry.  ``--slit`` multiplies the Odijk term by the
discrete chain's slit ratio at the effective gap as well (scripts/discrete_confinement.py,
finding 24: 0.96 at 0.4 nm, 1.012 at 1.1 nm).  Recalibrated, with the validation table of
DATA_DIR (docs/domains-history.md, finding 26).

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
    if C.SIMULATION_SEGMENT_NM > 0:
        # the calibration and the curves here are the simulated (discrete) chain's, whose
        # stretched part is simulation.discrete_table (forward hemisphere built in), not W1:
        # replacing W1's table would change nothing (it did nothing, silently, from the
        # fourth session of 2026-12-16 on)
        raise SystemExit("wall: acts on the continuum's W1 table, but these experiments use the "
                         f"simulated chain (segment {C.SIMULATION_SEGMENT_NM:g} nm, "
                         "simulation.discrete_table, its hemisphere built in); a wall test for "
                         "it needs that table rebuilt with another wall")
    wall = degrees * math.pi / 180.0
    x = np.linspace(math.log(W.A_MIN), math.log(W.A_MAX), 60)
    m = np.linspace(0.0, W.M_MAX, 70)
    d = np.empty((x.size, m.size))
    for i, xi in enumerate(x):
        a = math.exp(xi)
        # the north pole's writhe (eq. W1) with the wall, as the experiment was defined
        e0 = W.ground_state(a, 0.0, wall, n=400, gauge="north")
        for j, mj in enumerate(m):
            d[i, j] = W.ground_state(a, 2 * mj * math.sqrt(a), wall, n=400, gauge="north") - e0
    # the stretched state's range (max_torque) stays that of the shipped table
    table = {"x": x, "m": m, **W.fields_from_delta(x, m, d),
             "m_valid": np.interp(x, W._table()["x"], W._table()["m_valid"]),
             "wall": np.array(W.WALL),
             "n_theta": np.array(W.N_THETA)}
    W._table = lambda: table  # type: ignore[assignment]


def use_discrete_wall(degrees: float) -> None:
    """The simulated chain's stretched part with its tangents kept at theta <= DEGREES
    instead of the forward hemisphere: the discrete table's b/A = 0.0606 slice (b = 3 nm at
    Kb = 205, 300 K, the only one the experiments use) rebuilt with that wall (~1-2 min) and
    put in place of every slice.  Beyond ~95 degrees the discrete chain's ground state falls
    onto the wall before the buckling torque at 3-4 pN (119 degrees at 2 pN; finding 13):
    results there are not a stretched state's, and this says so."""
    from plectoneme.simulation.discrete_table import M_MAX, N_M, N_X, X_MAX, X_MIN, slice_delta

    if degrees > 95.0:
        print(f"dwall {degrees:g}: beyond ~95 degrees the walled chain collapses onto its wall "
              "near buckling at 3-4 pN (and beyond 119 degrees at 2 pN; docs/models.md, "
              "finding 13): the results at those forces are not a stretched state's",
              file=sys.stderr)
    from plectoneme.units import KB_PN_NM_PER_K

    x = np.linspace(X_MIN, X_MAX, N_X)
    m = np.linspace(0.0, M_MAX, N_M)
    d = slice_delta(x, m, 3.0 * KB_PN_NM_PER_K * 300.0 / 205.0,
                    wall_cos=math.cos(math.radians(degrees)))
    fields = W.fields_from_delta(x, m, d)
    old = W._discrete_table()
    k = old["b_over_A"].size
    table = {**old, "x": x, "m": m,
             **{key: np.stack([v] * k) for key, v in fields.items()}}
    W._discrete_table = lambda: table  # type: ignore[assignment]


def use_discrete_gauge(degrees: float) -> None:
    """The simulated chain's stretched part with each bond's writhe measured from the nearer
    pole (``discrete_twisted_ln_lambda(gauge="nearer")``, finding 14) and its tangents kept at
    theta <= DEGREES (180: the whole sphere, no wall); the b/A = 0.0606 slice rebuilt (~5 min
    on the whole sphere) and put in place of every slice, as ``dwall``."""
    from plectoneme.simulation.discrete_table import M_MAX, N_M, N_X, X_MAX, X_MIN, slice_delta
    from plectoneme.units import KB_PN_NM_PER_K

    x = np.linspace(X_MIN, X_MAX, N_X)
    m = np.linspace(0.0, M_MAX, N_M)
    cache = Path(f"/tmp/dgauge_{degrees:g}.npy")
    if cache.exists():
        d = np.load(cache)
    else:
        d = slice_delta(x, m, 3.0 * KB_PN_NM_PER_K * 300.0 / 205.0,
                        wall_cos=max(-1.0, math.cos(math.radians(degrees))), gauge="nearer")
        np.save(cache, d)
    fields = W.fields_from_delta(x, m, d)
    old = W._discrete_table()
    k = old["b_over_A"].size
    table = {**old, "x": x, "m": m,
             **{key: np.stack([v] * k) for key, v in fields.items()}}
    W._discrete_table = lambda: table  # type: ignore[assignment]


def use_curls(mode: float) -> None:
    """Curls (n = 1, Lp = 0: the end loop alone, no superhelix; the simulation's loops with
    no contact, finding 8) without the neck's contact factor (eq. D4) and its extension.
    MODE 0: the curl stays the first cell of the Lp integral (weight 2.5 nm x Lfree /
    lambda^2, grid-dependent); MODE 1: the curl is a discrete state with one positional zero
    mode, weight Lfree / lambda, extension partner kT / (2F).  The model's source is patched
    in this process (the patch refuses to apply if the source has changed)."""
    src = Path(D.__file__).read_text()
    a = """                  + n * ln_neck + np.log(wq[ok]))"""
    b = """             + kT * nn * ((0.5 * MEASURE_LAMBDA_POWER + (NECK_POWER if p.neck else 0.0)) / F"""
    if src.count(a) != 1 or src.count(b) != 1:
        raise SystemExit("curls: the model's source has changed; update the patch")
    curl = "((nn == 1) & (LL == 0))"
    if mode:
        c = """        if n >= 2:
            lw = np.where(Lp > 0, lw, -np.inf)"""
        if src.count(c) != 1:
            raise SystemExit("curls: the model's source has changed; update the patch")
        src = src.replace(c, c + """
        else:  # experiment: the curl as a discrete state, weight Lfree / lambda
            lw = np.where(Lp > 0, lw, np.log(fr) - math.log(lam))""")
        src = src.replace(b, f"""             + {curl} * kT * (0.5 - 0.5 * MEASURE_LAMBDA_POWER
                              - (NECK_POWER if p.neck else 0.0)) / F
""" + b)
    else:
        src = src.replace(a, """                  + n * ln_neck - np.where(Lp > 0, 0.0, ln_neck) + np.log(wq[ok]))""")
        src = src.replace(b, f"""             - {curl} * kT * (NECK_POWER if p.neck else 0.0) / F
""" + b)
    exec(compile(src, D.__file__, "exec"), D.__dict__)  # noqa: S102


def use_instanton(m_ref: float, every_domain: bool = False) -> None:
    """Curls with the Gaussian weight of the Coyne loop (scripts/curl_weight.py), see the
    module docstring.  ``every_domain`` (experiment ``install``): every domain's end loop
    carries the same computed weight in place of the model's exp(-C/kT)/lambda, the neck
    factor, the Lp measure 1/lambda and loop_free_energy (the junction) kept.  Patches the
    model's source in this process."""
    import functools

    import curl_weight as CW

    @functools.cache
    def delta(F: float, tau: float, Kb: float, T: float, b: float, lfe: float,
              c: float) -> float:
        """ln(instanton weight per nm) + C/kT at torque tau: what ln W of the curl must be
        so that ln W - C/kT is the instanton's (per nm of position)."""
        r = CW.curl(F, tau / (2.0 * math.sqrt(Kb * F)), kb=Kb, T=T, b=b if b > 0 else 3.0)
        p = D.DomainParams(F, 750.0, Kb, 431.0, T, 4.0, c, lfe, 0.0, "exact", "fluctuating",
                           b, True)
        tab = D.tables(p)
        Cv = float(np.interp(tau, tab["tau"], tab["C"]))
        return r["ln_weight_per_bond"] - math.log(r["b_over_lambda"] * math.sqrt(Kb / F)) \
            + Cv / p.kT

    def args(p, F):
        tau = round(2.0 * m_ref * math.sqrt(p.bend_modulus * p.force), 9)
        return (round(F, 9), tau, p.bend_modulus, p.temperature, p.segment_length,
                p.loop_free_energy, p.confinement)

    def curl_lnw(p) -> float:
        return delta(*args(p, p.force))

    def curl_dlnw_dF(p) -> float:  # at fixed torque
        F = p.force
        return (delta(*args(p, F * 1.05)) - delta(*args(p, F * 0.95))) / (0.1 * F)

    D._curl_lnw = curl_lnw
    D._curl_dlnw_dF = curl_dlnw_dF
    src = Path(D.__file__).read_text()
    c = """        if n >= 2:
            lw = np.where(Lp > 0, lw, -np.inf)"""
    b = """             + kT * nn * ((0.5 * MEASURE_LAMBDA_POWER + (NECK_POWER if p.neck else 0.0)) / F"""
    if src.count(c) != 1 or src.count(b) != 1:
        raise SystemExit("instanton: the model's source has changed; update the patch")
    src = src.replace(c, c + """
        else:  # experiment: the curl as a discrete state with the instanton's weight
            lw = np.where(Lp > 0, lw, np.log(fr) + _curl_lnw(p))""")
    curl = "((nn == 1) & (LL == 0))"
    src = src.replace(b, f"""             + {curl} * (kT * _curl_dlnw_dF(p) - kT * (0.5 * MEASURE_LAMBDA_POWER
                              + (NECK_POWER if p.neck else 0.0)) / F)
""" + b)
    if every_domain:
        # per domain with a superhelix: ln(w_inst) + C(tau_ref)/kT - loop_free_energy +
        # ln lambda, i.e. exp(-C/kT)/lambda -> w_inst exp(-loop_free_energy); extension
        # partner kT d/dF at fixed torque (d ln lambda / dF = -1/(2F))
        d = """            lw = np.where(Lp > 0, lw, np.log(fr) + _curl_lnw(p))
"""
        src = src.replace(d, d + """        lw = np.where(Lp > 0, lw + n * (_curl_lnw(p) - p.loop_free_energy
                                        + math.log(lam)), lw)
""")
        src = src.replace(b, """             + (LL > 0) * nn * kT * (_curl_dlnw_dF(p) - 0.5 / F)
""" + b)
    exec(compile(src, D.__file__, "exec"), D.__dict__)  # noqa: S102


def use_discrete_barrier(mode: float) -> None:
    """The simulated chain's stretched part with a wall that moves with the torque: at the
    top of the barrier of eq. (W1), cos(theta*) = 2 m - 1 (cos^2(theta*/2) = m), where the
    stretched state's well ends (mode 1: everywhere; mode 0: only where that lies beyond
    the forward hemisphere, m < 1/2, the hemisphere above).  The b = 3 nm slice rebuilt
    (~2 min); Delta(x, m) = -(A/b)[ln Lambda_w(u) - ln Lambda_w(0)], w = wall(m) (the
    untwisted chain is Bouchiat's, without a wall, as in the model), the
    derivatives from the table's differences (so the wall's motion is in them)."""
    from plectoneme.simulation.discrete_table import M_MAX, N_M, N_X, X_MAX, X_MIN
    from plectoneme.simulation.reference import discrete_twisted_ln_lambda
    from plectoneme.units import KB_PN_NM_PER_K

    kT = KB_PN_NM_PER_K * 300.0
    b, Kb = 3.0, 205.0
    A = Kb / kT
    x = np.linspace(X_MIN, X_MAX, N_X)
    m = np.linspace(0.0, M_MAX, N_M)

    def wall(mj: float) -> float:
        c = 2.0 * mj - 1.0 if mode else min(0.0, 2.0 * mj - 1.0)
        return float(np.clip(c, -0.95, 0.5))

    d = np.empty((x.size, m.size))
    for j, mj in enumerate(m):
        ln_lambda = discrete_twisted_ln_lambda(b, Kb, 300.0, wall_cos=wall(mj))[0]
        for i, xi in enumerate(x):
            a = math.exp(xi)
            F = a * kT * kT / Kb
            d[i, j] = -(A / b) * (ln_lambda(F, 2.0 * mj * math.sqrt(a) * kT)
                                  - ln_lambda(F, 0.0))
    fields = W.fields_from_delta(x, m, d)
    np.savez("/tmp/dbarrier_slice.npz", x=x, m=m, **fields)  # type: ignore[arg-type]
    old = W._discrete_table()
    k = old["b_over_A"].size
    table = {**old, "x": x, "m": m,
             **{key: np.stack([v] * k) for key, v in fields.items()}}
    W._discrete_table = lambda: table  # type: ignore[assignment]


def use_geometric_offset(dz: float) -> None:
    """Instead of the neck term (eq. D4): each domain gives back a fixed length dz (nm) of
    extension, with its free energy partner -F dz (a force-independent offset, as the
    simulation's buckled samples show at 2-4 pN; finding 7)."""
    orig_states, orig_solve = D._states, D.solve

    def states(p, lam, *args):  # type: ignore[no-untyped-def]
        n, Lp, lnW, lfree, lo, hi = orig_states(p, lam, *args)
        ln_neck = math.log(p.force / (p.kT * lam)) if p.neck else 0.0
        return n, Lp, lnW - n * ln_neck + n * p.force * dz / p.kT, lfree, lo, hi

    def solve(p, *args, **kw):  # type: ignore[no-untyped-def]
        D.NECK_POWER = p.force * dz / p.kT if p.neck else D.NECK_POWER  # extension dz
        return orig_solve(p, *args, **kw)

    D._states = states  # type: ignore[assignment]
    D.solve = solve  # type: ignore[assignment]


def slit_ratio(b: float):  # type: ignore[no-untyped-def]
    """ln h -> ln R(h): the discrete b-chain's confinement free energy between hard walls over
    the continuum's (scripts/discrete_confinement.py, Kb 205 pN nm^2, 300 K) on 0.15-12 nm,
    a cubic spline in ln h; R = 1 + (R(12) - 1) (12 / h)^(2/3) beyond (the continuum as
    h -> inf), R(0.15) below."""
    import discrete_confinement as Q
    from scipy.interpolate import CubicSpline

    A = Q.KB / Q.KT
    hh = np.geomspace(0.15, 12.0, 16)
    lr = np.log([Q.discrete(float(h), b, A) / Q.continuum(float(h), A) for h in hh])
    spl = CubicSpline(np.log(hh), lr)

    def ln_ratio(g: np.ndarray) -> np.ndarray:
        x = np.log(np.clip(g, hh[0], None))
        far = np.log1p(np.expm1(lr[-1]) * (hh[-1] / np.maximum(g, hh[-1])) ** (2.0 / 3.0))
        return np.where(x > np.log(hh[-1]), far, spl(np.minimum(x, np.log(hh[-1]))))
    return ln_ratio


def use_chord(gamma: float, b: float, slit: bool = False, polygon: bool = False) -> None:
    """The superhelix with the simulated chain's chord hard core (``chord``, finding 26): the
    Odijk gap 2 r - d - gamma b^2 cos^2(alpha) / r, alpha minimised with it; with ``slit``
    the Odijk term also times the discrete chain's slit ratio R(gap) (``slit_ratio``); with
    ``polygon`` the bending and writhe are the inscribed polygon's too: the joints'
    kappa_m kT (1 - cos theta) per b (the simulator's matched stiffness, 1 - cos theta =
    2 r^2 (1 - cos Delta)^2 / b^2, domains.chord_turn) and the writhe times
    domains.polygon_writhe_factor (the model's eqs. P2-P3)."""
    ln_r = slit_ratio(b) if slit else None
    if polygon:
        from plectoneme.loop_weight import matched_kappa

        kT300 = 300.0 * D.KB_PN_NM_PER_K
        kap = matched_kappa(205.0 / kT300, b) * kT300  # pN nm (Kb 205, 300 K: the reference)

    def chord_raw(rr, aa, gg, tt, Kb, conf, *_):  # type: ignore[no-untyped-def]
        # (the model's own b and kappa arguments, eqs. P1-P3, are ignored: this is the
        # experiment on the continuum's superhelix that led to them)
        geff = gg - gamma * b * b * np.cos(aa) ** 2 / rr
        ok = geff > 0.0
        gsafe = np.where(ok, geff, 1.0)
        odijk = conf / gsafe ** (2.0 / 3.0)
        if ln_r is not None:
            odijk = odijk * np.exp(ln_r(gsafe))
        if polygon:
            bend = kap * 2.0 * rr**2 * (1.0 - np.cos(D.chord_turn(rr, aa, b))) ** 2 / b**3
            wr = np.sin(2.0 * aa) / (2.0 * rr) * D.polygon_writhe_factor(rr, aa, b)
        else:
            bend = Kb * np.cos(aa) ** 4 / (2.0 * rr**2)
            wr = np.sin(2.0 * aa) / (2.0 * rr)
        return bend + np.where(ok, odijk, 1e6) - tt * wr

    def chord_alpha(rr, aa, gg, tt, Kb, conf, *_):  # type: ignore[no-untyped-def]
        # the pitch angle minimising the energy with the chord term (whose gap depends
        # on alpha): Newton on d f / d alpha from the quartic's root, so that
        # w = sin(2 alpha) / (4 pi r) stays -(1/2 pi) d f_p / d tau (the envelope)
        h = 1e-5
        for _ in range(4):
            fm, f0, fp = (chord_raw(rr, aa + e, gg, tt, Kb, conf) for e in (-h, 0.0, h))
            den = fm - 2.0 * f0 + fp
            aa = aa - np.where(den > 0, 0.5 * h * (fp - fm) / np.where(den > 0, den, 1.0),
                               0.0)
        return aa

    def chord_energy(rr, aa, gg, tt, Kb, conf, *_):  # type: ignore[no-untyped-def]
        return chord_raw(rr, chord_alpha(rr, aa, gg, tt, Kb, conf), gg, tt, Kb, conf)

    plain = D.superhelix

    def chord_superhelix(tau, Kb, kT, diameter, confinement, *_):  # type: ignore[no-untyped-def]
        f, w, r, al = plain(tau, Kb, kT, diameter, confinement)  # the continuum's, patched
        conf = confinement * kT / (Kb / kT) ** (1.0 / 3.0)
        al = chord_alpha(r, al, 2.0 * r - diameter, np.asarray(tau, float), Kb, conf)
        w = np.sin(2.0 * al) / (4.0 * np.pi * r)
        return f, w * D.polygon_writhe_factor(r, al, b) if polygon else w, r, al

    D._superhelix_energy = chord_energy
    D.superhelix = chord_superhelix
    D._superhelix_nodes.cache_clear()
    D._prepared.cache_clear()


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


DOCS_DATA = Path(__file__).resolve().parents[1] / "docs" / "data"


def fit_power(table: dict) -> dict:
    """(confinement, loop_free_energy, measure power) by the calibration's objective."""
    from scipy.optimize import least_squares

    F, t = float(table["force_pN"][0]), table["turns"]
    z = table["extension_nm"]
    ze = np.maximum(table["extension_sem_nm"], C.FLOORS["extension"])
    q = table["torque_pNnm"]
    qe = np.maximum(table["torque_sem_pNnm"], C.FLOORS["torque"])
    pb = table["p_buckled"]
    pe = np.maximum(np.nan_to_num(table["p_buckled_sem"]), C.FLOORS["p_buckled"])
    model = get_model("domains", neck=False, end_loop="scaling")  # the power measures what the neck term answers
    prm = {"length": float(table["length_nm"][0]), "segment_length": C.SIMULATION_SEGMENT_NM}

    def resid(c: float, lfe: float, power: float) -> np.ndarray:
        D.MEASURE_LAMBDA_POWER = power
        D._prepared.cache_clear()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            k = model.curve(F, t, dict(prm, confinement=c, loop_free_energy=lfe))
        return np.concatenate([(k.extension_nm - z) / ze, (k.torque_pNnm - q) / qe,
                               (k.p_buckled - pb) / pe])

    sol = least_squares(lambda x: resid(*x), x0=[0.57, -5.0, 4.0],
                        bounds=([0.05, -40.0, -4.0], [3.0, 40.0, 14.0]),
                        x_scale=[0.1, 1.0, 1.0], diff_step=1e-3)
    dof = sol.fun.size - 3
    chi2 = float(np.sum(sol.fun**2))
    cov = np.linalg.inv(sol.jac.T @ sol.jac) * max(1.0, chi2 / dof)
    err = np.sqrt(np.diag(cov))
    profile = []
    for power in (2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0):
        s2 = least_squares(lambda x, pw=power: resid(x[0], x[1], pw), x0=[0.57, -5.0],
                           bounds=([0.05, -40.0], [3.0, 40.0]), x_scale=[0.1, 1.0],
                           diff_step=1e-3)
        profile.append((power, float(np.sum(s2.fun**2)), float(s2.x[0]), float(s2.x[1])))
    D.MEASURE_LAMBDA_POWER = float(sol.x[2])
    D._prepared.cache_clear()
    return {"confinement": float(sol.x[0]), "loop_free_energy": float(sol.x[1]),
            "power": float(sol.x[2]), "errors": err.tolist(), "chi2": chi2, "dof": dof,
            "correlation": (cov / np.outer(err, err)).round(2).tolist(), "profile": profile}


#: the model before the neck term, with its own calibration (fourth session of 2026-12-16)
NO_NECK = {"confinement": 0.580, "loop_free_energy": -1.54}


def needed_costs(data: Path, neck: bool = True) -> list[str]:
    """Per condition: the loop_free_energy that puts the model's buckling where the
    simulation's is (the default model, or without the neck term with its own constants)."""
    from scipy.optimize import brentq

    from plectoneme.validation import find_conditions

    model = get_model("domains", neck=neck, end_loop="scaling")
    base = {} if neck else {"confinement": NO_NECK["confinement"]}
    lfe0 = D.SCALING_LOOP_FREE_ENERGY_KT if neck else NO_NECK["loop_free_energy"]
    out = []
    for cond in find_conditions(data):
        tb = float(cond.summary["buckling_turns"])
        grid = np.arange(max(0.0, tb - 2.5), tb + 2.5, 0.02)

        def summ(lfe: float, force: float = cond.force, length: float = cond.length,
                 grid: np.ndarray = grid) -> dict:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                return model.curve(force, grid, {
                    **base, "length": length, "segment_length": C.SIMULATION_SEGMENT_NM,
                    "loop_free_energy": lfe}).transition()

        def gap(x: float, tb: float = tb) -> float:
            return summ(x)["buckling_turns"] - tb

        # bracket by a scan (far from lfe0 the transition leaves the grid: NaN)
        xs = lfe0 + np.arange(-6.0, 6.5, 1.0)
        gs = [gap(x) for x in xs]
        pairs = [(xs[k], xs[k + 1]) for k in range(len(xs) - 1)
                 if np.isfinite(gs[k]) and np.isfinite(gs[k + 1]) and gs[k] * gs[k + 1] <= 0]
        if not pairs:
            out.append(f"  {cond.label}: no loop_free_energy within lfe0 +- 6 kT buckles "
                       f"at {tb:.2f} turns")
            continue
        # the crossing nearest the calibrated value (far below it the transition can
        # turn continuous, with another crossing)
        lfe = brentq(gap, *min(pairs, key=lambda q: abs(q[0] + q[1] - 2 * lfe0)), xtol=1e-3)
        s = summ(lfe)
        out.append(f"  {cond.label}: buckles at {tb:.2f} turns with loop_free_energy "
                   f"{lfe:+.2f} kT ({lfe - lfe0:+.2f} from the calibrated {lfe0:g}); jump there "
                   f"{s['jump_nm']:.1f} nm, overshoot {s['torque_overshoot_pNnm']:.2f} pN nm "
                   f"(simulation {float(cond.summary['jump_nm']):.1f}, "
                   f"{float(cond.summary['torque_overshoot_pNnm']):.2f})")
    return out


def recalibrated_validation(label: str, data: Path,
                            start: tuple[float, float] | None = None) -> None:
    """Recalibrate the two constants on DATA's 2 pN, 750 nm sweep with the model as patched
    in this process, print them under ``label``, then the validation table of every
    condition in DATA with its misses."""
    from plectoneme.validation import count_misses, markdown_table, validate

    table = C.read_table(data / "F2_L750_points.csv")
    r = C.calibrate(table) if start is None else C.calibrate(table, start=start)
    print(f"{label}: confinement {r['confinement']:.4f}, loop_free_energy "
          f"{r['loop_free_energy_kT']:.3f} kT, chi2/dof {r['chi2_dof']:.2f}")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = validate(data, domains_params={"confinement": r["confinement"],
                                             "loop_free_energy": r["loop_free_energy_kT"]},
                       models=[("domains", "domains", {})])
    print(markdown_table(res))
    print(f"Misses of domains outside the calibration condition: {count_misses(res)}")


def main(argv: list[str]) -> int:
    if argv and argv[0] == "needed":
        rest = [a for a in argv[1:] if a != "--no-neck"]
        if "--instanton" in rest:  # the curls' computed weight (finding 17)
            k = rest.index("--instanton")
            use_instanton(float(rest[k + 1]))
            D._prepared.cache_clear()
            del rest[k:k + 2]
        print("\n".join(needed_costs(Path(rest[0]) if rest else DOCS_DATA,
                                     neck="--no-neck" not in argv)))
        return 0
    if argv and argv[0] == "fitp":
        from plectoneme.validation import count_misses, markdown_table, validate

        data = Path(argv[1]) if len(argv) > 1 else DOCS_DATA
        r = fit_power(C.read_table(data / "F2_L750_points.csv"))
        e = r["errors"]
        print(f"fitp: confinement {r['confinement']:.4f} +- {e[0]:.4f}, loop_free_energy "
              f"{r['loop_free_energy']:.3f} +- {e[1]:.3f} kT, power {r['power']:.3f} +- "
              f"{e[2]:.3f}, chi2/dof {r['chi2'] / r['dof']:.3f} ({r['dof']} dof); "
              f"correlations {r['correlation']}")
        for power, chi2, c, lfe in r["profile"]:
            print(f"  power {power:g}: chi2 {chi2:.1f} (confinement {c:.4f}, "
                  f"loop_free_energy {lfe:.3f} kT)")
        res = validate(data, domains_params={"confinement": r["confinement"],
                                             "loop_free_energy": r["loop_free_energy"]},
                       models=[("domains", "domains", {"neck": False})])
        print(markdown_table(res))
        print(f"Misses of domains outside the calibration condition: {count_misses(res)}")
        return 0
    if argv and argv[0] == "curlshare" and len(argv) in (2, 3):
        D.CURL_SHARE = float(argv[1])
        D._prepared.cache_clear()
        recalibrated_validation(f"curlshare {argv[1]}",
                                Path(argv[2]) if len(argv) > 2 else DOCS_DATA)
        return 0
    if argv and argv[0] == "fshift" and len(argv) in (2, 3):
        # the superhelix's free energy per length lowered by a constant DELTA_PN (pN) at
        # every torque (its writhe, -(1/2pi) df_p/dtau, unchanged): a test of a term that
        # favours the superhelix by the same amount per length at every force (the slow
        # radial mode's -0.04 pN of finding 19), recalibrated, with the validation table
        delta = float(argv[1])
        plain = D.superhelix

        def shifted(tau, Kb, kT, diameter, confinement, *rest):  # type: ignore[no-untyped-def]
            f, w, r, al = plain(tau, Kb, kT, diameter, confinement, *rest)
            return f - delta, w, r, al

        D.superhelix = shifted
        D._superhelix_nodes.cache_clear()
        D._prepared.cache_clear()
        recalibrated_validation(f"fshift {argv[1]}",
                                Path(argv[2]) if len(argv) > 2 else DOCS_DATA)
        return 0
    if argv and argv[0] == "chord" and len([a for a in argv if a[:2] != "--"]) in (2, 3, 4):
        slit, polygon = "--slit" in argv, "--polygon" in argv
        argv = [a for a in argv if a not in ("--slit", "--polygon")]
        gamma = float(argv[1])
        b = float(argv[2]) if len(argv) > 2 else C.SIMULATION_SEGMENT_NM
        use_chord(gamma, b, slit, polygon)
        # the default start (lfe -5 kT) has domains so cheap that the chord's dearer
        # superhelix leaves points without a solution there: start near the default's
        recalibrated_validation(
            f"chord {gamma:g} (b = {b:g} nm{', discrete slit law' if slit else ''}"
            f"{', polygon bending and writhe' if polygon else ''})",
            Path(argv[3]) if len(argv) > 3 else DOCS_DATA, start=(0.53, 0.4))
        return 0
    if argv and argv[0] == "family" and len(argv) == 3:
        for r in coyne_family(float(argv[1]), float(argv[2])):
            print(f"m' = {r['m']:.3f}: eps {r['eps_kT']:.2f} kT, writhe {r['writhe']:.3f}, "
                  f"deficit {r['deficit_nm']:.1f} nm ({r['nm_per_turn']:.1f} nm/turn), "
                  f"largest tangent angle {r['theta_max_deg']:.0f} deg")
        return 0
    # one experiment or several in a row (e.g. ``wall 100 lnlp 2 10``): each takes its
    # numbers up to the next experiment's name
    known = ("wall", "lnlp", "lnlpl", "discrete", "floor", "measure", "dwall", "geo",
             "dbarrier", "curls", "dgauge", "instanton", "install", "noneck")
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
        elif name == "measure":
            D.MEASURE_LAMBDA_POWER = args[0]
        elif name == "dwall":
            use_discrete_wall(args[0])
        elif name == "dgauge":
            use_discrete_gauge(args[0])
        elif name == "dbarrier":
            use_discrete_barrier(args[0])
        elif name == "curls":
            use_curls(args[0])
        elif name == "instanton":
            use_instanton(args[0])
        elif name == "install":
            use_instanton(args[0], every_domain=True)
        elif name == "noneck":  # every domain without the neck term of eq. (D4)
            D.Domains.__init__.__defaults__ = ("exact", "fluctuating", not args[0])
        elif name == "geo":
            use_geometric_offset(args[0])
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
