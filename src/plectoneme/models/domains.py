"""``domains``: fixed-linking-number statistical mechanics of a stretched part and n plectonemes.

The molecule (contour L, force F, added linking number dLk) is a stretched, fluctuating part
and n >= 0 plectoneme domains of total helix length Lp; every domain ends in one end loop.
The linking number is shared between the twist (uniform along the whole molecule: the
twist degrees of freedom are Gaussian and integrate out to (2 pi^2 Kt / L) Tw^2, as in the
simulation), the thermal writhe of the stretched part, the writhe of the superhelices and
the writhe of the end loops.  Everything is computed in the fixed-torque representation of
one *state* (n, Lp), whose free energy is linear in n and Lp,

    F_tau(tau | n, Lp) = A(tau) + Lp B(tau) + n C(tau),                                (D1)

and brought back to fixed dLk state by state by the Legendre transform with its Gaussian
(steepest-descent) correction, exact for Gaussian linking-number statistics:

    G(dLk | n, Lp) = F_tau(tau*) + 2 pi tau* dLk + (kT / 2) ln(dLk'(tau*)),            (D2)
    dLk(tau) = -(1 / 2 pi) dF_tau / dtau  (tau* solves dLk(tau*) = dLk).

Then Z(dLk) = sum_n int dLp W_n(Lp) exp(-G / kT) (D3), with the positional and length
entropies of the domains in W_n, and every mean value is a weighted average over states.

Ingredients (docs/models.md, section "domains", has sources and equation numbers):

* A: twist -L tau^2 / (2 Kt); stretched part L f_s(tau) with f_s the worm-like chain free
  energy per length (Bouchiat et al. 1999 interpolation, relative to the free chain) plus
  the Moroz-Nelson twist-bend term (kT/Kb)[S(tau) - S(0)], S = sqrt(Kb F - tau^2/4 - kT^2/32)
  (Moroz & Nelson 1997; Purohit 2008 eqs. 26-27) or, by default (stretched="exact"), the
  numerical ground state of the twisted chain (eq. W1, ``twisted_wlc``), for the continuum
  (segment_length 0, DNA) or for the simulator's discrete chain of segment b
  (segment_length b: its exact transfer matrix, ``simulation.discrete_table``); clamped
  ends -(kT/2) ln(S^2 / S(0)^2).
* B = f_p(tau) - f_s(tau): superhelix free energy per length, minimised over radius r and
  pitch angle alpha: Kb cos^4(alpha) / (2 r^2) + c kT / (A^(1/3) (2 r - d)^(2/3))
  - tau sin(2 alpha) / (2 r) (bending, entropic confinement of each strand by its partner
  at hard-core diameter d, writhe sin(2 alpha) / (4 pi r) per length: Purohit eqs. 14-15).
* C: one end loop, the Coyne localizing solution of Section 3 at the torque tau:
  eps0 = 8 sqrt(Kb F) [sqrt(1 - m^2) - m arccos m], m = tau / (2 sqrt(Kb F)); writhe
  (2/pi) arccos m; extension deficit 4 lambda sqrt(1 - m^2).  By default (end_loop
  "instanton", eq. D7) the loop weighs its Gaussian weight on the chain about that
  solution, w = exp(Q(F, m) - eps0/kT) per nm (``plectoneme.loop_weight``'s table), a curl
  being the discrete state of weight Lfree w / 2 (eq. D7': at fixed dLk the curl is a
  saddle, whose state is half its Gaussian) and a domain Lfree w times exp(-loop_free_energy)
  (the junction to the superhelix) per Lp / lambda.  With end_loop "scaling" (the default
  until the fourth session of 2026-12-24): the loop length 2 s1 (eq. 18 cut) taken out of
  the fluctuating part (the Section-4 three-region correction, eqs. 33-34), a measure
  1/lambda per position, plus the effective loop free energy ``loop_free_energy`` (kT).
* W_n = (Lfree^n / n!) (Lp^(n-1) / (n-1)!) / lambda^(2n): domain positions on the free
  length Lfree = L - Lp - (n + 1) l_x of the stretched part (surface and bead walls exclude
  half a loop each) and the division of Lp among n domains (Emanuel, Lanzani & Schiessel
  2013; Segers et al. 2024); a domain with no helix is a curl (Marko & Neukirch 2012).
* the neck of each domain (eq. D4, option ``neck``, on with end_loop "scaling" and off
  with "instanton" by default, as each was calibrated): the two strands meet at
  the base of the superhelix, a contact whose weight is its area times F / (2 pi kT lambda
  h(m)) (the legs' relative thermal displacement has variance (kT lambda / F) h(m) in each
  of the two directions across the domain): free energy -kT ln(F l0^2 / (kT lambda)),
  l0 = 1 nm, and extension +(3/2) kT / F per domain; the area and h are part of
  ``loop_free_energy``.

Units: nm, pN, pN nm, K; tau in pN nm; linking numbers in turns.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import Any

import numpy as np

from ..curves import HatCurve, slope_and_plateau
from ..errors import ParameterError
from ..interp import CubicHermite
from ..loop_weight import loop_prefactor, matched_kappa
from ..params import as_turns, check_positive, check_temperature
from ..twisted_wlc import check_segment_length, max_torque, stretch_range, twist_part
from ..units import KB_PN_NM_PER_K
from .base import COMMON, Model, ParamSpec, register

TWO_PI = 2.0 * math.pi

#: Bouchiat, Wang, Allemand, Strick, Block & Croquette, Biophys. J. 76, 409 (1999), eq. 3:
#: F A / kT = 1/(4 (1 - z)^2) - 1/4 + z + sum_{i=2}^{7} a_i z^i
BOUCHIAT_A = (-0.5164228, -2.737418, 16.07497, -38.87607, 39.49944, -14.17718)

#: a point whose domains sit beyond the loop cut's range (m > LOOP_CUT_M[-1]) with more
#: than this weight gets a warning (scripts/domains_fuzz.py: the erratic 10-pN curves)
P_LOOP_BEYOND_WARN = 0.1

#: s1 / lambda of the Coyne solution (z2 = z3 = 1, z1 = 2 m^2 - 1) cut at the local minimum
#: of X^2 + Z^2 (Purohit eq. 18), from plectoneme.cut_point (checked in tests/test_domains.py).
#: Beyond m = 0.56 there is no such minimum; loop_cut continues the fit linearly (C1) from there.
LOOP_CUT_M = np.array([0.0, 0.02, 0.04, 0.06, 0.08, 0.10, 0.12, 0.14, 0.16, 0.18, 0.20, 0.22,
                       0.24, 0.26, 0.28, 0.30, 0.32, 0.34, 0.36, 0.38, 0.40, 0.42, 0.44, 0.46,
                       0.48, 0.50, 0.52, 0.54, 0.56])
LOOP_CUT_S1 = np.array([1.91501, 1.91478, 1.91409, 1.91293, 1.91131, 1.90921, 1.90664, 1.90357,
                        1.89999, 1.89590, 1.89128, 1.88609, 1.88031, 1.87392, 1.86687, 1.85911,
                        1.85059, 1.84124, 1.83096, 1.81965, 1.80717, 1.79332, 1.77789, 1.76053,
                        1.74080, 1.71803, 1.69117, 1.65841, 1.61606])

#: calibrated effective constants of end_loop "scaling" (docs/models.md, "domains:
#: calibration"); the default end loop, "instanton", has its own (INSTANTON_CONSTANTS)
#: (0.562, -4.50 kT before the ninth session of 2026-12-24, with the continuum's superhelix
#: for the simulated chain too)
SCALING_CONFINEMENT = 0.541
SCALING_LOOP_FREE_ENERGY_KT = -4.54

#: the twist part of the stretched chain: the numerical ground state of
#: ``plectoneme.twisted_wlc`` (eq. W1, default) or the Moroz-Nelson expansion
STRETCHED = ("exact", "moroz-nelson")

#: largest torque of the tables, as a fraction of the Moroz-Nelson limit 2 S(0)
TAU_MAX_FRACTION = 0.95
#: torque step of the tables (in kT, i.e. pN nm / kT): the nodes are k TAU_STEP_KT kT up to
#: the largest one at or below the stretched state's limit, the same nodes at every force
#: and modulus.  Before the second session of 2026-12-18 they were N_TAU = 180 nodes spread
#: over [0, tau_max(F, Kb)], so they moved with F and Kb, and the piecewise-linear Lk's
#: interpolation error (~0.007 pN nm in F_tau) moved with them, by a whole cell per 1% of
#: force: its force derivative put up to 1 nm into ext - (-dG/dF), and a fit's finite
#: differences in Kb saw it too.  0.036 kT is the old step at 2 pN (0.149 pN nm).
TAU_STEP_KT = 0.036
#: relative force step of the tables' force derivatives at fixed torque (_prepared;
#: central; the results agree to 0.01 nm between 1e-3 and 0.04).  chi = dLk/dtau holds the
#: stretched table's second derivative in m: with the table's cubic Hermite in m it was
#: piecewise linear and d chi/dF jumped at every m node (+-2 nm in the straight state's
#: (D2b) term near buckling at 1 pN, growing as the torque step shrank); the clamped cubic
#: spline in m (twisted_wlc._twist_from, C2) removed that
FORCE_EPS = 0.01
#: every state's weight is faded to zero over the last EDGE_STEPS torque steps of its range
#: [0, tau_edge], tau_edge = (the stretched state's limit, continuous in F and Kb) - one
#: torque step (so below the last node at any parameters): a window ln s = -x^2 / (1 - x),
#: x = (tau* - tau_edge) / w + 1 in (0, 1), w = EDGE_STEPS TAU_STEP_KT kT (0.3 pN nm at
#: 300 K), on the weights only (eq. D2c, docs/models.md).  Cut off at the last node, a
#: state's weight fell from its value to zero when the node count changed with a
#: parameter: at 0.5 pN, 4.25 turns, Kt = 536.63 -> 536.64 pN nm^2 the straight state (P =
#: 0.0011) dropped out, the extension jumped by 0.11 nm and a fit stopped there with a
#: 0.0006 pN nm^2 "error" on Kt.  (A fade over the last 10% of the range, with its
#: derivatives in the states' extensions, moved the thick superhelix's curves (d = 8 nm,
#: 2 pN, whose plateau torque is near the limit) by up to 8 nm: a regulator that large is
#: not a regulator.)
EDGE_STEPS = 2.0
N_LP = 40
MAX_DOMAINS = 12
#: states whose probability stays below this at every point are dropped after Z is summed
PRUNE = 1e-15
#: solve() takes the states of n <= PRUNE_FIRST_N domains first, then further n only while
#: their weight can exceed PRUNE
PRUNE_FIRST_N = 3
#: the model's range: the stretched chain left between the domains and the ends (Lfree of
#: W_n, P-weighted) must be at least this many lambda = sqrt(Kb/F); below it the domains'
#: end zones overlap and the positional measure's extension term (kT n (n+1) 1.9 lambda /
#: (F Lfree)) diverges: short molecules at low force, or a molecule that is nearly all
#: plectoneme.  Such points are reported as no-solution (docs/models.md, "Range").
MIN_FREE_LAMBDAS = 3.0
#: a point whose states with MAX_DOMAINS domains weigh more than this is out of range (the
#: cap on n would bind: very long molecules far past buckling)
MAX_DOMAINS_WEIGHT = 0.01
#: the end of the stretched state's torque range (eq. D2c): a point whose states inside the
#: fade weigh more than P_EDGE_WARN gets a warning (its result depends on where the range is
#: cut: 0.2-3 nm at p_edge 1-3%, d = 8 nm, 2 pN), more than P_EDGE_MAX is out of range
#: (most of what it reports would be the regulator's)
P_EDGE_WARN = 1e-3
P_EDGE_MAX = 0.1
#: eq. (D2d): a point whose states' linking number at fixed torque is skewed by more than
#: this (P-weighted |kappa_3| / var^(3/2)) is out of range: the Gaussian (steepest-descent)
#: step of eq. (D2) from fixed torque to fixed dLk does not hold there.  In range it is
#: <= 0.09 at 0.5-5 pN for DNA (d = 4 nm) and 0.17 for d = 8 nm at 2 pN; it reaches 1.5-8
#: where the stretched state nears its torque limit before buckling (10 pN with a thick
#: superhelix, the coarse discrete chain near its collapse), whose points had risen by up
#: to 45 nm with no warning (scripts/domains_fuzz.py; docs/models.md, "Range")
LK_SKEW_MAX = 0.25
#: eq. (D2e): a point whose stretched part's extension susceptibility d zeta/dF (at fixed
#: torque, P-weighted over the states) exceeds this many times its zero-torque value, or is
#: negative, is out of range: the stretched state's tangents are leaving the forward well
#: of eq. (W1') for the equator's (its collapse, beyond which it is not a stretched chain).
#: In range the ratio is <= 2.6 at 0.5-5 pN for DNA (d = 4 nm, the simulated chain), 3.3 at
#: 8 pN (continuum), 5.3 for d = 8 nm at 2 pN; where the straight state collapses before
#: buckling (10 pN, thick superhelix) it jumps from ~2 to 75-1900 within one turn, and a
#: thick superhelix at the stretched state's limit (d = 10 nm, 2 pN, continuum) reaches 35
SUSCEPTIBILITY_RATIO_MAX = 25.0
#: the model's range in force and length (docs/models.md, "Range"): Kb F / kT^2 >= MIN_STRETCH
#: (F >= 0.21 pN at Kb = 205 pN nm^2, 300 K; below it mean extensions rise with turns) and
#: L >= MIN_LENGTH_LAMBDAS lambda (two walls' excluded zones 2 x 3.83 lambda plus 4 lambda)
MIN_STRETCH = 2.5
#: above it the model's end loop is outside its table (docs/models.md, "Range"; tested to
#: give monotonic hat curves up to 15 pN, validated against the simulation at 1-4 pN)
MAX_FORCE_PN = 10.0
MIN_LENGTH_LAMBDAS = 12.0
#: smallest hard-core diameter (nm): the superhelix needs a hard core (phantom strands have
#: no plectoneme); bare DNA is 2 nm, effective diameters 2.5-20 nm with salt
MIN_DIAMETER_NM = 1.0
#: W_n's measure is lambda^(-MEASURE_LAMBDA_POWER n) (one lambda per position and one per
#: length: 2); its force dependence gives each domain the extension kT (power / 2) / F.
#: Only scripts/domains_experiments.py ("measure") changes it.
MEASURE_LAMBDA_POWER = 2.0
#: eq. (D4), the neck of a domain: the two strands meet at the base of the superhelix, a
#: contact of two points of the stretched legs in the two directions across the domain,
#: whose relative thermal displacement has variance (kT lambda / F) h(m) in each (the legs'
#: fluctuations at fixed m scale with lambda), so the contact's weight is its area times
#: the density at contact, F / (2 pi kT lambda h(m)): per domain the factor
#: F l0^2 / (kT lambda) = a^(3/2) (l0 / A)^2 (a = Kb F / kT^2, A = Kb / kT, l0 = 1 nm: the
#: contact's area in nm^2 and 2 pi h, taken constant, are part of loop_free_energy), free
#: energy -kT ln(F l0^2 / (kT lambda)), extension NECK_POWER kT / F with NECK_POWER = 3/2,
#: the power of F in the factor.
NECK_POWER = 1.5
#: model options: with the neck (default) or without it (the fourth session's model; its
#: own calibration was confinement 0.580, loop_free_energy -1.54 kT)
NECKS = (True, False)

#: the end loop's weight (eq. D7): "scaling", the Coyne loop's Boltzmann factor with the
#: scaling measure lambda^-1 per position and the Section-4 term -l1 (F + f_s); "instanton",
#: the discrete chain's Gaussian weight about the Coyne loop at the state's torque
#: (plectoneme.loop_weight; curls as a discrete state, loop_free_energy on domains only)
END_LOOPS = ("scaling", "instanton")
#: the constants of end_loop "instanton" (with neck False, and with neck True), calibrated
#: once on the simulation at 2 pN, 750 nm like the defaults (docs/models.md, "The end loop
#: from the chain"); they are that option's defaults
#: (0.571, +0.44 kT and 0.554, -2.47 kT before the ninth session of 2026-12-24, when the
#: calibration's model of the simulated chain had the continuum's superhelix, not eqs. P1-P3)
INSTANTON_CONSTANTS = {False: {"confinement": 0.550, "loop_free_energy": 0.40},
                       True: {"confinement": 0.533, "loop_free_energy": -2.52}}
#: the superhelix of the simulated chain (segment_length b > 0): "polygon", two b-polygons
#: with the chords' sag in the hard core, the joints' bending and the polygons' writhe (eqs.
#: P1-P3, the default since the ninth session of 2026-12-24, finding 26); "continuum", the
#: continuum's superhelix with the discrete chain's stretched part only (the model before
#: it).  At segment_length 0 (DNA) the two are the same.
SUPERHELICES = ("polygon", "continuum")
#: the constants of superhelix "continuum", its own calibration (the defaults until the
#: ninth session of 2026-12-24), by (end_loop, neck)
CONTINUUM_SUPERHELIX_CONSTANTS = {
    ("instanton", False): {"confinement": 0.571, "loop_free_energy": 0.44},
    ("instanton", True): {"confinement": 0.554, "loop_free_energy": -2.47},
    ("scaling", True): {"confinement": 0.562, "loop_free_energy": -4.50}}
#: eq. (D7'): the share of the Coyne loop's Gaussian weight (plectoneme.loop_weight, taken
#: with the modulus of its one negative mode) that is the curl's own state: 1/2, the
#: steepest-descent weight of a saddle of index one (Langer, Ann. Phys. 41, 108 (1967);
#: Callan & Coleman, Phys. Rev. D 16, 1762 (1977)).  At fixed dLk the curl is the top of the
#: path from the straight chain to a domain (the Coyne family, finding 5; the twist's
#: restoring term is 15 times too weak to make it a well at 750 nm), and the path through
#: it along the unstable mode comes from the straight chain's side only: the other side is
#: the domains' Lp integral, which starts at the curl.  A number of the derivation, not a
#: constant: not calibrated (docs/domains-history.md, finding 22; 1 until the sixth session
#: of 2026-12-24)
CURL_SHARE = 0.5
#: the default model's constants (end_loop "instanton" without the neck, from the fourth
#: session of 2026-12-24 on; "scaling" with the neck, SCALING_*, before it)
DEFAULT_CONFINEMENT = INSTANTON_CONSTANTS[False]["confinement"]
DEFAULT_LOOP_FREE_ENERGY_KT = INSTANTON_CONSTANTS[False]["loop_free_energy"]


# ----------------------------------------------------------------------------------------
# stretched part
# ----------------------------------------------------------------------------------------


def _bouchiat_force(z: float | np.ndarray) -> float | np.ndarray:
    """F A / kT as a function of the relative extension z (Bouchiat et al. 1999, eq. 3)."""
    s = 0.25 / (1.0 - z) ** 2 - 0.25 + z
    for i, a in enumerate(BOUCHIAT_A):
        s = s + a * z ** (i + 2)
    return s


def _bouchiat_force_integral(z: float) -> float:
    """int_0^z (F A / kT) dz'."""
    s = 0.25 * (1.0 / (1.0 - z) - 1.0) - 0.25 * z + 0.5 * z * z
    for i, a in enumerate(BOUCHIAT_A):
        s += a * z ** (i + 3) / (i + 3)
    return s


