"""``plectoneme fit``: fit a model's hat curves to measured data (CSV).

Exit status 0 after a successful fit, 1 when the fit ran but did not succeed (not
converged, or points without a model solution; the report says why), 2 for bad input
(one line on stderr).
"""

from __future__ import annotations

import argparse
import contextlib
import inspect
import math
from collections.abc import Iterator
from typing import Any

from .. import progress
from ..errors import ParameterError
from ..models.base import ParamSpec
from . import helpers as h

NAME = "fit"

#: models slow enough for a progress bar while fitting
SLOW_MODELS = frozenset({"purohit2008", "domains"})
#: --ci SIGMA: numbers of standard deviations in [0.1, 5] (fitting.CI_SIGMA_RANGE)
CI_SIGMA = h.Quantity("--ci SIGMA", "sigma", 0.1, 5.0)
CI_RANGE_TEXT = ("a number of standard deviations in [0.1, 5], not a probability (1 sigma is "
                 "probability 0.683, 2 is 0.954, 3 is 0.997)")



#: the parameters fit frees when --free is not given
FREE_DEFAULT = "bend_modulus,twist_modulus"

def offset_specs() -> tuple[ParamSpec, ...]:
    """The fit's own parameters (turns_offset, extension_offset), as the fitting layer has them."""
    from .. import fitting

    return tuple(getattr(fitting, "OFFSET_SPECS", ()))


def value_options() -> tuple[tuple[str, str], ...]:
    """(option, parameter) pairs that set a starting or fixed value."""
    names = list(h.ROD_PARAMETERS) + list(h.model_parameter_specs()) + \
        [s.name for s in offset_specs()]
    return tuple(("--" + n.replace("_", "-"), n) for n in names)


class FixAction(argparse.Action):
    """``--fix NAME=VALUE ...``: takes NAME=VALUE items only, so ``--fix a=1 data.csv``
    leaves the data file to the positional argument."""

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: Any, option_string: str | None = None) -> None:
        items = list(getattr(namespace, self.dest, None) or [])
        for i, v in enumerate(values):
            if "=" not in v and i == len(values) - 1 and i > 0:
                namespace.fix_tail = v  # the data file, written after the --fix list
            else:
                items.append(v)
        setattr(namespace, self.dest, items)


class CIAction(argparse.Action):
    """``--ci [SIGMA ...]``: numbers only, so ``--ci data.csv`` leaves the data file alone."""

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: Any, option_string: str | None = None) -> None:
        values = list(values)
        if values and getattr(namespace, "data", None) is None:
            try:
                float(values[-1])
            except ValueError:
                namespace.fix_tail = values.pop()  # the data file, written after --ci
        sigmas = []
        for v in values:
            try:
                sigmas.append(CI_SIGMA.check(v))
            except ParameterError:
                raise argparse.ArgumentError(
                    self, f"each SIGMA must be {CI_RANGE_TEXT}, got {v!r}") from None
        setattr(namespace, self.dest, sigmas)


