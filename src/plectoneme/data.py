"""Measured hat curves: the data format and its loader (documented in docs/data-format.md).

A data file is CSV text (UTF-8, optional BOM) with one header row and the columns

* ``force_pN`` (> 0), ``turns``, ``extension_nm`` - required;
* ``extension_err_nm`` (> 0, one standard deviation of the extension),
  ``torque_pNnm`` and ``torque_err_pNnm`` (> 0) - optional;

other columns (``state``, ``plectoneme_length_nm``, ``equilibrated``, ...) are ignored.
One file may hold several forces; points are grouped by force.  Empty lines and lines
whose first field starts with ``#`` are skipped.

Absent quantities: a row whose ``extension_nm`` (or a used optional column) is ``nan`` or
empty is *skipped with a note* (``HatData.notes``), not refused - this is how ``plectoneme
curve --csv`` writes states with no model solution, so its output loads as it is.  An
optional column that is absent in every row is dropped (with a note).  ``force_pN`` and
``turns`` must be numbers in every row, and infinities are refused everywhere.

Every other problem raises :class:`plectoneme.errors.DataError` naming the 1-based *data
row* (the header is not counted; the file line is given too) and the column.
"""

from __future__ import annotations

import csv
import io
import math
import re
import stat
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .errors import DataError
from .outfiles import csv_cell

REQUIRED_COLUMNS: tuple[str, ...] = ("force_pN", "turns", "extension_nm")
OPTIONAL_COLUMNS: tuple[str, ...] = ("extension_err_nm", "torque_pNnm", "torque_err_pNnm")
#: columns whose values must be > 0
POSITIVE_COLUMNS: frozenset[str] = frozenset({"force_pN", "extension_err_nm",
                                              "torque_err_pNnm"})
#: columns that may hold "nan" / empty for a quantity that is absent in that row
ABSENT_ALLOWED: frozenset[str] = frozenset({"extension_nm", "extension_err_nm",
                                            "torque_pNnm", "torque_err_pNnm"})

#: the simulator's error columns and the error columns of this format they correspond to
SIMULATOR_ERROR_COLUMNS: tuple[tuple[str, str], ...] = (
    ("extension_sem_nm", "extension_err_nm"), ("torque_sem_pNnm", "torque_err_pNnm"))

#: data files larger than this are refused
MAX_FILE_BYTES = 200 * 1024 * 1024
#: errors must lie in this range (nm or pN nm): 1/err^2 and (x/err)^2 stay finite
MIN_ERROR = 1e-6
MAX_ERROR = 1e6

#: the range of each column's values (units as the column names): a force the models
#: accept (params.MAX_FORCE_PN), turns as the command line's, an extension within a contour
#: length the models accept (params.MAX_LENGTH_NM), a torque of a similar bound; beyond,
#: the numbers are garbage (1e300 nm overflowed the fit's chi-square to inf)
VALUE_RANGES: dict[str, tuple[float, float]] = {
    "force_pN": (0.0, 1e3), "turns": (-1e5, 1e5), "extension_nm": (-1e6, 1e6),
    "torque_pNnm": (-1e6, 1e6)}

_NUMBER = re.compile(r"^[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?$")
_NAN = re.compile(r"^[+-]?nan$", re.IGNORECASE)
_INF = re.compile(r"^[+-]?(?:inf|infinity)$", re.IGNORECASE)


