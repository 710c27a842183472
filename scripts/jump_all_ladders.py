"""The domains model's jump and buckling turns against every independent ladder of a condition.

    PYTHONPATH=src python scripts/jump_all_ladders.py [docs/figures] [--json OUT] [--label L]

For each condition with replica checks in DIR (``replica_F{F}_L{L}.json``,
``replica2_F{F}_L{L}.json``, ...: ``scripts/replica_check.py``, the reference ladder and one
replica summarised alike on the turns they share), the R + 1 independent ladders' buckling
turns and jump; their mean; its error two ways, from the ladders' scatter s / sqrt(R + 1)
(ddof 1; with two ladders half their difference, itself uncertain by ~70%) and as the
chains claim it, sqrt(sum e_i^2) / (R + 1); and the domains model's value from
``validation_table.json`` in DIR, its relative difference and its distance in units of the
larger of the two errors (``--label``: another model column of the table, e.g. "domains
(scaling loop)", the default before the fourth session of 2026-12-24).  The issue's bar: within 5%, or within two errors where the
simulation's error is larger.  The reference data (docs/data) and the validation table keep
the reference ladders' values: this is the check of how much the verdict depends on which
ladder is the reference.

``--data DIR`` (default docs/data): where a condition's reference in docs/data
(``F{F}_L{L}_summary.csv``) is no longer the ladder its replica checks compared (a longer
ladder merged onto it later, which wins its turns: docs/data/collect.py), the current
reference is one more independent ladder, listed first (eighth session of 2026-12-24:
3 pN, 1500 nm, whose ``_transition_long`` ladder replaced the ``_transition`` one).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import re
import sys
from pathlib import Path

PAT = re.compile(r"^replica(\d*)_F([0-9.]+)_L([0-9.]+)\.json$")
QUANTS = (("buckling_turns", "buckling (turns)", 3), ("jump_nm", "jump (nm)", 1))


def conditions(folder: Path) -> dict[tuple[float, float], list[dict]]:
    out: dict[tuple[float, float], list[dict]] = {}
    for p in sorted(folder.iterdir()):
        m = PAT.match(p.name)
        if m:
            key = (float(m.group(2)), float(m.group(3)))
            out.setdefault(key, []).append(json.loads(p.read_text())["summaries"])
    return out


def model_values(folder: Path, label: str = "domains") -> dict[tuple[float, float], dict[str, float]]:
    table = json.loads((folder / "validation_table.json").read_text())
    if table and label not in table[0]["quantities"]["jump_nm"]:
        raise SystemExit(f"no column {label!r} in {folder / 'validation_table.json'}")
    return {(float(c["force_pN"]), float(c["length_nm"])):
            {q: float(c["quantities"][q][label][0]) for q, _, _ in QUANTS} for c in table}


def current_reference(data: Path, F: float, L: float) -> dict[str, float] | None:
    """The condition's summary in docs/data (buckling and jump with errors), or None."""
    path = data / f"F{F:g}_L{L:g}_summary.csv"
    if not path.is_file():
        return None
    with path.open(newline="") as fh:
        row = next(csv.DictReader(fh), None)
    if row is None:
        return None
    try:
        return {k: float(row[k]) for q, _, _ in QUANTS for k in (q, q + "_err")}
    except (KeyError, ValueError):
        return None


def combine(checks: list[dict], q: str, current: dict[str, float] | None = None) -> dict:
    ref = checks[0]["reference"]
    for c in checks[1:]:  # the reference is the same ladder in every check
        if not math.isclose(c["reference"][q], ref[q], rel_tol=1e-9):
            raise SystemExit(f"replica checks disagree on the reference's {q}")
    v = [ref[q]] + [c["replica"][q] for c in checks]
    e = [ref[q + "_err"]] + [c["replica"][q + "_err"] for c in checks]
    if current is not None and not all(
            math.isclose(current[k], ref[k], rel_tol=1e-6) for k, _, _ in QUANTS):
        # docs/data's reference is a later ladder than the one the checks compared
        v.insert(0, current[q])
        e.insert(0, current[q + "_err"])
    n = len(v)
    mean = sum(v) / n
    sd = math.sqrt(sum((x - mean) ** 2 for x in v) / (n - 1))
    return {"ladders": v, "errors": e, "mean": mean, "scatter_err": sd / math.sqrt(n),
            "claimed_err": math.sqrt(sum(x * x for x in e)) / n}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], allow_abbrev=False)
    ap.add_argument("folder", nargs="?", default="docs/figures")
    ap.add_argument("--json", help="write the table here")
    ap.add_argument("--label", default="domains", help="the model column (default domains)")
    ap.add_argument("--data", default="docs/data",
                    help="the reference tables (default docs/data): a condition whose "
                         "reference there is a later ladder than its checks' gets it as "
                         "one more ladder")
    a = ap.parse_args(argv)
    folder = Path(a.folder)
    data = Path(a.data)
    models = model_values(folder, a.label)
    rows = []
    print(f"| condition | quantity | ladders | mean +- scatter (claimed) | {a.label} | "
          "difference |")
    print("|---|---|---|---|---|---|")
    for (F, L), checks in sorted(conditions(folder).items()):
        current = current_reference(data, F, L)
        for q, label, nd in QUANTS:
            c = combine(checks, q, current)
            mod = models[(F, L)][q]
            err = max(c["scatter_err"], c["claimed_err"])
            rel = (mod - c["mean"]) / c["mean"]
            z = (mod - c["mean"]) / err
            miss = abs(rel) > 0.05 and abs(z) > 2.0
            rows.append({"force_pN": F, "length_nm": L, "quantity": q, **c, "domains": mod,
                         "relative": rel, "z": z, "miss": miss})
            lad = " / ".join(f"{x:.{nd}f} +- {y:.{nd}f}" for x, y in zip(c["ladders"],
                                                                          c["errors"]))
            mtxt = f"**{mod:.{nd}f}**" if miss else f"{mod:.{nd}f}"
            print(f"| F = {F:g} pN, L = {L:g} nm | {label} | {lad} | {c['mean']:.{nd}f} +- "
                  f"{c['scatter_err']:.{nd}f} ({c['claimed_err']:.{nd}f}) | {mtxt} | "
                  f"{100 * rel:+.1f}%, {z:+.1f} errors |")
    if a.json:
        Path(a.json).write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
