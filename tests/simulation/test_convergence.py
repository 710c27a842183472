"""plectoneme.simulation.convergence: transition quantities per production window."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from plectoneme.errors import ParameterError
from plectoneme.simulation import HAVE_NUMBA
from plectoneme.simulation.convergence import ladder_windows, sweep_windows

needs_numba = pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed")

TURNS = (6.0, 7.0, 8.0)
EVERY, EQ_SAMPLES, PROD = 10, 10, 300


def _fake_ladder(path, p_middle, stored_extra=0, done_prod=PROD, turns=TURNS):
    """A ladder checkpoint of three rungs: the unbuckled state at 650 nm, the buckled one at
    600 nm; P(buckled) 0 / p_middle[w] / 1 at the rungs in production window w.  The
    equilibration samples and any sample past ``done`` are garbage (z = 0, all buckled),
    so a reader that uses them gets other numbers."""
    n_store = EQ_SAMPLES + done_prod + stored_extra
    z = np.zeros((3, n_store))
    dom = np.full((3, n_store, 9), -1, dtype=np.int64)
    dom[:, :, 0] = 1
    dom[:, :, 1], dom[:, :, 2] = 5, 25
    edges = EQ_SAMPLES + (np.arange(len(p_middle) + 1) * done_prod) // len(p_middle)
    for q, p_rung in enumerate((None, p_middle, None)):
        for w in range(len(p_middle)):
            lo, hi = edges[w], edges[w + 1]
            p = 0.0 if q == 0 else 1.0 if q == 2 else p_rung[w]
            nb = round(p * (hi - lo))
            dom[q, lo:hi, 0] = 0
            dom[q, lo:hi, 1:] = -1
            dom[q, lo:lo + nb, 0] = 1
            dom[q, lo:lo + nb, 1], dom[q, lo:lo + nb, 2] = 5, 25
            z[q, lo:hi] = 650.0
            z[q, lo:lo + nb] = 600.0
    meta = {"models": [{"turns": t, "force": 2.0, "length": 90.0, "segment_length": 3.0}
                       for t in turns],
            "moves": {"sample_every": EVERY}, "equilibrate": EQ_SAMPLES * EVERY, "steps": 1}
    np.savez(path, meta=np.array(json.dumps(meta)), z=z, wr=np.zeros_like(z), dom=dom,
             done=np.array((EQ_SAMPLES + done_prod) * EVERY, dtype=np.int64))
    return path


def test_windows_follow_a_drifting_transition(tmp_path):
    # P(buckled) at 7 turns: 0.2 in the first third of the run, 0.8 after
    r = ladder_windows(_fake_ladder(tmp_path / "a.npz", (0.2, 0.8, 0.8)), 3)
    assert r["samples_per_window"] == 100 and r["turns"] == list(TURNS)
    w1, w2, w3 = r["windows"]
    assert w1["p_buckled"] == pytest.approx([0.0, 0.2, 1.0])
    assert w1["buckling_turns"] == pytest.approx(7.0 + 0.3 / 0.8)   # between 7 and 8
    assert w2["buckling_turns"] == pytest.approx(6.0 + 0.5 / 0.8)   # between 6 and 7
    assert w3["buckling_turns"] == pytest.approx(w2["buckling_turns"])
    for w in (w1, w2, w3):    # the garbage equilibration samples are not used
        assert w["jump_nm"] == pytest.approx(50.0)
        assert w["extension_unbuckled_nm"][0] == pytest.approx(650.0)
    # one window: the whole production run
    one = ladder_windows(tmp_path / "a.npz", 1)["windows"][0]
    assert one["p_buckled"][1] == pytest.approx(0.6)


def test_unfinished_run_uses_only_the_samples_done(tmp_path):
    r = ladder_windows(_fake_ladder(tmp_path / "u.npz", (0.4, 0.4), stored_extra=50), 2)
    assert r["samples_per_window"] == 150
    assert all(w["jump_nm"] == pytest.approx(50.0) for w in r["windows"])
    assert all(w["p_buckled"][1] == pytest.approx(0.4) for w in r["windows"])


def test_state_with_too_few_samples_is_undefined(tmp_path):
    # 1% buckled at the middle rung: 1 sample per window, below MIN_STATE_SAMPLES
    r = ladder_windows(_fake_ladder(tmp_path / "s.npz", (0.01, 0.01, 0.01)), 3)
    assert math.isnan(r["windows"][0]["extension_buckled_nm"][1])
    assert r["windows"][0]["extension_buckled_nm"][2] == pytest.approx(600.0)


def test_sweep_windows_mean_and_scatter(tmp_path):
    a = _fake_ladder(tmp_path / "c0.npz", (0.2, 0.8, 0.8))
    b = _fake_ladder(tmp_path / "c1.npz", (0.4, 0.8, 0.6))
    s = sweep_windows([a, b], 3)
    assert s["chains"] == 2
    w1 = s["windows"][0]
    t_a, t_b = 7.0 + 0.3 / 0.8, 7.0 + 0.1 / 0.6
    assert w1["buckling_turns"] == pytest.approx(0.5 * (t_a + t_b))
    assert w1["buckling_turns_err"] == pytest.approx(abs(t_a - t_b) / 2.0)
    assert w1["buckling_turns_chains"] == pytest.approx([t_a, t_b])
    assert s["windows"][1]["buckling_turns_err"] == pytest.approx(0.0)


def test_bad_input_is_refused(tmp_path):
    a = _fake_ladder(tmp_path / "a.npz", (0.5,))
    with pytest.raises(ParameterError, match="n_windows"):
        ladder_windows(a, 0)
    with pytest.raises(ParameterError, match="fewer than n_windows"):
        ladder_windows(a, 10_000)
    np.savez(tmp_path / "x.npz", z=np.zeros(3))
    with pytest.raises(ParameterError, match="not a ladder checkpoint"):
        ladder_windows(tmp_path / "x.npz")
    other = _fake_ladder(tmp_path / "o.npz", (0.5,), turns=(6.0, 7.0, 9.0))
    with pytest.raises(ParameterError, match="not chains of one ladder"):
        sweep_windows([a, other], 1)
    with pytest.raises(ParameterError, match="no ladder checkpoints"):
        sweep_windows([], 1)


@needs_numba
def test_reads_the_simulators_own_ladder_checkpoint(tmp_path):
    """The format coupling: a checkpoint written by run_ladder is read, and one window over
    the production run gives the ladder's own P(buckled) and state extensions."""
    from plectoneme.simulation.exchange import run_ladder
    from plectoneme.simulation.model import ChainModel
    from plectoneme.simulation.sampler import MoveSettings

    models = [ChainModel(force=1.0, turns=t, length=60.0) for t in (0.0, 2.0, 4.0)]
    ck = tmp_path / "l.npz"
    res, _ = run_ladder(models, 6000, equilibrate=2000, seed=3,
                        moves=MoveSettings(chunk_moves=1000), checkpoint=ck)
    r = ladder_windows(ck, 1)
    w = r["windows"][0]
    assert r["turns"] == [0.0, 2.0, 4.0]
    for q, one in enumerate(res):
        buckled = one.domain_samples[:, 0] > 0
        assert w["p_buckled"][q] == pytest.approx(buckled.mean())
        assert w["extension_nm"][q] == pytest.approx(one.extension_nm)
    assert r["samples_per_window"] == res[0].n_samples
    assert r["force_pN"] == 1.0 and r["length_nm"] == 60.0