@dataclass
class HatData:
    """Measured hat-curve points, one entry per kept data row (arrays aligned).

    ``extension_err_nm``, ``torque_pNnm`` and ``torque_err_pNnm`` are None when the file
    has no such column.  ``rows`` holds each point's 1-based data-row number in the file
    (for messages); ``notes`` what the loader skipped or dropped, for the user.
    """

    force_pN: np.ndarray
    turns: np.ndarray
    extension_nm: np.ndarray
    extension_err_nm: np.ndarray | None = None
    torque_pNnm: np.ndarray | None = None
    rows: np.ndarray = field(default_factory=lambda: np.array([], dtype=int))
    source: str = ""
    torque_err_pNnm: np.ndarray | None = None
    notes: list[str] = field(default_factory=list)

    @classmethod
    def from_arrays(cls, force_pN: Iterable[float] | float, turns: Iterable[float],
                    extension_nm: Iterable[float],
                    extension_err_nm: Iterable[float] | float | None = None,
                    torque_pNnm: Iterable[float] | None = None, source: str = "",
                    torque_err_pNnm: Iterable[float] | float | None = None) -> HatData:
        """Build and validate from arrays (a scalar force or error is broadcast).

        Raises DataError naming the point (1-based, like a data row) and the column.
        """
        t = np.atleast_1d(np.asarray(turns, dtype=float))
        n = t.size
        cols: dict[str, np.ndarray] = {"turns": t}

        def arr(name: str, v: Any) -> np.ndarray:
            a = np.asarray(v, dtype=float)
            a = np.full(n, float(a)) if a.ndim == 0 else a
            if a.shape != (n,):
                raise DataError(f"column {name!r} has {a.size} values, turns has {n}")
            return a

        cols["force_pN"] = arr("force_pN", force_pN)
        cols["extension_nm"] = arr("extension_nm", extension_nm)
        for name, v in (("extension_err_nm", extension_err_nm), ("torque_pNnm", torque_pNnm),
                        ("torque_err_pNnm", torque_err_pNnm)):
            if v is not None:
                cols[name] = arr(name, v)
        for name, a in cols.items():
            bad = np.flatnonzero(~np.isfinite(a))
            if bad.size:
                raise DataError(f"point {bad[0] + 1}, column {name!r}: value {a[bad[0]]!r} "
                                "is not a finite number")
        for name in POSITIVE_COLUMNS & set(cols):
            bad = np.flatnonzero(cols[name] <= 0)
            if bad.size:
                raise DataError(f"point {bad[0] + 1}, column {name!r}: must be > 0, got "
                                f"{cols[name][bad[0]]!r}")
        for name in ("extension_err_nm", "torque_err_pNnm"):
            if name in cols:
                bad = np.flatnonzero((cols[name] < MIN_ERROR) | (cols[name] > MAX_ERROR))
                if bad.size:
                    raise DataError(f"point {bad[0] + 1}, column {name!r}: must lie in "
                                    f"[{MIN_ERROR:g}, {MAX_ERROR:g}], got {cols[name][bad[0]]!r}")
        for name in VALUE_RANGES.keys() & set(cols):
            lo, hi = VALUE_RANGES[name]
            bad = np.flatnonzero((cols[name] < lo) | (cols[name] > hi))
            if bad.size:
                raise DataError(f"point {bad[0] + 1}, column {name!r}: must lie in "
                                f"[{lo:g}, {hi:g}], got {cols[name][bad[0]]!r}")
        if n < 2:
            raise DataError(f"{n} data point(s): at least 2 are needed to fit")
        return cls(cols["force_pN"], t, cols["extension_nm"], cols.get("extension_err_nm"),
                   cols.get("torque_pNnm"), np.arange(1, n + 1), source,
                   cols.get("torque_err_pNnm"))

    @property
    def n_points(self) -> int:
        return int(self.turns.size)

    @property
    def forces(self) -> np.ndarray:
        """The distinct forces, ascending."""
        return np.unique(self.force_pN)

    @property
    def has_errors(self) -> bool:
        return self.extension_err_nm is not None

    @property
    def has_torque(self) -> bool:
        return self.torque_pNnm is not None

    def groups(self) -> list[tuple[float, np.ndarray]]:
        """(force, indices of its points in file order) for each force, ascending."""
        return [(float(F), np.flatnonzero(self.force_pN == F)) for F in self.forces]


def _data_error(src: object, row: int, line: int, column: str | None, msg: str) -> DataError:
    where = f"{src}: data row {row} (file line {line})"
    if column is not None:
        where += f", column {column!r}"
    return DataError(f"{where}: {msg}")


def _short(text: str, n: int = 40) -> str:
    return repr(text if len(text) <= n else text[:n] + "...")


