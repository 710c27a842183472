"""Fitting hat curves: recovery of known parameters, statistics, data checks, CLI piece."""

from __future__ import annotations

import argparse
import json
import math

import numpy as np
import pytest

from plectoneme.errors import DataError, NoSolutionError, ParameterError, PlectonemeError
from plectoneme.fit_cli import add_fit_parser, run_fit
from plectoneme.fitting import (
    FitResult,
    HatData,
    fit_hat_curves,
    load_hat_data,
    plot_fit,
    simulate_hat_data,
    write_hat_data,
)

TRUE = {"bend_modulus": 180.0, "twist_modulus": 400.0}
FORCES = (0.5, 1.0, 2.0)
# per model: turns grid (moroz-nelson: pre-buckling only) and fit options
CASES = {
    "marko2007": (np.linspace(-8.0, 10.0, 60), {}),
    "wlc": (np.linspace(-10.0, 10.0, 60), {"use_torque": True, "torque_err": 0.5}),
    "moroz-nelson": (np.linspace(-6.0, 6.0, 60), {}),
    "purohit2008": (np.linspace(-5.0, 12.0, 60), {}),
}


def simulate(model: str, noise: float = 2.0, seed: int = 1, with_errors: bool = True,
             params: dict | None = None, turns=None) -> HatData:
    t, opts = CASES[model]
    return simulate_hat_data(model, FORCES, t if turns is None else turns,
                             params or TRUE, noise_nm=noise, seed=seed,
                             torque_noise_pNnm=opts.get("torque_err"), with_errors=with_errors)


def chi2_band(dof: int) -> float:
    """4 standard deviations of the reduced chi-square of dof degrees of freedom."""
    return 4.0 * math.sqrt(2.0 / dof)


# --------------------------------------------------------------------------------------
# recovery of known parameters
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("model", list(CASES))
def test_recovers_known_parameters(model):
    data = simulate(model)
    res = fit_hat_curves(data, model, free=("bend_modulus", "twist_modulus"), **CASES[model][1])
    assert res.success, res.message
    assert res.n_penalized == 0 and res.errorbars
    assert res.n_points == data.n_points * (2 if CASES[model][1] else 1)
    for name, true in TRUE.items():
        assert res.values[name] != pytest.approx(205.0 if name == "bend_modulus" else 431.0)
        assert abs(res.values[name] - true) < 3.0 * res.stderr[name], (name, res.values,
                                                                       res.stderr)
        assert 0 < res.stderr[name] < 0.05 * true
    # the true errors are given: reduced chi-square near 1, covariance not rescaled
    assert not res.scale_covar
    assert abs(res.reduced_chi2 - 1.0) < chi2_band(res.dof)


def test_recovers_offsets_and_four_parameters():
    params = {**TRUE, "turns_offset": 0.7, "extension_offset": -35.0}
    data = simulate("marko2007", noise=1.5, seed=7, params=params)
    res = fit_hat_curves(data, "marko2007",
                         free="bend_modulus,twist_modulus,turns_offset,extension_offset")
    assert res.success, res.message
    for name, true in params.items():
        assert abs(res.values[name] - true) < 3.0 * res.stderr[name], name
    assert res.units["turns_offset"] == "turns" and res.units["extension_offset"] == "nm"
    assert res.covariance.shape == (4, 4)
    np.testing.assert_allclose(res.covariance, res.covariance.T, rtol=1e-12, atol=0)
    assert np.all(np.linalg.eigvalsh(res.covariance) > 0)


def test_fixed_and_initial_values_are_used():
    data = simulate("marko2007", params={**TRUE, "length": 900.0})
    res = fit_hat_curves(data, "marko2007", fixed={"length": 900.0},
                         initial={"bend_modulus": 150.0, "twist_modulus": 500.0})
    assert res.initial == {"bend_modulus": 150.0, "twist_modulus": 500.0}
    assert res.fixed["length"] == 900.0 and "bend_modulus" not in res.fixed
    assert abs(res.values["bend_modulus"] - 180.0) < 3 * res.stderr["bend_modulus"]
    # the wrong length gives a much worse fit
    bad = fit_hat_curves(data, "marko2007")
    assert bad.reduced_chi2 > 10 * res.reduced_chi2


