"""Load a project file that is not a package module (a script, an example) for a test."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

ROOT = Path(__file__).resolve().parents[1]


def load_file(path: Path, name: str | None = None) -> ModuleType:
    """Execute the Python file ``path`` as a fresh module (named ``name``, or its stem)."""
    spec = importlib.util.spec_from_file_location(name or path.stem, path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def load_script(name: str) -> ModuleType:
    """``scripts/{name}.py`` as a module."""
    return load_file(ROOT / "scripts" / f"{name}.py")
