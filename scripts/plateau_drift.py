"""Does a ladder's post-buckling torque still drift?  Mean torque per window of production.

    PYTHONPATH=src python scripts/plateau_drift.py SWEEP_DIR [SWEEP_DIR ...] [--windows N]

For every chain's ladder checkpoint (``SWEEP_DIR/checkpoints/ladder_*.npz``, written by
``plectoneme simulate``) the production samples of each rung (equilibration discarded, as
in the sweep) are cut into N windows of equal length (default 4); per rung and window the
torque 2 pi (Kt/L)(turns - <Wr>) (the fixed-turns readout of ``simulation.model``) and the
mean extension, averaged over the chains (error: the chains' scatter / sqrt(chains)), and
the mean over the rungs per window.  A ladder whose torque still falls from window to
window has not relaxed (docs/simulation.md 4.22).  A diagnostic only: the reference data
do not use it.  Fixed-turns ladders only (the torque readout of the other ensembles is not
this one).
"""

from __future__ import annotations

import argparse
import glob
import itertools
import json
import math
import sys

import numpy as np


def chain_windows(path: str, n_windows: int) -> tuple[list[float], np.ndarray, np.ndarray]:
    """(turns, torque[rung, window], extension[rung, window]) of one ladder checkpoint."""
    f = np.load(path)
    meta = json.loads(str(f["meta"]))
    every = int(meta["moves"]["sample_every"])
    first = int(meta["equilibrate"]) // every
    n = int(f["done"]) // every
    models = meta["models"]
    if any(m.get("ensemble", "turns") != "turns" for m in models):
        raise SystemExit(f"{path}: not a fixed-turns ladder")
    turns = [float(m["turns"]) for m in models]
    length, kt = float(models[0]["length"]), float(models[0]["twist_modulus"])
    wr, z = f["wr"][:, first:n], f["z"][:, first:n]
    if wr.shape[1] < n_windows:
        raise SystemExit(f"{path}: {wr.shape[1]} production samples, fewer than {n_windows} windows")
    edges = np.linspace(0, wr.shape[1], n_windows + 1).astype(int)
    tq = np.array([[2.0 * math.pi * kt / length * (turns[q] - wr[q, a:b].mean())
                    for a, b in itertools.pairwise(edges)] for q in range(len(turns))])
    ext = np.array([[z[q, a:b].mean() for a, b in itertools.pairwise(edges)]
                    for q in range(len(turns))])
    return turns, tq, ext


def sweep_drift(sweep: str, n_windows: int = 4) -> dict:
    """Per rung and window the chains' mean torque and extension, and the rungs' mean."""
    files = sorted(glob.glob(f"{sweep}/checkpoints/ladder_*.npz"))
    if len(files) < 2:
        raise SystemExit(f"{sweep}: fewer than two ladder checkpoints (chains)")
    runs = [chain_windows(p, n_windows) for p in files]
    turns = runs[0][0]
    if any(r[0] != turns for r in runs):
        raise SystemExit(f"{sweep}: the checkpoints are not chains of one ladder")
    tq = np.array([r[1] for r in runs])
    ext = np.array([r[2] for r in runs])
    return {"turns": turns, "chains": len(files),
            "torque_pNnm": tq.mean(0).tolist(),
            "torque_err_pNnm": (tq.std(0, ddof=1) / math.sqrt(len(files))).tolist(),
            "extension_nm": ext.mean(0).tolist(),
            "mean_torque_by_window": tq.mean(0).mean(0).tolist()}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("sweeps", nargs="+")
    ap.add_argument("--windows", type=int, default=4)
    a = ap.parse_args(argv)
    if a.windows < 2:
        ap.error("--windows must be at least 2")
    for d in a.sweeps:
        r = sweep_drift(d, a.windows)
        print(f"{d}: {r['chains']} chains, {a.windows} windows")
        for q, t in enumerate(r["turns"]):
            tq = " ".join(f"{v:.2f}+-{e:.2f}" for v, e in zip(r["torque_pNnm"][q],
                                                               r["torque_err_pNnm"][q]))
            ext = " ".join(f"{v:.0f}" for v in r["extension_nm"][q])
            print(f"  {t:6.2f} turns: torque {tq}   extension {ext}")
        m = r["mean_torque_by_window"]
        print("  mean torque over the rungs by window: " + " ".join(f"{v:.3f}" for v in m)
              + f"  (first - last {m[0] - m[-1]:+.3f} pN nm)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
