"""Figure ``validation`` (issue 11): the models against the Monte Carlo reference runs.

Three PNGs and one CSV of the numbers behind them, written to ``out_dir``:

* ``figure_validation.png``: extension (top) and torque (bottom) against turns at each
  simulated force (L = 750 nm), simulation points with their errors (flagged points open),
  every model of :data:`plectoneme.validation.MODELS` as a line;
* ``figure_validation_summary.png``: the six transition quantities against force at
  L = 750 nm, simulation points with errors, model lines (0.5-4 pN);
* ``figure_validation_dependence.png``: buckling turns and jump against L (375-3000 nm,
  2 pN) and against F (0.5-4 pN, 750 nm), with every simulation point that exists.

All model quantities come from ``HatCurve.transition()`` (curves.transition_summary), the
simulation's from its summary.csv (plectoneme.validation).  Plotting only; the numbers
are in :mod:`plectoneme.validation`.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .curves import TRANSITION_QUANTITIES
from .errors import PlectonemeWarning
from .figures import FigureResult, _pyplot, _write_csv
from .validation import (
    MODEL_STEP_TURNS,
    MODELS,
    QUANTITY_LABELS,
    Condition,
    find_conditions,
    model_curves,
    model_turns,
)

#: forces and lengths of the model lines (issue 11: 0.5-4 pN at 750 nm, 375-3000 nm at 2 pN;
#: 5 pN since the second session of 2026-12-24)
FORCES_PN = (0.4, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0)
LENGTHS_NM = (375.0, 500.0, 750.0, 1000.0, 1500.0, 2000.0, 3000.0)
_COLORS = {"domains": "C3", "domains (scaling loop)": "C4", "marko2007": "C0",
           "purohit2008 free energy": "C2", "purohit2008 constant torque": "C1"}


#: where an installed wheel keeps its copy of docs/data (pyproject.toml, force-include)
PACKAGED_DATA = Path(__file__).resolve().parent / "reference_data"


def default_runs() -> Path | None:
    """$PLECTONEME_RUNS, else the repository's docs/data (a checkout, an editable install),
    else the wheel's copy of it (PACKAGED_DATA), else None."""
    env = os.environ.get("PLECTONEME_RUNS")
    if env:
        return Path(env)
    here = Path(__file__).resolve().parents[2] / "docs" / "data"
    if here.is_dir():
        return here
    return PACKAGED_DATA if PACKAGED_DATA.is_dir() else None


def _turns_max(force: float, length: float) -> float:
    """A turns range that covers every model's buckling + 6 turns (slope window)."""
    return (8.0 * math.sqrt(force) + 8.0) * length / 750.0


def model_summaries(forces: Sequence[float], lengths: Sequence[float],
                    params: Mapping[str, float] | None = None) -> list[dict]:
    """Each model's six quantities at every (force, length) pair of the two lines."""
    rows = []
    pairs = [(F, 750.0) for F in forces] + [(2.0, L) for L in lengths]
    for F, L in dict.fromkeys(pairs):
        curves = model_curves(F, L, model_turns(_turns_max(F, L), MODEL_STEP_TURNS),
                              params=params)
        for label, c in curves.items():
            s = c.transition()
            rows.append({"model": label, "force_pN": F, "length_nm": L,
                         **{q: s[q] for q in TRANSITION_QUANTITIES}})
    return rows


