"""The numeric view of a hybrid system that the numerics layer works on.

:class:`NumericSystem` wraps the expression kernels of a generated module (numpy or LLVM backend):
right-hand side and its Jacobian, guards with gradients, rates, arming conditions, resets with
Jacobians, and the section chart. It deliberately does *not* use the module's own integrator:
numerics integrates with scipy, an independent method.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import ModuleType

import numpy as np


@dataclass(frozen=True)
class GuardFunctions:
    name: str
    index: int
    direction: int
    terminal: bool
    returns: bool
    value: object
    grad: object
    rate: object
    armed: object
    reset: object
    reset_jacobian: object


class NumericSystem:
    """Callables of one model for unbatched states ``x`` (shape (nx,)) and parameters ``p``."""

    def __init__(self, module: ModuleType):
        self.module = module
        self.name = module.MODEL
        self.nx = module.NX
        self.param_names = tuple(module.PARAMS)
        self.guards = tuple(
            GuardFunctions(
                name,
                k,
                module.DIRECTIONS[k],
                module.TERMINAL[k],
                module.RETURNS[k],
                module.GUARD_FUNCTIONS[k],
                module.GUARD_GRADIENTS[k],
                module.GUARD_RATE_FUNCTIONS[k],
                module.ARMED_FUNCTIONS[k],
                module.RESET_FUNCTIONS[k],
                module.RESET_JACOBIANS[k],
            )
            for k, name in enumerate(module.GUARDS)
        )
        self.has_section = module.from_section is not None
        self.ns = len(module.SECTION)

    @classmethod
    def of(cls, model, backend: str = "numpy") -> NumericSystem:
        """Build from a model name or :class:`~pdtk.derivations.hybrid.Model`."""
        from pdtk.codegen import compile as compile_model

        return cls(compile_model(model, backend))

    def params(self, params) -> np.ndarray:
        """A parameter vector from a validated ``Params`` mapping (or an array)."""
        if hasattr(params, "vector"):
            return np.asarray(params.vector, dtype=float)
        return np.asarray(params, dtype=float)

    def rhs(self, x, p) -> np.ndarray:
        return self.module.rhs(x, p)

    def jacobian(self, x, p) -> np.ndarray:
        return self.module.rhs_jacobian(x, p)

    def energy(self, x, p) -> float:
        return float(self.module.energy(x, p))

    def potential(self, x, p) -> float:
        """Energy with the speeds set to zero (states are laid out as (q, u), equal halves)."""
        x = np.array(x, dtype=float)
        x[self.nx // 2 :] = 0.0
        return float(self.module.energy(x, p))

    def kinetic(self, x, p) -> float:
        return self.energy(x, p) - self.potential(x, p)

    def to_section(self, x, p) -> np.ndarray:
        return self.module.to_section(x, p)

    def from_section(self, s, p) -> np.ndarray:
        return self.module.from_section(s, p)

    def to_section_jacobian(self, x, p) -> np.ndarray:
        return self.module.to_section_jacobian(x, p)

    def from_section_jacobian(self, s, p) -> np.ndarray:
        return self.module.from_section_jacobian(s, p)
