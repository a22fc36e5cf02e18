"""pdtk: a computer-algebra-first toolkit for the mechanics of passive walking and gymnastics.

Each model is described once (``pdtk.derivations.<model>``); closed forms, perturbation series,
generated C/numpy simulators and the claim table (``pdtk verify``) are all produced from that
description.
"""

__version__ = "0.1.0"

from pdtk.errors import ParameterError, PdtkError  # noqa: E402
from pdtk.models import get_model, model_names  # noqa: E402

__all__ = ["ParameterError", "PdtkError", "get_model", "model_names", "__version__"]
