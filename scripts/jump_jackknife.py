"""Is a ladder's jump error honest?  The jackknife over its chains against the error it reports.

    PYTHONPATH=src python scripts/jump_jackknife.py SWEEP_DIR [SWEEP_DIR ...] [--json OUT]

SWEEP_DIR: a ``plectoneme simulate`` directory with its ``chains/*.json`` (one record per
independent ladder: docs/simulation.md, section 3).  Per force: the summary of all chains
(``sweep.combine_point`` per rung, then ``sweep.sweep_summary``: what results.csv and
summary.csv hold), and the same with each chain left out in turn; the jackknife error of a
summary is sqrt((n - 1)/n sum_i (x_i - x_mean)^2) over the n leave-one-out values.  The
reported error of the jump is the quadrature sum of the two state extensions' errors at the
crossing, each from the chains' scatter; the jackknife also carries what that leaves out
(the crossing's own scatter moving along both states' slopes, and the correlation of the two
states' means within a chain, which share its run).  With four chains the jackknife error is
itself uncertain by ~40%.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from plectoneme.simulation.sweep import clean_json, combine_point, sweep_summary

QUANTS = ("buckling_turns", "jump_nm", "post_buckling_slope_nm_per_turn",
          "torque_overshoot_pNnm")


def summary(records: list[dict]) -> dict:
    n_rungs = len(records[0]["rungs"])
    return sweep_summary([combine_point(records, q) for q in range(n_rungs)])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], allow_abbrev=False)
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--json", help="write the numbers here")
    a = ap.parse_args(argv)
    out = []
    for d in a.dirs:
        files = sorted(Path(d, "chains").glob("*.json"))
        if not files:
            raise SystemExit(f"{d}: no chains/*.json")
        by_force: dict[float, list[dict]] = {}
        for f in files:
            rec = json.loads(f.read_text())
            by_force.setdefault(float(rec["rungs"][0]["model"]["force"]), []).append(rec)
        for force, recs in sorted(by_force.items()):
            n = len(recs)
            if n < 3:
                print(f"{d}, {force:g} pN: {n} chains, a jackknife needs 3 or more")
                continue
            full = summary(recs)
            loo = [summary(recs[:i] + recs[i + 1:]) for i in range(n)]
            row = {"dir": str(d), "force_pN": force, "chains": n}
            for q in QUANTS:
                vals = [s[q] for s in loo]
                if not all(math.isfinite(v) for v in vals):
                    row[q] = {"value": full[q], "reported_err": full.get(q + "_err"),
                              "jackknife_err": math.nan, "leave_one_out": vals}
                    continue
                m = sum(vals) / n
                jk = math.sqrt((n - 1) / n * sum((v - m) ** 2 for v in vals))
                row[q] = {"value": full[q], "reported_err": full.get(q + "_err"),
                          "jackknife_err": jk, "leave_one_out": vals}
                print(f"{Path(d).name}, {force:g} pN, {q}: {full[q]:.3f} +- "
                      f"{full.get(q + '_err', math.nan):.3f} reported, jackknife +- {jk:.3f} "
                      f"(ratio {jk / full[q + '_err']:.2f}); leave-one-out "
                      + ", ".join(f"{v:.3f}" for v in vals))
            out.append(row)
    if a.json:
        Path(a.json).write_text(json.dumps(clean_json(out), indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
