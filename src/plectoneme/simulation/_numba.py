"""Optional numba: ``njit`` is numba's when importable, else a no-op decorator.

Without numba the kernels run as plain Python (same code, same results up to
floating-point details of the compiled math library; slow).
"""

from __future__ import annotations

try:  # pragma: no cover - exercised by the environment, not by a test
    from numba import njit as _numba_njit

    HAVE_NUMBA = True
except ImportError:  # pragma: no cover
    _numba_njit = None  # type: ignore[assignment]
    HAVE_NUMBA = False


def njit(*args, **kwargs):
    """``numba.njit`` if numba is installed, otherwise return the function unchanged."""
    if HAVE_NUMBA:
        return _numba_njit(*args, **kwargs)
    if len(args) == 1 and callable(args[0]) and not kwargs:
        return args[0]
    return lambda f: f
