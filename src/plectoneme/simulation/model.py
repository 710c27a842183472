"""The discrete twistable worm-like chain under force at fixed linking number.

Energy of a configuration (unit tangents t_0 .. t_{N-1}, segment length b,
L = N b, vertices r_k = b sum_{i<k} t_i), see docs/simulation.md:

    E = sum_{i=0}^{N-2} (Kb / b) (1 - t_i . t_{i+1})          bending
        + (2 pi^2 Kt / L) (dLk - Wr)^2                         twist, integrated out
        - F z_end,  z_end = r_N . z                            force
        + hard core of diameter d (E = inf on overlap)         excluded volume

with t_0 = t_{N-1} = z (surface and bead) and all vertices r_1..r_N at z > 0.
The twist term is the twist energy (Kt / 2L) (2 pi Tw)^2 with Tw = dLk - Wr
(Calugareanu-White-Fuller, Lk = Tw + Wr), minimised over uniformly distributed
twist (Vologodskii & Marko 1997, Biophys. J. 73:123, eq. 3; Moroz & Nelson 1997).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from ..errors import ParameterError
from ..loop_weight import langevin, matched_kappa  # the chain's joint stiffness (core)
from ..params import (
    check_finite,
    check_int,
    check_nonnegative,
    check_positive,
    check_temperature,
)
from ..units import DEFAULT_BEND_MODULUS, DEFAULT_TEMPERATURE, DEFAULT_TWIST_MODULUS, KB_PN_NM_PER_K
from . import kernels as _k

WRITHE_METHODS = ("gauss", "fuller")
#: "matched": the discrete bending constant is chosen so that the chain's bending
#: persistence length equals Kb/kT exactly (default); "cosine": (Kb/b)(1 - cos theta),
#: whose persistence length is -b / ln(coth k - 1/k) < Kb/kT (k = Kb/(b kT))
BENDING_FORMS = ("matched", "cosine")
#: "turns": fixed linking number (magnetic tweezers with a fixed magnet); "torque":
#: constant torque (a freely rotating bead under a torque); "trap": a torsional spring of
#: stiffness ``trap_stiffness`` to the bead at trap angle ``turns`` (magnetic torque tweezers)
ENSEMBLES = ("turns", "torque", "trap")


def persistence_length(kappa: float, segment_length: float) -> float:
    """Bending persistence length -b / ln <cos theta> (nm) of the discrete chain with energy
    kappa kT (1 - cos theta) per joint: <t_i . t_{i+k}> = <cos theta>^k exactly (the joint
    angles of a free chain are independent)."""
    return -segment_length / math.log(langevin(kappa))


#: relative tolerance for L / b to count as an integer number of segments
_N_TOL = 1e-9


def n_segments(length: float, segment_length: float) -> int:
    """Number of segments N = L / b; refuse if L / b is not an integer (within 1e-9).

    Raises ParameterError naming ``segment_length`` otherwise (the chain length is
    never silently changed).
    """
    length = check_positive("length", length, "nm")
    segment_length = check_positive("segment_length", segment_length, "nm")
    ratio = length / segment_length
    n = round(ratio)
    if n < 4 or abs(ratio - n) > _N_TOL * max(1.0, ratio):
        lo = length / max(n, 4)
        raise ParameterError(
            f"segment_length must divide length = {length:g} nm into an integer number >= 4 "
            f"of segments, got segment_length = {segment_length!r} nm (L/b = {ratio:.10g}; "
            f"e.g. use {lo:.10g} nm)"
        )
    return n


@dataclass(frozen=True)
class ChainModel:
    """Parameters of the simulated chain and of one (F, dLk) point.

    Attributes
    ----------
    force : F in pN (> 0).
    turns : dLk, the imposed excess linking number in turns (finite).
    length : L = N b in nm (default 750).
    segment_length : b in nm (default 3.0; must divide L; physically sensible
        2.5-3.5 nm for DNA, any positive value is accepted).
    bend_modulus, twist_modulus : Kb, Kt in pN nm^2 (defaults 205, 431).
    temperature : T in K (> 0; default 300).
    diameter : hard-core diameter d in nm (default 4; 0 switches excluded volume off).
    writhe : "fuller" (default: writhe changes from Fuller's theorem, O(1) per move with
        the pole on the rotation axis, else O(k) with the pole z, else the exact Gauss
        change, each used only where provably exact; every move is tested for strand
        passages, and an exact check at every block end redoes the block with the Gauss
        kernel should the running writhe ever be off; same Metropolis decisions as
        "gauss") or "gauss" (exact Klenin-Langowski double sum, incremental O(kN) per
        move).
    surface : keep all vertices r_1 .. r_N at z > 0 (the impenetrable surface;
        default True; False only for tests of the move set against the phantom chain).
    bead_wall : keep all vertices r_0 .. r_{N-1} below the end, z < z_N (the bead: a
        magnetic bead of radius 0.5-1.5 um is a wall on the scale of a plectoneme, so the
        chain can neither climb above its attachment point nor wind around the closing
        ray; default True. False is the model without a bead, in which the chain does
        climb above z_N and wind around the ray at 10-11 turns, 2 pN).
    """

    force: float
    turns: float = 0.0
    length: float = 750.0
    segment_length: float = 3.0
    bend_modulus: float = DEFAULT_BEND_MODULUS
    twist_modulus: float = DEFAULT_TWIST_MODULUS
    temperature: float = DEFAULT_TEMPERATURE
    diameter: float = 4.0
    writhe: str = "fuller"
    surface: bool = True
    bead_wall: bool = True
    bending: str = "matched"
    ensemble: str = "turns"
    torque_pNnm: float = 0.0
    trap_stiffness: float = 0.0
    excluded_neighbours: int | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "force", check_positive("force", self.force, "pN"))
        set_(self, "turns", check_finite("turns", self.turns, "turns"))
        set_(self, "length", check_positive("length", self.length, "nm"))
        set_(self, "segment_length", check_positive("segment_length", self.segment_length, "nm"))
        set_(self, "bend_modulus", check_positive("bend_modulus", self.bend_modulus, "pN nm^2"))
        set_(self, "twist_modulus", check_positive("twist_modulus", self.twist_modulus, "pN nm^2"))
        set_(self, "temperature", check_temperature(self.temperature))
        set_(self, "diameter", check_nonnegative("diameter", self.diameter, "nm"))
        if self.diameter >= self.segment_length * 8:
            raise ParameterError(
                f"diameter must lie in [0, {8 * self.segment_length:g}) nm (8 segment lengths), "
                f"got {self.diameter!r}"
            )
        if not isinstance(self.surface, bool):
            raise ParameterError(f"surface must be True or False, got {self.surface!r}")
        if not isinstance(self.bead_wall, bool):
            raise ParameterError(f"bead_wall must be True or False, got {self.bead_wall!r}")
        if self.writhe not in WRITHE_METHODS:
            raise ParameterError(f"writhe must be one of {WRITHE_METHODS}, got {self.writhe!r}")
        if self.bending not in BENDING_FORMS:
            raise ParameterError(f"bending must be one of {BENDING_FORMS}, got {self.bending!r}")
        if self.ensemble not in ENSEMBLES:
            raise ParameterError(f"ensemble must be one of {ENSEMBLES}, got {self.ensemble!r}")
        set_(self, "torque_pNnm", check_finite("torque_pNnm", self.torque_pNnm, "pN nm"))
        set_(self, "trap_stiffness",
             check_nonnegative("trap_stiffness", self.trap_stiffness, "pN nm/rad"))
        if self.ensemble == "trap" and self.trap_stiffness == 0.0:
            raise ParameterError("trap_stiffness must be > 0 pN nm/rad for ensemble 'trap' "
                                 "(use ensemble 'torque' for k -> 0)")
        if self.ensemble != "torque" and self.torque_pNnm != 0.0:
            raise ParameterError("torque_pNnm is the imposed torque of ensemble 'torque'; "
                                 f"it must be 0 for ensemble {self.ensemble!r}")
        if self.excluded_neighbours is not None:
            # segments k, k + m are (m - 1) b apart on the straight chain: fewer exempt
            # pairs than ceil(d / b) would make even the straight chain overlap
            lo = math.ceil(self.diameter / self.segment_length - 1e-12) if self.diameter else 1
            set_(self, "excluded_neighbours",
                 check_int("excluded_neighbours", self.excluded_neighbours, max(lo, 1)))
        n_segments(self.length, self.segment_length)

    # derived quantities ------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of segments N."""
        return n_segments(self.length, self.segment_length)

    @property
    def kT(self) -> float:
        """Thermal energy kB T in pN nm."""
        return KB_PN_NM_PER_K * self.temperature

    @property
    def n_excluded_neighbours(self) -> int:
        """Segments k, l interact by hard core only if |k - l| > ceil(d / b) (or the given
        ``excluded_neighbours``, to measure the effect of the exempt pairs)."""
        if self.diameter == 0.0:
            return self.n
        if self.excluded_neighbours is not None:
            return self.excluded_neighbours
        return math.ceil(self.diameter / self.segment_length - 1e-12)

    @property
    def kappa(self) -> float:
        """Joint stiffness in kT: E_bend = kappa kT sum (1 - t_i . t_{i+1}).

        "matched": the kappa whose discrete persistence length -b/ln(coth k - 1/k) equals
        Kb/kT (:func:`matched_kappa`); "cosine": Kb / (b kT).
        """
        if self.bending == "cosine":
            return self.bend_modulus / (self.segment_length * self.kT)
        return matched_kappa(self.bend_modulus / self.kT, self.segment_length)

    @property
    def effective_bend_modulus(self) -> float:
        """kappa b kT (pN nm^2): the Kb of the cosine form with the same joint stiffness."""
        return self.kappa * self.segment_length * self.kT

    @property
    def twist_stiffness(self) -> float:
        """Kt / L (pN nm/rad): torsional stiffness of the molecule's twist."""
        return self.twist_modulus / self.length

    @property
    def series_stiffness(self) -> float:
        """Stiffness (pN nm/rad) of the twist in series with the trap (ensemble 'trap'),
        Kt/L for fixed turns; the constant-torque ensemble has none (0)."""
        kt = self.twist_stiffness
        if self.ensemble == "turns":
            return kt
        if self.ensemble == "trap":
            k = self.trap_stiffness
            return kt * k / (kt + k)
        return 0.0

    def twist_coefficient(self) -> float:
        """2 pi^2 k_s in pN nm per turn^2: E_tw = coefficient (dLk - Wr)^2 - 2 pi tau Wr.

        k_s = Kt / L at fixed turns (the twist energy (Kt/2L)(2 pi Tw)^2, Tw = dLk - Wr);
        with a torsional trap of stiffness k to the bead at angle dLk the bead angle n is
        Gaussian given Wr and integrates out exactly, leaving the two springs in series,
        k_s = (Kt/L) k / (Kt/L + k); at constant torque tau the bead angle integrates out
        to the linear term -2 pi tau Wr (+ a constant) and k_s = 0.
        """
        return 2.0 * math.pi**2 * self.series_stiffness

    def linear_twist_coefficient(self) -> float:
        """2 pi tau (pN nm per turn): the constant-torque term -2 pi tau Wr (0 otherwise)."""
        return 2.0 * math.pi * self.torque_pNnm if self.ensemble == "torque" else 0.0

    def torque(self, writhe_turns: float) -> float:
        """Torque (pN nm) given the writhe: the twist torque 2 pi (Kt/L)(dLk - Wr) at fixed
        turns; the trap readout 2 pi k_s (dLk - Wr) = k 2 pi (dLk - <n | Wr>) in a trap; the
        imposed torque at constant torque."""
        if self.ensemble == "torque":
            return self.torque_pNnm
        return 2.0 * math.pi * self.series_stiffness * (self.turns - writhe_turns)

    def bead_turns(self, writhe_turns: float) -> float:
        """Mean bead rotation <n> (turns) given the writhe: Lk = Tw + Wr with the twist
        Tw = tau L / (2 pi Kt) carried by the torque (dLk itself at fixed turns)."""
        if self.ensemble == "turns":
            return self.turns
        tau = self.torque(writhe_turns)
        return writhe_turns + tau / (2.0 * math.pi * self.twist_stiffness)

    def to_dict(self) -> dict:
        return asdict(self)

    # energies ------------------------------------------------------------------
    def energy_terms(self, pos: np.ndarray) -> dict[str, float]:
        """Energy terms (pN nm) of a configuration given by its vertices (N+1, 3).

        Returns bending, twist, force, total and ``overlap`` (True if the hard core,
        the surface z > 0 or the bead wall z < z_N is violated, i.e. the energy is
        infinite).
        """
        pos = check_configuration(pos, self)
        t = np.diff(pos, axis=0) / self.segment_length
        cos = np.einsum("ij,ij->i", t[:-1], t[1:])
        e_bend = float(self.kappa * self.kT * np.sum(1.0 - cos))
        wr = writhe(pos, "gauss")
        e_tw = (self.twist_coefficient() * (self.turns - wr) ** 2
                - self.linear_twist_coefficient() * wr)
        e_f = -self.force * float(pos[-1, 2])
        overlap = bool(self.surface and np.any(pos[1:, 2] <= 0.0))
        overlap = overlap or bool(self.bead_wall and np.any(pos[:-1, 2] >= pos[-1, 2]))
        if self.diameter > 0:
            dmin = _k._min_nonlocal_distance(pos, self.n_excluded_neighbours)
            overlap = overlap or dmin < self.diameter
        return {
            "bending": e_bend,
            "twist": e_tw,
            "force": e_f,
            "total": e_bend + e_tw + e_f,
            "writhe_turns": wr,
            "overlap": overlap,
        }


