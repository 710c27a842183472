"""Experiments on the ``domains`` model's missing terms (docs/models.md, "the jump").

    PYTHONPATH=src python scripts/domains_experiments.py wall DEGREES
    PYTHONPATH=src python scripts/domains_experiments.py lnlp ALPHA [L0_NM]

Each experiment changes one ingredient of the model *in this process only*, recalibrates
the two constants on the F = 2 pN, L = 750 nm reference sweep exactly as
scripts/calibrate_domains.py does, and prints the six summary quantities at 1-4 pN
(750 nm) on a 0.05-turn grid:

* ``wall``: the stretched part's wall of eq. (W1) at DEGREES instead of 90 (the table is
  rebuilt on a coarser 60 x 70 grid, ~10 s);
* ``lnlp``: every domain pays an extra ALPHA kT ln(1 + Lp_i / L0) (L0 default 10 nm; the
  n domains of a state taken as equal shares): a size-dependent cost that keeps short
  domains short.  Not a term of the model: it tests whether such a cost is what the jump
  misses.

Nothing here changes the model's defaults.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import calibrate_domains as C

import plectoneme.models.domains as D
import plectoneme.twisted_wlc as W
from plectoneme.models import get_model

DATA = Path(__file__).resolve().parents[1] / "docs" / "data" / "F2_L750_points.csv"
QUANT = ("buckling_turns", "jump_nm", "post_buckling_slope_nm_per_turn",
         "plateau_torque_pNnm", "torque_overshoot_pNnm")


def use_wall(degrees: float) -> None:
    wall = degrees * math.pi / 180.0
    x = np.linspace(math.log(W.A_MIN), math.log(W.A_MAX), 60)
    m = np.linspace(0.0, W.M_MAX, 70)
    d = np.empty((x.size, m.size))
    for i, xi in enumerate(x):
        a = math.exp(xi)
        e0 = W.ground_state(a, 0.0, wall)
        for j, mj in enumerate(m):
            d[i, j] = W.ground_state(a, 2 * mj * math.sqrt(a), wall) - e0
    dm = np.gradient(d, m, axis=1, edge_order=2)
    dm[:, 0] = 0.0
    dx = np.gradient(d, x, axis=0, edge_order=2)
    z = -(dx - 0.5 * m[None, :] * dm) / np.exp(x)[:, None]
    zm = np.gradient(z, m, axis=1, edge_order=2)
    zm[:, 0] = 0.0
    table = {"x": x, "m": m, "delta": d, "delta_m": dm, "zeta": z, "zeta_m": zm,
             "wall": np.array(W.WALL), "n_theta": np.array(W.N_THETA)}
    W._table = lambda: table  # type: ignore[assignment]


def use_lnlp(alpha: float, l0: float) -> None:
    orig = D._states

    def states(p, lam):  # type: ignore[no-untyped-def]
        n, Lp, lnW, lfree, lo, hi = orig(p, lam)
        share = np.where(n > 0, Lp / np.maximum(n, 1.0), 0.0)
        return n, Lp, lnW - alpha * n * np.log1p(share / l0), lfree, lo, hi

    D._states = states  # type: ignore[assignment]


def main(argv: list[str]) -> int:
    if len(argv) < 2 or argv[0] not in ("wall", "lnlp"):
        print(__doc__)
        return 2
    if argv[0] == "wall":
        use_wall(float(argv[1]))
    else:
        use_lnlp(float(argv[1]), float(argv[2]) if len(argv) > 2 else 10.0)
    r = C.calibrate(C.read_table(DATA))
    print(f"{' '.join(argv)}: confinement {r['confinement']:.4f}, loop_free_energy "
          f"{r['loop_free_energy_kT']:.3f} kT, chi2/dof {r['chi2_dof']:.2f}")
    prm = {"confinement": r["confinement"], "loop_free_energy": r["loop_free_energy_kT"]}
    model = get_model("domains")
    for F in (1.0, 2.0, 3.0, 4.0):
        s = model.curve(F, np.arange(0.0, 22.0, 0.05), prm).transition()
        print(f"  F = {F:g} pN: " + ", ".join(f"{q} {s[q]:.2f}" for q in QUANT))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
