"""Section 2: post-buckled shapes of a finite rod with clamped ends along the force.

A rod of length L with Z'(+-L/2) = 1 (eq. 11) on the z2 = 1 family buckles into one
loop (branch n = 1) or 2n - 1 half-waves.  For given F, M3, L and n we solve eq. (12)
for z1, z3 and evaluate the end-to-end extension (eq. 13) and zeta = extension / L.

Two readings of eq. (12) (see docs/paper-notes.md, "Elliptic argument"):

* ``"exact"`` (default): c L / (2 lambda) = (2n - 1) K(k), c = sqrt((z3 - z1)/2), which is
  what the first integral lambda^2 z'^2 = 2 (z - z1)(1 - z)(z3 - z) requires;
  extension = z3 L - 4 c lambda (2n - 1) E(k).
* ``"paper"``: L / (2 lambda) = (2n - 1) K(k) as printed; extension
  = z3 L - 2 lambda (z3 - z1)(2n - 1) E(k) (eq. 13 with the printed argument).

In both, M3 lambda / Kb = sqrt((1 + z1)(1 + z3)) and k^2 = (1 - z1) / (z3 - z1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq, minimize_scalar

from . import elliptic
from .errors import NoSolutionError, ParameterError
from .kirchhoff import RodSolution, check_reading
from .params import RodModuli, check_finite, check_force, check_int, check_length

FloatArray = NDArray[np.float64]

#: largest z3 - 1 admitted on the exact reading.  Eq. (13)'s extension is the difference of
#: two terms of size z3 L; the inverse of c K(k) is good to ~2e-11 relative, so beyond
#: z3 - 1 = 1e4 the cancellation leaves more than ~1e-6 L of error (L = 100 nm, F = 1 pN:
#: branch 1000 gave -0.0036 nm, branch 30000 482 nm, branch 100000 -3.9e5 nm).
MAX_Z3M1 = 1e4
#: largest number of centerline points (memory: 32 bytes each)
MAX_CENTERLINE_POINTS = 1_000_000


def max_branch(force: float, length: float, moduli: RodModuli | None = None) -> int:
    """Largest branch n whose exact-reading solution is accurate (z3 - 1 <= MAX_Z3M1).

    Along branch n, z3 - 1 is at least about 2 ((2n - 1) pi lambda / L)^2 (its value at the
    top of the branch, eq. 12 with k -> 0), so n <= ((L / (pi lambda)) sqrt(MAX_Z3M1 / 2) + 1) / 2.
    """
    moduli = moduli or RodModuli()
    lam = math.sqrt(moduli.bend_modulus / check_force(force))
    j_max = check_length(length) / (math.pi * lam) * math.sqrt(0.5 * MAX_Z3M1)
    return max(1, math.floor(0.5 * (j_max + 1.0)))


@dataclass(frozen=True)
class BuckledState:
    """One post-buckled configuration (eqs. 11-13).

    Lengths nm, force pN, torque pN nm.  ``z3m1`` is z3 - 1 at full precision and
    ``p`` = 1 - k^2.
    """

    force: float
    torque: float
    length: float
    branch: int
    reading: str
    z1: float
    z3m1: float
    p: float
    moduli: RodModuli = field(default_factory=RodModuli)

    @property
    def z3(self) -> float:
        return 1.0 + self.z3m1

    @property
    def k2(self) -> float:
        return 1.0 - self.p

    @property
    def lam(self) -> float:
        return math.sqrt(self.moduli.bend_modulus / self.force)

    @property
    def extension(self) -> float:
        """Z(L/2) - Z(-L/2) in nm (eq. 13, reading-dependent)."""
        return _extension(self.z1, self.z3m1, self.p, self.length, self.lam, self.branch,
                          self.reading)

    @property
    def zeta(self) -> float:
        """Relative extension zeta = (Z(L/2) - Z(-L/2)) / L (Figure 2)."""
        return self.extension / self.length

    @property
    def scaled_torque(self) -> float:
        """M3 / (2 sqrt(Kb F)), the abscissa of Figures 2-3."""
        return self.torque / (2.0 * math.sqrt(self.moduli.bend_modulus * self.force))

    def solution(self) -> RodSolution:
        """The rod solution on s in [-L/2, L/2] (exact reading: a true equilibrium)."""
        return RodSolution(self.z1, self.z3m1, self.force, self.moduli, self.reading)

    def centerline(self, n_points: int = 401) -> FloatArray:
        """Centerline (n_points, 4): columns s, X, Y, Z in nm (exact reading only)."""
        n_points = check_int("n_points", n_points, minimum=2)
        if n_points > MAX_CENTERLINE_POINTS:
            raise ParameterError(f"n_points must lie in [2, {MAX_CENTERLINE_POINTS}] (centerline "
                                 f"points), got {n_points!r}")
        sol = self.solution()
        s = np.linspace(-0.5 * self.length, 0.5 * self.length, n_points)
        return np.column_stack([s, sol.position(s)])

    def as_dict(self) -> dict[str, float | int | str]:
        return {
            "force_pN": self.force,
            "torque_pNnm": self.torque,
            "length_nm": self.length,
            "bend_modulus_pNnm2": self.moduli.bend_modulus,
            "twist_modulus_pNnm2": self.moduli.twist_modulus,
            "branch": self.branch,
            "reading": self.reading,
            "z1": self.z1,
            "z3": self.z3,
            "z3_minus_1": self.z3m1,
            "k2": self.k2,
            "lambda_nm": self.lam,
            "zeta": self.zeta,
            "extension_nm": self.extension,
            "scaled_torque": self.scaled_torque,
        }


def _extension(z1: float, z3m1: float, p: float, L: float, lam: float, n: int,
               reading: str) -> float:
    j = 2 * n - 1
    E = elliptic.ellipe_p(p)
    z3mz1 = (1.0 - z1) + z3m1
    if reading == "exact":
        c = math.sqrt(0.5 * z3mz1)
        return (1.0 + z3m1) * L - 4.0 * c * lam * j * E  # eq. (13), exact argument
    return (1.0 + z3m1) * L - 2.0 * lam * z3mz1 * j * E  # eq. (13) as printed


def _state_from_z1(z1: float, ell: float, n: int, reading: str) -> tuple[float, float, float]:
    """(z3 - 1, p, mu) on branch n for given z1 in [-1, 1), ell = L / (2 lambda)."""
    j = 2 * n - 1
    if reading == "exact":
        p = elliptic.k_times_K_inverse(math.sqrt(0.5 * (1.0 - z1)) * ell / j)
    else:
        p = elliptic.K_inverse(ell / j)
    k2 = 1.0 - p
    if k2 <= 0.0:
        raise NoSolutionError("k^2 = 0: the rod is straight")
    z3m1 = (1.0 - z1) * p / k2
    mu = math.sqrt((1.0 + z1) * (2.0 + z3m1))
    return z3m1, p, mu


def _exact_top(ell: float, n: int) -> tuple[float, float]:
    """Limit z1 -> 1 of the exact branch: (z3 - 1, mu) with K -> pi/2."""
    j = 2 * n - 1
    z3m1 = 2.0 * (j * math.pi / (2.0 * ell)) ** 2
    return z3m1, math.sqrt(2.0 * (2.0 + z3m1))


@dataclass(frozen=True)
class TorqueRange:
    """Range of M3 (pN nm) on which branch n of eq. (12) has a buckled solution."""

    min_torque: float
    max_torque: float
    z1_at_max: float


def _setup(force: float, length: float, moduli: RodModuli | None, branch: int, reading: str
           ) -> tuple[RodModuli, float, float, int, float, float, float]:
    """Validated (moduli, F, L, n, lambda, L / (2 lambda), Kb / lambda) for eq. (12)."""
    moduli = moduli or RodModuli()
    force = check_force(force)
    length = check_length(length)
    n = check_int("branch", branch, 1)
    check_reading(reading)
    lam = math.sqrt(moduli.bend_modulus / force)
    if reading == "exact":
        # branch 1 too: at L / lambda below pi sqrt(2 / MAX_Z3M1) even its top has
        # z3 - 1 > MAX_Z3M1 (before, it was always allowed: at 1e-12 pN, 750 nm, zeta = 704
        # and an extension of 527805 nm; at 1e-10 pN a negative one)
        f_min = 2.0 * math.pi**2 * moduli.bend_modulus / (length * length * MAX_Z3M1)
        if force < f_min:
            raise ParameterError(
                f"force must be >= {f_min:.3g} pN at length {length:g} nm and bend modulus "
                f"{moduli.bend_modulus:g} pN nm^2 (exact reading: below, z3 - 1 exceeds "
                f"{MAX_Z3M1:g} on every branch and eq. (13) loses its accuracy to "
                f"cancellation), got {force!r}")
        n_max = max_branch(force, length, moduli)
        if n > n_max:
            raise ParameterError(
                f"branch must lie in [1, {n_max}] at force {force:g} pN, length {length:g} nm "
                f"(exact reading: beyond, z3 - 1 exceeds {MAX_Z3M1:g} and eq. (13) loses its "
                f"accuracy to cancellation), got {branch!r}")
    return moduli, force, length, n, lam, length / (2.0 * lam), moduli.bend_modulus / lam


def torque_range(force: float, length: float, moduli: RodModuli | None = None, branch: int = 1,
                 reading: str = "exact") -> TorqueRange:
    """Torques for which a buckled solution exists: [0, M3_max].

    Paper reading: M3_max = 2 sqrt(Kb F) exactly (at z1 = 1).  Exact reading: M3_max is the
    maximum of sqrt((1 + z1)(1 + z3)) Kb / lambda along the branch; it lies slightly above
    2 sqrt(Kb F) for finite L (at z1 -> 1 it tends to 2 sqrt(Kb F) sqrt(1 + (pi (2n-1) lambda / L)^2)).
    """
    moduli, force, length, n, _lam, ell, scale = _setup(force, length, moduli, branch, reading)
    _check_branch_exists(force, length, moduli, ell, n, reading)
    if reading == "paper":
        return TorqueRange(0.0, 2.0 * scale, 1.0)
    # mu(z1) along the exact branch; find its maximum on [-1, 1].
    grid = np.linspace(-1.0, 1.0, 201)[:-1]
    mus = np.array([_state_from_z1(z, ell, n, reading)[2] for z in grid])
    top = _exact_top(ell, n)[1]
    i = int(np.argmax(mus))
    if top >= mus[i]:
        return TorqueRange(0.0, top * scale, 1.0)
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    res = minimize_scalar(lambda z: -_state_from_z1(z, ell, n, reading)[2], bounds=(lo, hi),
                          method="bounded", options={"xatol": 1e-13})
    return TorqueRange(0.0, -float(res.fun) * scale, float(res.x))


def _up(x: float) -> str:
    """``x`` (> 0) to 6 significant digits, rounded up: a lower bound shown is never below
    the true one ("> 200" for 200.0003 would suggest that 200.0001 works)."""
    text = f"{x:.6g}"
    if float(text) < x:
        exp = math.floor(math.log10(abs(x))) - 5
        text = f"{math.ceil(x / 10.0**exp) * 10.0**exp:.6g}"
    return text


def _branch_condition(force: float, length: float, moduli: RodModuli, ell: float, n: int,
                      reading: str) -> str:
    """"" when branch n exists, else why not: the message names force and length (the
    condition binds them together, with the bending modulus) and the range of each."""
    j = 2 * n - 1
    if reading != "paper" or ell / j > math.pi / 2:
        return ""
    # L / (2 lambda) > (2n - 1) pi / 2 with lambda = sqrt(Kb / F):
    # F > Kb ((2n - 1) pi / L)^2, equivalently L > (2n - 1) pi lambda
    f_min = moduli.bend_modulus * (j * math.pi / length) ** 2
    l_min = j * math.pi * math.sqrt(moduli.bend_modulus / force)
    return (f"force must be > {_up(f_min)} pN at length {length:g} nm, or length > {_up(l_min)} nm "
            f"at force {force:g} pN, for branch {n} on the paper reading of eq. (12) (it needs "
            f"L / (2 lambda) > (2n-1) pi/2 = {j * math.pi / 2:.6g} with lambda = sqrt(Kb / F), "
            f"Kb = {moduli.bend_modulus:g} pN nm^2; here L / (2 lambda) = {ell:.6g}); got force "
            f"{force!r} pN, length {length!r} nm")


def _check_branch_exists(force: float, length: float, moduli: RodModuli, ell: float, n: int,
                         reading: str) -> None:
    why = _branch_condition(force, length, moduli, ell, n, reading)
    if why:
        raise NoSolutionError(why)


def solve_buckled(force: float, torque: float, length: float, moduli: RodModuli | None = None,
                  branch: int = 1, reading: str = "exact") -> BuckledState:
    """Solve eq. (12) for z1, z3 at given F (pN), M3 (pN nm), L (nm) and branch n >= 1.

    Raises :class:`ParameterError` for bad input, including a torque outside the range
    where a buckled solution exists (the message gives the range).  Negative torques are
    handled by symmetry (mirror image: same z1, z3, extension).

    On the exact reading the torque can be non-monotone in z1 just below the top of the
    range; the solution returned is the one on the branch connected to the planar loop
    (the smallest z1 with the given torque).
    """
    moduli, force, length, n, _lam, ell, scale = _setup(force, length, moduli, branch, reading)
    torque = check_finite("torque", torque, "pN nm")
    # bad input, not an equation without solution: the message names force and length,
    # which the condition binds together (before, it said "length: ..." also when the
    # force was the one out of range)
    why = _branch_condition(force, length, moduli, ell, n, reading)
    if why:
        raise ParameterError(why)
    rng = torque_range(force, length, moduli, n, reading)
    M = abs(torque)
    if M > rng.max_torque:
        raise ParameterError(
            f"torque must lie in [-{rng.max_torque:.6g}, {rng.max_torque:.6g}] pN nm for a buckled "
            f"solution at force {force:g} pN, length {length:g} nm, branch {n} "
            f"(reading {reading}); got {torque!r}"
        )
    mu_t = M / scale
    if mu_t == 0.0:
        z1 = -1.0
    elif reading == "paper":
        # closed form: mu^2 = w (2 - p w) / (1 - p), w = 1 + z1 (Section 2)
        p = elliptic.K_inverse(ell / (2 * n - 1))
        w = mu_t**2 * (1.0 - p) / (1.0 + math.sqrt(max(0.0, 1.0 - p * (1.0 - p) * mu_t**2)))
        z1 = min(w - 1.0, 1.0)
    else:
        top_z1 = rng.z1_at_max
        if M == rng.max_torque:
            z1 = top_z1
        else:
            def g(z: float) -> float:
                if z >= 1.0:
                    return _exact_top(ell, n)[1] - mu_t
                return _state_from_z1(z, ell, n, reading)[2] - mu_t
            z1 = brentq(g, -1.0, top_z1, xtol=1e-15, rtol=1e-15, maxiter=300)
    if reading == "exact" and z1 >= 1.0:
        # top of the exact branch: the limit z1 -> 1 (k -> 0), approached from below
        z1 = math.nextafter(1.0, 0.0)
    z3m1, p, _ = _state_from_z1(z1, ell, n, reading)
    return BuckledState(force, torque, length, n, reading, z1, z3m1, p, moduli)


def buckled_branch(force: float, length: float, moduli: RodModuli | None = None, branch: int = 1,
                   reading: str = "exact", n_points: int = 200) -> list[BuckledState]:
    """The whole branch n, parametrised by z1 from -1 to (almost) 1: for Figures 2 and 3."""
    moduli, force, length, n, _lam, ell, scale = _setup(force, length, moduli, branch, reading)
    _check_branch_exists(force, length, moduli, ell, n, reading)
    # cluster points near z1 = 1 where the curves steepen
    t = np.linspace(0.0, 1.0, n_points)
    z1s = -1.0 + 2.0 * np.sin(0.5 * np.pi * t) ** 2
    z1s[-1] = 1.0 - 1e-9
    out = []
    for z1 in z1s:
        z3m1, p, mu = _state_from_z1(float(z1), ell, n, reading)
        out.append(BuckledState(force, mu * scale, length, n, reading, float(z1), z3m1, p, moduli))
    return out
