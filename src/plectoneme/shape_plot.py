"""Pictures of the plectoneme's 3D centerline: a 3-D view and the paper's Figure 1.

The plotting face of :mod:`plectoneme.shape` (which holds the geometry and imports only
numpy/scipy); matplotlib with the Agg backend.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from .kirchhoff import RodSolution
from .outfiles import atomic_path, csv_cell
from .params import RodModuli
from .plectoneme import cut_point
from .shape import PlectonemeShape, assemble_plectoneme

_COLORS = {"tail": "C0", "helix": "C3", "loop": "C2"}


def _pyplot():  # type: ignore[no-untyped-def]
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _draw_curve(ax, curve: PlectonemeShape, zoom: float | None = None) -> None:  # type: ignore[no-untyped-def]
    """3-D line plot coloured by part, equal aspect (cube around the data or the zoom box)."""
    X = curve.xyz
    if zoom is None:
        centre = 0.5 * (X.max(axis=0) + X.min(axis=0))
        half = 0.5 * float(np.max(np.ptp(X, axis=0))) or 1.0
    else:  # cube of half-width zoom around the plectoneme's axis; clip what lies outside
        centre = np.array([0.0, 0.5 * (X[:, 1].max() + X[:, 1].min()), 0.0])
        half = zoom
        X = np.where(np.all(np.abs(X - centre) <= half, axis=1)[:, None], X, np.nan)
    # draw contiguous runs of one label so colours follow the parts
    lab = curve.part
    cuts = np.flatnonzero(lab[1:] != lab[:-1]) + 1
    starts = np.concatenate([[0], cuts])
    stops = np.concatenate([cuts, [len(lab)]])
    seen: set[str] = set()
    for a, b in zip(starts, stops):
        b1 = min(b + 1, len(lab))  # overlap one point so the line is unbroken
        name = str(lab[a])
        ax.plot(X[a:b1, 0], X[a:b1, 1], X[a:b1, 2], color=_COLORS.get(name, "k"), lw=1.6,
                label=name if name not in seen else None)
        seen.add(name)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x (nm)")
    ax.set_ylabel("y (nm)")
    ax.set_zlabel("z (nm)")
    ax.legend(fontsize=7, loc="upper left")


def plot_shape(curve: PlectonemeShape, path: str | Path, title: str | None = None) -> Path:
    """PNG with a 3-D view of the centerline (equal aspect), tails/helices/loop coloured."""
    plt = _pyplot()
    path = Path(path)
    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(projection="3d")
    _draw_curve(ax, curve)
    ax.set_title(title or f"centerline, L = {curve.length:.4g} nm, m = {curve.helix_turns:.3g}",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def figure_1(
    out_dir: str | Path,
    z1: float = -0.61,
    force: float = 1.0,
    helix_turns: float = 3.0,
    L1: float = 553.0,
    moduli: RodModuli | None = None,
    n_points: int = 3001,
) -> dict[str, object]:
    """Figure 1: (a) the localizing rod with its cut points, (b) the assembled plectoneme.

    Defaults (z1 = -0.61, F = 1 pN, m = 3, L1 = 553 nm, Kb = 205, Kt = 431) are
    placeholders close to the paper's Section 3.1 numbers (L1 ~ 553 nm, Figure 4 caption);
    the solved construction replaces them.  Writes ``figure1.png`` and ``figure1.csv``
    (columns s_nm, x_nm, y_nm, z_nm, part: the assembled centerline) into ``out_dir``.

    Returns {"png": Path, "csv": Path, "rows": list of dicts (the CSV rows)}.
    """
    moduli = moduli or RodModuli(205.0, 431.0)
    sol = RodSolution(z1, 0.0, force, moduli)
    s1 = cut_point(sol)
    rod = assemble_plectoneme(sol, s1, 0.0, L1, n_points)
    curve = assemble_plectoneme(sol, s1, helix_turns, L1, n_points)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)

    plt = _pyplot()
    fig = plt.figure(figsize=(11, 5.5))
    zoom_a = 1.2 * (s1 + curve.radius)
    zoom_b = 0.6 * (curve.L2 * abs(curve.Q) + 2.0 * s1 + 2.0 * curve.radius)
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    _draw_curve(ax, rod, zoom=zoom_a)
    cuts = rod.position_at(np.array([0.5 * L1 - s1, 0.5 * L1 + s1]))
    ax.scatter(cuts[:, 0], cuts[:, 1], cuts[:, 2], color="k", s=25, depthshade=False,
               label=r"cut points $\pm s_1$")
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title(f"(a) localizing rod, z1 = {z1:.3f}, F = {force:.3g} pN,\n"
                 f"cut at $\\pm s_1$ = $\\pm${s1:.2f} nm (eq. 18); view zoomed on the loop",
                 fontsize=9)
    ax = fig.add_subplot(1, 2, 2, projection="3d")
    _draw_curve(ax, curve, zoom=max(zoom_a, zoom_b))
    ax.set_title(f"(b) plectoneme: two helices of m = {helix_turns:.2f} turns, r = "
                 f"{curve.radius:.2f} nm,\nalpha = {math.degrees(curve.pitch_angle):.1f} deg, "
                 f"L1 = {L1:.1f} nm, L = {curve.length:.1f} nm (tails clipped)", fontsize=9)
    fig.suptitle("Figure 1: plectoneme from a localizing solution and two helices", fontsize=10)
    fig.tight_layout()
    png = out / "figure1.png"
    with atomic_path(png) as tmp:
        fig.savefig(tmp, dpi=120, format="png")
    plt.close(fig)

    rows = [{"s_nm": float(s), "x_nm": float(x), "y_nm": float(y), "z_nm": float(z),
             "part": str(p)} for s, (x, y, z), p in zip(curve.s, curve.xyz, curve.part)]
    csvp = out / "figure1.csv"
    with atomic_path(csvp) as tmp, tmp.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r_ in rows:
            w.writerow({k: csv_cell(v) for k, v in r_.items()})
    return {"png": png, "csv": csvp, "rows": rows}
