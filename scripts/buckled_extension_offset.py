"""The buckled state's extension at equal writhe: simulation against the domains model.

    PYTHONPATH=src python scripts/buckled_extension_offset.py [RUNS_DIR]

From the per-sample data of the longer transition ladders' checkpoints (RUNS_DIR, default
/work/runs; equilibration discarded, the four chains pooled), the samples with one detected
domain are binned by the detector's span (9 nm bins, >= 300 samples); each bin gives a mean
writhe and a mean extension (both conditional means on the span, so the twist's
fluctuations do not dilute the relation).  The model's detected one-domain states give
their writhe (the twist from the state torque: dLk - tau L / (2 pi Kt)) and extension.  The
difference simulation - model at equal writhe is printed per bin, for the model without the
neck term (its own constants, 0.580 and -1.54 kT) and with it (the default), beside the neck
term's own extension per domain, (3/2) kT / F; and the same offset with each chain binned
alone, mean and standard error of the chains (the error the docs quote).  A diagnostic (docs/domains-history.md, finding 7),
not a fit.
"""

from __future__ import annotations

import glob
import json
import math
import sys
import warnings
from pathlib import Path

import numpy as np

from plectoneme.models import domains as D
from plectoneme.models import get_model
from plectoneme.validation import SIMULATION_SEGMENT_NM

POINTS = (("F0.5_L750_transition", 0.5, 750.0, 4.0), ("F1_L750_transition", 1.0, 750.0, 5.25),
          ("F2_L750_transition", 2.0, 750.0, 7.25), ("F3_L750_transition_long", 3.0, 750.0, 9.0),
          ("F4_L750_transition_long", 4.0, 750.0, 10.5))
NO_NECK = {"confinement": 0.580, "loop_free_energy": -1.54}


def simulated(ladder: Path, turns: float, files: list[str] | None = None) -> np.ndarray:
    """(writhe, extension) per span bin of the one-domain samples at ``turns`` (all the
    ladder's chains pooled, or only the checkpoint ``files`` given)."""
    z, wr, span = [], [], []
    for fn in files if files is not None else sorted(glob.glob(str(ladder / "checkpoints" / "ladder_*.npz"))):
        with np.load(fn) as f:
            meta = json.loads(str(f["meta"]))
            every = meta["moves"]["sample_every"]
            first, done = meta["equilibrate"] // every, int(f["done"]) // every
            b = meta["models"][0]["segment_length"]
            for q, m in enumerate(meta["models"]):
                if m["turns"] != turns:
                    continue
                dom = f["dom"][q][first:done]
                one = dom[:, 0] == 1
                z.append(f["z"][q][first:done][one])
                wr.append(f["wr"][q][first:done][one])
                span.append((dom[one, 2] - dom[one, 1]) * b)
    if not z:
        return np.empty((0, 2))
    Z, W, S = (np.concatenate(v) for v in (z, wr, span))
    rows = []
    for lo in np.arange(30.0, 400.0, 9.0):
        s = (S >= lo) & (S < lo + 9.0)
        if s.sum() >= 300:
            rows.append((W[s].mean(), Z[s].mean()))
    return np.array(rows)


def modelled(force: float, length: float, turns: float, neck: bool) -> tuple[np.ndarray, np.ndarray]:
    m = get_model("domains", neck=neck, end_loop="scaling")
    prm = dict({} if neck else NO_NECK, length=length, segment_length=SIMULATION_SEGMENT_NM)
    p = m.domain_params(force, prm)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = D.solve(p, np.array([turns]), states=True)
    chi = length / (2.0 * math.pi * p.twist_modulus)
    sel = (r["_n"] == 1) & (r["_detected_state"][:, 0] > 0.5)
    wr = turns - chi * r["_torque_state"][sel, 0]
    order = np.argsort(wr)
    return wr[order], r["_ext_state"][sel, 0][order]


def main(argv: list[str]) -> int:
    runs = Path(argv[0]) if argv else Path("/work/runs")
    for name, F, L, t in POINTS:
        sim = simulated(runs / name, t)
        if sim.size == 0:
            print(f"{name}: no checkpoints")
            continue
        print(f"F = {F:g} pN, L = {L:g} nm, {t:g} turns; writhe per bin: "
              + " ".join(f"{w:.2f}" for w in sim[:8, 0]))
        for neck in (False, True):
            wr, z = modelled(F, L, t, neck)
            ok = (sim[:, 0] > wr.min()) & (sim[:, 0] < wr.max())
            off = sim[ok, 1] - np.interp(sim[ok, 0], wr, z)
            kT = get_model("domains").domain_params(F, None).kT
            # the same for each chain alone: the first five bins' mean, scatter of the chains
            per = []
            for fn in sorted(glob.glob(str(runs / name / "checkpoints" / "ladder_*.npz"))):
                one = simulated(runs / name, t, [fn])
                ok1 = (one[:, 0] > wr.min()) & (one[:, 0] < wr.max())
                per.append(float(np.mean((one[ok1, 1] - np.interp(one[ok1, 0], wr, z))[:5])))
            pc = np.array(per)
            print(f"  {'with' if neck else 'without'} the neck: simulation - model "
                  + " ".join(f"{x:+.1f}" for x in off[:8])
                  + f" nm (first five: mean {off[:5].mean():+.1f}; chain by chain "
                  f"{pc.mean():+.1f} +- {pc.std(ddof=1) / math.sqrt(pc.size):.1f}; "
                  f"(3/2) kT/F = {1.5 * kT / F:.1f})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
