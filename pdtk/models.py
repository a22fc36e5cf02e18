"""The model registry: CLI name -> model module. Importing a model is cheap; deriving is cached."""

from __future__ import annotations

import importlib

from pdtk.derivations.hybrid import Model
from pdtk.errors import UnknownModelError

# name -> module under pdtk.derivations (the name is the module name, per the design)
_MODULES = {
    "rimless_wheel_2d": "pdtk.derivations.rimless_wheel_2d",
}


def model_names() -> list[str]:
    return list(_MODULES)


def get_model(name: str) -> Model:
    """The :class:`~pdtk.derivations.hybrid.Model` registered under ``name``."""
    if name not in _MODULES:
        raise UnknownModelError(f"unknown model `{name}`; known models: {', '.join(_MODULES)}")
    return importlib.import_module(_MODULES[name]).MODEL
