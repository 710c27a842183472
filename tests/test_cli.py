"""The one command line (issue 13 items 1-3, 6-8; issue 12 items 2, 5-8, 10, 11, 18).

Each test drives the real command line, ``plectoneme.cli.main(argv)`` in-process (a few
through a subprocess), and checks the contract the README and --help promise.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from plectoneme import progress
from plectoneme.cli import SUBCOMMANDS, build_parser, main
from plectoneme.cli import helpers as h


def package_env() -> dict[str, str]:
    """The environment of a child process that imports this very plectoneme."""
    import os
    from pathlib import Path

    import plectoneme

    src = str(Path(plectoneme.__file__).resolve().parents[1])
    return dict(os.environ, PYTHONPATH=os.pathsep.join([src, os.environ.get("PYTHONPATH", "")]))


def run(capsys, *argv):
    rc = main([str(a) for a in argv])
    out = capsys.readouterr()
    return rc, out.out, out.err


def one_error_line(err: str, *needles: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("plectoneme: error: "), err
    for n in needles:
        assert n in lines[0], (n, err)
    return lines[0]


def subparsers() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(action.choices)


# ----------------------------------------------------------------- 13.2 one command line

def test_version_and_bare_usage(capsys):
    rc, out, _ = run(capsys, "--version")
    assert rc == 0 and out.strip() == "plectoneme 0.1.0"
    rc, out, err = run(capsys)
    assert rc == 0 and out.startswith("usage: plectoneme") and err == ""
    for name in ("buckled", "curve", "fit", "simulate", "figures"):
        assert name in out


def test_every_subcommand_is_in_the_table_and_documented():
    subs = subparsers()
    assert set(subs) == set(SUBCOMMANDS) | {"figures"}
    for module in SUBCOMMANDS.values():
        assert callable(module.configure_parser) and callable(module.execute)
    for name, p in subs.items():
        assert p.description and len(p.description) > 150, name  # one paragraph
        assert p.epilog.startswith("examples:") and f"plectoneme {name}" in p.epilog, name
        for a in p._actions:
            if isinstance(a, argparse._HelpAction) or not a.option_strings:
                continue
            flag = isinstance(a, argparse._StoreTrueAction)
            assert a.help, (name, a.dest)
            assert flag or a.required or "(default: " in a.help or "required" in a.help, \
                (name, a.option_strings, a.help)


def test_shared_options_are_spelled_and_documented_identically():
    subs = subparsers()
    for opt in ("--force", "--turns", "--length", "--bend-modulus", "--twist-modulus",
                "--temperature", "--model", "--json", "--no-progress", "--plectoneme-twist-persistence"):
        helps = {}
        for name, p in subs.items():
            for a in p._actions:
                if opt in a.option_strings:
                    helps[name] = a.help
        assert len(helps) >= 2, opt
        if opt in ("--length", "--bend-modulus", "--twist-modulus", "--temperature",
                   "--plectoneme-twist-persistence"):
            # the same spec text everywhere (fit adds "starting value if free, ...")
            stems = {v.split(" (default")[0].split(": starting")[0] for v in helps.values()}
            assert len(stems) == 1, (opt, helps)
        elif opt == "--json":
            assert all(v.endswith("as one JSON object on stdout (NaN as null)")
                       for v in helps.values()), helps
        elif opt in ("--force", "--turns"):
            assert len({v.split(",")[0] for v in helps.values()}) == 1, (opt, helps)
        else:
            assert len(set(helps.values())) == 1, (opt, helps)


def test_length_defaults_to_750_everywhere(capsys):
    rc, out, _ = run(capsys, "buckled", "--force", "1", "--torque", "15", "--json")
    assert rc == 0 and json.loads(out)["length_nm"] == 750.0
    rc, out, _ = run(capsys, "plectoneme", "--force", "2", "--turns", "12", "--json")
    assert rc == 0 and json.loads(out)["extension_nm"] < 750.0
    for name, p in subparsers().items():
        for a in p._actions:
            if "--length" in a.option_strings and name != "fit":
                assert a.default == 750.0 and not a.required, name


def test_one_validation_for_the_moduli(capsys):
    """buckled and curve refuse the same bend modulus with the same message (ParamSpec)."""
    msgs = []
    for argv in (["buckled", "--force", "1", "--torque", "1", "--length", "200"],
                 ["curve", "--force", "1", "--turns", "0"],
                 ["shape", "--force", "1", "--turns", "12", "--out", "x.csv"],
                 ["simulate", "--force", "1", "--turns", "0", "--steps", "100", "--out", "o"]):
        rc, _, err = run(capsys, *argv, "--bend-modulus", "0.5")
        assert rc == 2
        msgs.append(one_error_line(err, "bend_modulus must lie in [1, 10000] pN nm^2"))
    assert len(set(msgs)) == 1


def test_force_ranges_and_csv_to_stdout(capsys):
    rc, out, _ = run(capsys, "curve", "--force", "1:3:1", "--turns", "0:2:1", "--csv", "-")
    assert rc == 0
    rows = list(csv.DictReader(io.StringIO(out)))
    assert [float(r["force_pN"]) for r in rows] == [1, 1, 1, 2, 2, 2, 3, 3, 3]
    rc, _, err = run(capsys, "curve", "--force", "2", "--turns", "0", "--json", "--csv", "-")
    assert rc == 2 and "stdout" in one_error_line(err)


def test_two_outputs_to_one_file_are_refused(tmp_path, capsys):
    # --csv F --json-records F was accepted: the CSV was overwritten and "wrote F" printed
    # twice; the same with --csv X.png --plot X.png
    f = tmp_path / "same.csv"
    rc, _, err = run(capsys, "curve", "--force", "2", "--turns", "0:2:1", "--csv", str(f),
                     "--json-records", str(tmp_path / "." / "same.csv"))
    assert rc == 2 and "--csv and --json-records would both write" in one_error_line(err)
    assert not f.exists()
    g = tmp_path / "x.png"
    rc, _, err = run(capsys, "curve", "--force", "2", "--turns", "0:2:1", "--csv", str(g),
                     "--plot", str(g))
    assert rc == 2 and "--csv and --plot would both write" in one_error_line(err)


def test_typos_are_refused_not_ignored(capsys):
    # "--turns 1,,2" was read as [1, 2]; buckled --centerline without --json was dropped
    rc, _, err = run(capsys, "curve", "--force", "2", "--turns", "1,,2")
    assert rc == 2 and "turns list has an empty item" in one_error_line(err)
    rc, _, err = run(capsys, "buckled", "--force", "1", "--torque", "15", "--length", "200",
                     "--centerline", "101")
    assert rc == 2 and "--centerline applies to --json output only" in one_error_line(err)


def test_fixing_a_default_free_parameter_says_so(capsys):
    # "--fix bend_modulus=200" without --free said "bend_modulus cannot be both free and
    # fixed", though the user never freed it: it is free by default
    rc, _, err = run(capsys, "fit", str(ROOT / "examples" / "mc_hat_curves.csv"), "--no-progress",
                     "--fix", "bend_modulus=200")
    assert rc == 2 and "free by default" in one_error_line(err)
    assert "give --free twist_modulus" in one_error_line(err)


def test_fit_fix_list_then_data_file(tmp_path, capsys):
    from plectoneme.fitting import simulate_hat_data, write_hat_data

    d = simulate_hat_data("marko2007", [1.0, 2.0], np.linspace(0, 20, 25),
                          {"bend_modulus": 190.0}, noise_nm=2.0, seed=3)
    write_hat_data(d, tmp_path / "d.csv")
    rc, out, _ = run(capsys, "fit", "--model", "marko2007", "--fix", "length=750",
                     "temperature=300", tmp_path / "d.csv", "--json", "--no-progress")
    assert rc == 0
    r = json.loads(out)
    assert r["model"] == "marko2007"  # the data's model
    assert r["fixed"]["length"]["value"] == 750.0 and r["fixed"]["temperature"]["value"] == 300.0
    rc, _, err = run(capsys, "fit", "--fix", "length=750")
    assert rc == 2 and "DATA.csv" in one_error_line(err)


def test_negative_numbers_in_scientific_form(capsys):
    rc, out, _ = run(capsys, "buckled", "--force", "1", "--torque", "-1e-3", "--length", "200",
                     "--json")
    assert rc == 0 and json.loads(out)["torque_pNnm"] == -1e-3
    rc, out, _ = run(capsys, "curve", "--force", "2", "--turns", "-1e3", "-2.5e1", "--json")
    assert rc == 0 and json.loads(out)["curves"][0]["turns"] == [-1000.0, -25.0]
    rc, out, _ = run(capsys, "curve", "--force", "2", "--turns", "-5:5:5", "--json")
    assert rc == 0 and json.loads(out)["curves"][0]["turns"] == [-5.0, 0.0, 5.0]
    rc, _, err = run(capsys, "plectoneme", "--force", "2", "--turns", "-inf")
    assert rc == 2 and "turns must lie in" in one_error_line(err)


# ----------------------------------------------------------------- 13.3 default model

def test_default_model_is_domains_and_paper_one_flag_away(capsys):
    # issue 11: domains is the default of curve and fit once it meets the accuracy bar
    # (docs/models.md, "domains: validation"); marko2007 was the default before
    rc, out, _ = run(capsys, "curve", "--force", "2", "--turns", "0:12:1", "--json")
    assert rc == 0 and json.loads(out)["parameters"]["model"] == "domains"
    assert "domains" in " ".join(subparsers()["fit"].format_help().split())
    rc, out, _ = run(capsys, "curve", "--force", "2", "--turns", "0:12:1", "--json",
                     "--model", "marko2007")
    assert rc == 0 and json.loads(out)["parameters"]["model"] == "marko2007"
    rc, out, _ = run(capsys, "curve", "--force", "2", "--turns", "0:20:1", "--json",
                     "--model", "purohit2008")
    d = json.loads(out)
    assert d["parameters"]["model"] == "purohit2008"
    assert d["parameters"]["closure"] == "free-energy"


# ----------------------------------------------------------------- 12.5 / 13.7 tables

@pytest.mark.parametrize("model", ["purohit2008", "marko2007", "moroz-nelson", "wlc"])
def test_every_model_writes_the_same_csv_and_json_columns(tmp_path, capsys, model):
    from plectoneme.cli.curve import COLUMNS

    c, r = tmp_path / "c.csv", tmp_path / "r.json"
    rc, _, _ = run(capsys, "curve", "--model", model, "--force", "1", "2", "--turns", "0:30:5",
                   "--csv", c, "--json-records", r)
    assert rc == 0
    with c.open() as fh:
        reader = csv.DictReader(fh)
        rows = list(reader)
    assert tuple(reader.fieldnames) == COLUMNS and len(rows) == 14
    records = json.loads(r.read_text())
    assert len(records) == 14 and all(tuple(x) == COLUMNS for x in records)
    assert all(x["model"] == model for x in records)
    rc, out, _ = run(capsys, "curve", "--model", model, "--force", "2", "--turns", "0:30:5",
                     "--json")
    curve = json.loads(out)["curves"][0]
    for k in ("plectoneme_length_nm", "helix_turns", "z3_minus_1"):
        assert len(curve[k]) == 7  # present for every model (null where absent)


def test_json_records_read_by_pandas(capsys):
    pd = pytest.importorskip("pandas")
    rc, out, _ = run(capsys, "curve", "--force", "1", "2", "--turns", "0:20:1",
                     "--json-records", "-")
    assert rc == 0
    df = pd.read_json(io.StringIO(out), orient="records")
    assert len(df) == 42 and {"force_pN", "turns", "extension_nm", "state"} <= set(df.columns)


def test_simulate_table_marks_unreliable_points():
    from plectoneme.cli.simulate import table

    base = {"force_pN": 2.0, "turns": 0.0, "extension_nm": 600.0, "extension_sem_nm": 1.0,
            "torque_pNnm": 0.0, "torque_sem_pNnm": 0.1, "writhe_turns": 0.0, "n_samples": 100}
    text = table([dict(base, equilibrated=True, errors_reliable=True),
                  dict(base, turns=1.0, equilibrated=True, errors_reliable=False)])
    lines = text.splitlines()
    assert "*" not in lines[1] and lines[2].endswith(" *errors-unreliable")
    assert lines[3].startswith("* 1 of 2 points unreliable")


def test_simulate_json_carries_the_reliability_flags(tmp_path, capsys):
    rc, out, _ = run(capsys, "simulate", "--force", "2", "--turns", "0", "--length", "30",
                     "--steps", "2000", "--out", tmp_path / "o", "--workers", "1", "--json",
                     "--no-progress")
    assert rc == 0
    p = json.loads(out)["points"][0]
    assert p["equilibrated"] in (True, False) and p["errors_reliable"] in (True, False)


# ----------------------------------------------------------------- 13.8 summaries, plots

def test_summary_beyond_the_grid_is_not_determined(capsys):
    rc, out, _ = run(capsys, "curve", "--model", "purohit2008", "--force", "1",
                     "--turns", "0:3:1")
    assert rc == 0
    assert "6.461" not in out and "214.2" not in out and "nan" not in out
    assert "buckling, jump, slope and plateau torque not determined" in out
    rc, out, _ = run(capsys, "curve", "--model", "purohit2008", "--force", "1",
                     "--turns", "0:3:1", "--json")
    c = json.loads(out)["curves"][0]
    assert c["buckling_turns"] is None and c["jump_nm"] is None
    assert "beyond the grid" in c["not_determined"]["buckling_turns"]


def test_slope_from_fewer_than_three_points_is_not_determined(capsys):
    rc, out, _ = run(capsys, "curve", "--model", "purohit2008", "--force", "2",
                     "--turns", "0:20:5")
    assert rc == 0 and "slope not determined (1 buckled point(s)" in out
    assert "buckling at 8.783 turns" in out


def test_hat_curve_plot_marks_where_the_model_ends_and_labels_turns(tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    from plectoneme import figures
    from plectoneme.models import get_model

    seen = {}
    real = figures._pyplot

    def spy():
        plt = real()
        orig = plt.close

        def close(fig):
            seen["fig"] = fig
            orig(fig)

        monkeypatch.setattr(plt, "close", close)
        return plt

    monkeypatch.setattr(figures, "_pyplot", spy)
    c = get_model("purohit2008").curve(1.0, np.linspace(0, 30, 61))
    figures.plot_hat_curves([c], tmp_path / "h.png")
    a1, a2 = seen["fig"].axes
    assert a2.get_xlabel() == "added turns ΔLk"
    labels = [t.get_text() for t in a1.get_legend().get_texts()]
    assert any("no solution" in s for s in labels)
    xs = [ln for ln in a1.get_lines() if ln.get_marker() == "x" and len(ln.get_xdata())]
    assert xs and math.isclose(float(xs[0].get_xdata()[-1]), 17.0)


def test_fit_plot_has_residual_panel_and_units(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from plectoneme import plots
    from plectoneme.fitting import fit_hat_curves, simulate_hat_data

    d = simulate_hat_data("marko2007", [2.0], np.linspace(0, 20, 21), {}, noise_nm=2.0, seed=1)
    r = fit_hat_curves(d, "marko2007", free=("bend_modulus",))
    saved = {}
    orig = Figure.savefig

    def spy(self, *a, **k):
        saved["fig"] = self
        return orig(self, *a, **k)

    Figure.savefig = spy
    try:
        plots.plot_fit(d, r, tmp_path / "f.png")
    finally:
        Figure.savefig = orig
    fig = saved["fig"]
    assert len(fig.axes) == 2
    assert fig.axes[1].get_ylabel() == "data − fit (nm)"
    assert fig.axes[1].get_xlabel() == "added turns ΔLk"
    assert "pN nm^2" in fig._suptitle.get_text()


def test_turns_axis_label_is_the_same_in_the_figures_source():
    import inspect

    from plectoneme import figures

    src = inspect.getsource(figures)
    assert "turns added" not in src and "imposed turns" not in src


def test_figure_1_titles_are_rounded(tmp_path):
    from matplotlib.figure import Figure

    from plectoneme.figures import figure_1

    titles = []
    orig = Figure.savefig

    def spy(self, *a, **k):
        titles.extend(ax.get_title() for ax in self.axes)
        return orig(self, *a, **k)

    Figure.savefig = spy
    try:
        figure_1(tmp_path)
    finally:
        Figure.savefig = orig
    for t in titles:
        for number in __import__("re").findall(r"\d+\.\d+", t):
            assert len(number.split(".")[1]) <= 3, t


# ----------------------------------------------------------------- 13.6 progress

class FakeTTY(io.StringIO):
    def isatty(self):
        return True


def test_progress_bar_only_on_a_terminal_and_not_with_no_progress(monkeypatch):
    assert isinstance(progress.bar(100, stream=io.StringIO()), progress._Off)
    assert isinstance(progress.bar(100, stream=FakeTTY(), enabled=False), progress._Off)
    assert isinstance(progress.bar(5, stream=FakeTTY()), progress._Off)  # too short to help
    tty = FakeTTY()
    with progress.bar(100, desc="job", stream=tty) as b:
        for _ in range(100):
            b.update()
    assert "job" in tty.getvalue() and "/100" in tty.getvalue()
    assert progress.enabled(True, FakeTTY()) and not progress.enabled(False, FakeTTY())


def test_curve_draws_one_bar_on_a_terminal(monkeypatch, capsys):
    tty = FakeTTY()
    monkeypatch.setattr(sys, "stderr", tty)
    assert main(["curve", "--model", "purohit2008", "--force", "1", "--turns", "0:25:0.1"]) == 0
    assert "curve purohit2008" in tty.getvalue() and "/251" in tty.getvalue()
    tty2 = FakeTTY()
    monkeypatch.setattr(sys, "stderr", tty2)
    assert main(["curve", "--model", "purohit2008", "--force", "1", "--turns", "0:25:0.1",
                 "--no-progress"]) == 0
    assert tty2.getvalue() == ""
    capsys.readouterr()


# ----------------------------------------------------------------- 13.1 numba

def test_simulate_says_when_numba_is_missing(monkeypatch, tmp_path, capsys):
    from plectoneme.cli import simulate

    monkeypatch.setattr(simulate, "have_numba", lambda: False)
    p = subparsers()["simulate"]
    assert "numba" not in p.description or simulate.have_numba  # built before the patch
    sub = build_parser()
    action = next(a for a in sub._actions if isinstance(a, argparse._SubParsersAction))
    assert "numba is not installed" in " ".join(action.choices["simulate"].description.split())
    rc, _, err = run(capsys, "simulate", "--force", "2", "--turns", "0", "--length", "30",
                     "--steps", "300", "--out", tmp_path / "o", "--workers", "1",
                     "--no-progress")
    assert rc == 0 and err.count("numba is not installed") == 1
    assert len(err.strip().splitlines()) == 1


# ----------------------------------------------------------------- 12.2 no solution

def test_no_solution_writes_no_shape_and_buckled_is_null(tmp_path, capsys):
    out = tmp_path / "s.csv"
    rc, _, err = run(capsys, "shape", "--force", "1", "--turns", "30", "--length", "1000",
                     "--out", out)
    assert rc == 2 and "no plectonemic state" in one_error_line(err) and not out.exists()
    rc, o, _ = run(capsys, "plectoneme", "--force", "1", "--turns", "30", "--length", "1000",
                   "--json")
    d = json.loads(o)
    assert rc == 0 and d["state"] == "no-solution" and d["buckled"] is None


# ----------------------------------------------------------------- 12.6 output paths

@pytest.mark.parametrize("argv", [
    ["curve", "--force", "1", "--turns", "0:4:1", "--plot", "{d}/out.txt"],
    ["curve", "--force", "1", "--turns", "0:4:1", "--csv", "{f}/x.csv"],
    ["curve", "--force", "1", "--turns", "0:4:1", "--csv", "{d}"],
    ["curve", "--force", "1", "--turns", "0:4:1", "--plot", "/proc/x/y.png"],
    ["shape", "--force", "2", "--turns", "12", "--out", "{f}/s.csv"],
    ["figure", "2", "--out", "{f}"],
    ["figures", "--out", "{f}/sub"],
    ["simulate", "--force", "2", "--turns", "0", "--length", "30", "--steps", "100",
     "--out", "{f}"],
    ["simulate", "--force", "2", "--turns", "0", "--length", "30", "--steps", "100",
     "--out", "{d}/o", "--plot", "{f}/p.png"],
    ["fit", "{f}", "--plot", "{f}/p.png"],
])
def test_output_paths_checked_before_any_work(tmp_path, capsys, monkeypatch, argv):
    afile = tmp_path / "afile"
    afile.write_text("x")
    called = []
    from plectoneme.models import base

    monkeypatch.setattr(base.Model, "curve", lambda *a, **k: called.append(1))
    argv = [a.format(d=tmp_path, f=afile) for a in argv]
    t0 = time.perf_counter()
    rc, _, err = run(capsys, *argv)
    assert rc == 2 and time.perf_counter() - t0 < 5
    one_error_line(err)
    assert not called
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]


def test_missing_parent_directories_are_created(tmp_path, capsys):
    png = tmp_path / "a" / "b" / "hat.png"
    rc, _out, _ = run(capsys, "curve", "--force", "1", "--turns", "0:4:1", "--plot", png)
    assert rc == 0 and png.read_bytes()[:4] == b"\x89PNG"
    assert [p.name for p in png.parent.iterdir()] == ["hat.png"]  # no temporary left


# ----------------------------------------------------------------- 12.7 bounds

@pytest.mark.parametrize("argv, needle", [
    (["simulate", "--force", "2", "--turns", "0", "--steps", "1e13", "--out", "{d}/o"],
     "steps must be an integer in [1, 1e+10]"),
    (["simulate", "--force", "2", "--turns", "0", "--length", "1e300", "--steps", "10",
      "--out", "{d}/o"], "length must lie in"),
    (["simulate", "--force", "2", "--turns", "0", "--length", "60000", "--steps", "1e6",
      "--out", "{d}/o"], "at most 10000 segments"),
    (["simulate", "--force", "2", "--turns", "0", "--length", "30", "--steps", "5e9",
      "--out", "{d}/o"], "samples per ladder"),
    (["buckled", "--force", "1", "--torque", "15", "--length", "200", "--centerline", "1e8"],
     "centerline must be an integer in [0, 100001]"),
    (["shape", "--force", "2", "--turns", "12", "--points", "1e9", "--out", "{d}/s.csv"],
     "points must be an integer in [11, 100001]"),
    (["curve", "--force", "2", "--turns", "0:100000:1"], "at most 10001 points"),
    (["curve", "--force", "1e300", "--turns", "1"], "force must lie in (0, 1000] pN"),
    (["buckled", "--force", "1e300", "--torque", "1", "--length", "200"], "force must lie in"),
    (["buckled", "--force", "1", "--torque", "1", "--length", "1e300"], "length must lie in"),
    (["curve", "--force", "0.1:1000:0.001", "--turns", "1"], "at most 100 points"),
])
def test_sizes_and_domain_bounded_up_front(tmp_path, capsys, argv, needle):
    t0 = time.perf_counter()
    rc, _, err = run(capsys, *[a.format(d=tmp_path) for a in argv])
    assert rc == 2 and time.perf_counter() - t0 < 5
    one_error_line(err, needle)
    assert list(tmp_path.iterdir()) == []


def test_bounds_are_stated_in_help():
    subs = subparsers()

    def helptext(cmd, opt):
        return next(a.help for a in subs[cmd]._actions if opt in a.option_strings)

    assert "at most 1e+10" in helptext("simulate", "--steps")
    assert "10000 segments" in helptext("simulate", "--segment-length")
    assert "100001" in helptext("shape", "--points")
    assert "100001" in helptext("buckled", "--centerline")
    assert "at most 10001 points" in helptext("curve", "--turns")
    assert "(0, 1000]" in helptext("curve", "--force")


# ----------------------------------------------------------------- 12.8 scheduler

def test_scheduler_bogus_and_unreachable_one_line(tmp_path, capsys):
    pytest.importorskip("dask.distributed")
    base = ["simulate", "--force", "2", "--turns", "0", "--length", "30", "--steps", "100",
            "--out", str(tmp_path / "o")]
    rc, _, err = run(capsys, *base, "--scheduler", "bogus")
    assert rc == 2 and "not a scheduler address" in one_error_line(err)
    t0 = time.perf_counter()
    rc, _, err = run(capsys, *base, "--scheduler", "tcp://127.0.0.1:1", "--connect-timeout", "1")
    assert rc == 2 and time.perf_counter() - t0 < 8
    one_error_line(err, "cannot connect within 1 s")
    assert not (tmp_path / "o").exists()
    p = subparsers()["simulate"]
    timeout = next(a for a in p._actions if "--connect-timeout" in a.option_strings)
    assert timeout.default <= 10


# ----------------------------------------------------------------- 12.18 contradictions

@pytest.mark.parametrize("argv, needle", [
    (["curve", "--force", "1", "--turns", "0", "--closure", "constant-torque"],
     "--closure applies to purohit2008 only, not domains"),  # the default model
    (["curve", "--force", "1", "--turns", "0", "--model", "wlc", "--helix-energy", "printed"],
     "--helix-energy applies to purohit2008 only, not wlc"),
    (["curve", "--force", "1", "--turns", "0", "--model", "moroz-nelson", "--buckling",
      "free-energy"], "--buckling applies to purohit2008 only, not moroz-nelson"),
    (["curve", "--force", "1", "--turns", "0", "--model", "wlc", "--end-loop-energy", "3"],
     "--end-loop-energy applies to marko2007 only, not wlc"),
    (["simulate", "--force", "1", "--turns", "0", "--steps", "1000", "--out", "{d}/o",
      "--scheduler", "tcp://127.0.0.1:1", "--workers", "2"],
     "--workers applies to local runs only"),
    (["simulate", "--force", "1", "--turns", "0", "--steps", "1000", "--out", "{d}/o",
      "--connect-timeout", "3"], "--connect-timeout applies to --scheduler only"),
])
def test_contradictory_flags_refused_the_same_way(tmp_path, capsys, argv, needle):
    rc, _, err = run(capsys, *[a.format(d=tmp_path) for a in argv])
    assert rc == 2
    one_error_line(err, needle)


# ----------------------------------------------------------------- 12.11 Ctrl-C

@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT")
def test_ctrl_c_in_simulate_says_how_to_resume(tmp_path):
    out = tmp_path / "o"
    proc = subprocess.Popen(
        [sys.executable, "-m", "plectoneme", "simulate", "--force", "2", "--turns", "0", "1",
         "--length", "300", "--steps", "1e8", "--out", str(out), "--workers", "1"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=package_env(),
        # default SIGINT in the child: a suite started as a background job (`cmd &` in a
        # non-interactive shell) has SIGINT ignored, and the child would inherit that
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))  # noqa: PLW1509
    deadline = time.time() + 60
    while not (out / "checkpoints").exists() and time.time() < deadline:
        time.sleep(0.1)
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("plectoneme: interrupted: 0 of 2 points")
    assert f"{out}/checkpoints/" in lines[0] and "run the same command again" in lines[0]


def test_h_format_error_folds_newlines():
    assert h.format_error("a\nb") == "plectoneme: error: a b"


# ----------------------------------------------------------------- 13.1 / 13.12 install, CI

ROOT = __import__("pathlib").Path(__file__).resolve().parents[1]


def test_readme_first_command_installs_numba_and_ci_runs_the_linters():
    import re
    import tomllib

    readme = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```bash\n(.*?)\n```", readme, re.DOTALL)
    assert blocks[0] == 'python -m pip install ".[simulation]" && plectoneme figures --out figures'
    assert blocks[1] == 'python -m pip install -e ".[test]" && python -m pytest'
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert any(d.startswith("numba") for d in meta["optional-dependencies"]["simulation"])
    assert any(d.startswith("tqdm") for d in meta["dependencies"])
    test_extra = " ".join(meta["optional-dependencies"]["test"])
    assert "ruff" in test_extra and "mypy" in test_extra
    ci = [ln for ln in (ROOT / ".ci/run").read_text().splitlines()
          if ln and not ln.startswith(("#", "set ", "cd "))]
    assert ci[0] == blocks[1]
    assert ci[1:3] == ["ruff check .", "mypy"]
    assert ci[3].endswith("mkdocs build --strict")
    from plectoneme.cli.helpers import DEFAULT_MODEL

    which = readme.split("### Which model")[1]
    assert which.startswith(f": `{DEFAULT_MODEL}` by default")  # the README names the default
    assert f"use `{DEFAULT_MODEL}` unless told otherwise" in which[:400]


def test_fit_with_a_slow_model_counts_curve_evaluations(tmp_path, monkeypatch, capsys):
    from plectoneme.fitting import simulate_hat_data, write_hat_data
    from plectoneme.models.base import REGISTRY

    before = REGISTRY["purohit2008"]
    d = simulate_hat_data("purohit2008", [2.0], np.linspace(0, 6, 7), {}, noise_nm=1.0, seed=2)
    write_hat_data(d, tmp_path / "d.csv")
    tty = FakeTTY()
    monkeypatch.setattr(sys, "stderr", tty)
    rc = main(["fit", str(tmp_path / "d.csv"), "--model", "purohit2008", "--free",
               "bend_modulus", "--json"])
    assert rc == 0 and json.loads(capsys.readouterr().out)["model"] == "purohit2008"
    assert "fit purohit2008" in tty.getvalue() and "curve" in tty.getvalue()
    assert REGISTRY["purohit2008"] is before  # the registry is restored


def test_fit_ci_and_emcee_are_wired(tmp_path, capsys):
    from plectoneme.fitting import simulate_hat_data, write_hat_data

    d = simulate_hat_data("marko2007", [1.0, 2.0], np.linspace(0, 20, 25),
                          {"bend_modulus": 190.0}, noise_nm=2.0, seed=3)
    write_hat_data(d, tmp_path / "d.csv")
    rc, out, _ = run(capsys, "fit", "--model", "marko2007", "--ci", tmp_path / "d.csv",
                     "--json")  # --ci leaves the file
    ci = json.loads(out)["confidence_intervals"]
    assert rc == 0 and [r["sigma"] for r in ci["bend_modulus"]] == [1.0, 2.0]
    rc, out, _ = run(capsys, "fit", "--model", "marko2007", tmp_path / "d.csv", "--ci", "3",
                     "--json")
    assert [r["sigma"] for r in json.loads(out)["confidence_intervals"]["twist_modulus"]] == [3.0]
    rc, _, err = run(capsys, "fit", tmp_path / "d.csv", "--emcee", "5")
    assert rc == 2 and "emcee must be an integer in [10, 1e+06]" in one_error_line(err)


def test_fit_ci_range_is_explicit(tmp_path, capsys):
    """--ci takes numbers of standard deviations in [0.1, 5]; 1e-300 was accepted (an
    interval of zero width) and values below 1 were computed as probabilities by lmfit."""
    from plectoneme.fitting import simulate_hat_data, write_hat_data

    d = simulate_hat_data("marko2007", [1.0, 2.0], np.linspace(0, 20, 25), {}, noise_nm=2.0,
                          seed=3)
    write_hat_data(d, tmp_path / "d.csv")
    for bad in ("1e-300", "0", "0.05", "5.5", "nan", "inf", "-1"):
        rc, out, err = run(capsys, "fit", tmp_path / "d.csv", "--ci", bad)
        line = one_error_line(err, "argument --ci", "[0.1, 5]", repr(bad))
        assert rc == 2 and out == "" and "not a probability" in line
    rc, out, _ = run(capsys, "fit", "--model", "marko2007", tmp_path / "d.csv", "--ci", "0.1",
                     "0.5", "5", "--json")
    ci = json.loads(out)["confidence_intervals"]["bend_modulus"]
    assert rc == 0 and [r["sigma"] for r in ci] == [0.1, 0.5, 5.0]
    assert all(r["lower"] is not None and r["upper"] is not None for r in ci[:2])
    assert "in [0.1, 5]" in " ".join(subparsers()["fit"].format_help().split())


def test_fit_passes_the_models_range_error_on(tmp_path, capsys):
    """A force the model refuses at the starting values: the model's own message, one
    line, exit 2 (it was a fit without success that said only 'no model solution')."""
    from plectoneme.fitting import HatData, simulate_hat_data, write_hat_data

    good = simulate_hat_data("marko2007", [2.0], np.linspace(0.0, 10.0, 11), {}, noise_nm=1.0)
    data = HatData.from_arrays(np.concatenate([good.force_pN, [0.01, 0.01]]),
                               np.concatenate([good.turns, [0.0, 1.0]]),
                               np.concatenate([good.extension_nm, [300.0, 300.0]]), 1.0)
    write_hat_data(data, tmp_path / "d.csv")
    for extra in ([], ["--json"]):
        rc, out, err = run(capsys, "fit", tmp_path / "d.csv", "--model", "marko2007", *extra)
        assert rc == 2 and out == ""
        one_error_line(err, "model marko2007 refuses", "F = 0.01 pN (data rows 12, 13)",
                       "force must be > 0.08", "pN for marko2007")
        rc, out, err = run(capsys, "fit", tmp_path / "d.csv", *extra)  # the default, domains
        assert rc == 2 and out == ""
        one_error_line(err, "model domains refuses", "F = 0.01 pN (data rows 12, 13)",
                       "force must be >= 0.209 pN for the domains model")
    rc, _, err = run(capsys, "fit", tmp_path / "d.csv", "--fix", "temperature=0", "--free",
                     "bend_modulus")
    assert rc == 2
    one_error_line(err, "temperature must be in [0.001, 1000] K, got 0.0 (at every force)")


def test_fit_text_and_json_report_the_same_reduced_chi_square(tmp_path, capsys):
    """One quantity, chi^2 / (N - k), N the residuals (rows, twice with --use-torque), k
    the free parameters; the help says so."""
    from plectoneme.fitting import simulate_hat_data, write_hat_data

    d = simulate_hat_data("marko2007", [1.0, 2.0], np.linspace(0, 20, 25), {}, noise_nm=2.0,
                          seed=3, torque_noise_pNnm=0.5)
    write_hat_data(d, tmp_path / "d.csv")
    argv = ["fit", tmp_path / "d.csv", "--model", "marko2007", "--use-torque", "--torque-err",
            "0.5", "--free", "bend_modulus,twist_modulus,turns_offset"]
    rc, text, _ = run(capsys, *argv)
    assert rc == 0
    stats = {k.strip(): v.strip() for k, _, v in
             (line.partition("=") for line in text.splitlines() if " = " in line)}
    rc, out, _ = run(capsys, *argv, "--json")
    j = json.loads(out)
    assert j["n_points"] == 2 * j["n_rows"] == 100 and j["n_free"] == 3
    assert j["reduced_chi2"] == pytest.approx(j["chi2"] / (j["n_points"] - j["n_free"]),
                                              rel=1e-12)
    assert int(stats["# data points"]) == j["n_points"]
    assert int(stats["# variables"]) == j["n_free"]
    assert float(stats["reduced chi-square"]) == pytest.approx(j["reduced_chi2"], rel=1e-5)
    assert float(stats["chi-square"]) == pytest.approx(j["chi2"], rel=1e-5)
    help_text = " ".join(subparsers()["fit"].format_help().split())
    assert "chi^2 / (N - k)" in help_text


def test_curve_csv_round_trips_into_fit(tmp_path, capsys):
    """curve --csv writes no-solution points empty; fit skips them with a note."""
    rc, _, _ = run(capsys, "curve", "--model", "purohit2008", "--force", "1", "--turns", "0:30:1",
                   "--csv", tmp_path / "c.csv")
    assert rc == 0
    rc, out, _ = run(capsys, "fit", tmp_path / "c.csv", "--json", "--no-progress")
    d = json.loads(out)
    assert rc in (0, 1) and d["n_points"] == 18
    assert any("skipped" in w for w in d["warnings"])


def test_figures_draws_one_bar_on_a_terminal(tmp_path, monkeypatch, capsys):
    from pathlib import Path

    from plectoneme import figures

    def fake(number, out_dir):
        return figures.FigureResult(0, Path(out_dir) / f"figure{number}.png",
                                    Path(out_dir) / f"figure{number}.csv", [])

    monkeypatch.setattr(figures, "make_figure", fake)
    tty = FakeTTY()
    monkeypatch.setattr(sys, "stderr", tty)
    assert main(["figures", "--out", str(tmp_path / "f")]) == 0
    n = len(figures.FIGURES) + len(figures.EXTRA_FIGURES)
    assert "figures" in tty.getvalue() and f"/{n}" in tty.getvalue()
    tty2 = FakeTTY()
    monkeypatch.setattr(sys, "stderr", tty2)
    assert main(["figures", "--out", str(tmp_path / "f"), "--no-progress"]) == 0
    assert tty2.getvalue() == ""
    capsys.readouterr()


def test_trap_consistency_warning_is_one_line_not_a_python_warning(capsys):
    """purohit2008 in a trap: the model's torque is not dG/dn (issue 13, item 9); the CLI
    says so in one 'plectoneme: warning:' line, not as a raw Python warning."""
    from plectoneme.cli import main

    assert main(["curve", "--model", "purohit2008", "--trap-stiffness", "100", "--force", "2",
                 "--turns", "0:5:1"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("plectoneme: warning:")
    assert "torque" in err[0] and "Warning:" not in err[0]


# ----------------------------------------------------------------- no abbreviated options

def test_every_parser_refuses_abbreviated_long_options():
    """allow_abbrev=False everywhere: '--forc 2' was read as '--force 2', so adding an
    option could silently change what a script's abbreviation meant."""
    from plectoneme.fit_cli import add_fit_parser
    from plectoneme.simulation.cli import add_simulate_parser

    assert build_parser().allow_abbrev is False
    assert all(p.allow_abbrev is False for p in subparsers().values())
    plain = argparse.ArgumentParser()  # the shims add their subcommand to any parser
    sub = plain.add_subparsers()
    assert add_simulate_parser(sub).allow_abbrev is False
    assert add_fit_parser(sub).allow_abbrev is False


