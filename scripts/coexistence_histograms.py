"""Extension distributions at coexistence: the simulation's histograms against ``domains``.

    PYTHONPATH=src python scripts/coexistence_histograms.py [DATA_DIR] [--runs RUNS_DIR]
        [--out docs/figures/coexistence_histograms.png] [--json OUT]

For every reference condition in DATA_DIR (docs/data: ``F*_L*_points.csv`` and
``F*_L*_histograms.csv``) it takes the simulated point whose P(buckled) is closest to 1/2
and compares the simulation's extension histogram with the model's extension
distribution (``domains.extension_distribution``, a mixture of the states' Gaussians) on
the same 5-nm bins.  A quantity that does not depend on the detector: the **middle
weight**, the probability of an extension inside the band

    [z_b + J/4, z_u - J/4],   z_u, z_b the simulation's two state means there, J = z_u - z_b,

the same band for both (the middle half between the two states); and, since the model's
buckling point is offset by up to 0.4 turns, the model again at the turns where its
P(buckled) equals the simulation's, with the middle half between its own two states.  A two-state mixture of
narrow peaks has little weight there; configurations between straight and plectoneme
(a backward tangent, a curl, a short domain) fill it.  The simulation's error is the
scatter of its independent chains (per-chain histograms of RUNS_DIR/NAME*/chains/*.json,
standard error of the mean of the chains; absent without the raw runs).  Used in
docs/domains-history.md ("What the states are made of").
"""

from __future__ import annotations

import argparse
import csv
import glob
import json
import math
import sys
from pathlib import Path

import numpy as np

from plectoneme.models import domains as D
from plectoneme.models import get_model
from plectoneme.validation import SIMULATION_SEGMENT_NM


def _rows(path: Path) -> list[dict]:
    with path.open(newline="") as fh:
        return list(csv.DictReader(fh))


def _f(x: str) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def chain_band_weights(runs: Path, ladder: str, turns: float, lo: float, hi: float) -> list[float]:
    """Middle weight of each independent chain of the ladder at ``turns`` (raw runs)."""
    out = []
    for f in sorted(glob.glob(str(runs / ladder / "chains" / "*.json"))):
        d = json.loads(Path(f).read_text())
        for r in d.get("rungs", []):
            if math.isclose(float(r["turns"]), turns) and r.get("histogram"):
                h = r["histogram"]
                left = np.asarray(h["left_edges_nm"], float)
                c = np.asarray(h["counts"], float)
                mid = left + 0.5 * float(h["bin_nm"])
                out.append(float(c[(mid > lo) & (mid < hi)].sum() / c.sum()))
    return out


def analyse(data: Path, runs: Path | None) -> list[dict]:
    model = get_model("domains")
    res = []
    for pts_file in sorted(data.glob("F*_L*_points.csv")):
        name = pts_file.name.replace("_points.csv", "")
        pts = _rows(pts_file)
        force, length = _f(pts[0]["force_pN"]), _f(pts[0]["length_nm"])
        best = min(pts, key=lambda r: abs(_f(r["p_buckled"]) - 0.5))
        turns = _f(best["turns"])
        zu, zb = _f(best["extension_unbuckled_nm"]), _f(best["extension_buckled_nm"])
        J = zu - zb
        lo, hi = zb + J / 4.0, zu - J / 4.0
        hrows = [r for r in _rows(data / f"{name}_histograms.csv")
                 if math.isclose(_f(r["turns"]), turns)]
        left = np.array([_f(r["extension_left_nm"]) for r in hrows])
        right = np.array([_f(r["extension_right_nm"]) for r in hrows])
        cnt = np.array([_f(r["count"]) for r in hrows])
        x = 0.5 * (left + right)
        sim_p = cnt / cnt.sum()
        # the model of the simulated chain (its 3-nm segments), as in every comparison
        prm = {"length": length, "segment_length": SIMULATION_SEGMENT_NM}
        sol = model.solve(force, [turns], prm)
        fine = np.linspace(left.min() - 100.0, right.max() + 100.0, 4001)
        dens = D.extension_distribution(sol, 0, fine)
        dfine = fine[1] - fine[0]
        model_mid = float(dens[(fine > lo) & (fine < hi)].sum() * dfine)
        model_p = np.array([dens[(fine >= a) & (fine < b)].sum() * dfine
                            for a, b in zip(left, right)])
        # the model at the turns where its P(buckled) equals the simulation's here (removes
        # the small offset of the buckling point; 0.01-turn grid within +-1.5 turns)
        grid = turns + np.arange(-1.5, 1.5 + 1e-9, 0.01)
        pg = model.solve(force, grid, prm)["p_buckled"]
        t_eq = float(grid[int(np.nanargmin(np.abs(pg - _f(best["p_buckled"]))))])
        sol_eq = model.solve(force, [t_eq], prm)
        dens_eq = D.extension_distribution(sol_eq, 0, fine)
        zu_m, zb_m = float(sol_eq["extension_unbuckled_nm"][0]), float(sol_eq["extension_buckled_nm"][0])
        Jm = zu_m - zb_m
        # its own middle half, between its own two states
        model_mid_eq = float(dens_eq[(fine > zb_m + Jm / 4) & (fine < zu_m - Jm / 4)].sum() * dfine)
        model_p_eq = np.array([dens_eq[(fine >= a) & (fine < b)].sum() * dfine
                               for a, b in zip(left, right)])
        sim_mid = float(sim_p[(x > lo) & (x < hi)].sum())
        chains = chain_band_weights(runs, best.get("ladder", name), turns, lo, hi) if runs else []
        err = (float(np.std(chains, ddof=1) / math.sqrt(len(chains)))
               if len(chains) >= 2 else math.nan)
        res.append({
            "condition": name, "force_pN": force, "length_nm": length, "turns": turns,
            "p_buckled_sim": _f(best["p_buckled"]),
            "p_buckled_model": float(sol["p_buckled"][0]),
            "band_nm": [lo, hi], "jump_here_sim_nm": J,
            "jump_here_model_nm": float(sol["extension_unbuckled_nm"][0]
                                        - sol["extension_buckled_nm"][0]),
            "middle_weight_sim": sim_mid, "middle_weight_sim_err": err,
            "middle_weight_sim_chains": chains, "middle_weight_model": model_mid,
            "turns_model_equal_p": t_eq, "p_buckled_model_equal_p": float(sol_eq["p_buckled"][0]),
            "jump_here_model_equal_p_nm": Jm, "middle_weight_model_equal_p": model_mid_eq,
            "bins_mid_nm": x.tolist(), "sim_prob": sim_p.tolist(), "model_prob": model_p.tolist(),
            "model_prob_equal_p": model_p_eq.tolist(),
        })
    return res


