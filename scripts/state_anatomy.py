"""What the two states of the simulation are made of at one (F, turns) point.

    PYTHONPATH=src python scripts/state_anatomy.py --force 2 --turns 7.25 [--steps 3000000]
        [--snapshots 1500] [--seed 11] [--dir DIR] [--json OUT]

Runs one chain of the simulator (no replica exchange: a single straight-start chain, so
P(buckled) is that chain's, not the reference sweep's) with ``--snapshots`` XYZ snapshots
of the production run, or reads the snapshots already in ``--dir``, and sorts every
snapshot by the detector (docs/simulation.md 2c):

* buckled: a detected domain (>= 10 contacts);
* unbuckled, straight: no contact at all and every tangent pointing forward (t_z > 0);
* unbuckled, backward tangent: no contact, but some tangent pointing back (t_z <= 0): a
  curl or a loop in the making;
* unbuckled, sub-threshold: contacts, but no group of 10.

For each class: fraction, mean extension, mean writhe (the sampler's, in the snapshot's
comment line).  Beside it the ``domains`` model's straight state (n = 0), its curls and
undetected domains, and its buckled state at the same point (the default, and with the
scaling end loop, the default before the fourth session of 2026-12-24).  Used in docs/models.md
("domains", the jump).
"""

from __future__ import annotations

import argparse
import glob
import itertools
import json
import re
import sys
import tempfile
from pathlib import Path

import numpy as np

from plectoneme.models import get_model
from plectoneme.simulation.detect import DetectorSettings, detect_plectonemes
from plectoneme.simulation.model import ChainModel
from plectoneme.simulation.sampler import simulate
from plectoneme.validation import SIMULATION_SEGMENT_NM


def read_snapshot(path: str) -> tuple[np.ndarray, float]:
    with open(path) as fh:
        lines = fh.read().split("\n")
    n = int(lines[0])
    pos = np.array([[float(x) for x in ln.split()[1:4]] for ln in lines[2:2 + n]])
    m = re.search(r"writhe_turns=([-0-9.e+]+)", lines[1])
    if m is None:
        raise SystemExit(f"{path}: no writhe_turns in the comment line")
    return pos, float(m.group(1))


def classify(directory: str, segment_length: float) -> dict:
    loose = DetectorSettings(min_contacts=1)
    rows = []
    for f in sorted(glob.glob(str(Path(directory) / "snapshot_*.xyz"))):
        pos, wr = read_snapshot(f)
        t = np.diff(pos, axis=0)
        t /= np.linalg.norm(t, axis=1)[:, None]
        det = detect_plectonemes(pos, segment_length, writhe=False)
        any_contact = detect_plectonemes(pos, segment_length, loose, writhe=False)
        rows.append((pos[-1, 2] - pos[0, 2], len(det), len(any_contact), t[:, 2].min(), wr))
    if not rows:
        raise SystemExit(f"{directory}: no snapshot_*.xyz")
    z, nd, nl, tzmin, wr = np.array(rows).T
    classes = {
        "buckled": nd > 0,
        "unbuckled, straight": (nd == 0) & (nl == 0) & (tzmin > 0),
        "unbuckled, backward tangent": (nd == 0) & (nl == 0) & (tzmin <= 0),
        "unbuckled, sub-threshold contacts": (nd == 0) & (nl > 0),
    }
    out = {"samples": int(z.size), "extension_nm": float(z.mean()), "classes": {}}
    for k, sel in classes.items():
        out["classes"][k] = {"fraction": float(sel.mean()),
                             "extension_nm": float(z[sel].mean()) if sel.any() else None,
                             "writhe_turns": float(wr[sel].mean()) if sel.any() else None}
    # the contact-free unbuckled samples by their most backward tangent: how far the
    # excursions go (docs/domains-history.md, finding 8: at 0.5 pN a quarter of them pass the top
    # of the stretched state's barrier, cos(theta*) = 2 m - 1)
    free = (nd == 0) & (nl == 0)
    edges = (-1.0, -0.7, -0.3, 0.0, 0.2, 0.5, 1.0)
    out["contact_free_by_min_tz"] = []
    for lo, hi in itertools.pairwise(edges):
        sel = free & (tzmin > lo) & (tzmin <= hi)
        out["contact_free_by_min_tz"].append({
            "min_tz": [lo, hi], "fraction_of_unbuckled": float(sel.sum() / max((nd == 0).sum(), 1)),
            "extension_nm": float(z[sel].mean()) if sel.any() else None,
            "writhe_turns": float(wr[sel].mean()) if sel.any() else None})
    u = nd == 0
    out["unbuckled_extension_nm"] = float(z[u].mean()) if u.any() else None
    out["buckled_extension_nm"] = float(z[~u].mean()) if (~u).any() else None
    return out