def wlc_extension(force: float, persistence_nm: float, kT: float) -> tuple[float, float]:
    """Relative extension z of the worm-like chain and dz/dF (1/pN), Bouchiat eq. 3 inverted."""
    f = force * persistence_nm / kT
    # bisection (the interpolation is increasing on [0, 1)) to 3e-8, then Newton steps with
    # the exact derivative to double precision (60 halvings before: the same root, 3x the
    # time, which three of these per parameter set made count in fits)
    lo, hi = 0.0, 1.0 - 1e-12
    for _ in range(25):
        mid = 0.5 * (lo + hi)
        if _bouchiat_force(mid) < f:
            lo = mid
        else:
            hi = mid
    z = 0.5 * (lo + hi)
    for _ in range(3):
        z = min(max(z - (float(_bouchiat_force(z)) - f) / _bouchiat_dforce(z), lo), hi)
    return z, persistence_nm / (kT * _bouchiat_dforce(z))


def _bouchiat_dforce(z: float) -> float:
    """d(F A / kT)/dz of Bouchiat's interpolation."""
    s = 0.5 / (1.0 - z) ** 3 + 1.0
    for i, a in enumerate(BOUCHIAT_A):
        s += (i + 2) * a * z ** (i + 1)
    return s


def wlc_free_energy(force: float, persistence_nm: float, kT: float) -> float:
    """g(F) = -int_0^F z dF' (pN), free energy per length relative to the free chain.

    By parts: g = -F z + (kT / A) int_0^z (F A / kT) dz' with Bouchiat's interpolation.
    """
    z, _ = wlc_extension(force, persistence_nm, kT)
    return -force * z + kT / persistence_nm * _bouchiat_force_integral(z)


# ----------------------------------------------------------------------------------------
# plectoneme (superhelix) free energy per length
# ----------------------------------------------------------------------------------------


#: torque step (in kT, i.e. pN nm / kT) of the nodes at which the superhelix is minimised
#: (cubic Hermite in between; interpolation error < 7e-5 pN at 2 pN, 750 nm).  The nodes
#: are multiples of this step, the same at every force: with N nodes spread over
#: [0, tau_max(F)] (40 before the second session of 2026-12-18) they moved with the force,
#: and the interpolation error's force derivative put up to 0.4 nm into ext - (-dG/dF)
SUPERHELIX_STEP_KT = 0.1
#: Newton steps on the superhelix's gap after the grid's parabolic estimate (converged to
#: 3e-15 pN from 6 steps already after 2; 3 for margin)
NEWTON_SUPERHELIX = 3
#: gaps 2 r - d of the superhelix's grid search, 2e-3 to 80 nm, log-spaced: the grid only
#: brackets the minimum for the Newton steps (45, 30 and 90 nodes give the same f_p to
#: 6e-10 pN against a 2e5-point search, c = 0.01-5, tau = 0.5-60 pN nm; 90 before)
N_GAP = 45


#: eq. (P1): the simulated chain's chords sag toward the partner strand, so that two
#: interwound b-polygons with their vertices at radius r come as close as
#: 2 r - CHORD_GAMMA b^2 cos^2(alpha) / r (the segment-segment distance of the simulator's
#: hard core).  A number of the geometry, not a constant: the exact closest approach of the
#: polygons averaged over the registry of the two strands' vertices (the strands slide: it
#: costs ~0.01 kT per correlation length), 0.232-0.235 over the superhelices of 0.4-5 pN at
#: b = 3 nm (scripts/chord_hard_core.py, tests/test_chord_hard_core.py; docs/domains-history.md,
#: finding 26)
CHORD_GAMMA = 0.233


def superhelix_spline(tau_max: float, Kb: float, kT: float, d: float, c: float,
                      b: float = 0.0):  # type: ignore[no-untyped-def]
    """Cubic Hermite interpolant of f_p(tau) on [0, >= tau_max] with slope -2 pi w_p (exact
    envelope derivative), plus linear interpolants of the radius and the pitch angle; the
    nodes are k SUPERHELIX_STEP_KT kT, k = 0..ceil(tau_max / step), independent of F
    (b: the strands' segment length, superhelix())."""
    step = SUPERHELIX_STEP_KT * kT
    return _superhelix_nodes(max(math.ceil(tau_max / step), 3) + 1, step, Kb, kT, d, c, b)


@lru_cache(maxsize=256)
def _superhelix_nodes(count: int, step: float, Kb: float, kT: float, d: float, c: float,
                      b: float = 0.0):  # type: ignore[no-untyped-def]
    nodes = step * np.arange(count)
    f, w, r, al = superhelix(nodes, Kb, kT, d, c, b)
    return CubicHermite(nodes, f, -TWO_PI * w), nodes, r, al


def _best_alpha(rr: np.ndarray, tt: np.ndarray, Kb: float) -> np.ndarray:
    """The pitch angle minimising the superhelix free energy at radius rr and torque tt.

    h'(alpha) = -2 Kb cos^3 sin / r^2 - tau cos(2 alpha) / r = 0; with t = tan(alpha) this is
    the quartic t^4 - k t - 1 = 0, k = 2 Kb / (tau r), whose one positive root lies above 1
    (alpha > 45 degrees). Newton from t0 = (k + 1)^(1/3) (f(t0) = t0 - 1 >= 0, f convex)
    descends monotonically onto it; 4 steps reach double precision for k in [1e-6, 1e22]
    (12 before the second session of 2026-12-18); 6 taken.
    """
    k = 2.0 * Kb / np.maximum(tt * rr, 1e-20)  # tau = 0: alpha = pi/2 to 3e-8
    t = np.cbrt(k + 1.0)
    for _ in range(6):
        t = t - (t**4 - k * t - 1.0) / (4.0 * t**3 - k)
    return np.arctan(t)


def chord_turn(rr: np.ndarray, aa: np.ndarray, b: float) -> np.ndarray:
    """The helix angle Delta that a chord of length b spans on the helix of radius rr and
    pitch angle aa: 2 r^2 (1 - cos Delta) + r^2 tan^2(alpha) Delta^2 = b^2 (Newton from the
    arc's b cos(alpha) / r, below the root; 6 steps, converged to 1e-15 at b cos / r < 1.5)."""
    t2 = np.tan(aa) ** 2
    x = b * np.cos(aa) / rr
    for _ in range(6):
        g = 2.0 * rr**2 * (1.0 - np.cos(x)) + rr**2 * t2 * x * x - b * b
        x = x - g / (2.0 * rr**2 * (np.sin(x) + t2 * x))
    return x


def polygon_writhe_factor(rr: np.ndarray, aa: np.ndarray, b: float) -> np.ndarray:
    """Eq. (P3): the writhe per length of two interwound b-polygons with their vertices on
    the helices, over the continuum's sin(2 alpha) / (4 pi r): 1 + (b kappa)^2 / 6, kappa =
    cos^2(alpha) / r the helix's curvature (the polygons' Gauss sum, scripts/chord_hard_core.py
    --writhe: 1.0077, 1.0134, 1.0020 at the superhelices of 2, 4, 0.4 pN and b = 3 nm,
    against 1.0078, 1.0135, 1.0020)."""
    return 1.0 + (b * np.cos(aa) ** 2 / rr) ** 2 / 6.0


def _superhelix_energy(rr: np.ndarray, aa: np.ndarray, gg: np.ndarray, tt: np.ndarray,
                       Kb: float, conf: float, b: float = 0.0,
                       kappa: float = 0.0) -> np.ndarray:
    """f(r, alpha) of superhelix() at gap gg = 2 r - d (conf = c kT / A^(1/3), pN nm^(2/3));
    with b > 0 the b-polygon's (eqs. P1-P3; kappa the joints' stiffness, pN nm)."""
    if b == 0.0:
        return (Kb * np.cos(aa) ** 4 / (2.0 * rr**2) + conf / gg ** (2.0 / 3.0)
                - tt * np.sin(2.0 * aa) / (2.0 * rr))
    geff = gg - CHORD_GAMMA * b * b * np.cos(aa) ** 2 / rr          # eq. (P1)
    ok = geff > 0.0
    odijk = np.where(ok, conf / np.where(ok, geff, 1.0) ** (2.0 / 3.0), 1e6)
    bend = kappa * 2.0 * rr**2 * (1.0 - np.cos(chord_turn(rr, aa, b))) ** 2 / b**3  # (P2)
    return (bend + odijk
            - tt * np.sin(2.0 * aa) / (2.0 * rr) * polygon_writhe_factor(rr, aa, b))  # (P3)


def _alpha(rr: np.ndarray, gg: np.ndarray, tt: np.ndarray, Kb: float, conf: float,
           b: float, kappa: float) -> np.ndarray:
    """The minimising pitch angle: the quartic's root (_best_alpha) for the continuum; for
    the b-polygon (whose gap and writhe depend on alpha too) 4 Newton steps on d f / d alpha
    from it by central differences (step 1e-5 rad), so that w = -(1/2 pi) d f_p / d tau
    stays the envelope's."""
    aa = _best_alpha(rr, tt, Kb)
    if b == 0.0:
        return aa
    h = 1e-5
    for _ in range(4):
        fm, f0, fp = (_superhelix_energy(rr, aa + e, gg, tt, Kb, conf, b, kappa)
                      for e in (-h, 0.0, h))
        den = fm - 2.0 * f0 + fp
        aa = aa - np.where(den > 0, 0.5 * h * (fp - fm) / np.where(den > 0, den, 1.0), 0.0)
    return aa


