"""Fitting measured hat curves (extension, optionally torque, vs added turns at fixed force).

Built on scipy and lmfit (https://lmfit.github.io/lmfit-py/): the fit is scipy's
``least_squares`` (trust-region reflective, forward-difference Jacobian) within the bounds
of each model's :class:`~plectoneme.models.ParamSpec`, run exactly as
:class:`lmfit.Minimizer` runs it (the same tolerances, scaling and evaluation limit; lmfit
takes about 1 s to import, so it is loaded only for the profile-likelihood intervals and
the posterior, which are lmfit's, from an :class:`lmfit.Parameters` of the best fit), and
the report follows lmfit's ``fit_report`` conventions.  Two things are kept from this
project's own layer because lmfit does not do them:

* the finite *penalty* for points where the model has no solution (below), and
* the rank-checked SVD covariance, :func:`covariance_from_jacobian` (a pure function),
  in place of lmfit's plain ``inv(J^T J)``.

Data: :mod:`plectoneme.data` (format in docs/data-format.md); :func:`load_hat_data` and
:class:`HatData` are re-exported here.

Residuals (weighted):

    r_i = (ext_model(F_i, turns_i - turns_offset) + extension_offset - extension_i) / err_i

with ``err_i`` = ``extension_err_nm`` or, when the column is absent, 1 nm.  With
``use_torque=True`` the residuals ``(torque_model - torque_pNnm) / torque_err`` are
appended (``torque_err`` in pN nm: one value for every point, or the data's
``torque_err_pNnm`` column when ``torque_err`` is not given).

Points where the model has no solution (NaN extension, e.g. Moroz-Nelson beyond its
validity, or a model refusing the trial parameters) get the finite *penalty residual*
``penalty = max(1e4, 10 max |r| at the start)`` instead of NaN, so the optimiser sees a
large but finite cost and backs away.  At the starting values every point must be
inside the model's range: a force whose points the model refuses there (its
ParameterError, e.g. "force must be > 0.0837 pN for marko2007 ...") refuses the fit with
a :class:`~plectoneme.errors.ParameterError` that quotes the model's message and names
the data rows; if every point has no solution at the starting values the fit is refused
(:class:`~plectoneme.errors.NoSolutionError`).  Points still penalised at the best fit
are counted in ``FitResult.n_penalized`` and make ``success`` False (chi-square, AIC and
the errors are then not meaningful); the message and warnings quote what the model said
about them.

Uncertainties (lmfit's ``scale_covar`` / the inverse of curve_fit's ``absolute_sigma``):
``cov = (J^T J)^-1`` with J the Jacobian of the weighted residuals at the best fit,
multiplied by the reduced chi-square when the errors are *not* known - by default
("auto") exactly when the file has no ``extension_err_nm`` column (the 1 nm weights carry
an unknown scale, which the reduced chi-square then estimates).  With stated errors the
covariance is not rescaled, and the reduced chi-square is a test of the model and of the
stated errors (about 1 for a good fit).  ``scale_covar=True`` / ``False`` forces either
choice.  ``stderr = sqrt(diag(cov))``.  If J is rank-deficient (a free parameter does not
affect the residuals, or two are degenerate) the covariance is NaN and the message says so.

Options beyond the standard errors:

* ``ci=True`` (or a sequence of sigmas, each a number of standard deviations in
  [0.1, 5], :data:`CI_SIGMA_RANGE`): profile-likelihood confidence intervals by
  :func:`lmfit.conf_interval` - each parameter is stepped, the others re-fitted, until
  chi-square has risen by the amount that corresponds to the requested probability (a
  chi-square test with one degree of freedom when the errors are known, lmfit's F-test
  when they are not).  Unlike ``stderr`` these intervals may be asymmetric; they are the
  honest ones for strongly correlated parameters (Kb and Kt in a hat curve).
* ``emcee=STEPS`` (needs the ``emcee`` package, extra ``[bayes]``): a posterior sample
  by lmfit's ``emcee`` method (flat priors within the bounds), summarised by median and
  the 1- and 2-sigma quantiles of each parameter and their correlation.

Warnings: ``FitResult.warnings`` lists, in words, every reason to distrust a fit that
ran: reduced chi-square far from 1 with stated errors, singular or near-singular
covariance, relative errors above 100 %, parameters at a bound, every point at one turns
value, penalised points, non-convergence, and what the loader skipped.  Numerical
warnings of numpy/scipy inside the model evaluations are never printed.

Reduced chi-square: ``reduced_chi2 = chi2 / (n_points - n_free)``, with ``n_points`` the
number of weighted residuals (the data rows, twice that with ``use_torque``) and
``n_free`` the number of free parameters; the same number in :meth:`FitResult.report`,
:meth:`FitResult.as_dict` (JSON) and the plot.

Information criteria, as defined by lmfit ("Akaike and Bayesian Information Criteria"):
``aic = n ln(chi2 / n) + 2 k`` and ``bic = n ln(chi2 / n) + ln(n) k`` with n the number of
residuals and k the number of free parameters.  Only differences between fits of the
*same* data mean anything; the lower value is preferred.

Note on ``end_loop_energy`` (marko2007): at fixed turns it only decides whether a point
is still straight or already in coexistence (the coexistence state itself is the lever
rule, independent of it), so the residuals are piecewise constant in it and a gradient
fit cannot move it; fix it, or scan it by hand and compare chi-square.  Such a parameter
is reported with "covariance not estimated: the residuals do not depend on ...".

Free-parameter names are the model's own (``model.specs``: ``bend_modulus``,
``twist_modulus``, ``length``, ``temperature``, ``plectoneme_twist_persistence``,
``end_loop_energy``, ...) plus ``turns_offset`` (turns, default 0, bounds +-50) and
``extension_offset`` (nm, default 0, bounds +-1e4).
"""

from __future__ import annotations

import contextlib
import io
import math
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .curves import HatCurve
from .data import (
    MAX_ERROR,
    MIN_ERROR,
    OPTIONAL_COLUMNS,
    REQUIRED_COLUMNS,
    HatData,
    load_hat_data,
    write_hat_data,
)
from .errors import DataError, NoSolutionError, ParameterError, PlectonemeError
from .models import MODEL_OPTIONS, get_model
from .models.base import DEFAULT_MODEL, Model, ParamSpec

#: offsets fitted on top of every model's own parameters
OFFSET_SPECS: tuple[ParamSpec, ...] = (
    ParamSpec("turns_offset", 0.0, "turns", -50.0, 50.0,
              "turns at which the molecule is torsionally relaxed (model sees turns - offset)"),
    ParamSpec("extension_offset", 0.0, "nm", -1e4, 1e4,
              "offset added to the model extension (bead height, surface position)"),
)

#: parameters that are discrete switches, not continuous fit parameters
DISCRETE_PARAMETERS: frozenset[str] = frozenset({"form"})

#: weight (nm) used when the data file has no extension_err_nm column
DEFAULT_EXTENSION_ERR_NM = 1.0
#: smallest penalty residual for points where the model has no solution
MIN_PENALTY = 1e4
#: with stated errors, warn when the chi-square test's two-sided p-value is below this
CHI2_WARN_P = 1e-4
#: warn when the condition number of the column-normalised Jacobian exceeds this
NEAR_SINGULAR_CONDITION = 1e6
#: relative tolerance for "at a bound" (of the bounds' span; 1e-6 until the fourth session
#: of 2026-12-18, which let bend_modulus = 9999.98 of [1, 10000] pass as not at a bound)
BOUND_RTOL = 1e-5
#: default sigmas of the profile-likelihood intervals
DEFAULT_CI_SIGMAS: tuple[float, ...] = (1.0, 2.0)
#: the sigmas accepted for them (closed interval): below 0.1 sigma (8 % probability) the
#: chi-square rise s^2 is lost in the optimiser's tolerance and the "interval" is the best
#: value; above 5 sigma the probability 1 - 5.7e-7 is too close to 1 for the tests
CI_SIGMA_RANGE: tuple[float, float] = (0.1, 5.0)
#: largest emcee run accepted (walkers x steps model evaluations)
MAX_EMCEE_EVALUATIONS = 2_000_000


