"""How far apart are independent ladders of one condition?  Their jump and buckling turns.

    PYTHONPATH=src python scripts/replica_spread.py docs/figures/replica_F2_L750.json \
        docs/figures/replica2_F2_L750.json [...] [--json OUT]

Each argument is a JSON of ``scripts/replica_check.py`` (the reference ladder against one
replica, both summarised by ``sweep.sweep_summary`` on the turns they share).  The
reference's summary is the same in each (checked); with R replicas there are R + 1
independent ladders (different seeds, same moves and chains).  Printed per quantity: each
ladder's value with its own error (the scatter of its 4 chains), their mean, the error of
that mean from the ladders' scatter, s / sqrt(R + 1) (s the standard deviation, ddof 1),
and beside it the error the chains claim for the mean, sqrt(sum e_i^2) / (R + 1), and the
chi^2 per degree of freedom of the ladders about their mean with their own errors: with
honest four-chain errors its mean is 1.7 for three ladders (median 0.87; the errors are
themselves estimates, docs/simulation.md 4.15), not 1.  With three ladders the scatter error is itself
uncertain by about 50%.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

QUANTS = (("buckling_turns", "buckling (turns)", 3), ("jump_nm", "jump (nm)", 1))


def spread(summaries: list[dict]) -> dict:
    out = {}
    for q, _, _ in QUANTS:
        v = [s[q] for s in summaries]
        e = [s[q + "_err"] for s in summaries]
        n = len(v)
        mean = sum(v) / n
        sd = math.sqrt(sum((x - mean) ** 2 for x in v) / (n - 1)) if n > 1 else math.nan
        claimed = math.sqrt(sum(x * x for x in e)) / n
        w = [1.0 / (x * x) for x in e]
        wmean = sum(wi * x for wi, x in zip(w, v)) / sum(w)
        chi2 = sum(((x - wmean) / ei) ** 2 for x, ei in zip(v, e)) / (n - 1) if n > 1 else math.nan
        out[q] = {"values": v, "errors": e, "mean": mean, "scatter_error": sd / math.sqrt(n),
                  "claimed_error": claimed, "chi2_dof": chi2, "ladders": n}
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("replicas", nargs="+", help="JSON files of scripts/replica_check.py")
    ap.add_argument("--json", help="write the result here")
    a = ap.parse_args(argv)
    data = [json.loads(Path(p).read_text())["summaries"] for p in a.replicas]
    ref = data[0]["reference"]
    for p, d in zip(a.replicas, data):
        if any(abs(d["reference"][q] - ref[q]) > 1e-9 for q, _, _ in QUANTS):
            raise SystemExit(f"{p}: its reference summary differs from {a.replicas[0]}'s "
                             "(another reference table or other turns in common)")
    ladders = [ref] + [d["replica"] for d in data]
    res = spread(ladders)
    for q, label, dig in QUANTS:
        r = res[q]
        vals = ", ".join(f"{v:.{dig}f} +- {e:.{dig}f}" for v, e in zip(r["values"], r["errors"]))
        print(f"{label}: {vals} -> mean {r['mean']:.{dig}f} +- {r['scatter_error']:.{dig}f} "
              f"(ladders' scatter; the chains claim +- {r['claimed_error']:.{dig}f}; "
              f"chi^2/dof {r['chi2_dof']:.2f} over {r['ladders']} ladders)")
    if a.json:
        Path(a.json).write_text(json.dumps({"inputs": a.replicas, **res}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
