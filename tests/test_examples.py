"""examples/ stay runnable, and the data format round-trips (issue 13.4)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
from _load import load_file

from plectoneme.data import load_hat_data
from plectoneme.fitting import fit_hat_curves
from plectoneme.models import get_model

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _load_example(name: str):
    return load_file(EXAMPLES / f"{name}.py")


def test_example_data_is_in_the_documented_format():
    data = load_hat_data(EXAMPLES / "mc_hat_curves.csv")
    assert list(data.forces) == [1.0, 2.0, 3.0] and data.n_points == 76  # docs/data, 3 forces
    assert data.has_errors and data.has_torque and data.torque_err_pNnm is not None
    assert data.notes == []
    text = (EXAMPLES / "mc_hat_curves.csv").read_text()
    for fact in ("Monte Carlo", "L = 750 nm", "b = 3 nm", "d = 4 nm", "Kb = 205", "Kt = 431",
                 "T = 300 K"):
        assert fact in text


def test_fit_example_runs_and_recovers_the_moduli_roughly(tmp_path, capsys):
    out = _load_example("fit_example").main(["--out", str(tmp_path)])
    assert (tmp_path / "fit_example.png").stat().st_size > 10_000
    printed = capsys.readouterr().out
    assert "[[Fit Statistics]]" in printed and "Monte Carlo input" in printed
    for name, row in out.items():
        assert abs(row["fit"] - row["mc"]) < 0.1 * row["mc"], (name, row)
    # the model is not the simulation: the fit says so
    assert "far above 1" in printed


def _write_like_curve_csv(path: Path, curves) -> None:
    """The columns ``plectoneme curve --csv`` writes (NaN where there is no solution)."""
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["force_pN", "turns", "extension_nm", "torque_pNnm", "state",
                    "plectoneme_length_nm", "helix_turns"])
        for c in curves:
            for i in range(len(c.turns)):
                w.writerow([c.force, c.turns[i], c.extension_nm[i], c.torque_pNnm[i],
                            c.state[i], c.plectoneme_length_nm[i], c.helix_turns[i]])


def test_curve_csv_output_is_accepted_and_no_solution_rows_are_skipped(tmp_path):
    m = get_model("purohit2008")
    curves = [m.curve(F, np.arange(0.0, 21.0, 1.0)) for F in (1.0, 2.0)]
    n_none = sum(s == "no-solution" for c in curves for s in c.state)
    assert n_none > 0  # 1 pN: no solution beyond ~17 turns
    p = tmp_path / "curve.csv"
    _write_like_curve_csv(p, curves)
    data = load_hat_data(p)
    assert data.n_points == 42 - n_none
    assert len(data.notes) == 1 and f"{n_none} data row(s) skipped" in data.notes[0]
    res = fit_hat_curves(data, "purohit2008", free="bend_modulus")
    assert abs(res.values["bend_modulus"] - 205.0) < 1.0  # exact model data: recovered
    assert any("skipped" in w for w in res.warnings)
