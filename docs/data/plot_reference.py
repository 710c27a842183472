"""Draw each reference condition against the models (docs/figures/reference_*.png).

    python docs/data/plot_reference.py

Reads docs/data/F{F}_L{L}_points.csv and draws, with
``plectoneme.simulation.plotting.compare_with_models``, the simulated extension, torque and
P(buckled) (flagged points open) against purohit2008 (both closures), marko2007 and
domains at the same L, Kb, Kt, T; the model numbers at the simulated turns go to
docs/figures/reference_F{F}_L{L}_models.csv.
"""

from __future__ import annotations

import csv
from pathlib import Path

from plectoneme.simulation.plotting import compare_with_models, read_points_csv
from plectoneme.validation import SIMULATION_SEGMENT_NM

HERE = Path(__file__).resolve().parent
FIG = HERE.parent / "figures"


def main() -> int:
    for p in sorted(HERE.glob("F*_L*_points.csv")):
        name = p.name.replace("_points.csv", "")
        pts = read_points_csv(p)
        length = float(pts[0]["length_nm"])
        out = FIG / f"reference_{name}.png"
        # domains as the simulated chain (segment 3 nm, d = 4 nm: run_reference.sh's defaults)
        _, rows = compare_with_models(pts, out, length=length,
                                      segment_length=SIMULATION_SEGMENT_NM)
        with open(FIG / f"reference_{name}_models.csv", "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=["model", "turns", "extension_nm", "torque_pNnm"])
            w.writeheader()
            w.writerows(rows)
        print(out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
