"""In-memory fast path: the numpy module with its kernels compiled by symengine's LLVM backend.

The vectorized runtime (integrator, events, resets) is the numpy module's; only the expression
kernels (right-hand side, guards, guard rates, resets) are replaced by ``symengine.Lambdify``
functions, which take the batch as one ``(..., nx + np)`` array.
"""

from __future__ import annotations

import types

import numpy as np
import symengine as se
import sympy as sp

from pdtk.codegen import numpy_backend
from pdtk.derivations.hybrid import HybridSystem


def _kernel(args, exprs, scalar: bool, nx: int):
    f = se.Lambdify(args, [se.sympify(e) for e in exprs], backend="llvm", cse=True)

    def call(x, p):
        x = np.asarray(x, dtype=float)
        p = np.asarray(p, dtype=float)
        shape = np.broadcast_shapes(x.shape[:-1], p.shape[:-1])
        xp = np.concatenate([np.broadcast_to(x, shape + (nx,)), np.broadcast_to(p, shape + (p.shape[-1],))], axis=-1)
        out = np.asarray(f(xp))
        out = out.reshape(shape + (len(exprs),))
        return out[..., 0] if scalar else out

    return call


def load(system: HybridSystem) -> types.ModuleType:
    """The numpy module of ``system`` with LLVM-compiled kernels."""
    module = numpy_backend.load(system)
    args = [*system.state, *system.param_symbols]
    nx = system.nx
    # symengine cannot compile Piecewise with relational conditions on every build; resets that
    # carry them keep the numpy kernels (they run once per event, not per stage).
    module.rhs = _kernel(args, list(system.rhs), False, nx)
    guards, rates = [], []
    for g in system.guards:
        guards.append(_kernel(args, [g.expr], True, nx))
        rates.append(_kernel(args, [system.guard_rate(g)], True, nx))
    module.GUARD_FUNCTIONS = tuple(guards)
    module.GUARD_RATE_FUNCTIONS = tuple(rates)
    module.__dict__["BACKEND"] = "llvm"
    _ = sp  # sympy expressions are converted by symengine.sympify
    return module