def test_unknown_errors_scale_the_covariance():
    """Without an error column: 1 nm weights, cov scaled by the reduced chi-square.

    Same data with the true error column: cov not scaled.  Then
    stderr_unit = stderr_stated * sqrt(redchi_stated) exactly (lmfit / curve_fit semantics).
    """
    noise = 2.0
    with_err = simulate("marko2007", noise=noise, seed=3)
    without = simulate("marko2007", noise=noise, seed=3, with_errors=False)
    a = fit_hat_curves(with_err, "marko2007")
    b = fit_hat_curves(without, "marko2007")
    assert not a.scale_covar and b.scale_covar and not b.errors_known
    assert b.reduced_chi2 == pytest.approx(noise**2 * a.reduced_chi2, rel=1e-4)
    assert abs(math.sqrt(b.reduced_chi2) - noise) < 0.3  # estimates the noise (nm)
    for name in TRUE:
        assert b.values[name] == pytest.approx(a.values[name], rel=1e-5)
        assert b.stderr[name] == pytest.approx(a.stderr[name] * math.sqrt(a.reduced_chi2),
                                               rel=2e-3)
    # forcing the choice either way
    c = fit_hat_curves(with_err, "marko2007", scale_covar=True)
    assert c.stderr["bend_modulus"] == pytest.approx(
        a.stderr["bend_modulus"] * math.sqrt(a.reduced_chi2), rel=1e-6)
    d = fit_hat_curves(without, "marko2007", scale_covar=False)
    assert d.stderr["bend_modulus"] == pytest.approx(
        b.stderr["bend_modulus"] / math.sqrt(b.reduced_chi2), rel=1e-6)
    assert "unknown scale" in b.report()


@pytest.mark.parametrize("absolute_sigma", [True, False])
def test_matches_scipy_curve_fit(absolute_sigma):
    """Independent check of values, covariance and both scaling conventions."""
    from scipy.optimize import curve_fit

    from plectoneme.models import get_model

    data = simulate("marko2007", noise=2.0, seed=4, with_errors=absolute_sigma)
    m = get_model("marko2007")

    def f(_x, kb, kt):
        return np.concatenate([m.curve(F, data.turns[idx], {"bend_modulus": kb,
                                                              "twist_modulus": kt}).extension_nm
                               for F, idx in data.groups()])

    order = np.concatenate([idx for _, idx in data.groups()])
    sigma = np.full(data.n_points, 2.0 if absolute_sigma else 1.0)
    popt, pcov = curve_fit(f, None, data.extension_nm[order], p0=[205.0, 431.0], sigma=sigma,
                           absolute_sigma=absolute_sigma)
    res = fit_hat_curves(data, "marko2007")
    assert res.scale_covar is (not absolute_sigma)
    np.testing.assert_allclose([res.values["bend_modulus"], res.values["twist_modulus"]], popt,
                               rtol=1e-5)
    np.testing.assert_allclose(res.covariance, pcov, rtol=2e-3)


@pytest.mark.parametrize("with_errors", [True, False])
def test_stderr_halves_with_half_the_noise(with_errors):
    a = fit_hat_curves(simulate("marko2007", noise=2.0, seed=11, with_errors=with_errors),
                       "marko2007")
    b = fit_hat_curves(simulate("marko2007", noise=1.0, seed=12, with_errors=with_errors),
                       "marko2007")
    for name in TRUE:
        assert b.stderr[name] / a.stderr[name] == pytest.approx(0.5, rel=0.2)


def test_aic_prefers_the_true_model():
    data = simulate("marko2007", seed=5)
    marko = fit_hat_curves(data, "marko2007")
    wlc = fit_hat_curves(data, "wlc", free="bend_modulus,length")
    assert marko.n_free == wlc.n_free == 2
    assert marko.aic < wlc.aic - 100 and marko.bic < wlc.bic - 100
    n, k = marko.n_points, marko.n_free
    assert marko.aic == pytest.approx(n * math.log(marko.chi2 / n) + 2 * k, rel=1e-12)
    assert marko.bic == pytest.approx(n * math.log(marko.chi2 / n) + math.log(n) * k,
                                      rel=1e-12)
    # one more (useless) parameter: chi2 cannot drop much, AIC penalises it
    more = fit_hat_curves(data, "marko2007", free="bend_modulus,twist_modulus,extension_offset")
    assert more.chi2 <= marko.chi2 * (1 + 1e-6)
    assert more.aic > marko.aic - 2.0


def test_chi2_of_exact_data_is_tiny_and_aic_finite():
    data = simulate_hat_data("marko2007", FORCES, CASES["marko2007"][0], TRUE, noise_nm=0.0,
                             with_errors=False)
    res = fit_hat_curves(data, "marko2007")
    assert res.values["bend_modulus"] == pytest.approx(180.0, rel=1e-5)
    assert math.isfinite(res.aic) and res.reduced_chi2 < 1e-6


