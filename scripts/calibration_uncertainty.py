"""How uncertain are the domains model's predictions from its calibration alone?

    PYTHONPATH=src python scripts/calibration_uncertainty.py [docs/data] \
        [--calibration docs/figures/domains_calibration_F2_L750.json] [--json OUT]

The model's two effective constants (confinement c, loop_free_energy) of the end loop the
calibration file names (its "options"; the default's file is the instanton's, the scaling
end loop's is ``domains_calibration_F2_L750_scaling.json``) come from one fit to
the F = 2 pN, L = 750 nm simulation (scripts/calibrate_domains.py), with standard errors and
a correlation.  Here each of the six summaries of every condition of the validation table
(``plectoneme.validation.validate``, the same code and 0.05-turn grid) is differentiated by
central differences in the two constants (steps of 1 standard error), and the covariance
propagated, sigma^2 = J C J^T; printed beside the miss it would have to explain, and with
the errors scaled by sqrt(chi^2/dof) of the calibration (the usual inflation where a fit's
residuals scatter more than their errors).  A summary whose calibration error is much
smaller than its miss cannot be mended by re-choosing the constants within their errors.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from plectoneme.curves import TRANSITION_QUANTITIES
from plectoneme.validation import validate


def summaries(runs: str, params: dict[str, float], options: dict[str, object]
              ) -> list[tuple[str, dict[str, float], dict[str, tuple]]]:
    out = []
    for c, _, cmp_ in validate(runs, domains_params=params,
                               models=[("domains", "domains", options)]):
        out.append((c.label + (" (calibration)" if c.is_calibration else ""),
                    {q: float(cmp_[q]["domains"][0]) for q in TRANSITION_QUANTITIES},
                    {q: tuple(cmp_[q]["simulation"]) for q in TRANSITION_QUANTITIES}))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], allow_abbrev=False)
    ap.add_argument("runs", nargs="?", default="docs/data")
    ap.add_argument("--calibration", default="docs/figures/domains_calibration_F2_L750.json")
    ap.add_argument("--json", help="write the numbers here")
    a = ap.parse_args(argv)
    cal = json.loads(Path(a.calibration).read_text())
    # the model the constants belong to (a file without options is the scaling end loop's
    # with the neck, the default until the fourth session of 2026-12-24)
    options = dict(cal.get("options") or {"end_loop": "scaling", "neck": True})
    names = ("confinement", "loop_free_energy")
    centre = np.array([cal["confinement"], cal["loop_free_energy_kT"]])
    err = np.array([cal["confinement_err"], cal["loop_free_energy_kT_err"]])
    rho = float(cal["correlation"])
    cov = np.array([[err[0] ** 2, rho * err[0] * err[1]], [rho * err[0] * err[1], err[1] ** 2]])
    inflate = math.sqrt(max(float(cal["chi2_dof"]), 1.0))
    base = summaries(a.runs, dict(zip(names, centre)), options)
    grads = []
    for k in range(2):
        step = np.zeros(2)
        step[k] = err[k]
        hi = summaries(a.runs, dict(zip(names, centre + step)), options)
        lo = summaries(a.runs, dict(zip(names, centre - step)), options)
        grads.append([{q: (h[1][q] - lo_[1][q]) / (2 * err[k]) for q in TRANSITION_QUANTITIES}
                      for h, lo_ in zip(hi, lo)])
    rows = []
    print(f"constants: c = {centre[0]:.4f} +- {err[0]:.4f}, loop_free_energy = "
          f"{centre[1]:.3f} +- {err[1]:.3f} kT, correlation {rho:+.2f}; chi^2/dof "
          f"{cal['chi2_dof']:.2f} (errors x {inflate:.2f} in the last column)\n")
    print("| condition | quantity | simulation | domains | calibration error | "
          "x sqrt(chi^2/dof) | miss / calibration error |")
    print("|---|---|---|---|---|---|---|")
    for i, (label, vals, sims) in enumerate(base):
        for q in TRANSITION_QUANTITIES:
            J = np.array([grads[0][i][q], grads[1][i][q]])
            s = float(math.sqrt(max(J @ cov @ J, 0.0)))
            sim, serr = sims[q]
            d = vals[q] - sim
            ratio = d / (inflate * s) if s > 0 else math.inf
            rows.append({"condition": label, "quantity": q, "simulation": sim,
                         "simulation_err": serr, "domains": vals[q],
                         "calibration_err": s, "calibration_err_inflated": inflate * s,
                         "d_dconfinement": float(J[0]), "d_dloop_free_energy": float(J[1])})
            print(f"| {label} | {q} | {sim:.3f} +- {serr:.3f} | {vals[q]:.3f} | {s:.3f} | "
                  f"{inflate * s:.3f} | {ratio:+.1f} |")
    if a.json:
        Path(a.json).write_text(json.dumps({"constants": dict(zip(names, centre.tolist())),
                                            "errors": err.tolist(), "correlation": rho,
                                            "inflation": inflate, "rows": rows}, indent=1)
                                + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
