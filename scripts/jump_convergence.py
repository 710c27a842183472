"""Do the reference ladders' transitions drift over their production runs?

    PYTHONPATH=src python scripts/jump_convergence.py [RUNS_DIR] [--windows N] [--json OUT]

For every sweep directory under RUNS_DIR (default /work/runs) and every ladder in it (the
chains ``checkpoints/ladder_F*_c<k>_<grid>.npz`` of one grid), the buckling turns and the
jump from each of N consecutive windows of the production run (default 3; equilibration
discarded as in the sweep), mean and standard error over the independent chains
(``plectoneme.simulation.convergence``). A transition that is still equilibrating shows a
trend from the first window to the last larger than the windows' errors.  Used in
docs/simulation.md ("Is the jump converged?").
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
from pathlib import Path

from plectoneme.simulation.convergence import sweep_windows

LADDER = re.compile(r"ladder_F[^_]+_c\d+_(?P<grid>[0-9a-f]+)\.npz$")


def ladders(runs: Path) -> dict[str, list[Path]]:
    """{"<sweep>/<grid>": [chain checkpoints]} for every sweep directory under runs."""
    out: dict[str, list[Path]] = {}
    for f in sorted(runs.glob("*/checkpoints/ladder_*.npz")):
        m = LADDER.search(f.name)
        if m:
            out.setdefault(f"{f.parent.parent.name}/{m['grid']}", []).append(f)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    ap.add_argument("runs", nargs="?", default="/work/runs")
    ap.add_argument("--windows", type=int, default=3)
    ap.add_argument("--json", help="write the numbers as JSON")
    args = ap.parse_args(argv)
    found = ladders(Path(args.runs))
    if not found:
        print(f"no ladder checkpoints under {args.runs}", file=sys.stderr)
        return 1
    result = {}
    for key, files in found.items():
        if len(files) < 2:
            continue
        r = sweep_windows(files, args.windows)
        result[key] = r

        def fmt(w: dict, k: str, d: int) -> str:
            v, e = w[k], w[k + "_err"]
            return "n/a" if not math.isfinite(v) else f"{v:.{d}f} +- {e:.{d}f}"

        print(f"{key} (F = {r['force_pN']:g} pN, L = {r['length_nm']:g} nm, {r['chains']} chains, "
              f"{r['samples_per_window']} samples per window and rung)")
        for i, w in enumerate(r["windows"]):
            print(f"  window {i + 1}: buckling {fmt(w, 'buckling_turns', 3)} turns, "
                  f"jump {fmt(w, 'jump_nm', 1)} nm")
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=1, allow_nan=True).replace("NaN", "null"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