@pytest.mark.parametrize("argv,bad,full", [
    (["buckled", "--forc", "1", "--torque", "15", "--length", "200"], "--forc", "--force"),
    (["buckled", "--force", "1", "--torq", "15", "--length", "200", "--js"], "--torq",
     "--torque"),
    (["curve", "--force", "1", "--turns", "0:2:1", "--mod", "wlc"], "--mod", "--model"),
    (["curve", "--force", "1", "--turns", "0:2:1", "--bend=200"], "--bend", "--bend-modulus"),
    (["--vers"], "--vers", "--version"),
])
def test_an_abbreviation_is_refused_with_the_full_name(capsys, argv, bad, full):
    rc, out, err = run(capsys, *argv)
    assert rc == 2 and out == ""
    one_error_line(err, f"unrecognized arguments: {bad}", f"did you mean {full}",
                   "written in full")


# ----------------------------------------------------------------- issue 11 outputs

def test_curve_writes_the_ensemble_statistics_and_the_transition_summary(tmp_path, capsys):
    """Issue 11, "Outputs": P(buckled), the mean number of domains and the extension's
    standard deviation per point, the free energy, and the six transition quantities by
    the code that summarises the simulation, in curve's CSV and JSON."""
    from plectoneme.cli.curve import COLUMNS, STATISTICS
    from plectoneme.curves import TRANSITION_QUANTITIES
    from plectoneme.models import get_model

    assert COLUMNS[:11] == ("force_pN", "turns", "extension_nm", "torque_pNnm", "state",
                            "plectoneme_length_nm", "helix_turns", "z3_minus_1",
                            "molecule_turns", "buckled", "model")  # the old order kept
    assert COLUMNS[11:] == tuple(STATISTICS)
    c = tmp_path / "c.csv"
    rc, out, _ = run(capsys, "curve", "--model", "domains", "--force", "2", "--turns",
                     "0:14:0.25", "--csv", c)
    assert rc == 0 and "over buckling + 1 to + 6 turns" in out
    with c.open() as fh:
        rows = list(csv.DictReader(fh))
    f = {k: np.array([float(r[k]) for r in rows]) for k in
         ("turns", "extension_nm", "torque_pNnm", "free_energy_pNnm", "p_buckled",
          "mean_domains", "extension_std_nm")}
    p = f["p_buckled"]
    assert p[0] == 0.0 and p[-1] > 0.99 and np.all(np.diff(p) > -1e-9)
    assert np.all(f["extension_std_nm"] > 0) and np.all(f["mean_domains"] >= 0)
    # the mixture of the two states is the mean extension
    mixed = [(i, float(r["extension_buckled_nm"]), float(r["extension_unbuckled_nm"]))
             for i, r in enumerate(rows) if 0.05 < p[i] < 0.95]
    assert mixed
    for i, eb, eu in mixed:
        assert eu > eb
        assert p[i] * eb + (1 - p[i]) * eu == pytest.approx(f["extension_nm"][i], rel=1e-9)
    # dG/dturns = 2 pi torque (central differences, 0.25-turn grid)
    dG = (f["free_energy_pNnm"][2:] - f["free_energy_pNnm"][:-2]) / 0.5
    assert dG == pytest.approx(2 * np.pi * f["torque_pNnm"][1:-1], rel=0.01, abs=0.2)
    rc, out, _ = run(capsys, "curve", "--model", "domains", "--force", "2", "--turns",
                     "0:14:0.25", "--json")
    j = json.loads(out)["curves"][0]
    direct = get_model("domains").curve(2.0, np.arange(57) * 0.25, {}).transition()
    assert set(j["transition"]) == set(TRANSITION_QUANTITIES)
    for q in TRANSITION_QUANTITIES:
        assert j["transition"][q] == pytest.approx(direct[q], rel=1e-12)
    assert j["buckling_turns"] == pytest.approx(direct["buckling_turns"], rel=1e-12)
    assert len(j["p_buckled"]) == 57
    # a model without the ensemble: empty statistics, a free energy, the same columns
    rc, out, _ = run(capsys, "curve", "--model", "marko2007", "--force", "2", "--turns",
                     "0:14:1", "--csv", "-")
    rows = list(csv.DictReader(io.StringIO(out)))
    assert tuple(rows[0]) == COLUMNS
    assert all(r["p_buckled"] == "" and r["free_energy_pNnm"] != "" for r in rows)
    # a grid that ends inside the window says so
    rc, out, _ = run(capsys, "curve", "--model", "domains", "--force", "2", "--turns",
                     "0:11:0.25")
    assert rc == 0 and "the window ends at" in out


def test_one_default_model_for_the_command_line_and_the_library():
    import inspect

    from plectoneme.cli.helpers import DEFAULT_MODEL as cli_default
    from plectoneme.fitting import fit_hat_curves
    from plectoneme.models import DEFAULT_MODEL, MODEL_NAMES

    assert DEFAULT_MODEL == cli_default == "domains" and DEFAULT_MODEL in MODEL_NAMES
    assert inspect.signature(fit_hat_curves).parameters["model"].default == DEFAULT_MODEL
