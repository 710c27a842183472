"""The paper's figures as products: each writes a PNG and the CSV of the numbers behind it.

Figure functions return a :class:`FigureResult` holding the data rows, so tests can
assert the numbers, not just that a file appeared.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from .buckled import buckled_branch
from .errors import ParameterError
from .kirchhoff import READINGS
from .outfiles import atomic_path, csv_cell
from .params import RodModuli
from .plots import NO_SOLUTION_LABEL, TURNS_LABEL, mark_curve_ends

PAPER_MODULI = RodModuli(205.0, 431.0)


@dataclass
class FigureResult:
    """Paths written and the rows behind the figure (list of dicts, CSV columns)."""

    number: int
    png: Path
    csv: Path
    rows: list[dict[str, float | str]]


def _write_csv(path: Path, rows: Sequence[dict[str, float | str]]) -> None:
    """The rows as CSV: a value that is not available (NaN, e.g. the extension of a state
    with no model solution) is an empty field, as in every CSV the package writes
    (:func:`plectoneme.outfiles.csv_cell`; it was the text ``nan``)."""
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: csv_cell(v) for k, v in r.items()})


def _pyplot():  # type: ignore[no-untyped-def]
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


_STYLE = {"exact": "-", "paper": "--"}


def _branch_rows(force: float, length: float, n_points: int) -> list[dict[str, float | str]]:
    rows: list[dict[str, float | str]] = []
    for reading in READINGS:
        for st in buckled_branch(force, length, PAPER_MODULI, 1, reading, n_points):
            rows.append({
                "reading": reading,
                "force_pN": force,
                "length_nm": length,
                "scaled_torque": st.scaled_torque,
                "torque_pNnm": st.torque,
                "zeta": st.zeta,
                "z1": st.z1,
                "z3_minus_1": st.z3m1,
                "k2": st.k2,
            })
    return rows


def figure_2(out_dir: Path, n_points: int = 200) -> FigureResult:
    """Figure 2: zeta vs M3 / (2 sqrt(Kb F)), L = 200 nm, F = 0.5, 1, 2 pN; both readings."""
    rows: list[dict[str, float | str]] = []
    for F in (0.5, 1.0, 2.0):
        rows += _branch_rows(F, 200.0, n_points)
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 4.5))
    colors = {0.5: "C0", 1.0: "C1", 2.0: "C2"}
    for F in (0.5, 1.0, 2.0):
        for reading in READINGS:
            sel = [r for r in rows if r["force_pN"] == F and r["reading"] == reading]
            ax.plot([r["scaled_torque"] for r in sel], [r["zeta"] for r in sel],
                    _STYLE[reading], color=colors[F], label=f"F = {F:g} pN, {reading}")
    ax.set_xlabel(r"$M_3 / (2\sqrt{K_b F})$")
    ax.set_ylabel(r"$\zeta = [Z(L/2) - Z(-L/2)] / L$")
    ax.set_title("Figure 2: L = 200 nm (solid: exact, dashed: printed eq. 12)", fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    return _finish(2, out_dir, fig, rows)


def figure_3(out_dir: Path, n_points: int = 200) -> FigureResult:
    """Figure 3: z3 - 1 vs M3 / (2 sqrt(Kb F)), F = 1 pN, L = 200, 500, 1000 nm; both readings."""
    rows: list[dict[str, float | str]] = []
    lengths = (200.0, 500.0, 1000.0)
    for L in lengths:
        rows += _branch_rows(1.0, L, n_points)
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    colors = {200.0: "C0", 500.0: "C1", 1000.0: "C2"}
    for ax, reading in zip(axes, READINGS):
        for L in lengths:
            sel = [r for r in rows if r["length_nm"] == L and r["reading"] == reading]
            ax.semilogy([r["scaled_torque"] for r in sel],
                        [max(float(r["z3_minus_1"]), 1e-300) for r in sel],
                        _STYLE[reading], color=colors[L], label=f"L = {L:g} nm")
        ax.set_xlabel(r"$M_3 / (2\sqrt{K_b F})$")
        ax.set_ylabel(r"$z_3 - 1$")
        ax.set_title(f"Figure 3 ({reading} reading), F = 1 pN")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3, which="both")
    return _finish(3, out_dir, fig, rows)


def _finish(number: int, out_dir: Path, fig, rows) -> FigureResult:  # type: ignore[no-untyped-def]
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    png = out_dir / f"figure{number}.png"
    csvp = out_dir / f"figure{number}.csv"
    fig.tight_layout()
    with atomic_path(png) as tmp:
        fig.savefig(tmp, dpi=130, format="png")
    _pyplot().close(fig)
    with atomic_path(csvp) as tmp:
        _write_csv(tmp, rows)
    return FigureResult(number, png, csvp, rows)


def figure_4(out_dir: Path, n_points: int = 26) -> FigureResult:
    """Figure 4: m, r, 2 L2 at buckling vs F (0.5-3 pN), L = 750 nm, T = 0, z3 = 1."""
    import numpy as np

    from .plectoneme import buckling_turns, solve_plectoneme

    rows: list[dict[str, float | str]] = []
    for F in np.linspace(0.5, 3.0, n_points):
        F = float(F)
        tc = buckling_turns(F, 750.0, PAPER_MODULI)
        st = solve_plectoneme(F, tc * (1 + 1e-12), 750.0, PAPER_MODULI)
        rows.append({
            "force_pN": F, "buckling_turns": tc, "helix_turns": st.helix_turns,
            "radius_nm": st.radius_nm, "plectoneme_length_nm": st.plectoneme_length_nm,
            "L1_nm": st.L1_nm, "z1": st.z1, "torque_pNnm": st.torque,
            "pitch_angle_deg": math.degrees(st.pitch_angle),
        })
    plt = _pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    f = [r["force_pN"] for r in rows]
    for ax, key, lab in zip(axes, ("helix_turns", "radius_nm", "plectoneme_length_nm"),
                            ("(a) turns per helix m", "(b) helix radius r (nm)",
                             "(c) 2 L2 (nm)")):
        ax.plot(f, [r[key] for r in rows], "o-", ms=3)
        ax.set_xlabel("F (pN)")
        ax.set_title(lab)
        ax.grid(alpha=0.3)
    axes[2].set_ylim(0, 300)
    fig.suptitle("Figure 4: plectoneme at buckling, L = 750 nm, T = 0 (rod-torsion closure)")
    return _finish(4, out_dir, fig, rows)


def figure_5(out_dir: Path, n_turns: int = 161) -> FigureResult:
    """Figure 5: extension vs turns at T = 0, L = 750 nm, F = 1, 2, 3 pN (z3 = 1 shortcut)."""
    import numpy as np

    from .plectoneme import solve_plectoneme

    rows: list[dict[str, float | str]] = []
    forces = (1.0, 2.0, 3.0)
    for F in forces:
        for n in np.linspace(0.0, 20.0, n_turns):
            st = solve_plectoneme(F, float(n), 750.0, PAPER_MODULI)
            rows.append({"force_pN": F, "turns": float(n), "state": st.state,
                         "extension_nm": st.extension_nm, "torque_pNnm": st.torque,
                         "helix_turns": st.helix_turns})
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for F in forces:
        sel = [r for r in rows if r["force_pN"] == F]
        ax.plot([r["turns"] for r in sel], [r["extension_nm"] for r in sel], label=f"F = {F:g} pN")
    ax.set_xlabel(TURNS_LABEL)
    ax.set_ylabel("extension Z(L/2) - Z(-L/2) (nm)")
    ax.set_title("Figure 5: T = 0, L = 750 nm", fontsize=10)
    ax.legend()
    ax.grid(alpha=0.3)
    return _finish(5, out_dir, fig, rows)


FIGURES: dict[int, Callable[[Path], FigureResult]] = {
    2: figure_2, 3: figure_3, 4: figure_4, 5: figure_5,
}


def make_all(out_dir: Path, progress: bool = True) -> list[FigureResult]:
    """Regenerate every paper figure (1-8) and the extra ones (PNG + CSV each).

    ``progress``: a bar on stderr (plectoneme.progress: only on a terminal).
    """
    from . import progress as _progress

    out = []
    numbers: list[int | str] = [*sorted(FIGURES), *sorted(EXTRA_FIGURES)]
    with _progress.bar(total=len(numbers), desc="figures", unit="fig",
                       enabled=_progress.enabled(progress), min_total=1) as bar:
        for n in numbers:
            bar.set_postfix_str(f"figure {n}")
            out.append(make_figure(n, out_dir))
            bar.update(1)
    return out


def make_figure(number: int | str, out_dir: Path) -> FigureResult:
    """Regenerate paper figure ``number`` (1-8), or an extra figure by name ("models")."""
    if isinstance(number, str) and number in EXTRA_FIGURES:
        return EXTRA_FIGURES[number](Path(out_dir))
    try:
        n = int(number)
    except (TypeError, ValueError):
        n = -1
    if n not in FIGURES:
        avail = ", ".join([str(k) for k in sorted(FIGURES)] + sorted(EXTRA_FIGURES))
        raise ParameterError(f"figure number must be one of {avail}, got {number!r}")
    return FIGURES[n](Path(out_dir))


def plot_hat_curves(curves, path, title: str = "") -> Path:  # type: ignore[no-untyped-def]
    """Extension (top) and torque (bottom) vs turns for a list of HatCurve objects."""
    plt = _pyplot()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.5, 7), sharex=True)
    ended = False
    for c in curves:
        (line,) = a1.plot(c.turns, c.extension_nm, label=f"F = {c.force:g} pN")
        a2.plot(c.turns, c.torque_pNnm, color=line.get_color())
        ended |= mark_curve_ends(a1, c.turns, c.extension_nm, line.get_color())
        mark_curve_ends(a2, c.turns, c.torque_pNnm, line.get_color())
    if ended:
        a1.plot([], [], "x", color="k", label=NO_SOLUTION_LABEL)
    a1.set_ylabel("extension (nm)")
    a2.set_ylabel("torque M3 (pN nm)")
    a2.set_xlabel(TURNS_LABEL)
    a1.legend()
    a1.grid(alpha=0.3)
    a2.grid(alpha=0.3)
    if title:
        a1.set_title(title, fontsize=10)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _thermal_rows(closure: str) -> tuple[list[dict[str, float | str]], list]:  # type: ignore[type-arg]
    import numpy as np

    from .thermal import ThermalModel, hat_curve

    rows: list[dict[str, float | str]] = []
    curves = []
    for F in (1.0, 2.0, 3.0):
        c = hat_curve(ThermalModel(F, 750.0, PAPER_MODULI, 300.0, closure=closure),
                      np.linspace(0.0, 30.0, 121))
        curves.append(c)
        for i in range(c.turns.size):
            rows.append({"closure": closure, "force_pN": F, "turns": float(c.turns[i]),
                         "state": c.state[i], "extension_nm": float(c.extension_nm[i]),
                         "torque_pNnm": float(c.torque_pNnm[i]),
                         "plectoneme_length_nm": float(c.plectoneme_length_nm[i]),
                         "buckling_turns": c.buckling_turns, "jump_nm": c.jump_nm,
                         "post_buckling_slope_nm_per_turn": c.post_buckling_slope_nm_per_turn,
                         "plateau_torque_pNnm": c.plateau_torque_pNnm})
    return rows, curves


def _thermal_figure(number: int, out_dir: Path, closure: str, quantity: str,
                    title: str) -> FigureResult:
    rows, curves = _thermal_rows(closure)
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ended = False
    for c in curves:
        y = c.extension_nm if quantity == "extension" else c.torque_pNnm
        (line,) = ax.plot(c.turns, y, label=f"F = {c.force:g} pN")
        ended |= mark_curve_ends(ax, c.turns, y, line.get_color())
    if ended:
        ax.plot([], [], "x", color="k", label=NO_SOLUTION_LABEL)
    ax.set_xlabel(TURNS_LABEL)
    ax.set_ylabel("extension (nm)" if quantity == "extension" else "torque M3 (pN nm)")
    ax.set_title(title, fontsize=10)
    ax.legend()
    ax.grid(alpha=0.3)
    return _finish(number, out_dir, fig, rows)


def figure_6(out_dir: Path) -> FigureResult:
    """Figure 6: extension vs turns, T = 300 K, L = 750 nm, free-energy closure."""
    return _thermal_figure(6, out_dir, "free-energy", "extension",
                           "Figure 6: T = 300 K, L = 750 nm, minimum free energy")


def figure_7(out_dir: Path) -> FigureResult:
    """Figure 7: torque vs turns, same model as Figure 6."""
    return _thermal_figure(7, out_dir, "free-energy", "torque",
                           "Figure 7: torque, T = 300 K, L = 750 nm, minimum free energy")


def figure_8(out_dir: Path) -> FigureResult:
    """Figure 8: extension vs turns with the constant post-buckling torque sqrt(2 Kb F)."""
    return _thermal_figure(8, out_dir, "constant-torque", "extension",
                           "Figure 8: T = 300 K, L = 750 nm, M3 = sqrt(2 Kb F) after buckling")


def figure_1(out_dir: Path, force: float = 1.0, turns: float = 7.0) -> FigureResult:
    """Figure 1: the localizing rod cut at +-s1 and the assembled plectoneme (Section 3).

    Uses the solved zero-temperature construction (rod-torsion closure, z3 = 1) at
    F = 1 pN, L = 750 nm and 7 added turns (m = 2.80 turns per helix).
    """
    from .plectoneme import solve_plectoneme
    from .shape_plot import figure_1 as _draw

    st = solve_plectoneme(force, turns, 750.0, PAPER_MODULI)
    if not st.buckled:
        raise ParameterError(f"figure 1 needs a buckled state; {turns} turns at {force} pN is straight")
    res = _draw(out_dir, z1=st.z1, force=force, helix_turns=st.helix_turns, L1=st.L1_nm,
                moduli=PAPER_MODULI)
    rows: list[dict[str, float | str]] = res["rows"]  # type: ignore[assignment]
    return FigureResult(1, Path(str(res["png"])), Path(str(res["csv"])), rows)


def figure_models(out_dir: Path) -> FigureResult:
    """Beyond the paper: purohit2008 (both closures), marko2007, moroz-nelson and wlc side by
    side at the paper's parameters (L = 750 nm, Kb = 205, Kt = 431, T = 300 K), F = 1, 2, 3 pN."""
    import numpy as np

    from .models import get_model

    turns = np.linspace(0.0, 30.0, 121)
    entries = [("purohit2008", get_model("purohit2008")),
               ("purohit2008 constant-torque", get_model("purohit2008", closure="constant-torque")),
               ("marko2007", get_model("marko2007")),
               ("moroz-nelson", get_model("moroz-nelson")),
               ("wlc", get_model("wlc"))]
    rows: list[dict[str, float | str]] = []
    plt = _pyplot()
    fig, axes = plt.subplots(2, 3, figsize=(14, 7.5), sharex=True)
    for k, F in enumerate((1.0, 2.0, 3.0)):
        for label, model in entries:
            c = model.curve(F, turns)
            axes[0, k].plot(turns, c.extension_nm, label=label)
            axes[1, k].plot(turns, c.torque_pNnm, label=label)
            for i in range(turns.size):
                rows.append({"model": label, "force_pN": F, "turns": float(turns[i]),
                             "extension_nm": float(c.extension_nm[i]),
                             "torque_pNnm": float(c.torque_pNnm[i]),
                             # says why extension and torque are nan (no-solution)
                             "state": c.state[i],
                             "buckling_turns": c.buckling_turns, "jump_nm": c.jump_nm,
                             "post_buckling_slope_nm_per_turn": c.post_buckling_slope_nm_per_turn,
                             "plateau_torque_pNnm": c.plateau_torque_pNnm})
        axes[0, k].set_title(f"F = {F:g} pN")
        axes[1, k].set_xlabel(TURNS_LABEL)
    axes[0, 0].set_ylabel("extension (nm)")
    axes[1, 0].set_ylabel("torque (pN nm)")
    axes[0, 0].legend(fontsize=7)
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    fig.suptitle("Models side by side: L = 750 nm, Kb = 205, Kt = 431 pN nm^2, T = 300 K")
    return _finish_named("models", out_dir, fig, rows)


def _finish_named(name: str, out_dir: Path, fig, rows) -> FigureResult:  # type: ignore[no-untyped-def]
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    png, csvp = out_dir / f"figure_{name}.png", out_dir / f"figure_{name}.csv"
    fig.tight_layout()
    with atomic_path(png) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    _pyplot().close(fig)
    with atomic_path(csvp) as tmp:
        _write_csv(tmp, rows)
    return FigureResult(0, png, csvp, rows)


FIGURES.update({1: figure_1, 6: figure_6, 7: figure_7, 8: figure_8})
EXTRA_FIGURES: dict[str, Callable[[Path], FigureResult]] = {"models": figure_models}


def figure_validation(out_dir: Path) -> FigureResult:
    """Beyond the paper (issue 11): every model against the Monte Carlo reference runs
    ($PLECTONEME_RUNS or docs/data); :func:`plectoneme.validation_plot.figure_validation`."""
    from .validation_plot import figure_validation as draw

    return draw(out_dir)


EXTRA_FIGURES["validation"] = figure_validation
