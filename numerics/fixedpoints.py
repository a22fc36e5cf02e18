"""Fixed points of return maps: damped Newton, Jacobians, multipliers, stability.

Works in any dimension. The map and its Jacobian are plain callables so the same solver serves the
section map of a rimless wheel, the stride map of a walker or a period-k composition.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


@dataclass
class NewtonResult:
    """``converged`` with the solution ``x``, residual norm and iteration count, or the reason why not."""

    converged: bool
    x: np.ndarray
    residual: float
    iterations: int
    message: str


def newton(
    residual: Callable[[np.ndarray], np.ndarray],
    jacobian: Callable[[np.ndarray], np.ndarray],
    x0,
    *,
    tol: float = 1e-12,
    max_iter: int = 50,
    max_backtracks: int = 30,
) -> NewtonResult:
    """Solve ``residual(x) = 0`` by Newton's method with backtracking on ``|residual|``.

    ``residual`` may raise ``FloatingPointError`` (e.g. the map failed); such a trial point is
    treated as a failed step and the step is shortened.
    """
    x = np.atleast_1d(np.asarray(x0, dtype=float)).copy()
    try:
        r = np.atleast_1d(residual(x))
    except FloatingPointError as exc:
        return NewtonResult(False, x, float("inf"), 0, f"residual undefined at the initial guess: {exc}")
    norm = float(np.linalg.norm(r))
    for it in range(1, max_iter + 1):
        if norm <= tol * max(1.0, float(np.linalg.norm(x))):
            return NewtonResult(True, x, norm, it - 1, "converged")
        try:
            jac = np.atleast_2d(jacobian(x))
            step = np.linalg.solve(jac, -r)
        except (np.linalg.LinAlgError, FloatingPointError) as exc:
            return NewtonResult(False, x, norm, it, f"singular or undefined Jacobian: {exc}")
        lam = 1.0
        for _ in range(max_backtracks):
            xt = x + lam * step
            try:
                rt = np.atleast_1d(residual(xt))
                nt = float(np.linalg.norm(rt))
            except FloatingPointError:
                nt = float("inf")
            if np.isfinite(nt) and nt < norm or nt <= tol:
                break
            lam *= 0.5
        else:
            return NewtonResult(False, x, norm, it, "no decrease along the Newton direction")
        x, r, norm = xt, rt, nt
    converged = norm <= tol * max(1.0, float(np.linalg.norm(x)))
    return NewtonResult(converged, x, norm, max_iter, "converged" if converged else "iteration limit reached")


@dataclass
class FixedPoint:
    """A fixed point of a return map with its multipliers."""

    x: np.ndarray
    jacobian: np.ndarray
    multipliers: np.ndarray
    period: float | None
    newton: NewtonResult | None = None

    @property
    def spectral_radius(self) -> float:
        return float(np.max(np.abs(self.multipliers))) if self.multipliers.size else 0.0

    def stable(self, ignore_unit: int = 0, tol: float = 1e-9) -> bool:
        """Asymptotically stable: every multiplier inside the unit circle, except ``ignore_unit``
        multipliers equal to 1 that belong to a family of fixed points (e.g. heading)."""
        mags = sorted(np.abs(self.multipliers), reverse=True)
        mags = mags[ignore_unit:] if ignore_unit else mags
        return bool(all(m < 1.0 - tol for m in mags))


def multipliers(jac: np.ndarray) -> np.ndarray:
    """Eigenvalues of a map Jacobian, sorted by decreasing modulus (then by real part)."""
    ev = np.linalg.eigvals(np.atleast_2d(jac))
    order = sorted(range(ev.size), key=lambda i: (-abs(ev[i]), -ev[i].real, -ev[i].imag))
    return ev[order]
