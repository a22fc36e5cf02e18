"""pdtk: a computer-algebra-first toolkit for the mechanics of passive walking and gymnastics.

Each model is described once (``pdtk.derivations.<model>``); closed forms, perturbation series,
generated C/numpy simulators and the claim table (``pdtk verify``) are all produced from that
description. Importing ``pdtk`` is cheap: sympy is loaded only when a derivation is needed, so the
generated numpy modules (``pdtk.generated.<model>``) work with numpy alone.
"""

__version__ = "0.1.0"

from pdtk.errors import ParameterError, PdtkError  # noqa: E402

__all__ = ["ParameterError", "PdtkError", "get_model", "model_names", "__version__"]


def __getattr__(name: str):
    if name in ("get_model", "model_names"):
        from pdtk import models

        return getattr(models, name)
    raise AttributeError(f"module 'pdtk' has no attribute {name!r}")