def _joint_stiffness(Kb: float, kT: float, b: float) -> float:
    """The simulator's joint stiffness kappa (pN nm) for segment b: the matched form, whose
    persistence length is Kb / kT (simulation.model, BENDING_FORMS); 0 for the continuum."""
    if b == 0.0:
        return 0.0
    return matched_kappa(Kb / kT, b) * kT


def superhelix(tau: np.ndarray, Kb: float, kT: float, diameter: float,
               confinement: float, segment_length: float = 0.0
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Minimised superhelix free energy per length f_p (pN) at torque tau (pN nm), vectorised.

    f(r, alpha) = Kb cos^4(alpha)/(2 r^2) + c kT / (A^(1/3) (2r - d)^(2/3)) - tau sin(2 alpha)/(2 r),
    A = Kb / kT; the writhe per length of the two interwound strands is sin(2 alpha)/(4 pi r)
    turns/nm (Purohit eqs. 14-15: Wr = 2 m sin(alpha), length 4 pi m r sec(alpha)), alpha the
    angle between the strand and the plane normal to the superhelix axis, r the radius.
    With segment_length b > 0, the simulated chain's superhelix, two b-polygons with their
    vertices on the helices (eqs. P1-P3, docs/models.md): the Odijk gap less the chords' sag
    CHORD_GAMMA b^2 cos^2(alpha) / r, the joints' bending kappa (1 - cos theta) / b with the
    simulator's matched kappa, and the polygons' writhe, polygon_writhe_factor times the
    continuum's.  Returns (f_p, w_p = -(1/2pi) df_p/dtau, r* (of the vertices), alpha*).
    """
    tau = np.asarray(tau, float)
    b = float(segment_length)
    A = Kb / kT
    conf = confinement * kT / A ** (1.0 / 3.0)
    kappa = _joint_stiffness(Kb, kT, b)
    gap = np.geomspace(2e-3, 80.0, N_GAP)  # 2 r - d, nm
    r = (gap + diameter)[None, :] / 2.0
    t = tau[:, None]

    al = _alpha(r, gap[None, :], t, Kb, conf, b, kappa)
    f = _superhelix_energy(r, al, gap[None, :], t, Kb, conf, b, kappa)
    k_min = np.argmin(f, axis=1)
    k = np.clip(k_min, 1, gap.size - 2)
    # parabolic refinement in ln(gap)
    x = np.log(gap)
    i = np.arange(tau.size)
    f0, f1, f2 = f[i, k - 1], f[i, k], f[i, k + 1]
    den = f0 - 2 * f1 + f2
    dx = x[1] - x[0]
    shift = np.where(den > 0, 0.5 * (f0 - f2) / np.where(den > 0, den, 1.0), 0.0)
    xs = x[k] + np.clip(shift, -1.0, 1.0) * dx
    # then Newton steps on d f / d ln(gap) from central differences of step h (the same h
    # at every tau, so the minimum found is a smooth function of tau; the grid's one
    # parabolic step left a non-smooth error of ~1e-4 pN in f_p, which the Gaussian term's
    # derivatives in tau turned into +-1 nm of noise in the state extensions)
    h = 1e-3
    for _ in range(NEWTON_SUPERHELIX):
        gg = np.exp(xs[None, :] + np.array([-h, 0.0, h])[:, None])  # the three gaps at once
        rr = (gg + diameter) / 2.0
        tt = tau[None, :]
        fs = _superhelix_energy(rr, _alpha(rr, gg, tt, Kb, conf, b, kappa), gg, tt, Kb,
                                conf, b, kappa)
        den = fs[0] - 2.0 * fs[1] + fs[2]
        step = np.where(den > 0, 0.5 * (fs[0] - fs[2]) / np.where(den > 0, den, 1.0), 0.0)
        xs = np.clip(xs + np.clip(step * h, -dx, dx), x[0], x[-1])
    # a minimum at the grid's end is the constrained one there (the gap's bounds; e.g.
    # c = 5 at tau > 17 pN nm wants more than 80 nm): before, the clipped stencil returned
    # the next node, 71 nm, with f_p up to 3.7e-3 pN too high
    edge = (k_min == 0) | (k_min == gap.size - 1)
    xs = np.where(edge, x[k_min], xs)
    g_best = np.exp(xs)
    r_best = (g_best + diameter) / 2.0
    a_best = _alpha(r_best, g_best, tau, Kb, conf, b, kappa)
    f_best = _superhelix_energy(r_best, a_best, g_best, tau, Kb, conf, b, kappa)
    w = np.sin(2.0 * a_best) / (2.0 * TWO_PI * r_best)
    if b > 0.0:
        w = w * polygon_writhe_factor(r_best, a_best, b)
    return f_best, w, r_best, a_best


# ----------------------------------------------------------------------------------------
# the end loop (Coyne localizing solution, Purohit Section 3)
# ----------------------------------------------------------------------------------------


#: s1 / lambda = poly(m^2), least squares to LOOP_CUT_S1 (max deviation 0.0035)
LOOP_CUT_POLY = np.polyfit(LOOP_CUT_M**2, LOOP_CUT_S1, 3)
#: s1 / lambda is continued linearly beyond the table (C1), floored at this value
LOOP_CUT_FLOOR = 1.0


def loop_cut(m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """s1 / lambda of the end loop and d(s1/lambda)/dm at m = tau / (2 sqrt(Kb F)).

    A smooth fit to the eq.-18 cut of the Coyne solution (LOOP_CUT_S1) up to m = 0.56, where
    the cut ceases to exist; beyond, the C1 linear continuation (floored at LOOP_CUT_FLOOR):
    the loop length enters only the three-region correction and the loop's linking number.
    """
    m = np.asarray(m, float)
    mc = float(LOOP_CUT_M[-1])
    dpoly = np.polyder(LOOP_CUT_POLY)
    s_in = np.polyval(LOOP_CUT_POLY, m * m)
    d_in = np.polyval(dpoly, m * m) * 2.0 * m
    sc = float(np.polyval(LOOP_CUT_POLY, mc * mc))
    dc = float(np.polyval(dpoly, mc * mc) * 2.0 * mc)
    s_out = sc + dc * (m - mc)
    inside = m <= mc
    s = np.where(inside, s_in, s_out)
    d = np.where(inside, d_in, dc)
    low = s < LOOP_CUT_FLOOR
    return np.where(low, LOOP_CUT_FLOOR, s), np.where(low, 0.0, d)


def coyne_loop(tau: np.ndarray, force: float, Kb: float) -> dict[str, np.ndarray]:
    """End loop at torque tau: fixed-force, fixed-torque energy, writhe, extension deficit, length.

    m = tau / (2 sqrt(Kb F)) (z1 = 2 m^2 - 1 on z2 = z3 = 1, Purohit eqs. 8 and 25):
    eps0 = 8 sqrt(Kb F)(sqrt(1 - m^2) - m arccos m) (bending + F x deficit - 2 pi tau Wr),
    Wr = (2/pi) arccos m = -(1/2pi) d eps0/dtau, deficit dz = 4 lambda sqrt(1 - m^2)
    = d eps0/dF, loop length 2 s1 with s1 the eq.-18 cut (table LOOP_CUT_S1).
    """
    tau = np.asarray(tau, float)
    q = math.sqrt(Kb * force)
    lam = math.sqrt(Kb / force)
    m = np.clip(tau / (2.0 * q), 0.0, 1.0)
    root = np.sqrt(1.0 - m * m)
    acos = np.arccos(m)
    s1, ds1 = loop_cut(m)
    length = 2.0 * lam * s1
    # d length / d tau and d length / dF at fixed tau (lambda = sqrt(Kb/F), m ~ F^(-1/2))
    dlen_dtau = 2.0 * lam * ds1 / (2.0 * q)
    dlen_dF = -length / (2.0 * force) - 2.0 * lam * ds1 * m / (2.0 * force)
    return {
        "energy": 8.0 * q * (root - m * acos),
        "writhe": 2.0 / math.pi * acos,
        "deficit": 4.0 * lam * root,
        "length": length,
        "dlength_dtau": dlen_dtau,
        "dlength_dF": dlen_dF,
    }


# ----------------------------------------------------------------------------------------
# what counts as buckled: the simulation's plectoneme detector
# ----------------------------------------------------------------------------------------

#: the detector of plectoneme.simulation.detect (DetectorSettings defaults, b = 3 nm): a
#: contact is a vertex pair >= 45 nm apart along the chain and < 10 nm apart in space, a
#: domain a group of >= 10 contacts along an anti-diagonal (checked in tests/test_domains.py)
DETECTOR_MIN_SEPARATION_NM = 45.0
DETECTOR_CONTACT_DISTANCE_NM = 10.0
DETECTOR_MIN_CONTACTS = 10
DETECTOR_SEGMENT_NM = 3.0
#: band of partners within the contact distance in the superhelix: |s - s'| <= this (nm)
#: (two strands 2r = 5.1 nm apart, pitch angle 64 degrees, at 2 pN: see min_detected_contour)
DETECTOR_BAND_NM = 9.0


def min_detected_contour(min_separation: float = DETECTOR_MIN_SEPARATION_NM,
                         min_contacts: int = DETECTOR_MIN_CONTACTS,
                         b: float = DETECTOR_SEGMENT_NM,
                         band: float = DETECTOR_BAND_NM, parity: int = 0) -> float:
    """Smallest domain contour (end loop included, nm) the contact detector reports.

    Vertices k and k' steps from the tip of the end loop on the two strands are
    (k + k' + parity) b apart along the chain (parity 1: the tip lies between two vertices)
    and form a contact when that is >= min_separation and they face each other across the
    superhelix, |k - k'| b <= band (the partners within 10 nm of a vertex of a 2.55 nm,
    64 degree superhelix lie within +-10.5 nm of contour of its mirror point). A domain
    reaching K steps from the tip on both strands has
    #{(k, k') : k, k' <= K, k + k' + parity >= m, |k - k'| <= band / b} contacts; the
    smallest K with >= min_contacts gives the contour (2 K + parity) b: 54 nm (57 nm with
    the tip between vertices) for the simulation's detector at b = 3 nm.
    """
    m = math.ceil(min_separation / b - 1e-9)
    w = math.floor(band / b + 1e-9)
    K = 0
    while True:
        K += 1
        k, kp = np.meshgrid(np.arange(K + 1), np.arange(K + 1))
        cnt = int(np.count_nonzero((k + kp + parity >= m) & (np.abs(k - kp) <= w)))
        if cnt >= min_contacts:
            return float((2 * K + parity) * b)


#: the detector's smallest domain (min_detected_contour(), tip on a vertex), nm
DETECT_MIN_CONTOUR_NM = 54.0

#: how a domain is detected (docs/models.md, "What counts as buckled"):
#: "fluctuating" (default since the first session of 2026-12-23): it has the superhelix of
#: eq. (D6), where the detector's mean contact count on the fluctuating superhelix of eq.
#: (D5) reaches 10 (the loop making none), and its contour reaches detect_min_contour;
#: "superhelix" (the default before): its contour, loop included, reaches detect_min_contour AND it has
#: at least DETECT_MIN_SUPERHELIX_NM of superhelix, since the end loop makes no contact of
#: its own (a Coyne loop's legs are 15-22 nm apart at 0.5-4 pN, the contact distance is
#: 10 nm: a bare curl is never detected, tests/simulation/test_detector_domains_model.py);
#: "lollipop": the contour rule alone (the first version; every curl with a loop of
#: >= 54 nm, i.e. F <~ 0.9 pN, counted as buckled)
DETECTORS = ("superhelix", "lollipop", "fluctuating")
#: superhelix contour (both strands) a detected domain needs at least: two vertices per
#: strand (b = 3 nm).  From the simulation's own detector on an ideal domain (a circular
#: loop of contour l1 between two strands of a 2.55 nm, 64 degree superhelix, K vertices
#: each): detected from K = 2 for l1 >= 41 nm, and from the contour rule's K below
#: (l1 = 15-40 nm: detected at contours of 53-58 nm, the rule says 54)
DETECT_MIN_SUPERHELIX_NM = 12.0


#: the fluctuating-superhelix rule (detector "fluctuating", eqs. D5-D6): superhelix
#: vertices per strand up to which the mean contact count is evaluated (360 nm of
#: superhelix at b = 3 nm); a domain that needs more is never detected
DETECT_MAX_VERTICES = 60


def superhelix_fluctuation(tau: np.ndarray, radius: np.ndarray, Kb: float, kT: float,
                           diameter: float, confinement: float,
                           segment_length: float = 0.0) -> np.ndarray:
    """rms fluctuation (nm) of the strands' separation x = 2r about the superhelix's 2r*.

    The superhelix of superhelix() is the minimum of f(x) = min_alpha f(r = x/2, alpha) at
    fixed torque; a slow modulation dx(s) of the separation along the strands (arc length
    s) costs, per length of strand, 2 f(x) (two strands' contour) and the bending of the
    two strands displaced by +-dx/2, 2 (Kb/2) (dx''/2)^2:

        (D5)  dE = (1/2) int [k dx^2 + kappa (dx'')^2] ds,  k = 2 f''(x*), kappa = Kb/2,
              <dx^2> = kT int dq/2pi 1/(k + kappa q^4) = kT / (2 sqrt(2) k^(3/4) kappa^(1/4)),

    correlation length (kappa/k)^(1/4) (2.5-8 nm at 4-0.5 pN). The confinement term is the
    free energy of the fast fluctuations at a given local gap (Odijk), so it is the
    potential of the slow ones; no new constant. f'' from central differences of the
    alpha-minimised energy (step 1e-3 of 2r*). Against the simulated superhelices
    (docs/domains-history.md, finding 10): 2.63, 1.37, 0.77, 0.47 nm at 0.5, 1, 2, 4 pN against the
    interquartile range / 1.349 of the simulated separations, 3.8, 1.9, 0.96, 0.59 nm.
    """
    tau = np.asarray(tau, float)
    x0 = 2.0 * np.asarray(radius, float)
    conf = confinement * kT / (Kb / kT) ** (1.0 / 3.0)
    b = float(segment_length)
    kappa = _joint_stiffness(Kb, kT, b)
    h = 1e-3 * x0

    def f(x: np.ndarray) -> np.ndarray:
        r, g = x / 2.0, x - diameter
        return _superhelix_energy(r, _alpha(r, g, tau, Kb, conf, b, kappa), g, tau, Kb,
                                  conf, b, kappa)

    fxx = (f(x0 + h) - 2.0 * f(x0) + f(x0 - h)) / (h * h)
    k = 2.0 * np.maximum(fxx, 1e-12)
    return np.sqrt(kT / (2.0 * math.sqrt(2.0) * k**0.75 * (0.5 * Kb) ** 0.25))


_ERFC = np.frompyfunc(math.erfc, 1, 1)


def _ndtr(z: np.ndarray) -> np.ndarray:
    """The standard normal CDF (math.erfc elementwise: the model imports no scipy, and the
    arrays here are a few thousand values)."""
    z = np.asarray(z, float)
    return 0.5 * _ERFC(-z / math.sqrt(2.0)).astype(float)


def fluctuating_threshold(radius: np.ndarray, alpha: np.ndarray, sigma: np.ndarray,
                          loop_length: np.ndarray, diameter: float,
                          b: float = DETECTOR_SEGMENT_NM,
                          contact: float = DETECTOR_CONTACT_DISTANCE_NM,
                          min_separation: float = DETECTOR_MIN_SEPARATION_NM,
                          min_contacts: int = DETECTOR_MIN_CONTACTS) -> np.ndarray:
    """Superhelix (nm, both strands) a domain needs for the detector's mean contact count.

    Vertices i, j = 1..K (spacing b from the end loop) of the two strands of a superhelix
    of mean separation x* = 2r*, pitch angle alpha (to the plane normal to the axis):
    a pair of offset o = |i - j| is |x cos(o b cos(alpha) / x*)|^2 + (o b sin(alpha))^2
    apart for a local separation x, so it is a contact when x < x_o =
    sqrt(contact^2 - (o b sin alpha)^2) / cos(o b cos(alpha) / x*), and l1 + (i + j) b >=
    min_separation (the loop's contour l1 between the strands' ends). With x Gaussian about
    x* with the rms sigma of eq. (D5), truncated at the hard core d,

        (D6)  E[N](K) = sum_{i, j <= K; l1 + (i + j) b >= min_sep} P(x < x_|i-j| | x > d),

    and the threshold is 2 b K*, K* where E[N] reaches min_contacts (linear between
    integers, so that it is continuous in the torque). The end loop makes no contact (a
    Coyne loop's legs are 15-22 nm apart, tests/simulation/test_detector_domains_model.py).
    Checked against the simulation's detector on sampled domains with the fluctuations of
    eq. (D5) (same test file): its detection sets in at the same K at 0.5-4 pN. At
    sigma -> 0 and l1 >= 45 nm it is the 24-nm floor of docs/models.md (four vertices per
    strand). inf where E[N] does not reach min_contacts within DETECT_MAX_VERTICES.
    """
    r = np.atleast_1d(np.asarray(radius, float))
    al = np.broadcast_to(np.asarray(alpha, float), r.shape)
    sg = np.maximum(np.broadcast_to(np.asarray(sigma, float), r.shape), 1e-9)
    ell = np.broadcast_to(np.asarray(loop_length, float), r.shape)
    x0 = 2.0 * r
    ca, sa = np.cos(al), np.sin(al)
    o_max = math.floor(contact / (b * float(np.min(sa)))) if np.min(sa) > 0 else 0
    o = np.arange(o_max + 1)[None, :]
    du = o * b
    with np.errstate(invalid="ignore"):
        xo = np.sqrt(np.maximum(contact**2 - (du * sa[:, None]) ** 2, 0.0)) \
            / np.cos(du * ca[:, None] / x0[:, None])
    xo = np.where((du * sa[:, None] < contact) & (du * ca[:, None] / x0[:, None] < 0.5 * np.pi),
                  xo, -np.inf)
    zd = (diameter - x0[:, None]) / sg[:, None]
    below = _ndtr(zd)
    p_o = np.clip((_ndtr((xo - x0[:, None]) / sg[:, None]) - below)
                  / np.maximum(1.0 - below, 1e-300), 0.0, 1.0)       # (T, O)
    # E[N](K) for K = 0..K_max: the pairs with max(i, j) = k and offset o are (k, k - o)
    # and (k - o, k) (one pair for o = 0, none for o >= k), all with i + j = 2 k - o
    K = DETECT_MAX_VERTICES
    k = np.arange(K + 1)[None, :, None]                       # (1, K + 1, 1)
    oo = np.arange(o_max + 1)[None, None, :]                  # (1, 1, O)
    mult = np.where(oo == 0, 1.0, 2.0) * (k - oo >= 1)
    far = ell[:, None, None] + (2 * k - oo) * b >= min_separation - 1e-9   # (T, K + 1, O)
    shell = (mult * far * p_o[:, None, :]).sum(axis=2)
    EN = np.cumsum(shell, axis=1)
    need = float(min_contacts)
    reached = EN[:, -1] >= need
    k_hi = np.argmax(EN >= need, axis=1)                 # first K with E[N] >= need
    k_lo = np.maximum(k_hi - 1, 0)
    e_lo = EN[np.arange(r.size), k_lo]
    e_hi = EN[np.arange(r.size), k_hi]
    frac = np.where(e_hi > e_lo, (need - e_lo) / np.where(e_hi > e_lo, e_hi - e_lo, 1.0), 1.0)
    Kstar = k_lo + np.clip(frac, 0.0, 1.0)
    return np.where(reached, 2.0 * b * Kstar, np.inf)


def detected_domains(n: np.ndarray, Lp: np.ndarray, loop_length: np.ndarray,
                     min_contour: float, cell: tuple[np.ndarray, np.ndarray] | None = None,
                     rule: str = "superhelix", threshold: np.ndarray | None = None
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Detector statistics of a state of n domains of total superhelix length Lp.

    The n domain lengths Lp_i are uniform on the simplex sum Lp_i = Lp (the W_n measure);
    domain i is detected when Lp_i >= a: a = min_contour - loop_length (rule "lollipop":
    its contour, loop included, reaches min_contour), a = max(min_contour - loop_length,
    DETECT_MIN_SUPERHELIX_NM) (rule "superhelix"), a = max(threshold, min_contour -
    loop_length) (rule "fluctuating": ``threshold`` the superhelix of eq. D6 at each state's
    torque, loop_length's shape); min_contour = 0 counts every domain under every rule.
    Returns
    (probability that at least one domain is detected, mean number detected, mean detected
    contour loop_length + Lp_i summed over detected domains).  n and Lp: one value per
    state (shape (R,)); loop_length: (R,) or (R, P), a value per state and point; the
    results have loop_length's shape as (R, P):

        P(all Lp_i < a) = sum_k (-1)^k C(n, k) (1 - k a / Lp)_+^(n-1)   (n >= 2),
        P(Lp_1 >= a) = (1 - a/Lp)_+^(n-1),
        E[Lp_1; Lp_1 >= a] = Lp [t (1 - t)_+^(n-1) + (1 - t)_+^n / n],  t = a / Lp.

    ``cell`` = (lo, hi): the Lp interval a quadrature node stands for; for n = 1 (a step in
    Lp) the detected fraction of the cell, (hi - a)/(hi - lo) clipped to [0, 1], replaces
    the step, so that P(buckled) is continuous in the threshold and the quadrature error
    is that of a smooth integrand.
    """
    # rows are states (n and Lp per row), columns points (the loop length varies with tau*)
    n = np.asarray(n, float).reshape(-1)
    Lp = np.asarray(Lp, float).reshape(-1)
    ell = np.asarray(loop_length, float)
    ell = ell[:, None] if ell.ndim == 1 else ell.reshape(n.size, ell.shape[-1])
    if min_contour <= 0.0:
        a = -ell  # every domain counts
    elif rule == "superhelix":
        a = np.maximum(min_contour - ell, DETECT_MIN_SUPERHELIX_NM)
    elif rule == "lollipop":
        a = min_contour - ell
    elif rule == "fluctuating":
        if threshold is None:
            raise ParameterError("detector 'fluctuating' needs the threshold of eq. D6")
        a = np.maximum(np.asarray(threshold, float).reshape(ell.shape), min_contour - ell)
    else:
        raise ParameterError(f"detector must be one of {', '.join(DETECTORS)}, got {rule!r}")
    q = np.zeros(ell.shape)
    nd = np.zeros(ell.shape)
    cont = np.zeros(ell.shape)
    Lp2 = Lp[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.maximum(a, 0.0) / np.where(Lp2 > 0, Lp2, np.nan)  # NaN rows: Lp = 0
        ordered = bool(np.all(np.diff(n) >= 0))  # the state grid is ordered by n: slices
        for k in np.unique(n[n > 0]).astype(int):
            rows = (slice(int(np.searchsorted(n, k, "left")), int(np.searchsorted(n, k, "right")))
                    if ordered else np.flatnonzero(n == k))
            tk = t[rows]
            if k == 1:
                hit = np.where(np.isnan(tk), 0.0, (tk <= 1.0).astype(float))
                if cell is not None:
                    lo_, hi_ = (np.asarray(c_, float).reshape(-1)[rows][:, None] for c_ in cell)

                    width = np.maximum(hi_ - lo_, 1e-12)
                    hit = np.where(hi_ > lo_, np.clip((hi_ - a[rows]) / width, 0.0, 1.0), hit)
                q[rows] = hit
                nd[rows] = hit
                cont[rows] = hit * (ell[rows] + Lp2[rows])
                continue
            tk = np.nan_to_num(tk, nan=np.inf)
            one = np.maximum(1.0 - tk, 0.0)
            # P(all Lp_i < a) is 0 for t <= 1/k (the domains cannot all be short) and 1 for
            # t >= 1; the alternating sum is needed only in between
            none = (tk >= 1.0).astype(float)
            mid = (tk > 1.0 / k) & (tk < 1.0)
            if mid.any():
                tm = tk[mid]
                acc = np.ones(tm.shape)
                for j in range(1, k + 1):
                    acc += (-1) ** j * math.comb(k, j) * np.maximum(1.0 - j * tm, 0.0) ** (k - 1)
                none[mid] = acc
            q[rows] = np.clip(1.0 - none, 0.0, 1.0)
            p1 = one ** (k - 1)
            nd[rows] = k * p1
            cont[rows] = k * (ell[rows] * p1 + Lp2[rows] * (tk * p1 + one**k / k))
    # every domain is detected when the loop alone reaches the minimum
    always = (a <= 0) & (n[:, None] > 0)
    q = np.where(always, 1.0, q)
    nd = np.where(always, n[:, None], nd)
    cont = np.where(always, n[:, None] * ell + Lp2, cont)
    return q, nd, cont


# ----------------------------------------------------------------------------------------
# tables in tau and the partition function
# ----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class DomainParams:
    """Physical parameters and the two effective constants of the domains model."""

    force: float
    length: float
    bend_modulus: float
    twist_modulus: float
    temperature: float
    diameter: float
    confinement: float
    loop_free_energy: float  # kT
    detect_min_contour: float = 0.0  # nm; a domain shorter than this counts as unbuckled
    stretched: str = "exact"  # twist part of the stretched chain: "exact" (W1) or "moroz-nelson"
    detector: str = "fluctuating"  # how a domain is detected (DETECTORS)
    segment_length: float = 0.0  # nm; > 0: the stretched part is the simulator's discrete chain
    neck: bool = False  # eq. (D4): each domain's neck contact, weight F l0^2 / (kT lambda)
    end_loop: str = "instanton"  # eq. (D7): the end loop's weight (END_LOOPS)
    superhelix: str = "polygon"  # eqs. (P1)-(P3) at segment_length > 0 (SUPERHELICES)

    @property
    def superhelix_segment(self) -> float:
        """The strands' segment length of the superhelix: segment_length with the polygons
        of eqs. (P1)-(P3), 0 (the continuum's) with superhelix "continuum"."""
        return self.segment_length if self.superhelix == "polygon" else 0.0

    @property
    def kT(self) -> float:
        return KB_PN_NM_PER_K * self.temperature


def tables(p: DomainParams, tau_nodes: np.ndarray | None = None) -> dict[str, Any]:
    """The coefficients A, B, C of eq. (D1), their linking numbers a, b, c and extensions.

    a = -A'/2pi, b = -B'/2pi, c = -C'/2pi (turns, turns/nm, turns); aF = -dA/dF etc. (nm).
    On the torques k TAU_STEP_KT kT up to the stretched state's limit, or on ``tau_nodes``
    (pN nm, uniform from 0: for the force derivatives at fixed torques in _prepared).
    """
    F, L, Kb, Kt, kT = p.force, p.length, p.bend_modulus, p.twist_modulus, p.kT
    Apers = Kb / kT
    X0 = Kb * F - kT * kT / 32.0
    if X0 <= 0:
        raise ParameterError(f"force {F:g} pN is too low for the Moroz-Nelson stretched part")
    S0 = math.sqrt(X0)
    tau_max = TAU_MAX_FRACTION * 2.0 * S0
    if p.stretched == "exact":
        # beyond it the ground state of W1 leaves its well (twisted_wlc.max_torque)
        tau_max = min(tau_max, max_torque(F, Kb, kT, p.segment_length))
    # where every state's weight has faded to zero (EDGE_STEPS, eq. D2c): continuous in
    # the parameters, and below the last node
    tau_edge = tau_max - TAU_STEP_KT * kT
    if tau_nodes is None:
        step = TAU_STEP_KT * kT
        tau = step * np.arange(math.floor(tau_max / step * (1.0 + 1e-12)) + 1)
    else:
        tau = np.asarray(tau_nodes, float)
    tau_max = float(tau[-1])
    S = np.sqrt(X0 - tau * tau / 4.0)
    g, dz_dF = 0.0, 0.0
    z, dz_dF = wlc_extension(F, Apers, kT)
    g = wlc_free_energy(F, Apers, kT)
    if p.stretched == "exact":
        # the twisted chain's ground state (twisted_wlc, eq. W1) beyond Moroz-Nelson
        tw = twist_part(F, tau, Kb, kT, p.segment_length)
        f_s = g + tw["f"]                            # pN
        w_s = tw["w"]                                # turns / nm
        zeta_s = z + tw["zeta"]                      # relative extension
        dzeta_dF = dz_dF + tw["dzeta_dF"]
    else:
        f_s = g + kT / Kb * (S - S0)                     # pN
        w_s = kT * tau / (8.0 * math.pi * Kb * S)        # turns / nm
        zeta_s = z - 0.5 * kT * (1.0 / S - 1.0 / S0)     # relative extension
        dzeta_dF = dz_dF + 0.25 * kT * Kb * (1.0 / S**3 - 1.0 / S0**3)
    # clamped ends (tangents along z at surface and bead): -(kT/2) ln(S^2 / S0^2)
    g_end = -0.5 * kT * np.log(S * S / X0)
    w_end = -(kT * tau / 4.0) / (S * S) / TWO_PI     # -(1/2pi) d g_end / dtau
    z_end = 0.5 * kT * Kb * (1.0 / (S * S) - 1.0 / X0)   # extension relative to the tau = 0 ends
    z_end0 = 0.5 * kT / F                            # the ends' extension gain at tau = 0
    # its free-energy partner (-d g_end0 / dF = z_end0; a constant in tau, so it moves G
    # only: before, G lacked it and ext - (-dG/dF) was kT/2F, 1 nm at 2 pN)
    g_end0 = -0.5 * kT * math.log(Kb * F / (kT * kT))
    spl, nodes, r_nodes, a_nodes = superhelix_spline(float(tau_max), Kb, kT, p.diameter,
                                                      p.confinement, p.superhelix_segment)
    f_p = spl(tau)
    w_p = -spl(tau, 1) / TWO_PI
    r_p = np.interp(tau, nodes, r_nodes)
    a_p = np.interp(tau, nodes, a_nodes)
    loop = coyne_loop(tau, F, Kb)
    ell = loop["length"]
    if p.detector == "fluctuating" and tau_nodes is None:
        # eqs. (D5)-(D6): the superhelix a domain needs to be detected, at every node (not
        # for the force derivatives at fixed torques, tau_nodes given: _prepared)
        sig = superhelix_fluctuation(tau, r_p, Kb, kT, p.diameter, p.confinement,
                                     p.superhelix_segment)
        thr = fluctuating_threshold(r_p, a_p, sig, ell, p.diameter)
        thr = np.where(np.isfinite(thr), thr, 1e9)   # never detected (interpolable)
    else:
        sig = thr = np.full(tau.shape, np.nan)
    A = -L * tau**2 / (2.0 * Kt) + L * f_s + g_end + g_end0
    a = tau * L / (TWO_PI * Kt) + L * w_s + w_end
    aF = L * zeta_s + z_end + z_end0
    B = f_p - f_s
    b = w_p - w_s
    bF = -zeta_s
    if p.end_loop == "instanton":
        # eq. (D7): the discrete chain's Gaussian weight about the Coyne loop at the state's
        # torque, w = exp(Q - eps0/kT) per nm (loop_weight), in place of exp(-C/kT)/lambda:
        # C = eps0 - kT Q(F, m) - kT ln lambda + kT loop_free_energy; its linking number
        # gains (kT/2pi) dQ/dtau, its extension kT dQ/dF at fixed tau - kT/(2F); the
        # three-region term -l1 (F + f_s) is in the loop's determinant
        c0, c1 = loop_prefactor(round(F, 12), round(Kb, 12), round(p.temperature, 12),
                                p.segment_length)
        q2 = 2.0 * math.sqrt(Kb * F)
        m = tau / q2
        Qm = np.polyval(np.polyder(c0), m)
        C = (loop["energy"] - kT * np.polyval(c0, m) - 0.5 * kT * math.log(Kb / F)
             + p.loop_free_energy * kT)
        c = loop["writhe"] + kT * Qm / (q2 * TWO_PI)
        cF = -loop["deficit"] + kT * (np.polyval(c1, m) - 0.5 * m * Qm) / F - 0.5 * kT / F
    else:
        C = loop["energy"] - ell * (F + f_s) + p.loop_free_energy * kT
        # -(1/2pi) dC/dtau: eps0' = -2 pi Wr; d[ell (F + f_s)]/dtau = ell' (F + f_s) - 2 pi ell w_s
        c = loop["writhe"] + (loop["dlength_dtau"] * (F + f_s)) / TWO_PI - ell * w_s
        cF = -loop["deficit"] + loop["dlength_dF"] * (F + f_s) + ell * (1.0 - zeta_s)
    return {
        "tau": tau, "A": A, "B": B, "C": C, "a": a, "b": b, "c": c,
        "aF": aF, "bF": bF, "cF": cF, "dzeta_dF": dzeta_dF, "zeta_s": zeta_s,
        "radius": r_p, "alpha": a_p, "loop_length": ell, "separation_rms": sig,
        "detect_threshold": thr, "f_s": f_s, "f_p": f_p,
        "w_s": w_s, "w_p": w_p, "w_loop": loop["writhe"], "w_end": w_end,
        "dlength_dtau": loop["dlength_dtau"], "tau_edge": tau_edge,
        # the superhelix's writhe per length at the edge, for the Lp grid's step (lp_width):
        # continuous in the parameters, where the last node's w_p is not
        "w_p_edge": float(-spl(tau_edge, 1) / TWO_PI),
    }


#: the superhelix-length grid: steps of LP_FINE_STEP nm up to about LP_FINE_MAX (where the
#: detector's threshold and the nucleating domains live), then of about L / N_LP or less,
#: graded smoothly over about LP_GRADE steps (lp_grid)
LP_FINE_STEP = 5.0
LP_FINE_MAX = 150.0
LP_GRADE = 3.0


def lp_width(p: DomainParams, w_max: float) -> float:
    """Smallest width (nm) of a state's Lp distribution at fixed dLk: a domain that grows by
    dLp moves (w_p - w_s) dLp turns out of the twist, at the twist's cost
    pi (dLk)^2 / chi, chi = L / (2 pi Kt) (turns per pN nm; the stretched part's writhe only
    widens it), so sigma_Lp = sqrt(kT chi / 2 pi) / (w_p - w_s) >= sqrt(kT chi / 2 pi) / w_max
    with w_max the largest superhelix writhe per length, w_p at the tables' edge tau_edge
    (w_p grows with the torque; 17 nm at 2 pN, 750 nm, where the plateau's Gaussian is
    17.4 nm wide; 10 um: 63 nm)."""
    chi = p.length / (TWO_PI * p.twist_modulus)
    return math.sqrt(p.kT * chi / TWO_PI) / max(w_max, 1e-9)


def lp_grid(L: float, h_max: float = math.inf
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Nodes of the Lp integral on [0, L], their quadrature weights and cells (lo, hi).

    The nodes are x_k = phi(k), k = 0, 1, ..., of a smooth map whose step phi'(u) grows from
    h0 = LP_FINE_STEP to h = min(L / N_LP, h_max) around u0 = LP_FINE_MAX / h0:

        phi(u) = h0 u + (h - h0) rho [sp((u - u0) / rho) - sp(-u0 / rho)],  sp = ln(1 + e^y),

    rho = LP_GRADE; the weights are phi'(k), the trapezoid rule in u, which for a smooth
    integrand converges like the trapezoid rule on a uniform grid (~exp(-2 pi^2 sigma^2 /
    h^2) on a Gaussian of width sigma, 3e-9 at h = sigma: h_max = lp_width resolves every
    state's Gaussian in Lp).  The last node is L, its cell the part of the last step below
    L; the nodes move continuously with h, and a new one enters at L with zero weight.

    History (fourth session of 2026-12-18): the grid was 5-nm steps to 150 nm, then
    ceil((L - 150) / h) equal steps.  Its step jumped from 5 nm to h ~ 17 nm at 150 nm,
    which made the trapezoid rule second-order there: at 1 pN, 750 nm, 8.25 turns (Lp
    ~ 150 nm) the extension was 0.13 nm from the converged value, and it jumped by up to
    0.008 nm whenever the count of equal steps changed with Kb or Kt (all coarse nodes
    moved at once).  (Before that, fixed L / 40 steps, 250 nm at 10 um against sigma =
    63 nm, made the plateau torque oscillate by 0.4 pN nm with a period of 6 turns.)
    """
    h0 = LP_FINE_STEP
    h = max(min(L / N_LP, h_max), h0)
    u0, rho = LP_FINE_MAX / h0, LP_GRADE

    def phi(u: np.ndarray) -> np.ndarray:
        return h0 * u + (h - h0) * rho * (np.logaddexp(0.0, (u - u0) / rho)
                                          - np.logaddexp(0.0, -u0 / rho))

    # phi' >= h0, so ceil(L / h0) + 1 steps always reach L
    u = np.arange(0.0, math.ceil(L / h0) + 2.0)
    x = phi(u)
    inside = x < L
    k = int(np.count_nonzero(inside))              # nodes x_0 .. x_{k-1} below L
    grid = np.concatenate([x[:k], [L]])
    w = h0 + (h - h0) * 0.5 * (1.0 + np.tanh(0.5 * (u[:k] - u0) / rho))   # phi'(u_k)
    # the trapezoid rule in u: half weight at u = 0; the last whole step's far half and
    # the partial step to L by the trapezoid rule in x (continuous: zero when x_k = L)
    wq = np.empty(k + 1)
    wq[:k] = w
    wq[0] *= 0.5
    last = L - x[k - 1]
    wq[k - 1] -= 0.5 * w[k - 1]
    wq[k - 1] += 0.5 * last
    wq[k] = 0.5 * last
    mid = 0.5 * (grid[1:] + grid[:-1])
    lo = np.concatenate([[grid[0]], mid])
    hi = np.concatenate([mid, [grid[-1]]])
    return grid, wq, lo, hi


def _ln_curl(lfree: np.ndarray, lam: float, p: DomainParams) -> np.ndarray:
    """ln W of the curl of eq. (D7'): ln Lfree - ln lambda + loop_free_energy + ln CURL_SHARE."""
    share = math.log(CURL_SHARE) if CURL_SHARE > 0 else -math.inf  # 0: no curl state
    return np.log(lfree) - math.log(lam) + p.loop_free_energy + share


def _states(p: DomainParams, lam: float, h_max: float = math.inf) -> tuple[np.ndarray, ...]:
    """State grid: n (domains), Lp (nm), ln W_n(Lp) + ln(quadrature weight), Lfree (nm),
    and each node's cell (lo, hi) of the Lp integral (coarse steps at most h_max nm)."""
    L = p.length
    lx = 2.0 * LOOP_CUT_S1[0] * lam      # excluded length per domain (planar end loop)
    # eq. (D4): ln of F l0^2 / (kT lambda), l0 = 1 nm, per domain (0 without the neck)
    ln_neck = math.log(p.force / (p.kT * lam)) if p.neck else 0.0
    grid, wq, glo, ghi = lp_grid(L, h_max)
    ns, lps, lnw, lfree, los, his = [0.0], [0.0], [0.0], [L], [0.0], [0.0]
    for n in range(1, MAX_DOMAINS + 1):
        free = L - grid - (n + 1) * lx
        ok = free > 0
        if not ok.any():
            break
        Lp = grid[ok]
        fr = free[ok]
        with np.errstate(divide="ignore"):
            lw = (n * np.log(fr) - math.lgamma(n + 1) + (n - 1) * np.log(np.where(Lp > 0, Lp, 1.0))
                  - math.lgamma(n) - MEASURE_LAMBDA_POWER * n * math.log(lam)
                  + n * ln_neck + np.log(wq[ok]))
        if n >= 2:
            lw = np.where(Lp > 0, lw, -np.inf)
        elif p.end_loop == "instanton":
            # eq. (D7): the curl (the end loop alone) is a discrete state of weight
            # Lfree w, w per nm: with exp(-C/kT) = w lambda exp(-loop_free_energy), its
            # ln W is ln Lfree - ln lambda + loop_free_energy (no junction, no Lp measure,
            # no neck). It shares the node Lp = 0 with the first half cell of the domains'
            # Lp integral (same tables, other weight): the node carries both weights
            # (_curl_share gives the curl's part, for the measure's extension)
            lw = np.where(Lp > 0, lw, np.logaddexp(lw, _ln_curl(fr, lam, p)))
        ns += [float(n)] * Lp.size
        lps += Lp.tolist()
        lnw += lw.tolist()
        lfree += fr.tolist()
        los += glo[ok].tolist()
        his += ghi[ok].tolist()
    return (np.array(ns), np.array(lps), np.array(lnw), np.array(lfree), np.array(los),
            np.array(his))


#: the per-point part of solve() works on (states x points) arrays; the points are taken in
#: blocks of at most this many state-point pairs (peak memory ~50 MB; before, 10001 points
#: at 10 um took 4.4 GB), so memory does not grow with the number of points
BLOCK_ENTRIES = 200_000
#: solve(..., states=True) returns (states x points) arrays: refused beyond this many entries
#: (160 MB each); per-point results (states=False, as HatCurve uses) have no limit
MAX_STATE_ENTRIES = 20_000_000
#: solve()'s outputs with one value per kept state (every other output has the points as
#: its last axis)
PER_STATE = ("_n", "_Lp")


@lru_cache(maxsize=8)
def _prepared(p: DomainParams) -> tuple[float, dict[str, Any], tuple[np.ndarray, ...],
                                        np.ndarray, np.ndarray]:
    """What solve() needs at every point, for one set of parameters (cached, read-only):
    lambda, the tables, the state grid, each state's Lk(tau) and F_tau at the nodes."""
    lam = math.sqrt(p.bend_modulus / p.force)
    T = tables(p)
    st = _states(p, lam, lp_width(p, T["w_p_edge"]))
    n, Lp = st[0], st[1]
    # linking number of every state along the tau grid (rows: states)
    Lk = T["a"][None, :] + Lp[:, None] * T["b"][None, :] + n[:, None] * T["c"][None, :]
    Lk = np.maximum.accumulate(Lk, axis=1)  # guard: dLk/dtau >= 0 (Legendre needs convexity)
    # F_tau at the nodes by integrating -2 pi Lk(tau) with the trapezoid rule from tau = 0
    # (dF_tau/dtau = -2 pi Lk, eq. D1), i.e. the integral of the same piecewise-linear Lk
    # used between the nodes: F_tau(Lk) is then continuous across the nodes, so G(dLk) is
    # C1 and dG/dLk = 2 pi tau* holds exactly (with the analytic node values it jumped by
    # O(dtau^3 Lk'') at each node)
    dtau = float(T["tau"][1] - T["tau"][0])
    Fnode = np.empty_like(Lk)
    Fnode[:, 0] = T["A"][0] + Lp * T["B"][0] + n * T["C"][0]
    np.cumsum(-TWO_PI * 0.5 * dtau * (Lk[:, 1:] + Lk[:, :-1]), axis=1, out=Fnode[:, 1:])
    Fnode[:, 1:] += Fnode[:, :1]
    # dLk/dtau of the three coefficients, for the Gaussian term of eq. (D2)
    # and their torque derivatives at the nodes, the slopes of chi's cubic Hermite between
    # the nodes (zero at tau = 0: chi is even in tau)
    for k in ("a", "b", "c"):
        T["d" + k] = np.gradient(T[k], dtau)
        T["dd" + k] = np.gradient(T["d" + k], dtau)
        T["dd" + k][0] = 0.0
    # the Gaussian term's force derivative at fixed dLk (eq. D2b) needs dLk/dF and
    # d(dLk/dtau)/dF at fixed tau: a central difference of the tables at F (1 +- FORCE_EPS)
    # on the same torque nodes, so that they are the derivatives of the very a, b, c and
    # da, db, dc that (D2) uses (a forward step of 1e-5 made the model's parameter
    # derivatives noisy and doubled a fit's evaluations; the Maxwell route, (1/2 pi) times
    # tau derivatives of the tabulated extensions, amplified the table's kinks by 1/dtau^2)
    eps = FORCE_EPS * p.force
    Tp = tables(replace(p, force=p.force + eps), T["tau"])
    Tm = tables(replace(p, force=p.force - eps), T["tau"])
    for k in ("a", "b", "c"):
        T[k + "_F"] = (Tp[k] - Tm[k]) / (2.0 * eps)
        T["d" + k + "_F"] = (np.gradient(Tp[k], dtau) - np.gradient(Tm[k], dtau)) / (2.0 * eps)
    for arr in (*T.values(), *st, Lk, Fnode):
        if isinstance(arr, np.ndarray):
            arr.flags.writeable = False
    return lam, T, st, Lk, Fnode


def solve(p: DomainParams, turns: np.ndarray, with_division: bool = True,
          states: bool = True) -> dict[str, np.ndarray]:
    """Z(dLk) by eqs. (D1)-(D3) at |turns|; state averages (see module docstring).

    ``with_division``: also the division of the linking number (twist_turns,
    writhe_stretched_turns, writhe_plectoneme_turns, writhe_loops_turns).  ``states``: also
    the per-state arrays (``_P``, ``_ext_state``, ...: rows are the states kept at these
    points) for ``extension_distribution``; without them the points are solved in blocks
    of BLOCK_ENTRIES state-point pairs and memory stays bounded for any number of points.
    """
    lam, T, st, Lk, Fnode = _prepared(p)
    n = st[0]
    turns = np.asarray(turns, float)
    R = n.size
    if states and R * turns.size > MAX_STATE_ENTRIES:
        raise ParameterError(
            f"turns: at most {max(MAX_STATE_ENTRIES // R, 1)} points per call with the "
            f"per-state arrays ({R} states at length {p.length:g} nm, force {p.force:g} pN); "
            f"got {turns.size}: ask for fewer points, or for states=False (per-point "
            "results only, any number of points)")
    # Z depends on |dLk| only (both chiralities are the same states): solve at the distinct
    # |turns| and map back (a hat curve over -N..N is solved at half its points)
    target, back = np.unique(np.abs(turns), return_inverse=True)
    back = back.reshape(-1)
    out = _solve_unique(p, T, st, (Lk, Fnode), lam, target, with_division, states)
    return {k: (v if k in PER_STATE else v[..., back]) for k, v in out.items()}


def _solve_unique(p: DomainParams, T: Mapping[str, Any], st: tuple[np.ndarray, ...],
                  Lk: tuple[np.ndarray, np.ndarray], lam: float, turns: np.ndarray, with_division: bool,
                  states: bool) -> dict[str, np.ndarray]:
    """solve() at distinct turns >= 0: with the per-state arrays in one piece, without them
    in blocks of BLOCK_ENTRIES state-point pairs."""
    R = st[0].size
    if states:
        return _solve_points(p, T, st, Lk, lam, turns, with_division, True)
    size = max(BLOCK_ENTRIES // R, 1)
    parts = [_solve_points(p, T, st, Lk, lam, turns[i:i + size], with_division, False)
             for i in range(0, turns.size, size)]
    return {k: np.concatenate([q[k] for q in parts]) for k in parts[0]}


def _solve_points(p: DomainParams, T: Mapping[str, Any], st: tuple[np.ndarray, ...],
                  LkF: tuple[np.ndarray, np.ndarray], lam: float, turns: np.ndarray,
                  with_division: bool, states: bool) -> dict[str, np.ndarray]:
    """solve() at one block of sorted points (T, st, LkF: the tables, states, their Lk(tau)
    and F_tau at the nodes, from _prepared)."""
    Lk, Fnode = LkF
    kT, F = p.kT, p.force
    tau = T["tau"]
    n_all, Lp_all, lnW, lfree, cell_lo, cell_hi = st
    dtau = tau[1] - tau[0]
    da, db, dc = T["da"], T["db"], T["dc"]  # dLk/dtau of a, b, c (_prepared)
    dda, ddb, ddc = T["dda"], T["ddb"], T["ddc"]  # and their torque derivatives
    target = np.abs(turns)
    if np.any(np.diff(target) < 0):
        raise ValueError("_solve_points needs sorted turns")
    M = Lk.shape[1]
    U = target.size

    dx_dtau = 1.0 / (EDGE_STEPS * dtau)  # the fade's x per torque (eq. D2c)

    def weights(lo: int, hi: int) -> tuple[np.ndarray, ...]:
        """Eq. (D2) at the states lo:hi: each state's tau* at every point (node jj, frac,
        ts), whether it has a solution there (inside), d ln(dLk/dtau)/dLk and ln weight."""
        Lkg = Lk[lo:hi]
        r = hi - lo
        n, Lp = n_all[lo:hi, None], Lp_all[lo:hi, None]
        # the node below each target: #{m: Lk[r, m] <= target[t]} - 1 (rows nondecreasing),
        # from one searchsorted of the nodes among the sorted targets and a per-row
        # histogram (3-4x faster than searching every target in every row)
        c = np.searchsorted(target, Lkg, side="left")  # targets strictly below each node
        hist = np.bincount((c + (U + 1) * np.arange(r)[:, None]).ravel(),
                           minlength=r * (U + 1)).reshape(r, U + 1)
        j = np.cumsum(hist[:, :U], axis=1) - 1
        inside = (j >= 0) & (j < M - 1)
        jj = np.clip(j, 0, M - 2)
        j1 = jj + 1
        flat = np.arange(r)[:, None] * M + jj  # node jj of each row in the flattened rows
        Lkf = Lkg.ravel()
        Lk0 = Lkf[flat]
        Lk1 = Lkf[flat + 1]
        dLk = Lk1 - Lk0
        rising = dLk > 0
        u = np.where(inside & rising, (target[None, :] - Lk0) * dtau
                     / np.where(rising, dLk, 1.0), 0.0)   # tau - tau_j
        ts = tau[jj] + u
        frac = u / dtau
        Ft0 = Fnode[lo:hi].ravel()[flat]   # F_tau at node jj (_prepared)
        # F_tau between the nodes with dLk linear in tau, then eq. (D2)
        Fs = Ft0 - TWO_PI * (Lk0 * u + 0.5 * dLk / dtau * u * u)
        d1a = da[jj] + Lp * db[jj] + n * dc[jj]
        d1b = da[j1] + Lp * db[j1] + n * dc[j1]
        # dLk/dtau between the nodes: the cubic Hermite through the nodes' values and
        # torque slopes (dda...), so that its derivative, which enters the states' torque
        # and the extension of eq. (D2b), is continuous across the nodes; its slope
        # vanishes at tau = 0 (chi is even in tau), so the free energy is smooth at dLk = 0.
        # (Before, fourth session of 2026-12-18: linear in tau, quadratic in the first
        # cell; its slope jumped at every node, and so did the extension, by up to
        # 0.005 nm where a state's tau* crossed one, in the turns as in the moduli.)
        ma = (dda[jj] + Lp * ddb[jj] + n * ddc[jj]) * dtau
        mb = (dda[j1] + Lp * ddb[j1] + n * ddc[j1]) * dtau
        f2 = frac * frac
        f3 = f2 * frac
        d1 = ((2.0 * f3 - 3.0 * f2 + 1.0) * d1a + (f3 - 2.0 * f2 + frac) * ma
              + (3.0 * f2 - 2.0 * f3) * d1b + (f3 - f2) * mb)
        d1_tau = ((6.0 * f2 - 6.0 * frac) * (d1a - d1b) + (3.0 * f2 - 4.0 * frac + 1.0) * ma
                  + (3.0 * f2 - 2.0 * frac) * mb) / dtau
        # the Legendre transform (D2) needs dLk/dtau > 0 across the cell: where the guard
        # in solve() flattened Lk (a state whose loops' writhe falls with the torque faster
        # than its twist grows: many curls at low force) its steepest descent in tau has no
        # saddle and the state is left out. (For curls that is where the twist makes the
        # loops' unstable mode a well at fixed dLk, finding 22: the curls kept are saddles,
        # the premise of CURL_SHARE.) Floored at 1e-12 instead, (kT/2) ln(dLk/dtau) gave such a state a
        # spurious weight (0.3 pN, 3 turns: one n = 2 state at P = 0.88 and a 200-nm dip in
        # the hat curve).
        pos = d1 > 1e-12
        inside = inside & rising & (d1a > 0) & (d1b > 0) & pos
        # d ln(d1) / dtau of that interpolant (for the extension's term of D2b) and
        # d ln(d1) / dLk (dtau/dLk of the piecewise-linear Lk): the state torque is then
        # exactly (1/2 pi) dG/dLk of eq. (D2) as evaluated here
        dlnchi = np.where(inside, d1_tau / np.where(pos, d1, 1.0), 0.0)
        dlnd1 = dlnchi * dtau / np.where(rising, dLk, np.inf)
        d1 = np.where(inside, np.maximum(d1, 1e-12), 1.0)
        # eq. (D2c): the weight fades to zero at tau_edge (EDGE_STEPS)
        x = (ts - T["tau_edge"]) * dx_dtau + 1.0
        inside = inside & (x < 1.0)
        xs = np.where(inside, np.clip(x, 0.0, None), 0.0)
        ln_s = -xs * xs / (1.0 - xs)
        G = Fs + TWO_PI * ts * target[None, :] + 0.5 * kT * np.log(d1) - kT * ln_s
        lw = np.where(inside, lnW[lo:hi, None] - G / kT, -np.inf)
        fading = xs > 0.0  # inside the fade (p_edge)
        return jj, frac, inside, ts, dlnd1, d1, dlnchi, fading, lw  # lw last: g[-1] below

    # the states are ordered by n; blocks of n beyond the weight's peak fall off
    # geometrically (each further domain pays its end loop), so the blocks are taken in
    # order of n and the rest skipped once two successive blocks are below PRUNE at every
    # point (an upper bound: the normaliser only grows as blocks are added): those states
    # would be pruned below anyway
    starts = np.flatnonzero(np.diff(n_all, prepend=-1.0) != 0)
    ends = np.append(starts[1:], n_all.size)
    groups: list[tuple[np.ndarray, ...]] = []
    block_top: list[np.ndarray] = []  # each block's largest ln weight at every point
    top = np.full(U, -np.inf)
    ln_prune = math.log(PRUNE)
    i = 0
    take = max(int(np.searchsorted(n_all[starts], PRUNE_FIRST_N, side="right")), 2)
    while i < starts.size:
        k_end = min(i + take, starts.size)
        g = weights(int(starts[i]), int(ends[k_end - 1]))
        groups.append(g)
        block_top += [g[-1][starts[k] - starts[i]:ends[k] - starts[i]].max(axis=0)
                      for k in range(i, k_end)]
        top = np.maximum(top, block_top[-1] if k_end - i == 1 else g[-1].max(axis=0))
        i = k_end
        if i >= starts.size:
            break
        ref = np.where(np.isfinite(top), top, 0.0)
        b1, b2 = (float(np.max(block_top[k] - ref)) for k in (i - 1, i - 2))
        if b1 < ln_prune and b2 < ln_prune and b1 < b2:
            break
        # the blocks the geometric fall-off needs to get below PRUNE, and one to check
        take = (max(math.ceil((ln_prune - b1) / (b1 - b2)), 0) + 2
                if math.isfinite(b1) and math.isfinite(b2) and b1 < b2 else 1)
    jj, frac, inside, ts, dlnd1, chi, dlnchi, fading, lw = (np.concatenate(v)
                                                            for v in zip(*groups))
    rows_used = lw.shape[0]
    n, Lp = n_all[:rows_used], Lp_all[:rows_used]
    lfree, cell_lo, cell_hi = lfree[:rows_used], cell_lo[:rows_used], cell_hi[:rows_used]
    lnW_keep = lnW[:rows_used]

    def lin(xa: np.ndarray, xb: np.ndarray | None = None, xc: np.ndarray | None = None,
            nodes: bool = False, pair: bool = False):  # type: ignore[no-untyped-def]
        """xa + Lp xb + n xc of every state, at its node jj (nodes), at jj and jj + 1 (pair)
        or interpolated at tau*."""
        if xb is None or xc is None:
            t0 = xa[jj]
            return t0 if nodes else t0 + frac * (xa[jj + 1] - t0)
        LL_, nn_ = Lp[:, None], n[:, None]
        t0 = xa[jj] + LL_ * xb[jj] + nn_ * xc[jj]
        if nodes:
            return t0
        j1 = jj + 1
        t1 = xa[j1] + LL_ * xb[j1] + nn_ * xc[j1]
        return (t0, t1) if pair else t0 + frac * (t1 - t0)

    ok = np.isfinite(top)  # top: the largest ln weight at each point, from the blocks above
    top_safe = np.where(ok, top, 0.0)
    w = np.exp(lw - top_safe[None, :])
    Z = w.sum(axis=0)
    P = w / np.where(Z > 0, Z, 1.0)[None, :]
    # drop the states with negligible weight at every point (P < PRUNE; lost mass < R PRUNE)
    keep = P.max(axis=1) > PRUNE
    P, frac, jj, inside, ts = P[keep], frac[keep], jj[keep], inside[keep], ts[keep]
    dlnd1, chi, dlnchi = dlnd1[keep], chi[keep], dlnchi[keep]
    fading = fading[keep]
    n, Lp, lfree, cell_lo, cell_hi = n[keep], Lp[keep], lfree[keep], cell_lo[keep], cell_hi[keep]
    lnW_k = lnW_keep[keep]
    nn, LL = n[:, None], Lp[:, None]
    # state torque (1/2pi) dG/dLk: tau* + (kT/4 pi) d ln(dLk/dtau)/dLk, i.e.
    # tau* + (kT/4 pi) Lk''/Lk'^2 with the derivatives of the tables' interpolants
    # (the fade of eq. D2c is a window on the weights, as the hard cut at the last node
    # was: the states' torques and extensions do not carry its derivatives)
    torque_state = np.where(inside, ts + kT / (2.0 * TWO_PI) * dlnd1, 0.0)
    # per-state extension (-dF_tau/dF at tau*) and its thermal variance kT d ext / dF
    ell_s = lin(T["loop_length"])
    curl_ext: np.ndarray | float = 0.0
    if p.end_loop == "instanton":
        # the node Lp = 0 of n = 1 holds the curl and the domains' first half cell: the
        # curl's share of it has the measure's extension kT/(2F) (one 1/lambda), the rest
        # the domains' (eq. D7)
        at0 = (n == 1) & (Lp == 0)
        share = np.zeros(n.size)
        share[at0] = np.exp(_ln_curl(lfree[at0], lam, p) - lnW_k[at0])
        curl_ext = (share[:, None] * kT * (0.5 * MEASURE_LAMBDA_POWER - 0.5
                                           + (NECK_POWER if p.neck else 0.0)) / F)
    ext_s = (lin(T["aF"], T["bF"], T["cF"])
             - curl_ext
             + kT * nn * ((0.5 * MEASURE_LAMBDA_POWER + (NECK_POWER if p.neck else 0.0)) / F
                          + (nn + 1) * LOOP_CUT_S1[0] * lam
                          / (F * np.maximum(lfree[:, None], 1e-9))))
    # eq. (D2b): the Gaussian term's partner, -(kT/2) d ln chi / dF at fixed dLk,
    # chi = dLk/dtau at tau*: d tau*/dF = -Lk_F / chi, so
    # -(kT/2) [chi_F - chi' Lk_F / chi] / chi (Lk_F, chi_F at fixed tau: _prepared)
    lk_F = lin(T["a_F"], T["b_F"], T["c_F"])
    chi_F = lin(T["da_F"], T["db_F"], T["dc_F"])
    ext_s = ext_s - 0.5 * kT * (chi_F / chi - dlnchi * lk_F / chi)
    ext_s = np.where(inside, ext_s, 0.0)
    # the stretched, fluctuating length: without the end loops (the three-region term), or,
    # with the chain's end loop of eq. (D7), whose weight is relative to the straight chain
    # over its own contour, without the superhelices only
    ls = p.length - LL - (nn * ell_s if p.end_loop != "instanton" else 0.0)
    dzeta = lin(T["dzeta_dF"])
    var_in = kT * np.maximum(ls, 0.0) * dzeta
    ext = (P * ext_s).sum(axis=0)
    var = (P * (var_in + ext_s**2)).sum(axis=0) - ext**2
    torque = (P * torque_state).sum(axis=0)
    division = {}
    if with_division:
        # the linking number's division (turns): twist, stretched-part writhe, superhelices,
        # loops
        lk_tw = ts * p.length / (TWO_PI * p.twist_modulus)
        lk_p = LL * lin(T["w_p"])
        lk_loop = (nn * lin(T["c"]) if p.end_loop == "instanton" else
                   nn * (lin(T["w_loop"]) + lin(T["dlength_dtau"]) * (F + lin(T["f_s"])) / TWO_PI))
        lk_s = ls * lin(T["w_s"]) + lin(T["w_end"])
        division = {k: np.where(ok, (P * v).sum(axis=0), np.nan) for k, v in
                    (("twist_turns", lk_tw), ("writhe_stretched_turns", lk_s),
                     ("writhe_plectoneme_turns", lk_p), ("writhe_loops_turns", lk_loop))}
    # buckled as the simulation's detector sees it (docs/models.md, "What counts as
    # buckled"): a domain is detected when its contour, end loop included, reaches
    # p.detect_min_contour; the division of Lp among the n domains is uniform (W_n)
    thr_s = lin(T["detect_threshold"]) if p.detector == "fluctuating" else None
    q, nd_det, contour_det = detected_domains(n, Lp, ell_s, p.detect_min_contour,
                                              (cell_lo, cell_hi), p.detector, thr_s)
    q = np.where(inside, q, 0.0)
    p_b = (P * q).sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        ext_b = (P * q * ext_s).sum(axis=0) / p_b
        ext_u = (P * (1.0 - q) * ext_s).sum(axis=0) / (1.0 - p_b)
    ext_b = np.where(p_b > 1e-12, ext_b, np.nan)
    ext_u = np.where(1.0 - p_b > 1e-12, ext_u, np.nan)
    G_tot = -kT * (np.log(np.where(ok, Z, 1.0)) + top_safe)
    nan = np.nan
    out = {
        "extension_nm": np.where(ok, ext, nan), "torque_pNnm": np.where(ok, torque, nan),
        "free_energy": np.where(ok, G_tot, nan), "p_buckled": np.where(ok, p_b, nan),
        "mean_domains": np.where(ok, (P * nd_det).sum(axis=0), nan),
        "mean_domains_all": np.where(ok, (P * n[:, None]).sum(axis=0), nan),
        "p_any_domain": np.where(ok, (P * (n[:, None] > 0)).sum(axis=0), nan),
        "detected_contour_nm": np.where(ok, (P * contour_det).sum(axis=0), nan),
        "extension_std_nm": np.where(ok, np.sqrt(np.maximum(var, 0.0)), nan),
        "extension_buckled_nm": np.where(ok, ext_b, nan),
        "extension_unbuckled_nm": np.where(ok, ext_u, nan),
        "superhelix_length_nm": np.where(ok, (P * Lp[:, None]).sum(axis=0), nan),
        "ok": ok, **division,
        "free_lambdas": np.where(ok, (P * lfree[:, None]).sum(axis=0) / lam, nan),
        "p_max_domains": np.where(ok, (P * (n[:, None] >= MAX_DOMAINS)).sum(axis=0), nan),
        "p_edge": np.where(ok, (P * fading).sum(axis=0), nan),
        # eq. (D2e): the stretched part's extension susceptibility d zeta/dF at the states'
        # torques over its value at zero torque, P-weighted (negative: unstable)
        "susceptibility_ratio": np.where(ok, (P * dzeta).sum(axis=0) / float(T["dzeta_dF"][0]),
                                         nan),
        # eq. (D2d): the skewness of each state's linking number at fixed torque,
        # kappa_3 / var^(3/2) = sqrt(kT/2pi) chi' / chi^(3/2) (var = kT chi / 2pi, kappa_3 =
        # (kT/2pi)^2 chi'), P-weighted |.|: the Gaussian step of eq. (D2) needs it small
        "lk_skewness": np.where(ok, (P * np.abs(math.sqrt(kT / TWO_PI) * dlnchi
                                                / np.sqrt(chi))).sum(axis=0), nan),
        # domains whose end loop is beyond the eq.-18 cut's range (its length extrapolated)
        "p_loop_beyond_cut": np.where(
            ok, (P * ((nn > 0) & inside & (ts > 2.0 * float(LOOP_CUT_M[-1])
                                            * math.sqrt(p.bend_modulus * F)))).sum(axis=0), nan),
    }
    # the longest a point may be: the straight state's extension at zero torque (the
    # envelope term of eq. D2b; the fixed-dLk correction adds 0.002-1.2 nm at dLk = 0) plus
    # kT/F (_mark_out_of_range)
    out["_ext_top_nm"] = np.full(turns.shape, float(T["aF"][0]) + kT / F)
    if states:  # for distributions
        out.update({"_P": P, "_ext_state": ext_s, "_var_state": var_in, "_n": n, "_Lp": Lp,
                    "_torque_state": torque_state, "_detected_state": q})
    return out


def extension_distribution(result: Mapping[str, np.ndarray], index: int,
                           bins: np.ndarray) -> np.ndarray:
    """Probability density of the extension at one turns point (mixture of state Gaussians)."""
    P = result["_P"][:, index]
    mu = result["_ext_state"][:, index]
    sd = np.sqrt(np.maximum(result["_var_state"][:, index], 1e-6))
    x = np.asarray(bins, float)[:, None]
    return (P[None, :] * np.exp(-0.5 * ((x - mu[None, :]) / sd[None, :]) ** 2)
            / (sd[None, :] * math.sqrt(TWO_PI))).sum(axis=1)


# ----------------------------------------------------------------------------------------
# the model
# ----------------------------------------------------------------------------------------


@register
class Domains(Model):
    """Plectoneme domains with nucleation, positional entropy and a fluctuating superhelix.

    See the module docstring and docs/models.md ("domains").  Two effective constants:
    ``confinement`` (c, dimensionless) and ``loop_free_energy`` (kT per domain, including
    the prefactor of the neck term).  Options: ``stretched`` ("exact": eq. W1 or the
    discrete chain's table; "moroz-nelson"), ``detector`` ("fluctuating", the default:
    eqs. D5-D6; "superhelix", "lollipop"), ``end_loop`` ("instanton", the default from the
    fourth session of 2026-12-24: eq. D7, the end loop's weight computed on the chain, the
    discrete one for segment_length > 0, the continuum's otherwise; "scaling": the Coyne
    loop's Boltzmann factor with the scaling measure, the default before) and ``neck``
    (None, the default: on with "scaling", off with "instanton", as each was calibrated;
    True: eq. D4, each domain's weight times F l0^2 / (kT lambda), l0 = 1 nm).  Each
    end loop's calibrated constants are its defaults: INSTANTON_CONSTANTS[neck], or
    SCALING_CONFINEMENT and SCALING_LOOP_FREE_ENERGY_KT (also with neck=False, whose own
    calibration was c = 0.580, loop_free_energy = -1.54 kT).
    """

    name = "domains"
    specs = COMMON + (
        # below MIN_DIAMETER_NM the superhelix minimisation degenerates (docs/models.md,
        # "Range": d -> 0 lets r -> 0 with a diverging writhe per length; at d = 0 the
        # curve was flat at 630 nm with 2.5 pN nm of torque from 5 turns on)
        ParamSpec("diameter", 4.0, "nm", MIN_DIAMETER_NM, 20.0,
                  "hard-core diameter d of the strands"),
        ParamSpec("confinement", DEFAULT_CONFINEMENT, "", 0.01, 5.0,
                  "effective constant c of the superhelix confinement free energy"),
        ParamSpec("loop_free_energy", DEFAULT_LOOP_FREE_ENERGY_KT, "kT", -40.0, 40.0,
                  "effective free energy added to each domain (its end loop, and the "
                  "prefactor of its neck contact, eq. D4)"),
        ParamSpec("detect_min_contour", DETECT_MIN_CONTOUR_NM, "nm", 0.0, 1000.0,
                  "a domain counts as buckled when its contour (end loop included) reaches "
                  "this and it has the superhelix the detector needs (detector "
                  "'fluctuating', the default: eq. D6; 'superhelix': >= 12 nm); 0: every "
                  "domain counts; a definition of the observable, not a fitted constant"),
        ParamSpec("segment_length", 0.0, "nm", 0.0, 10.0,
                  "0: the stretched part and the superhelix are the continuum's (DNA); "
                  "b > 0: the simulator's discrete chain of segment b (the stretched part's "
                  "exact transfer matrix, the superhelix of two b-polygons, eqs. P1-P3; "
                  "b / (Kb/kT) in [0.04, 0.1], e.g. 3 nm at Kb = 205), as for comparisons "
                  "with plectoneme simulate"),
    )

    def __init__(self, stretched: str = "exact", detector: str = "fluctuating",
                 neck: bool | None = None, end_loop: str = "instanton",
                 superhelix: str = "polygon"):
        if stretched not in STRETCHED:
            raise ParameterError(f"stretched must be one of {', '.join(STRETCHED)}, "
                                 f"got {stretched!r}")
        if detector not in DETECTORS:
            raise ParameterError(f"detector must be one of {', '.join(DETECTORS)}, "
                                 f"got {detector!r}")
        if end_loop not in END_LOOPS:
            raise ParameterError(f"end_loop must be one of {', '.join(END_LOOPS)}, "
                                 f"got {end_loop!r}")
        if superhelix not in SUPERHELICES:
            raise ParameterError(f"superhelix must be one of {', '.join(SUPERHELICES)}, "
                                 f"got {superhelix!r}")
        if neck is None:  # each end loop with the neck of its calibration
            neck = end_loop == "scaling"
        if neck not in NECKS or not isinstance(neck, bool):
            raise ParameterError(f"neck must be True or False, got {neck!r}")
        self.options: dict[str, Any] = {"stretched": stretched, "detector": detector,
                                        "neck": neck, "end_loop": end_loop,
                                        "superhelix": superhelix}
        # each end loop's own calibrated constants are its specs' defaults (every caller,
        # the fit included, reads the defaults from the specs)
        own = (INSTANTON_CONSTANTS[neck] if end_loop == "instanton" else
               {"confinement": SCALING_CONFINEMENT,
                "loop_free_energy": SCALING_LOOP_FREE_ENERGY_KT})
        if superhelix == "continuum":  # the model before eqs. (P1)-(P3), its calibration
            own = CONTINUUM_SUPERHELIX_CONSTANTS[(end_loop, neck if end_loop == "instanton"
                                                  else True)]
        self.specs = tuple(replace(sp, default=own[sp.name]) if sp.name in own else sp
                           for sp in self.specs)

    def domain_params(self, force: float, params: Mapping[str, object] | None) -> DomainParams:
        p = self.resolve(params)
        check_temperature(p["temperature"])   # > 0 K: a thermal model
        force = check_positive("force", force, "pN")
        kT = KB_PN_NM_PER_K * p["temperature"]
        f_min = MIN_STRETCH * kT * kT / p["bend_modulus"]
        if force < f_min:
            raise ParameterError(
                f"force must be >= {f_min:.3g} pN for the domains model at bend modulus "
                f"{p['bend_modulus']:g} pN nm^2 and {p['temperature']:g} K (Kb F / kT^2 >= "
                f"{MIN_STRETCH:g}: below it the chain is not stretched and the model's "
                f"stretched part does not apply), got {force:g}")
        if force > MAX_FORCE_PN:
            raise ParameterError(
                f"force must be <= {MAX_FORCE_PN:g} pN for the domains model (its end loop, "
                f"the Coyne loop cut at eq. 18, exists up to m = tau / (2 sqrt(Kb F)) = 0.56, "
                f"and at higher forces buckling happens beyond it), got {force:g}")
        lam = math.sqrt(p["bend_modulus"] / force)
        if p["length"] < MIN_LENGTH_LAMBDAS * lam:
            raise ParameterError(
                f"length must be >= {MIN_LENGTH_LAMBDAS:g} lambda = {MIN_LENGTH_LAMBDAS * lam:.0f} nm "
                f"for the domains model at {force:g} pN (lambda = sqrt(Kb/F) = {lam:.1f} nm: a "
                f"shorter molecule has no room for a domain's end loop and the walls' excluded "
                f"zones), got {p['length']:g}")
        b = check_segment_length(p["segment_length"], p["bend_modulus"], kT)
        a_max = stretch_range(b)[1]
        if self.options["stretched"] == "exact" and p["bend_modulus"] * force > a_max * kT * kT:
            # the stretched chain's table ends there (eq. W1, or the discrete chain's): name
            # the force's bound and the temperature's, since a cold chain reaches it first
            f_max = a_max * kT * kT / p["bend_modulus"]
            t_min = math.sqrt(p["bend_modulus"] * force / a_max) / KB_PN_NM_PER_K
            raise ParameterError(
                f"force must be <= {f_max:.3g} pN for the domains model at bend modulus "
                f"{p['bend_modulus']:g} pN nm^2 and {p['temperature']:g} K, or the "
                f"temperature >= {t_min:.3g} K at {force:g} pN (Kb F / kT^2 <= {a_max:g}: the "
                f"stretched chain's table{' of the discrete chain' if b > 0 else ''} ends "
                f"there), got force {force:g} pN at {p['temperature']:g} K")
        if b > 0 and self.options["stretched"] != "exact":
            raise ParameterError("segment_length > 0 (the discrete chain) needs "
                                 "stretched='exact', got stretched='moroz-nelson'")
        return DomainParams(check_positive("force", force, "pN"), p["length"], p["bend_modulus"],
                            p["twist_modulus"], p["temperature"], p["diameter"],
                            p["confinement"], p["loop_free_energy"],
                            p["detect_min_contour"], self.options["stretched"],
                            self.options["detector"], b, self.options["neck"],
                            self.options["end_loop"], self.options["superhelix"])

    def solve(self, force: float, turns: Sequence[float] | np.ndarray,
              params: Mapping[str, object] | None = None,
              with_division: bool = True, states: bool = True) -> dict[str, np.ndarray]:
        t = as_turns(turns)
        return solve(self.domain_params(force, params), t, with_division, states)

    def curve(self, force: float, turns: Sequence[float] | np.ndarray,
              params: Mapping[str, object] | None = None) -> HatCurve:
        t = as_turns(turns)
        force = check_positive("force", force, "pN")  # "2" and numpy scalars, as in every model
        r = dict(self.solve(force, t, params, with_division=False, states=False))
        _mark_out_of_range(r, t, force, self.resolve(params)["bend_modulus"],
                           self.resolve(params)["length"])
        _warn_undetected(r, force, self.resolve(params))
        sign = np.where(t < 0, -1.0, 1.0)
        pb = r["p_buckled"]
        state = ["no-solution" if not o else ("plectoneme" if q >= 0.5 else "straight")
                 for o, q in zip(r["ok"], pb)]
        L = self.resolve(params)["length"]
        tb, jump = _buckling(t, r)
        buck = np.array([s == "plectoneme" for s in state])
        slope, plateau = slope_and_plateau(t, r["extension_nm"], r["torque_pNnm"] * sign, buck, L)
        return HatCurve(force, t, r["extension_nm"], r["torque_pNnm"] * sign, state, tb, jump,
                        slope, plateau, plectoneme_length_nm=r["detected_contour_nm"],
                        free_energy=r["free_energy"], model=self.name,
                        p_buckled=pb, mean_domains=r["mean_domains"],
                        extension_std_nm=r["extension_std_nm"],
                        extension_buckled_nm=r["extension_buckled_nm"],
                        extension_unbuckled_nm=r["extension_unbuckled_nm"])


def _warn_undetected(r: Mapping[str, np.ndarray], force: float,
                     params: Mapping[str, Any]) -> None:
    """Warn where the molecule forms domains that the detector's definition does not see.

    P(buckled) is the simulation's observable (its contact detector, docs/models.md "What
    counts as buckled"): a superhelix wider than about 9 nm (large ``diameter``) has no
    contacts within the detector's 10 nm, so P(buckled) stays near 0 however many domains
    there are; the extension and the torque do not depend on the definition.
    """
    import warnings

    from ..errors import PlectonemeWarning

    if params.get("detect_min_contour", 0.0) <= 0.0:
        return
    nd, pb = np.asarray(r["mean_domains_all"], float), np.asarray(r["p_buckled"], float)
    seen = np.isfinite(nd) & np.isfinite(pb)
    # domains on average at some point, yet hardly ever detected anywhere
    if not np.any(seen & (nd >= 1.0)) or np.nanmax(np.where(seen, pb, 0.0)) >= 0.1:
        return
    warnings.warn(PlectonemeWarning(
        f"domains at F = {force:g} pN: the molecule forms plectoneme domains (mean number up "
        f"to {np.nanmax(np.where(seen, nd, 0.0)):.2g}) that the detector's definition of "
        f"buckled does not see (P(buckled) <= {np.nanmax(np.where(seen, pb, 0.0)):.2g}: at "
        f"diameter {params.get('diameter', float('nan')):g} nm the superhelix has no contacts "
        f"within {DETECTOR_CONTACT_DISTANCE_NM:g} nm), so buckling_turns and the jump are "
        f"not determined; detect_min_contour = 0 counts every domain as buckled"),
        stacklevel=3)


def _mark_out_of_range(r: dict[str, np.ndarray], t: np.ndarray, force: float,
                       bend_modulus: float, length: float = math.inf) -> None:
    """Points without a solution or outside the model's range become no-solution (NaN), with
    one PlectonemeWarning that says which and why (never a silent NaN or a wrong number);
    points kept near the end of the torque range (P_EDGE_WARN < p_edge <= P_EDGE_MAX) get a
    warning of their own.  A last guard: a point whose mean extension is not in (0, L] or
    whose torque has the wrong sign is not a result (the stretched chain's tables beyond
    their smooth range, e.g. the coarse discrete chain near its collapse, scripts/domains_fuzz.py)
    and is reported as such."""
    import warnings

    from ..errors import PlectonemeWarning

    lam = math.sqrt(bend_modulus / force)
    nosol = ~r["ok"]  # no state has a solution: the torque is beyond the range
    short = r["ok"] & ~(r["free_lambdas"] >= MIN_FREE_LAMBDAS)
    capped = r["ok"] & ~short & ~(r["p_max_domains"] <= MAX_DOMAINS_WEIGHT)
    edge = r["ok"] & ~short & ~capped & ~(r["p_edge"] <= P_EDGE_MAX)
    chi_z = r.get("susceptibility_ratio", np.ones(t.shape))
    skewed = r["ok"] & ~short & ~capped & ~edge & ~((r.get("lk_skewness", np.zeros(t.shape))
                                                      <= LK_SKEW_MAX)
                                                     & (chi_z > 0.0)
                                                     & (chi_z <= SUSCEPTIBILITY_RATIO_MAX))
    edge_or_skewed = edge | skewed
    ext_top = r.get("_ext_top_nm", np.full(t.shape, np.inf))
    with np.errstate(invalid="ignore"):
        sane = (np.isfinite(r["extension_nm"]) & (r["extension_nm"] > 0.0)
                & (r["extension_nm"] <= length * (1.0 + 1e-9)) & (r["torque_pNnm"] >= -1e-6)
                & (r["extension_nm"] <= ext_top))
    wrong = r["ok"] & ~short & ~capped & ~edge_or_skewed & ~sane
    near = r["ok"] & ~short & ~capped & ~edge_or_skewed & ~wrong & (r["p_edge"] > P_EDGE_WARN)
    short = short | capped | edge_or_skewed | wrong
    bad = ~r["ok"] | short
    if near.any():  # a warning of its own: these points are kept
        pct = 100 * float(np.max(r["p_edge"][near]))
        warnings.warn(PlectonemeWarning(
            f"domains at F = {force:g} pN: {int(near.sum())} point(s) from "
            f"{float(np.min(np.abs(t[near]))):g} turns put up to {pct:.2g}% of their weight "
            "on states at the end of the stretched state's torque range (eq. D2c): their "
            "results depend on where the range is cut (a thick superhelix, large --diameter, "
            "whose plateau torque nears the stretched state's limit, or the unbuckled state of "
            "a short molecule just past buckling)"), stacklevel=3)
    beyond = r["ok"] & ~short & (np.nan_to_num(r.get("p_loop_beyond_cut", np.zeros(t.shape)))
                                  > P_LOOP_BEYOND_WARN)
    if beyond.any():  # kept, with a warning of their own
        pct = 100 * float(np.max(r["p_loop_beyond_cut"][beyond]))
        warnings.warn(PlectonemeWarning(
            f"domains at F = {force:g} pN: {int(beyond.sum())} point(s) from "
            f"{float(np.min(np.abs(t[beyond]))):g} turns put up to {pct:.3g}% of their weight "
            f"on domains whose torque is beyond m = {float(LOOP_CUT_M[-1]):g} (tau / (2 sqrt(Kb "
            "F))), where the end loop's eq.-18 cut does not exist and its length is continued "
            "linearly from there: these points rest on that extrapolation (high force, a thick "
            "superhelix)"), stacklevel=3)
    if not bad.any():
        return
    skew_max = float(np.max(r["lk_skewness"][skewed])) if skewed.any() else math.nan
    chi_max = float(np.max(np.abs(chi_z[skewed]))) if skewed.any() else math.nan
    ok = r["ok"] & ~short
    for k, v in r.items():
        if not k.startswith("_") and k != "ok" and isinstance(v, np.ndarray) \
                and v.shape == t.shape and v.dtype.kind == "f":
            r[k] = np.where(ok, v, np.nan)
    r["ok"] = ok
    parts = []
    if wrong.any():
        parts.append(f"{int(wrong.sum())} point(s) from {float(np.min(np.abs(t[wrong]))):g} "
                     "turns came out unphysical (mean extension outside (0, L] or more than "
                     "kT/F above the straight chain's at zero turns, or a torque of the wrong "
                     "sign: the stretched chain's table is beyond its smooth range "
                     "there, as for the coarse discrete chain, b/(Kb/kT) near 0.1, at high force)")
    if skewed.any():
        parts.append(f"{int(skewed.sum())} point(s) from {float(np.min(np.abs(t[skewed]))):g} "
                     f"turns have states whose linking number at fixed torque is skewed by more "
                     f"than {LK_SKEW_MAX:g} (up to {skew_max:.2g}; eq. D2d: the Gaussian step "
                     "from fixed torque to fixed turns fails) or whose stretched part's "
                     "extension susceptibility is negative or more than "
                     f"{SUSCEPTIBILITY_RATIO_MAX:g} times its zero-torque value (up to "
                     f"{chi_max:.3g}; eq. D2e: its tangents leave the forward well), as where "
                     "the stretched state nears its torque limit before buckling (high force, "
                     "a thick superhelix)")
    if edge.any():
        parts.append(f"{int(edge.sum())} point(s) from {float(np.min(np.abs(t[edge]))):g} turns "
                     f"put more than {100 * P_EDGE_MAX:g}% of their weight on states at the end "
                     "of the stretched state's torque range (eq. D2c; a thick superhelix, large "
                     "--diameter, whose plateau torque nears the stretched state's limit)")
    if capped.any():
        parts.append(f"{int(capped.sum())} point(s) from {float(np.min(np.abs(t[capped]))):g} "
                     f"turns need more than the model's {MAX_DOMAINS} domains")
    short = short & ~capped & ~edge_or_skewed & ~wrong
    if short.any():
        parts.append(f"{int(short.sum())} point(s) from {float(np.min(np.abs(t[short]))):g} turns "
                     f"leave less than {MIN_FREE_LAMBDAS:g} lambda = "
                     f"{MIN_FREE_LAMBDAS * lam:.0f} nm of stretched chain between the domains "
                     "(the molecule is too short for this force, or nearly all plectoneme)")
    if nosol.any():
        parts.append(f"{int(nosol.sum())} point(s) from {float(np.min(np.abs(t[nosol]))):g} turns "
                     "need a torque beyond the stretched state's range (twisted_wlc.max_torque; "
                     "0.95 x 2 sqrt(Kb F) with stretched='moroz-nelson')")
    warnings.warn(PlectonemeWarning(f"domains at F = {force:g} pN: " + "; ".join(parts)
                                    + ": reported as no-solution"), stacklevel=3)


def _buckling(t: np.ndarray, r: Mapping[str, np.ndarray]) -> tuple[float, float]:
    """buckling_turns and jump_nm by curves.transition_summary on turns >= 0 (NaN if absent)."""
    from ..curves import transition_summary

    sel = t >= 0
    if sel.sum() < 2 or np.any(np.diff(t[sel]) <= 0):
        return math.nan, math.nan
    s = transition_summary(t[sel], r["extension_nm"][sel], r["torque_pNnm"][sel],
                           r["p_buckled"][sel], r["extension_buckled_nm"][sel],
                           r["extension_unbuckled_nm"][sel])
    return s["buckling_turns"], s["jump_nm"]
