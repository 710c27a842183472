"""The models against the Monte Carlo reference runs (issue 11): conditions, summaries, table.

A *condition* is one simulation sweep at one force and length: a sweep directory
(``results.csv`` per point and ``summary.csv``, written by ``plectoneme simulate``;
docs/simulation.md sections 2b-2c) or its copy in docs/data (``F2_L750_points.csv`` and
``F2_L750_summary.csv``, docs/data/collect.py).  For each condition the six transition quantities of
:data:`plectoneme.curves.TRANSITION_QUANTITIES` are taken from the simulation's
``summary.csv`` and computed for every model by the same code,
``HatCurve.transition()`` (i.e. :func:`plectoneme.curves.transition_summary`), on a fine
turns grid (``MODEL_STEP_TURNS``) over the simulation's turns range.

The accuracy bar of issue 11: a model value *misses* when it differs from the simulation by
more than 5% and by more than two combined errors (the models' error is 0, so two of the
simulation's).  Files are read directly; nothing here imports the simulation package.

No plotting here (:mod:`plectoneme.validation_plot` draws the figure).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .curves import TRANSITION_QUANTITIES, HatCurve

#: the models of the table: (label, registry name, options)
#: the column of the domains model with the scaling end loop and the neck (eq. D4), the
#: default until the fourth session of 2026-12-24 (the default's end loop is eq. D7's)
SCALING_LABEL = "domains (scaling loop)"
MODELS: tuple[tuple[str, str, dict[str, object]], ...] = (
    ("domains", "domains", {}),
    # the end loop's Boltzmann factor with the scaling measure, with its own constants
    (SCALING_LABEL, "domains", {"end_loop": "scaling"}),
    ("marko2007", "marko2007", {}),
    ("purohit2008 free energy", "purohit2008", {"closure": "free-energy"}),
    ("purohit2008 constant torque", "purohit2008", {"closure": "constant-torque"}),
)
#: turns step of the model curves (the analytic models' buckling_turns is a grid midpoint)
MODEL_STEP_TURNS = 0.05
#: the accuracy bar: relative tolerance and number of combined errors
REL_TOL = 0.05
N_ERRORS = 2.0
#: the calibration condition of the domains model's effective constants
CALIBRATION = (2.0, 750.0)
#: the domains model against the simulation is the model of the simulated molecule: its
#: stretched part is the simulator's discrete chain, segment b = 3 nm (the reference sweeps
#: of docs/data/run_reference.sh use ``plectoneme simulate``'s default --segment-length;
#: tests/test_validation.py checks the two agree); 0 would be the continuum (DNA)
SIMULATION_SEGMENT_NM = 3.0

QUANTITY_LABELS = {
    "ext0_nm": "ext0 (nm)",
    "buckling_turns": "buckling (turns)",
    "jump_nm": "jump (nm)",
    "post_buckling_slope_nm_per_turn": "slope (nm/turn)",
    "plateau_torque_pNnm": "plateau torque (pN nm)",
    "torque_overshoot_pNnm": "torque overshoot (pN nm)",
}

_BOOL_COLUMNS = ("consistent", "starts_agree", "equilibrated", "errors_reliable")


def _float(text: str | None) -> float:
    if text is None or text.strip() == "":
        return math.nan
    return float(text)


@dataclass
class Condition:
    """One simulation sweep: its per-point table and its summary row."""

    path: Path
    force: float
    length: float
    points: dict[str, np.ndarray]
    summary: dict[str, float]
    flags: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def label(self) -> str:
        """"F = 2 pN, L = 750 nm", with the sweep's name when it is not the plain F2_L750
        (e.g. a second, finer ladder across a transition)."""
        base = f"F = {self.force:g} pN, L = {self.length:g} nm"
        return base if self.path.name == f"F{self.force:g}_L{self.length:g}" else \
            f"{base} [{self.path.name}]"

    @property
    def is_calibration(self) -> bool:
        """The calibration sweep itself (F2_L750), not other sweeps at the same condition."""
        return (math.isclose(self.force, CALIBRATION[0])
                and math.isclose(self.length, CALIBRATION[1])
                and self.path.name == f"F{self.force:g}_L{self.length:g}")

    def flagged(self) -> np.ndarray:
        """Points with a simulation flag (chains or starts disagree, not equilibrated)."""
        bad = np.zeros(self.points["turns"].size, bool)
        for v in self.flags.values():
            bad |= np.array([str(x).lower() == "false" for x in v])
        return bad


def _condition_files(path: Path) -> tuple[Path, Path]:
    """(points, summary) of a condition: a sweep directory (results.csv, summary.csv) or the
    docs/data layout, ``F2_L750_points.csv`` beside ``F2_L750_summary.csv`` (pass either
    file or their common stem)."""
    if path.is_dir():
        return path / "results.csv", path / "summary.csv"
    stem = str(path)
    for suffix in ("_points.csv", "_summary.csv", "_points", "_summary"):
        if stem.endswith(suffix):
            stem = stem[: -len(suffix)]
            break
    return Path(stem + "_points.csv"), Path(stem + "_summary.csv")


def read_condition(path: str | Path) -> Condition:
    """One condition (one force and length): a sweep directory with results.csv and
    summary.csv, or a docs/data pair F{F}_L{L}_points.csv / F{F}_L{L}_summary.csv."""
    p = Path(path)
    pfile, sfile = _condition_files(p)
    with open(pfile) as fh:
        rows = list(csv.DictReader(fh))
    with open(sfile) as fh:
        srows = list(csv.DictReader(fh))
    if not rows or not srows:
        raise ValueError(f"{p}: empty results.csv or summary.csv")
    if len(srows) > 1:
        raise ValueError(f"{p}: summary.csv has {len(srows)} rows; one condition per directory")
    cols = [k for k in rows[0] if k not in _BOOL_COLUMNS + ("ensemble", "grid", "ladder")]
    pts = {k: np.array([_float(r.get(k)) for r in rows]) for k in cols}
    order = np.argsort(pts["turns"])
    pts = {k: v[order] for k, v in pts.items()}
    flags = {k: np.array([r.get(k) for r in rows], dtype=object)[order]
             for k in _BOOL_COLUMNS if k in rows[0]}
    s = {k: _float(v) for k, v in srows[0].items() if k != "grid"}
    length = s.get("length_nm", math.nan)
    if not math.isfinite(length):
        length = float(pts["length_nm"][0]) if "length_nm" in pts else 750.0
    return Condition(p, float(s["force_pN"]), float(length), pts, s, flags)


def find_conditions(runs: str | Path) -> list[Condition]:
    """Every sweep directory under ``runs`` that has a summary.csv, by length then force.

    ``runs`` may itself be one sweep directory.
    """
    r = Path(runs)
    if (r / "summary.csv").exists():
        paths = [r]
    else:
        paths = sorted(d for d in r.iterdir() if d.is_dir() and (d / "summary.csv").exists()
                       and (d / "results.csv").exists())
        # docs/data: F2_L750_points.csv + F2_L750_summary.csv (when no sweep directory of
        # the same name is there too)
        names = {d.name for d in paths}
        for sfile in sorted(r.glob("*_summary.csv")):
            stem = sfile.name[: -len("_summary.csv")]
            if stem not in names and (r / f"{stem}_points.csv").exists():
                paths.append(r / stem)
    conds = [read_condition(d) for d in paths]
    return sorted(conds, key=lambda c: (c.length, c.force))


def model_turns(turns_max: float, step: float = MODEL_STEP_TURNS) -> np.ndarray:
    return np.round(np.arange(0.0, turns_max + 0.5 * step, step), 10)


def model_curves(force: float, length: float, turns: Sequence[float] | np.ndarray,
                 models: Iterable[tuple[str, str, Mapping[str, object]]] | None = None,
                 params: Mapping[str, float] | None = None,
                 domains_params: Mapping[str, float] | None = None) -> dict[str, HatCurve]:
    """Each model's hat curve at (force, length); ``params`` go to every model (e.g. the
    moduli), ``domains_params`` to the domains model only (e.g. detect_min_contour; its
    segment_length is the simulation's, SIMULATION_SEGMENT_NM, unless given here)."""
    from .models import get_model

    out = {}
    t = np.asarray(turns, float)
    for label, name, opts in (MODELS if models is None else models):
        m = get_model(name, **dict(opts))
        extra = ({"segment_length": SIMULATION_SEGMENT_NM, **dict(domains_params or {})}
                 if name == "domains" else {})
        out[label] = m.curve(force, t, dict(params or {}, length=length, **extra))
    return out


def compare(condition: Condition, curves: Mapping[str, HatCurve]) -> dict[str, dict]:
    """{quantity: {"simulation": (value, err), label: (value, miss, rel, n_err), ...}}."""
    sums = {label: c.transition() for label, c in curves.items()}
    out: dict[str, dict] = {}
    for q in TRANSITION_QUANTITIES:
        v = condition.summary.get(q, math.nan)
        e = condition.summary.get(q + "_err", math.nan)
        row: dict = {"simulation": (v, e)}
        for label, s in sums.items():
            mv = s[q]
            row[label] = (mv,) + judge(mv, v, e)
        out[q] = row
    return out


def judge(model: float, sim: float, err: float) -> tuple[bool, float, float]:
    """(miss, relative deviation, deviation in combined errors) of a model value.

    A miss: |model - sim| > REL_TOL |sim| and > N_ERRORS err; a value the model does not
    determine (NaN) where the simulation has one is a miss as well.
    """
    if not math.isfinite(sim):
        return False, math.nan, math.nan
    if not math.isfinite(model):
        return True, math.nan, math.nan
    d = model - sim
    rel = d / abs(sim) if sim != 0 else math.inf
    ne = abs(d) / err if (math.isfinite(err) and err > 0) else math.inf
    miss = abs(d) > REL_TOL * abs(sim) and (not math.isfinite(err) or abs(d) > N_ERRORS * err)
    return bool(miss), float(rel), float(ne)


def _fmt(x: float, q: str) -> str:
    if not math.isfinite(x):
        return "-"
    if q == "buckling_turns":
        return f"{x:.2f}"
    if q in ("plateau_torque_pNnm", "torque_overshoot_pNnm"):
        return f"{x:.2f}"
    return f"{x:.1f}"


def validate(runs: str | Path, params: Mapping[str, float] | None = None,
             domains_params: Mapping[str, float] | None = None,
             models: Iterable[tuple[str, str, Mapping[str, object]]] | None = None,
             grid: str = "fine"
             ) -> list[tuple[Condition, dict[str, HatCurve], dict[str, dict]]]:
    """Every condition under ``runs`` with its model curves and comparison.

    ``grid``: "fine" (default): the models on a MODEL_STEP_TURNS grid, their own values;
    "simulation": on the simulation's turns, so that the grid-sensitive quantities (the
    P = 1/2 crossing interpolated between points, the two states' extensions there, the
    largest torque on the grid) are estimated the same way for both.
    """
    if grid not in ("fine", "simulation"):
        raise ValueError(f"grid must be 'fine' or 'simulation', got {grid!r}")
    res = []
    models = list(MODELS if models is None else models)
    for c in find_conditions(runs):
        t = model_turns(float(np.nanmax(c.points["turns"]))) if grid == "fine" else \
            np.asarray(c.points["turns"], float)
        curves = model_curves(c.force, c.length, t, models=models, params=params,
                              domains_params=domains_params)
        res.append((c, curves, compare(c, curves)))
    return res


def markdown_table(results: Sequence[tuple[Condition, dict, dict]]) -> str:
    """The side-by-side table (misses in bold) and a list of the domains model's misses."""
    labels = [k for k in results[0][1]] if results else [m[0] for m in MODELS]
    head = "| condition | quantity | simulation | " + " | ".join(labels) + " |"
    lines = [head, "|" + "---|" * (3 + len(labels))]
    misses = []
    for cond, _, cmp_ in results:
        tag = cond.label + (" (calibration)" if cond.is_calibration else "")
        for q in TRANSITION_QUANTITIES:
            row = cmp_[q]
            v, e = row["simulation"]
            sim = "-" if not math.isfinite(v) else (
                f"{_fmt(v, q)} +- {_fmt(e, q) if q != 'buckling_turns' else f'{e:.2f}'}"
                if math.isfinite(e) else _fmt(v, q))
            cells = []
            for label in labels:
                mv, miss, rel, ne = row[label]
                s = _fmt(mv, q)
                if miss and math.isfinite(v):
                    s = f"**{s}**"
                    if label == "domains":
                        misses.append(
                            f"- {tag}, {QUANTITY_LABELS[q]}: domains {_fmt(mv, q)} against "
                            f"{sim} ({100 * rel:+.1f}%, {ne:.1f} errors)"
                            if math.isfinite(mv) else
                            f"- {tag}, {QUANTITY_LABELS[q]}: domains does not determine it")
                cells.append(s)
            lines.append(f"| {tag} | {QUANTITY_LABELS[q]} | {sim} | " + " | ".join(cells) + " |")
    out = "\n".join(lines) + "\n"
    out += "\nMisses of the domains model (> 5% and > 2 errors):\n\n"
    out += ("\n".join(misses) if misses else "- none") + "\n"
    return out


def count_misses(results: Sequence[tuple[Condition, dict, dict]], label: str = "domains",
                 include_calibration: bool = False) -> int:
    n = 0
    for cond, _, cmp_ in results:
        if cond.is_calibration and not include_calibration:
            continue
        n += sum(bool(cmp_[q][label][1]) for q in TRANSITION_QUANTITIES
                 if math.isfinite(cmp_[q]["simulation"][0]))
    return n

