"""Copy the reference runs' tables into docs/data and print the reference table.

    python docs/data/collect.py [RUNS_DIR] [--base docs/data]      (default /work/runs)

``--base DIR``: conditions and ladders whose sweep directories are not in RUNS_DIR are
taken from DIR's tables as an earlier run of this script wrote them (a new machine has
docs/data but not the raw runs), so a new ladder merges onto them.

For every finished sweep directory RUNS_DIR/F{F}_L{L} (see run_reference.sh) it writes

* ``F{F}_L{L}_points.csv``: the sweep's results.csv (one row per point);
* ``F{F}_L{L}_summary.csv``: its summary.csv (transition quantities with errors);
* ``F{F}_L{L}_histograms.csv``: the extension histograms of all points (turns, bin, count);

and prints the markdown table of docs/simulation.md section 4.8 and the chi^2/dof of
each curve about a smooth curve (weighted cubic polynomials, fitted separately to the
points at least one turn below and one turn above buckling; see ``chi2_smooth``).
"""

from __future__ import annotations

import csv
import math
import re
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
QUANT = [("ext0_nm", "ext0 (nm)", 1), ("buckling_turns", "buckling (turns)", 2),
         ("jump_nm", "jump (nm)", 1), ("post_buckling_slope_nm_per_turn", "slope (nm/turn)", 1),
         ("plateau_torque_pNnm", "plateau (pN nm)", 2),
         ("torque_overshoot_pNnm", "overshoot (pN nm)", 2)]


def _f(x: str) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def read_csv(path: Path) -> list[dict]:
    with path.open(newline="") as fh:
        return list(csv.DictReader(fh))


def chi2_smooth(rows: list[dict], key: str, err: str, within: str, sel) -> tuple[float, float, int]:
    """chi^2/dof of the selected points about a weighted cubic (dof = n - 4), with two error
    models: (1) each point's own error from the scatter of its 4 chains, which is itself
    uncertain (3 dof: chi^2/dof is then expected near 3, the variance of Student's t with
    3 dof, even for correct errors); (2) pooled: the within-chain errors times one factor
    for the whole curve, sqrt(mean(scatter^2 / within^2)), an error estimate with many
    degrees of freedom (chi^2/dof expected near 1). Returns (chi2_scatter, chi2_pooled, n)."""
    pts = [r for r in rows if sel(r)]
    if len(pts) < 6:
        return math.nan, math.nan, len(pts)
    t = np.array([_f(r["turns"]) for r in pts])
    y = np.array([_f(r[key]) for r in pts])
    s = np.array([_f(r[err]) for r in pts])
    w = np.array([_f(r[within]) for r in pts])
    ok = np.isfinite(y) & np.isfinite(s) & (s > 0) & np.isfinite(w) & (w > 0)
    t, y, s, w = t[ok], y[ok], s[ok], w[ok]
    out = []
    for e in (s, w * math.sqrt(np.mean((s / w) ** 2))):
        c = np.polyfit(t, y, 3, w=1 / e)
        out.append(float(np.sum(((y - np.polyval(c, t)) / e) ** 2)) / (t.size - 4))
    return out[0], out[1], int(t.size)


def _points_of(d: Path) -> list[dict]:
    rows = read_csv(d / "results.csv")
    for r in rows:
        r["ladder"] = d.name
    return rows


def _hist_rows(d: Path) -> dict[float, list[str]]:
    out: dict[float, list[str]] = {}
    for h in d.glob("hist_*.csv"):
        turns = float(h.name.split("_Lk")[1].split("_")[0])
        out[turns] = [f"{turns:g},{r['extension_left_nm']},{r['extension_right_nm']},{r['count']}"
                      for r in read_csv(h)]
    return out


#: the order in which a condition's ladders are applied (later wins shared turns); unknown
#: suffixes come after these, by name
LADDER_ORDER = {"": 0, "transition": 1, "transition_long": 2, "plateau": 3}


def _ladder_key(name: str) -> tuple[int, str]:
    return (LADDER_ORDER.get("_".join(name.split("_")[2:]), len(LADDER_ORDER)), name)


