"""``python -m plectoneme`` runs the command-line interface (same as ``plectoneme``)."""

from .cli import main

if __name__ == "__main__":  # pragma: no cover - exercised by the CLI tests via subprocess
    raise SystemExit(main())
