"""How many end loops (tips) do the simulated plectonemes have?  A snapshot diagnostic.

    PYTHONPATH=src python scripts/plectoneme_tips.py SNAPSHOT_DIR [--segment 3] [--json OUT]

Reads the XYZ snapshots of one simulated chain (``simulate(..., snapshots=N)``, as
``scripts/state_anatomy.py`` makes them) and groups each snapshot's contacts (vertices
i < j at least 45 nm apart along the chain, closer than 10 nm in space) by i + j exactly
as the detector does (gaps of at most 8 in i + j, at least 10 contacts:
``simulation.detect``).  A plectoneme's contacts lie along anti-diagonals i + j = const;
the group that holds the end loop has contacts down to the smallest separation the
criterion allows (the loop's legs first come within 10 nm there), a group made by the
strands' pairing drifting along the superhelix, or the stem of a branched plectoneme, has
none near it.  A *tip* is a group whose smallest (j - i) b is below ``--tip-nm`` (default
150 nm: the 45-nm criterion plus about the 0.4-pN end loop's contour, 81 nm, and the
spread of where its legs first come within 10 nm; the groups' smallest separations at
0.5 pN run from 45 to about 150 nm and then thin out).  Prints per
snapshot class the mean number of groups and of tips, the histogram of the groups'
smallest separations, and how often a snapshot has two tips inside one group's span (a
branched plectoneme: two end loops sharing one stem).  The domains model has one end loop
per domain and no branches (docs/models.md): the comparison is its mean number of domains
(``mean_domains_all``, curls and undetected domains included).
"""

from __future__ import annotations

import argparse
import glob
import json
from pathlib import Path

import numpy as np


def read_positions(path: str) -> np.ndarray:
    with open(path) as fh:
        lines = fh.read().split("\n")
    n = int(lines[0])
    return np.array([[float(x) for x in ln.split()[1:4]] for ln in lines[2:2 + n]])


def groups(pos: np.ndarray, b: float, min_sep_nm: float = 45.0, dist_nm: float = 10.0,
           max_gap: int = 8, min_contacts: int = 10) -> list[dict]:
    """The detector's contact groups of one configuration: span and smallest separation."""
    m_min = int(np.ceil(min_sep_nm / b - 1e-9))
    d2 = ((pos[:, None, :] - pos[None, :, :]) ** 2).sum(-1)
    i, j = np.nonzero(np.triu(d2 < dist_nm**2, k=m_min))
    if i.size == 0:
        return []
    s = i + j
    order = np.argsort(s, kind="stable")
    i, j, s = i[order], j[order], s[order]
    cuts = np.nonzero(np.diff(s) > max_gap)[0] + 1
    out = []
    for lo, hi in zip(np.r_[0, cuts], np.r_[cuts, s.size]):
        if hi - lo < min_contacts:
            continue
        gi, gj = i[lo:hi], j[lo:hi]
        out.append({"first": int(gi.min()), "last": int(gj.max()),
                    "min_sep_nm": float((gj - gi).min() * b), "contacts": int(hi - lo),
                    "apex": float(np.median((gi + gj)[(gj - gi) == (gj - gi).min()]) / 2)})
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("dir")
    ap.add_argument("--segment", type=float, default=3.0, help="segment length b (nm)")
    ap.add_argument("--tip-nm", type=float, default=150.0)
    ap.add_argument("--json", help="write the summary here")
    a = ap.parse_args(argv)
    files = sorted(glob.glob(str(Path(a.dir) / "snapshot_*.xyz")))
    if not files:
        raise SystemExit(f"no snapshot_*.xyz in {a.dir}")
    n_groups, n_tips, branched, seps = [], [], 0, []
    for f in files:
        g = groups(read_positions(f), a.segment)
        tips = [x for x in g if x["min_sep_nm"] < a.tip_nm]
        n_groups.append(len(g))
        n_tips.append(len(tips))
        seps += [x["min_sep_nm"] for x in g]
        # two tips whose apexes lie inside one and the same other group's span
        if any(sum(1 for t in tips if o["first"] < t["apex"] < o["last"]) >= 2
               for o in g if o not in tips):
            branched += 1
    ng, nt = np.array(n_groups), np.array(n_tips)
    buck = ng > 0
    hist, edges = np.histogram(seps, bins=[45, 60, 75, 90, 120, 150, 200, 300, 500, 3000])
    res = {"dir": a.dir, "snapshots": len(files), "tip_nm": a.tip_nm,
           "fraction_with_groups": float(buck.mean()),
           "groups_per_snapshot": float(ng.mean()), "tips_per_snapshot": float(nt.mean()),
           "groups_per_buckled_snapshot": float(ng[buck].mean()) if buck.any() else None,
           "tips_per_buckled_snapshot": float(nt[buck].mean()) if buck.any() else None,
           "fraction_branched": branched / len(files),
           "tips_histogram": {str(k): int((nt == k).sum()) for k in range(int(nt.max()) + 1)},
           "min_sep_histogram_nm": {f"{edges[k]:g}-{edges[k + 1]:g}": int(hist[k])
                                    for k in range(hist.size)}}
    print(json.dumps(res, indent=1))
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
