"""Calibrate the two effective constants of the ``domains`` model, once, on one simulated hat curve.

    PYTHONPATH=src python scripts/calibrate_domains.py docs/data/F2_L750_points.csv [--json OUT]
        [--end-loop instanton|scaling] [--neck | --no-neck]

``--end-loop``: the model's end loop (default instanton, the model's default; with it the
neck term is off unless ``--neck``, with scaling it is on unless ``--no-neck``).

Data: a simulation sweep's ``results.csv`` (or its directory) at F = 2 pN, L = 750 nm
(columns force_pN, turns, extension_nm, extension_sem_nm, torque_pNnm, torque_sem_pNnm,
p_buckled, p_buckled_sem; the errors are the scatter of the independent chains).  The old
single-run table (docs/figures/sim_hat_curve_F2.csv, no p_buckled) is still read, with
``--error-scale 2`` as in the first calibration.

Objective (fixed before the new data were seen): least squares over ``confinement`` and
``loop_free_energy`` of the extension, the torque and, where the table has it, P(buckled)
(the detector's definition, docs/models.md "What counts as buckled") at every point,
each residual divided by its standard error times ``--error-scale`` with floors of 1 nm,
0.1 pN nm and 0.02.  Kb, Kt, T, d, L are the simulation's (the model's defaults; L read
from the table when it has length_nm).  Points the simulation flags (chains or starts
disagree, not equilibrated) are kept and listed.  Prints the values with their errors
(covariance scaled by chi^2/dof when above 1) and the residuals.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

from plectoneme.models import get_model
from plectoneme.validation import SIMULATION_SEGMENT_NM

FLOORS = {"extension": 1.0, "torque": 0.1, "p_buckled": 0.02}


def read_table(path: str | Path) -> dict[str, np.ndarray]:
    """Columns of a simulation results.csv (a directory means its results.csv)."""
    p = Path(path)
    if p.is_dir():
        p = p / "results.csv"
    with open(p) as fh:
        rows = list(csv.DictReader(fh))
    if not rows:
        raise SystemExit(f"{p}: no rows")

    def col(name: str) -> np.ndarray:
        return np.array([float(r[name]) if r.get(name) not in (None, "") else math.nan
                         for r in rows])

    flags = ("consistent", "starts_agree", "equilibrated", "errors_reliable")
    out = {}
    for k in rows[0]:
        if k in flags:
            continue
        try:
            out[k] = col(k)
        except ValueError:      # a text column (ensemble, grid, ladder): not needed here
            continue
    for k in flags:
        if k in rows[0]:
            out[k] = np.array([r[k] for r in rows], dtype=object)
    order = np.argsort(out["turns"])
    return {k: v[order] for k, v in out.items()}


def calibrate(table: dict[str, np.ndarray], error_scale: float = 1.0,
              use_p_buckled: bool = True,
              segment_length: float = SIMULATION_SEGMENT_NM,
              options: dict | None = None,
              start: tuple[float, float] = (0.55, -5.0)) -> dict:
    """The least-squares calibration described in the module docstring (``start``: the
    initial (confinement, loop_free_energy); an experiment whose model has no finite
    residuals at the default start gives its own)."""
    F = float(table["force_pN"][0])
    t = table["turns"]
    params: dict[str, float] = {"segment_length": segment_length}
    if "length_nm" in table and np.isfinite(table["length_nm"][0]):
        params["length"] = float(table["length_nm"][0])
    z = table["extension_nm"]
    ze = np.maximum(error_scale * table["extension_sem_nm"], FLOORS["extension"])
    q = table["torque_pNnm"]
    qe = np.maximum(error_scale * table["torque_sem_pNnm"], FLOORS["torque"])
    have_p = use_p_buckled and "p_buckled" in table and np.all(np.isfinite(table["p_buckled"]))
    if have_p:
        pb = table["p_buckled"]
        pe = np.maximum(error_scale * np.nan_to_num(table.get("p_buckled_sem", 0 * pb)),
                        FLOORS["p_buckled"])
    model = get_model("domains", **(options or {}))

    def curve(x: np.ndarray):  # type: ignore[no-untyped-def]
        return model.curve(F, t, dict(params, confinement=float(x[0]),
                                      loop_free_energy=float(x[1])))

    def resid(x: np.ndarray) -> np.ndarray:
        c = curve(x)
        parts = [(c.extension_nm - z) / ze, (c.torque_pNnm - q) / qe]
        if have_p:
            parts.append((c.p_buckled - pb) / pe)
        return np.concatenate(parts)

    sol = least_squares(resid, x0=list(start), bounds=([0.05, -30.0], [3.0, 30.0]),
                        x_scale=[0.1, 1.0], diff_step=1e-3)
    dof = max(sol.fun.size - 2, 1)
    chi2 = float(np.sum(sol.fun**2))
    cov = np.linalg.inv(sol.jac.T @ sol.jac) * max(1.0, chi2 / dof)
    err = np.sqrt(np.diag(cov))
    c = curve(sol.x)
    return {
        "force_pN": F, "length_nm": params.get("length", 750.0), "points": int(t.size),
        "segment_length_nm": segment_length,
        # the options as the model resolved them (the neck follows the end loop unless given)
        "options": {k: model.options[k] for k in ("end_loop", "neck")},
        "error_scale": error_scale, "used_p_buckled": bool(have_p),
        "confinement": float(sol.x[0]), "confinement_err": float(err[0]),
        "loop_free_energy_kT": float(sol.x[1]), "loop_free_energy_kT_err": float(err[1]),
        "correlation": float(cov[0, 1] / (err[0] * err[1])),
        "chi2": chi2, "dof": dof, "chi2_dof": chi2 / dof,
        "residuals": {"turns": t.tolist(), "extension_nm": (c.extension_nm - z).tolist(),
                      "torque_pNnm": (c.torque_pNnm - q).tolist(),
                      "p_buckled": (c.p_buckled - pb).tolist() if have_p else None},
        "model": {"extension_nm": c.extension_nm.tolist(), "torque_pNnm": c.torque_pNnm.tolist(),
                  "p_buckled": c.p_buckled.tolist()},
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("csv", help="results.csv of a simulation sweep (or its directory)")
    ap.add_argument("--error-scale", type=float, default=1.0)
    ap.add_argument("--no-p-buckled", action="store_true", help="fit extension and torque only")
    ap.add_argument("--json", help="write the result here")
    ap.add_argument("--segment-length", type=float, default=SIMULATION_SEGMENT_NM,
                    help="the model's stretched part as the simulated discrete chain of "
                         f"this segment (nm; default {SIMULATION_SEGMENT_NM:g}, the "
                         "simulation's); 0: the continuum")
    ap.add_argument("--end-loop", choices=("instanton", "scaling"), default="instanton",
                    help="the model's end loop (eq. D7; default the model's, instanton)")
    neck = ap.add_mutually_exclusive_group()
    neck.add_argument("--no-neck", dest="neck", action="store_false", default=None,
                      help="the model without eq. (D4) (the default with instanton)")
    neck.add_argument("--neck", dest="neck", action="store_true",
                      help="the model with eq. (D4) (the default with scaling)")
    args = ap.parse_args(argv)
    table = read_table(args.csv)
    r = calibrate(table, args.error_scale, not args.no_p_buckled, args.segment_length,
                  {"end_loop": args.end_loop,
                   **({} if args.neck is None else {"neck": args.neck})})
    print(f"data: {args.csv} (F = {r['force_pN']:g} pN, L = {r['length_nm']:g} nm, "
          f"model segment {r['segment_length_nm']:g} nm, options {r['options']}, "
          f"{r['points']} points, error scale {r['error_scale']:g}, "
          f"P(buckled) {'used' if r['used_p_buckled'] else 'not used'})")
    print(f"confinement      = {r['confinement']:.4f} +- {r['confinement_err']:.4f}")
    print(f"loop_free_energy = {r['loop_free_energy_kT']:.3f} +- "
          f"{r['loop_free_energy_kT_err']:.3f} kT   (correlation {r['correlation']:+.2f})")
    print(f"chi2/dof = {r['chi2_dof']:.2f} (dof {r['dof']})")
    flags = {k: table[k] for k in ("consistent", "starts_agree", "equilibrated") if k in table}
    m = r["model"]
    print(" turns   ext sim  model   torque sim model   P sim  model  flags")
    for i, ti in enumerate(table["turns"]):
        bad = [k for k, v in flags.items() if str(v[i]) in ("False", "false")]
        ps = table.get("p_buckled", np.full(table["turns"].size, math.nan))[i]
        print(f"{ti:6.2f}  {table['extension_nm'][i]:7.1f} {m['extension_nm'][i]:7.1f}   "
              f"{table['torque_pNnm'][i]:6.2f} {m['torque_pNnm'][i]:6.2f}   "
              f"{ps:5.2f} {m['p_buckled'][i]:5.2f}  {' '.join('!' + b for b in bad)}")
    if args.json:
        Path(args.json).write_text(json.dumps(r, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
