"""The model registry: CLI name -> model module. Importing a model is cheap; deriving is cached."""

from __future__ import annotations

import importlib

from pdtk.derivations.hybrid import Model
from pdtk.errors import UnknownModelError

# name -> "module" (its MODEL) or "module:ATTRIBUTE" for a named special case defined in its
# parent's module (the simplest walker is the point-mass limit of walker_2d)
_MODULES = {
    "rimless_wheel_2d": "pdtk.derivations.rimless_wheel_2d",
    "walker_2d": "pdtk.derivations.walker_2d",
    "simplest_walker": "pdtk.derivations.walker_2d:SIMPLEST_WALKER",
    "rolling_disk": "pdtk.derivations.rolling_disk",
    "oblique_disk": "pdtk.derivations.oblique_disk",
}


def model_names() -> list[str]:
    return list(_MODULES)


def get_model(name: str) -> Model:
    """The :class:`~pdtk.derivations.hybrid.Model` registered under ``name``."""
    if name not in _MODULES:
        raise UnknownModelError(f"unknown model `{name}`; known models: {', '.join(_MODULES)}")
    module, _, attribute = _MODULES[name].partition(":")
    return getattr(importlib.import_module(module), attribute or "MODEL")
