"""What every subcommand shares: the parser, the options, validation, output, errors.

Each shared option is built here and only here, so that every subcommand spells,
validates, defaults and documents it identically:

* force (``--force``, pN; one value or, where a command takes several, a list or a
  ``START:STOP:STEP`` range), turns (``--turns``, added linking number in turns, the
  same forms), torque;
* the rod and model parameters, straight from each model's
  :class:`~plectoneme.models.base.ParamSpec` (default, unit and range in the help,
  ``spec.check`` as the argparse type): ``--length``, ``--bend-modulus``,
  ``--twist-modulus``, ``--temperature`` and every model's own parameters
  (``--plectoneme-twist-persistence``, ...);
* ``--model`` (default :data:`DEFAULT_MODEL`), the purohit2008 options (``--closure``,
  ...), refused for other models;
* outputs: ``-o/--out`` (*where the command writes its files*: the directory for the
  commands that write several files - ``figure``, ``figures``, ``simulate`` - and the
  file for ``shape``, whose suffix picks the format), ``--json`` (one JSON object on
  stdout, NaN as null), ``--csv FILE|-`` and ``--json-records FILE|-`` (the same table as
  CSV or as JSON records, ``-`` for stdout), ``--plot FILE``, ``--no-progress``.

Errors: every mistake the user can make is a :class:`~plectoneme.errors.PlectonemeError`
(or an argparse usage error) and comes out of :func:`plectoneme.cli.main` as one line
``plectoneme: error: ...`` on stderr with exit status 2 (:func:`format_error`).
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import re
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any, NoReturn

import numpy as np

from .. import params
from ..errors import ParameterError
from ..models.base import COMMON, DEFAULT_MODEL, ParamSpec  # DEFAULT_MODEL: curve's and fit's
from ..outfiles import STDOUT, check_dir, check_file, csv_cell

PROG = "plectoneme"

# DEFAULT_MODEL (models.base), the default of ``curve`` and ``fit``: the model that meets
# issue 11's accuracy bar against the Monte Carlo (docs/models.md, "domains: validation");
# ``--model purohit2008`` is the paper, ``--model marko2007`` the default before

#: size bounds (stated in --help; they keep memory under about 1 GB and time bounded)
MAX_TURNS_POINTS = 10001
MAX_FORCES = 100
MAX_POINTS = 100001  # centerline samples (shape --points, buckled --centerline)


class UsageError(Exception):
    """A command-line usage error (argparse's), reported like every other error."""

    #: the message already says which long options were not recognised (see Parser)
    checked: bool = False


def format_error(message: object) -> str:
    """The one error line: ``plectoneme: error: MESSAGE`` (newlines folded)."""
    text = " ".join(str(message).split())
    return f"{PROG}: error: {text}"


def report_error(message: object, stream: IO[str] | None = None) -> int:
    """Print :func:`format_error` on stderr; return the exit status 2."""
    print(format_error(message), file=sys.stderr if stream is None else stream)
    return 2


def warn(message: str) -> None:
    """One warning line on stderr."""
    print(f"{PROG}: warning: {' '.join(message.split())}", file=sys.stderr)


# ----------------------------------------------------------------------------- parser

#: arguments that start with "-" but are values: numbers in any form (-1, -1e-3, -.5,
#: -inf, -nan) and ranges or lists that start with one (-5:5:1, -1,2)
_NUMBER_LIKE = re.compile(r"^-(?:\.?\d[\d.eE+\-:,]*|inf|infinity|nan)$", re.IGNORECASE)


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Keeps the paragraphs of descriptions and examples; wider help column."""

    def __init__(self, prog: str) -> None:
        super().__init__(prog, max_help_position=34, width=100)


class Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are raised (reported by ``main`` as one line), that
    reads ``-1e-3`` or ``-5:5:1`` as values, not as options, and that takes long options
    only spelled out (``allow_abbrev=False``: ``--forc 2`` is refused, not read as
    ``--force 2``, so a new option can never change what an abbreviation meant)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", HelpFormatter)
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NUMBER_LIKE

    def error(self, message: str) -> NoReturn:
        """Raise :class:`UsageError` (reported by ``main`` as one line, exit 2)."""
        raise UsageError(message)

    def parse_known_args(self, args: Sequence[str] | None = None,  # type: ignore[override]
                         namespace: argparse.Namespace | None = None
                         ) -> tuple[argparse.Namespace, list[str]]:
        """As argparse's; a required option that is "missing" because it was abbreviated
        (``--forc 2``) is reported as the unrecognised option it is, with the full name."""
        try:
            return super().parse_known_args(args, namespace)
        except UsageError as exc:
            if exc.checked or not str(exc).startswith("the following arguments are required"):
                raise
            tokens = list(sys.argv[1:] if args is None else args)
            unknown = [t for t in tokens if t.startswith("--") and t != "--"
                       and t.split("=", 1)[0] not in self._option_string_actions]
            new = UsageError(unrecognized(self, unknown)) if unknown else exc
            new.checked = True
            raise new from None

    def parse_args(self, args: Sequence[str] | None = None,  # type: ignore[override]
                   namespace: argparse.Namespace | None = None) -> argparse.Namespace:
        """As argparse's, with the full option name for an abbreviated one."""
        ns, extras = self.parse_known_args(args, namespace)
        if extras:
            parser: argparse.ArgumentParser = self
            for a in self._actions:  # the subcommand's parser knows its options
                name = getattr(ns, a.dest, None)
                if isinstance(a, argparse._SubParsersAction) and isinstance(name, str):
                    parser = a.choices.get(name, self)
            raise UsageError(unrecognized(parser, extras))
        return ns


def unrecognized(parser: argparse.ArgumentParser, tokens: Sequence[str]) -> str:
    """``unrecognized arguments: --forc 2`` and, for an abbreviated long option, its name
    (abbreviations are not accepted: ``allow_abbrev=False``)."""
    options = sorted(o for o in parser._option_string_actions if o.startswith("--"))
    hints = []
    for t in tokens:
        name = t.split("=", 1)[0]
        if not name.startswith("--") or name in options:
            continue
        full = [o for o in options if o.startswith(name)]
        if full:
            hints.append(f"{name}: did you mean {' or '.join(full)}?")
    text = f"unrecognized arguments: {' '.join(tokens)}"
    if hints:
        text += f" ({'; '.join(hints)} long options must be written in full)"
    return text


def add_subcommand(subparsers: Any, name: str, *, summary: str, description: str,
                   examples: Sequence[str]) -> argparse.ArgumentParser:
    """A subcommand parser with a one-line summary, a paragraph and examples."""
    import textwrap

    epilog = "examples:\n" + "\n".join(f"  {e}" for e in examples)
    # allow_abbrev=False also when the parent is a plain argparse parser (the shims)
    p = subparsers.add_parser(name, help=summary, description=textwrap.fill(description, 92),
                              epilog=epilog, formatter_class=HelpFormatter,
                              allow_abbrev=False)
    p._negative_number_matcher = _NUMBER_LIKE  # also when a plain argparse parser is the parent
    return p


def _g(x: float) -> str:
    return f"{x:g}"


def default_text(value: object, unit: str = "") -> str:
    """``(default: 750 nm)``: the one way a default is written in the help."""
    if isinstance(value, float):
        value = _g(value)
    u = f" {unit}" if unit else ""
    return f"(default: {value}{u})"


# ----------------------------------------------------------------------------- numbers

@dataclass(frozen=True)
class Quantity:
    """A command-line number with a unit and an allowed range (beyond: refused up front)."""

    name: str
    unit: str
    lower: float
    upper: float
    lower_open: bool = False
    description: str = ""

    def range_text(self) -> str:
        """``(0, 1000]``: the allowed interval as written in the help."""
        lo = "(" if self.lower_open else "["
        return f"{lo}{_g(self.lower)}, {_g(self.upper)}]"

    def check(self, value: object) -> float:
        """``value`` as a float, or ParameterError naming the quantity and its range."""
        try:
            x = float(value)  # type: ignore[arg-type]
        except (TypeError, ValueError):
            raise ParameterError(f"{self.name} must be a number, got {value!r}") from None
        ok = math.isfinite(x) and (x > self.lower if self.lower_open else x >= self.lower) \
            and x <= self.upper
        if not ok:
            unit = f" {self.unit}" if self.unit else ""
            raise ParameterError(f"{self.name} must lie in {self.range_text()}{unit}, "
                                 f"got {value!r}")
        return x


FORCE = Quantity("force", "pN", 0.0, 1000.0, lower_open=True, description="stretching force F")
TURNS = Quantity("turns", "turns", -1e5, 1e5, description="added linking number ΔLk")
TORQUE = Quantity("torque", "pN nm", -1e6, 1e6, description="torque M3")


def _argtype(name: str, check: Callable[[object], Any]) -> Callable[[str], Any]:
    """An argparse type: ``check(text)``, its ParameterError as argparse's error."""
    def conv(text: str) -> Any:
        try:
            return check(text)
        except ParameterError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    conv.__name__ = name
    return conv


def quantity_type(q: Quantity) -> Callable[[str], float]:
    """``q.check`` as an argparse type."""
    return _argtype(q.name, q.check)


def spec_type(spec: ParamSpec) -> Callable[[str], float]:
    """``spec.check`` as an argparse type (the model layer's validation, nothing else)."""
    def check(text: object) -> float:
        try:
            float(text)  # type: ignore[arg-type]
        except (TypeError, ValueError):
            raise ParameterError(f"{spec.name} must be a number, got {text!r}") from None
        return spec.check(text)

    return _argtype(spec.name, check)


def int_type(name: str, lower: int, upper: int) -> Callable[[str], int]:
    """Integers in [lower, upper]; "1e6" is read as 1000000."""
    def check(text: object) -> int:
        try:
            x = float(str(text))
        except ValueError:
            raise ParameterError(f"{name} must be an integer, got {text!r}") from None
        if not (math.isfinite(x) and x == int(x) and lower <= x <= upper):
            raise ParameterError(f"{name} must be an integer in [{lower:g}, {upper:g}], "
                                 f"got {text!r}")
        return int(x)

    return _argtype(name, check)


def parse_grid(q: Quantity, text: str, max_points: int) -> list[float]:
    """Values from ``START:STOP:STEP`` (STOP included when on the grid) or ``a,b c``,
    each checked against the quantity's range (:func:`plectoneme.params.parse_grid`)."""
    return [q.check(v) for v in params.parse_grid(text, q.name, max_points)]


class GridAction(argparse.Action):
    """``--turns 0:30:0.5`` or ``--turns 1 2 3``: parsed and checked at parse time."""

    def __init__(self, option_strings: Sequence[str], dest: str, *, quantity: Quantity,
                 max_points: int, **kwargs: Any) -> None:
        self.quantity, self.max_points = quantity, max_points
        super().__init__(option_strings, dest, **kwargs)

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: Any, option_string: str | None = None) -> None:
        texts = [values] if isinstance(values, str) else list(values)
        try:
            grid = parse_grid(self.quantity, " ".join(texts), self.max_points)
        except ParameterError as exc:
            raise argparse.ArgumentError(self, str(exc)) from None
        setattr(namespace, self.dest, grid)


