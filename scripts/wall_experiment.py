"""The domains model at 0.5-1 pN with the simulated chain's stretched part walled at DEGREES.

    PYTHONPATH=src:scripts python scripts/wall_experiment.py DEGREES

An experiment on the stretched part's wall (docs/domains-history.md, finding 13), not the model:
``domains_experiments.use_discrete_wall`` rebuilds the discrete table's slice with the
tangents kept at theta <= DEGREES (~1-2 min), then the summaries (0.05-turn grid to 16 turns)
and the torque at 2, 3, 3.5, 4 turns at 0.5, 0.75 and 1 pN, with the default constants (no
recalibration).  DEGREES = 90 was the model until 2026-12-24 (the forward-hemisphere wall;
with today's constants, so not the old validation table to the digit); the model now is the
whole sphere with the nearer pole's writhe (``domains_experiments.py dgauge 180``, finding 14).
"""

from __future__ import annotations

import sys
import warnings

import domains_experiments as X
import numpy as np

from plectoneme.models import domains as D
from plectoneme.models import get_model


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print(__doc__)
        return 2
    deg = float(argv[0])
    if not 60.0 <= deg <= 162.0:
        print(f"DEGREES must be in [60, 162], got {deg:g}", file=sys.stderr)
        return 2
    if deg != 90.0:
        X.use_discrete_wall(deg)
    D._prepared.cache_clear()
    m = get_model("domains")
    turns = np.array([2.0, 3.0, 3.5, 4.0])
    for F in (0.5, 0.75, 1.0):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            s = m.curve(F, np.arange(0.0, 16.0, 0.05), {"segment_length": 3.0}).transition()
            tq = m.curve(F, turns, {"segment_length": 3.0}).torque_pNnm
        print(f"wall {deg:g} deg, F = {F:g} pN: "
              + ", ".join(f"{q} {s[q]:.2f}" for q in X.QUANT)
              + f", ext0 {s['ext0_nm']:.1f}; torque at 2, 3, 3.5, 4 turns: "
              + ", ".join(f"{float(x):.2f}" for x in tq), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
