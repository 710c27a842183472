"""The validation of the models against simulation sweeps (plectoneme.validation, issue 11)."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest
from _load import ROOT as ROOT_DIR
from _load import load_file, load_script

from plectoneme import validation as V
from plectoneme.curves import TRANSITION_QUANTITIES, transition_summary
from plectoneme.models import get_model

TURNS = np.array([0, 2, 4, 5, 6, 6.5, 7, 7.5, 8, 9, 10, 11, 12, 13, 14.0])


def _write_sweep(path, force=2.0, length=750.0, shift=0.0):
    """A fake sweep directory: the domains curve (plus ``shift`` nm) with 1 nm errors."""
    path.mkdir(parents=True)
    c = get_model("domains").curve(force, TURNS, {"length": length})
    ext = c.extension_nm + shift
    cols = ["force_pN", "turns", "extension_nm", "extension_sem_nm", "torque_pNnm",
            "torque_sem_pNnm", "p_buckled", "p_buckled_sem", "extension_buckled_nm",
            "extension_buckled_sem_nm", "extension_unbuckled_nm", "extension_unbuckled_sem_nm",
            "length_nm", "consistent", "starts_agree", "equilibrated"]
    with open(path / "results.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for i, t in enumerate(TURNS):
            w.writerow([force, t, ext[i], 1.0, c.torque_pNnm[i], 0.1, c.p_buckled[i], 0.02,
                        c.extension_buckled_nm[i] + shift, 1.0,
                        c.extension_unbuckled_nm[i] + shift, 1.0, length,
                        "True" if i != 3 else "False", "True", "True"])
    s = transition_summary(TURNS, ext, c.torque_pNnm, c.p_buckled, c.extension_buckled_nm + shift,
                           c.extension_unbuckled_nm + shift, extension_err_nm=np.ones(TURNS.size),
                           torque_err_pNnm=np.full(TURNS.size, 0.1),
                           p_buckled_err=np.full(TURNS.size, 0.02))
    keys = ["force_pN", "length_nm", "grid", "n_points"] + [
        k for q in TRANSITION_QUANTITIES for k in (q, q + "_err")]
    with open(path / "summary.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(keys)
        w.writerow([force, length, "abcd1234", TURNS.size] + [
            "" if not math.isfinite(s[k]) else s[k]
            for q in TRANSITION_QUANTITIES for k in (q, q + "_err")])
    return s


def test_judge_is_the_issue_11_bar():
    assert V.judge(105.0, 100.0, 1.0)[0] is False         # 5% exactly: inside
    assert V.judge(106.0, 100.0, 1.0)[0] is True          # 6%, 6 errors
    assert V.judge(106.0, 100.0, 4.0)[0] is False         # 6% but within 2 errors
    assert V.judge(math.nan, 100.0, 1.0)[0] is True       # undetermined by the model
    assert V.judge(1.0, math.nan, 1.0)[0] is False        # undetermined by the simulation
    miss, rel, ne = V.judge(-40.0, -38.0, 0.5)
    assert rel == pytest.approx(-2 / 38) and ne == pytest.approx(4.0) and miss is True


def test_read_and_compare_a_sweep(tmp_path):
    s = _write_sweep(tmp_path / "F2_L750")
    (conds) = V.find_conditions(tmp_path)
    assert len(conds) == 1
    c = conds[0]
    assert (c.force, c.length) == (2.0, 750.0) and c.is_calibration
    assert c.flagged().tolist() == [i == 3 for i in range(TURNS.size)]
    assert c.summary["buckling_turns"] == pytest.approx(s["buckling_turns"])
    curves = V.model_curves(2.0, 750.0, V.model_turns(14.0), models=V.MODELS[:2])
    cmp_ = V.compare(c, curves)
    for q in TRANSITION_QUANTITIES:
        # the models' numbers are HatCurve.transition() of their curves
        assert cmp_[q]["domains"][0] == pytest.approx(curves["domains"].transition()[q])
    # the fake simulation is the domains curve itself: only the grid differs
    assert not any(cmp_[q]["domains"][1] for q in TRANSITION_QUANTITIES)


def test_markdown_table_marks_the_misses(tmp_path):
    _write_sweep(tmp_path / "F3_L750", force=3.0, shift=50.0)
    res = V.validate(tmp_path)
    text = V.markdown_table(res)
    # every extension is 50 nm (7%) off: ext0 is a miss of domains and listed
    row = next(line for line in text.splitlines() if "ext0" in line)
    assert row.split("|")[4].strip().startswith("**")
    assert "F = 3 pN, L = 750 nm, ext0 (nm): domains" in text
    assert V.count_misses(res) >= 1


def test_figure_validation_numbers(tmp_path, monkeypatch):
    from plectoneme import validation_plot as VP

    monkeypatch.setattr(VP, "FORCES_PN", (1.0, 2.0))
    monkeypatch.setattr(VP, "LENGTHS_NM", (750.0,))
    monkeypatch.setattr(VP, "MODELS", V.MODELS[:2])
    monkeypatch.setattr(V, "MODELS", V.MODELS[:2])
    s = _write_sweep(tmp_path / "runs" / "F2_L750")
    r = VP.figure_validation(tmp_path / "out", tmp_path / "runs")
    assert r.png.exists() and (tmp_path / "out" / "figure_validation_summary.png").exists()
    assert (tmp_path / "out" / "figure_validation_dependence.png").exists()
    sim = [x for x in r.rows if x["figure"] == "summary" and x["source"] == "simulation"]
    assert sim[0]["buckling_turns"] == pytest.approx(s["buckling_turns"])
    dom = [x for x in r.rows if x["figure"] == "summary" and x["source"] == "domains"
           and x["force_pN"] == 2.0]
    # against the simulation the domains model is the simulated chain's (segment 3 nm)
    ref = get_model("domains").curve(2.0, V.model_turns(VP._turns_max(2.0, 750.0)),
                                     {"segment_length": V.SIMULATION_SEGMENT_NM}).transition()
    assert dom[0]["jump_nm"] == pytest.approx(ref["jump_nm"])
    hat = [x for x in r.rows if x["figure"] == "hat" and x["source"] == "simulation"]
    assert len(hat) == TURNS.size


def test_docs_data_layout(tmp_path):
    """docs/data holds F2_L750_points.csv beside F2_L750_summary.csv (docs/data/collect.py)."""
    s = _write_sweep(tmp_path / "sweep")
    (tmp_path / "data").mkdir()
    (tmp_path / "sweep" / "results.csv").rename(tmp_path / "data" / "F2_L750_points.csv")
    (tmp_path / "sweep" / "summary.csv").rename(tmp_path / "data" / "F2_L750_summary.csv")
    (tmp_path / "data" / "F2_L750_histograms.csv").write_text("x\n")
    conds = V.find_conditions(tmp_path / "data")
    assert len(conds) == 1 and conds[0].force == 2.0
    assert conds[0].summary["jump_nm"] == pytest.approx(s["jump_nm"])
    assert V.read_condition(tmp_path / "data" / "F2_L750_summary.csv").points["turns"].size == 15


def test_simulation_segment_is_the_simulators_default():
    # the domains model is compared with the reference sweeps as the simulated chain: its
    # segment must be the one `plectoneme simulate` uses by default (docs/data/run_reference.sh
    # passes no --segment-length), and the calibration script uses the same
    from plectoneme.cli.simulate import SEGMENT

    assert V.SIMULATION_SEGMENT_NM == SEGMENT.default
    assert "--segment-length" not in (ROOT_DIR / "docs" / "data" / "run_reference.sh").read_text()
    cal = load_script("calibrate_domains")
    import inspect

    seg = inspect.signature(cal.calibrate).parameters["segment_length"].default
    assert seg == V.SIMULATION_SEGMENT_NM


def _collect_module():
    """docs/data/collect.py, imported from its file (it is a script, not a module)."""
    return load_file(ROOT_DIR / "docs" / "data" / "collect.py")


def test_collect_merges_ladders_in_their_order(tmp_path):
    # docs/data/collect.py: main ladder, then _transition, _transition_long, _plateau; a
    # later ladder wins the turns it shares with an earlier one (4 pN: the plateau ladder,
    # the longest equilibration, keeps 11 and 12 turns against the transition ladders)
    col = _collect_module()
    ladders = {"F4_L750": (10, 11, 12, 13), "F4_L750_plateau": (11, 12, 13),
               "F4_L750_transition_long": (10, 11, 12), "F4_L750_transition": (10, 10.5)}
    dirs = []
    for name, turns in ladders.items():
        d = tmp_path / name
        d.mkdir()
        (d / "results.csv").write_text("turns,extension_nm\n" + "".join(
            f"{t},{len(name)}\n" for t in turns))
        dirs.append(d)
    points, _ = col.merge_condition(dirs)
    got = {float(p["turns"]): p["ladder"] for p in points}
    assert got == {10.0: "F4_L750_transition_long", 10.5: "F4_L750_transition",
                   11.0: "F4_L750_plateau", 12.0: "F4_L750_plateau", 13.0: "F4_L750_plateau"}


def test_collect_merges_a_new_ladder_onto_the_tables(tmp_path):
    # docs/data/collect.py --base: the raw sweep directories of docs/data are not kept on a
    # new machine; the tables' own ladders (each row names its ladder) take part in the
    # merge, a new ladder in the runs directory wins the turns it shares with them, and a
    # ladder present in both comes from the runs directory
    col = _collect_module()
    base = tmp_path / "data"
    base.mkdir()
    (base / "F2_L3000_points.csv").write_text(
        "turns,extension_nm,ladder\n20,2500,F2_L3000\n24,2400,F2_L3000\n25,2300,F2_L3000\n"
        "30,2000,F2_L3000\n")
    (base / "F2_L3000_histograms.csv").write_text(
        "turns,extension_left_nm,extension_right_nm,count\n24,2390,2410,7\n30,1990,2010,5\n")
    new = tmp_path / "runs" / "F2_L3000_transition"
    new.mkdir(parents=True)
    (new / "results.csv").write_text("turns,extension_nm\n24,2401\n24.5,2350\n25,2302\n")
    points, hists = col.merge_condition([new], base, "F2_L3000")
    got = {float(p["turns"]): (p["ladder"], p["extension_nm"]) for p in points}
    assert got == {20.0: ("F2_L3000", "2500"), 24.0: ("F2_L3000_transition", "2401"),
                   24.5: ("F2_L3000_transition", "2350"), 25.0: ("F2_L3000_transition", "2302"),
                   30.0: ("F2_L3000", "2000")}
    assert hists[30.0] == ["30,1990,2010,5"]
    assert 24.0 not in hists  # the new ladder's point has no histogram file here
    # the same ladder in the runs directory replaces the tables' rows of it entirely
    main = tmp_path / "runs" / "F2_L3000"
    main.mkdir()
    (main / "results.csv").write_text("turns,extension_nm\n20,2499\n")
    points, _ = col.merge_condition([main, new], base, "F2_L3000")
    assert {float(p["turns"]) for p in points} == {20.0, 24.0, 24.5, 25.0}


def test_default_runs_falls_back_to_the_wheels_copy(tmp_path, monkeypatch):
    # an installed wheel has no repository around it: docs/data travels inside the package
    # (pyproject.toml force-include -> plectoneme/reference_data), and default_runs finds it
    from plectoneme import validation_plot as vp

    monkeypatch.delenv("PLECTONEME_RUNS", raising=False)
    fake = tmp_path / "site" / "pkgs" / "plectoneme" / "validation_plot.py"
    monkeypatch.setattr(vp, "__file__", str(fake))
    monkeypatch.setattr(vp, "PACKAGED_DATA", tmp_path / "missing")
    assert vp.default_runs() is None
    packaged = tmp_path / "reference_data"
    packaged.mkdir()
    monkeypatch.setattr(vp, "PACKAGED_DATA", packaged)
    assert vp.default_runs() == packaged
    monkeypatch.setenv("PLECTONEME_RUNS", str(tmp_path))
    assert vp.default_runs() == tmp_path


def test_pyproject_ships_the_reference_tables():
    import tomllib
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    conf = tomllib.loads((root / "pyproject.toml").read_text())
    inc = conf["tool"]["hatch"]["build"]["targets"]["wheel"]["force-include"]
    assert inc["docs/data"] == "plectoneme/reference_data"
    assert (root / "docs" / "data" / "F2_L750_points.csv").exists()


def test_figure_validation_without_data_says_so(tmp_path):
    import warnings

    from plectoneme.errors import PlectonemeWarning
    from plectoneme.validation_plot import figure_validation

    empty = tmp_path / "runs"
    empty.mkdir()
    with warnings.catch_warnings(record=True) as got:
        warnings.simplefilter("always")
        figure_validation(tmp_path / "out", runs=empty)
    assert any(issubclass(w.category, PlectonemeWarning)
               and "no simulation data found" in str(w.message) for w in got)


def _script(name: str):
    return load_script(name)


def test_replica_spread_error_is_the_ladders_scatter():
    # three ladders of one condition: the mean's error is their standard deviation over
    # sqrt(3), whatever errors the chains claim; chi^2/dof of the ladders about their
    # weighted mean with the claimed errors says whether those were honest
    rs = _script("replica_spread")
    ladders = [{"jump_nm": j, "jump_nm_err": 1.0, "buckling_turns": 7.0 + 0.01 * k,
                "buckling_turns_err": 0.01} for k, j in enumerate((46.0, 52.0, 49.0))]
    r = rs.spread(ladders)["jump_nm"]
    assert r["mean"] == pytest.approx(49.0)
    assert r["scatter_error"] == pytest.approx(3.0 / math.sqrt(3.0))
    assert r["claimed_error"] == pytest.approx(math.sqrt(3.0) / 3.0)
    assert r["chi2_dof"] == pytest.approx(18.0 / 2.0)   # (9 + 9 + 0) / 2
    b = rs.spread(ladders)["buckling_turns"]
    assert b["chi2_dof"] == pytest.approx(1.0)          # scatter as claimed


def test_collect_skips_every_replica_directory(tmp_path):
    # independent reruns (F2_L750_replica, F2_L750_replica2, ...) are checks of the errors,
    # never merged into the reference tables
    col = _collect_module()
    for name, skip in (("F2_L750_replica", True), ("F2_L750_replica2", True),
                       ("F0.5_L750_replica13", True), ("F2_L750_transition", False),
                       ("F2_L750", False)):
        assert col.is_replica(name) is skip
