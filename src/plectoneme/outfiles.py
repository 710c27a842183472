"""Output files: checked before any work, written atomically.

The command line calls :func:`check_file` / :func:`check_dir` on every output path
*before* computing, so a bad path costs one line on stderr and no time; results are then
written through :func:`atomic_path`, so an interrupted or failed write never leaves a
half-written file behind (a temporary file in the target directory, renamed into place).

Missing parent directories are created (as for ``--out`` directories); a parent that is
a file, a place where nothing can be created, a directory given where a file is
expected (or the reverse) and a wrong suffix are refused with a :class:`ParameterError`
naming the option.

Every CSV file the package writes follows one convention (docs/data-format.md, "Missing
values"): a value that is not available (NaN, an infinity, None) is an *empty field*,
never the text ``nan``; numbers are written in full precision (``repr``).
:func:`csv_cell` is that convention for one value.
"""

from __future__ import annotations

import contextlib
import math
import os
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np

from .errors import ParameterError

STDOUT = "-"


def csv_cell(value: object) -> object:
    """One CSV field: "" for a missing value (None, NaN, +-inf), ``repr`` of a finite float
    (full precision), anything else as it is (the csv module writes its ``str``)."""
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_)):
        return value
    if isinstance(value, (float, np.floating)):
        v = float(value)
        return repr(v) if math.isfinite(v) else ""
    return value


def _existing_ancestor(p: Path) -> Path:
    q = p
    while not q.exists():
        if q.parent == q:
            break
        q = q.parent
    return q


def _probe_writable(option: str, shown: str, directory: Path) -> None:
    """Create and remove a file in ``directory``: the only test that holds for root too."""
    try:
        fd, name = tempfile.mkstemp(dir=directory, prefix=".plectoneme-probe-")
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise ParameterError(f"{option} {shown!r}: cannot write in {str(directory)!r} "
                             f"({reason.lower()})") from None
    os.close(fd)
    os.unlink(name)


def _check_parent(option: str, shown: str, parent: Path) -> None:
    anc = _existing_ancestor(parent)
    if not anc.is_dir():
        raise ParameterError(f"{option} {shown!r}: {str(anc)!r} is a file, not a directory")
    _probe_writable(option, shown, anc)


def check_file(option: str, path: str | os.PathLike[str], suffixes: Sequence[str] = (),
               *, allow_stdout: bool = False) -> Path | str:
    """Check an output file path before any work; return it (``"-"`` for stdout if allowed).

    ``suffixes``: allowed lower-case suffixes (".png", ...); empty allows any.
    """
    shown = os.fspath(path)
    if allow_stdout and shown == STDOUT:
        return STDOUT
    if not shown.strip():
        raise ParameterError(f"{option} must name a file, got ''")
    p = Path(shown)
    if suffixes and p.suffix.lower() not in suffixes:
        raise ParameterError(f"{option} must end in one of {', '.join(suffixes)}, got {shown!r}")
    if p.is_dir() or shown.endswith(("/", os.sep)):
        raise ParameterError(f"{option} {shown!r} is a directory; give a file name")
    _check_parent(option, shown, p.parent)
    if p.exists() and not os.access(p, os.W_OK):
        raise ParameterError(f"{option} {shown!r} exists and is not writable")
    return p


def check_dir(option: str, path: str | os.PathLike[str]) -> Path:
    """Check an output directory before any work (it is created later if missing)."""
    shown = os.fspath(path)
    if not shown.strip():
        raise ParameterError(f"{option} must name a directory, got ''")
    p = Path(shown)
    if p.exists() and not p.is_dir():
        raise ParameterError(f"{option} {shown!r} is a file; give a directory")
    if p.is_dir():
        _probe_writable(option, shown, p)
    else:
        _check_parent(option, shown, p.parent)
    return p


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``path`` (same suffix); rename it into place on success.

    On any exception (Ctrl-C included) the temporary file is removed and ``path`` is
    left as it was.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(dir=target.parent, prefix=f".{target.stem}.",
                                suffix=f"{target.suffix}.part{target.suffix}")
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise


__all__ = ["STDOUT", "atomic_path", "check_dir", "check_file", "csv_cell"]
