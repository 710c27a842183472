"""The simulate subcommand (through plectoneme.cli.main), sweeps and Dask."""

from __future__ import annotations

import argparse
import csv
import json

import pytest

from plectoneme.errors import ParameterError
from plectoneme.simulation.cli import add_simulate_parser
from plectoneme.simulation.sweep import parse_turns, point_seed, run_sweep

REQUIRED = {"force_pN", "turns", "extension_nm", "extension_sem_nm", "torque_pNnm",
            "torque_sem_pNnm", "writhe_turns", "n_samples"}


def run_cli(argv):
    from plectoneme.cli import main

    return main(argv)


def test_parse_turns():
    assert parse_turns("0:20:1") == [float(i) for i in range(21)]
    assert parse_turns("0:1:0.3") == pytest.approx([0, 0.3, 0.6, 0.9])
    assert parse_turns("0:0.9:0.3") == pytest.approx([0, 0.3, 0.6, 0.9])
    assert parse_turns("1, 2.5,-3") == [1.0, 2.5, -3.0]
    for bad in ("", "a:b:c", "0:1", "0:5:0", "5:0:1", "1,x"):
        with pytest.raises(ParameterError, match="turns"):
            parse_turns(bad)


def test_point_seed_depends_only_on_seed_and_point():
    assert point_seed(1, 2.0, 3.0) == point_seed(1, 2.0, 3.0)
    assert len({point_seed(1, 2.0, t) for t in range(10)} | {point_seed(2, 2.0, 0.0)}) == 11
    # exact float bits: inputs closer than any rounding still get their own seed
    assert point_seed(1, 2.0000001, 3.0) != point_seed(1, 2.0000004, 3.0)
    assert point_seed(1, 2.0, 3.0000001) != point_seed(1, 2.0, 3.0000004)


