"""Where the domains model's hat curves stop being physical: a grid over its whole range.

    PYTHONPATH=src python scripts/domains_fuzz.py [--json OUT] [--end-loop scaling]

For every combination of F in (0.22, 0.3, 1, 5, 10) pN, L in (300, 750, 5000) nm, Kb in
(120, 205, 300) pN nm^2, Kt in (300, 431, 600) pN nm^2, T in (280, 300, 330) K, d in
(2, 4, 10) nm and segment_length in (0, 3) nm that the model accepts, the hat curve on
0.5-turn steps from 0 to L/750 (8 sqrt(F/pN) + 10) turns, and three checks: NaN points
without a warning (silent), the extension rising by more than 1 nm between neighbours
(turns >= 0: it should not rise), a negative torque.  Prints the counts per kind and per
segment length, the worst rises, and writes every case to OUT.  A diagnostic of the model's
range (docs/models.md, "Range"), not a test: the failures it lists are known.
``--end-loop``: the model's end loop, ``instanton`` (the default, eq. D7, neck off) or
``scaling`` (with the neck, the default before the fourth session of 2026-12-24), each
with its own constants.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import sys
import warnings
from collections import Counter
from pathlib import Path

import numpy as np

from plectoneme.errors import ParameterError
from plectoneme.models import get_model


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], allow_abbrev=False)
    ap.add_argument("--json", help="write every case here")
    ap.add_argument("--end-loop", choices=("instanton", "scaling"), default="instanton")
    a = ap.parse_args(argv)
    m = get_model("domains", end_loop=a.end_loop)  # the neck as each was calibrated
    cases, n_run = [], 0
    for F, L, kb, kt, T, d, seg in itertools.product(
            (0.22, 0.3, 1.0, 5.0, 10.0), (300.0, 750.0, 5000.0), (120.0, 205.0, 300.0),
            (300.0, 431.0, 600.0), (280.0, 300.0, 330.0), (2.0, 4.0, 10.0), (0.0, 3.0)):
        prm = {"length": L, "bend_modulus": kb, "twist_modulus": kt, "temperature": T,
               "diameter": d, "segment_length": seg}
        t = np.arange(0.0, L / 750.0 * (8.0 * math.sqrt(F) + 10.0), 0.5)
        with warnings.catch_warnings(record=True) as rec:
            warnings.simplefilter("always")
            try:
                c = m.curve(F, t, prm)
            except ParameterError:
                continue
        n_run += 1
        z, tq = c.extension_nm, c.torque_pNnm
        ok = np.isfinite(z)
        base = {"force_pN": F, **prm, "warned": bool(rec)}
        if (~ok).any() and not rec:
            cases.append({**base, "kind": "silent NaN", "value": int((~ok).sum())})
        rise = np.diff(z[ok])
        if rise.size and rise.max() > 1.0:
            i = int(np.argmax(rise))
            cases.append({**base, "kind": "rising", "value": float(rise.max()),
                          "turns": float(t[ok][i + 1])})
        if np.any(tq[ok] < -1e-9):
            cases.append({**base, "kind": "negative torque", "value": float(tq[ok].min())})
    print(f"{n_run} curves in range; {len(cases)} failures")
    for (kind, seg), n in sorted(Counter((c["kind"], c["segment_length"]) for c in cases).items()):
        print(f"  {kind}, segment {seg:g} nm: {n}")
    worst = sorted((c for c in cases if c["kind"] == "rising"), key=lambda c: -c["value"])[:10]
    for c in worst:
        print(f"  rise {c['value']:.1f} nm at {c['turns']:g} turns: F {c['force_pN']:g}, "
              f"L {c['length']:g}, Kb {c['bend_modulus']:g}, Kt {c['twist_modulus']:g}, "
              f"T {c['temperature']:g}, d {c['diameter']:g}, b {c['segment_length']:g}, "
              f"warned {c['warned']}")
    if a.json:
        Path(a.json).write_text(json.dumps({"curves": n_run, "cases": cases}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