def straight_chain(n: int, segment_length: float) -> np.ndarray:
    """Vertices (n+1, 3) of the straight chain along +z starting at the origin."""
    n = check_int("n", n, 4)
    b = check_positive("segment_length", segment_length, "nm")
    pos = np.zeros((n + 1, 3))
    pos[:, 2] = b * np.arange(n + 1)
    return pos


def check_configuration(pos, model: ChainModel | None = None, *, tol: float = 1e-8) -> np.ndarray:
    """Validate a configuration (N+1, 3): finite, equal segment lengths, tweezers ends."""
    pos = np.ascontiguousarray(pos, dtype=float)
    if pos.ndim != 2 or pos.shape[1] != 3 or pos.shape[0] < 5:
        raise ParameterError(f"pos must have shape (N+1, 3) with N >= 4, got {pos.shape}")
    if not np.all(np.isfinite(pos)):
        raise ParameterError("pos must be finite (no NaN/inf)")
    seg = np.diff(pos, axis=0)
    lengths = np.linalg.norm(seg, axis=1)
    b = lengths[0]
    if model is not None:
        if pos.shape[0] - 1 != model.n:
            raise ParameterError(f"pos must have N+1 = {model.n + 1} rows, got {pos.shape[0]}")
        b = model.segment_length
    if np.max(np.abs(lengths - b)) > tol * max(b, 1.0):
        raise ParameterError("pos must have all segment lengths equal to segment_length")
    return pos


