"""One interface for hat-curve models: parameters with units, defaults and bounds.

A model maps (force, turns, parameters) to extension and torque, vectorised over turns,
and (where it has one) to the free energy at fixed turns, which the torsional-trap
ensemble needs.  Parameter names are the long command-line option names with
underscores: ``bend_modulus``, ``twist_modulus``, ``length``, ``temperature``,
``plectoneme_twist_persistence``, ... .
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import ClassVar

import numpy as np

from ..curves import HatCurve
from ..errors import ParameterError


@dataclass(frozen=True)
class ParamSpec:
    """A model parameter: default value, unit, allowed (open) interval, description."""

    name: str
    default: float
    unit: str
    lower: float
    upper: float
    description: str

    def check(self, value: object) -> float:
        if isinstance(value, (bool, np.bool_)):  # float(True) is 1: a flag, not a value
            raise ParameterError(f"{self.name} must be a number, got {value!r}")
        try:
            x = float(value)  # type: ignore[arg-type]
        except (TypeError, ValueError):
            raise ParameterError(f"{self.name} must be a number, got {value!r}") from None
        if not (math.isfinite(x) and self.lower <= x <= self.upper):
            unit = f" {self.unit}" if self.unit else ""
            raise ParameterError(
                f"{self.name} must lie in [{self.lower:g}, {self.upper:g}]{unit}, got {value!r}"
            )
        return x


COMMON: tuple[ParamSpec, ...] = (
    ParamSpec("bend_modulus", 205.0, "pN nm^2", 1.0, 1e4, "bending modulus Kb"),
    ParamSpec("twist_modulus", 431.0, "pN nm^2", 1.0, 1e4, "twist modulus Kt"),
    ParamSpec("length", 750.0, "nm", 1.0, 1e6, "contour length L"),
    # 0 K (the athermal rod) only for purohit2008; every other model and the simulator need
    # >= params.MIN_TEMPERATURE_K (checked where kT is formed)
    ParamSpec("temperature", 300.0, "K", 0.0, 1000.0,
              "temperature T (0 K, the athermal rod, only for purohit2008; otherwise >= 0.001 K)"),
)


class Model:
    """Base class: subclasses set ``name``, ``specs`` and implement :meth:`curve`."""

    name: str = ""
    specs: tuple[ParamSpec, ...] = COMMON
    #: parameters that do not enter the model's extension and torque, with the reason
    #: (fit refuses to free them: their "fitted" value would be noise)
    inert_parameters: ClassVar[Mapping[str, str]] = MappingProxyType({})
    #: :meth:`free_energy` gives the fixed-turns free energy (the torsional trap needs it)
    has_free_energy: bool = True
    #: the torque equals (1 / 2 pi) dG/dn (G the fixed-turns free energy, n the turns);
    #: checked by central differences for every model that claims it (tests/test_model_properties.py)
    torque_is_free_energy_derivative: bool = True
    #: why not, when it does not hold (for warnings)
    torque_derivative_note: str = ""
    #: extension never rises with |turns| (checked by property tests)
    extension_non_increasing: bool = True

    def defaults(self) -> dict[str, float]:
        return {s.name: s.default for s in self.specs}

    def spec(self, name: str) -> ParamSpec:
        for s in self.specs:
            if s.name == name:
                return s
        allowed = ", ".join(s.name for s in self.specs)
        raise ParameterError(f"model {self.name} has no parameter {name!r} (has: {allowed})")

    def resolve(self, params: Mapping[str, object] | None) -> dict[str, float]:
        """Defaults updated by ``params``, each value checked against its bounds."""
        out = self.defaults()
        for k, v in (params or {}).items():
            out[k] = self.spec(k).check(v)
        return out

    def curve(self, force: float, turns: Sequence[float] | np.ndarray,
              params: Mapping[str, object] | None = None) -> HatCurve:
        raise NotImplementedError

    def free_energy(self, force: float, turns: np.ndarray,
                    params: Mapping[str, object] | None = None) -> np.ndarray:
        """Free energy (pN nm) at fixed force and fixed turns; by default from :meth:`curve`."""
        if not self.has_free_energy:
            raise ParameterError(f"model {self.name} has no free energy")
        c = self.curve(force, turns, params)
        if c.free_energy.size == 0:
            raise ParameterError(f"model {self.name} has no free energy")
        return c.free_energy


REGISTRY: dict[str, Callable[[], Model]] = {}

#: the default model of ``plectoneme curve`` and ``fit`` and of ``fitting.fit_hat_curves``:
#: the one that meets issue 11's accuracy bar against the Monte Carlo (docs/models.md,
#: "domains: validation"; since the session of 2026-12-25, ``marko2007`` before)
DEFAULT_MODEL = "domains"


def register(cls: type[Model]) -> type[Model]:
    REGISTRY[cls.name] = cls
    return cls