def _parse_number(src: object, text: str, row: int, line: int, column: str) -> float:
    """The number in ``text``; NaN for an absent value where the column allows it."""
    s = text.strip()
    absent_ok = column in ABSENT_ALLOWED
    if s == "" or _NAN.match(s):
        if absent_ok:
            return math.nan
        what = "empty value" if s == "" else f"{_short(s)} is not allowed"
        raise _data_error(src, row, line, column, f"{what} (a number is required)")
    if _INF.match(s):
        raise _data_error(src, row, line, column,
                          f"{_short(s)} is not allowed (finite numbers only)")
    if len(s) > 400:
        raise _data_error(src, row, line, column,
                          f"{_short(s)} ({len(s)} characters) is too long for a number")
    if not _NUMBER.match(s):
        raise _data_error(src, row, line, column, f"{_short(s)} is not a number")
    x = float(s)
    if not math.isfinite(x):
        raise _data_error(src, row, line, column, f"{_short(s)} overflows (not a finite number)")
    if column in POSITIVE_COLUMNS and not x > 0:
        raise _data_error(src, row, line, column, f"must be > 0, got {s!r}")
    if column in VALUE_RANGES:
        lo, hi = VALUE_RANGES[column]
        if not lo <= x <= hi:
            raise _data_error(src, row, line, column,
                              f"must lie in [{lo:g}, {hi:g}], got {s!r}")
    if column in ("extension_err_nm", "torque_err_pNnm") and not MIN_ERROR <= x <= MAX_ERROR:
        raise _data_error(src, row, line, column,
                          f"must lie in [{MIN_ERROR:g}, {MAX_ERROR:g}] (one standard deviation; "
                          f"weights 1/err^2 must stay finite), got {s!r}")
    return x


def _read_text(p: Path) -> str:
    try:
        if not stat.S_ISREG(p.stat().st_mode):
            raise DataError(f"cannot read data file {str(p)!r}: not a regular file")
        with open(p, "rb") as fh:
            raw = fh.read(MAX_FILE_BYTES + 1)
    except DataError:
        raise
    except OSError as exc:
        raise DataError(f"cannot read data file {str(p)!r}: {exc.strerror or exc}") from None
    if len(raw) > MAX_FILE_BYTES:
        raise DataError(f"{p}: file is larger than the {MAX_FILE_BYTES} bytes accepted")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        raise DataError(f"{p}: file line {line} is not UTF-8 text (byte {exc.start}); "
                        "expected a CSV file") from None
    if "\x00" in text:
        line = text[:text.index("\x00")].count("\n") + 1
        raise DataError(f"{p}: file line {line} contains a NUL byte; expected a CSV text file")
    if not text.strip():
        raise DataError(f"{p}: file is empty (expected a header row with columns "
                        f"{', '.join(REQUIRED_COLUMNS)})")
    return text


def _rows_text(rows: np.ndarray) -> str:
    return ", ".join(str(int(r)) for r in rows[:10]) + (" ..." if rows.size > 10 else "")


