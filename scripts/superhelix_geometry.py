"""The simulated superhelix's inter-strand distance against the domains model's 2r.

    PYTHONPATH=src python scripts/superhelix_geometry.py [DIR ...] [--json OUT]

DIR: snapshot directories of ``scripts/state_anatomy.py`` (default: every directory under
/work/runs/anatomy with snapshot_*.xyz files, named F{force}_{100 x turns}, e.g. F2_725).
For every domain the simulation's detector finds (docs/simulation.md 2c), its tip is the
middle of its span; the vertices of one strand from the domain's root to l1/2 before the
tip (l1 the model's end loop at the point's torque, so that the loop is left out) are
paired with the nearest vertex of the other strand, and that distance is the strands'
separation, 2r for an ideal superhelix.  Per point: its median and quartiles, the fraction
below the detector's 10-nm contact distance, against the model's 2r (the superhelix of
eq. D1's minimisation at the torque of the model's own buckled state at that point).

One chain per point (state_anatomy.py), near the transition: the domains are the first,
short ones, and only detected ones (they have >= 10 contacts, so the tighter ones), so
these numbers show the geometry, they are not reference values with errors.  Vertex
resolution (b = 3 nm) biases the nearest-vertex distance up by up to ~0.2 nm at 5 nm.
"""

from __future__ import annotations

import argparse
import glob
import json
import re
import sys
from pathlib import Path

import numpy as np

from plectoneme.models import domains as D
from plectoneme.models import get_model
from plectoneme.simulation.detect import detect_plectonemes
from plectoneme.validation import SIMULATION_SEGMENT_NM

B = SIMULATION_SEGMENT_NM


def read_snapshot(path: str) -> np.ndarray:
    with open(path) as fh:
        lines = fh.read().split("\n")
    n = int(lines[0])
    return np.array([[float(x) for x in ln.split()[1:4]] for ln in lines[2:2 + n]])


def model_geometry(force: float, turns: float, length: float = 750.0) -> dict:
    """The model's superhelix (2r, pitch angle) and loop at the torque of its buckled state."""
    m = get_model("domains")
    p = m.domain_params(force, {"length": length, "segment_length": B})
    r = D.solve(p, np.array([turns]))
    P, tau_s, q = r["_P"][:, 0], r["_torque_state"][:, 0], r["_detected_state"][:, 0]
    tau = float((P * q * tau_s).sum() / (P * q).sum())   # the buckled states' mean torque
    T = D.tables(p)
    return {"torque_pNnm": tau, "two_r_nm": 2.0 * float(np.interp(tau, T["tau"], T["radius"])),
            "alpha_deg": float(np.degrees(np.interp(tau, T["tau"], T["alpha"]))),
            "loop_nm": float(np.interp(tau, T["tau"], T["loop_length"]))}


def analyse(directory: str) -> dict:
    files = sorted(glob.glob(str(Path(directory) / "snapshot_*.xyz")))
    if not files:
        raise SystemExit(f"{directory}: no snapshot_*.xyz")
    m = re.search(r"F([0-9.]+)_([0-9]+)$", Path(directory).name)
    if m is None:
        raise SystemExit(f"{directory}: name is not F<force>_<100 x turns>")
    force, turns = float(m.group(1)), int(m.group(2)) / 100.0
    geo = model_geometry(force, turns)
    skip = round(0.5 * geo["loop_nm"] / B)  # vertices of the loop, per strand
    dist, domains = [], 0
    for f in files:
        pos = read_snapshot(f)
        for d in detect_plectonemes(pos, B, writhe=False):
            s, e = d["start"], d["end"]
            tip = (s + e) // 2
            inner = range(s + 2, tip - skip)
            if len(inner) < 3:
                continue
            domains += 1
            other = pos[tip + 1:min(e + 4, len(pos))]
            for i in inner:
                dist.append(float(np.min(np.linalg.norm(other - pos[i], axis=1))))
    x = np.array(dist)
    out = {"force_pN": force, "turns": turns, "snapshots": len(files), "domains": domains,
           "model": geo}
    if x.size:
        out.update({"separation_median_nm": float(np.median(x)),
                    "separation_quartiles_nm": [float(np.percentile(x, 25)),
                                                float(np.percentile(x, 75))],
                    "fraction_below_contact_distance": float((x < 10.0).mean()),
                    "ratio_to_model": float(np.median(x) / geo["two_r_nm"])})
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("dirs", nargs="*")
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    dirs = a.dirs or sorted(d for d in glob.glob("/work/runs/anatomy/*")
                            if Path(d).is_dir() and glob.glob(str(Path(d) / "snapshot_*.xyz")))
    res = [analyse(d) for d in dirs]
    print("| point | domains | simulation: separation (nm), median [quartiles] | below 10 nm "
          "| model: 2r (nm), alpha, loop, at torque | ratio |")
    print("|---|---|---|---|---|---|")
    for r in res:
        g = r["model"]
        if "separation_median_nm" not in r:
            print(f"| {r['force_pN']:g} pN, {r['turns']:g} turns | 0 | - | - | - | - |")
            continue
        q = r["separation_quartiles_nm"]
        print(f"| {r['force_pN']:g} pN, {r['turns']:g} turns | {r['domains']} | "
              f"{r['separation_median_nm']:.2f} [{q[0]:.2f}, {q[1]:.2f}] | "
              f"{r['fraction_below_contact_distance']:.2f} | {g['two_r_nm']:.2f}, "
              f"{g['alpha_deg']:.0f} deg, {g['loop_nm']:.0f} nm, {g['torque_pNnm']:.2f} pN nm | "
              f"{r['ratio_to_model']:.2f} |")
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