# --------------------------------------------------------------------------------------
# no silent NaN, convergence, degeneracy
# --------------------------------------------------------------------------------------

def test_points_without_model_solution_are_penalised_and_reported():
    # moroz-nelson beyond its validity (fixed moduli: the offset cannot change it)
    data = simulate_hat_data("marko2007", [1.0], np.linspace(0.0, 14.0, 30), TRUE, noise_nm=1.0)
    res = fit_hat_curves(data, "moroz-nelson", free="extension_offset")
    assert res.n_penalized > 0 and not res.success
    assert "no model solution" in res.message and "data rows" in res.message
    assert np.all(np.isfinite(res.residuals))
    assert "penalized points" in res.report()


def test_no_solution_anywhere_is_refused():
    data = HatData.from_arrays(0.5, np.linspace(20.0, 30.0, 10), np.full(10, 300.0))
    with pytest.raises(NoSolutionError, match="no solution for any data point"):
        fit_hat_curves(data, "moroz-nelson")


def test_non_convergence_is_reported():
    res = fit_hat_curves(simulate("marko2007"), "marko2007", max_nfev=1)
    assert not res.success
    assert "did not converge" in res.message
    assert res.as_dict()["success"] is False


def test_degenerate_parameter_gives_no_errorbars_and_clean_json():
    # wlc extension does not depend on the twist modulus
    res = fit_hat_curves(simulate("marko2007"), "wlc")
    assert not res.errorbars
    assert math.isnan(res.stderr["twist_modulus"])
    assert "covariance not estimated" in res.message
    d = res.as_dict()
    assert d["parameters"]["twist_modulus"]["stderr"] is None
    assert all(x is None for row in d["covariance"] for x in row)
    json.dumps(d, allow_nan=False)
    assert "(not estimated)" in res.report()


def test_fit_raises_no_warnings_even_near_singular_models(recwarn):
    # filterwarnings = error would turn any RuntimeWarning into a failure
    data = simulate("moroz-nelson", noise=3.0, seed=2)
    fit_hat_curves(data, "moroz-nelson", initial={"bend_modulus": 50.0, "twist_modulus": 2000.0})
    assert len(recwarn) == 0


# --------------------------------------------------------------------------------------
# result contract
# --------------------------------------------------------------------------------------

def test_as_dict_contract_and_report():
    res = fit_hat_curves(simulate("marko2007"), "marko2007")
    d = res.as_dict()
    assert {"model", "parameters", "covariance", "reduced_chi2", "aic", "n_points"} <= set(d)
    assert d["model"] == "marko2007" and d["n_points"] == 180
    assert list(d["parameters"]) == d["free"] == ["bend_modulus", "twist_modulus"]
    for name, p in d["parameters"].items():
        # one record per parameter: today's keys plus bounds, vary and starting value
        assert set(p) == {"value", "stderr", "unit", "initial", "lower", "upper", "vary"}
        assert p["vary"] is True and p["lower"] == 1.0 and p["upper"] == 1e4
        assert p["unit"] == "pN nm^2"
        assert p["stderr"] == pytest.approx(math.sqrt(d["covariance"][d["free"].index(name)]
                                                      [d["free"].index(name)]))
    assert len(d["covariance"]) == 2 and all(len(r) == 2 for r in d["covariance"])
    assert d["fixed"]["length"] == {"value": 750.0, "unit": "nm"}
    assert json.loads(json.dumps(d, allow_nan=False)) == d
    text = res.report()
    for key in ("[[Fit Statistics]]", "[[Variables]]", "reduced chi-square", "Akaike",
                "bend_modulus:", "(fixed)", "+/-", "[[Correlations]]"):
        assert key in text


def test_result_curve_applies_offsets():
    data = simulate("marko2007", params={**TRUE, "turns_offset": 1.0, "extension_offset": 10.0})
    res = fit_hat_curves(data, "marko2007", free="bend_modulus,turns_offset,extension_offset")
    c = res.curve(1.0, [1.0])
    assert c.turns[0] == 1.0
    assert isinstance(res, FitResult)
    # the hat is symmetric about turns_offset and shifted by extension_offset
    t0, e0 = res.values["turns_offset"], res.values["extension_offset"]
    c = res.curve(1.0, [t0 - 6.0, t0 + 6.0, t0])
    assert c.extension_nm[0] == pytest.approx(c.extension_nm[1], rel=1e-12)
    plain = res._model.curve(1.0, [0.0], {k: v for k, v in res.params.items()
                                          if k not in ("turns_offset", "extension_offset")})
    assert c.extension_nm[2] == pytest.approx(plain.extension_nm[0] + e0, rel=1e-12)


