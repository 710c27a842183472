"""The writhe on the way into buckling, simulation against the domains model.

    PYTHONPATH=src python scripts/transition_writhe.py [docs/data] [--json OUT]
        [--curl-share S --confinement C --loop-free-energy E]

For every condition of the reference set (``DATA/F{F}_L{L}_points.csv``), the points with
0.01 <= P(buckled) <= 0.5 (the simulation's): the simulation's mean writhe (its error from
the four chains) against the default domains model's (the model of the simulated chain,
segment 3 nm, at the condition's length: the sum of its stretched part's, its loops' and
its superhelices' writhe from ``Domains.solve``), and z = (model - simulation) / error.
Prints the rows and the mean and rms of z.  The writhe is not part of the calibration
(``scripts/calibrate_domains.py`` fits extension, torque and P(buckled)), so this is a
check no constant was fitted to (docs/domains-history.md, finding 22).

``--curl-share``: the share of the Coyne loop's Gaussian weight that is a curl's state
(eq. D7', ``domains.CURL_SHARE``, 1/2 in the model; 1 before the sixth session of
2026-12-24), with the constants that share was calibrated with (``--confinement``,
``--loop-free-energy``; the defaults otherwise): 1, 0.570, 0.43 is the model before.
A diagnostic only.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path

import numpy as np

import plectoneme.models.domains as D
from plectoneme.models import get_model

SEGMENT = 3.0   # the simulated chain's segment (nm)
P_RANGE = (0.01, 0.5)


def condition_rows(path: Path, params: dict | None = None) -> list[dict]:
    """The rows of one condition's points file with P(buckled) in P_RANGE, with the model's
    writhe and z (``params``: model parameters beside length and segment)."""
    with path.open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    pick = [r for r in rows if P_RANGE[0] <= float(r["p_buckled"]) <= P_RANGE[1]
            and r["writhe_sem_turns"] not in ("", None) and float(r["writhe_sem_turns"]) > 0]
    if not pick:
        return []
    F, L = float(pick[0]["force_pN"]), float(pick[0]["length_nm"])
    turns = np.array([float(r["turns"]) for r in pick])
    prm = dict(params or {}, length=L, segment_length=SEGMENT)
    res = get_model("domains").solve(F, turns, prm, with_division=True)
    wr = (np.asarray(res["writhe_stretched_turns"]) + res["writhe_loops_turns"]
          + res["writhe_plectoneme_turns"])
    out = []
    for r, t, wm, pm in zip(pick, turns, wr, res["p_buckled"]):
        ws, we = float(r["writhe_turns"]), float(r["writhe_sem_turns"])
        out.append({"force_pN": F, "length_nm": L, "turns": float(t),
                    "p_buckled_sim": float(r["p_buckled"]), "p_buckled_model": float(pm),
                    "writhe_sim": ws, "writhe_sim_err": we, "writhe_model": float(wm),
                    "z": (float(wm) - ws) / we})
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], allow_abbrev=False)
    ap.add_argument("data", nargs="?", default="docs/data")
    ap.add_argument("--json", help="write the rows and the mean and rms of z here")
    ap.add_argument("--curl-share", type=float, help="eq. D7''s share, in (0, 1]")
    ap.add_argument("--confinement", type=float)
    ap.add_argument("--loop-free-energy", type=float, help="kT")
    a = ap.parse_args(argv)
    if a.curl_share is not None:
        if not 0.0 < a.curl_share <= 1.0:
            raise SystemExit(f"--curl-share must be in (0, 1], got {a.curl_share:g}")
        D.CURL_SHARE = a.curl_share
        D._prepared.cache_clear()
    params = {k: v for k, v in (("confinement", a.confinement),
                                ("loop_free_energy", a.loop_free_energy)) if v is not None}
    files = sorted(Path(a.data).glob("F*_L*_points.csv"))
    if not files:
        raise SystemExit(f"{a.data}: no F*_L*_points.csv files")
    rows = [r for f in files for r in condition_rows(f, params)]
    if not rows:
        raise SystemExit(f"{a.data}: no point with P(buckled) in {P_RANGE}")
    print("| F (pN) | L (nm) | turns | P(buckled) sim / model | writhe sim (turns) | model | z |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['force_pN']:g} | {r['length_nm']:g} | {r['turns']:g} | "
              f"{r['p_buckled_sim']:.2f} / {r['p_buckled_model']:.2f} | "
              f"{r['writhe_sim']:.3f} +- {r['writhe_sim_err']:.3f} | {r['writhe_model']:.3f} | "
              f"{r['z']:+.1f} |")
    z = np.array([r["z"] for r in rows])
    summary = {"points": int(z.size), "conditions": len({(r["force_pN"], r["length_nm"])
                                                        for r in rows}),
               "mean_z": float(z.mean()), "rms_z": float(math.sqrt((z ** 2).mean())),
               "curl_share": D.CURL_SHARE, "params": params}
    print(f"\n{summary['points']} points of {summary['conditions']} conditions: mean z "
          f"{summary['mean_z']:+.2f}, rms {summary['rms_z']:.2f} (curl share {D.CURL_SHARE:g})")
    if a.json:
        Path(a.json).write_text(json.dumps({"summary": summary, "rows": rows}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
