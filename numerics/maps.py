"""Utilities on section maps given as callables: orbits, outcome boundaries, preimages.

They work on any map ``s -> s'`` (scalar or vector section coordinates) that raises
``FloatingPointError`` where the map is undefined, so they serve the scipy path, the generated C
library and the numpy module alike.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


@dataclass
class Orbit:
    """Iterates ``s_0, s_1, ...`` and whether they settled on a fixed point."""

    points: list[float]
    converged: bool
    limit: float

    @property
    def last(self) -> float:
        return self.points[-1]


def iterate(
    step: Callable[[float], float], s0: float, *, max_iter: int = 100_000, tol: float = 1e-13, keep: int | None = None
) -> Orbit:
    """Iterate a scalar map until successive iterates agree to ``tol`` (relative to max(1, |s|))."""
    pts = [float(s0)]
    s = float(s0)
    for _ in range(max_iter):
        s_new = float(step(s))
        pts.append(s_new)
        if keep is not None and len(pts) > keep:
            del pts[1:-keep]
        if abs(s_new - s) <= tol * max(1.0, abs(s_new)):
            return Orbit(pts, True, s_new)
        s = s_new
    return Orbit(pts, False, s)


def bisect_boundary(
    outcome: Callable[[float], object], lo: float, hi: float, *, tol: float = 1e-14, max_iter: int = 2000
) -> float:
    """The point in ``[lo, hi]`` where ``outcome`` switches value (``outcome(lo) != outcome(hi)``).

    Stops when the bracket is below ``tol`` relative to the point (so tiny boundaries are resolved).
    """
    o_lo, o_hi = outcome(lo), outcome(hi)
    if o_lo == o_hi:
        raise ValueError(f"no switch of outcome in [{lo}, {hi}] (both {o_lo!r})")
    for _ in range(max_iter):
        mid = 0.5 * (lo + hi)
        if hi - lo <= tol * abs(mid) or mid in (lo, hi):
            break
        o = outcome(mid)
        if o == o_lo:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def solve_scalar(
    f: Callable[[float], float], x0: float, x1: float, *, tol: float = 1e-14, max_iter: int = 100
) -> float:
    """Secant iteration for ``f(x) = 0`` from ``x0, x1`` (for smooth branches of a map)."""
    f0, f1 = f(x0), f(x1)
    for _ in range(max_iter):
        if f1 == f0:
            break
        x2 = x1 - f1 * (x1 - x0) / (f1 - f0)
        x0, f0 = x1, f1
        x1, f1 = x2, f(x2)
        if abs(x1 - x0) <= tol * max(1.0, abs(x1)):
            return x1
    if abs(f1) > 1e-10 * max(1.0, abs(x1)):
        raise FloatingPointError(f"secant iteration did not converge (x = {x1}, f = {f1})")
    return x1


def compose(step: Callable[[float], float], m: int) -> Callable[[float], float]:
    """``step`` applied ``m`` times."""

    def stepped(s: float) -> float:
        for _ in range(m):
            s = step(s)
        return s

    return stepped


def as_array(x) -> np.ndarray:
    return np.atleast_1d(np.asarray(x, dtype=float))