# ----------------------------------------------------------------------------- options

def add_force(p: argparse.ArgumentParser, *, several: bool, required: bool = True) -> None:
    """``--force``: one value, or (``several``) a list or ``START:STOP:STEP``."""
    q = FORCE
    if several:
        p.add_argument("--force", nargs="+", required=required, action=GridAction,
                       quantity=q, max_points=MAX_FORCES, metavar="F",
                       help=f"{q.description}, {q.unit}, in {q.range_text()}: one or more "
                            f"values or START:STOP:STEP (at most {MAX_FORCES} forces)")
    else:
        p.add_argument("--force", type=quantity_type(q), required=required, metavar="F",
                       help=f"{q.description}, {q.unit}, in {q.range_text()}")


def add_turns(p: argparse.ArgumentParser, *, several: bool, required: bool = True) -> None:
    """``--turns``: one value, or (``several``) a list or ``START:STOP:STEP``."""
    q = TURNS
    if several:
        p.add_argument("--turns", nargs="+", required=required, action=GridAction,
                       quantity=q, max_points=MAX_TURNS_POINTS, metavar="N",
                       help=f"{q.description}, {q.unit}: START:STOP:STEP (STOP included "
                            f"when on the grid) or a list; at most {MAX_TURNS_POINTS} "
                            f"points, each in {q.range_text()}")
    else:
        p.add_argument("--turns", type=quantity_type(q), required=required, metavar="N",
                       help=f"{q.description}, {q.unit}, in {q.range_text()}")


