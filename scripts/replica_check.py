"""Is a simulated point's error honest?  An independent replica against the reference.

    PYTHONPATH=src python scripts/replica_check.py REPLICA_DIR REFERENCE_POINTS_CSV [--json OUT]

REPLICA_DIR: a sweep directory (results.csv) run again with another seed over turns the
reference has; REFERENCE_POINTS_CSV: docs/data/F{F}_L{L}_points.csv.  At every turns both
have, the difference of extension, torque and P(buckled) over the combined error
sqrt(e_ref^2 + e_rep^2) (each error from its own chains' scatter, docs/simulation.md);
then the buckling turns and the jump of each, by the sweep's own code
(``sweep.sweep_summary``) on the same turns only, so that the two are computed alike.
With ``--window-from docs/data/F{F}_L{L}_summary.csv`` also the post-buckling slope and
plateau torque of both over the reference's window (its buckling turns + 1 to + 6), by the
summaries' own fits (``curves``: an unweighted line and a plain mean), for replicas of post-buckling points.
If the errors are honest, z is Student's t with about 6 degrees of freedom (each error from
4 chains' scatter), not a unit normal: chi^2 / n near 1.5, not 1, and |z| up to ~3 is not
rare (docs/simulation.md 4.15).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path

import numpy as np

from plectoneme.curves import PLATEAU_WINDOW_TURNS, _ols_line, _plain_mean
from plectoneme.simulation.sweep import clean_json, sweep_summary

QUANT = (("extension_nm", "extension_sem_nm", "extension (nm)"),
         ("torque_pNnm", "torque_sem_pNnm", "torque (pN nm)"),
         ("p_buckled", "p_buckled_sem", "P(buckled)"))


def _f(x: object) -> float:
    try:
        return float(x)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return math.nan


def read(path: Path) -> dict[float, dict]:
    with path.open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    out = {}
    for r in rows:
        d = {k: (_f(v) if k not in ("ensemble", "grid") else v) for k, v in r.items()}
        for k in ("consistent", "starts_agree", "equilibrated", "errors_reliable"):
            d[k] = r.get(k) == "True"
        out[round(d["turns"], 6)] = d
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("replica")
    ap.add_argument("reference")
    ap.add_argument("--json")
    ap.add_argument("--window-from", metavar="SUMMARY_CSV",
                    help="also the post-buckling slope and plateau torque of both ladders over "
                         "the window buckling + 1 to + 6 turns of this summary's buckling turns "
                         "(for a replica of post-buckling points only, whose own buckling is "
                         "not on its turns), by the summaries' own (unweighted) fits")
    a = ap.parse_args(argv)
    rep = read(Path(a.replica) / "results.csv")
    ref = read(Path(a.reference))
    common = sorted(set(rep) & set(ref))
    if not common:
        raise SystemExit("no turns in common")
    rows, chi2 = [], {q[0]: [] for q in QUANT}
    print("| turns | " + " | ".join(f"{lab}: reference / replica (z)" for _, _, lab in QUANT) + " |")
    print("|---|" + "---|" * len(QUANT))
    for t in common:
        cells, row = [], {"turns": t}
        for key, err, _ in QUANT:
            x, y = ref[t][key], rep[t][key]
            e = math.hypot(ref[t][err], rep[t][err])
            z = (y - x) / e if e > 0 else math.nan
            if math.isfinite(z):
                chi2[key].append(z * z)
            row[key] = {"reference": x, "reference_err": ref[t][err], "replica": y,
                        "replica_err": rep[t][err], "z": z}
            digits = 2 if key != "extension_nm" else 1
            cells.append(f"{x:.{digits}f} +- {ref[t][err]:.{digits}f} / "
                         f"{y:.{digits}f} +- {rep[t][err]:.{digits}f} ({z:+.1f})")
        rows.append(row)
        print(f"| {t:g} | " + " | ".join(cells) + " |")
    stats = {k: {"chi2_per_point": (sum(v) / len(v)) if v else math.nan, "points": len(v)}
             for k, v in chi2.items()}
    print()
    for k, s in stats.items():
        print(f"{k}: chi^2 / n = {s['chi2_per_point']:.2f} over {s['points']} points")
    summ = {}
    for name, pts in (("reference", [ref[t] for t in common]), ("replica", [rep[t] for t in common])):
        s = sweep_summary(pts)
        summ[name] = {k: s[k] for k in ("buckling_turns", "buckling_turns_err", "jump_nm",
                                        "jump_nm_err")}
    b = [summ[n]["buckling_turns"] for n in ("reference", "replica")]
    be = [summ[n]["buckling_turns_err"] for n in ("reference", "replica")]
    j = [summ[n]["jump_nm"] for n in ("reference", "replica")]
    je = [summ[n]["jump_nm_err"] for n in ("reference", "replica")]
    print(f"on turns {common[0]:g}-{common[-1]:g}: buckling {b[0]:.3f} +- {be[0]:.3f} / "
          f"{b[1]:.3f} +- {be[1]:.3f} turns (z = {(b[1] - b[0]) / math.hypot(*be):+.1f}); "
          f"jump {j[0]:.1f} +- {je[0]:.1f} / {j[1]:.1f} +- {je[1]:.1f} nm "
          f"(z = {(j[1] - j[0]) / math.hypot(*je):+.1f})")
    if a.window_from:
        with open(a.window_from, newline="") as fh:
            tb = float(next(csv.DictReader(fh))["buckling_turns"])
        lo, hi = tb + PLATEAU_WINDOW_TURNS[0], tb + PLATEAU_WINDOW_TURNS[1]
        win = [t for t in common if lo - 1e-9 <= t <= hi + 1e-9]
        if len(win) < 3:
            raise SystemExit(f"fewer than 3 common turns in the window {lo:g}-{hi:g}")
        for name, src in (("reference", ref), ("replica", rep)):
            x = np.array(win)
            sl = _ols_line(x, np.array([src[t]["extension_nm"] for t in win]),
                                np.array([src[t]["extension_sem_nm"] for t in win]))
            pl = _plain_mean(np.array([src[t]["torque_pNnm"] for t in win]),
                                np.array([src[t]["torque_sem_pNnm"] for t in win]))
            summ[name].update({"window_turns": [lo, hi], "window_points": len(win),
                               "post_buckling_slope_nm_per_turn": sl[0],
                               "post_buckling_slope_nm_per_turn_err": sl[1],
                               "plateau_torque_pNnm": pl[0], "plateau_torque_pNnm_err": pl[1]})
        for q, lab in (("post_buckling_slope_nm_per_turn", "slope (nm/turn)"),
                       ("plateau_torque_pNnm", "plateau torque (pN nm)")):
            v = [summ[n][q] for n in ("reference", "replica")]
            e = [summ[n][q + "_err"] for n in ("reference", "replica")]
            print(f"window {lo:.2f}-{hi:.2f} turns ({len(win)} common points): {lab} "
                  f"{v[0]:.2f} +- {e[0]:.2f} / {v[1]:.2f} +- {e[1]:.2f} "
                  f"(z = {(v[1] - v[0]) / math.hypot(*e):+.1f})")
    if a.json:
        Path(a.json).write_text(json.dumps(clean_json({"points": rows, "chi2": stats,
                                                  "summaries": summ}), indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
