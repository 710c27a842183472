"""Figures of the ``domains`` model: jump and buckling turns against length and force.

Plotting only (matplotlib); the physics is in :mod:`plectoneme.models.domains`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from . import get_model

LENGTHS_NM = (375.0, 500.0, 750.0, 1000.0, 1500.0, 2000.0, 3000.0)
FORCES_PN = (0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0)


def dependence(lengths: Sequence[float] = LENGTHS_NM, forces: Sequence[float] = FORCES_PN,
               force: float = 2.0, length: float = 750.0,
               params: Mapping[str, float] | None = None) -> dict[str, np.ndarray]:
    """buckling_turns, jump_nm, mean domains at buckling, against L (at ``force``) and F (at
    ``length``), from curves.transition_summary on a 0.05-turn grid."""
    m = get_model("domains")
    out: dict[str, list[float]] = {k: [] for k in ("L_tb", "L_jump", "L_nd", "F_tb", "F_jump", "F_nd")}
    for key, xs in (("L", lengths), ("F", forces)):
        for x in xs:
            F, L = (force, x) if key == "L" else (x, length)
            p = dict(params or {}, length=L)
            turns = np.arange(0.0, 4.0 * L / 750.0 * 10.0 * (F / 2.0) ** 0.5 + 4, 0.05)
            c = m.curve(F, turns, p)
            s = c.transition()
            out[key + "_tb"].append(s["buckling_turns"])
            out[key + "_jump"].append(s["jump_nm"])
            i = int(np.nanargmin(np.abs(c.p_buckled - 0.5)))
            out[key + "_nd"].append(float(c.mean_domains[i]))
    res = {k: np.array(v) for k, v in out.items()}
    res["lengths"] = np.asarray(lengths, float)
    res["forces"] = np.asarray(forces, float)
    return res


def plot_dependence(path: str | Path, simulation: Mapping[str, Sequence[tuple]] | None = None,
                    params: Mapping[str, float] | None = None) -> Path:
    """Four panels: buckling turns and jump against L (2 pN) and F (750 nm).

    ``simulation``: optional points {"L_tb": [(L, value, err), ...], "L_jump": ..., "F_tb": ...,
    "F_jump": ...} drawn with error bars.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = dependence(params=params)
    fig, ax = plt.subplots(2, 2, figsize=(9, 7))
    panels = (("L_tb", "lengths", "L (nm), F = 2 pN", "buckling turns"),
              ("L_jump", "lengths", "L (nm), F = 2 pN", "jump (nm)"),
              ("F_tb", "forces", "F (pN), L = 750 nm", "buckling turns"),
              ("F_jump", "forces", "F (pN), L = 750 nm", "jump (nm)"))
    for a, (key, xkey, xl, yl) in zip(ax.flat, panels):
        a.plot(d[xkey], d[key], "o-", label="domains")
        for i, (x, v, e) in enumerate((simulation or {}).get(key, [])):
            a.errorbar([x], [v], yerr=[e], fmt="s", color="k",
                       label="simulation" if i == 0 else None)
        a.set_xlabel(xl)
        a.set_ylabel(yl)
    ax[0, 0].legend()
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