def _spec_help(spec: ParamSpec, default: str, prefix: str = "") -> str:
    unit = f", {spec.unit}" if spec.unit else ""
    return (f"{prefix}{spec.description}{unit}, in [{_g(spec.lower)}, {_g(spec.upper)}] "
            f"{default}").rstrip()


def _option(name: str) -> str:
    return "--" + name.replace("_", "-")


ROD_PARAMETERS: tuple[str, ...] = ("length", "bend_modulus", "twist_modulus", "temperature")


def add_rod(p: argparse.ArgumentParser, names: Sequence[str] = ROD_PARAMETERS, *,
            fit: bool = False, defaults: Mapping[str, float] | None = None) -> None:
    """``--length``, ``--bend-modulus``, ``--twist-modulus``, ``--temperature`` from COMMON.

    ``fit=True``: default None (the option gives a starting value if the parameter is
    free, its value if fixed; the model's default otherwise).
    """
    specs = {s.name: s for s in COMMON}
    for name in names:
        s = specs[name]
        d = (defaults or {}).get(name, s.default)
        if fit:
            text = f": starting value if free, value if fixed {default_text(d, s.unit)}"
            p.add_argument(_option(name), dest=name, type=spec_type(s), default=None,
                           metavar="X", help=_spec_help(s, "", "") + text)
        else:
            p.add_argument(_option(name), dest=name, type=spec_type(s), default=d, metavar="X",
                           help=_spec_help(s, default_text(d, s.unit)))