def figure_validation(out_dir: str | Path, runs: str | Path | None = None,
                      params: Mapping[str, float] | None = None) -> FigureResult:
    """Draw the three validation figures; ``runs``: directory of simulation sweeps
    (default :func:`default_runs`; without data only the models are drawn)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    runs = runs if runs is not None else default_runs()
    conds: list[Condition] = find_conditions(runs) if runs is not None and Path(runs).is_dir() \
        else []
    if not conds:
        warnings.warn(f"figure validation: no simulation data found ({runs or 'no directory'}; "
                      "set PLECTONEME_RUNS to a directory of sweeps or of docs/data tables): "
                      "the models only", PlectonemeWarning, stacklevel=2)
    plt = _pyplot()
    rows: list[dict] = []

    # 1. hat curves at each force of the 750 nm runs
    c750 = sorted([c for c in conds if math.isclose(c.length, 750.0)], key=lambda c: c.force)
    ncol = max(len(c750), 1)
    fig, ax = plt.subplots(2, ncol, figsize=(max(4.2 * ncol + 1, 6.5), 7.5), squeeze=False)
    for k, cond in enumerate(c750):
        pts = cond.points
        t = pts["turns"]
        bad = cond.flagged()
        curves = model_curves(cond.force, cond.length, model_turns(float(t.max())), params=params)
        for label, c in curves.items():
            ax[0, k].plot(c.turns, c.extension_nm, color=_COLORS.get(label), label=label, lw=1.3)
            ax[1, k].plot(c.turns, c.torque_pNnm, color=_COLORS.get(label), lw=1.3)
            for i in range(c.turns.size):
                rows.append({"figure": "hat", "source": label, "force_pN": cond.force,
                             "length_nm": cond.length, "turns": float(c.turns[i]),
                             "extension_nm": float(c.extension_nm[i]), "extension_err_nm": 0.0,
                             "torque_pNnm": float(c.torque_pNnm[i]), "torque_err_pNnm": 0.0})
        for row, (y, e) in enumerate((("extension_nm", "extension_sem_nm"),
                                      ("torque_pNnm", "torque_sem_pNnm"))):
            for sel, face in ((~bad, "k"), (bad, "none")):
                if sel.any():
                    ax[row, k].errorbar(t[sel], pts[y][sel], yerr=pts[e][sel], fmt="o", ms=3.5,
                                        color="k", mfc=face, capsize=2, lw=0.8,
                                        label="simulation" if row == 0 and face == "k" else None)
        for i in range(t.size):
            rows.append({"figure": "hat", "source": "simulation", "force_pN": cond.force,
                         "length_nm": cond.length, "turns": float(t[i]),
                         "extension_nm": float(pts["extension_nm"][i]),
                         "extension_err_nm": float(pts["extension_sem_nm"][i]),
                         "torque_pNnm": float(pts["torque_pNnm"][i]),
                         "torque_err_pNnm": float(pts["torque_sem_pNnm"][i])})
        ax[0, k].set_title(f"F = {cond.force:g} pN, L = {cond.length:g} nm")
        ax[1, k].set_xlabel("turns added")
    ax[0, 0].set_ylabel("extension (nm)")
    ax[1, 0].set_ylabel("torque (pN nm)")
    if c750:
        ax[0, 0].legend(fontsize=7)
    else:
        ax[0, 0].text(0.5, 0.5, "no simulation runs found", ha="center", transform=ax[0, 0].transAxes)
    for a in ax.flat:
        a.grid(alpha=0.3)
    fig.suptitle("Models against the Monte Carlo (Kb = 205, Kt = 431 pN nm^2, d = 4 nm, 300 K)\n"
                 "open symbols: points the simulation flags (chains or starts disagree, "
                 "not equilibrated)", fontsize=9)
    fig.tight_layout()
    png = out / "figure_validation.png"
    fig.savefig(png, dpi=110)
    plt.close(fig)

    # 2. the six quantities against force (750 nm) and 3. jump, buckling against L and F
    lines = model_summaries(FORCES_PN, LENGTHS_NM, params)
    for r in lines:
        rows.append({"figure": "summary", "source": r["model"], "force_pN": r["force_pN"],
                     "length_nm": r["length_nm"], **{q: r[q] for q in TRANSITION_QUANTITIES}})
    for cond in conds:
        rows.append({"figure": "summary", "source": "simulation", "force_pN": cond.force,
                     "length_nm": cond.length,
                     **{q: cond.summary.get(q, math.nan) for q in TRANSITION_QUANTITIES},
                     **{q + "_err": cond.summary.get(q + "_err", math.nan)
                        for q in TRANSITION_QUANTITIES}})

    def draw(a, xkey: str, fixed: tuple[str, float], q: str) -> None:
        for label, _, _ in MODELS:
            sel = [r for r in lines if r["model"] == label and math.isclose(r[fixed[0]], fixed[1])]
            if fixed[0] == "force_pN":  # the length line also holds (2 pN, 750 nm)
                sel = sorted(sel, key=lambda r: r["length_nm"])
            else:
                sel = sorted(sel, key=lambda r: r["force_pN"])
            a.plot([r[xkey] for r in sel], [r[q] for r in sel], "-", marker=".",
                   color=_COLORS.get(label), label=label)
        for cond in conds:
            if not math.isclose(getattr(cond, "force" if fixed[0] == "force_pN" else "length"),
                                fixed[1]):
                continue
            v, e = cond.summary.get(q, math.nan), cond.summary.get(q + "_err", math.nan)
            if math.isfinite(v):
                x = cond.length if xkey == "length_nm" else cond.force
                a.errorbar([x], [v], yerr=[e if math.isfinite(e) else 0.0], fmt="s", color="k",
                           ms=5, capsize=3)
        a.set_ylabel(QUANTITY_LABELS[q])
        a.grid(alpha=0.3)

    fig, ax = plt.subplots(2, 3, figsize=(13, 7.5))
    for a, q in zip(ax.flat, TRANSITION_QUANTITIES):
        draw(a, "force_pN", ("length_nm", 750.0), q)
        a.set_xlabel("F (pN), L = 750 nm")
    ax[0, 0].plot([], [], "s", color="k", label="simulation")
    ax[0, 0].legend(fontsize=7)
    jumps = [r["jump_nm"] for r in lines if r["model"] != "purohit2008 free energy"
             and math.isfinite(r["jump_nm"])]
    jumps += [c.summary.get("jump_nm", math.nan) for c in conds]
    ax.flat[2].set_ylim(-5.0, 1.4 * max([x for x in jumps if math.isfinite(x)] + [1.0]))
    ax.flat[2].text(0.02, 0.97, "purohit2008 free energy: ~210 nm, off scale", fontsize=7,
                    transform=ax.flat[2].transAxes, va="top")
    fig.suptitle("Transition quantities (curves.transition_summary) against force", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / "figure_validation_summary.png", dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(2, 2, figsize=(10, 7.5))
    draw(ax[0, 0], "length_nm", ("force_pN", 2.0), "buckling_turns")
    draw(ax[0, 1], "length_nm", ("force_pN", 2.0), "jump_nm")
    draw(ax[1, 0], "force_pN", ("length_nm", 750.0), "buckling_turns")
    draw(ax[1, 1], "force_pN", ("length_nm", 750.0), "jump_nm")
    # the free-energy closure's jump (120-750 nm) would flatten the others: clip its panel
    others = [r["jump_nm"] for r in lines if r["model"] != "purohit2008 free energy"
              and math.isfinite(r["jump_nm"])]
    others += [c.summary.get("jump_nm", math.nan) for c in conds]
    top = 1.4 * max([x for x in others if math.isfinite(x)] + [1.0])
    for a in (ax[0, 1], ax[1, 1]):
        a.set_ylim(-5.0, top)
        a.text(0.02, 0.97, "purohit2008 free energy: 120-760 nm, off scale", fontsize=7,
               transform=a.transAxes, va="top")
    for a in ax[0]:
        a.set_xlabel("L (nm), F = 2 pN")
        a.set_xscale("log")
    for a in ax[1]:
        a.set_xlabel("F (pN), L = 750 nm")
    ax[0, 0].plot([], [], "s", color="k", label="simulation")
    ax[0, 0].legend(fontsize=7)
    fig.suptitle("Length and force dependence of buckling and jump", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / "figure_validation_dependence.png", dpi=110)
    plt.close(fig)

    keys: list[str] = []
    for r in rows:
        for k in r:
            if k not in keys:
                keys.append(k)
    full = [{k: r.get(k, "") for k in keys} for r in rows]
    csvp = out / "figure_validation.csv"
    _write_csv(csvp, full)
    return FigureResult(0, png, csvp, full)


def dependence_values(rows: Sequence[Mapping[str, Any]], model: str = "domains"
                      ) -> dict[str, np.ndarray]:
    """The model's buckling turns and jump against L (2 pN) and F (750 nm) from the rows."""
    def pick(fixed: str, value: float, x: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        sel = sorted((r for r in rows if r.get("figure") == "summary" and r["source"] == model
                      and math.isclose(float(r[fixed]), value)), key=lambda r: float(r[x]))
        return (np.array([float(r[x]) for r in sel]),
                np.array([float(r["buckling_turns"]) for r in sel]),
                np.array([float(r["jump_nm"]) for r in sel]))

    L, Ltb, Ljump = pick("force_pN", 2.0, "length_nm")
    F, Ftb, Fjump = pick("length_nm", 750.0, "force_pN")
    return {"lengths": L, "L_tb": Ltb, "L_jump": Ljump, "forces": F, "F_tb": Ftb,
            "F_jump": Fjump}
