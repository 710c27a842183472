"""The two states' writhe and torque across the transition: simulation against domains.

    PYTHONPATH=src python scripts/buckled_state_writhe.py [RUNS_DIR] [--json OUT]

For every rung of the longer transition ladders (``F*_L*_transition`` under RUNS_DIR,
default /work/runs: their chain files carry each state's mean writhe), the simulation's
buckled and unbuckled writhe (mean and standard error of the four independent chains), the
torque each state's writhe implies (its twist: tau = 2 pi Kt (dLk - Wr) / L), and the mean
detected contour of a buckled sample (plectoneme_length_nm / p_buckled: the detector's
summed span, which exceeds a domain's contour by 15-20 nm, docs/models.md), against the
domains model of the simulated chain (segment 3 nm) at the same point: its buckled
(detected) and unbuckled states' torque from its per-state torques, their writhe from the
same relation, and its mean detected contour given buckled.  A diagnostic of the jump miss
(docs/domains-history.md, finding 6), not a fit.
"""

from __future__ import annotations

import json
import math
import sys
import warnings
from pathlib import Path

import numpy as np

from plectoneme.models import domains as D
from plectoneme.models import get_model
from plectoneme.validation import SIMULATION_SEGMENT_NM


def _rungs(ladder: Path) -> dict[float, list[dict]]:
    out: dict[float, list[dict]] = {}
    for f in sorted((ladder / "chains").glob("*.json")):
        for r in json.loads(f.read_text())["rungs"]:
            out.setdefault(float(r["turns"]), []).append(r)
    return out


def _mean_err(v: list[float | None]) -> tuple[float, float]:
    a = np.array([x for x in v if x is not None and math.isfinite(x)], float)
    if a.size == 0:
        return math.nan, math.nan
    return float(a.mean()), float(a.std(ddof=1) / math.sqrt(a.size)) if a.size > 1 else math.nan


def diagnose(ladder: Path) -> list[dict]:
    rungs = _rungs(ladder)
    model = get_model("domains")
    rows = []
    for t in sorted(rungs):
        rs = rungs[t]
        F = float(rs[0]["force_pN"])
        L = float(rs[0]["model"]["length"])
        Kt = float(rs[0]["model"]["twist_modulus"])
        chi = L / (2.0 * math.pi * Kt)  # turns of twist per pN nm
        pb, pbe = _mean_err([r["p_buckled"] for r in rs])
        wb, wbe = _mean_err([r["writhe_buckled_turns"] for r in rs])
        wu, wue = _mean_err([r["writhe_unbuckled_turns"] for r in rs])
        cont, conte = _mean_err([r["plectoneme_length_nm"] / r["p_buckled"]
                                 if r["p_buckled"] > 0 else None for r in rs])
        p = model.domain_params(F, {"length": L, "twist_modulus": Kt,
                                    "segment_length": SIMULATION_SEGMENT_NM})
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = D.solve(p, np.array([t]), states=True)
        P, q, tau = res["_P"][:, 0], res["_detected_state"][:, 0], res["_torque_state"][:, 0]
        pm = float((P * q).sum())
        tb = float((P * q * tau).sum() / pm) if pm > 1e-12 else math.nan
        tu = float((P * (1 - q) * tau).sum() / (1 - pm)) if pm < 1 - 1e-12 else math.nan
        rows.append({
            "force_pN": F, "length_nm": L, "turns": t,
            "p_buckled": (pb, pbe), "p_buckled_model": pm,
            "writhe_buckled": (wb, wbe), "writhe_buckled_model": t - tb * chi,
            "writhe_unbuckled": (wu, wue), "writhe_unbuckled_model": t - tu * chi,
            "torque_buckled": (t - wb) / chi, "torque_buckled_model": tb,
            "torque_unbuckled": (t - wu) / chi, "torque_unbuckled_model": tu,
            "contour_given_buckled": (cont, conte),
            "contour_given_buckled_model": float(res["detected_contour_nm"][0] / pm)
            if pm > 1e-12 else math.nan,
        })
    return rows


def main(argv: list[str]) -> int:
    runs = Path(argv[1]) if len(argv) > 1 and not argv[1].startswith("--") else Path("/work/runs")
    out = {}
    for ladder in sorted(runs.glob("F*_L*_transition*")):
        if not (ladder / "chains").is_dir():
            continue
        rows = diagnose(ladder)
        out[ladder.name] = rows
        print(f"\n{ladder.name}: turns | P sim / model | Wr buckled sim / model | Wr unbuckled "
              "sim / model | torque buckled sim / model | contour | buckled sim (span) / model")
        for r in rows:
            print(f"{r['turns']:5.2f} | {r['p_buckled'][0]:.2f} / {r['p_buckled_model']:.2f} | "
                  f"{r['writhe_buckled'][0]:.2f} +- {r['writhe_buckled'][1]:.2f} / "
                  f"{r['writhe_buckled_model']:.2f} | {r['writhe_unbuckled'][0]:.2f} / "
                  f"{r['writhe_unbuckled_model']:.2f} | {r['torque_buckled']:.2f} / "
                  f"{r['torque_buckled_model']:.2f} | {r['contour_given_buckled'][0]:.0f} / "
                  f"{r['contour_given_buckled_model']:.0f}")
    if "--json" in argv:
        Path(argv[argv.index("--json") + 1]).write_text(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