def model_parameter_specs() -> dict[str, tuple[ParamSpec, list[str]]]:
    """Every registered model's own parameters (beyond COMMON): spec and the models."""
    from ..models import MODEL_NAMES, get_model

    common = {s.name for s in COMMON}
    out: dict[str, tuple[ParamSpec, list[str]]] = {}
    for m in MODEL_NAMES:
        for s in get_model(m).specs:
            if s.name in common:
                continue
            if s.name in out:
                out[s.name][1].append(m)
            else:
                out[s.name] = (s, [m])
    return out


def add_model(p: argparse.ArgumentParser, *, fit: bool = False) -> None:
    """``--model`` and every model's own parameters (from their ParamSpecs)."""
    from ..models import MODEL_NAMES

    p.add_argument("--model", choices=list(MODEL_NAMES), default=DEFAULT_MODEL,
                   help=f"hat-curve model {default_text(DEFAULT_MODEL)}; the one validated "
                        "against the Monte Carlo; purohit2008 is the paper's Section 4")
    for name, (s, models) in model_parameter_specs().items():
        who = ", ".join(models) + " only: "
        if fit:
            text = f": starting value if free, value if fixed {default_text(s.default, s.unit)}"
            help_ = _spec_help(s, "", who) + text
        else:
            help_ = _spec_help(s, default_text(s.default, s.unit), who)
        p.add_argument(_option(name), dest=name, type=spec_type(s), default=None, metavar="X",
                       help=help_)


def model_values(args: argparse.Namespace, model: Any) -> dict[str, float]:
    """The model's own parameters given on the command line; refused for the wrong model."""
    out: dict[str, float] = {}
    have = {s.name for s in model.specs}
    for name, (_, models) in model_parameter_specs().items():
        v = getattr(args, name, None)
        if v is None:
            continue
        if name not in have:
            raise ParameterError(f"{_option(name)} applies to {', '.join(models)} only, not "
                                 f"{model.name} (model {model.name} has no parameter {name!r})")
        out[name] = v
    return out


#: purohit2008 options: name -> (choices source, default, help)
def _purohit_choices() -> dict[str, tuple[tuple[str, ...], str, str]]:
    from ..thermal import BUCKLING_CRITERIA, END_CORRECTIONS, FLUCTUATIONS, HELIX_ENERGIES

    return {
        "closure": (("free-energy", "constant-torque"), "free-energy",
                    ("seventh condition: minimum free energy, or the constant post-buckling "
                     "torque sqrt(2 Kb F) (Figure 8)")),
        "helix_energy": (tuple(HELIX_ENERGIES), "actual",
                         "helix bending energy: the actual one, or eq. (35) as printed"),
        "fluctuation": (tuple(FLUCTUATIONS), "printed",
                        "eq. (37) as printed, or Moroz-Nelson consistent"),
        "buckling": (tuple(BUCKLING_CRITERIA), "torque",
                     "buckle at M3 = sqrt(2 Kb F) (torque) or where G_post < G_straight"),
        "end_correction": (tuple(END_CORRECTIONS), "molecule",
                           "length in the 1/L term of eq. (27) after buckling"),
    }


PUROHIT_OPTIONS: tuple[str, ...] = ("closure", "helix_energy", "fluctuation", "buckling",
                                    "end_correction")


