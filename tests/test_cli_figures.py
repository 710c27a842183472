"""Command-line contracts and the figures' numbers."""

import csv
import json
import math
import subprocess
import sys

import pytest

from plectoneme.cli import main
from plectoneme.figures import figure_2, figure_3

KEYS = {"z1", "z3", "k2", "zeta", "extension_nm", "torque_pNnm", "force_pN", "length_nm", "reading"}


def run(capsys, *argv):
    rc = main(list(argv))
    out = capsys.readouterr()
    return rc, out.out, out.err


@pytest.mark.parametrize("reading", ["exact", "paper"])
def test_buckled_json_contract(capsys, reading):
    rc, out, _ = run(capsys, "buckled", "--force", "1", "--torque", "15", "--length", "200",
                     "--reading", reading, "--json")
    assert rc == 0
    d = json.loads(out)
    assert KEYS <= set(d)
    assert d["reading"] == reading and d["force_pN"] == 1.0 and d["length_nm"] == 200.0
    assert 0.7 < d["zeta"] < 1 and d["extension_nm"] == pytest.approx(200 * d["zeta"])


def test_buckled_centerline(capsys):
    _rc, out, _ = run(capsys, "buckled", "--force", "1", "--torque", "15", "--length", "200",
                     "--centerline", "11", "--json")
    rows = json.loads(out)["centerline"]["rows"]
    assert len(rows) == 11 and rows[0][0] == -100.0
    assert rows[-1][3] - rows[0][3] == pytest.approx(json.loads(out)["extension_nm"], rel=1e-10)


@pytest.mark.parametrize("argv,name", [
    (["--force", "0", "--torque", "1", "--length", "200"], "force"),
    (["--force", "abc", "--torque", "1", "--length", "200"], "--force"),
    (["--force", "nan", "--torque", "1", "--length", "200"], "--force"),
    (["--force", "1", "--torque", "1", "--length", "-1"], "length"),
    (["--force", "1", "--torque", "99", "--length", "200"], "torque must lie in"),
    (["--force", "1", "--torque", "1", "--length", "200", "--bend-modulus", "0"], "bend_modulus"),
])
def test_buckled_bad_input_one_line(argv, name):
    r = subprocess.run([sys.executable, "-m", "plectoneme.cli", "buckled", *argv, "--json"],
                       capture_output=True, text=True, check=False)
    assert r.returncode != 0
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0] and r.stdout == ""


def test_figure_2_numbers(tmp_path):
    res = figure_2(tmp_path, n_points=60)
    assert res.png.stat().st_size > 10000
    with res.csv.open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 3 * 2 * 60
    for F in (0.5, 1.0, 2.0):
        lam = math.sqrt(205 / F)
        for reading in ("exact", "paper"):
            sel = [r for r in rows if float(r["force_pN"]) == F and r["reading"] == reading]
            z = [float(r["zeta"]) for r in sel]
            assert z[0] == min(z) and z[-1] == pytest.approx(1.0, abs=1e-6)
            # at M3 = 0: the planar loop, 1 - zeta close to 4 lambda / L (finite-L corrections)
            assert 1 - z[0] == pytest.approx(4 * lam / 200, rel=0.02)
            top = float(sel[-1]["scaled_torque"])
            if reading == "paper":
                assert top == pytest.approx(1.0, abs=1e-6)
            else:
                assert top == pytest.approx(math.sqrt(1 + (math.pi * lam / 200) ** 2), rel=1e-6)


def test_figure_3_numbers(tmp_path):
    res = figure_3(tmp_path, n_points=40)
    paper = [r for r in res.rows if r["reading"] == "paper"]
    for L in (200.0, 500.0, 1000.0):
        z = [r["z3_minus_1"] for r in paper if r["length_nm"] == L]
        assert max(z) < 1e-4 and z[0] == max(z)
    first = {L: next(r["z3_minus_1"] for r in paper if r["length_nm"] == L)
             for L in (200.0, 500.0, 1000.0)}
    assert first[200.0] > first[500.0] > first[1000.0]


def test_figure_command(tmp_path, capsys):
    rc, _out, _ = run(capsys, "figure", "2", "--out", str(tmp_path))
    assert rc == 0 and (tmp_path / "figure2.png").exists() and (tmp_path / "figure2.csv").exists()
    rc, _, err = run(capsys, "figure", "42", "--out", str(tmp_path))
    assert rc == 2 and "figure number" in err


def test_figure_csv_writes_missing_values_as_empty_fields(tmp_path):
    """As every CSV of the package (docs/data-format.md, "Missing values"): a value that is
    not available is an empty field; the figure CSVs wrote the text 'nan'."""
    import io

    from plectoneme.data import load_hat_data
    from plectoneme.figures import figure_5

    res = figure_5(tmp_path, n_turns=41)
    text = res.csv.read_text()
    assert "nan" not in text.lower() and "inf" not in text.lower()
    rows = list(csv.DictReader(io.StringIO(text)))
    missing = [r for r in rows if r["state"] == "no-solution"]
    assert missing and all(r["extension_nm"] == r["torque_pNnm"] == r["helix_turns"] == ""
                           for r in missing)
    assert all(math.isnan(r["extension_nm"]) for r in res.rows if r["state"] == "no-solution")
    # the data loader reads empty fields as absent: the no-solution rows are skipped
    data = load_hat_data(res.csv)
    assert data.n_points == len(rows) - len(missing)
