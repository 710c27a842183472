"""The two states of the simulation against the ``domains`` model's, point by point.

    PYTHONPATH=src python scripts/state_comparison.py [DATA_DIR] [--conditions F0.5_L750 ...]
        [--json OUT]

For every simulated point of each condition in DATA_DIR (default docs/data; the
``*_points.csv`` tables) within two turns of buckling: P(buckled), the unbuckled and
buckled states' mean extensions (the detector's split, docs/models.md "What counts as
buckled"), the total writhe and the torque, beside the model of the simulated chain
(segment 3 nm, the calibrated constants) at the same turns, computed by
``domains.solve(..., states=False)`` (writhe: the stretched part's, the superhelices' and
the loops' shares of dLk).  Used in docs/domains-history.md, finding 8.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path

import numpy as np

from plectoneme.models import domains as D
from plectoneme.models import get_model
from plectoneme.validation import SIMULATION_SEGMENT_NM


def _f(x: str) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def compare(path: Path) -> list[dict]:
    with path.open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    force, length = _f(rows[0]["force_pN"]), _f(rows[0]["length_nm"])
    summary = path.with_name(path.name.replace("_points", "_summary"))
    with summary.open(newline="") as fh:
        tb = _f(next(csv.DictReader(fh))["buckling_turns"])
    rows = [r for r in rows if abs(_f(r["turns"]) - tb) <= 2.0]
    turns = np.array([_f(r["turns"]) for r in rows])
    p = get_model("domains").domain_params(force, {"length": length,
                                                   "segment_length": SIMULATION_SEGMENT_NM})
    m = D.solve(p, turns, states=False)
    wr = m["writhe_stretched_turns"] + m["writhe_plectoneme_turns"] + m["writhe_loops_turns"]
    out = []
    for i, r in enumerate(rows):
        out.append({
            "condition": path.name.replace("_points.csv", ""), "turns": turns[i],
            "p_buckled": (_f(r["p_buckled"]), float(m["p_buckled"][i])),
            "extension_unbuckled_nm": (_f(r["extension_unbuckled_nm"]),
                                       float(m["extension_unbuckled_nm"][i])),
            "extension_buckled_nm": (_f(r["extension_buckled_nm"]),
                                     float(m["extension_buckled_nm"][i])),
            "writhe_turns": (_f(r["writhe_turns"]), float(wr[i])),
            "torque_pNnm": (_f(r["torque_pNnm"]), float(m["torque_pNnm"][i])),
        })
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("data", nargs="?", default="docs/data")
    ap.add_argument("--conditions", nargs="*", help="e.g. F0.5_L750 F2_L750 (default: all)")
    ap.add_argument("--json", help="also write the numbers as JSON")
    a = ap.parse_args(argv)
    paths = sorted(Path(a.data).glob("F*_points.csv"))
    if a.conditions:
        paths = [q for q in paths if q.name.replace("_points.csv", "") in a.conditions]
    if not paths:
        raise SystemExit(f"{a.data}: no matching *_points.csv")
    allrows = []
    for path in paths:
        rows = compare(path)
        allrows += rows
        print(f"{path.name.replace('_points.csv', '')}: simulation / model")
        print("  turns   P(buckled)    ext unbuckled     ext buckled       writhe      torque")
        for r in rows:
            cells = []
            for k, fmt in (("p_buckled", "{:.2f}"), ("extension_unbuckled_nm", "{:.1f}"),
                           ("extension_buckled_nm", "{:.1f}"), ("writhe_turns", "{:.2f}"),
                           ("torque_pNnm", "{:.2f}")):
                s, mo = r[k]
                cells.append("/".join("-" if not math.isfinite(v) else fmt.format(v)
                                      for v in (s, mo)))
            print(f"  {r['turns']:5.2f}  " + "  ".join(f"{c:>13s}" for c in cells))
    if a.json:
        Path(a.json).write_text(json.dumps(allrows, indent=1, default=float))
    return 0


if __name__ == "__main__":
    sys.exit(main())