def add_purohit_options(p: argparse.ArgumentParser,
                        names: Sequence[str] = PUROHIT_OPTIONS) -> None:
    """The purohit2008 options (default None: refused for other models when given)."""
    table = _purohit_choices()
    for name in names:
        choices, default, text = table[name]
        p.add_argument(_option(name), dest=name, choices=list(choices), default=None,
                       help=f"purohit2008 only: {text} {default_text(default)}")


def refuse_unless(option: str, applies_to: str, actual: str) -> NoReturn:
    """The one message for a flag that has no effect here: refused, never ignored."""
    raise ParameterError(f"{option} applies to {applies_to} only, not {actual}")


def purohit_options(args: argparse.Namespace, model_name: str,
                    names: Sequence[str] = PUROHIT_OPTIONS) -> dict[str, str]:
    """The purohit2008 options given; refused (one line) for any other model."""
    given = {n: getattr(args, n) for n in names if getattr(args, n, None) is not None}
    if given and model_name != "purohit2008":
        refuse_unless(_option(next(iter(given))), "purohit2008", model_name)
    return given


#: the domains model's end loops (eq. D7; docs/models.md): the chain's computed weight
#: (the default, without the neck term) or the scaling one (with it), each with its own
#: calibrated constants
END_LOOP_CHOICES: tuple[str, ...] = ("instanton", "scaling")
#: the simulated chain's superhelix (with --segment-length > 0; eqs. P1-P3): the polygons'
#: (default) or the continuum's (the model before the ninth session of 2026-12-24)
SUPERHELIX_CHOICES: tuple[str, ...] = ("polygon", "continuum")


def add_domains_options(p: argparse.ArgumentParser) -> None:
    """``--end-loop`` and ``--superhelix`` (default None: refused for other models when
    given)."""
    p.add_argument("--end-loop", dest="end_loop", choices=list(END_LOOP_CHOICES), default=None,
                   help="domains only: the end loop's weight, 'instanton' (eqs. D7, D7': the "
                        "chain's own Gaussian weight about the Coyne loop, without the neck "
                        "term; a curl, a saddle, has half of it) or 'scaling' (the Coyne loop's Boltzmann factor with the "
                        "scaling measure and the neck term of eq. D4, the default before "
                        "2026-12-24), each with its own calibrated constants; docs/models.md "
                        "(default: instanton)")
    p.add_argument("--superhelix", dest="superhelix", choices=list(SUPERHELIX_CHOICES),
                   default=None,
                   help="domains only, with --segment-length > 0 (the simulated chain): its "
                        "superhelix of b-polygons, 'polygon' (eqs. P1-P3: the chords' sag in "
                        "the hard core, the joints' bending, the polygons' writhe), or the "
                        "continuum's, 'continuum' (the model before the ninth session of "
                        "2026-12-24, with its own calibrated constants); at segment length 0 "
                        "the two are the same (default: polygon)")


def domains_options(args: argparse.Namespace, model_name: str) -> dict[str, Any]:
    """The domains options given (end_loop, the neck following it, on with 'scaling' and off
    with 'instanton', as each was calibrated; superhelix); refused (one line) for any other
    model."""
    out: dict[str, Any] = {}
    for name, flag in (("end_loop", "--end-loop"), ("superhelix", "--superhelix")):
        v = getattr(args, name, None)
        if v is None:
            continue
        if model_name != "domains":
            refuse_unless(flag, "domains", model_name)
        out[name] = v
    return out


def add_json(p: argparse.ArgumentParser, what: str = "the result") -> None:
    """``--json``: one JSON object on stdout."""
    p.add_argument("--json", action="store_true",
                   help=f"print {what} as one JSON object on stdout (NaN as null)")


def add_table_outputs(p: argparse.ArgumentParser, columns: str) -> None:
    """``--csv FILE|-`` and ``--json-records FILE|-``: the same table, two formats."""
    p.add_argument("--csv", metavar="FILE|-", default=None,
                   help=f"write the table as CSV to FILE ('-': stdout); columns {columns} "
                        "(default: none)")
    p.add_argument("--json-records", dest="json_records", metavar="FILE|-", default=None,
                   help="write the same table as a JSON list of records (one object per "
                        "row; pandas.read_json(FILE, orient='records')); '-': stdout "
                        "(default: none)")


def add_plot(p: argparse.ArgumentParser, suffixes: Sequence[str], what: str) -> None:
    """``--plot FILE`` with the allowed suffixes."""
    p.add_argument("--plot", metavar="FILE", default=None,
                   help=f"draw {what} into FILE ({', '.join(suffixes)}); missing parent "
                        "directories are created (default: none)")