def test_plot_fit_writes_png(tmp_path):
    data = simulate("marko2007")
    res = fit_hat_curves(data, "marko2007")
    out = plot_fit(data, res, tmp_path / "fit.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ParameterError, match=r"\.png"):
        plot_fit(data, res, tmp_path / "fit.pdf")


def test_plot_fit_with_torque_panels(tmp_path):
    data = simulate("wlc")
    res = fit_hat_curves(data, "wlc", use_torque=True, torque_err=0.5)
    out = plot_fit(data, res, tmp_path / "fit_torque.png")
    assert out.stat().st_size > 1000
    assert "torque_err = 0.5 pN nm" in res.report()
    assert res.as_dict()["n_rows"] == data.n_points and res.n_points == 2 * data.n_points


# --------------------------------------------------------------------------------------
# argument errors
# --------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def small():
    return simulate("marko2007")


@pytest.mark.parametrize("kwargs, match", [
    ({"free": ("bend_modulus", "stiffness")},
     r"unknown free parameter 'stiffness'.*allowed: bend_modulus, twist_modulus, length"),
    ({"free": ()}, "at least one"),
    ({"free": "bend_modulus,bend_modulus"}, "more than once"),
    ({"fixed": {"bend_modulus": 200.0}}, "both free and fixed"),
    ({"fixed": {"helicity": 1.0}}, "unknown fixed parameter 'helicity'"),
    ({"fixed": {"length": -5.0}}, r"length must lie in \[1, 1e\+06\] nm"),
    ({"initial": {"length": 700.0}}, "not free"),
    ({"initial": {"bend_modulus": "soft"}}, "must be a number"),
    ({"model": "hookean"}, "model must be one of"),
    ({"model_options": {"closure": "constant-torque"}}, "only apply to purohit2008"),
    ({"model": "purohit2008", "model_options": {"closure": "magic"}}, "closure"),
    ({"use_torque": True, "torque_err": 1.0}, "torque_pNnm column"),
    ({"torque_err": 1.0}, "only used with use_torque"),
    ({"model": "wlc", "free": "form"}, "discrete"),
    ({"model": "wlc", "free": "plectoneme_twist_persistence"}, "unknown free parameter"),
])
def test_bad_arguments(small, kwargs, match):
    kwargs = dict(kwargs)
    model = kwargs.pop("model", "marko2007")
    with pytest.raises(ParameterError, match=match):
        fit_hat_curves(small, model, **kwargs)


def test_torque_error_required_and_positive():
    data = simulate("wlc")
    with pytest.raises(ParameterError, match=r"needs the torques. errors: torque_err \(--torque-err"):
        fit_hat_curves(data, "wlc", use_torque=True)
    with pytest.raises(ParameterError, match="> 0"):
        fit_hat_curves(data, "wlc", use_torque=True, torque_err=-1.0)


def test_more_free_parameters_than_points():
    data = HatData.from_arrays(1.0, [0.0, 1.0], [600.0, 601.0])
    with pytest.raises(ParameterError, match="more data points than free"):
        fit_hat_curves(data, "marko2007", free="bend_modulus,twist_modulus,length")


def test_too_few_points_after_skipped_rows_says_which_rows(tmp_path):
    # a row without a value is skipped with a note; when that leaves too few points the
    # refusal says so (it had said "2 residuals" for a 3-row file without a reason)
    path = tmp_path / "d.csv"
    path.write_text("force_pN,turns,extension_nm\n2,0,670\n2,1,nan\n2,2,668\n")
    with pytest.raises(ParameterError, match=r"2 residuals .*skipped.*data rows 2"):
        fit_hat_curves(load_hat_data(path), "marko2007", free="bend_modulus,twist_modulus")


# --------------------------------------------------------------------------------------
# data files
# --------------------------------------------------------------------------------------

def test_round_trip_and_grouping(tmp_path):
    data = simulate("wlc")
    path = tmp_path / "d.csv"
    write_hat_data(data, path)
    back = load_hat_data(path)
    np.testing.assert_array_equal(back.turns, data.turns)
    np.testing.assert_array_equal(back.extension_nm, data.extension_nm)
    np.testing.assert_array_equal(back.torque_pNnm, data.torque_pNnm)
    assert back.has_errors and back.has_torque
    assert list(back.forces) == list(FORCES)
    assert [idx.size for _, idx in back.groups()] == [60, 60, 60]
    assert back.rows[0] == 1 and back.rows[-1] == 180


def test_extra_columns_comments_blank_lines_and_bom_are_fine(tmp_path):
    path = tmp_path / "d.csv"
    path.write_text("\ufeff# measured 2026-01-01\n"
                    "bead, force_pN ,turns,extension_nm,notes\n"
                    "\n"
                    "3,1.0,0,640.2,good\n"
                    "3,1.0,1,639.8,\n"
                    "3,2.0,0,670.0,\"a, b\"\n", encoding="utf-8")
    d = load_hat_data(path)
    assert d.n_points == 3 and not d.has_errors and not d.has_torque
    assert list(d.forces) == [1.0, 2.0]


def write(tmp_path, content, name="d.csv"):
    p = tmp_path / name
    if isinstance(content, bytes):
        p.write_bytes(content)
    else:
        p.write_text(content, encoding="utf-8")
    return p


H = "force_pN,turns,extension_nm\n"
HE = "force_pN,turns,extension_nm,extension_err_nm\n"


@pytest.mark.parametrize("content, patterns", [
    ("", ["empty"]),
    ("\n\n  \n", ["empty"]),
    ("# only a comment\n", ["no header"]),
    (H, ["no data rows"]),
    (H + "1,0,600\n", ["1 usable data row", "at least 2"]),
    ("force_pN,turns\n1,0\n1,1\n", ["required column", "'extension_nm'"]),
    ("force;turns;extension\n1;0;600\n1;1;600\n", ["required column", "comma-separated"]),
    ("force_pN,turns,extension_nm,turns\n1,0,600,0\n1,1,600,1\n", ["duplicate column 'turns'"]),
    (H + "1,0,600\n1,abc,600\n", ["data row 2", "file line 3", "column 'turns'", "not a number"]),
    (H + "1,0,600\n1,0x10,600\n", ["data row 2", "column 'turns'", "not a number"]),
    (H + "1,0,600\n1,1,nan\n", ["1 usable data row", "skipped", "'extension_nm'", "rows 2"]),
    (H + "1,0,600\n1,1,-inf\n", ["data row 2", "column 'extension_nm'", "finite"]),
    (H + "1,0,600\n1,1,1e999\n", ["data row 2", "column 'extension_nm'", "finite"]),
    (H + "1,0,600\n1,1,\n", ["1 usable data row", "skipped", "'extension_nm'"]),
    (H + "1,0,600\n1,,600\n", ["data row 2", "column 'turns'", "empty value"]),
    (H + "1,0,600\nnan,1,600\n", ["data row 2", "column 'force_pN'", "not allowed"]),
    (HE + "1,0,600,1\n1,1,600,1e-300\n", ["data row 2", "'extension_err_nm'", "[1e-06, 1e+06]"]),
    (HE + "1,0,600,1\n1,1,600,1e300\n", ["data row 2", "'extension_err_nm'", "[1e-06, 1e+06]"]),
    (H + "1,0,600\n0,1,600\n", ["data row 2", "column 'force_pN'", "> 0"]),
    (H + "1,0,600\n-2,1,600\n", ["data row 2", "column 'force_pN'", "> 0"]),
    (HE + "1,0,600,1\n1,1,600,0\n", ["data row 2", "column 'extension_err_nm'", "> 0"]),
    (H + "1,0,600\n1,1\n", ["data row 2", "2 fields", "header has 3", "'extension_nm'"]),
    (H + "1,0,600\n1,1,600,7\n", ["data row 2", "4 fields", "extra"]),
    (H + "1,0,600\n# note\n\n1,1,600\n1,2\n", ["data row 3", "file line 6"]),
    (H + '1,0,600\n1,"1,600\n', ["data row 2", "malformed CSV"]),
])
def test_malformed_files(tmp_path, content, patterns):
    with pytest.raises(DataError) as exc:
        load_hat_data(write(tmp_path, content))
    for pat in patterns:
        assert pat in str(exc.value), (pat, str(exc.value))


def test_hostile_files(tmp_path):
    rng = np.random.default_rng(0)
    cases = {
        "binary": rng.integers(0, 256, 4096, dtype=np.uint8).tobytes(),
        "png": b"\x89PNG\r\n\x1a\n" + bytes(range(256)) * 4,
        "nul": (H + "1,0,600\n1,\x001,600\n").encode(),
        "latin1": (H + "1,0,600\n1,1,6\xe900\n").encode("latin-1"),
        "huge_field": (H + "1,0,600\n1,1," + "9" * 300000 + "\n").encode(),
        "huge_number": (H + "1,0,600\n1,1," + "9" * 1000 + "\n").encode(),
        "huge_header": ("x" * 200000 + "\n1\n").encode(),
        "only_commas": b",,,\n,,,\n",
        "crlf_ragged": (H.replace("\n", "\r\n") + "1,0,600\r\n1\r\n").encode(),
        "unicode": "force_pN,turns,extension_nm\n1,0,600\n1,\u0661,600\n".encode(),
    }
    for name, content in cases.items():
        try:
            load_hat_data(write(tmp_path, content, name + ".csv"))
        except DataError as exc:
            assert str(exc), name
        else:
            pytest.fail(f"{name}: no DataError")
    with pytest.raises(DataError, match="cannot read"):
        load_hat_data(tmp_path / "missing.csv")
    with pytest.raises(DataError, match="cannot read"):
        load_hat_data(tmp_path)  # a directory
    with pytest.raises(DataError, match="not a regular file"):
        load_hat_data("/dev/zero")  # never read an endless device


def test_data_errors_are_library_errors(tmp_path):
    with pytest.raises(PlectonemeError):
        load_hat_data(write(tmp_path, H))
    with pytest.raises(ValueError):  # DataError is also a ValueError
        load_hat_data(write(tmp_path, H))


def test_from_arrays_checks():
    with pytest.raises(DataError, match="point 2, column 'extension_nm'"):
        HatData.from_arrays(1.0, [0, 1], [600, math.nan])
    with pytest.raises(DataError, match="point 1, column 'force_pN'"):
        HatData.from_arrays([0.0, 1.0], [0, 1], [600, 600])
    with pytest.raises(DataError, match="at least 2"):
        HatData.from_arrays(1.0, [0], [600])


# --------------------------------------------------------------------------------------
# CLI piece
# --------------------------------------------------------------------------------------

def _number(name):
    def conv(text):
        try:
            return float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number") from None
    return conv


def cli(capsys, *argv):
    parser = argparse.ArgumentParser(prog="plectoneme")
    sub = parser.add_subparsers(dest="command", required=True)
    add_fit_parser(sub, _number)
    args = parser.parse_args(["fit", *argv])
    rc = args.func(args)
    assert args.func is run_fit
    return rc, capsys.readouterr().out


@pytest.fixture
def csv_file(tmp_path):
    path = tmp_path / "hat.csv"
    write_hat_data(simulate("marko2007"), path)
    return path


def test_cli_json(capsys, csv_file, tmp_path):
    png = tmp_path / "fit.png"
    rc, out = cli(capsys, str(csv_file), "--model", "marko2007",
                  "--free", "bend_modulus,twist_modulus", "--fix", "length=750",
                  "--plectoneme-twist-persistence", "24", "--bend-modulus", "190",
                  "--json", "--plot", str(png))
    assert rc == 0
    d = json.loads(out)
    assert d["model"] == "marko2007" and d["n_points"] == 180
    assert set(d["parameters"]) == {"bend_modulus", "twist_modulus"}
    assert d["initial"]["bend_modulus"] == 190.0
    assert d["fixed"]["plectoneme_twist_persistence"]["value"] == 24.0
    b = d["parameters"]["bend_modulus"]
    assert abs(b["value"] - 180.0) < 3 * b["stderr"]
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_cli_fix_several_values(capsys, csv_file):
    rc, out = cli(capsys, str(csv_file), "--free", "bend_modulus", "--fix", "length=750",
                  "twist-modulus=400", "--fix", "temperature=300", "--json")
    d = json.loads(out)
    assert rc == 0 and list(d["parameters"]) == ["bend_modulus"]
    assert d["fixed"]["twist_modulus"]["value"] == 400.0
    assert d["fixed"]["temperature"]["value"] == 300.0


def test_cli_report(capsys, csv_file):
    rc, out = cli(capsys, str(csv_file), "--free", "bend-modulus", "--twist-modulus", "400")
    assert rc == 0
    assert "[[Variables]]" in out and "twist_modulus:" in out and "(fixed)" in out


def test_cli_purohit_closure(capsys, tmp_path):
    path = tmp_path / "p.csv"
    write_hat_data(simulate("purohit2008", turns=np.linspace(-4.0, 10.0, 15)), path)
    rc, out = cli(capsys, str(path), "--model", "purohit2008", "--free", "bend_modulus",
                  "--closure", "free-energy", "--json")
    d = json.loads(out)
    assert rc == 0 and d["model_options"] == {"closure": "free-energy"}


def test_cli_non_success_exit_1(capsys, tmp_path):
    path = tmp_path / "mn.csv"
    write_hat_data(simulate_hat_data("marko2007", [1.0], np.linspace(0, 14, 30), TRUE,
                                     noise_nm=1.0), path)
    rc, out = cli(capsys, str(path), "--model", "moroz-nelson", "--free", "extension_offset")
    assert rc == 1 and "success            = False" in out


@pytest.mark.parametrize("argv, exc, match", [
    (["--fix", "length"], ParameterError, "NAME=VALUE"),
    (["--fix", "length=long"], ParameterError, "must be a number"),
    (["--fix", "length=750", "--length", "700"], ParameterError, "both set length"),
    (["--closure", "constant-torque"], ParameterError, "purohit2008 only"),
    (["--free", "bend_modulus,spring"], ParameterError, "unknown free parameter 'spring'"),
    (["--plot", "fit.jpg"], ParameterError, r"\.png"),
    (["--torque-err", "1"], ParameterError, "--use-torque"),
    (["--use-torque", "--torque-err", "1"], ParameterError, "torque_pNnm column"),
])
def test_cli_errors(capsys, csv_file, argv, exc, match):
    with pytest.raises(exc, match=match):
        cli(capsys, str(csv_file), *argv)


def test_cli_data_error(capsys, tmp_path):
    bad = write(tmp_path, H + "1,0,600\n1,x,600\n")
    with pytest.raises(DataError, match="data row 2"):
        cli(capsys, str(bad))


def test_a_parameter_without_effect_cannot_be_freed():
    # marko2007's helix repeat h cancels from its curves (sigma = dLk h / L, omega0 = 2 pi / h
    # enter as omega0 sigma L = 2 pi dLk); freeing it gave a "successful" fit with h =
    # 4.46 +- 1.7e5 nm.  The curves are indeed independent of it:
    from plectoneme.models import get_model

    m, t = get_model("marko2007"), np.arange(0.0, 20.0, 0.5)
    a, b = m.curve(2.0, t, {"helix_repeat": 1.0}), m.curve(2.0, t, {"helix_repeat": 10.0})
    np.testing.assert_allclose(a.extension_nm, b.extension_nm, atol=1e-9)
    np.testing.assert_allclose(a.torque_pNnm, b.torque_pNnm, atol=1e-9)
    with pytest.raises(ParameterError, match="helix_repeat has no effect on marko2007"):
        fit_hat_curves(simulate("marko2007"), "marko2007", free=("bend_modulus", "helix_repeat"))


@pytest.mark.parametrize("column, value, message", [
    ("extension_nm", "1e300", r"column 'extension_nm': must lie in \[-1e\+06, 1e\+06\]"),
    ("force_pN", "2000", r"column 'force_pN': must lie in \[0, 1000\]"),
    ("turns", "1e6", r"column 'turns': must lie in \[-100000, 100000\]"),
])
def test_data_values_out_of_any_models_range_are_refused(tmp_path, column, value, message):
    # an extension of 1e300 nm overflowed the fit's chi-square (a raw RuntimeWarning, then
    # "reduced chi-square inf"); a force of 2000 pN said "change the starting values"
    rows = {"force_pN": ["2", "2", "2"], "turns": ["0", "1", "2"],
            "extension_nm": ["600", "598", "590"]}
    rows[column][0] = value
    f = tmp_path / "d.csv"
    f.write_text("force_pN,turns,extension_nm\n"
                 + "".join(f"{a},{b},{c}\n" for a, b, c in zip(*rows.values())))
    with pytest.raises(DataError, match=message):
        load_hat_data(f)
    with pytest.raises(DataError, match=message.replace("column '", "column '")):
        HatData.from_arrays([float(x) for x in rows["force_pN"]],
                            [float(x) for x in rows["turns"]],
                            [float(x) for x in rows["extension_nm"]])


def test_repeated_rows_are_said(tmp_path):
    # rows repeated exactly were taken silently (each copy a measurement: the errors of a
    # fit to a file with every row doubled shrank by sqrt 2)
    f = tmp_path / "d.csv"
    f.write_text("force_pN,turns,extension_nm\n2,0,600\n2,1,598\n2,1,598\n2,2,590\n")
    d = load_hat_data(f)
    assert d.n_points == 4
    assert any("1 data row(s) repeat an earlier row exactly (data rows 3)" in n for n in d.notes)
    g = tmp_path / "e.csv"
    g.write_text("force_pN,turns,extension_nm\n2,0,600\n2,1,598\n2,2,590\n")
    assert not any("repeat" in n for n in load_hat_data(g).notes)


# --------------------------------------------------------------------------------------
# the model's own range errors reach the user
# --------------------------------------------------------------------------------------

def _with_low_force_rows() -> HatData:
    """2 pN hat curve (rows 1-11) and three rows at 0.01 pN, below marko2007's range."""
    good = simulate_hat_data("marko2007", [2.0], np.linspace(0.0, 10.0, 11), TRUE,
                             noise_nm=1.0)
    F = np.concatenate([good.force_pN, np.full(3, 0.01)])
    t = np.concatenate([good.turns, np.arange(3.0)])
    e = np.concatenate([good.extension_nm, np.full(3, 300.0)])
    return HatData.from_arrays(F, t, e, 1.0)


def test_force_the_model_refuses_at_the_start_is_refused_in_the_models_words():
    """It was penalised, and the fit ended unsuccessful saying only 'no model solution'."""
    with pytest.raises(ParameterError) as info:
        fit_hat_curves(_with_low_force_rows(), "marko2007")
    msg = str(info.value)
    assert "model marko2007 refuses the data at the starting values" in msg
    assert "F = 0.01 pN (data rows 12, 13, 14): force must be > 0.08" in msg
    assert "pN for marko2007" in msg and msg.endswith("or leave those rows out")


def test_parameters_the_model_refuses_everywhere_say_so_once():
    data = simulate_hat_data("marko2007", [1.0, 2.0], np.linspace(0.0, 10.0, 11), TRUE,
                             noise_nm=1.0)
    with pytest.raises(ParameterError) as info:
        fit_hat_curves(data, "marko2007", fixed={"temperature": 0.0})
    msg = str(info.value)
    assert msg.count("temperature must be in [0.001, 1000] K") == 1
    assert "(at every force)" in msg and msg.endswith("change the starting or fixed values")


def test_refusal_during_the_fit_is_quoted_at_the_best_fit(monkeypatch):
    """A force the model refuses at the trial values (here: at every evaluation after the
    start) is penalised; the result says why in the model's words."""
    from plectoneme.models.analytic import Marko2007
    from plectoneme.models.base import REGISTRY

    calls = []

    class Refusing(Marko2007):
        def curve(self, force, turns, params=None):
            calls.append(force)
            if force == 1.0 and len(calls) > 2:  # the start: one call per force
                raise ParameterError("test: 1 pN is out of this model's range now")
            return super().curve(force, turns, params)

    data = simulate_hat_data("marko2007", [1.0, 2.0], np.linspace(0.0, 10.0, 11), TRUE,
                             noise_nm=1.0)
    monkeypatch.setitem(REGISTRY, "marko2007", Refusing)
    res = fit_hat_curves(data, "marko2007")
    assert res.n_penalized == 11 and not res.success
    said = "the model refuses F = 1 pN (data rows 1, 2, 3, 4, 5, 6, 7, 8, 9, 10 ...): " \
        "test: 1 pN is out of this model's range now"
    assert said in res.message and any(said in w for w in res.warnings)
    assert said in res.report()


def test_simulator_error_columns_are_said_not_used(tmp_path):
    # the simulator writes extension_sem_nm / torque_sem_pNnm; a fit to its table without
    # extension_err_nm is unit-weighted, and the loader says why instead of staying silent
    f = tmp_path / "sim.csv"
    f.write_text("force_pN,turns,extension_nm,extension_sem_nm\n2,0,600,0.5\n2,1,598,0.5\n"
                 "2,2,590,0.6\n")
    d = load_hat_data(f)
    assert d.extension_err_nm is None
    assert any("'extension_sem_nm'" in n and "'extension_err_nm'" in n for n in d.notes)
    g = tmp_path / "err.csv"
    g.write_text("force_pN,turns,extension_nm,extension_err_nm,extension_sem_nm\n"
                 "2,0,600,1,0.5\n2,1,598,1,0.5\n2,2,590,1,0.6\n")
    e = load_hat_data(g)
    assert e.extension_err_nm is not None and not any("sem" in n for n in e.notes)