# --------------------------------------------------------------------------------------
# pure helpers
# --------------------------------------------------------------------------------------

def _clean(v: float | None) -> float | None:
    if v is None:
        return None
    v = float(v)
    return v if math.isfinite(v) else None


def covariance_from_jacobian(jac: np.ndarray, reduced_chi2: float = 1.0, scale: bool = False,
                             names: Sequence[str] | None = None
                             ) -> tuple[np.ndarray, str, float]:
    """Rank-checked covariance ``(J^T J)^-1`` (times ``reduced_chi2`` if ``scale``).

    ``jac``: Jacobian of the weighted residuals, shape (n residuals, k parameters).  The
    columns are normalised before an SVD (so that parameters of very different size do
    not fake a rank deficiency); singular values below ``1e3 eps max(n, k) s_max`` count
    as zero.  Returns (cov, note, condition): cov NaN and a note saying why when it cannot
    be estimated (a column of zeros: the residuals do not depend on that parameter; a
    rank-deficient or non-finite Jacobian), else note "" and the condition number of the
    normalised Jacobian.
    """
    J = np.asarray(jac, dtype=float)
    if J.ndim != 2:
        raise ParameterError(f"jac must be a 2-D array, got shape {J.shape}")
    k = J.shape[1]
    labels = list(names) if names is not None else [f"#{i}" for i in range(k)]
    cov = np.full((k, k), np.nan)
    if not np.all(np.isfinite(J)):
        return cov, "covariance not estimated: the Jacobian is not finite", math.inf
    norms = np.sqrt(np.sum(J * J, axis=0))
    dead = [labels[i] for i in range(k) if not norms[i] > 0]
    if dead:
        return cov, ("covariance not estimated: the residuals do not depend on "
                     f"{', '.join(dead)}"), math.inf
    Js = J / norms
    _, s, vt = np.linalg.svd(Js, full_matrices=False)
    if not s[-1] > np.finfo(float).eps * max(J.shape) * s[0] * 1e3:
        return cov, ("covariance not estimated: the Jacobian is rank-deficient (free "
                     "parameters are degenerate)"), math.inf
    cov = ((vt.T / s ** 2) @ vt) / np.outer(norms, norms)
    if scale:
        cov = cov * reduced_chi2
    return cov, "", float(s[0] / s[-1])


