"""The mixed ensemble of paper footnote 3: a torsional trap between rotation and molecule.

The apparatus rotates by n_a turns; a torsional spring of stiffness k (pN nm / rad) sits
between it and the molecule, whose turns n settle where

    E(n) = G_mol(n) + (k / 2) (2 pi (n_a - n))^2

is lowest (G_mol the molecule's free energy at fixed turns and force).  k -> infinity is
the hard apparatus (n = n_a, fixed turns); k -> 0 at fixed trap torque is the soft one
(fixed torque).  At an interior minimum dG/dn = 2 pi k (2 pi)(n_a - n) / (2 pi): the
molecule's torque equals the trap's when the model's free energy is consistent with its
torque (dG/dn = 2 pi M3), as for marko2007, moroz-nelson and wlc.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence

import numpy as np

from ..curves import HatCurve
from ..errors import ModelConsistencyWarning, ParameterError, PlectonemeWarning
from .base import Model


def trap_curve(model: Model, force: float, applied_turns: Sequence[float] | np.ndarray,
               trap_stiffness: float, params: Mapping[str, object] | None = None,
               step: float = 0.01) -> tuple[HatCurve, np.ndarray]:
    """Hat curve vs the *applied* turns with a torsional trap; also the molecule's turns.

    The molecule's free energy is tabulated on a grid of turns (``step``), the total energy
    minimised on it and refined by a parabola; extension and torque are then the model's at
    the molecule's turns.  ``trap_stiffness`` = inf gives the fixed-turns curve.

    A model whose torque is not (1/2 pi) dG/dn (``model.torque_is_free_energy_derivative``
    False: purohit2008) gets a :class:`~plectoneme.errors.ModelConsistencyWarning`; a model
    without a free energy (``has_free_energy`` False) is refused.
    """
    try:
        k = float(trap_stiffness)
    except (TypeError, ValueError):
        raise ParameterError(f"trap_stiffness must be a number, got {trap_stiffness!r}") from None
    if not (k > 0) or math.isnan(k):
        raise ParameterError(f"trap_stiffness must be > 0 pN nm/rad (inf: fixed turns), got {k!r}")
    if not model.has_free_energy:
        raise ParameterError(f"model {model.name} has no free energy: it cannot be put in a "
                             "torsional trap")
    if not model.torque_is_free_energy_derivative and not math.isinf(k):
        warnings.warn(ModelConsistencyWarning(model.torque_derivative_note or
                                              f"{model.name}: torque != (1/2 pi) dG/dn"),
                      stacklevel=2)
    na = np.asarray(applied_turns, dtype=float)
    if na.ndim != 1 or na.size == 0 or not np.all(np.isfinite(na)):
        raise ParameterError("applied turns must be a non-empty 1-D list of finite numbers")
    if math.isinf(k):
        c = model.curve(force, na, params)
        return c, na.copy()
    lo, hi = min(0.0, float(na.min())) - 1.0, max(0.0, float(na.max())) + 1.0
    grid = np.arange(lo, hi + step, step)
    with warnings.catch_warnings():
        # the tabulation grid's own no-solution points are not the user's: what matters is
        # where the molecule settles (below), whose curve warns for itself
        warnings.simplefilter("ignore", PlectonemeWarning)
        G = model.free_energy(force, grid, params)
    G = np.where(np.isfinite(G), G, np.inf)
    E = G[None, :] + 0.5 * k * (2.0 * math.pi * (na[:, None] - grid[None, :])) ** 2
    j = np.argmin(E, axis=1)
    rows = np.arange(na.size)
    jm, jp = np.clip(j - 1, 0, grid.size - 1), np.clip(j + 1, 0, grid.size - 1)
    e0, em, ep = E[rows, j], E[rows, jm], E[rows, jp]
    with np.errstate(invalid="ignore", divide="ignore"):
        curv = ep - 2 * e0 + em
        ok = (j > 0) & (j < grid.size - 1) & np.isfinite(em) & np.isfinite(ep) & (curv > 0)
        delta = np.where(ok, 0.5 * step * (em - ep) / curv, 0.0)
    n_mol = grid[j] + np.clip(delta, -step, step)
    # an equilibrium of molecule and trap must lie inside the model's range: where the
    # minimum sits at the last turns with a free energy (its neighbour has none) it is the
    # edge of the range, not a balance of torques (before, such points repeated the edge's
    # values: moroz-nelson at 2 pN, k = 10, "straight" at 13.5 nm of 750 from 14 turns on)
    fin = np.isfinite(G)
    edge = ((j == 0) | (j == grid.size - 1) | ~fin[jm] | ~fin[jp] | ~np.isfinite(e0))
    if edge.all():
        with warnings.catch_warnings():
            # no balance anywhere: the model's own warnings for these points are moot
            warnings.simplefilter("ignore", PlectonemeWarning)
            c = model.curve(force, n_mol, params)
        for name, v in vars(c).items():
            if isinstance(v, np.ndarray) and v.shape == na.shape and v.dtype.kind == "f":
                setattr(c, name, np.full(na.shape, np.nan))
        c.state = ["no-solution"] * na.size
    elif edge.any():
        # the model's curve at the balanced points only, with its own warnings (before, they
        # were all suppressed as soon as one point sat at the edge), spread back onto every
        # applied-turns point with NaN and "no-solution" at the edge ones
        inner = model.curve(force, n_mol[~edge], params)
        c = inner
        m = int((~edge).sum())
        for name, v in vars(inner).items():
            if isinstance(v, np.ndarray) and v.shape == (m,):
                full = np.full(na.shape, np.nan if v.dtype.kind == "f" else 0, dtype=v.dtype)
                full[~edge] = v
                setattr(c, name, full)
        states = iter(inner.state)
        c.state = ["no-solution" if e else next(states) for e in edge]
    else:
        c = model.curve(force, n_mol, params)
    if edge.any():
        n_mol = np.where(edge, np.nan, n_mol)
        warnings.warn(PlectonemeWarning(
            f"{model.name} in a torsional trap (k = {k:g} pN nm/rad) at F = {force:g} pN: "
            f"{int(edge.sum())} of {na.size} applied-turns point(s), from "
            f"{float(np.min(np.abs(na[edge]))):g} turns, have no balance of molecule and trap "
            "inside the model's range (the molecule would sit at its end): reported as "
            "no-solution"), stacklevel=2)
    # report against the applied turns
    c.turns = na
    return c, n_mol
