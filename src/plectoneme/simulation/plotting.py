"""Figure of the simulated hat curve: extension and torque vs turns, with model overlays."""

from __future__ import annotations

import os
import warnings

import numpy as np

from ..errors import ParameterError, PlectonemeWarning
from ..params import RodModuli, check_positive
from ..thermal import moroz_nelson_torque as _mn_torque
from ..units import DEFAULT_BEND_MODULUS, DEFAULT_TEMPERATURE, DEFAULT_TWIST_MODULUS


def moroz_nelson_torque(turns, force: float, length: float = 750.0,
                        bend_modulus: float = DEFAULT_BEND_MODULUS,
                        twist_modulus: float = DEFAULT_TWIST_MODULUS,
                        temperature: float = DEFAULT_TEMPERATURE) -> np.ndarray:
    """Pre-buckling torque M3 = 2 pi dLk / (L/Kt + L kT / (4 Kb sqrt(Kb F))) in pN nm.

    Moroz & Nelson (1997) PNAS 94:14418; Purohit (2008), eq. (26): the core's
    :func:`plectoneme.thermal.moroz_nelson_torque`, vectorised over ``turns``.
    """
    f = check_positive("force", force, "pN")
    L = check_positive("length", length, "nm")
    moduli = RodModuli(bend_modulus, twist_modulus)
    T = check_positive("temperature", temperature, "K")
    return np.asarray(_mn_torque(f, np.asarray(turns, float), L, moduli, T), dtype=float)


def plot_hat_curve(points, model_curves: dict | None = None, *, path=None, title=None,
                   moroz_nelson: bool = True, max_turns_mn: float | None = None):
    """Plot simulated extension and torque vs turns (one force), with optional overlays.

    points : list of point summaries (dicts with force_pN, turns, extension_nm,
        extension_sem_nm, torque_pNnm, torque_sem_pNnm), e.g. from ``run_sweep``.
    model_curves : {name: (turns, extension_nm, torque_pNnm)}; an array may be None
        to draw only the other panel.
    moroz_nelson : overlay the Moroz-Nelson pre-buckling torque (up to max_turns_mn,
        default the largest turns).
    path : if given, save the figure there (PNG/PDF by extension).
    Returns the matplotlib Figure (Agg backend; nothing is shown).
    """
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    pts = sorted(points, key=lambda p: p["turns"])
    if not pts:
        raise ParameterError("points must contain at least one simulated point")
    forces = {p["force_pN"] for p in pts}
    if len(forces) != 1:
        raise ParameterError(f"points must all have the same force_pN, got {sorted(forces)}")
    force = forces.pop()

    def col(key):
        return np.array([np.nan if p.get(key) is None else p[key] for p in pts], float)

    n = col("turns")
    flagged = np.array([flagged_point(p) for p in pts], bool)
    has_p = any(p.get("p_buckled") is not None for p in pts)
    fig = Figure(figsize=(6.0, 8.0 if has_p else 6.5))
    axes = fig.subplots(3 if has_p else 2, 1, sharex=True)
    ax1, ax2 = axes[0], axes[1]
    for ax, key, err in ((ax1, "extension_nm", "extension_sem_nm"),
                         (ax2, "torque_pNnm", "torque_sem_pNnm")):
        y, e = col(key), col(err)
        ok = ~flagged
        ax.errorbar(n[ok], y[ok], yerr=e[ok], fmt="o", ms=4, capsize=2, color="k",
                    label="Monte Carlo")
        if flagged.any():
            ax.errorbar(n[flagged], y[flagged], yerr=e[flagged], fmt="o", ms=5, capsize=2,
                        mfc="white", color="tab:red",
                        label="Monte Carlo, flagged (not equilibrated / chains disagree)")
    if has_p:
        axes[2].errorbar(n, col("p_buckled"), yerr=col("p_buckled_sem"), fmt="o", ms=4,
                         capsize=2, color="k")
        axes[2].set_ylabel("P(buckled)")
        axes[2].set_ylim(-0.05, 1.05)
    for name, (t, z, m) in (model_curves or {}).items():
        if z is not None:
            ax1.plot(t, z, "-", label=name)
        if m is not None:
            ax2.plot(t, m, "-", label=name)
    if moroz_nelson:
        model = pts[0].get("model", {})
        top = max_turns_mn if max_turns_mn is not None else float(np.nanmax(n))
        tt = np.linspace(0.0, top, 50)
        ax2.plot(tt, moroz_nelson_torque(
            tt, force, model.get("length", 750.0), model.get("bend_modulus", DEFAULT_BEND_MODULUS),
            model.get("twist_modulus", DEFAULT_TWIST_MODULUS),
            model.get("temperature", DEFAULT_TEMPERATURE)), "--",
            label="Moroz-Nelson (pre-buckling)")
    ax1.set_ylabel("extension (nm)")
    ax2.set_ylabel("torque (pN nm)")
    axes[-1].set_xlabel("added turns ΔLk")
    ax1.set_title(title or f"simulated hat curve, F = {force:g} pN")
    ax1.legend(fontsize=8)
    ax2.legend(fontsize=8)
    fig.tight_layout()
    if path is not None:
        fig.savefig(os.fspath(path), dpi=120)
    return fig