def load_hat_data(path: str | Path) -> HatData:
    """Read a hat-curve CSV file (see the module docstring); DataError on any problem."""
    p = Path(path)
    text = _read_text(p)
    reader = csv.reader(io.StringIO(text, newline=""), strict=True)
    header: list[str] | None = None
    header_line = 0
    index: dict[str, int] = {}
    values: dict[str, list[float]] = {}
    rows: list[int] = []
    n_data = 0
    while True:
        try:
            fields = next(reader)
        except StopIteration:
            break
        except csv.Error as exc:
            line = reader.line_num
            if header is None:
                raise DataError(f"{p}: file line {line} (header): malformed CSV: {exc}") from None
            raise _data_error(p, n_data + 1, line, None, f"malformed CSV: {exc}") from None
        line = reader.line_num
        if not fields or (len(fields) == 1 and not fields[0].strip()):
            continue  # blank line
        if fields[0].lstrip().startswith("#"):
            continue  # comment line
        if header is None:
            header = [f.strip() for f in fields]
            header_line = line
            seen: dict[str, int] = {}
            for j, name in enumerate(header):
                if not name:
                    continue
                if name in seen:
                    raise DataError(f"{p}: header (file line {line}): duplicate column "
                                    f"{name!r} (columns {seen[name] + 1} and {j + 1})")
                seen[name] = j
            missing = [c for c in REQUIRED_COLUMNS if c not in seen]
            if missing:
                hint = ""
                if len(header) == 1 and any(d in header[0] for d in ";\t| "):
                    hint = " (only one column was found: is the file comma-separated?)"
                raise DataError(
                    f"{p}: header (file line {line}) lacks the required column(s) "
                    f"{', '.join(repr(c) for c in missing)}; found "
                    f"{', '.join(_short(h, 30) for h in header[:10])}"
                    f"{' ...' if len(header) > 10 else ''}{hint}")
            index = {c: seen[c] for c in REQUIRED_COLUMNS + OPTIONAL_COLUMNS if c in seen}
            values = {c: [] for c in index}
            continue
        n_data += 1
        if len(fields) != len(header):
            if len(fields) < len(header):
                col = header[len(fields)] or f"#{len(fields) + 1}"
                msg = (f"has {len(fields)} fields, the header has {len(header)} (no value for "
                       f"column {col!r})")
            else:
                msg = f"has {len(fields)} fields, the header has {len(header)} (extra fields)"
            raise _data_error(p, n_data, line, None, msg)
        for c, j in index.items():
            values[c].append(_parse_number(p, fields[j], n_data, line, c))
        rows.append(n_data)
    if header is None:
        raise DataError(f"{p}: no header row (only blank or comment lines)")
    if n_data == 0:
        raise DataError(f"{p}: no data rows after the header (file line {header_line})")
    arr = {c: np.array(v, dtype=float) for c, v in values.items()}
    row_no = np.array(rows, dtype=int)
    notes: list[str] = []
    # the simulator's own tables (plectoneme simulate's results.csv, docs/data/*_points.csv)
    # carry their errors as *_sem_*: not read as errors (a fit weighted by them is another
    # fit), but said, so that a fit to them is not taken for a weighted one
    for sem, err in SIMULATOR_ERROR_COLUMNS:
        if sem in seen and err not in index:
            notes.append(f"column {sem!r} (the simulator's standard error) is not read as an "
                         f"error: the error column is {err!r} (rename it to weight the fit "
                         "by it)")
    # optional columns absent everywhere: drop them
    for c in OPTIONAL_COLUMNS:
        if c in arr and np.all(np.isnan(arr[c])):
            del arr[c]
            notes.append(f"column {c!r} has no values (all nan or empty): ignored")
    # rows with an absent quantity: skip them
    keep = np.ones(row_no.size, dtype=bool)
    for c in ("extension_nm",) + OPTIONAL_COLUMNS:
        if c not in arr:
            continue
        absent = np.isnan(arr[c]) & keep
        if absent.any():
            notes.append(f"{int(absent.sum())} data row(s) skipped: no value (nan or empty) in "
                         f"column {c!r} (data rows {_rows_text(row_no[absent])})")
            keep &= ~absent
    n_kept = int(keep.sum())
    if n_kept < 2:
        extra = f" ({'; '.join(notes)})" if notes else ""
        raise DataError(f"{p}: {n_kept} usable data row(s): at least 2 are needed to fit{extra}")
    arr = {c: a[keep] for c, a in arr.items()}
    # rows that repeat an earlier row exactly count twice in a fit (its errors shrink by
    # sqrt 2): kept, as the data say, but said
    table = np.column_stack([arr[c] for c in arr])
    _, first = np.unique(table, axis=0, return_index=True)
    dup = np.setdiff1d(np.arange(table.shape[0]), first)
    if dup.size:
        notes.append(f"{dup.size} data row(s) repeat an earlier row exactly (data rows "
                     f"{_rows_text(row_no[keep][dup])}): each copy counts as a measurement "
                     "of its own in a fit")
    return HatData(arr["force_pN"], arr["turns"], arr["extension_nm"],
                   arr.get("extension_err_nm"), arr.get("torque_pNnm"), row_no[keep], str(p),
                   arr.get("torque_err_pNnm"), notes)


def write_hat_data(data: HatData, path: str | Path) -> None:
    """Write ``data`` as a CSV file that :func:`load_hat_data` reads back."""
    cols = ["force_pN", "turns", "extension_nm"]
    arrays = [data.force_pN, data.turns, data.extension_nm]
    for name in OPTIONAL_COLUMNS:
        a = getattr(data, name)
        if a is not None:
            cols.append(name)
            arrays.append(a)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for i in range(data.n_points):
            w.writerow([csv_cell(float(a[i])) for a in arrays])  # NaN: an empty field


__all__ = [
    "OPTIONAL_COLUMNS",
    "REQUIRED_COLUMNS",
    "HatData",
    "load_hat_data",
    "write_hat_data",
]