def writhe(pos, method: str = "gauss") -> float:
    """Writhe (turns) of an open chain closed at infinity along -z and +z.

    ``pos`` are the vertices (N+1, 3) of a chain whose first and last segments
    are along +z (the tweezers geometry; they are prolonged into semi-infinite
    rays). ``method``: "gauss" = exact double sum (Klenin & Langowski 2000),
    "fuller" = Fuller's single sum relative to z, recomputed exactly (Gauss) if a
    tangent lies within 1e-6 rad of -z (where Fuller's formula is singular).
    Fuller's value differs from the exact one by an even integer when the chain
    is not deformable to the straight line without a tangent passing through -z;
    use "gauss" for such chains.
    """
    if method not in WRITHE_METHODS:
        raise ParameterError(f"method must be one of {WRITHE_METHODS}, got {method!r}")
    pos = check_configuration(pos)
    t = np.diff(pos, axis=0)
    t /= np.linalg.norm(t, axis=1)[:, None]
    if not (np.allclose(t[0], [0, 0, 1], atol=1e-9) and np.allclose(t[-1], [0, 0, 1], atol=1e-9)):
        raise ParameterError("pos must have first and last segments along +z (tweezers geometry)")
    if method == "fuller":
        if np.min(1.0 + t[:, 2]) < 0.5e-12:
            return float(_k._writhe_gauss(pos))
        return float(_k._writhe_fuller(np.ascontiguousarray(t)))
    return float(_k._writhe_gauss(pos))


def writhe_closed(pos) -> float:
    """Exact writhe (turns) of the closed polygon through the vertices ``pos`` (M, 3).

    Sum of Klenin & Langowski (2000) pair terms over all non-adjacent segment
    pairs of the closed polygon (the last vertex is joined to the first).
    """
    pos = np.ascontiguousarray(pos, dtype=float)
    if pos.ndim != 2 or pos.shape[1] != 3 or pos.shape[0] < 3:
        raise ParameterError(f"pos must have shape (M, 3) with M >= 3, got {pos.shape}")
    if not np.all(np.isfinite(pos)):
        raise ParameterError("pos must be finite (no NaN/inf)")
    return float(_writhe_closed_kernel(pos))


@_k.njit(cache=True)
def _writhe_closed_kernel(pos):
    m = pos.shape[0]
    total = 0.0
    for k in range(m):
        for l in range(k + 2, m):
            if k == 0 and l == m - 1:
                continue  # adjacent through the closing segment
            total += _k._omega_seg(pos[k], pos[(k + 1) % m], pos[l], pos[(l + 1) % m])
    return total / _k.TWO_PI
