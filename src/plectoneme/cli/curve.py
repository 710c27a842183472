"""``plectoneme curve``: hat curves (extension and torque vs added turns) of any model."""

from __future__ import annotations

import argparse
import math
import warnings
from typing import Any

import numpy as np

from .. import progress
from ..curves import PLATEAU_WINDOW_TURNS, TRANSITION_QUANTITIES
from ..errors import PlectonemeWarning
from ..models.base import ParamSpec
from . import helpers as h

NAME = "curve"

#: the table written by --csv and --json-records: the same columns for every model
#: (quantities a model does not have are empty in CSV, null in JSON)
COLUMNS: tuple[str, ...] = ("force_pN", "turns", "extension_nm", "torque_pNnm", "state",
                            "plectoneme_length_nm", "helix_turns", "z3_minus_1",
                            "molecule_turns", "buckled", "model",
                            "free_energy_pNnm", "p_buckled", "mean_domains",
                            "extension_std_nm", "extension_buckled_nm",
                            "extension_unbuckled_nm")
ARRAYS: tuple[str, ...] = ("plectoneme_length_nm", "helix_turns", "z3_minus_1")
#: per-point statistics after the columns above (issue 11, "Outputs"; since the session of
#: 2026-12-25): the fixed-force, fixed-turns free energy G (pN nm, up to a constant per
#: force; dG/dturns = 2 pi torque for every model but purohit2008, docs/models.md), and,
#: for the models that compute them (domains), P(buckled) as the simulation's detector sees
#: it, the mean number of detected domains, the standard deviation of the extension and
#: each state's mean extension; columns named as in the simulation's results.csv
STATISTICS: dict[str, str] = {"free_energy_pNnm": "free_energy", "p_buckled": "p_buckled",
                              "mean_domains": "mean_domains",
                              "extension_std_nm": "extension_std_nm",
                              "extension_buckled_nm": "extension_buckled_nm",
                              "extension_unbuckled_nm": "extension_unbuckled_nm"}
PLOT_SUFFIXES: tuple[str, ...] = (".png", ".pdf", ".svg")
_TRAP = ParamSpec("trap_stiffness", math.nan, "pN nm/rad", 1e-9, 1e6, "torsional trap stiffness")


