"""A guard on the whole command line: generated bad input never gives a traceback.

For every subcommand, hypothesis draws bad numbers (non-finite, garbage, out of the
stated range, non-integers for counts), bad grids, bad output paths and contradictory
flags, puts one into an otherwise valid command line and runs the real command line
(``plectoneme.cli.main(argv)`` in-process; a few through a subprocess).  Each must give
exit status 2, at most 2 lines on stderr, no "Traceback", nothing on stdout and no file
(not even a half-written one) in the output directory.
"""

from __future__ import annotations

import contextlib
import io
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from plectoneme.cli import main

SETTINGS = settings(max_examples=60, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.function_scoped_fixture,
                                           HealthCheck.too_slow])

GARBAGE = st.sampled_from(["nan", "NaN", "inf", "-inf", "abc", "", "1e400", "-1e400", "1.5.2",
                           "0x10", "--", "1e", "+-1", "∞"])

#: option -> (lower, upper, lower bound open, integer)
NUMBERS: dict[str, tuple[float, float, bool, bool]] = {
    "--force": (0.0, 1000.0, True, False),
    "--length": (1.0, 1e6, False, False),
    "--bend-modulus": (1.0, 1e4, False, False),
    "--twist-modulus": (1.0, 1e4, False, False),
    "--temperature": (0.0, 1000.0, False, False),
    "--torque": (-1e6, 1e6, False, False),
    "--turns": (-1e5, 1e5, False, False),
    "--points": (11, 100001, False, True),
    "--centerline": (0, 100001, False, True),
    "--branch": (1, 10000, False, True),
    "--steps": (1, 1e10, False, True),
    "--equilibrate": (0, 1e10, False, True),
    "--seed": (0, 9.3e18, False, True),
    "--workers": (1, 1024, False, True),
    "--snapshots": (0, 10000, False, True),
    "--diameter": (0.0, 100.0, False, False),
    "--segment-length": (0.1, 100.0, False, False),
    "--trap-stiffness": (1e-9, 1e6, False, False),
    "--plectoneme-twist-persistence": (0.1, 1e3, False, False),
    "--end-loop-energy": (0.0, 1e4, False, False),
    "--connect-timeout": (0.1, 600.0, False, False),
    "--torque-err": (0.0, 1e6, True, False),
    "--turns-offset": (-50.0, 50.0, False, False),
    "--ci": (0.0, 5.0, True, False),
    "--emcee": (10, 1e6, False, True),
    "--chains": (1, 1000, False, True),
}

#: subcommand -> (valid command line, numeric options it takes); {d} the output directory,
#: {data} a valid data file outside it
COMMANDS: dict[str, tuple[list[str], list[str]]] = {
    "buckled": (["buckled", "--force", "1", "--torque", "15", "--length", "200"],
                ["--force", "--torque", "--length", "--bend-modulus", "--twist-modulus",
                 "--branch", "--centerline"]),
    "plectoneme": (["plectoneme", "--force", "2", "--turns", "12", "--length", "750"],
                   ["--force", "--turns", "--length", "--bend-modulus", "--twist-modulus"]),
    "shape": (["shape", "--force", "2", "--turns", "12", "--out", "{d}/s.csv"],
              ["--force", "--turns", "--length", "--bend-modulus", "--points"]),
    "curve": (["curve", "--force", "2", "--turns", "0:4:1", "--csv", "{d}/c.csv"],
              ["--force", "--turns", "--length", "--bend-modulus", "--twist-modulus",
               "--temperature", "--trap-stiffness", "--plectoneme-twist-persistence",
               "--end-loop-energy"]),
    "fit": (["fit", "{data}", "--plot", "{d}/f.png", "--no-progress"],
            ["--length", "--bend-modulus", "--temperature", "--plectoneme-twist-persistence",
             "--turns-offset", "--torque-err", "--ci", "--emcee"]),
    "simulate": (["simulate", "--force", "2", "--turns", "0", "--length", "30", "--steps",
                  "100", "--out", "{d}/o", "--workers", "1", "--no-progress"],
                 ["--force", "--turns", "--length", "--bend-modulus", "--temperature",
                  "--steps", "--equilibrate", "--seed", "--workers", "--snapshots",
                  "--diameter", "--segment-length", "--connect-timeout", "--chains"]),
}


