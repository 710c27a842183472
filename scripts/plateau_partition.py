"""Where the added turns go after buckling: the simulation against ``domains``.

    PYTHONPATH=src python scripts/plateau_partition.py [DATA_DIR] [--json OUT]

Over the post-buckling window of the summaries (buckling_turns + 1 to + 6, as
``curves.transition_summary``'s slope) the slope dz/dLk is the product of the extension
lost per turn of writhe, dz/dWr (the superhelix's geometry: -zeta_s / (w_p - w_s) in the
model), and the fraction of each added turn that becomes writhe, dWr/dLk (1 if the torque
stays flat; 1 - (L / 2 pi Kt) dtau/dLk otherwise).  For each reference condition in DATA_DIR
(docs/data ``F*_L*_points.csv`` and ``_summary.csv``) it fits straight lines to the
simulation's extension, writhe and torque in that window (weighted by the chains' errors,
floored at 1 nm, 0.005 turns and 0.02 pN nm; the slope's error scaled by sqrt(chi^2/dof)
when that exceeds 1) and does the same for the model on a 0.25-turn grid; the model's
writhe is the sum of its three writhe parts (``Domains.solve``).  The window is the
simulation's, for both.  Used in docs/models.md ("domains", the slope).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import warnings
from pathlib import Path

import numpy as np

from plectoneme.models import get_model
from plectoneme.validation import SIMULATION_SEGMENT_NM


def wfit(x: np.ndarray, y: np.ndarray, s: np.ndarray) -> tuple[float, float, float]:
    """Weighted straight line: slope, its error (scaled by sqrt(chi^2/dof) if > 1), chi^2/dof."""
    w = 1.0 / s**2
    A = np.vstack([x, np.ones_like(x)]).T
    C = np.linalg.inv(A.T @ (A * w[:, None]))
    p = C @ (A.T @ (w * y))
    chi = float(np.sum(((y - A @ p) / s) ** 2) / max(x.size - 2, 1))
    return float(p[0]), float(math.sqrt(C[0, 0] * max(chi, 1.0))), chi


def analyse(data: Path) -> list[dict]:
    model = get_model("domains")
    out = []
    for f in sorted(data.glob("F*_L*_points.csv")):
        name = f.name.replace("_points.csv", "")
        with f.open(newline="") as fh:
            rows = list(csv.DictReader(fh))
        with (data / f"{name}_summary.csv").open(newline="") as fh:
            summ = next(csv.DictReader(fh))
        F, L = float(rows[0]["force_pN"]), float(rows[0]["length_nm"])
        tb = float(summ["buckling_turns"])

        def g(k: str, rows: list[dict] = rows) -> np.ndarray:
            return np.array([float(r[k]) for r in rows])

        t = g("turns")
        sel = (t >= tb + 1.0) & (t <= tb + 6.0)
        if sel.sum() < 3:
            continue
        sz = wfit(t[sel], g("extension_nm")[sel], np.maximum(g("extension_sem_nm")[sel], 1.0))
        sw = wfit(t[sel], g("writhe_turns")[sel], np.maximum(g("writhe_sem_turns")[sel], 0.005))
        st = wfit(t[sel], g("torque_pNnm")[sel], np.maximum(g("torque_sem_pNnm")[sel], 0.02))
        tt = np.arange(tb + 1.0, tb + 6.0 + 1e-9, 0.25)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            r = model.solve(F, tt, {"length": L, "segment_length": SIMULATION_SEGMENT_NM},
                            states=False)
        ok = np.isfinite(r["extension_nm"])
        wr = r["writhe_stretched_turns"] + r["writhe_plectoneme_turns"] + r["writhe_loops_turns"]
        mz = float(np.polyfit(tt[ok], r["extension_nm"][ok], 1)[0])
        mw = float(np.polyfit(tt[ok], wr[ok], 1)[0])
        mt = float(np.polyfit(tt[ok], r["torque_pNnm"][ok], 1)[0])
        out.append({
            "condition": name, "force_pN": F, "length_nm": L, "window_turns": [tb + 1, tb + 6],
            "n_points": int(sel.sum()),
            "sim_dz_dLk": sz[0], "sim_dz_dLk_err": sz[1],
            "sim_dWr_dLk": sw[0], "sim_dWr_dLk_err": sw[1],
            "sim_dtau_dLk": st[0], "sim_dtau_dLk_err": st[1],
            "sim_dz_dWr": sz[0] / sw[0],
            "model_dz_dLk": mz, "model_dWr_dLk": mw, "model_dtau_dLk": mt,
            "model_dz_dWr": mz / mw,
        })
    return out


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], allow_abbrev=False)
    ap.add_argument("data", nargs="?", default="docs/data")
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv[1:])
    res = analyse(Path(a.data))
    print("| condition | window (turns) | dz/dLk sim / model (nm/turn) | dWr/dLk sim / model | "
          "dtau/dLk sim / model (pN nm/turn) | dz/dWr sim / model (nm/turn) |")
    print("|---|---|---|---|---|---|")
    for r in res:
        w = r["window_turns"]
        print(f"| {r['condition']} | {w[0]:.2f}-{w[1]:.2f} | {r['sim_dz_dLk']:.1f} +- "
              f"{r['sim_dz_dLk_err']:.1f} / {r['model_dz_dLk']:.1f} | {r['sim_dWr_dLk']:.3f} +- "
              f"{r['sim_dWr_dLk_err']:.3f} / {r['model_dWr_dLk']:.3f} | {r['sim_dtau_dLk']:.3f} +- "
              f"{r['sim_dtau_dLk_err']:.3f} / {r['model_dtau_dLk']:.3f} | {r['sim_dz_dWr']:.1f} / "
              f"{r['model_dz_dWr']:.1f} |")
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv))