def _forward_jacobian(fun: Callable[[np.ndarray], np.ndarray], x: np.ndarray,
                      lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Forward-difference Jacobian (steps away from a bound), as least_squares' '2-point'."""
    f0 = fun(x)
    J = np.empty((f0.size, x.size))
    for i in range(x.size):
        h = math.sqrt(np.finfo(float).eps) * max(1.0, abs(float(x[i])))
        if x[i] + h > upper[i]:
            h = -h
        xi = x.copy()
        xi[i] += h
        J[:, i] = (fun(xi) - f0) / h
    return J


# --------------------------------------------------------------------------------------
# result
# --------------------------------------------------------------------------------------

@dataclass
class FitParameter:
    """One parameter of a fit: value, bounds, unit, vary, starting value, standard error."""

    name: str
    value: float
    unit: str
    lower: float
    upper: float
    vary: bool
    initial: float
    stderr: float = math.nan
    description: str = ""

    def as_dict(self) -> dict[str, Any]:
        return {"value": _clean(self.value), "stderr": _clean(self.stderr), "unit": self.unit,
                "initial": _clean(self.initial), "lower": _clean(self.lower),
                "upper": _clean(self.upper), "vary": self.vary}


@dataclass
class FitResult:
    """Result of :func:`fit_hat_curves` (see the module docstring for the definitions).

    ``parameters`` holds one :class:`FitParameter` per parameter (free ones first, in the
    order of ``free``); ``values``, ``stderr``, ``initial``, ``fixed`` and ``units`` are
    views of it.
    """

    model: str
    model_options: dict[str, Any]
    parameters: dict[str, FitParameter]
    covariance: np.ndarray            # order of ``free``; NaN when not estimated
    chi2: float
    reduced_chi2: float
    aic: float
    bic: float
    n_points: int                     # number of residuals (extension + torque values)
    n_free: int
    success: bool
    message: str
    nfev: int
    scale_covar: bool
    errors_known: bool
    use_torque: bool
    torque_err: float | None
    n_penalized: int
    penalty: float
    errorbars: bool
    at_bounds: tuple[str, ...]
    warnings: list[str] = field(default_factory=list)
    residuals: np.ndarray = field(repr=False, default_factory=lambda: np.array([]))
    confidence_intervals: dict[str, list[dict[str, float | None]]] | None = None
    posterior: dict[str, Any] | None = None
    _model: Model | None = field(repr=False, default=None)
    _minimizer: Any = field(repr=False, default=None)
    _lmfit_result: Any = field(repr=False, default=None)

    @property
    def free(self) -> tuple[str, ...]:
        return tuple(n for n, p in self.parameters.items() if p.vary)

    @property
    def values(self) -> dict[str, float]:
        """Best-fit values of the free parameters."""
        return {n: p.value for n, p in self.parameters.items() if p.vary}

    @property
    def stderr(self) -> dict[str, float]:
        """Standard errors of the free parameters (NaN when not estimated)."""
        return {n: p.stderr for n, p in self.parameters.items() if p.vary}

    @property
    def initial(self) -> dict[str, float]:
        """Starting values of the free parameters."""
        return {n: p.initial for n, p in self.parameters.items() if p.vary}

    @property
    def fixed(self) -> dict[str, float]:
        """Every other parameter (the model's and the offsets)."""
        return {n: p.value for n, p in self.parameters.items() if not p.vary}

    @property
    def units(self) -> dict[str, str]:
        return {n: p.unit for n, p in self.parameters.items()}

    @property
    def dof(self) -> int:
        return self.n_points - self.n_free

    @property
    def params(self) -> dict[str, float]:
        """All parameter values at the best fit (free and fixed, offsets included)."""
        return {n: p.value for n, p in self.parameters.items()}

    @property
    def correlation(self) -> np.ndarray:
        with np.errstate(invalid="ignore", divide="ignore"):
            s = np.sqrt(np.diag(self.covariance))
            return self.covariance / np.outer(s, s)

    def curve(self, force: float, turns: Sequence[float] | np.ndarray) -> HatCurve:
        """The fitted model at ``force`` over ``turns`` (data turns; offsets applied)."""
        model = self._model if self._model is not None else get_model(self.model,
                                                                      **self.model_options)
        p = self.params
        t = np.asarray(turns, dtype=float)
        mp = {k: v for k, v in p.items() if k not in ("turns_offset", "extension_offset")}
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"), \
                warnings.catch_warnings():
            warnings.simplefilter("ignore")
            c = model.curve(force, t - p["turns_offset"], mp)
        c.turns = t
        c.extension_nm = c.extension_nm + p["extension_offset"]
        return c

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready dict; non-finite numbers become None.

        ``parameters`` holds the free parameters (covariance rows and columns in the order
        of ``free``), each with value, stderr, unit, initial, lower, upper, vary; ``fixed``
        every other parameter.  ``n_points`` is the number of residuals (data rows, twice
        that with ``use_torque``), ``n_rows`` the data rows; ``reduced_chi2`` is
        ``chi2 / (n_points - n_free)``, as in the text report.  ``warnings`` is a list of
        sentences (empty for a fit without reservations); ``confidence_intervals`` and
        ``posterior`` are None unless requested.
        """
        cov = [[_clean(x) for x in row] for row in np.asarray(self.covariance)]
        return {
            "model": self.model,
            "parameters": {n: self.parameters[n].as_dict() for n in self.free},
            "covariance": cov,
            "reduced_chi2": _clean(self.reduced_chi2),
            "aic": _clean(self.aic),
            "n_points": self.n_points,
            "n_rows": self.n_points // 2 if self.use_torque else self.n_points,
            "bic": _clean(self.bic),
            "chi2": _clean(self.chi2),
            "n_free": self.n_free,
            "free": list(self.free),
            "fixed": {n: {"value": _clean(v), "unit": self.units.get(n, "")}
                      for n, v in self.fixed.items()},
            "initial": {n: _clean(v) for n, v in self.initial.items()},
            "model_options": dict(self.model_options),
            "success": bool(self.success),
            "message": self.message,
            "warnings": list(self.warnings),
            "nfev": self.nfev,
            "scale_covar": self.scale_covar,
            "errors_known": self.errors_known,
            "use_torque": self.use_torque,
            "torque_err": self.torque_err,
            "n_penalized": self.n_penalized,
            "at_bounds": list(self.at_bounds),
            "confidence_intervals": self.confidence_intervals,
            "posterior": self.posterior,
        }

    def report(self, min_correl: float = 0.1) -> str:
        """A text report in the style of lmfit's ``fit_report`` (plus [[Warnings]])."""
        def g(x: float | None, fmt: str = ".6g") -> str:
            return format(x, fmt) if x is not None and math.isfinite(x) else "nan"

        opts = ", ".join(f"{k}={v}" for k, v in self.model_options.items())
        lines = ["[[Model]]", f"    {self.model}" + (f" ({opts})" if opts else "")]
        if self.errors_known:
            weights = "stated errors (extension_err_nm)"
        else:
            weights = (f"unit weights ({DEFAULT_EXTENSION_ERR_NM:g} nm; no extension_err_nm "
                       "column: the reduced chi-square carries the unknown scale)")
        if self.use_torque:
            weights += ("; torque: torque_err = " + (f"{self.torque_err:g} pN nm"
                        if self.torque_err is not None else "torque_err_pNnm column"))
        lines += [
            "[[Fit Statistics]]",
            "    # fitting method   = least_squares (trf), scipy",
            f"    # function evals   = {self.nfev}",
            f"    # data points      = {self.n_points}",
            f"    # variables        = {self.n_free}",
            f"    chi-square         = {g(self.chi2)}",
            f"    reduced chi-square = {g(self.reduced_chi2)}",
            f"    Akaike info crit   = {g(self.aic)}",
            f"    Bayesian info crit = {g(self.bic)}",
            f"    success            = {self.success}",
            f"    message            = {self.message}",
            f"    weights            = {weights}",
            "    covariance         = " + ("scaled by the reduced chi-square" if self.scale_covar
                                          else "not scaled (errors taken as known)"),
        ]
        if self.n_penalized:
            lines.append(f"    penalized points   = {self.n_penalized} (model has no solution)")
        if self.warnings:
            lines.append("[[Warnings]]")
            lines += [f"    - {w}" for w in self.warnings]
        lines.append("[[Variables]]")
        names = list(self.parameters)
        w = max(len(n) for n in names) + 1
        for n in self.free:
            p = self.parameters[n]
            v, s = p.value, p.stderr
            if math.isfinite(s):
                rel = f" ({abs(s / v) * 100:.2f}%)" if v != 0 else ""
                err = f" +/- {g(s, '.4g')}{rel}"
            else:
                err = " +/- (not estimated)"
            bound = " [at bound]" if n in self.at_bounds else ""
            lines.append(f"    {n + ':':{w}} {g(v, '.8g')}{err} (init = {g(p.initial)})"
                         f" {p.unit}{bound}".rstrip())
        for n, v in self.fixed.items():
            unit = self.units.get(n, "")
            lines.append(f"    {n + ':':{w}} {g(v, '.8g')} (fixed) {unit}".rstrip())
        if self.n_free > 1 and self.errorbars:
            c = self.correlation
            pairs = [(abs(c[i, j]), self.free[i], self.free[j], c[i, j])
                     for i in range(self.n_free) for j in range(i + 1, self.n_free)
                     if abs(c[i, j]) >= min_correl]
            lines.append(f"[[Correlations]] (unreported correlations are < {min_correl:.3f})")
            for _, a, b, cij in sorted(pairs, reverse=True):
                lines.append(f"    C({a}, {b}) = {cij:+.4f}")
        if self.confidence_intervals:
            lines.append("[[Confidence Intervals]] (profile likelihood)")
            for n, rows in self.confidence_intervals.items():
                parts = [f"{r['sigma']:g} sigma: [{g(r['lower'], '.6g')}, "
                         f"{g(r['upper'], '.6g')}]" for r in rows]
                lines.append(f"    {n + ':':{w}} " + "; ".join(parts))
        if self.posterior:
            post = self.posterior
            lines.append(f"[[Posterior]] (emcee: {post['nwalkers']} walkers x {post['steps']} "
                         f"steps, burn {post['burn']}, thin {post['thin']})")
            for n, q in post["parameters"].items():
                lines.append(f"    {n + ':':{w}} median {g(q['median'], '.6g')}, 1 sigma "
                             f"[{g(q['lower_1sigma'], '.6g')}, {g(q['upper_1sigma'], '.6g')}], "
                             f"2 sigma [{g(q['lower_2sigma'], '.6g')}, "
                             f"{g(q['upper_2sigma'], '.6g')}]")
        return "\n".join(lines)


# --------------------------------------------------------------------------------------
# fit
# --------------------------------------------------------------------------------------

def _names(arg: str | Sequence[str] | None, what: str) -> tuple[str, ...]:
    if arg is None:
        return ()
    if isinstance(arg, str):
        items = [s.strip() for s in arg.split(",")]
    else:
        items = [str(s).strip() for s in arg]
    items = [s.replace("-", "_") for s in items if s]
    dup = sorted({s for s in items if items.count(s) > 1})
    if dup:
        raise ParameterError(f"{what} names {', '.join(dup)} more than once")
    return tuple(items)


def _check_error_value(name: str, value: object, unit: str) -> float:
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number, got {value!r}") from None
    if not (math.isfinite(x) and x > 0):
        raise ParameterError(f"{name} must be finite and > 0 {unit}, got {value!r}")
    if not MIN_ERROR <= x <= MAX_ERROR:
        raise ParameterError(f"{name} must lie in [{MIN_ERROR:g}, {MAX_ERROR:g}] {unit} "
                             f"(one standard deviation; weights 1/err^2 must stay finite), "
                             f"got {value!r}")
    return x


def _check_data_weights(data: HatData) -> None:
    """Errors in the data arrays (HatData built by hand) must give finite weights."""
    for name in ("extension_err_nm", "torque_err_pNnm"):
        a = getattr(data, name)
        if a is None:
            continue
        bad = np.flatnonzero(~np.isfinite(a) | (a < MIN_ERROR) | (a > MAX_ERROR))
        if bad.size:
            raise ParameterError(f"{name} of point {bad[0] + 1} is {a[bad[0]]!r}: errors must "
                                 f"lie in [{MIN_ERROR:g}, {MAX_ERROR:g}] (weights 1/err^2 must "
                                 "stay finite)")


def _rows_text(rows: np.ndarray, most: int = 10) -> str:
    """Data rows for a message: ``3, 4, 5`` (at most ``most``, then ``...``)."""
    shown = ", ".join(str(int(r)) for r in rows[:most])
    return shown + (" ..." if len(rows) > most else "")


class _Problem:
    """The weighted residuals of one fit, with the no-solution penalty."""

    def __init__(self, data: HatData, m: Model, free: Sequence[str], values: Mapping[str, float],
                 err: np.ndarray, torque_err: np.ndarray | None):
        self.data, self.m, self.free = data, m, tuple(free)
        self.values = dict(values)
        self.err, self.torque_err = err, torque_err
        self.groups = data.groups()
        self.model_names = [s.name for s in m.specs]
        #: the forces whose curve the model refused at the last evaluation: force ->
        #: (the exception, the data rows of that force); their points are penalised
        self.refused: dict[float, tuple[Exception, np.ndarray]] = {}
        self.penalty = math.inf

    def refusals(self) -> list[str]:
        """The model's own messages for the forces it refused at the last evaluation, one
        per distinct message, each with its forces and data rows ("at every force" when
        it refused them all)."""
        by_text: dict[str, list[float]] = {}
        for F, (exc, _) in self.refused.items():
            by_text.setdefault(str(exc), []).append(F)
        out = []
        for text, forces in by_text.items():
            if len(forces) == len(self.groups):
                out.append(f"{text} (at every force)")
                continue
            rows = np.concatenate([self.refused[F][1] for F in forces])
            where = ", ".join(f"{F:g}" for F in forces)
            out.append(f"F = {where} pN (data rows {_rows_text(rows)}): {text}")
        return out

    def raw(self, p: Mapping[str, float]) -> np.ndarray:
        data = self.data
        mp = {n: p[n] for n in self.model_names}
        ext = np.full(data.n_points, np.nan)
        tor = np.full(data.n_points, np.nan)
        refused: dict[float, tuple[Exception, np.ndarray]] = {}
        for F, idx in self.groups:
            try:
                with np.errstate(all="ignore"), warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    c = self.m.curve(F, data.turns[idx] - p["turns_offset"], mp)
            except (PlectonemeError, ArithmeticError, ValueError) as exc:
                refused[F] = (exc, data.rows[idx])
                continue
            ext[idx] = c.extension_nm
            tor[idx] = c.torque_pNnm
        self.refused = refused
        with np.errstate(all="ignore"):
            r = (ext + p["extension_offset"] - data.extension_nm) / self.err
            if self.torque_err is not None:
                assert data.torque_pNnm is not None
                r = np.concatenate([r, (tor - data.torque_pNnm) / self.torque_err])
        return r

    def raw_x(self, x: np.ndarray) -> np.ndarray:
        p = dict(self.values)
        p.update(zip(self.free, (float(v) for v in x)))
        return self.raw(p)

    def penalised(self, r: np.ndarray) -> np.ndarray:
        return np.where(np.isfinite(r), r, self.penalty)

    def lmfit_residual(self, params: Any) -> np.ndarray:
        p = dict(self.values)
        p.update({n: float(params[n].value) for n in params if n in self.values})
        return self.penalised(self.raw(p))


@dataclass
class _LeastSquaresOutcome:
    """What fit_hat_curves reads of a least-squares run (the attributes lmfit's
    MinimizerResult had for it)."""

    x: np.ndarray
    success: bool
    status: int | None
    message: str
    nfev: int
    jac: Any
    active_mask: np.ndarray
    aborted: bool


class _Abort(Exception):
    pass


def _least_squares(fun: Any, x0: np.ndarray, lb: np.ndarray, ub: np.ndarray,
                   max_nfev: int | None) -> _LeastSquaresOutcome:
    """scipy.optimize.least_squares as lmfit 1.x's Minimizer.least_squares runs it.

    Trust-region reflective, '2-point' Jacobian, ftol = xtol = gtol = 1e-8, x_scale 'jac',
    the bounds as given; every residual evaluation (the Jacobian's included) is counted,
    and the run is aborted beyond max_nfev of them (default 2000 (k + 1), as lmfit), with
    the last point tried as the result; nfev is lmfit's count.
    """
    from scipy.optimize import least_squares

    limit = int(max_nfev) if max_nfev is not None else 2000 * (x0.size + 1)
    count = [0]
    last = [np.array(x0, dtype=float)]

    def counted(xx: np.ndarray) -> np.ndarray:
        count[0] += 1
        last[0] = np.array(xx, dtype=float)
        if count[0] > limit:
            raise _Abort
        return fun(xx)

    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        try:
            ret = least_squares(counted, x0, bounds=(lb, ub), jac="2-point", method="trf",
                                ftol=1e-8, xtol=1e-8, gtol=1e-8, x_scale="jac",
                                max_nfev=2 * limit)
        except _Abort:
            return _LeastSquaresOutcome(
                x=last[0], success=False, status=None, aborted=True, nfev=limit,
                message=f"Fit aborted: number of function evaluations > {limit}",
                jac=None, active_mask=np.zeros(x0.size))
    return _LeastSquaresOutcome(x=np.atleast_1d(ret.x), success=bool(ret.success),
                                status=ret.status, message=str(ret.message), aborted=False,
                                nfev=count[0], jac=ret.jac, active_mask=ret.active_mask)


def _lmfit_best(result: FitResult) -> Any:
    """The best fit as an lmfit MinimizerResult (parameters with bounds and our standard
    errors, chi-square, degrees of freedom), for lmfit.conf_interval and emcee; built
    once, on first use, so that a plain fit does not import lmfit."""
    if result._lmfit_result is None:
        import lmfit
        from lmfit.minimizer import MinimizerResult

        params = lmfit.Parameters()
        for n in result.free:
            par = result.parameters[n]
            params.add(n, value=par.value, min=par.lower, max=par.upper, vary=True)
            params[n].stderr = float(par.stderr) if result.errorbars else None
        best = MinimizerResult()
        best.params = params
        best.var_names = list(result.free)
        best.init_vals = [result.parameters[n].initial for n in result.free]
        best.residual = np.asarray(result.residuals, dtype=float)
        best._calculate_statistics()
        best.errorbars = result.errorbars
        best.success = result.success
        result._lmfit_result = best
    return result._lmfit_result


#: the options of the domains model (get_model("domains", ...); one list, the registry's)
DOMAINS_OPTIONS = MODEL_OPTIONS["domains"]


def fit_hat_curves(data: HatData, model: str = DEFAULT_MODEL,
                   free: str | Sequence[str] = ("bend_modulus", "twist_modulus"),
                   fixed: Mapping[str, float] | None = None,
                   initial: Mapping[str, float] | None = None,
                   model_options: Mapping[str, Any] | None = None, *,
                   use_torque: bool = False, torque_err: float | None = None,
                   scale_covar: bool | None = None, max_nfev: int | None = None,
                   ci: bool | Sequence[float] = False, emcee: int | None = None,
                   emcee_options: Mapping[str, Any] | None = None) -> FitResult:
    """Weighted least-squares fit of ``model`` to ``data`` (see the module docstring).

    ``free``: names of the fitted parameters (a sequence or a comma-separated string);
    ``fixed``: values for other parameters (defaults otherwise); ``initial``: starting
    values of free parameters (defaults otherwise); ``model_options``: options of the
    model (purohit2008 only: closure, ...).  ``use_torque`` adds torque residuals with
    the error ``torque_err`` (pN nm; or the data's ``torque_err_pNnm`` column).
    ``scale_covar``: None (auto: scale the covariance by the reduced chi-square unless
    every residual has a stated error), True or False.  ``ci``: True (1 and 2 sigma) or
    the sigmas of profile-likelihood intervals (:func:`confidence_intervals`).
    ``emcee``: number of steps of a posterior sample (:func:`sample_posterior`, options
    in ``emcee_options``).  Raises ParameterError for bad arguments, also when the model
    refuses the points of some force at the starting (and fixed) values (the message
    quotes the model's), and NoSolutionError when the model has no solution for any point
    at the starting values.
    """
    if not isinstance(data, HatData):
        raise ParameterError("data must be a HatData (see load_hat_data), got "
                             f"{type(data).__name__}")
    options = dict(model_options or {})
    if options and model not in ("purohit2008", "domains"):
        raise ParameterError(f"model options ({', '.join(options)}) only apply to purohit2008 "
                             f"and domains, not {model}")
    unknown = sorted(set(options) - set(DOMAINS_OPTIONS)) if model == "domains" else []
    if unknown:
        raise ParameterError(f"model options of domains are {', '.join(DOMAINS_OPTIONS)}; "
                             f"got {', '.join(unknown)}")
    try:
        m = get_model(model, **options)
    except TypeError as exc:
        raise ParameterError(f"bad model option for {model}: {exc}") from None
    specs: dict[str, ParamSpec] = {s.name: s for s in m.specs + OFFSET_SPECS}
    allowed = ", ".join(specs)

    def check_name(n: str, what: str) -> str:
        if n not in specs:
            raise ParameterError(f"unknown {what} parameter {n!r} for model {model}; allowed: "
                                 f"{allowed}")
        return n

    free_names = _names(free, "free")
    if not free_names:
        raise ParameterError(f"free must name at least one parameter (allowed: {allowed})")
    for n in free_names:
        check_name(n, "free")
        if n in DISCRETE_PARAMETERS:
            raise ParameterError(f"{n} is a discrete switch of {model}, it cannot be fitted; "
                                 "set it with fixed")
        why = m.inert_parameters.get(n)
        if why:
            raise ParameterError(f"{n} has no effect on {model}'s extension and torque "
                                 f"({why}): it cannot be fitted")
    fixed_in = {check_name(str(k).replace("-", "_"), "fixed"): v for k, v in (fixed or {}).items()}
    both = [n for n in free_names if n in fixed_in]
    if both:
        raise ParameterError(f"{', '.join(both)} cannot be both free and fixed")
    init_in = {check_name(str(k).replace("-", "_"), "initial"): v
               for k, v in (initial or {}).items()}
    not_free = [n for n in init_in if n not in free_names]
    if not_free:
        raise ParameterError(f"initial values given for {', '.join(not_free)}, which are not "
                             f"free (free: {', '.join(free_names)}); use fixed for them")

    values = {n: s.default for n, s in specs.items()}
    for n, v in fixed_in.items():
        values[n] = specs[n].check(v)
    for n, v in init_in.items():
        values[n] = specs[n].check(v)

    torque_weights: np.ndarray | None = None
    if use_torque:
        if not data.has_torque:
            raise ParameterError("use_torque (--use-torque) needs torques: a torque_pNnm "
                                 "column with values in the data")
        if torque_err is None:
            if data.torque_err_pNnm is None:
                raise ParameterError("use_torque (--use-torque) needs the torques' errors: "
                                     "torque_err (--torque-err, pN nm, > 0) or a "
                                     "torque_err_pNnm column in the data")
            torque_weights = np.asarray(data.torque_err_pNnm, dtype=float)
        else:
            torque_err = _check_error_value("torque_err", torque_err, "pN nm")
            torque_weights = np.full(data.n_points, torque_err)
    elif torque_err is not None:
        raise ParameterError("torque_err is only used with use_torque=True")
    _check_data_weights(data)
    ci_sigmas = _ci_sigmas(ci)
    if max_nfev is not None and (isinstance(max_nfev, bool) or not isinstance(
            max_nfev, (int, np.integer)) or max_nfev < 1):
        raise ParameterError("max_nfev (the fit's limit on residual evaluations) must be a "
                             f"positive integer or None, got {max_nfev!r}")
    if emcee is not None:
        _check_emcee_args(emcee, len(free_names), emcee_options)

    k = len(free_names)
    n_res = data.n_points * (2 if use_torque else 1)
    if n_res <= k:
        skipped = f" ({'; '.join(data.notes)})" if data.notes else ""
        raise ParameterError(f"{n_res} residuals for {k} free parameters: need more data "
                             f"points than free parameters{skipped}")
    errors_known = data.has_errors
    scale = (not errors_known) if scale_covar is None else bool(scale_covar)
    err = data.extension_err_nm if data.extension_err_nm is not None else \
        np.full(data.n_points, DEFAULT_EXTENSION_ERR_NM)
    prob = _Problem(data, m, free_names, values, err, torque_weights)

    x0 = np.array([values[n] for n in free_names], dtype=float)
    lb = np.array([specs[n].lower for n in free_names], dtype=float)
    ub = np.array([specs[n].upper for n in free_names], dtype=float)
    r0 = prob.raw_x(x0)
    ok0 = np.isfinite(r0)
    start = ", ".join(f"{n} = {v:g}" for n, v in zip(free_names, x0.tolist()))
    out_of_range = {F: v for F, v in prob.refused.items() if isinstance(v[0], ParameterError)}
    if out_of_range:
        # the model refuses these forces' points at the starting and fixed values: that is
        # bad input, said in the model's own words (penalised, it used to end in a fit
        # without success that said only "no model solution")
        prob.refused = out_of_range
        rows_too = "" if len(out_of_range) == len(prob.groups) else ", or leave those rows out"
        raise ParameterError(f"model {model} refuses the data at the starting values ({start}) "
                             f"and the fixed ones: {'; '.join(prob.refusals())}; change the "
                             f"starting or fixed values{rows_too}")
    if not ok0.any():
        why = f" ({'; '.join(prob.refusals())})" if prob.refused else ""
        raise NoSolutionError(f"model {model} has no solution for any data point at the starting "
                              f"values ({start}){why}; change the starting or fixed values")
    prob.penalty = max(MIN_PENALTY, 10.0 * float(np.max(np.abs(r0[ok0]))))

    # scipy's least_squares exactly as lmfit's Minimizer.least_squares calls it (the
    # same method, tolerances, bounds and evaluation limit; lmfit itself, ~1 s to import,
    # is loaded only for confidence intervals and posteriors: _lmfit_best)
    out = _least_squares(lambda xx: prob.penalised(prob.raw_x(xx)), x0, lb, ub, max_nfev)
    x = np.array(out.x, dtype=np.float64)
    r_best = prob.raw_x(x)
    penalized = ~np.isfinite(r_best)
    n_pen = int(penalized.sum())
    r_fin = prob.penalised(r_best)
    chi2 = float(np.sum(r_fin ** 2))
    dof = n_res - k
    redchi = chi2 / dof
    chi2_for_ic = max(chi2, 1e-250 * n_res)  # as lmfit: avoid log(0) for a perfect fit
    neg2ll = n_res * math.log(chi2_for_ic / n_res)
    aic = neg2ll + 2.0 * k
    bic = neg2ll + math.log(n_res) * k

    notes: list[str] = []
    warn: list[str] = [f"data: {note}" for note in data.notes]
    aborted = bool(getattr(out, "aborted", False))
    success = bool(out.success) and not aborted
    msg = str(getattr(out, "message", "") or "")
    if not success:
        status = getattr(out, "status", None)
        why = "function-evaluation limit reached" if aborted else f"status {status}"
        notes.append(f"least_squares did not converge ({why})")
        warn.append(f"the fit did not converge ({why}): the values are not a best fit")
    if n_pen:
        success = False
        rows = data.rows[np.flatnonzero(penalized[:data.n_points] |
                                        (penalized[data.n_points:] if use_torque else False))]
        shown = ", ".join(str(int(r)) for r in rows[:10]) + (" ..." if rows.size > 10 else "")
        said = prob.refusals()
        why = f" (the model refuses {'; '.join(said)})" if said else ""
        text = (f"{n_pen} residual(s) have no model solution at the best fit (data rows "
                f"{shown}){why} and carry the penalty {prob.penalty:.3g}: chi-square, AIC and "
                "errors are not meaningful; exclude those points or change the model")
        notes.append(text)
        warn.append(text)

    # covariance: our rank-checked SVD of the Jacobian of the weighted residuals
    jac = getattr(out, "jac", None)
    if jac is None or np.shape(jac) != (n_res, k) or aborted:
        with np.errstate(all="ignore"):
            jac = _forward_jacobian(lambda xx: prob.penalised(prob.raw_x(xx)), x, lb, ub)
    cov, cov_note, cond = covariance_from_jacobian(jac, redchi, scale, free_names)
    errorbars = not cov_note
    if cov_note:
        notes.append(cov_note)
        warn.append(cov_note + ": no standard errors")
    with np.errstate(invalid="ignore"):
        stderr = np.sqrt(np.diag(cov))
    active = np.asarray(getattr(out, "active_mask", np.zeros(k)))
    if active.shape != (k,):
        active = np.zeros(k)
    span = ub - lb
    near = (np.abs(x - lb) <= BOUND_RTOL * span) | (np.abs(ub - x) <= BOUND_RTOL * span)
    at_bounds = tuple(free_names[i] for i in range(k) if active[i] != 0 or near[i])
    if at_bounds:
        notes.append(f"{', '.join(at_bounds)} at a bound: standard error(s) not meaningful")
        warn.append(f"{', '.join(at_bounds)} at a bound of the allowed range: the fit is "
                    "limited by the bound and the standard error is not meaningful")
    warn += _quality_warnings(data, free_names, x, stderr, cov, cond, errorbars, chi2, dof,
                              errors_known, scale)
    if notes:
        msg = msg.rstrip(".") + ". " + "; ".join(notes) + "."

    parameters: dict[str, FitParameter] = {}
    for i, n in enumerate(free_names):
        s = specs[n]
        parameters[n] = FitParameter(n, float(x[i]), s.unit, s.lower, s.upper, True,
                                     float(x0[i]), float(stderr[i]), s.description)
    for n, s in specs.items():
        if n not in parameters:
            parameters[n] = FitParameter(n, float(values[n]), s.unit, s.lower, s.upper, False,
                                         float(values[n]), math.nan, s.description)
    result = FitResult(
        model=model, model_options=options, parameters=parameters, covariance=cov, chi2=chi2,
        reduced_chi2=redchi, aic=aic, bic=bic, n_points=n_res, n_free=k, success=success,
        message=msg, nfev=int(out.nfev), scale_covar=scale, errors_known=errors_known,
        use_torque=bool(use_torque), torque_err=torque_err if use_torque else None,
        n_penalized=n_pen, penalty=prob.penalty, errorbars=errorbars, at_bounds=at_bounds,
        warnings=warn, residuals=r_fin, _model=m, _minimizer=(prob, scale))
    if ci_sigmas:
        confidence_intervals(result, ci_sigmas)
    if emcee is not None:
        sample_posterior(result, emcee, **dict(emcee_options or {}))
    return result


def _quality_warnings(data: HatData, free: Sequence[str], x: np.ndarray, stderr: np.ndarray,
                      cov: np.ndarray, cond: float, errorbars: bool, chi2: float, dof: int,
                      errors_known: bool, scale: bool) -> list[str]:
    """Sentences on a poorly determined fit (issue 12, item 4)."""
    # the chi-square distribution's tails from scipy.special, which scipy.stats' chi2 calls
    # (chdtrc, chdtr): the same numbers without importing scipy.stats (~0.5 s)
    from scipy.special import chdtr, chdtrc

    out: list[str] = []
    if np.unique(data.turns).size == 1:
        out.append(f"every data point is at one turns value ({data.turns[0]:g}): a hat curve "
                   "needs points at several turns; the parameters are not determined by the "
                   "shape of the curve")
    else:
        single = [F for F, idx in data.groups() if np.unique(data.turns[idx]).size == 1]
        if single:
            out.append("force(s) " + ", ".join(f"{F:g}" for F in single) + " pN have every "
                       "point at one turns value")
    if errors_known and not scale and dof > 0:
        p_hi = float(chdtrc(dof, chi2))    # scipy.stats.chi2.sf(chi2, dof)
        p_lo = float(chdtr(dof, chi2))     # scipy.stats.chi2.cdf(chi2, dof)
        if p_hi < CHI2_WARN_P:
            out.append(f"reduced chi-square {chi2 / dof:.3g} is far above 1 for {dof} degrees "
                       f"of freedom (p = {p_hi:.1e}): the model does not describe the data "
                       "within the stated errors (wrong model, or errors too small); the "
                       "standard errors are then too small")
        elif p_lo < CHI2_WARN_P:
            out.append(f"reduced chi-square {chi2 / dof:.3g} is far below 1 for {dof} degrees "
                       f"of freedom (p = {p_lo:.1e}): the stated errors look too large")
    if errorbars:
        if cond > NEAR_SINGULAR_CONDITION:
            out.append(f"near-singular covariance (condition number {cond:.2g} of the scaled "
                       "Jacobian): the free parameters are nearly degenerate and their errors "
                       "unreliable; fix one of them or add data that separates them")
        k = len(free)
        with np.errstate(invalid="ignore", divide="ignore"):
            s = np.sqrt(np.diag(cov))
            corr = cov / np.outer(s, s)
        strong = [(free[i], free[j], corr[i, j]) for i in range(k) for j in range(i + 1, k)
                  if abs(corr[i, j]) > 0.999]
        for a, b, c in strong:
            out.append(f"{a} and {b} are correlated at {c:+.4f}: individually poorly determined "
                       "(consider ci=True / --ci or a posterior)")
        loose = [f"{free[i]} ({abs(stderr[i] / x[i]) * 100:.3g}%)" for i in range(k)
                 if x[i] != 0 and math.isfinite(stderr[i]) and abs(stderr[i] / x[i]) > 1.0]
        if loose:
            out.append("relative standard error above 100 % for " + ", ".join(loose) +
                       ": not determined by these data")
    return out


# --------------------------------------------------------------------------------------
# profile-likelihood confidence intervals and posterior (lmfit)
# --------------------------------------------------------------------------------------

def _ci_sigmas(ci: bool | Sequence[float] | None) -> tuple[float, ...]:
    if ci is None or ci is False:
        return ()
    if ci is True:
        return DEFAULT_CI_SIGMAS
    try:
        sig = tuple(float(s) for s in ci)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise ParameterError(f"ci must be True or a list of sigmas, got {ci!r}") from None
    lo, hi = CI_SIGMA_RANGE
    if not sig or not all(math.isfinite(s) and lo <= s <= hi for s in sig):
        raise ParameterError(f"ci sigmas must lie in [{lo:g}, {hi:g}] (numbers of standard "
                             f"deviations, not probabilities: 1 sigma is 0.683, 2 is 0.954), got "
                             f"{ci!r}")
    return tuple(sorted(set(sig)))


def _lmfit_sigma(s: float) -> float:
    """``s`` sigma as :func:`lmfit.conf_interval` takes it: it reads a value below 1 as a
    probability, so s < 1 is passed as its probability erf(s / sqrt 2) (before, 0.5 sigma
    was computed at probability 0.5 and every interval came back open)."""
    return s if s >= 1.0 else math.erf(s / math.sqrt(2.0))


def _check_emcee_args(steps: object, k: int, options: Mapping[str, Any] | None) -> None:
    if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or not \
            10 <= int(steps) <= 1_000_000:
        raise ParameterError(f"emcee steps must be an integer in [10, 1000000], got {steps!r}")
    opts = dict(options or {})
    unknown = set(opts) - {"nwalkers", "burn", "thin", "seed"}
    if unknown:
        raise ParameterError(f"unknown emcee option(s) {', '.join(sorted(unknown))}; allowed: "
                             "nwalkers, burn, thin, seed")


def confidence_intervals(result: FitResult, sigmas: Sequence[float] = DEFAULT_CI_SIGMAS,
                         maxiter: int = 200) -> dict[str, list[dict[str, float | None]]]:
    """Profile-likelihood intervals of every free parameter (:func:`lmfit.conf_interval`).

    Stored in ``result.confidence_intervals`` as {name: [{"sigma", "probability",
    "lower", "upper"}, ...]} (None where chi-square does not rise enough within the
    bounds) and returned.  Needs standard errors (for the first steps) and no penalised
    points; otherwise a warning is added and {} returned.
    """
    sig = _ci_sigmas(tuple(sigmas))
    if result._minimizer is None:
        raise ParameterError("confidence_intervals needs a FitResult made by fit_hat_curves")
    if not result.errorbars or result.n_penalized:
        why = "no standard errors" if not result.errorbars else "penalised points"
        result.warnings.append(f"confidence intervals not computed: {why}")
        result.confidence_intervals = {}
        return {}
    import lmfit
    from scipy import stats

    prob, scale = result._minimizer
    best = _lmfit_best(result)
    errors_known = not scale

    def chi2_test(best_fit: Any, new_fit: Any) -> float:
        nfix = best_fit.nvarys - new_fit.nvarys
        return float(stats.chi2.cdf(max(new_fit.chisqr - best_fit.chisqr, 0.0), nfix))

    single = result.n_free == 1
    out: dict[str, list[dict[str, float | None]]] = {}
    caught: list[str] = []
    params = best.params.copy()
    if single:
        # lmfit cannot refit zero variables: profile chi-square directly
        out = _profile_single(result, sig, errors_known)
    else:
        mini = lmfit.Minimizer(prob.lmfit_residual, params, scale_covar=scale,
                               nan_policy="raise")
        with warnings.catch_warnings(record=True) as wlist, np.errstate(all="ignore"):
            warnings.simplefilter("always")
            try:
                table = lmfit.conf_interval(mini, best, sigmas=[_lmfit_sigma(s) for s in sig],
                                            maxiter=maxiter,
                                            prob_func=chi2_test if errors_known else None)
            except (lmfit.minimizer.MinimizerException, ValueError, RuntimeError) as exc:
                result.warnings.append(f"confidence intervals not computed: {exc}")
                result.confidence_intervals = {}
                return {}
        caught = sorted({str(w.message) for w in wlist
                         if "Bound reached" in str(w.message) or "maxiter" in str(w.message)})
        for n in result.free:
            rows = table.get(n, [])
            v = result.parameters[n].value
            entry = []
            for s in sig:
                p = float(stats.chi2.cdf(s * s, 1))
                lo = [val for pr, val in rows if abs(pr - p) < 1e-6 and val <= v]
                hi = [val for pr, val in rows if abs(pr - p) < 1e-6 and val >= v]
                entry.append({"sigma": s, "probability": p,
                              "lower": _clean(min(lo)) if lo else None,
                              "upper": _clean(max(hi)) if hi else None})
            out[n] = entry
    for text in caught:
        result.warnings.append(f"confidence intervals: {text}")
    missing = sorted({n for n, rows in out.items() for r in rows
                      if r["lower"] is None or r["upper"] is None})
    if missing:
        result.warnings.append("confidence interval open (chi-square does not rise enough "
                               f"within the bounds) for {', '.join(missing)}")
    result.confidence_intervals = out
    return out


def _profile_single(result: FitResult, sigmas: Sequence[float], errors_known: bool
                    ) -> dict[str, list[dict[str, float | None]]]:
    """Profile of chi-square in the only free parameter (bisection on each side)."""
    from scipy import stats

    prob, _ = result._minimizer
    name = result.free[0]
    par = result.parameters[name]
    chi_best, dof = result.chi2, result.dof

    def chi2_at(v: float) -> float:
        with np.errstate(all="ignore"):
            r = prob.penalised(prob.raw_x(np.array([v])))
        return float(np.sum(r * r))

    def target(p: float) -> float:
        if errors_known:
            return chi_best + float(stats.chi2.ppf(p, 1))
        return chi_best * (1.0 + float(stats.f.ppf(p, 1, dof)) / dof)

    entry = []
    step0 = par.stderr if math.isfinite(par.stderr) and par.stderr > 0 else \
        1e-3 * max(abs(par.value), 1.0)
    for s in sigmas:
        p = float(stats.chi2.cdf(s * s, 1))
        want = target(p)
        ends: list[float | None] = []
        for sign, bound in ((-1.0, par.lower), (1.0, par.upper)):
            inner, outer = par.value, par.value
            step = step0 * s
            found = False
            for _ in range(60):
                outer = min(max(par.value + sign * step, par.lower), par.upper)
                if chi2_at(outer) >= want:
                    found = True
                    break
                inner = outer
                if outer == bound:
                    break
                step *= 2.0
            if not found:
                ends.append(None)
                continue
            for _ in range(60):
                mid = 0.5 * (inner + outer)
                if chi2_at(mid) >= want:
                    outer = mid
                else:
                    inner = mid
            ends.append(0.5 * (inner + outer))
        entry.append({"sigma": s, "probability": p, "lower": _clean(ends[0]),
                      "upper": _clean(ends[1])})
    return {name: entry}


def sample_posterior(result: FitResult, steps: int = 1000, nwalkers: int | None = None,
                     burn: int | None = None, thin: int = 1, seed: int | None = 0
                     ) -> dict[str, Any]:
    """Posterior sample of the free parameters by lmfit's ``emcee`` method (flat priors).

    Starts the walkers at the best fit.  With stated errors the likelihood uses them
    (``is_weighted``); without, lmfit samples the unknown scale as ``__lnsigma`` too.
    Stored in ``result.posterior`` and returned: per parameter the median and the 1- and
    2-sigma quantiles (15.87/84.13 %, 2.28/97.72 %), the correlation matrix, the mean
    acceptance fraction and the autocorrelation times (None when the chain is too short
    to estimate them, with a warning).  ``result.posterior_chain`` is not kept in JSON.
    """
    try:
        import emcee as _emcee  # noqa: F401
    except ImportError:
        raise ParameterError("the posterior needs the emcee package: pip install "
                             "'plectoneme[bayes]'") from None
    import lmfit

    if result._minimizer is None:
        raise ParameterError("sample_posterior needs a FitResult made by fit_hat_curves")
    k = result.n_free
    _check_emcee_args(steps, k, None)
    steps = int(steps)
    nw = int(nwalkers) if nwalkers is not None else max(16, 4 * (k + 1))
    nw += nw % 2
    if nw < 2 * (k + 1):
        raise ParameterError(f"nwalkers must be >= {2 * (k + 1)} for {k} free parameters, "
                             f"got {nwalkers!r}")
    b = int(burn) if burn is not None else steps // 4
    if not 0 <= b < steps:
        raise ParameterError(f"burn must lie in [0, steps), got {burn!r}")
    if int(thin) < 1 or (steps - b) // int(thin) < 1:
        raise ParameterError(f"thin must be >= 1 and leave samples after burn, got {thin!r}")
    if nw * steps > MAX_EMCEE_EVALUATIONS:
        raise ParameterError(f"emcee: walkers x steps = {nw * steps} model evaluations exceeds "
                             f"{MAX_EMCEE_EVALUATIONS}; use fewer steps or walkers")
    prob, scale = result._minimizer
    best = _lmfit_best(result)
    params = best.params.copy()
    is_weighted = not scale
    if not is_weighted:
        params.add("__lnsigma", value=math.log(math.sqrt(max(result.reduced_chi2, 1e-300))),
                   min=-50.0, max=50.0)
    mini = lmfit.Minimizer(prob.lmfit_residual, params, nan_policy="raise")
    printed = io.StringIO()
    with warnings.catch_warnings(), np.errstate(all="ignore"), \
            contextlib.redirect_stdout(printed):
        warnings.simplefilter("ignore")
        em = mini.minimize(method="emcee", params=params, steps=steps, nwalkers=nw, burn=b,
                           thin=int(thin), is_weighted=is_weighted, seed=seed, progress=False)
    chain = np.asarray(em.chain)
    chain = chain.reshape(-1, chain.shape[-1])
    names = list(em.var_names)
    summary: dict[str, dict[str, float | None]] = {}
    for j, n in enumerate(names):
        if n not in result.free:
            continue
        q = np.percentile(chain[:, j], [2.275, 15.865, 50.0, 84.135, 97.725])
        summary[n] = {"median": _clean(q[2]), "lower_1sigma": _clean(q[1]),
                      "upper_1sigma": _clean(q[3]), "lower_2sigma": _clean(q[0]),
                      "upper_2sigma": _clean(q[4])}
    idx = [names.index(n) for n in result.free]
    with np.errstate(all="ignore"):
        corr = np.corrcoef(chain[:, idx].T) if k > 1 else np.ones((1, 1))
    acor = getattr(em, "acor", None)
    post: dict[str, Any] = {
        "method": "emcee", "steps": steps, "nwalkers": nw, "burn": b, "thin": int(thin),
        "seed": seed, "n_samples": int(chain.shape[0]),
        "acceptance_fraction": _clean(float(np.mean(em.acceptance_fraction))),
        "autocorrelation_time": ({n: _clean(float(a)) for n, a in zip(names, acor)
                                  if n in result.free} if acor is not None else None),
        "parameters": summary,
        "correlation": [[_clean(v) for v in row] for row in np.atleast_2d(corr)],
    }
    if acor is None:
        result.warnings.append(f"posterior: chain of {steps} steps too short to estimate the "
                               "autocorrelation time reliably; run more steps")
    elif any(math.isfinite(a) and 50 * a > steps for a in np.asarray(acor, dtype=float)):
        result.warnings.append(f"posterior: {steps} steps is fewer than 50 autocorrelation "
                               f"times (max {float(np.max(acor)):.3g}); run more steps")
    result.posterior = post
    result.posterior_chain = chain[:, idx]  # type: ignore[attr-defined]
    return post


# --------------------------------------------------------------------------------------
# synthetic data and plots
# --------------------------------------------------------------------------------------

def simulate_hat_data(model: str, forces: Sequence[float], turns: Sequence[float] | np.ndarray,
                      params: Mapping[str, float] | None = None, noise_nm: float = 0.0,
                      seed: int | None = 0, torque_noise_pNnm: float | None = None,
                      model_options: Mapping[str, Any] | None = None,
                      with_errors: bool = True) -> HatData:
    """Synthetic data: ``model`` at each force over ``turns`` plus seeded Gaussian noise.

    ``params`` may include ``turns_offset`` and ``extension_offset``.  With
    ``with_errors`` the column extension_err_nm = ``noise_nm`` is filled in (needs
    ``noise_nm`` > 0).  The torque column is included when ``torque_noise_pNnm`` is given.
    Raises DataError if the model has no solution at some point.
    """
    m = get_model(model, **dict(model_options or {}))
    p = dict(params or {})
    t_off = float(p.pop("turns_offset", 0.0))
    e_off = float(p.pop("extension_offset", 0.0))
    t = np.asarray(turns, dtype=float)
    rng = np.random.default_rng(seed)
    F_all, t_all, e_all, q_all = [], [], [], []
    for F in forces:
        with np.errstate(invalid="ignore", divide="ignore"):
            c = m.curve(F, t - t_off, p)
        if not np.all(np.isfinite(c.extension_nm)):
            bad = t[~np.isfinite(c.extension_nm)]
            raise DataError(f"{model} has no solution at F = {F:g} pN for turns "
                            f"{', '.join(f'{b:g}' for b in bad[:5])}")
        F_all.append(np.full(t.size, float(F)))
        t_all.append(t)
        e_all.append(c.extension_nm + e_off + noise_nm * rng.standard_normal(t.size))
        if torque_noise_pNnm is not None:
            q_all.append(c.torque_pNnm + torque_noise_pNnm * rng.standard_normal(t.size))
    return HatData.from_arrays(
        np.concatenate(F_all), np.concatenate(t_all), np.concatenate(e_all),
        noise_nm if with_errors else None,
        np.concatenate(q_all) if torque_noise_pNnm is not None else None,
        source=f"simulated {model}")


def plot_fit(data: HatData, result: FitResult, path: str | Path, points: int = 400) -> Path:
    """PNG: one panel per force, extension vs turns, data (with error bars) and the fit.

    With a torque fit (``result.use_torque``) each force gets a second panel, torque vs
    turns (error bars: ``torque_err``).  Returns the path.
    """
    out = Path(path)
    if out.suffix.lower() != ".png":
        raise ParameterError(f"plot path must end in .png, got {str(path)!r}")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    groups = data.groups()
    kinds = ("extension", "torque") if result.use_torque and data.has_torque else ("extension",)
    panels = [(F, idx, kind) for F, idx in groups for kind in kinds]
    n = len(panels)
    ncols = min(n, 3 if len(kinds) == 1 else 2)
    nrows = math.ceil(n / ncols)
    fig = Figure(figsize=(4.2 * ncols, 3.4 * nrows), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, ncols, squeeze=False)
    curves: dict[float, HatCurve | str] = {}
    for ax, (F, idx, kind) in zip(axes.flat, panels):
        t = data.turns[idx]
        span = float(t.max() - t.min()) or 1.0
        grid = np.linspace(t.min() - 0.02 * span, t.max() + 0.02 * span, points)
        if F not in curves:
            try:
                curves[F] = result.curve(F, grid)
            except PlectonemeError as exc:
                curves[F] = str(exc)
        if kind == "extension":
            y = data.extension_nm[idx]
            yerr = data.extension_err_nm[idx] if data.extension_err_nm is not None else None
            ylabel = "extension (nm)"
        else:
            assert data.torque_pNnm is not None
            y = data.torque_pNnm[idx]
            yerr = np.full(idx.size, result.torque_err) if result.torque_err else None
            ylabel = "torque (pN nm)"
        ax.errorbar(t, y, yerr=yerr, fmt="o", ms=3, lw=0.8, color="0.3", label="data")
        c = curves[F]
        if isinstance(c, HatCurve):
            yfit = c.extension_nm if kind == "extension" else c.torque_pNnm
            ax.plot(c.turns, yfit, "-", color="C3", lw=1.5, label=f"{result.model} fit")
        else:
            ax.text(0.5, 0.5, f"no model curve:\n{c}", transform=ax.transAxes, ha="center",
                    fontsize=7, wrap=True)
        ax.set_title(f"F = {F:g} pN")
        ax.set_xlabel("added turns")
        ax.set_ylabel(ylabel)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    axes.flat[0].legend(fontsize=8)

    def label(name: str) -> str:
        s = result.stderr[name]
        return f"{name} = {result.values[name]:.4g}" + (f" +/- {s:.2g}" if math.isfinite(s) else "")

    txt = ", ".join(label(name) for name in result.free)
    fig.suptitle(f"{result.model}: {txt}; reduced chi2 = {result.reduced_chi2:.3g}", fontsize=9)
    fig.savefig(out, dpi=120)
    return out


__all__ = [
    "OFFSET_SPECS",
    "OPTIONAL_COLUMNS",
    "REQUIRED_COLUMNS",
    "DataError",
    "FitParameter",
    "FitResult",
    "HatData",
    "confidence_intervals",
    "covariance_from_jacobian",
    "fit_hat_curves",
    "load_hat_data",
    "plot_fit",
    "sample_posterior",
    "simulate_hat_data",
    "write_hat_data",
]
