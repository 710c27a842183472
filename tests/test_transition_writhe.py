"""scripts/transition_writhe.py: the writhe on the way into buckling against the domains
model (docs/domains-history.md, finding 22), on a constructed points file."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from _load import load_script

import plectoneme.models.domains as D
from plectoneme.models import get_model

F, L = 2.0, 750.0
TURNS = [4.0, 6.75, 7.0, 7.25, 9.0]
P_SIM = [0.0, 0.08, 0.24, 0.65, 0.99]      # only 6.75 and 7.0 are in [0.01, 0.5]


@pytest.fixture()
def tw(monkeypatch):
    monkeypatch.setattr(D, "CURL_SHARE", D.CURL_SHARE)   # main() may change it
    D._prepared.cache_clear()
    yield load_script("transition_writhe")
    D._prepared.cache_clear()


def _points(path, shift, err=0.01):
    res = get_model("domains").solve(F, TURNS, {"length": L, "segment_length": 3.0})
    wr = (np.asarray(res["writhe_stretched_turns"]) + res["writhe_loops_turns"]
          + res["writhe_plectoneme_turns"])
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["force_pN", "length_nm", "turns", "p_buckled", "writhe_turns",
                    "writhe_sem_turns"])
        for t, p, x in zip(TURNS, P_SIM, wr):
            w.writerow([F, L, t, p, x - shift, err])


def test_z_is_the_models_excess_in_errors_on_the_lower_half_of_the_transition(tw, tmp_path):
    _points(tmp_path / "F2_L750_points.csv", shift=0.03)
    rows = tw.condition_rows(tmp_path / "F2_L750_points.csv")
    assert [r["turns"] for r in rows] == [6.75, 7.0]
    assert [r["z"] for r in rows] == pytest.approx([3.0, 3.0], abs=1e-9)
    out = tmp_path / "w.json"
    assert tw.main([str(tmp_path), "--json", str(out)]) == 0
    s = json.loads(out.read_text())["summary"]
    assert s["points"] == 2 and s["conditions"] == 1
    assert s["mean_z"] == pytest.approx(3.0) and s["curl_share"] == 0.5


def test_the_whole_gaussian_curl_carries_more_writhe(tw, tmp_path):
    # eq. D7' against eq. D7: with the curls' whole weight the model's writhe before
    # buckling is larger at the same constants (more loops), so z rises
    _points(tmp_path / "F2_L750_points.csv", shift=0.0, err=0.001)
    out = tmp_path / "w.json"
    assert tw.main([str(tmp_path), "--curl-share", "1", "--json", str(out)]) == 0
    s = json.loads(out.read_text())["summary"]
    assert s["mean_z"] > 1.0 and s["curl_share"] == 1.0


def test_refusals(tw, tmp_path):
    with pytest.raises(SystemExit, match="no F"):
        tw.main([str(tmp_path)])
    _points(tmp_path / "F2_L750_points.csv", shift=0.0)
    with pytest.raises(SystemExit, match="curl-share"):
        tw.main([str(tmp_path), "--curl-share", "0"])