def flagged_point(p: dict) -> bool:
    """A point drawn as unreliable: not equilibrated, unreliable errors, chains that
    disagree beyond their errors, the two starts disagreeing, or a single chain (no error
    from independent runs; its ``consistent`` is None, not assessable, as the table's
    "single-chain" flag)."""
    if p.get("n_chains") == 1:
        return True
    return any(p.get(k) is False or p.get(k) == "False" for k in
               ("equilibrated", "errors_reliable", "consistent", "starts_agree"))


def read_points_csv(path) -> list[dict]:
    """Simulated points from a sweep's CSV (columns as written by ``plectoneme simulate``)."""
    import csv

    rows = []
    with open(os.fspath(path), newline="") as fh:
        for r in csv.DictReader(fh):
            d: dict = {}
            for k, v in r.items():
                if v in ("True", "False"):
                    d[k] = v == "True"
                    continue
                if v == "":
                    d[k] = None
                    continue
                try:
                    d[k] = float(v)
                except (TypeError, ValueError):
                    d[k] = v
            rows.append(d)
    if not rows:
        raise ParameterError(f"no simulated points in {path}")
    return rows


def compare_with_models(points, path=None, *, length: float = 750.0,
                        params: dict | None = None, segment_length: float | None = 3.0,
                        diameter: float | None = None):
    """The simulated hat curve against purohit2008 (both closures), marko2007 and domains.

    Model curves at the simulation's force and length; ``params`` may give the other
    shared model parameters (bend_modulus, twist_modulus, temperature), default the
    models' defaults (issue #6, item 4).  ``segment_length``: the simulated chain's segment;
    domains is drawn as the model of that discrete chain (its stretched part; docs/models.md)
    where its table covers it, else (or with None) as the continuum, labelled so;
    ``diameter``: the simulation's hard core, domains' d (default: the model's 4 nm).
    Returns (figure, rows) where rows hold the model numbers at the simulated turns.
    """
    from ..models import get_model
    from ..models.domains import Domains

    force = float(points[0]["force_pN"])
    turns = np.array(sorted(p["turns"] for p in points))
    dense = np.linspace(0.0, float(turns.max()), 241)
    curves = {}
    rows = []
    for label, model in (("purohit2008 (free energy)", get_model("purohit2008")),
                         ("purohit2008 (constant torque)",
                          get_model("purohit2008", closure="constant-torque")),
                         ("marko2007", get_model("marko2007")),
                         ("domains", get_model("domains"))):
        mp = dict(params or {}, length=length)
        if isinstance(model, Domains) and diameter is not None:
            mp["diameter"] = diameter
        if isinstance(model, Domains) and segment_length:
            try:
                model.domain_params(force, dict(mp, segment_length=segment_length))
                mp["segment_length"] = segment_length
            except ParameterError as exc:
                if "segment_length" in str(exc):  # outside the discrete chain's table
                    label = "domains (continuum)"
                else:                              # out of range anyway: said below
                    mp["segment_length"] = segment_length
        try:
            c = model.curve(force, dense, mp)
            at = model.curve(force, turns, mp)
        except ParameterError as exc:
            # a model outside its range at these parameters is left out, and said so
            warnings.warn(PlectonemeWarning(f"{label} not drawn: {exc}"), stacklevel=2)
            continue
        curves[label] = (dense, c.extension_nm, c.torque_pNnm)
        for i, n in enumerate(turns):
            rows.append({"model": label, "turns": float(n), "extension_nm": float(at.extension_nm[i]),
                         "torque_pNnm": float(at.torque_pNnm[i])})
    fig = plot_hat_curve(points, curves, path=path, moroz_nelson=False,
                         title=f"Monte Carlo vs models, F = {force:g} pN, L = {length:g} nm")
    return fig, rows
