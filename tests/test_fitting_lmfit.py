"""The fit on lmfit: warnings, weights, profile-likelihood intervals, posterior, covariance."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from plectoneme.data import HatData, load_hat_data
from plectoneme.errors import DataError, ParameterError
from plectoneme.fitting import (
    FitParameter,
    confidence_intervals,
    covariance_from_jacobian,
    fit_hat_curves,
    sample_posterior,
    simulate_hat_data,
)

TRUE = {"bend_modulus": 180.0, "twist_modulus": 400.0}


@pytest.fixture(scope="module")
def marko():
    return simulate_hat_data("marko2007", (0.5, 1.0, 2.0), np.linspace(-8.0, 10.0, 40), TRUE,
                             noise_nm=2.0, seed=3)


@pytest.fixture(scope="module")
def marko_fit(marko):
    return fit_hat_curves(marko, "marko2007", ci=True)


# ---- one record per parameter ---------------------------------------------------------

def test_one_record_per_parameter(marko_fit):
    p = marko_fit.parameters["bend_modulus"]
    assert isinstance(p, FitParameter)
    assert (p.vary, p.unit, p.lower, p.upper, p.initial) == (True, "pN nm^2", 1.0, 1e4, 205.0)
    assert p.stderr == marko_fit.stderr["bend_modulus"] > 0
    q = marko_fit.parameters["length"]
    assert not q.vary and q.value == 750.0 and math.isnan(q.stderr)
    assert marko_fit.free == ("bend_modulus", "twist_modulus")
    assert marko_fit.warnings == []
    assert marko_fit.as_dict()["warnings"] == []


# ---- warnings (issue 12, item 4) ------------------------------------------------------

def test_wrong_model_is_flagged(marko):
    res = fit_hat_curves(marko, "wlc", free="bend_modulus")
    text = " ".join(res.warnings)
    assert "reduced chi-square" in text and "far above 1" in text
    d = res.as_dict()
    assert d["warnings"] == res.warnings
    json.dumps(d, allow_nan=False)
    assert "[[Warnings]]" in res.report() and "far above 1" in res.report()


def test_all_rows_at_one_turns_value_warns_and_prints_nothing(recwarn):
    rng = np.random.default_rng(0)
    data = HatData.from_arrays(np.full(10, 1.0), np.full(10, 5.0), 600 + rng.normal(0, 2, 10),
                               2.0)
    res = fit_hat_curves(data, "marko2007")
    assert any("one turns value" in w for w in res.warnings), res.warnings
    assert any("covariance" in w for w in res.warnings), res.warnings
    assert len(recwarn) == 0  # no RankWarning or RuntimeWarning escapes


def test_near_singular_covariance_warns():
    # wlc depends on Kb / kT only: bend_modulus and temperature are degenerate
    data = simulate_hat_data("wlc", (0.5, 1.0, 2.0), np.linspace(-8.0, 10.0, 20),
                             {"bend_modulus": 180.0}, noise_nm=2.0, seed=1)
    res = fit_hat_curves(data, "wlc", free="bend_modulus,temperature")
    text = " ".join(res.warnings)
    assert "singular" in text or "rank-deficient" in text, res.warnings


def test_parameter_at_a_bound_warns():
    data = simulate_hat_data("marko2007", (0.5, 1.0, 2.0), np.linspace(-8.0, 10.0, 20),
                             {"extension_offset": 2e4}, noise_nm=2.0, seed=1)
    res = fit_hat_curves(data, "marko2007", free="bend_modulus,extension_offset")
    assert "extension_offset" in res.at_bounds
    assert any("at a bound" in w for w in res.warnings)
    assert res.as_dict()["at_bounds"] == list(res.at_bounds)


def test_loader_notes_become_fit_warnings(tmp_path):
    p = tmp_path / "d.csv"
    p.write_text("force_pN,turns,extension_nm\n1,0,640\n1,2,635\n1,4,nan\n1,6,600\n")
    data = load_hat_data(p)
    assert data.n_points == 3 and list(data.rows) == [1, 2, 4]
    res = fit_hat_curves(data, "marko2007", free="bend_modulus")
    assert any(w.startswith("data: 1 data row(s) skipped") for w in res.warnings)


# ---- weights (issue 12, item 9) -------------------------------------------------------

@pytest.mark.parametrize("err", [1e-300, 1e300, 1e-7, 1e7])
def test_extreme_errors_are_refused_clearly(err):
    with pytest.raises(DataError, match=r"extension_err_nm.*\[1e-06, 1e\+06\]"):
        HatData.from_arrays(1.0, [0.0, 1.0, 2.0], [640.0, 639.0, 636.0], err)
    raw = HatData(np.ones(3), np.array([0.0, 1.0, 2.0]), np.array([640.0, 639.0, 636.0]),
                  np.full(3, err), rows=np.arange(1, 4))
    with pytest.raises(ParameterError, match="weights 1/err"):
        fit_hat_curves(raw, "marko2007", free="bend_modulus")


@pytest.mark.parametrize("err", [1e-300, 1e300, math.inf])
def test_extreme_torque_error_is_refused(err):
    data = simulate_hat_data("wlc", (1.0,), np.linspace(-5, 5, 11), TRUE, noise_nm=1.0,
                             torque_noise_pNnm=0.5)
    with pytest.raises(ParameterError, match="torque_err"):
        fit_hat_curves(data, "wlc", use_torque=True, torque_err=err)


def test_per_point_torque_errors_are_used():
    data = simulate_hat_data("wlc", (1.0, 2.0), np.linspace(-5, 5, 11), TRUE, noise_nm=1.0,
                             torque_noise_pNnm=0.5)
    data.torque_err_pNnm = np.full(data.n_points, 0.5)
    a = fit_hat_curves(data, "wlc", use_torque=True)
    b = fit_hat_curves(data, "wlc", use_torque=True, torque_err=0.5)
    assert a.values == pytest.approx(b.values, rel=1e-9)
    assert a.torque_err is None and "torque_err_pNnm column" in a.report()


# ---- profile-likelihood intervals -----------------------------------------------------

def test_profile_intervals_match_standard_errors_for_a_nearly_linear_fit(marko_fit):
    ci = marko_fit.confidence_intervals
    assert set(ci) == {"bend_modulus", "twist_modulus"}
    for name, rows in ci.items():
        v, s = marko_fit.values[name], marko_fit.stderr[name]
        one, two = rows
        assert one["sigma"] == 1.0 and two["sigma"] == 2.0
        assert one["probability"] == pytest.approx(0.6827, abs=1e-4)
        assert two["lower"] < one["lower"] < v < one["upper"] < two["upper"]
        # known errors: delta chi2 = 1 at 1 sigma, so the profile half-width ~ stderr
        assert (one["upper"] - one["lower"]) / 2 == pytest.approx(s, rel=0.2)
    d = marko_fit.as_dict()
    assert d["confidence_intervals"] == ci
    json.dumps(d, allow_nan=False)
    assert "[[Confidence Intervals]]" in marko_fit.report()


def test_profile_interval_of_a_single_parameter(marko):
    res = fit_hat_curves(marko, "marko2007", free="bend_modulus", fixed={"twist_modulus": 400.0})
    rows = confidence_intervals(res, (1.0,))["bend_modulus"]
    v, s = res.values["bend_modulus"], res.stderr["bend_modulus"]
    assert rows[0]["lower"] < v < rows[0]["upper"]
    assert (rows[0]["upper"] - rows[0]["lower"]) / 2 == pytest.approx(s, rel=0.2)


def test_ci_arguments_are_checked(marko):
    with pytest.raises(ParameterError, match="ci sigmas"):
        fit_hat_curves(marko, "marko2007", ci=[0.0])
    # the accepted range is [0.1, 5] sigma: 1e-300 sigma is an interval of zero width
    for bad in (1e-300, 0.05, 5.5, float("nan"), float("inf"), -1.0):
        with pytest.raises(ParameterError, match=r"ci sigmas must lie in \[0\.1, 5\]"):
            fit_hat_curves(marko, "marko2007", ci=[1.0, bad])
    with pytest.raises(ParameterError, match="ci must be"):
        fit_hat_curves(marko, "marko2007", ci="wide")


def test_profile_intervals_below_one_sigma(marko):
    """lmfit reads a sigma below 1 as a probability: 0.5 sigma came back open ([nan, nan]).
    For a nearly linear fit the 0.5-sigma interval is half the 1-sigma one."""
    res = fit_hat_curves(marko, "marko2007", ci=[0.5, 1.0])
    ci = res.confidence_intervals
    assert ci is not None and set(ci) == {"bend_modulus", "twist_modulus"}
    assert not any("open" in w for w in res.warnings)
    for name, (half, one) in ci.items():
        assert half["sigma"] == 0.5 and half["probability"] == pytest.approx(0.3829, abs=1e-4)
        assert one["lower"] < half["lower"] < res.values[name] < half["upper"] < one["upper"]
        assert (half["upper"] - half["lower"]) == pytest.approx(
            0.5 * (one["upper"] - one["lower"]), rel=0.1)


def test_ci_without_errorbars_is_a_warning_not_an_error(marko):
    res = fit_hat_curves(marko, "wlc", ci=True)  # twist_modulus is not determined
    assert res.confidence_intervals == {}
    assert any("confidence intervals not computed" in w for w in res.warnings)


# ---- posterior (emcee) ----------------------------------------------------------------

def test_emcee_posterior_agrees_with_the_covariance(marko):
    pytest.importorskip("emcee")
    res = fit_hat_curves(marko, "marko2007", emcee=300, emcee_options={"seed": 2})
    post = res.posterior
    assert post["method"] == "emcee" and post["n_samples"] > 1000
    for name, q in post["parameters"].items():
        v, s = res.values[name], res.stderr[name]
        assert abs(q["median"] - v) < 1.0 * s
        assert (q["upper_1sigma"] - q["lower_1sigma"]) / 2 == pytest.approx(s, rel=0.35)
    assert 0.2 < post["acceptance_fraction"] < 0.95
    json.dumps(res.as_dict(), allow_nan=False)
    again = sample_posterior(res, 300, seed=2)
    assert again["parameters"] == post["parameters"]  # seeded
    assert "[[Posterior]]" in res.report()


def test_emcee_arguments_are_checked(marko):
    with pytest.raises(ParameterError, match="emcee steps"):
        fit_hat_curves(marko, "marko2007", emcee=3)
    with pytest.raises(ParameterError, match="unknown emcee option"):
        fit_hat_curves(marko, "marko2007", emcee=100, emcee_options={"walkers": 10})


# ---- the rank-checked covariance is a pure function -----------------------------------

def test_covariance_from_jacobian():
    rng = np.random.default_rng(1)
    J = rng.normal(size=(30, 3)) * np.array([1e-3, 1.0, 1e4])
    cov, note, cond = covariance_from_jacobian(J)
    assert note == "" and cond > 1
    np.testing.assert_allclose(cov, np.linalg.inv(J.T @ J), rtol=1e-10)
    cov2, _, _ = covariance_from_jacobian(J, 2.5, scale=True)
    np.testing.assert_allclose(cov2, 2.5 * cov, rtol=1e-12)
    J[:, 1] = 0.0
    cov, note, _ = covariance_from_jacobian(J, names=["a", "b", "c"])
    assert "do not depend on b" in note and np.all(np.isnan(cov))
    J[:, 1] = 3.0 * J[:, 0]
    cov, note, _ = covariance_from_jacobian(J)
    assert "rank-deficient" in note
    cov, note, _ = covariance_from_jacobian(np.array([[np.nan, 1.0], [1.0, 2.0]]))
    assert "not finite" in note


# ---- the least squares run as lmfit runs it, without importing lmfit -------------------

def _lmfit_run(data, model, free, max_nfev=None):
    """The same problem through lmfit.Minimizer.least_squares (what fit_hat_curves ran until
    2026-12-24g): its best values and its count of residual evaluations."""
    import lmfit

    from plectoneme import fitting as FT
    from plectoneme.models import get_model

    m = get_model(model)
    specs = {s.name: s for s in m.specs + FT.OFFSET_SPECS}
    values = {n: s.default for n, s in specs.items()}
    err = data.extension_err_nm if data.extension_err_nm is not None else \
        np.full(data.n_points, FT.DEFAULT_EXTENSION_ERR_NM)
    prob = FT._Problem(data, m, list(free), values, err, None)
    x0 = np.array([values[n] for n in free])
    prob.penalty = max(FT.MIN_PENALTY, 10.0 * float(np.max(np.abs(prob.raw_x(x0)))))
    params = lmfit.Parameters()
    for n in free:
        params.add(n, value=values[n], min=specs[n].lower, max=specs[n].upper)
    mini = lmfit.Minimizer(prob.lmfit_residual, params, nan_policy="raise")
    with np.errstate(all="ignore"):
        out = mini.minimize(method="least_squares", max_nfev=max_nfev, jac="2-point",
                            x_scale="jac")
    return [float(out.params[n].value) for n in free], int(out.nfev), bool(out.success)


@pytest.mark.parametrize("max_nfev", [None, 4])
def test_fit_is_lmfits_least_squares(marko, max_nfev):
    """fit_hat_curves calls scipy's least_squares itself, with lmfit's method, tolerances,
    scaling and evaluation limit: the same best values (to the last bit), the same number
    of evaluations and the same success, also when the limit stops the fit."""
    free = ("bend_modulus", "twist_modulus")
    want, nfev, ok = _lmfit_run(marko, "marko2007", free, max_nfev)
    fit = fit_hat_curves(marko, "marko2007", free=free, max_nfev=max_nfev)
    assert [fit.values[n] for n in free] == want
    assert fit.nfev == nfev
    assert fit.success == ok
    assert ok == (max_nfev is None)


def test_plain_fit_does_not_import_lmfit_or_scipy_stats():
    """lmfit (~1 s to import) and scipy.stats (~0.5 s) are loaded only for confidence
    intervals and posteriors, not for a plain fit (benchmarks/bench_domains.py: the first
    fit of a process)."""
    import subprocess
    import sys

    code = ("import sys, numpy as np\n"
            "from plectoneme.fitting import fit_hat_curves, simulate_hat_data\n"
            "d = simulate_hat_data('marko2007', (1.0, 2.0), np.linspace(0, 10, 12), noise_nm=2.0, seed=1)\n"
            "f = fit_hat_curves(d, 'marko2007')\n"
            "assert f.success\n"
            "print(sorted(m for m in ('lmfit', 'scipy.stats') if m in sys.modules))\n"
            "f2 = fit_hat_curves(d, 'marko2007', ci=True)\n"
            "print('lmfit' in sys.modules, bool(f2.confidence_intervals))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split("\n")
    assert out[0] == "[]"
    assert out[1] == "True True"


@pytest.mark.parametrize("bad", [0, -3, 2.5, "10", True])
def test_max_nfev_must_be_a_positive_integer(marko, bad):
    with pytest.raises(ParameterError, match="max_nfev"):
        fit_hat_curves(marko, "marko2007", max_nfev=bad)
