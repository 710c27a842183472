"""scripts/plateau_drift.py: a ladder's torque per window of production (docs/simulation.md
4.22), on constructed checkpoints."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest
from _load import load_script

L, KT = 750.0, 431.0


@pytest.fixture(scope="module")
def drift():
    return load_script("plateau_drift")


def _checkpoint(path: Path, wr: np.ndarray, turns, every=10, equilibrate=100, ensemble="turns"):
    models = [{"turns": t, "length": L, "twist_modulus": KT, "ensemble": ensemble}
              for t in turns]
    meta = {"moves": {"sample_every": every}, "equilibrate": equilibrate, "models": models}
    np.savez(path, meta=json.dumps(meta), done=wr.shape[1] * every, wr=wr,
             z=np.full(wr.shape, 400.0))


def test_a_relaxing_ladder_shows_its_drift_and_a_steady_one_none(drift, tmp_path):
    turns = [6.0, 7.0]
    n, first = 1000, 10  # samples; the first 10 are equilibration (100 moves / 10)
    rng = np.random.default_rng(1)
    ramp = np.concatenate([np.zeros(first), np.linspace(0.0, 0.2, n - first)])
    for name, extra in (("relaxing", ramp), ("steady", np.zeros(n))):
        d = tmp_path / name / "checkpoints"
        d.mkdir(parents=True)
        for c in range(4):
            wr = np.array([t - 3.0 + extra + 0.01 * rng.standard_normal(n) for t in turns])
            _checkpoint(d / f"ladder_c{c}.npz", wr, turns)
    k = 2.0 * math.pi * KT / L
    steady = drift.sweep_drift(str(tmp_path / "steady"))
    # Tw = 3 turns on every rung: torque 2 pi (Kt/L) 3 in every window
    assert np.allclose(steady["torque_pNnm"], 3.0 * k, atol=0.01 * k)
    relax = drift.sweep_drift(str(tmp_path / "relaxing"))
    m = relax["mean_torque_by_window"]
    # the writhe grows by 0.2 turns over the production: the torque falls window by window,
    # by 2 pi (Kt/L) 0.2 (3/4) from the first window's mean to the last's
    assert all(a > b for a, b in itertools.pairwise(m))
    assert m[0] - m[-1] == pytest.approx(k * 0.2 * 0.75, rel=0.02)


def test_refuses_what_it_cannot_read(drift, tmp_path):
    d = tmp_path / "torque" / "checkpoints"
    d.mkdir(parents=True)
    for c in range(2):
        _checkpoint(d / f"ladder_c{c}.npz", np.zeros((1, 100)), [5.0], ensemble="torque")
    with pytest.raises(SystemExit, match="not a fixed-turns ladder"):
        drift.sweep_drift(str(tmp_path / "torque"))
    with pytest.raises(SystemExit, match="fewer than two"):
        drift.sweep_drift(str(tmp_path / "nothing"))
