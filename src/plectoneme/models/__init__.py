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
from .base import DEFAULT_MODEL, REGISTRY, Model, ParamSpec
from .trap import trap_curve

MODEL_NAMES: tuple[str, ...] = ("purohit2008", "marko2007", "moroz-nelson", "wlc", "domains")


#: the options each model takes (its constructor's keywords); the others take none
MODEL_OPTIONS: dict[str, tuple[str, ...]] = {
    "purohit2008": ("closure", "helix_energy", "fluctuation", "buckling", "end_correction"),
    "domains": ("stretched", "detector", "neck", "end_loop", "superhelix"),
}


def get_model(name: str, **options: Any) -> Model:
    """The model called ``name``; ``options`` go to purohit2008 (closure, ...) and to
    domains (``stretched``, ``detector``, ``neck``, ``end_loop``, ``superhelix``); the other models take
    none.  An option the model does not take is a ParameterError (it was dropped silently
    before the fourth session of 2026-12-24: a misspelt option gave the default model)."""
    if name not in REGISTRY:
        raise ParameterError(f"model must be one of {', '.join(MODEL_NAMES)}, got {name!r}")
    allowed = MODEL_OPTIONS.get(name, ())
    unknown = sorted(set(options) - set(allowed))
    if unknown:
        takes = f"takes the options {', '.join(allowed)}" if allowed else "takes no options"
        raise ParameterError(f"model {name} {takes}; got {', '.join(unknown)}")
    return REGISTRY[name](**options)


__all__ = ["DEFAULT_MODEL", "MODEL_NAMES", "MODEL_OPTIONS", "Model", "ParamSpec", "get_model",
           "trap_curve"]
