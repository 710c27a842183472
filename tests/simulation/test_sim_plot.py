"""The hat-curve figure function."""

from __future__ import annotations

import numpy as np
import pytest

from plectoneme.errors import ParameterError
from plectoneme.simulation.plotting import moroz_nelson_torque, plot_hat_curve


def _points(force=2.0):
    return [{"force_pN": force, "turns": float(t), "extension_nm": 700.0 - t,
             "extension_sem_nm": 1.0, "torque_pNnm": 3.0 * t, "torque_sem_pNnm": 0.1,
             "model": {"length": 750.0}} for t in range(6)]


def test_plot_hat_curve_writes_png_with_overlays(tmp_path):
    t = np.linspace(0, 5, 11)
    fig = plot_hat_curve(_points(), {"model A": (t, 700 - t, 3 * t), "torque only": (t, None, t)},
                         path=tmp_path / "hat.png")
    assert (tmp_path / "hat.png").stat().st_size > 1000
    ax_z, ax_m = fig.axes
    labels = [ln.get_label() for ln in ax_m.get_lines()]
    assert "model A" in labels and "torque only" in labels
    assert "Moroz-Nelson (pre-buckling)" in labels
    assert [ln.get_label() for ln in ax_z.get_lines()].count("torque only") == 0


def test_plot_hat_curve_rejects_mixed_forces_and_empty():
    with pytest.raises(ParameterError, match="force_pN"):
        plot_hat_curve(_points(1.0) + _points(2.0))
    with pytest.raises(ParameterError, match="points"):
        plot_hat_curve([])


def test_moroz_nelson_torque_is_linear_and_validates():
    m = moroz_nelson_torque(np.array([1.0, 2.0]), 2.0)
    assert m[1] == pytest.approx(2 * m[0])
    kT = 0.0138065 * 300
    assert m[0] == pytest.approx(2 * np.pi / (750 / 431 + 750 * kT / (4 * 205 * np.sqrt(410))))
    with pytest.raises(ParameterError, match="force"):
        moroz_nelson_torque(1.0, -2.0)


def test_compare_with_models_rows(tmp_path):
    from plectoneme.simulation.plotting import compare_with_models

    pts = [{"force_pN": 2.0, "turns": float(n), "extension_nm": 670.0 - n,
            "extension_sem_nm": 1.0, "torque_pNnm": 3.3 * n, "torque_sem_pNnm": 0.1}
           for n in (0.0, 4.0, 12.0)]
    _fig, rows = compare_with_models(pts, tmp_path / "c.png")
    assert (tmp_path / "c.png").exists() and len(rows) == 12  # 4 models x 3 turns
    fe = [r for r in rows if r["model"] == "purohit2008 (free energy)"]
    assert fe[0]["extension_nm"] > fe[2]["extension_nm"]  # buckled at 12 turns
    ct = [r for r in rows if "constant" in r["model"]]
    assert ct[2]["torque_pNnm"] == pytest.approx((2 * 205.0 * 2.0) ** 0.5, rel=1e-9)


def test_compare_with_models_draws_domains_as_the_simulated_chain(tmp_path):
    # domains against a simulation is the model of the simulated (discrete) chain where the
    # discrete table covers its segment, the continuum otherwise, and the label says which
    from plectoneme.simulation.plotting import compare_with_models

    pts = [{"force_pN": 2.0, "turns": float(n), "extension_nm": 670.0 - n,
            "extension_sem_nm": 1.0, "torque_pNnm": 3.3 * n, "torque_sem_pNnm": 0.1}
           for n in (0.0, 4.0, 6.0)]
    _f, rows3 = compare_with_models(pts, tmp_path / "a.png", segment_length=3.0)
    _f, rows0 = compare_with_models(pts, tmp_path / "b.png", segment_length=0.5)
    d3 = [r for r in rows3 if r["model"] == "domains"]
    d0 = [r for r in rows0 if r["model"] == "domains (continuum)"]
    assert len(d3) == 3 and len(d0) == 3
    # the discrete chain carries less writhe: more twist, more torque before buckling
    assert d3[2]["torque_pNnm"] > d0[2]["torque_pNnm"] * 1.01