def base_ladders(base: Path, name: str) -> dict[str, tuple[list[dict], dict[float, list[str]]]]:
    """The ladders of condition ``name`` as an earlier collect.py left them in ``base``
    (its ``{name}_points.csv``, each row with its ladder, and ``{name}_histograms.csv``):
    for conditions whose raw sweep directories are gone (a new machine keeps docs/data
    only), so that a new ladder can be merged onto them.  Only the points that won the
    earlier merge are there, each histogram with its point."""
    pts = base / f"{name}_points.csv"
    if not pts.exists():
        return {}
    out: dict[str, tuple[list[dict], dict[float, list[str]]]] = {}
    for r in read_csv(pts):
        out.setdefault(r["ladder"], ([], {}))[0].append(r)
    hfile = base / f"{name}_histograms.csv"
    if hfile.exists():
        owner = {_f(r["turns"]): lad for lad, (rows, _) in out.items() for r in rows}
        for r in read_csv(hfile):
            t = _f(r["turns"])
            if t in owner:
                out[owner[t]][1].setdefault(t, []).append(
                    f"{t:g},{r['extension_left_nm']},{r['extension_right_nm']},{r['count']}")
    return out


def merge_condition(dirs: list[Path], base: Path | None = None, name: str = ""
                    ) -> tuple[list[dict], dict[float, list[str]]]:
    """One condition's points (sorted by turns) and histogram rows from its ladders: the
    main ladder first, then the supplementary ones in LADDER_ORDER, a later ladder's point
    replacing an earlier one's at the same turns.  With ``base``, the ladders of that
    directory's tables (``base_ladders``) whose sweep directory is not among ``dirs`` take
    part too, in the same order."""
    parts = [(d.name, _points_of(d), _hist_rows(d)) for d in dirs]
    if base is not None:
        present = {d.name for d in dirs}
        parts += [(lad, rows, h) for lad, (rows, h) in base_ladders(base, name).items()
                  if lad not in present]
    merged: dict[float, dict] = {}
    for _, rows, _h in sorted(parts, key=lambda q: _ladder_key(q[0])):
        for r in rows:
            merged[_f(r["turns"])] = r
    # each point's histogram from the ladder whose point won (none if it has none)
    of_ladder = {name: h for name, _, h in parts}
    hists = {t: of_ladder[r["ladder"]][t] for t, r in merged.items()
             if t in of_ladder.get(r["ladder"], {})}
    return [merged[t] for t in sorted(merged)], hists


def _summary_of(points: list[dict]) -> dict:
    """The transition summary of merged points (the sweep's own code)."""
    from plectoneme.simulation.sweep import SUMMARY_COLUMNS, sweep_summary

    num = [{k: (_f(v) if k not in ("ladder", "grid", "ensemble") else v) for k, v in r.items()}
           for r in points]
    s = sweep_summary(num)
    row = {"force_pN": points[0]["force_pN"], "length_nm": points[0]["length_nm"],
           "grid": "+".join(sorted({r["ladder"] for r in points})), "n_points": len(points),
           "turns_min": min(_f(r["turns"]) for r in points),
           "turns_max": max(_f(r["turns"]) for r in points)}
    row.update({k: ("" if not math.isfinite(v) else v) for k, v in s.items()
                if k in SUMMARY_COLUMNS})
    return row


def is_replica(name: str) -> bool:
    """An independent rerun of a ladder (``F2_L750_replica``, ``_replica2``, ...): a check
    of the errors (scripts/replica_check.py), never merged into the tables."""
    return re.search(r"_replica\d*$", name) is not None


