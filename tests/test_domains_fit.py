"""Fitting the domains model to the simulation's 2 pN curve recovers Kb and Kt (issue 11).

Data: the reference sweep at F = 2 pN, L = 750 nm (Kb = 205, Kt = 431 pN nm^2, 300 K,
d = 4 nm; docs/simulation.md 2a-2c), docs/data/F2_L750_points.csv when the lead has
copied it there, else the copy in tests/data.  The errors are the scatter of the four
independent chains, floored at 1 nm and 0.1 pN nm (as in scripts/calibrate_domains.py).
The model's two effective constants were calibrated on this curve with Kb and Kt at the
simulation's values, so the test checks that the calibrated model does not prefer other
moduli (within 5%), not an independent prediction.  The model is that of the simulated
molecule (segment_length = the simulation's 3 nm, as in the calibration).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from plectoneme.data import HatData
from plectoneme.fitting import fit_hat_curves
from plectoneme.validation import SIMULATION_SEGMENT_NM

ROOT = Path(__file__).resolve().parents[1]
CANDIDATES = (ROOT / "docs" / "data" / "F2_L750_points.csv",
              ROOT / "tests" / "data" / "sim_F2_L750_results.csv")


def _load() -> HatData:
    path = next((p for p in CANDIDATES if p.exists()), None)
    if path is None:
        pytest.skip("the 2 pN simulation sweep is not in docs/data or tests/data")
    with open(path) as fh:
        rows = list(csv.DictReader(fh))

    def col(k: str) -> np.ndarray:
        return np.array([float(r[k]) for r in rows])

    return HatData.from_arrays(col("force_pN"), col("turns"), col("extension_nm"),
                               np.maximum(col("extension_sem_nm"), 1.0), col("torque_pNnm"),
                               source=str(path),
                               torque_err_pNnm=np.maximum(col("torque_sem_pNnm"), 0.1))


def test_fit_recovers_the_simulation_moduli():
    data = _load()
    # the model of the simulated molecule: its stretched part is the b = 3 nm chain
    fit = fit_hat_curves(data, "domains", free=("bend_modulus", "twist_modulus"),
                         fixed={"segment_length": SIMULATION_SEGMENT_NM},
                         initial={"bend_modulus": 225.0, "twist_modulus": 390.0},
                         use_torque=True)
    assert fit.success
    assert fit.values["bend_modulus"] == pytest.approx(205.0, rel=0.05)
    assert fit.values["twist_modulus"] == pytest.approx(431.0, rel=0.05)


def test_fit_recovers_the_simulation_moduli_with_the_scaling_end_loop():
    # the default's end loop is eq. D7's (its table moves with Kb, b/A and a, smoothly enough
    # for the fit: the test above); the option end_loop "scaling" (with the neck and its own
    # constants, the default before the fourth session of 2026-12-24) recovers them too
    data = _load()
    fit = fit_hat_curves(data, "domains", free=("bend_modulus", "twist_modulus"),
                         fixed={"segment_length": SIMULATION_SEGMENT_NM},
                         initial={"bend_modulus": 225.0, "twist_modulus": 390.0},
                         model_options={"end_loop": "scaling"},
                         use_torque=True)
    assert fit.success
    assert fit.values["bend_modulus"] == pytest.approx(205.0, rel=0.05)
    assert fit.values["twist_modulus"] == pytest.approx(431.0, rel=0.05)


def test_the_issues_fit_command_recovers_the_moduli(capsys):
    # issue 11's contract, as a user runs it: `plectoneme fit docs/data/F2_L750_points.csv
    # --model domains --free bend_modulus,twist_modulus` (the default model, its default
    # continuum stretched part, extension only, the file's errors not read: unit weights)
    import json

    from plectoneme.cli import main

    path = CANDIDATES[0]
    if not path.exists():
        pytest.skip(f"{path} is not in this checkout")
    rc = main(["fit", str(path), "--model", "domains", "--free", "bend_modulus,twist_modulus",
               "--json"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0
    assert out["parameters"]["bend_modulus"]["value"] == pytest.approx(205.0, rel=0.05)
    assert out["parameters"]["twist_modulus"]["value"] == pytest.approx(431.0, rel=0.05)
