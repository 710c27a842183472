"""How the domains model's jump excess depends on force and length (docs/domains-history.md, finding 12).

    PYTHONPATH=src python scripts/jump_excess.py [docs/figures/validation_table.json] [--json OUT]

Reads the validation table (``scripts/validation_table.py --json``) and, for every condition,
the excess of the domains model's jump over the simulation's, J_model - J_sim, with the
simulation's error; in units of kT/F and of kT lambda / (F A) (lambda = sqrt(Kb/F),
A = Kb/kT: the stretched chain's expansion parameter 1/sqrt(Kb F / kT^2) times kT/F).  Then a
weighted fit of excess = k (F / 1 pN)^(-q) at L = 750 nm and over every condition, with the
simulation's errors as they are and doubled (docs/simulation.md 4.12: the four-chain jump
errors are about half the honest ones).  A description of the misses, not part of the model:
its coefficient would be a constant fitted on conditions other than the calibration.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import curve_fit

from plectoneme.units import KB_PN_NM_PER_K

KB, T = 205.0, 300.0   # the reference set's bend modulus (pN nm^2) and temperature (K)


def rows(table: list[dict]) -> list[dict]:
    kT = KB_PN_NM_PER_K * T
    out = []
    for c in sorted(table, key=lambda c: (c["length_nm"], c["force_pN"])):
        q = c["quantities"]["jump_nm"]
        sim, err = q["simulation"]
        model = q["domains"][0]
        F = float(c["force_pN"])
        unit = kT / F * math.sqrt(KB / F) / (KB / kT)   # kT lambda / (F A), nm
        out.append({"force_pN": F, "length_nm": float(c["length_nm"]), "simulation": sim,
                    "simulation_err": err, "domains": model, "excess_nm": model - sim,
                    "excess_kT_over_F": (model - sim) * F / kT,
                    "excess_kT_lambda_over_FA": (model - sim) / unit})
    return out


def power_fit(rs: list[dict], scale: float) -> dict:
    F = np.array([r["force_pN"] for r in rs])
    y = np.array([r["excess_nm"] for r in rs])
    e = scale * np.array([r["simulation_err"] for r in rs])
    p, cov = curve_fit(lambda f, k, q: k * f ** (-q), F, y, p0=(8.0, 1.5), sigma=e,
                       absolute_sigma=True)
    chi2 = float(np.sum(((y - p[0] * F ** (-p[1])) / e) ** 2))
    return {"k_nm_at_1pN": float(p[0]), "k_err": float(math.sqrt(cov[0, 0])),
            "q": float(p[1]), "q_err": float(math.sqrt(cov[1, 1])),
            "chi2_per_dof": chi2 / (len(rs) - 2), "n": len(rs), "error_scale": scale}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 allow_abbrev=False)
    ap.add_argument("table", nargs="?", default="docs/figures/validation_table.json")
    ap.add_argument("--json", help="write the rows and fits here")
    a = ap.parse_args(argv)
    rs = rows(json.loads(Path(a.table).read_text()))
    print("| F (pN) | L (nm) | jump sim | domains | excess (nm) | excess F/kT | "
          "excess / (kT lambda/(F A)) |")
    print("|---|---|---|---|---|---|---|")
    for r in rs:
        e = r["simulation_err"]
        kT = KB_PN_NM_PER_K * T
        unit = r["excess_nm"] / r["excess_kT_lambda_over_FA"]
        print(f"| {r['force_pN']:g} | {r['length_nm']:g} | {r['simulation']:.1f} +- {e:.1f} | "
              f"{r['domains']:.1f} | {r['excess_nm']:+.1f} +- {e:.1f} | "
              f"{r['excess_kT_over_F']:+.2f} +- {e * r['force_pN'] / kT:.2f} | "
              f"{r['excess_kT_lambda_over_FA']:+.1f} +- {e / unit:.1f} |")
    fits = {}
    for label, sel in (("L750", [r for r in rs if r["length_nm"] == 750.0]), ("all", rs)):
        for scale in (1.0, 2.0):
            f = power_fit(sel, scale)
            fits[f"{label}_errors_x{scale:g}"] = f
            print(f"excess = k (F/pN)^-q, {label} ({f['n']} conditions, errors x{scale:g}): "
                  f"k = {f['k_nm_at_1pN']:.2f} +- {f['k_err']:.2f} nm, q = {f['q']:.2f} +- "
                  f"{f['q_err']:.2f}, chi^2/dof = {f['chi2_per_dof']:.2f}")
    if a.json:
        Path(a.json).write_text(json.dumps({"rows": rs, "fits": fits}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
