"""scripts/jump_all_ladders.py: the model's jump against every independent ladder, the
reference of docs/data included when a later ladder has replaced the one its replica
checks compared (docs/simulation.md 4.27)."""

from __future__ import annotations

import json

import pytest
from _load import load_script

HEADER = ("force_pN,length_nm,buckling_turns,buckling_turns_err,jump_nm,jump_nm_err\n")


@pytest.fixture(scope="module")
def jal():
    return load_script("jump_all_ladders")


def _folder(tmp_path, ref, rep, model_jump=67.2, model_buckling=16.63):
    figs = tmp_path / "figures"
    figs.mkdir()
    (figs / "replica_F3_L1500.json").write_text(json.dumps({"summaries": {
        "reference": ref, "replica": rep}}))
    q = {"jump_nm": {"domains": [model_jump]}, "buckling_turns": {"domains": [model_buckling]}}
    (figs / "validation_table.json").write_text(json.dumps(
        [{"force_pN": 3.0, "length_nm": 1500.0, "quantities": q}]))
    data = tmp_path / "data"
    data.mkdir()
    return figs, data


def _summary(data, buckling, be, jump, je):
    (data / "F3_L1500_summary.csv").write_text(
        HEADER + f"3.0,1500.0,{buckling},{be},{jump},{je}\n")


REF = {"buckling_turns": 16.677, "buckling_turns_err": 0.177, "jump_nm": 55.8,
       "jump_nm_err": 5.1}
REP = {"buckling_turns": 16.692, "buckling_turns_err": 0.245, "jump_nm": 61.5,
       "jump_nm_err": 4.8}


def test_a_later_reference_is_one_more_ladder(jal, tmp_path, capsys):
    figs, data = _folder(tmp_path, REF, REP)
    _summary(data, 16.532, 0.068, 69.4, 3.5)
    out = tmp_path / "out.json"
    assert jal.main([str(figs), "--data", str(data), "--json", str(out)]) == 0
    rows = {r["quantity"]: r for r in json.loads(out.read_text())}
    jump = rows["jump_nm"]
    assert jump["ladders"] == [69.4, 55.8, 61.5]
    assert jump["mean"] == pytest.approx((69.4 + 55.8 + 61.5) / 3)
    # the three ladders' scatter: s / sqrt(3)
    m = jump["mean"]
    s = (sum((x - m) ** 2 for x in (69.4, 55.8, 61.5)) / 2) ** 0.5
    assert jump["scatter_err"] == pytest.approx(s / 3 ** 0.5)
    assert not jump["miss"]          # 67.2 against 62.2 +- 3.9: +8%, 1.3 errors


def test_the_same_reference_is_not_counted_twice(jal, tmp_path):
    figs, data = _folder(tmp_path, REF, REP)
    _summary(data, REF["buckling_turns"], REF["buckling_turns_err"], REF["jump_nm"],
             REF["jump_nm_err"])
    out = tmp_path / "out.json"
    assert jal.main([str(figs), "--data", str(data), "--json", str(out)]) == 0
    jump = {r["quantity"]: r for r in json.loads(out.read_text())}["jump_nm"]
    assert jump["ladders"] == [55.8, 61.5]
    assert jump["miss"]              # 67.2 against 58.65 +- 3.5 (the claimed error, larger): +14.6%, 2.4 errors


def test_without_data_the_checks_alone(jal, tmp_path):
    figs, data = _folder(tmp_path, REF, REP)   # no summary file in data
    out = tmp_path / "out.json"
    assert jal.main([str(figs), "--data", str(data), "--json", str(out)]) == 0
    jump = {r["quantity"]: r for r in json.loads(out.read_text())}["jump_nm"]
    assert jump["ladders"] == [55.8, 61.5]
