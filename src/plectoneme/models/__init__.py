"""Interchangeable hat-curve models: ``purohit2008``, ``marko2007``, ``moroz-nelson``, ``wlc``,
``domains``.

``get_model(name, **options)`` returns a model; ``model.curve(force, turns, params)`` a
:class:`plectoneme.curves.HatCurve`.  :func:`trap_curve` puts any model with a free
energy in a torsional trap (paper footnote 3).
"""

from __future__ import annotations

from typing import Any

from ..errors import ParameterError
from . import analytic, domains, purohit  # noqa: F401  (register the models)
from .base import REGISTRY, Model, ParamSpec
from .trap import trap_curve

MODEL_NAMES: tuple[str, ...] = ("purohit2008", "marko2007", "moroz-nelson", "wlc", "domains")


def get_model(name: str, **options: Any) -> Model:
    """The model called ``name``; ``options`` go to purohit2008 (closure, ...) and to
    domains (``stretched``, ``detector``, ``neck``, ``end_loop``); the other models take none
    (and ignore them)."""
    if name not in REGISTRY:
        raise ParameterError(f"model must be one of {', '.join(MODEL_NAMES)}, got {name!r}")
    if name == "domains":
        options = {k: v for k, v in options.items() if k in ("stretched", "detector", "neck",
                                                          "end_loop")}
    elif options and name != "purohit2008":
        options = {}
    return REGISTRY[name](**options)


__all__ = ["MODEL_NAMES", "Model", "ParamSpec", "get_model", "trap_curve"]
