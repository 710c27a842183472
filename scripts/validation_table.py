"""Regenerate the validation table of docs/models.md ("domains: validation") from the runs.

    PYTHONPATH=src python scripts/validation_table.py [RUNS] [--out FILE] [--json FILE]

RUNS: a directory of simulation sweep directories (each with results.csv and summary.csv;
default /work/runs, later docs/data), or one sweep directory.  For every condition the
simulation's summary.csv is put beside domains, marko2007 and purohit2008 (both closures),
each model's six quantities computed by HatCurve.transition() (curves.transition_summary)
on a 0.05-turn grid (``--grid simulation``: on the simulation's turns); misses of the issue-11 bar (> 5% and > 2 combined errors) in bold.
Prints the Markdown table (or writes it to --out).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from plectoneme.curves import TRANSITION_QUANTITIES
from plectoneme.validation import SCALING_LABEL, count_misses, markdown_table, validate


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("runs", nargs="?", default="/work/runs")
    ap.add_argument("--out", help="write the Markdown here instead of printing it")
    ap.add_argument("--json", help="also write the numbers as JSON")
    ap.add_argument("--grid", choices=("fine", "simulation"), default="fine",
                    help="models on a 0.05-turn grid (default) or on the simulation's turns")
    ap.add_argument("--sensitivity", action="store_true",
                    help="also the domains model's summaries at detect_min_contour = 45, 60 nm")
    args = ap.parse_args(argv)
    res = validate(args.runs, grid=args.grid)
    if not res:
        print(f"no condition (results.csv + summary.csv) under {args.runs}", file=sys.stderr)
        return 1
    text = markdown_table(res)
    nm, nc = count_misses(res), sum(1 for c, _, _ in res if not c.is_calibration)
    other = (f"; {SCALING_LABEL}: {count_misses(res, SCALING_LABEL)}"
             if SCALING_LABEL in res[0][1] else "")
    text += (f"\nMisses of domains outside the calibration condition: {nm} "
             f"(conditions other than the calibration: {nc}{other}).\n")
    if args.sensitivity:
        text += "\nSensitivity of domains to the detector's minimum contour (45 / 54 / 60 nm):\n\n"
        text += "| condition | quantity | 45 nm | 54 nm | 60 nm |\n|---|---|---|---|---|\n"
        alt = {a: validate(args.runs, domains_params={"detect_min_contour": a},
                           models=[("domains", "domains", {})]) for a in (45.0, 60.0)}
        for i, (c, _, cmp_) in enumerate(res):
            for q in ("buckling_turns", "jump_nm"):
                v = [alt[45.0][i][2][q]["domains"][0], cmp_[q]["domains"][0],
                     alt[60.0][i][2][q]["domains"][0]]
                text += f"| {c.label} | {q} | " + " | ".join(f"{x:.3g}" for x in v) + " |\n"
    if args.out:
        Path(args.out).write_text(text)
    else:
        print(text)
    if args.json:
        def clean(x):
            return None if isinstance(x, float) and not math.isfinite(x) else x
        data = [{"force_pN": c.force, "length_nm": c.length, "path": str(c.path),
                 "quantities": {q: {k: [clean(v) for v in vals] for k, vals in cmp_[q].items()}
                                for q in TRANSITION_QUANTITIES}}
                for c, _, cmp_ in res]
        Path(args.json).write_text(json.dumps(data, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