def configure_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``curve`` to ``subparsers``."""
    p = h.add_subcommand(
        subparsers, NAME, summary="hat curves: extension and torque vs added turns",
        description=(
            "Hat curves of fluctuating DNA: extension and torque versus added turns ΔLk at "
            "each force, for any model (domains by default, the one validated against "
            "the Monte Carlo; purohit2008 is the paper's Section 4, eqs. 26-37), at fixed "
            "turns or in a torsional trap (--trap-stiffness, paper footnote 3).  Prints the "
            "buckling turns, jump, post-buckling slope and plateau torque per force; a "
            "quantity the grid of turns cannot support (buckling beyond the grid, a slope "
            "from fewer than 3 points) is reported as not determined.  Points where the "
            "model has no solution are NaN (null, empty in CSV).  Units: nm, pN, pN nm, K."),
        examples=["plectoneme curve --force 1 2 3 --turns 0:16:0.25 --plot hat.png",
                  "plectoneme curve --force 0.5:3:0.5 --turns 0:30:0.5 --csv hat.csv",
                  "plectoneme curve --model purohit2008 --force 2 --turns 0:30:0.5 --json",
                  ("plectoneme curve --force 2 --turns -20:20:1 --json-records - "
                   "| python -c 'import pandas, sys; print(pandas.read_json(sys.stdin))'")])
    h.add_force(p, several=True)
    h.add_turns(p, several=True)
    h.add_rod(p)
    h.add_model(p)
    p.add_argument("--trap-stiffness", dest="trap_stiffness",
                   type=h.spec_type(_TRAP), default=None, metavar="K",
                   help="torsional trap stiffness, pN nm/rad, in [1e-09, 1e+06]; --turns are then "
                        "the apparatus' turns (default: none, fixed turns)")
    h.add_purohit_options(p)
    h.add_domains_options(p)
    h.add_json(p, "the parameters and curves")
    h.add_table_outputs(p, ", ".join(COLUMNS))
    h.add_plot(p, PLOT_SUFFIXES, "extension and torque vs turns")
    h.add_progress(p)
    return p


def compute(args: argparse.Namespace) -> tuple[list[Any], dict[str, Any], float]:
    """The curves, the parameters block of the JSON, and the length."""
    from ..models import get_model, trap_curve

    opts: dict[str, Any] = {**h.purohit_options(args, args.model),
                            **h.domains_options(args, args.model)}
    model = get_model(args.model, **opts)
    values: dict[str, float] = {k: getattr(args, k) for k in h.ROD_PARAMETERS}
    values.update(h.model_values(args, model))
    params = model.resolve(values)
    turns = np.asarray(args.turns, dtype=float)
    total = len(turns) * len(args.force)
    show = progress.enabled(not args.no_progress)
    curves = []
    with progress.bar(total=total, desc=f"curve {args.model}", unit="pt", enabled=show,
                      min_total=200) as bar:
        for F in args.force:
            if args.trap_stiffness is None:
                if args.model == "purohit2008":
                    c = model.curve(F, turns, params, progress=progress.callback(bar))  # type: ignore[call-arg]
                else:
                    with warnings.catch_warnings(record=True) as caught:
                        warnings.simplefilter("always", PlectonemeWarning)
                        c = model.curve(F, turns, params)
                    for msg in {str(w.message) for w in caught}:
                        h.warn(msg)
                    bar.update(len(turns))
                c.molecule_turns = None  # type: ignore[attr-defined]
            else:
                with warnings.catch_warnings(record=True) as caught:
                    warnings.simplefilter("always", PlectonemeWarning)
                    c, n_mol = trap_curve(model, F, turns, args.trap_stiffness, params)
                for msg in {str(w.message) for w in caught}:
                    h.warn(msg)
                c.molecule_turns = n_mol  # type: ignore[attr-defined]
                bar.update(len(turns))
            curves.append(c)
    out_params: dict[str, Any] = {"model": args.model, **params}
    if args.model in ("purohit2008", "domains"):
        out_params.update(model.options)  # type: ignore[attr-defined]
    if args.trap_stiffness is not None:
        out_params["trap_stiffness_pNnm_per_rad"] = args.trap_stiffness
    return curves, out_params, float(params["length"])


def _array(c: Any, name: str) -> list[Any]:
    arr = getattr(c, name, None)
    n = len(c.turns)
    if arr is None or len(arr) != n:
        return [None] * n
    return [float(x) for x in arr]


def transition(c: Any) -> dict[str, float]:
    """The six transition quantities of issue 11 (``HatCurve.transition``, the code that
    summarises the simulation: buckling where P(buckled) = 1/2, the jump between the two
    states' mean extensions there, slope and plateau over buckling + 1 to + 6 turns, ext0,
    the torque overshoot); NaN where the grid does not determine them."""
    s = c.transition()
    return {q: float(s[q]) for q in TRANSITION_QUANTITIES}


def rows(curves: list[Any]) -> list[dict[str, Any]]:
    """One row per (force, turns) point, with every column of :data:`COLUMNS`."""
    out = []
    for c in curves:
        extra = {name: _array(c, name) for name in (*ARRAYS, "molecule_turns")}
        extra.update({col: _array(c, attr) for col, attr in STATISTICS.items()})
        buckled = c.buckled
        for i in range(len(c.turns)):
            state = c.state[i]
            out.append({
                "force_pN": float(c.force), "turns": float(c.turns[i]),
                "extension_nm": float(c.extension_nm[i]), "torque_pNnm": float(c.torque_pNnm[i]),
                "state": state, **{k: v[i] for k, v in extra.items()},
                "buckled": None if state == "no-solution" else bool(buckled[i]),
                "model": c.model,
            })
    return out


def curve_dict(c: Any, length: float) -> dict[str, Any]:
    """One curve of the JSON document: the same keys for every model."""
    from ..curves import grid_summary

    d = dict(c.as_dict())
    for name in ARRAYS:
        d[name] = _array(c, name)
    if getattr(c, "molecule_turns", None) is not None:
        d["molecule_turns"] = [float(x) for x in c.molecule_turns]
    for col, attr in STATISTICS.items():
        d[col] = _array(c, attr)
    values, reasons = grid_summary(c, length)
    d.update(values)
    d["not_determined"] = reasons
    d["transition"] = transition(c)
    return d


def summary_line(c: Any, length: float) -> str:
    """``F = 2 pN: buckling at 6.409 turns, jump 0 nm, ...``; "not determined" with the reason."""
    from ..curves import SUMMARY_KEYS, grid_summary

    v, why = grid_summary(c, length)
    names = dict(zip(SUMMARY_KEYS, ("buckling", "jump", "slope", "plateau torque"), strict=True))
    shown = {"buckling_turns": f"buckling at {h.fmt(v['buckling_turns'])} turns",
             "jump_nm": f"jump {h.fmt(v['jump_nm'])} nm",
             "post_buckling_slope_nm_per_turn":
                 f"slope {h.fmt(v['post_buckling_slope_nm_per_turn'])} nm/turn",
             "plateau_torque_pNnm": f"plateau torque {h.fmt(v['plateau_torque_pNnm'])} pN nm"}
    parts = [shown[k] for k in SUMMARY_KEYS if k not in why]
    missing = [names[k] for k in SUMMARY_KEYS if k in why]
    if missing:
        listed = missing[0] if len(missing) == 1 else \
            ", ".join(missing[:-1]) + " and " + missing[-1]
        reasons = "; ".join(dict.fromkeys(why.values()))
        parts.append(f"{listed} not determined ({reasons})")
    line = f"F = {c.force:g} pN: {', '.join(parts)}"
    s = transition(c)
    if math.isfinite(s["post_buckling_slope_nm_per_turn"]):
        line += ("\n  over buckling + 1 to + 6 turns (as the Monte Carlo is summarised): slope "
                 f"{h.fmt(s['post_buckling_slope_nm_per_turn'])} nm/turn, plateau torque "
                 f"{h.fmt(s['plateau_torque_pNnm'])} pN nm, torque overshoot "
                 f"{h.fmt(s['torque_overshoot_pNnm'])} pN nm")
        t = np.asarray(c.turns, float)
        ok = t[np.isfinite(np.asarray(c.extension_nm, float))]
        end = s["buckling_turns"] + PLATEAU_WINDOW_TURNS[1]
        if ok.size and float(ok.max()) < end - 1e-9:
            line += (f" (the window ends at {h.fmt(end)} turns, the grid's last point with a "
                     f"solution at {h.fmt(float(ok.max()))})")
    return line


def plot_title(args: argparse.Namespace) -> str:
    """The plot title: model and parameters, rounded."""
    return (f"{args.model}, L = {args.length:.4g} nm, T = {args.temperature:.4g} K, "
            f"Kb = {args.bend_modulus:.4g}, Kt = {args.twist_modulus:.4g} pN nm²")


def execute(args: argparse.Namespace) -> int:
    """Check outputs, compute the curves, write tables, plot, print; returns 0."""
    h.check_outputs(args, PLOT_SUFFIXES)  # before any work
    curves, out_params, length = compute(args)
    table = rows(curves)
    written = h.write_tables(args, COLUMNS, table)
    if args.plot:
        from ..figures import plot_hat_curves
        from ..outfiles import atomic_path

        with atomic_path(args.plot) as tmp:
            plot_hat_curves(curves, tmp, title=plot_title(args))
        written.append(args.plot)
    stdout_used = args.json or "-" in (args.csv, args.json_records)
    if args.json:
        h.print_json({"parameters": out_params,
                      "curves": [curve_dict(c, length) for c in curves]})
    if not stdout_used:
        for c in curves:
            print(summary_line(c, length))
        for w in written:
            print(f"curve: wrote {w}")
    return 0
