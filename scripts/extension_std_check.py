"""The extension's thermal spread, simulation against the domains model, point by point.

    PYTHONPATH=src python scripts/extension_std_check.py [docs/data] [--json OUT]

For every condition of the reference set (``DATA/F{F}_L{L}_points.csv``) and every point,
the simulation's standard deviation of the extension (``extension_std_nm``: over all the
samples of the point's chains) against the default domains model's (``extension_std_nm``
of its curve, the model of the simulated chain, segment 3 nm: the stretched part's thermal
variance kT d<z>/dF in each state plus the spread of the states' mean extensions,
docs/models.md), grouped by the simulation's P(buckled): before buckling (P < 0.01),
across the transition (0.01-0.99, where the spread is mostly the two states' separation)
and after it (P > 0.99).  No constant of the model was fitted to it
(``scripts/calibrate_domains.py`` fits extension, torque and P(buckled)).

The simulation keeps no per-chain spread, so its error is estimated as for a Gaussian
quantity sampled as often as the mean: the chains' scatter of the mean extension, sem,
gives N_eff = (std / sem)^2 independent samples and the spread's relative error
1 / sqrt(2 N_eff) = sem / (sqrt(2) std).  That is an estimate (the spread's correlation
time is not the mean's, and a two-state spread is not Gaussian); the relative differences
are the result, the z values a guide.
"""

from __future__ import annotations

import argparse
import csv
import math
import re
import sys
import warnings
from pathlib import Path

import numpy as np

from plectoneme.cli.helpers import dump_json
from plectoneme.validation import model_curves

REGIMES = (("before buckling", 0.0, 0.01), ("transition", 0.01, 0.99), ("after buckling", 0.99, 1.01))


def _f(x: str) -> float:
    return float(x) if x not in ("", None) else math.nan


def condition_rows(path: Path) -> list[dict]:
    with path.open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    F, L = _f(rows[0]["force_pN"]), _f(rows[0]["length_nm"])
    t = np.array([_f(r["turns"]) for r in rows])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # no-solution points are NaN and left out
        c = model_curves(F, L, t, models=[("domains", "domains", {})])["domains"]
    out = []
    for i, r in enumerate(rows):
        s, sem, p = _f(r["extension_std_nm"]), _f(r["extension_sem_nm"]), _f(r["p_buckled"])
        m = float(c.extension_std_nm[i])
        if not (math.isfinite(s) and math.isfinite(m) and s > 0):
            continue
        err = sem / math.sqrt(2.0) if math.isfinite(sem) else math.nan
        out.append({"force_pN": F, "length_nm": L, "turns": float(t[i]), "p_buckled_sim": p,
                    "std_sim_nm": s, "std_sim_err_nm": err, "std_model_nm": m,
                    "rel": m / s - 1.0, "z": (m - s) / err if err > 0 else math.nan})
    return out


def summarise(rows: list[dict]) -> dict[str, dict]:
    out = {}
    for name, lo, hi in REGIMES:
        sel = [r for r in rows if lo <= r["p_buckled_sim"] < hi]
        rel = np.array([r["rel"] for r in sel])
        z = np.array([r["z"] for r in sel if math.isfinite(r["z"])])
        out[name] = {"points": len(sel),
                     "mean_rel": float(rel.mean()) if rel.size else math.nan,
                     "rms_rel": float(np.sqrt(np.mean(rel ** 2))) if rel.size else math.nan,
                     "max_abs_rel": float(np.abs(rel).max()) if rel.size else math.nan,
                     "mean_z": float(z.mean()) if z.size else math.nan}
    return out


def _key(p: Path) -> tuple[float, float]:
    m = re.match(r"F([0-9.]+)_L([0-9.]+)_points\.csv$", p.name)
    return (float(m.group(2)), float(m.group(1))) if m else (math.inf, math.inf)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("data", nargs="?", default="docs/data")
    ap.add_argument("--json", help="write the rows and the summaries here")
    args = ap.parse_args(argv)
    files = sorted(Path(args.data).glob("F*_L*_points.csv"), key=_key)
    if not files:
        print(f"no F*_L*_points.csv in {args.data}", file=sys.stderr)
        return 1
    every: list[dict] = []
    per: dict[str, dict] = {}
    print("| condition | " + " | ".join(f"{n} (n, mean, max)" for n, _, _ in REGIMES) + " |")
    print("|---|" + "---|" * len(REGIMES))
    for f in files:
        rows = condition_rows(f)
        every += rows
        s = summarise(rows)
        label = f.name[: -len("_points.csv")]
        per[label] = s
        cells = [f"{v['points']}, {100 * v['mean_rel']:+.1f}%, {100 * v['max_abs_rel']:.1f}%"
                 if v["points"] else "-" for v in s.values()]
        print(f"| {label} | " + " | ".join(cells) + " |")
    total = summarise(every)
    print()
    for name, v in total.items():
        print(f"{name}: {v['points']} points, model / simulation - 1 = {100 * v['mean_rel']:+.2f}% "
              f"on average (rms {100 * v['rms_rel']:.2f}%, largest {100 * v['max_abs_rel']:.1f}%), "
              f"mean z {v['mean_z']:+.2f}")
    if args.json:  # the project's one JSON writer (NaN -> null)
        Path(args.json).write_text(dump_json({"summary": total, "conditions": per,
                                              "rows": every}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