def bad_number(option: str) -> st.SearchStrategy[str]:
    lo, hi, lo_open, integer = NUMBERS[option]
    below = st.floats(max_value=lo, exclude_max=not lo_open, allow_nan=False)
    above = st.floats(min_value=hi, exclude_min=True, allow_nan=False)
    out = [GARBAGE, below.map(repr), above.map(repr)]
    if integer:
        out.append(st.floats(min_value=max(lo, -1e6), max_value=min(hi, 1e6))
                   .filter(lambda x: x != int(x)).map(repr))
    return st.one_of(*out)


BAD_GRIDS = st.one_of(
    st.sampled_from(["0:1", "a:b:c", "5:0:1", "0:5:0", "0:5:-1", "1:2:3:4", ":", "::",
                     "nan:1:1", "0:inf:1", "0:1e9:1e-3", "0:1e6:0.5", "1,x", "1e400",
                     "0:200000:1", "-1e6:0:1"]),
    st.text(alphabet="0123456789:,.e-x ", min_size=1, max_size=12).filter(
        lambda s: not _valid_grid(s)),
)


def _valid_grid(s: str) -> bool:
    from plectoneme.cli.helpers import MAX_FORCES, TURNS, parse_grid
    from plectoneme.errors import ParameterError

    if s.startswith("-") and not s[1:2].isdigit() and s[1:2] != ".":
        return False  # argparse reads it as an option: still a bad input
    try:
        parse_grid(TURNS, s, MAX_FORCES)
        return True
    except (ParameterError, ValueError, OverflowError):
        return False


def package_env() -> dict[str, str]:
    """The environment of a child process that imports this very plectoneme."""
    import os

    import plectoneme

    src = str(Path(plectoneme.__file__).resolve().parents[1])
    return dict(os.environ, PYTHONPATH=os.pathsep.join([src, os.environ.get("PYTHONPATH", "")]))


