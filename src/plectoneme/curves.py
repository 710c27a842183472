"""Hat curves: extension and torque vs added turns at one force, and their summary.

Shared by every model (``thermal`` for Purohit 2008, ``models`` for the others), so that
"buckling turns", "jump", "post-buckling slope" and "plateau torque" mean the same thing
for all of them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

#: points with extension above this fraction of L enter the post-buckling slope fit
SLOPE_MIN_EXTENSION_FRACTION = 0.1


@dataclass
class HatCurve:
    """Extension (nm) and torque (pN nm) vs added turns at one force (pN).

    Arrays are aligned with ``turns``; NaN where ``state`` is "no-solution".  Summary:
    ``buckling_turns``, ``jump_nm`` (extension lost at buckling; 0 for a continuous
    transition), ``post_buckling_slope_nm_per_turn`` (least squares over buckled points,
    turns >= 0, with extension > 0.1 L), ``plateau_torque_pNnm`` (mean |torque| over those
    points; the torque just after buckling when there are fewer than two).
    """

    force: float
    turns: np.ndarray
    extension_nm: np.ndarray
    torque_pNnm: np.ndarray
    state: list[str]
    buckling_turns: float
    jump_nm: float
    post_buckling_slope_nm_per_turn: float
    plateau_torque_pNnm: float
    plectoneme_length_nm: np.ndarray = field(default_factory=lambda: np.array([]))
    helix_turns: np.ndarray = field(default_factory=lambda: np.array([]))
    z3_minus_1: np.ndarray = field(default_factory=lambda: np.array([]))
    free_energy: np.ndarray = field(default_factory=lambda: np.array([]))
    model: str = "purohit2008"
    #: optional per-point statistics (models that compute them, and the simulation):
    #: probability of the buckled state, mean number of plectoneme domains, standard
    #: deviation of the extension, mean extension of each state (NaN where a state is absent)
    p_buckled: np.ndarray = field(default_factory=lambda: np.array([]))
    mean_domains: np.ndarray = field(default_factory=lambda: np.array([]))
    extension_std_nm: np.ndarray = field(default_factory=lambda: np.array([]))
    extension_buckled_nm: np.ndarray = field(default_factory=lambda: np.array([]))
    extension_unbuckled_nm: np.ndarray = field(default_factory=lambda: np.array([]))

    @property
    def buckled(self) -> np.ndarray:
        return np.array([s == "plectoneme" for s in self.state])

    def transition(self) -> dict[str, float]:
        """The common transition summary (:func:`transition_summary`) of this curve.

        Models that do not compute P(buckled) have P in {0, 1} from their state, and each
        state's extension is the curve's extension where the curve is in that state.
        """
        t = np.asarray(self.turns, float)
        ext = np.asarray(self.extension_nm, float)
        if self.p_buckled.size:
            p = np.asarray(self.p_buckled, float)
        else:
            p = np.where(np.isfinite(ext), self.buckled.astype(float), np.nan)
        eb = self.extension_buckled_nm if self.extension_buckled_nm.size else \
            np.where(p == 1.0, ext, np.nan)
        eu = self.extension_unbuckled_nm if self.extension_unbuckled_nm.size else \
            np.where(p == 0.0, ext, np.nan)
        return transition_summary(t, ext, self.torque_pNnm, p, eb, eu)

    def as_dict(self) -> dict[str, object]:
        d: dict[str, object] = {
            "force_pN": self.force,
            "model": self.model,
            "turns": self.turns.tolist(),
            "extension_nm": self.extension_nm.tolist(),
            "torque_pNnm": self.torque_pNnm.tolist(),
            "buckled": self.buckled.tolist(),
            "state": list(self.state),
        }
        for name in ("plectoneme_length_nm", "helix_turns", "z3_minus_1"):
            arr = getattr(self, name)
            if arr.size:
                d[name] = arr.tolist()
        d.update({
            "buckling_turns": self.buckling_turns,
            "jump_nm": self.jump_nm,
            "post_buckling_slope_nm_per_turn": self.post_buckling_slope_nm_per_turn,
            "plateau_torque_pNnm": self.plateau_torque_pNnm,
        })
        return d


def slope_and_plateau(turns: np.ndarray, extension: np.ndarray, torque: np.ndarray,
                      buckled: np.ndarray, length: float,
                      torque_after_buckling: float = math.nan) -> tuple[float, float]:
    """Post-buckling slope (nm/turn) and plateau torque (pN nm), as defined in HatCurve."""
    sel = buckled & (turns >= 0) & (extension > SLOPE_MIN_EXTENSION_FRACTION * length)
    if sel.sum() >= 2:
        slope = float(np.polyfit(turns[sel], extension[sel], 1)[0])
        return slope, float(np.mean(np.abs(torque[sel])))
    return math.nan, abs(torque_after_buckling)


#: window of the post-buckling fits, in turns after buckling_turns (issue 10, item 4)
PLATEAU_WINDOW_TURNS = (1.0, 6.0)


def _interp_crossing(t: np.ndarray, p: np.ndarray, perr: np.ndarray) -> tuple[float, float, int]:
    """First upward crossing of p = 1/2 between grid points: (turns, error, index of right point).

    Linear interpolation between the bracketing points (p_a < 1/2 <= p_b); the error
    propagates the errors of p_a and p_b. (nan, nan, -1) when p does not cross 1/2.
    """
    for i in range(1, t.size):
        pa, pb = p[i - 1], p[i]
        if np.isfinite(pa) and np.isfinite(pb) and pa < 0.5 <= pb:
            ta, tb = t[i - 1], t[i]
            u = (0.5 - pa) / (pb - pa)
            x = ta + u * (tb - ta)
            # d x / d pa = (tb - ta)(1 - u)/(pb - pa) * (-1) ... magnitudes:
            dpa = (tb - ta) * (1.0 - u) / (pb - pa)
            dpb = (tb - ta) * u / (pb - pa)
            err = math.hypot(dpa * perr[i - 1], dpb * perr[i])
            return float(x), float(err), i
    return math.nan, math.nan, -1


def _state_value_at(t: np.ndarray, y: np.ndarray, yerr: np.ndarray, x: float,
                    side: str) -> tuple[float, float]:
    """A state's mean extension at x: linear through its two grid points nearest to x.

    ``side`` = "below" uses points with t <= ceil-side of the crossing first (the
    unbuckled state lives below buckling), "above" the others; points where the state
    is absent (NaN) are skipped. With one point its value is used; with none, NaN.
    """
    ok = np.isfinite(y)
    if not ok.any():
        return math.nan, math.nan
    idx = np.flatnonzero(ok)
    order = idx[np.argsort(np.abs(t[idx] - x), kind="stable")]
    if order.size == 1:
        return float(y[order[0]]), float(yerr[order[0]])
    i, j = sorted(order[:2], key=lambda k: t[k])
    if t[i] == t[j]:
        return float(y[i]), float(yerr[i])
    w = (x - t[i]) / (t[j] - t[i])
    val = (1.0 - w) * y[i] + w * y[j]
    err = math.hypot((1.0 - w) * yerr[i], w * yerr[j])
    return float(val), float(err)


def _ols_line(x: np.ndarray, y: np.ndarray, s: np.ndarray) -> tuple[float, float]:
    """Slope of the ordinary (unweighted) least-squares line, and its error from the points'.

    The slope is sum_i c_i y_i with c_i = (x_i - mean x) / sum_j (x_j - mean x)^2: the same
    linear functional of the curve for a model (s = 0: exact) and for the simulation.  Its
    error is sqrt(sum_i c_i^2 s_i^2) (independent points); NaN if an s_i is NaN.

    Not weighted by 1 / s^2, and the error not scaled by the line's chi^2: with four
    chains per point the s_i are sample errors with 3 degrees of freedom (1 / s^2 has no
    finite variance), and on a curved post-buckling curve a weighted line's slope is a
    property of the sampling (which points ran longer) rather than of the curve, and the
    scatter about the line is curvature, not noise (docs/domains-history.md, finding 20).
    """
    xm = float(np.mean(x))
    dx = x - xm
    c = dx / float((dx * dx).sum())
    slope = float((c * y).sum())
    if np.any(np.isnan(s)):
        return slope, math.nan
    return slope, math.sqrt(float((c * c * s * s).sum()))


def _plain_mean(y: np.ndarray, s: np.ndarray) -> tuple[float, float]:
    """Mean of y and its error sqrt(sum s_i^2) / n (NaN if an s_i is NaN); unweighted and
    unscaled for the reasons _ols_line gives (the torque rises along the window)."""
    m = float(np.mean(y))
    if np.any(np.isnan(s)):
        return m, math.nan
    return m, math.sqrt(float((s * s).sum())) / y.size


def transition_summary(
    turns, extension_nm, torque_pNnm, p_buckled, extension_buckled_nm,
    extension_unbuckled_nm, *, extension_err_nm=None, torque_err_pNnm=None,
    p_buckled_err=None, extension_buckled_err_nm=None, extension_unbuckled_err_nm=None,
) -> dict[str, float]:
    """Transition quantities of a hat curve, the same code for models and simulation.

    Definitions (issue 10, item 4; docs/simulation.md section "Transition quantities"):

    * ``buckling_turns``: where P(buckled) crosses 1/2 (first upward crossing, linear
      interpolation between the bracketing grid points); not determined (NaN) if P
      does not cross 1/2 on the grid.
    * ``jump_nm``: mean extension of the unbuckled state minus that of the buckled state
      at ``buckling_turns``, each linear through its two grid points nearest to it
      (points where the state is absent are skipped).
    * ``post_buckling_slope_nm_per_turn``: ordinary (unweighted) least-squares line of
      extension vs turns, and ``plateau_torque_pNnm``: plain mean torque, over the points
      with buckling_turns + 1 <= turns <= buckling_turns + 6; NaN with fewer than 3
      points.  Their errors are the points' errors propagated (independent points).
      Until 2026-12-24 (fifth session) both were weighted by 1 / err^2 with the errors
      scaled by sqrt(chi^2/dof): see ``_ols_line`` for why not.
    * ``ext0_nm``: the extension at turns = 0 (NaN if 0 is not on the grid).
    * ``torque_overshoot_pNnm``: the largest mean torque at turns <= buckling_turns + 6
      (the whole grid if buckling is not determined).

    Every quantity comes with ``<name>_err`` (0 for exact model curves, NaN when the
    quantity is not determined or an error it rests on is NaN, i.e. not known). Grids must
    be increasing.
    """
    t = np.asarray(turns, float)
    ext = np.asarray(extension_nm, float)
    tor = np.asarray(torque_pNnm, float)
    p = np.asarray(p_buckled, float)
    eb = np.asarray(extension_buckled_nm, float)
    eu = np.asarray(extension_unbuckled_nm, float)
    n = t.size
    if not all(a.shape == (n,) for a in (ext, tor, p, eb, eu)):
        raise ValueError("turns, extension, torque, p_buckled and state extensions must align")
    if n > 1 and np.any(np.diff(t) <= 0):
        raise ValueError("turns must be strictly increasing")

    def err(a):
        # None: exact (a model's curve); NaN stays NaN (an error that is not known makes
        # the quantity's error unknown, not zero: before, every NaN became 0.0, and a
        # one-chain simulation reported its summary with zero error bars)
        return np.zeros(n) if a is None else np.asarray(a, float)

    ee, te, pe = err(extension_err_nm), err(torque_err_pNnm), err(p_buckled_err)
    ebe, eue = err(extension_buckled_err_nm), err(extension_unbuckled_err_nm)
    nan = math.nan
    out: dict[str, float] = {}
    i0 = np.flatnonzero(t == 0.0)
    out["ext0_nm"] = float(ext[i0[0]]) if i0.size else nan
    out["ext0_nm_err"] = float(ee[i0[0]]) if i0.size else nan
    tb, tb_err, _ = _interp_crossing(t, p, pe)
    out["buckling_turns"], out["buckling_turns_err"] = tb, tb_err
    if math.isfinite(tb):
        vu, su = _state_value_at(t, eu, eue, tb, "below")
        vb, sb = _state_value_at(t, eb, ebe, tb, "above")
        out["jump_nm"] = vu - vb
        out["jump_nm_err"] = math.hypot(su, sb)
        lo, hi = tb + PLATEAU_WINDOW_TURNS[0], tb + PLATEAU_WINDOW_TURNS[1]
        sel = (t >= lo - 1e-9) & (t <= hi + 1e-9) & np.isfinite(ext) & np.isfinite(tor)
        if sel.sum() >= 3:
            slope = _ols_line(t[sel], ext[sel], ee[sel])
            plateau = _plain_mean(tor[sel], te[sel])
            out["post_buckling_slope_nm_per_turn"] = slope[0]
            out["post_buckling_slope_nm_per_turn_err"] = slope[1]
            out["plateau_torque_pNnm"], out["plateau_torque_pNnm_err"] = plateau
        else:
            out["post_buckling_slope_nm_per_turn"] = out["post_buckling_slope_nm_per_turn_err"] = nan
            out["plateau_torque_pNnm"] = out["plateau_torque_pNnm_err"] = nan
        win = (t <= hi + 1e-9) & np.isfinite(tor)
    else:
        for k in ("jump_nm", "post_buckling_slope_nm_per_turn", "plateau_torque_pNnm"):
            out[k] = out[k + "_err"] = nan
        win = np.isfinite(tor)
    if win.any():
        i_max = int(np.flatnonzero(win)[np.argmax(tor[win])])
        out["torque_overshoot_pNnm"] = float(tor[i_max])
        out["torque_overshoot_pNnm_err"] = float(te[i_max])
    else:
        out["torque_overshoot_pNnm"] = out["torque_overshoot_pNnm_err"] = nan
    return out


#: the names of :func:`transition_summary`'s quantities, in table order
TRANSITION_QUANTITIES = ("ext0_nm", "buckling_turns", "jump_nm", "post_buckling_slope_nm_per_turn",
                         "plateau_torque_pNnm", "torque_overshoot_pNnm")


#: fewest points a post-buckling slope is fitted through before it is reported
MIN_SLOPE_POINTS = 3
#: the models whose curves are straight at every turns (grid_summary's reason: "the model
#: has no buckling"; for the others a straight curve is "no buckled point on the grid")
NO_BUCKLING_MODELS: frozenset[str] = frozenset({"wlc", "moroz-nelson"})

SUMMARY_KEYS: tuple[str, ...] = ("buckling_turns", "jump_nm", "post_buckling_slope_nm_per_turn",
                                 "plateau_torque_pNnm")


def grid_summary(curve: HatCurve, length: float) -> tuple[dict[str, float], dict[str, str]]:
    """The summary that the curve's own grid of turns supports, and why the rest is not.

    Returns (values, reasons): ``values`` has the four summary quantities of
    :class:`HatCurve`, NaN where the grid cannot support them; ``reasons`` maps each
    NaN quantity to a short reason.  Not determined: everything when the buckling point
    lies outside the grid (a jump, slope or plateau "at" it would be extrapolated); the
    slope when fewer than :data:`MIN_SLOPE_POINTS` buckled points enter its fit (see
    :func:`slope_and_plateau`).
    """
    values = {k: float(getattr(curve, k)) for k in SUMMARY_KEYS}
    reasons: dict[str, str] = {}
    t = np.asarray(curve.turns, dtype=float)
    tb = values["buckling_turns"]
    if not math.isfinite(tb):
        nosol = [x for x, st in zip(t, curve.state) if st == "no-solution"]
        if np.any(curve.buckled):
            why = "no buckling point found"
        elif nosol:  # e.g. domains with a superhelix too costly to be detected before its range ends
            why = (f"no buckled point before the model's range ends: no solution at "
                   f"{len(nosol)} point(s) from {min(abs(x) for x in nosol):g} turns")
        elif all(st == "straight" for st in curve.state) and curve.model in NO_BUCKLING_MODELS:
            why = "the model has no buckling"
        else:
            why = (f"no buckled point on the grid of {float(np.min(t)):g} to "
                   f"{float(np.max(t)):g} turns")
        for k in SUMMARY_KEYS:
            if not math.isfinite(values[k]):
                reasons[k] = why
        return values, reasons
    lo, hi = float(np.min(t)), float(np.max(t))
    if not lo <= tb <= hi:
        where = "before" if abs(tb) < min(abs(lo), abs(hi)) else "beyond"
        why = f"buckling lies {where} the grid of {lo:g} to {hi:g} turns"
        for k in SUMMARY_KEYS:
            values[k] = math.nan
            reasons[k] = why
        return values, reasons
    ext = np.asarray(curve.extension_nm, dtype=float)
    with np.errstate(invalid="ignore"):
        sel = curve.buckled & (t >= 0) & (ext > SLOPE_MIN_EXTENSION_FRACTION * length)
    n = int(np.count_nonzero(sel))
    if n < MIN_SLOPE_POINTS:
        values["post_buckling_slope_nm_per_turn"] = math.nan
        reasons["post_buckling_slope_nm_per_turn"] = (
            f"{n} buckled point(s) on the grid, the slope needs {MIN_SLOPE_POINTS}")
    for k in SUMMARY_KEYS:
        if not math.isfinite(values[k]) and k not in reasons:
            reasons[k] = "not defined by the model here"
    return values, reasons