def main(argv: list[str]) -> int:
    """Merge the runs of each condition F{F}_L{L} (the main ladder and, where they were run,
    supplementary ladders ``F{F}_L{L}_SUFFIX``: a finer ``_transition`` ladder, better swaps
    across the transition, a 4x longer ``_transition_long`` ladder across it, and a longer
    ``_plateau`` ladder after it (the longest equilibration, 2e6 moves: it wins the
    post-buckling turns it shares with a transition ladder), applied in that order: a later
    ladder's points take precedence at the turns it shares with an earlier one), write the
    tables and print the reference table.  ``F{F}_L{L}_replica`` directories (and
    ``_replica2``, ``_replica3``, ...) are not merged: they are independent reruns for
    scripts/replica_check.py."""
    args = list(argv[1:])
    base = None
    if "--base" in args:
        i = args.index("--base")
        base = Path(args[i + 1])
        del args[i:i + 2]
    runs = Path(args[0]) if args else Path("/work/runs")
    table = ["| condition | " + " | ".join(q[1] for q in QUANT) + " | mean domains (plateau) |",
             "|---|" + "---|" * (len(QUANT) + 1)]
    chis = []
    conditions: dict[str, list[Path]] = {}
    for d in sorted(runs.glob("F*_L*")):
        if is_replica(d.name):
            continue  # an independent rerun to check the errors (scripts/replica_check.py)
        if d.is_dir() and (d / "summary.csv").exists():
            conditions.setdefault("_".join(d.name.split("_")[:2]), []).append(d)
    if base is not None:  # the conditions kept in base only, re-merged from their tables
        for f in sorted(base.glob("F*_L*_points.csv")):
            conditions.setdefault(f.name.replace("_points.csv", ""), [])
    for name, dirs in sorted(conditions.items()):
        points, hists = merge_condition(dirs, base, name)
        # every column of every ladder, in first-seen order (a ladder run by a newer
        # simulator may have a column the older ones lack: empty there)
        cols = list(dict.fromkeys(k for pt in points for k in pt))
        with (HERE / f"{name}_points.csv").open("w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=cols, lineterminator="\n", restval="")
            w.writeheader()
            w.writerows(points)
        s = _summary_of(points)
        with (HERE / f"{name}_summary.csv").open("w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(s.keys()), lineterminator="\n")
            w.writeheader()
            w.writerow(s)
        lines = ["turns,extension_left_nm,extension_right_nm,count"]
        for t in sorted(hists):
            lines += hists[t]
        (HERE / f"{name}_histograms.csv").write_text("\n".join(lines) + "\n")
        cells = []
        for key, _, nd in QUANT:
            v, e = _f(s.get(key, "")), _f(s.get(key + "_err", ""))
            cells.append("n.d." if not math.isfinite(v) else f"{v:.{nd}f} +- {e:.{nd}f}")
        md = _f(s.get("mean_domains_at_plateau", ""))
        table.append(f"| F = {_f(s['force_pN']):g} pN, L = {_f(s['length_nm']):g} nm | "
                     + " | ".join(cells) + f" | {md:.2f} |")
        tb = _f(s.get("buckling_turns", ""))
        for label, sel in (("unbuckled (turns <= buckling - 1)",
                            lambda r, tb=tb: _f(r["turns"]) <= tb - 1),
                           ("buckled (turns >= buckling + 1)",
                            lambda r, tb=tb: _f(r["turns"]) >= tb + 1)):
            cz, pz, n = chi2_smooth(points, "extension_nm", "extension_sem_nm",
                                    "extension_sem_within_nm", sel)
            ct, pt_, _ = chi2_smooth(points, "torque_pNnm", "torque_sem_pNnm",
                                     "torque_sem_within_pNnm", sel)
            chis.append(f"| {name} | {label} | {n} | {cz:.2f} / {pz:.2f} | {ct:.2f} / {pt_:.2f} |")
        flagged = [r["turns"] for r in points if r.get("consistent") == "False"
                   or r.get("starts_agree") == "False"]
        worst = max((_f(r["extension_sem_nm"]) for r in points), default=math.nan)
        over = [r["turns"] for r in points if _f(r["extension_sem_nm"]) > 3.0]
        ladders = sorted({d.name for d in dirs} | {r["ladder"] for r in points}, key=_ladder_key)
        print(f"{name}: {len(points)} points from {', '.join(ladders)}; largest "
              f"extension error {worst:.2f} nm; error > 3 nm at turns {over}; flagged (chains "
              f"or starts disagree) at turns {flagged}")
    print()
    print("\n".join(table))
    print()
    print("| condition | points | n | chi^2/dof extension (own / pooled errors) | "
          "chi^2/dof torque (own / pooled errors) |")
    print("|---|---|---|---|---|")
    print("\n".join(chis))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv))
