"""Convergence of a ladder's transition quantities over its production run.

A sweep's error is the scatter of independent chains (docs/simulation.md, "Errors"), which
is honest only if each chain has forgotten its start. A chain whose transition is still
drifting shows it in time: the transition quantities from the first part of its production
run differ from those of the last part. This module splits every rung's production samples
(equilibration discarded, as in the sweep) into ``n_windows`` consecutive windows of equal
length, computes each window's per-rung statistics with the sweep's own code
(``transition.chain_statistics``) and the transition quantities of each window's hat curve
with the code used for every model and for the reference data
(``curves.transition_summary``), and gives per window the mean over the chains and the
standard error of their scatter.

The input is a ladder checkpoint of ``plectoneme simulate`` (``checkpoints/ladder_*.npz``:
per rung the extension, writhe and detector output of every sample, the run's parameters
in ``meta``). Windows are equal in samples; a checkpoint of an unfinished run uses the
samples it has. Units: nm, pN, pN nm, turns.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..curves import transition_summary
from ..errors import ParameterError
from .sampler import load_npz
from .transition import chain_statistics

#: the transition quantities followed over the windows (curves.transition_summary names)
QUANTITIES = ("buckling_turns", "jump_nm")
#: windows with fewer samples of a state than this leave that state's extension undefined
MIN_STATE_SAMPLES = 20


def ladder_windows(path: str | os.PathLike, n_windows: int = 3) -> dict:
    """Per-window statistics of one ladder checkpoint (one chain of a sweep).

    Returns {"turns": [...], "force_pN", "length_nm", "samples_per_window",
    "windows": [{"p_buckled": [...], "extension_nm": [...], "extension_buckled_nm": [...],
    "extension_unbuckled_nm": [...], "buckling_turns", "jump_nm"}, ...]}, NaN where a
    state has fewer than MIN_STATE_SAMPLES samples in the window or P(buckled) does not
    cross 1/2.
    """
    if isinstance(n_windows, bool) or not isinstance(n_windows, (int, np.integer)) or n_windows < 1:
        raise ParameterError(f"n_windows must be an integer >= 1, got {n_windows!r}")
    f = load_npz(Path(path))
    try:
        meta = json.loads(str(f["meta"]))
        every = int(meta["moves"]["sample_every"])
        first = int(meta["equilibrate"]) // every
        models = meta["models"]
        n_done = int(f["done"]) // every
        z_all, wr_all, dom_all = f["z"], f["wr"], f["dom"]
    except (KeyError, ValueError, TypeError) as exc:
        raise ParameterError(f"{os.fspath(path)!r} is not a ladder checkpoint ({exc})") from None
    if z_all.ndim != 2 or z_all.shape[0] != len(models):
        raise ParameterError(f"{os.fspath(path)!r} is not a ladder checkpoint (one sample "
                             "row per rung expected)")
    n_prod = min(n_done, z_all.shape[1]) - first
    if n_prod < n_windows:
        raise ParameterError(f"{os.fspath(path)!r} has {max(n_prod, 0)} production samples, "
                             f"fewer than n_windows = {n_windows}")
    turns = np.array([float(m["turns"]) for m in models])
    b = float(models[0]["segment_length"])
    edges = first + (np.arange(n_windows + 1) * n_prod) // n_windows
    windows = []
    for w in range(n_windows):
        sl = slice(int(edges[w]), int(edges[w + 1]))
        cols: dict[str, list[float]] = {"p_buckled": [], "extension_nm": [],
                                        "extension_buckled_nm": [], "extension_unbuckled_nm": []}
        for q in range(len(models)):
            z, dom = z_all[q, sl], dom_all[q, sl]
            s = chain_statistics(z, wr_all[q, sl], dom, b)
            nb = int((dom[:, 0] > 0).sum())
            cols["p_buckled"].append(s["p_buckled"])
            cols["extension_nm"].append(float(z.mean()))
            cols["extension_buckled_nm"].append(
                s["extension_buckled_nm"] if nb >= MIN_STATE_SAMPLES else math.nan)
            cols["extension_unbuckled_nm"].append(
                s["extension_unbuckled_nm"] if z.size - nb >= MIN_STATE_SAMPLES else math.nan)
        summ = transition_summary(turns, np.array(cols["extension_nm"]), np.zeros(turns.size),
                                  np.array(cols["p_buckled"]),
                                  np.array(cols["extension_buckled_nm"]),
                                  np.array(cols["extension_unbuckled_nm"]))
        windows.append({**cols, **{k: float(summ[k]) for k in QUANTITIES}})
    return {"turns": turns.tolist(), "force_pN": float(models[0]["force"]),
            "length_nm": float(models[0]["length"]),
            "samples_per_window": int(n_prod // n_windows), "windows": windows}


def sweep_windows(paths: Sequence[str | os.PathLike], n_windows: int = 3) -> dict:
    """The windows of several chains of one sweep (same rungs): per window and quantity the
    mean over chains and the standard error of their scatter (NaN-aware), and the chains'
    own values."""
    chains = [ladder_windows(p, n_windows) for p in paths]
    if not chains:
        raise ParameterError("no ladder checkpoints given")
    turns = chains[0]["turns"]
    if any(c["turns"] != turns for c in chains):
        raise ParameterError("the checkpoints are not chains of one ladder (their turns differ)")
    out = []
    for w in range(n_windows):
        row: dict[str, object] = {}
        for k in QUANTITIES:
            v = np.array([c["windows"][w][k] for c in chains], float)
            ok = v[np.isfinite(v)]
            row[k] = float(ok.mean()) if ok.size else math.nan
            row[k + "_err"] = (float(ok.std(ddof=1) / math.sqrt(ok.size)) if ok.size > 1
                               else math.nan)
            row[k + "_chains"] = v.tolist()
        out.append(row)
    return {"turns": turns, "force_pN": chains[0]["force_pN"], "length_nm": chains[0]["length_nm"],
            "chains": len(chains), "samples_per_window": min(c["samples_per_window"] for c in chains),
            "windows": out}