def configure_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``fit`` to ``subparsers``."""
    p = h.add_subcommand(
        subparsers, NAME, summary="fit a model's hat curves to measured data (CSV)",
        description=(
            "Weighted least-squares fit of a model's hat curves to measured extension (and "
            "optionally torque) versus added turns at one or more forces: best values with "
            "standard errors, covariance, reduced chi-square chi^2 / (N - k) (N the number of "
            "points: residuals, the data rows or twice that with --use-torque; k the number "
            "of free parameters; the same number in the text report and as reduced_chi2 in "
            "--json), AIC and BIC.  DATA.csv has "
            "the columns force_pN, turns, extension_nm and optionally extension_err_nm (one "
            "standard deviation) and torque_pNnm; other columns are ignored.  Parameter "
            "options (--bend-modulus, ...) give the starting value of a free parameter or "
            "the value of a fixed one; --fix NAME=VALUE fixes any parameter.  Exit status 1 "
            "when the fit ran but did not succeed.  Units: nm, pN, pN nm, K, turns."),
        examples=["plectoneme fit data.csv --free bend_modulus,twist_modulus --json",
                  "plectoneme fit --fix length=750 temperature=298 data.csv --plot fit.png",
                  ("plectoneme fit data.csv --model purohit2008 --free bend_modulus "
                   "--closure constant-torque")])
    p.add_argument("data", metavar="DATA.csv", nargs="?", default=None,
                   help="CSV with force_pN, turns, extension_nm [, extension_err_nm, "
                        "torque_pNnm] (required)")
    p.add_argument("--free", default=FREE_DEFAULT, metavar="NAMES",
                   help="comma-separated free parameters "
                        + h.default_text("bend_modulus,twist_modulus"))
    p.add_argument("--fix", action=FixAction, nargs="+", default=[], metavar="NAME=VALUE",
                   help="fix parameters: --fix length=750 temperature=298 (repeatable; "
                        "NAME with _ or -) (default: none)")
    h.add_rod(p, fit=True)
    h.add_model(p, fit=True)
    for s in offset_specs():
        p.add_argument("--" + s.name.replace("_", "-"), dest=s.name, type=h.spec_type(s),
                       default=None, metavar="X",
                       help=f"{s.description}, {s.unit}, in [{s.lower:g}, {s.upper:g}]: starting "
                            f"value if free, value if fixed {h.default_text(s.default, s.unit)}")
    h.add_purohit_options(p, ("closure",))
    h.add_domains_options(p)
    p.add_argument("--use-torque", dest="use_torque", action="store_true",
                   help="also fit the torque_pNnm column (needs --torque-err)")
    p.add_argument("--torque-err", dest="torque_err",
                   type=h.quantity_type(h.Quantity("torque_err", "pN nm", 0.0, 1e6, True)),
                   default=None, metavar="X",
                   help="torque error, pN nm, with --use-torque (default: none)")
    p.add_argument("--ci", nargs="*", action=CIAction, default=None, metavar="SIGMA",
                   help="profile-likelihood confidence intervals of the free parameters at "
                        f"these sigmas, each {CI_RANGE_TEXT} (no value: 1 and 2) "
                        "(default: none)")
    p.add_argument("--emcee", type=h.int_type("emcee", 10, 1_000_000), default=None,
                   metavar="STEPS",
                   help="also sample the posterior of the free parameters with emcee (flat "
                        "priors within the bounds) for STEPS steps, in [10, 1e6]; needs the "
                        "bayes extra (default: none)")
    h.add_json(p, "the fit result")
    h.add_plot(p, (".png",), "the data, the fit and the residuals")
    h.add_progress(p)
    return p


def _ci(args: argparse.Namespace) -> bool | list[float] | None:
    """``--ci`` alone: True (1 and 2 sigma); ``--ci 1 3``: those sigmas; absent: None."""
    v = getattr(args, "ci", None)
    if v is None:
        return None
    return list(v) if v else True


def parse_fix(items: list[str] | None) -> dict[str, float]:
    """``["NAME=VALUE", ...]`` -> {name: value}; ParameterError naming --fix otherwise."""
    out: dict[str, float] = {}
    for item in items or []:
        name, sep, text = item.partition("=")
        name = name.strip().replace("-", "_")
        if not sep or not name:
            raise ParameterError(f"--fix must be NAME=VALUE, got {item!r}")
        try:
            value = float(text)
        except ValueError:
            raise ParameterError(f"--fix {name}: value must be a number, got {text!r}") from None
        if not math.isfinite(value):
            raise ParameterError(f"--fix {name}: value must be finite, got {text!r}")
        if name in out:
            raise ParameterError(f"--fix {name} given more than once")
        out[name] = value
    return out


@contextlib.contextmanager
def counting_curves(model_name: str, bar: Any) -> Iterator[None]:
    """Count the model's curve evaluations on ``bar`` while fitting.

    The fitting layer takes a model by name; while this is active the registry hands it
    a subclass whose ``curve`` also steps the bar (restored afterwards, also on error).
    Used only until ``fit_hat_curves`` takes a ``progress`` callback itself.
    """
    from ..models.base import REGISTRY

    if isinstance(bar, progress._Off) or model_name not in REGISTRY:
        yield
        return
    cls = REGISTRY[model_name]

    class Counted(cls):  # type: ignore[valid-type,misc]
        def curve(self, *a: Any, **k: Any) -> Any:
            bar.update(1)
            return super().curve(*a, **k)

    Counted.__name__ = Counted.__qualname__ = cls.__name__
    REGISTRY[model_name] = Counted
    try:
        yield
    finally:
        REGISTRY[model_name] = cls


def execute(args: argparse.Namespace) -> int:
    """Load, fit, optionally plot; print the report or JSON.  0 on success, 1 otherwise."""
    from ..fitting import fit_hat_curves, load_hat_data

    tail = getattr(args, "fix_tail", None)
    if tail is not None:
        if getattr(args, "data", None) is not None:
            raise ParameterError(f"--fix must be NAME=VALUE, got {tail!r}")
        args.data = tail
    if getattr(args, "data", None) is None:
        raise ParameterError("the following arguments are required: DATA.csv")
    free = [s.strip().replace("-", "_") for s in str(args.free).split(",") if s.strip()]
    fixed = parse_fix(getattr(args, "fix", None))
    both = [n for n in free if n in fixed]
    if both and args.free == FREE_DEFAULT:
        # the user fixed a parameter that is free only by default
        rest = [n for n in free if n not in fixed]
        hint = f"give --free {','.join(rest)}" if rest else "give --free with the parameters to fit"
        raise ParameterError(f"{', '.join(both)} is free by default (--free {FREE_DEFAULT}) "
                             f"and fixed by --fix: {hint}")
    initial: dict[str, float] = {}
    for opt, name in value_options():
        v = getattr(args, name, None)
        if v is None:
            continue
        if name in free:
            initial[name] = v
        elif name in fixed:
            raise ParameterError(f"{opt} and --fix {name}=... both set {name}")
        else:
            fixed[name] = v
    if getattr(args, "closure", None) is not None and args.model != "purohit2008":
        raise ParameterError(f"--closure applies to purohit2008 only, not {args.model}")
    options = {**h.purohit_options(args, args.model, ("closure",)),
               **h.domains_options(args, args.model)}
    if args.plot is not None:
        h.check_outputs(args, (".png",))  # before any work
    if args.torque_err is not None and not args.use_torque:
        raise ParameterError("--torque-err needs --use-torque")

    data = load_hat_data(args.data)
    kwargs: dict[str, Any] = {"free": free, "fixed": fixed, "initial": initial,
                              "model_options": options, "use_torque": bool(args.use_torque),
                              "torque_err": args.torque_err}
    sig = inspect.signature(fit_hat_curves).parameters
    for opt, key, value in (("--ci", "ci", _ci(args)), ("--emcee", "emcee", args.emcee)):
        if value is not None:
            if key not in sig:
                raise ParameterError(f"{opt} needs a fitting layer with {key}= (not this one)")
            kwargs[key] = value
    show = progress.enabled(not getattr(args, "no_progress", False)) and \
        args.model in SLOW_MODELS
    with progress.bar(total=None, desc=f"fit {args.model}", unit="curve", enabled=show) as bar:
        if "progress" in sig:
            kwargs["progress"] = progress.callback(bar)
            result = fit_hat_curves(data, args.model, **kwargs)
        else:
            with counting_curves(args.model, bar):
                result = fit_hat_curves(data, args.model, **kwargs)
    if args.plot is not None:
        from ..outfiles import atomic_path
        from ..plots import plot_fit

        with atomic_path(args.plot) as tmp:
            plot_fit(data, result, tmp)
    if args.json:
        h.print_json(result.as_dict())
    else:
        print(result.report())
        if args.plot is not None:
            print(f"plot: wrote {args.plot}")
    return 0 if result.success else 1