def _run(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(argv)
    return rc, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def data_file(tmp_path_factory):
    from plectoneme.fitting import simulate_hat_data, write_hat_data

    path = tmp_path_factory.mktemp("data") / "hat.csv"
    write_hat_data(simulate_hat_data("marko2007", [1.0, 2.0], np.linspace(0, 20, 21), {},
                                     noise_nm=2.0, seed=1), path)
    return path


def check_refused(argv: list[str], outdir: Path) -> None:
    rc, out, err = _run(argv)
    lines = err.strip().splitlines()
    assert rc == 2, (argv, rc, err)
    assert "Traceback" not in err, (argv, err)
    assert 1 <= len(lines) <= 2, (argv, err)
    assert lines[-1].startswith("plectoneme: error: "), (argv, err)
    assert out == "", (argv, out)
    left = sorted(str(p.relative_to(outdir)) for p in outdir.rglob("*"))
    assert left == [], (argv, left)


def with_value(base: list[str], option: str, value: str) -> list[str]:
    argv = list(base)
    if option in argv:
        i = argv.index(option)
        argv[i + 1] = value
        return argv
    return [*argv, option, value]


def fill(argv: list[str], d: Path, data: Path) -> list[str]:
    return [a.format(d=d, data=data) for a in argv]


@contextlib.contextmanager
def outdir():
    d = Path(tempfile.mkdtemp(prefix="guard-"))
    try:
        yield d
    finally:
        shutil.rmtree(d, ignore_errors=True)


@st.composite
def bad_number_case(draw):
    name = draw(st.sampled_from(sorted(COMMANDS)))
    base, options = COMMANDS[name]
    option = draw(st.sampled_from(options))
    return base, option, draw(bad_number(option))


@SETTINGS
@given(case=bad_number_case())
def test_bad_numbers_are_refused_in_one_line(case, data_file):
    base, option, value = case
    with outdir() as d:
        check_refused(with_value(fill(base, d, data_file), option, value), d)


@SETTINGS
@given(cmd=st.sampled_from(["curve", "simulate"]), option=st.sampled_from(["--force", "--turns"]),
       grid=BAD_GRIDS)
def test_bad_grids_are_refused_in_one_line(cmd, option, grid, data_file):
    base, _ = COMMANDS[cmd]
    with outdir() as d:
        check_refused(with_value(fill(base, d, data_file), option, grid), d)


#: (subcommand, option, bad path template): {f} an existing file, {d} the output directory
BAD_PATHS = [
    ("shape", "--out", "{f}/s.csv"), ("shape", "--out", "{d}/s.txt"), ("shape", "--out", "{d}"),
    ("shape", "--out", ""), ("shape", "--out", "{d}/x/"),
    ("curve", "--csv", "{f}/c.csv"), ("curve", "--csv", "{d}"), ("curve", "--plot", "{d}/c.txt"),
    ("curve", "--plot", "{f}/c.png"), ("curve", "--json-records", "{f}/r.json"),
    ("curve", "--plot", ""),
    ("fit", "--plot", "{d}/f.jpg"), ("fit", "--plot", "{f}/f.png"),
    ("simulate", "--out", "{f}"), ("simulate", "--out", "{f}/o"),
    ("simulate", "--plot", "{d}/p.txt"), ("simulate", "--csv", "{f}/x.csv"),
    ("figure", "--out", "{f}"), ("figures", "--out", "{f}/sub"),
]


@SETTINGS
@given(case=st.sampled_from(BAD_PATHS))
def test_bad_output_paths_are_refused_before_any_work(case, data_file):
    cmd, option, template = case
    bases = dict(COMMANDS, figure=(["figure", "2", "--out", "{d}/figs"], []),
                 figures=(["figures", "--out", "{d}/figs"], []))
    with outdir() as d:
        f = d.parent / f"{d.name}.file"
        f.write_text("not a directory")
        try:
            argv = with_value(fill(bases[cmd][0], d, data_file), option,
                              template.format(d=d, f=f))
            check_refused(argv, d)
        finally:
            f.unlink()


CONTRADICTIONS = [
    ["curve", "--force", "1", "--turns", "0", "--closure", "constant-torque"],
    ["curve", "--force", "1", "--turns", "0", "--model", "wlc", "--helix-energy", "printed"],
    ["curve", "--force", "1", "--turns", "0", "--model", "marko2007", "--fluctuation",
     "moroz-nelson"],
    ["curve", "--force", "1", "--turns", "0", "--model", "moroz-nelson", "--end-correction",
     "fluctuating"],
    ["curve", "--force", "1", "--turns", "0", "--model", "wlc", "--end-loop-energy", "1"],
    ["curve", "--force", "1", "--turns", "0", "--model", "marko2007", "--form", "1"],
    ["curve", "--force", "1", "--turns", "0", "--json", "--csv", "-"],
    ["curve", "--force", "1", "--turns", "0", "--csv", "-", "--json-records", "-"],
    ["fit", "{data}", "--closure", "free-energy"],
    ["fit", "{data}", "--torque-err", "1"],
    ["fit", "{data}", "--fix", "length=700", "--length", "700"],
    ["fit", "{data}", "--fix", "length"],
    ["fit", "{data}", "--free", "spring"],
    ["fit", "{d}/missing.csv"],
    ["simulate", "--force", "1", "--turns", "0", "--steps", "1000", "--out", "{d}/o",
     "--scheduler", "tcp://127.0.0.1:1", "--workers", "2"],
    ["simulate", "--force", "1", "--turns", "0", "--steps", "1000", "--out", "{d}/o",
     "--connect-timeout", "5"],
    ["simulate", "--force", "1", "2", "--turns", "0", "--steps", "1000", "--out", "{d}/o",
     "--plot", "{d}/p.png"],
    ["simulate", "--force", "1", "--turns", "0", "--steps", "1000", "--out", "{d}/o",
     "--json", "--csv", "-"],
    ["simulate", "--force", "1", "--turns", "0", "--length", "100", "--segment-length", "3",
     "--steps", "1000", "--out", "{d}/o"],
    ["simulate", "--force", "1", "--turns", "0", "--steps", "10", "--out", "{d}/o"],
    ["simulate", "--force", "1", "--turns", "0", "--steps", "1000", "--out", "{d}/o",
     "--temperature", "0"],
    ["figure", "42", "--out", "{d}/f"],
    ["buckled", "--force", "1", "--torque", "99", "--length", "200"],
    ["curve", "--force", "1"],
    ["curve", "--turns", "1"],
    ["curve", "--force", "1", "--turns", "0", "--model", "magic"],
    ["curve", "--force", "1", "--turns", "0", "--no-such-flag"],
    ["nonsense"],
]


@SETTINGS
@given(argv=st.sampled_from(CONTRADICTIONS))
def test_contradictory_or_incomplete_command_lines_are_refused(argv, data_file):
    with outdir() as d:
        check_refused(fill(argv, d, data_file), d)


@settings(max_examples=25, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=st.one_of(
    st.sampled_from(["", "force_pN,turns\n", "force_pN,turns,extension_nm\n",
                     "force_pN,turns,extension_nm\n1,0,600\n1,x,600\n",
                     "force_pN,turns,extension_nm\n-1,0,600\n1,1,600\n",
                     "force_pN,turns,extension_nm\n1,0,nan\n1,1,600\n",
                     "a,b,c\n1,2,3\n", "\x00\x01\x02", "force_pN;turns;extension_nm\n1;0;600\n"]),
    st.text(max_size=60)))
def test_malformed_data_files_are_refused(text, tmp_path_factory):
    path = tmp_path_factory.mktemp("bad") / "d.csv"
    path.write_text(text)
    with outdir() as d:
        rc, _out, err = _run(["fit", str(path), "--plot", str(d / "f.png"), "--no-progress"])
        if rc == 0 or rc == 1:  # a text that happens to be a valid data set: fine
            return
        lines = err.strip().splitlines()
        assert rc == 2 and "Traceback" not in err and 1 <= len(lines) <= 2, (text, rc, err)
        assert not any(d.iterdir())


@pytest.mark.parametrize("argv", [
    ["curve", "--force", "nan", "--turns", "1"],
    ["simulate", "--force", "2", "--turns", "0", "--steps", "1e13", "--out", "o"],
    ["fit", "does-not-exist.csv"],
    ["shape", "--force", "1", "--turns", "30", "--length", "1000", "--out", "s.csv"],
])
def test_real_processes_give_one_line_and_status_2(tmp_path, argv):
    r = subprocess.run([sys.executable, "-m", "plectoneme", *argv], capture_output=True,
                       text=True, cwd=tmp_path, timeout=120, check=False, env=package_env())
    assert r.returncode == 2 and r.stdout == "" and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    assert r.stderr.startswith("plectoneme: error: ")
    assert list(tmp_path.iterdir()) == []


def test_buckled_centerline_of_one_point_is_refused_by_the_option_name(capsys):
    # before, --centerline 1 passed argparse and failed inside as "n_points must be ..."
    from plectoneme.cli import main
    code = main(["buckled", "--force", "1", "--torque", "15", "--length", "200",
                 "--centerline", "1"])
    assert code == 2
    assert "argument --centerline: centerline must be 0 (none) or an integer in [2" in \
        capsys.readouterr().err
