"""The unbuckled molecule's writhe, simulation against the domains model, before buckling.

    PYTHONPATH=src python scripts/prebuckling_writhe.py [docs/data] [--json OUT]

For every 750-nm condition of the reference set (docs/data/F{F}_L750_points.csv), the points
with P(buckled) < 0.02 and dLk > 0: the simulation's mean writhe (its error from the four
chains) against the domains model's (the model of the simulated chain, segment 3 nm: the sum
of its stretched part's, its loops' and its superhelices' writhe from ``Domains.solve``),
their ratio, the simulation's torque and m = tau / (2 sqrt(Kb F)) there, and
a = Kb F / kT^2.  The model's stretched part keeps its tangents in the forward hemisphere
(eq. W1's wall); the simulated chain does not (docs/domains-history.md, findings 2, 8, 11, 13).
``--walls 90 102 114 127``: beside it, the bare stretched part's writhe L w_s(tau) at the
simulation's torque, from the simulated chain's transfer matrix
(``simulation.reference.discrete_twisted_ln_lambda``) with the wall at those angles: an
experiment on the wall's definition (no ends, no curls), not the model.
Until 2026-12-24 the model's stretched part was the 90-degree wall's; now it is the whole
sphere with each bond's writhe from the nearer pole (finding 14), and ``--walls`` adds, as the
last column, the bare stretched part of that definition too ("nearer pole").
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path

import numpy as np

from plectoneme.models import get_model
from plectoneme.simulation.reference import discrete_twisted_ln_lambda
from plectoneme.units import KB_PN_NM_PER_K

KB, T, L = 205.0, 300.0, 750.0
SEGMENT = 3.0   # the simulated chain's segment (nm)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], allow_abbrev=False)
    ap.add_argument("data", nargs="?", default="docs/data")
    ap.add_argument("--json", help="write the rows here")
    ap.add_argument("--walls", type=float, nargs="*", metavar="DEGREES",
                    help="also the bare stretched part's writhe, L w_s(tau) at the simulation's "
                         "torque, of the simulated chain's transfer matrix with its wall at these "
                         "angles (90 is the model's; an experiment on the wall, not the model)")
    a = ap.parse_args(argv)
    kT = KB_PN_NM_PER_K * T
    model = get_model("domains")
    out = []
    lam = {}
    for deg in a.walls or []:
        if not 60.0 <= deg <= 162.0:
            raise SystemExit(f"--walls: each angle must be in [60, 162] degrees, got {deg:g}")
        lam[f"wall {deg:g} deg"] = discrete_twisted_ln_lambda(
            SEGMENT, KB, T, wall_cos=math.cos(math.radians(deg)))[0]
    if a.walls:
        lam["nearer pole"] = discrete_twisted_ln_lambda(SEGMENT, KB, T, wall_cos=-1.0,
                                                        gauge="nearer")[0]
    print("| F (pN) | a = Kb F/kT^2 | turns | m (simulation) | writhe sim (turns) | model | "
          "sim / model |" + "".join(f" {d} |" for d in lam))
    print("|---|---|---|---|---|---|---|" + "---|" * len(lam))
    for path in sorted(Path(a.data).glob("F*_L750_points.csv"),
                       key=lambda p: float(p.name[1:].split("_")[0])):
        rows = list(csv.DictReader(path.open(newline="")))
        F = float(rows[0]["force_pN"])
        pick = [r for r in rows if float(r["p_buckled"]) < 0.02 and float(r["turns"]) > 0]
        if not pick:
            continue
        turns = np.array([float(r["turns"]) for r in pick])
        res = model.solve(F, turns, {"segment_length": SEGMENT, "length": L}, with_division=True)
        wr_model = (np.asarray(res["writhe_stretched_turns"]) + res["writhe_loops_turns"]
                    + res["writhe_plectoneme_turns"])
        for r, t, wm in zip(pick, turns, wr_model):
            ws, we = float(r["writhe_turns"]), float(r["writhe_sem_turns"])
            tau = float(r["torque_pNnm"])
            m = tau / (2.0 * math.sqrt(KB * F))
            row = {"force_pN": F, "a": KB * F / kT ** 2, "turns": float(t), "m": m,
                   "writhe_sim": ws, "writhe_sim_err": we, "writhe_model": float(wm),
                   "ratio": ws / float(wm)}
            walls = ""
            for deg, ll in lam.items():
                # writhe per segment <Omega>/(2 pi) = (kT / 2 pi) d ln(Lambda)/d tau
                h = 0.01
                d = (ll(F, tau + h) - ll(F, tau - h)) / (2.0 * h)
                wr = (L / SEGMENT) * kT * d / (2.0 * math.pi)
                key = deg.replace(" deg", "").replace(" ", "_")
                row[f"writhe_stretched_{key}"] = wr
                walls += f" {wr:.3f} |"
            out.append(row)
            print(f"| {F:g} | {row['a']:.1f} | {t:g} | {m:.2f} | {ws:.3f} +- {we:.3f} | "
                  f"{wm:.3f} | {row['ratio']:.3f} +- {we / wm:.3f} |" + walls)
    if a.json:
        Path(a.json).write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