def model_anatomy(force: float, turns: float, length: float, end_loop: str = "instanton"
                  ) -> dict:
    m = get_model("domains", end_loop=end_loop)
    # the model of the simulated chain (fourth session; the table in docs/models.md was made
    # with the continuum's stretched part and the calibration of its time)
    r = m.solve(force, np.array([turns]), {"length": length,
                                           "segment_length": SIMULATION_SEGMENT_NM})
    P, q = r["_P"][:, 0], r["_detected_state"][:, 0]
    n, e = r["_n"], r["_ext_state"][:, 0]

    def part(w: np.ndarray) -> dict:
        tot = float(w.sum())
        return {"fraction": tot, "extension_nm": float((w * e).sum() / tot) if tot > 0 else None}

    return {"straight (n = 0)": part(P * (n == 0)),
            "undetected domains and curls": part(P * (n > 0) * (1 - q)),
            "buckled (detected)": part(P * q)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("--force", type=float, required=True)
    ap.add_argument("--turns", type=float, required=True)
    ap.add_argument("--length", type=float, default=750.0)
    ap.add_argument("--steps", type=int, default=3_000_000)
    ap.add_argument("--equilibrate", type=int, default=500_000)
    ap.add_argument("--snapshots", type=int, default=1500)
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--dir", help="snapshot directory (reused if it has snapshots)")
    ap.add_argument("--json", help="write the result here")
    a = ap.parse_args(argv)
    d = a.dir or tempfile.mkdtemp(prefix="anatomy_")
    if not glob.glob(str(Path(d) / "snapshot_*.xyz")):
        simulate(ChainModel(force=a.force, turns=a.turns, length=a.length), steps=a.steps,
                 equilibrate=a.equilibrate, seed=a.seed, snapshots=a.snapshots,
                 snapshot_dir=d, progress=False)
    res = {"force_pN": a.force, "turns": a.turns, "length_nm": a.length, "seed": a.seed,
           "steps": a.steps, "simulation": classify(d, 3.0),
           "domains_model": model_anatomy(a.force, a.turns, a.length),
           # the end loop of the default before the fourth session of 2026-12-24
           "domains_model_scaling_loop": model_anatomy(a.force, a.turns, a.length, "scaling")}
    s = res["simulation"]
    print(f"F = {a.force:g} pN, {a.turns:g} turns, L = {a.length:g} nm: {s['samples']} snapshots "
          f"of one chain ({d})")
    for k, v in s["classes"].items():
        ext = "-" if v["extension_nm"] is None else f"{v['extension_nm']:.1f}"
        wr = "-" if v["writhe_turns"] is None else f"{v['writhe_turns']:.2f}"
        print(f"  simulation {k:36s} {v['fraction']:.3f}  extension {ext:>6s} nm  writhe {wr}")
    for b in s["contact_free_by_min_tz"]:
        ext = "-" if b["extension_nm"] is None else f"{b['extension_nm']:.1f}"
        wr = "-" if b["writhe_turns"] is None else f"{b['writhe_turns']:.2f}"
        print(f"  contact-free, min t_z in ({b['min_tz'][0]:+.1f}, {b['min_tz'][1]:+.1f}]: "
              f"{b['fraction_of_unbuckled']:.3f} of the unbuckled, extension {ext:>6s} nm, "
              f"writhe {wr}")
    for label, key in (("domains", "domains_model"), ("scaling", "domains_model_scaling_loop")):
        for k, v in res[key].items():
            ext = "-" if v["extension_nm"] is None else f"{v['extension_nm']:.1f}"
            print(f"  {label:10s} {k:36s} {v['fraction']:.3f}  extension {ext:>6s} nm")
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
