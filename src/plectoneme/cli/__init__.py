"""The command line: ``plectoneme SUBCOMMAND ...`` (entry point :func:`main`).

In the shape of conda's argparse command line: one module per subcommand, each exporting
``configure_parser(subparsers)`` and ``execute(args) -> int``, registered in
:data:`SUBCOMMANDS`; the options they share are built in :mod:`.helpers` (from the
models' ParamSpecs), so every subcommand spells, validates, defaults and documents them
identically.

Every error is one line ``plectoneme: error: ...`` on stderr with exit status 2;
results go to stdout (one JSON object with ``--json``).  Exit status 1: the command ran
but did not succeed (a fit that did not converge, an internal error); 130: interrupted.
Units: nm, pN, pN nm, K, turns.
"""

from __future__ import annotations

import os
import sys
import warnings
from collections.abc import Sequence
from types import ModuleType

from .. import __version__
from ..errors import PlectonemeError, PlectonemeWarning
from . import buckled, curve, figures, fit, helpers, plect, shape, simulate
from .helpers import PROG, Parser, UsageError, dump_json, format_error, report_error

#: subcommand name -> module (configure_parser, execute); "figure" also adds "figures"
SUBCOMMANDS: dict[str, ModuleType] = {
    "buckled": buckled,
    "plectoneme": plect,
    "shape": shape,
    "curve": curve,
    "fit": fit,
    "simulate": simulate,
    "figure": figures,
}

DESCRIPTION = """\
Mechanics of twisted, stretched, fluctuating DNA (Purohit 2008 and beyond): finite
buckled rods, plectonemes, hat curves of every model, fits of measured data, Monte Carlo.
Units everywhere: nm, pN, pN nm, K; linking number in turns.  Run
'plectoneme COMMAND --help' for a command's options, units, defaults and examples."""

EPILOG = """\
examples:
  plectoneme figures --out figures
  plectoneme curve --force 1 2 3 --turns 0:16:0.25 --plot hat.png
  plectoneme fit data.csv --json
  plectoneme simulate --force 2 --turns 0:20:1 --steps 1e6 --out runs/

-o/--out is where a command writes its files: a directory for figure, figures and
simulate (created if missing), the file for shape (its suffix picks the format).
--json prints to stdout; --csv and --json-records take a FILE or '-' for stdout."""


def build_parser() -> Parser:
    """The ``plectoneme`` parser with every subcommand of :data:`SUBCOMMANDS`."""
    parser = Parser(prog=PROG, description=DESCRIPTION, epilog=EPILOG)
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser,
                                title="commands")
    for module in SUBCOMMANDS.values():
        p = module.configure_parser(sub)
        if p.get_default("execute") is None:
            p.set_defaults(execute=module.execute)
    return parser


def _debug() -> bool:
    return bool(os.environ.get("PLECTONEME_DEBUG"))


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line on ``argv`` (default ``sys.argv[1:]``); return the exit status."""
    with warnings.catch_warnings():
        # the library's warnings as one line each, "plectoneme: warning: ...", once per text
        shown: set[str] = set()
        plain = warnings.showwarning

        def show(message, category, filename, lineno, file=None, line=None):  # type: ignore[no-untyped-def]
            if issubclass(category, PlectonemeWarning):
                if str(message) not in shown:
                    shown.add(str(message))
                    helpers.warn(str(message))
            else:
                plain(message, category, filename, lineno, file, line)

        warnings.showwarning = show
        # shown, never raised (an outer "error" filter, e.g. the test suite's, would turn a
        # warning about one curve into a failed command)
        warnings.simplefilter("always", PlectonemeWarning)
        return _main(argv)


def _main(argv: Sequence[str] | None) -> int:
    args_in = list(sys.argv[1:] if argv is None else argv)
    try:
        parser = build_parser()
        if not args_in:
            parser.print_help()
            return 0
        args = parser.parse_args(args_in)
        if getattr(args, "execute", None) is None:
            parser.print_help()
            return 0
        return int(args.execute(args))
    except SystemExit as exc:  # --help and --version
        return exc.code if isinstance(exc.code, int) else 0
    except (UsageError, PlectonemeError) as exc:
        return report_error(exc)
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into e.g. `head`: not an error of ours
        try:
            sys.stdout = open(os.devnull, "w")  # noqa: SIM115 (kept open for interpreter exit)
        except OSError:
            pass
        return 0
    except OSError as exc:  # a file that could not be read or written
        where = f" {exc.filename!r}" if exc.filename else ""
        return report_error(f"{exc.strerror or exc}{where}")
    except MemoryError:
        return report_error("out of memory; use a smaller grid or fewer points")
    except Exception as exc:  # a bug: one line, the traceback with PLECTONEME_DEBUG=1
        if _debug():
            raise
        print(format_error(f"internal error ({type(exc).__name__}: {exc}); rerun with "
                           "PLECTONEME_DEBUG=1 for the traceback and please report it"),
              file=sys.stderr)
        return 1


__all__ = ["SUBCOMMANDS", "build_parser", "dump_json", "helpers", "main"]