def test_simulate_local_parallel_json_csv_and_skip(tmp_path, capsys):
    out = tmp_path / "out"
    argv = ["simulate", "--force", "2", "--turns", "0:2:1", "--length", "30", "--steps", "3000",
            "--seed", "4", "--out", str(out), "--workers", "2", "--no-progress", "--json"]
    assert run_cli(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(doc) >= {"parameters", "points"}
    pts = doc["points"]
    assert [p["turns"] for p in pts] == [0.0, 1.0, 2.0]
    for p in pts:
        assert REQUIRED <= set(p)
        assert p["n_samples"] == 4 * 300 and 0 < p["extension_nm"] <= 30.0  # 4 chains
        assert p["n_chains"] == 4 and p["extension_sem_nm"] > 0
    files = sorted(out.glob("point_*.json"))
    assert len(files) == 3
    with (out / "results.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 3 and float(rows[2]["turns"]) == 2.0
    mtimes = [f.stat().st_mtime_ns for f in files]
    # re-run: finished points are skipped, results identical
    assert run_cli(argv) == 0
    doc2 = json.loads(capsys.readouterr().out)
    assert doc2["points"] == pts
    assert [f.stat().st_mtime_ns for f in files] == mtimes
    # a sweep does not depend on the pool: the serial run gives the same numbers
    one = run_sweep([2.0], [0.0, 1.0, 2.0], steps=3000, out=tmp_path / "one", seed=4,
                    model_options={"length": 30.0}, workers=1)
    assert [p["extension_nm"] for p in one] == [p["extension_nm"] for p in pts]


@pytest.mark.parametrize(
    "extra, name",
    [
        (["--force", "-1"], "force"),
        (["--force", "0"], "force"),
        (["--length", "0"], "length"),
        (["--steps", "0"], "steps"),
        (["--turns", "zero:1:1"], "turns"),
        (["--length", "750", "--segment-length", "3.1"], "segment_length"),
        (["--diameter", "-2"], "diameter"),
        (["--workers", "0"], "workers"),
        (["--checkpoint-interval", "-1"], "checkpoint_interval"),
        (["--checkpoint-interval", "nan"], "checkpoint_interval"),
    ],
)
def test_bad_input_exits_nonzero_with_one_line_message(tmp_path, capsys, extra, name):
    base = {"--force": "2", "--turns": "0:1:1", "--length": "30", "--steps": "100"}
    argv = ["simulate", "--out", str(tmp_path / "o"), "--no-progress"]
    keys = set(extra[::2])
    for k, v in base.items():
        if k not in keys:
            argv += [k, v]
    argv += extra
    assert run_cli(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and name in err


def test_simulate_on_dask_local_cluster(tmp_path, capsys):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=1, processes=False, threads_per_worker=1,
                                  dashboard_address=None) as cluster:
        argv = ["simulate", "--force", "1", "2", "--turns", "1", "--length", "30", "--steps",
                "2000", "--out", str(tmp_path / "d"), "--scheduler", cluster.scheduler_address,
                "--no-progress", "--json"]
        assert run_cli(argv) == 0
    pts = json.loads(capsys.readouterr().out)["points"]
    assert [p["force_pN"] for p in pts] == [1.0, 2.0]
    local = run_sweep([1.0, 2.0], [1.0], steps=2000, out=tmp_path / "l", workers=1,
                      model_options={"length": 30.0}, chains=4)
    assert [p["extension_nm"] for p in pts] == [p["extension_nm"] for p in local]


def test_torque_points_are_in_results_csv(tmp_path, capsys):
    # a fixed-torque run's points were left out of results.csv (its file glob matched only
    # the fixed-turns names, point_F*_Lk*), which then had its header only
    out = tmp_path / "tq"
    argv = ["simulate", "--force", "2", "--length", "30", "--steps", "2000", "--chains", "1",
            "--seed", "4", "--out", str(out), "--workers", "1", "--no-progress",
            "--ensemble", "torque", "--torque", "5", "10"]
    assert run_cli(argv) == 0
    capsys.readouterr()
    with (out / "results.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert sorted(float(r["torque_imposed_pNnm"]) for r in rows) == [5.0, 10.0]
    assert all(r["ensemble"] == "torque" and float(r["extension_nm"]) > 0 for r in rows)
    with (out / "summary.csv").open() as fh:
        assert list(csv.DictReader(fh)) == []   # no transition summary at fixed torque


def test_one_chain_is_flagged_single_chain_not_disagreeing():
    from plectoneme.cli.simulate import flags

    p = {"equilibrated": True, "errors_reliable": False, "consistent": False,
         "starts_agree": True, "n_chains": 1}
    assert flags(p) == ["errors-unreliable", "single-chain"]
    assert flags({**p, "consistent": None}) == ["errors-unreliable", "single-chain"]
    assert flags({**p, "n_chains": 4}) == ["errors-unreliable", "chains-disagree"]
    assert flags({**p, "n_chains": 4, "consistent": None}) == ["errors-unreliable"]


def test_consistent_is_none_when_the_chains_cannot_be_compared():
    """One chain has nothing to disagree with: consistent is None (not assessable), not
    False; nor True for chains without within-chain errors.  Documented in
    transition.combine_chains and sweep.overall_consistent."""
    from plectoneme.simulation.sweep import overall_consistent
    from plectoneme.simulation.transition import combine_chains

    assert combine_chains([600.0], [1.0])["consistent"] is None
    assert combine_chains([], [])["consistent"] is None
    assert combine_chains([600.0, 601.0], [float("nan"), 1.0])["consistent"] is None
    assert combine_chains([600.0, 601.0], [1.0, 1.0])["consistent"] is True
    assert combine_chains([600.0, 640.0], [1.0, 1.0])["consistent"] is False
    assert overall_consistent(None, None) is None
    assert overall_consistent(True, None) is True
    assert overall_consistent(True, False) is False and overall_consistent(None, False) is False


def test_single_chain_run_has_consistent_empty_not_false(tmp_path, capsys):
    out = tmp_path / "one"
    argv = ["simulate", "--force", "2", "--turns", "0", "1", "--length", "30", "--steps",
            "2000", "--chains", "1", "--seed", "4", "--out", str(out), "--workers", "1",
            "--no-progress", "--json"]
    assert run_cli(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [p["consistent"] for p in doc["points"]] == [None, None]
    assert [p["diagnostics"]["consistent"] for p in doc["points"]] == [None, None]
    with (out / "results.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert [r["consistent"] for r in rows] == ["", ""] and {r["n_chains"] for r in rows} == {"1"}
    # the table still says why the point is not to be trusted: one chain, no scatter
    argv.remove("--json")
    assert run_cli(argv) == 0
    text = capsys.readouterr().out
    assert text.count("single-chain") == 2 and "chains-disagree" not in text


def test_turns_accept_a_space_separated_list_like_curve():


    parser = argparse.ArgumentParser()
    add_simulate_parser(parser.add_subparsers(dest="cmd"))
    args = parser.parse_args(["simulate", "--force", "2", "--turns", "1", "2.5", "--steps",
                              "100", "--out", "x"])
    assert args.turns == [1.0, 2.5]  # parsed and checked by the shared --turns option


def test_simulate_plot_against_models_at_the_same_parameters(tmp_path, capsys):
    from plectoneme.models import get_model

    out = tmp_path / "out"
    fig = tmp_path / "fig" / "hat.png"
    argv = ["simulate", "--force", "2", "--turns", "0", "3", "--length", "60", "--steps", "2000",
            "--seed", "1", "--out", str(out), "--workers", "1", "--no-progress",
            "--bend-modulus", "180", "--plot", str(fig)]
    assert run_cli(argv) == 0
    err = capsys.readouterr().err
    assert fig.exists() and fig.stat().st_size > 10_000
    with (tmp_path / "fig" / "hat_models.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    # L = 60 nm is below the domains model's range (12 lambda = 114 nm here): left out of
    # the figure with one warning line, the simulation and the other models kept
    assert {r["model"] for r in rows} == {"purohit2008 (free energy)",
                                          "purohit2008 (constant torque)", "marko2007"}
    assert "warning: domains not drawn: length must be >= 12 lambda" in err
    marko = [r for r in rows if r["model"] == "marko2007"]
    ref = get_model("marko2007").curve(2.0, [0.0, 3.0], {"length": 60.0, "bend_modulus": 180.0})
    assert [float(r["extension_nm"]) for r in marko] == pytest.approx(list(ref.extension_nm))


@pytest.mark.parametrize("extra, msg", [(["--force", "1", "2"], "one force"),
                                        (["--plot", "x.txt"], "png")])
def test_simulate_plot_rejects_bad_requests(tmp_path, capsys, extra, msg):
    argv = ["simulate", "--force", "2", "--turns", "0", "--length", "60", "--steps", "100",
            "--out", str(tmp_path / "o"), "--plot", str(tmp_path / "a.png")] + extra
    assert run_cli(argv) == 2
    assert msg in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_python_dash_m_runs_the_cli():
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-m", "plectoneme", "simulate", "--help"], check=False,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and "--plot" in r.stdout


def test_run_sweep_refuses_a_negative_checkpoint_interval(tmp_path):
    from plectoneme.errors import ParameterError
    from plectoneme.simulation.sweep import run_sweep

    with pytest.raises(ParameterError, match="checkpoint_interval"):
        run_sweep([2.0], [0.0], steps=10, out=tmp_path / "o", checkpoint_interval=-1.0)