def add_out_dir(p: argparse.ArgumentParser, *, default: str | None, what: str) -> None:
    """``-o/--out DIR``: the directory a command writes its files into."""
    req = default is None
    p.add_argument("-o", "--out", metavar="DIR", default=default, required=req,
                   help=f"output directory: {what}; created if missing "
                        + ("(required)" if req else default_text(default)))


def add_progress(p: argparse.ArgumentParser) -> None:
    """``--no-progress``."""
    p.add_argument("--no-progress", dest="no_progress", action="store_true",
                   help="no progress bar on stderr (it is shown only on a terminal)")


# ----------------------------------------------------------------------------- outputs

def check_outputs(args: argparse.Namespace, plot_suffixes: Sequence[str] = (".png",)) -> None:
    """Check --csv, --json-records and --plot before any work; refuse two on stdout."""
    to_stdout = []
    files: dict[Path, str] = {}  # resolved output file -> the option that writes it

    def same_file(opt: str, v: str) -> None:
        key = Path(v).expanduser().resolve()
        if key in files:
            raise ParameterError(f"{files[key]} and {opt} would both write {v}; give them "
                                 "different files")
        files[key] = opt

    if getattr(args, "json", False):
        to_stdout.append("--json")
    for opt, attr in (("--csv", "csv"), ("--json-records", "json_records")):
        v = getattr(args, attr, None)
        if v is not None:
            r = check_file(opt, v, allow_stdout=True)
            if r == STDOUT:
                to_stdout.append(f"{opt} -")
            else:
                same_file(opt, v)
    if len(to_stdout) > 1:
        raise ParameterError(f"{' and '.join(to_stdout)} would both write to stdout; "
                             "give one of them a file")
    if getattr(args, "plot", None) is not None:
        check_file("--plot", args.plot, plot_suffixes)
        same_file("--plot", args.plot)


def check_out_dir(option: str, path: str) -> None:
    """Check an output directory before any work (see :func:`plectoneme.outfiles.check_dir`)."""
    check_dir(option, path)


def _jsonable(obj: Any) -> Any:
    """Non-finite floats -> None; numpy scalars and arrays -> Python, recursively."""
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return _jsonable(obj.item())
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, Mapping):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    return obj


def dump_json(obj: Any, indent: int | None = 2) -> str:
    """The one JSON writer: NaN and inf become null, numpy types plain Python."""
    return json.dumps(_jsonable(obj), indent=indent, allow_nan=False)


def print_json(obj: Any) -> None:
    """Print ``obj`` with :func:`dump_json`."""
    print(dump_json(obj))


def write_text(path: str, text: str) -> None:
    """Write ``text`` to ``path`` atomically, or to stdout for ``-``."""
    if path == STDOUT:
        sys.stdout.write(text)
        sys.stdout.flush()
        return
    from ..outfiles import atomic_path

    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def _cell(v: Any) -> Any:
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    return csv_cell(v)  # missing (None, NaN, inf): an empty field


def table_csv(columns: Sequence[str], rows: Iterable[Mapping[str, Any]]) -> str:
    """CSV text: a header and one line per row; absent and non-finite values empty."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for r in rows:
        w.writerow([_cell(r.get(c)) for c in columns])
    return buf.getvalue()


def table_records(columns: Sequence[str], rows: Iterable[Mapping[str, Any]]) -> str:
    """JSON records (a list of objects with every column; absent and NaN as null)."""
    return dump_json([{c: r.get(c) for c in columns} for r in rows], indent=None) + "\n"


def write_tables(args: argparse.Namespace, columns: Sequence[str],
                 rows: Sequence[Mapping[str, Any]]) -> list[str]:
    """Write --csv / --json-records if asked; return the files written."""
    written = []
    if getattr(args, "csv", None) is not None:
        write_text(args.csv, table_csv(columns, rows))
        written.append(args.csv)
    if getattr(args, "json_records", None) is not None:
        write_text(args.json_records, table_records(columns, rows))
        written.append(args.json_records)
    return [w for w in written if w != STDOUT]


def fmt(x: Any, spec: str = ".4g", missing: str = "not determined") -> str:
    """A number for text output; ``missing`` for None and NaN."""
    if x is None:
        return missing
    try:
        v = float(x)
    except (TypeError, ValueError):
        return str(x)
    return format(v, spec) if math.isfinite(v) else missing