def plot(res: list[dict], out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(res)
    ncol = 3
    nrow = math.ceil(n / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.0 * nrow), squeeze=False)
    for ax, r in zip(axes.flat, res):
        x = np.asarray(r["bins_mid_nm"])
        ax.step(x, r["sim_prob"], where="mid", color="k", label="simulation")
        ax.plot(x, r["model_prob"], color="C3", label="domains")
        ax.plot(x, r["model_prob_equal_p"], color="C3", ls="--",
                label=f"domains at equal P ({r['turns_model_equal_p']:.2f} turns)")
        lo, hi = r["band_nm"]
        ax.axvspan(lo, hi, color="0.85", zorder=0)
        e = r["middle_weight_sim_err"]
        et = f" +- {e:.3f}" if math.isfinite(e) else ""
        ax.set_title(f"{r['force_pN']:g} pN, {r['length_nm']:g} nm, {r['turns']:g} turns\n"
                     f"middle: sim {r['middle_weight_sim']:.3f}{et}, model "
                     f"{r['middle_weight_model']:.3f}", fontsize=8)
        ax.set_xlabel("extension (nm)")
        ax.set_ylabel("probability per 5-nm bin")
        keep = np.asarray(r["sim_prob"]) > 1e-3
        if keep.any():
            ax.set_xlim(x[keep].min() - 20, x[keep].max() + 20)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    for ax in list(axes.flat)[:n]:
        ax.legend(fontsize=6, loc="upper left")
    fig.suptitle("extension distribution at the simulated point nearest P(buckled) = 1/2 "
                 "(grey: the middle half between the simulation's two states)", fontsize=9)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], allow_abbrev=False)
    ap.add_argument("data", nargs="?", default="docs/data")
    ap.add_argument("--runs", default="/work/runs",
                    help="raw sweep directories with per-chain histograms (errors)")
    ap.add_argument("--out", default="docs/figures/coexistence_histograms.png")
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv[1:])
    runs = Path(a.runs) if a.runs and Path(a.runs).is_dir() else None
    res = analyse(Path(a.data), runs)
    print("| condition | turns | P(buckled) sim / model | jump here sim / model (nm) | "
          "middle weight sim | middle weight model | model at equal P: turns, jump here, "
          "middle weight |")
    print("|---|---|---|---|---|---|---|")
    for r in res:
        e = r["middle_weight_sim_err"]
        et = f" +- {e:.3f}" if math.isfinite(e) else ""
        print(f"| {r['condition']} | {r['turns']:g} | {r['p_buckled_sim']:.2f} / "
              f"{r['p_buckled_model']:.2f} | {r['jump_here_sim_nm']:.1f} / "
              f"{r['jump_here_model_nm']:.1f} | {r['middle_weight_sim']:.3f}{et} | "
              f"{r['middle_weight_model']:.3f} | {r['turns_model_equal_p']:.2f}, "
              f"{r['jump_here_model_equal_p_nm']:.1f}, {r['middle_weight_model_equal_p']:.3f} |")
    plot(res, Path(a.out))
    if a.json:
        slim = [{k: v for k, v in r.items() if k not in ("bins_mid_nm", "sim_prob", "model_prob",
                                                           "model_prob_equal_p")}
                for r in res]
        Path(a.json).write_text(json.dumps(slim, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv))
