"""Fixed points of a model's section map, found numerically (scipy path) from the model's guesses.

Used by ``pdtk limit-cycle`` and by claims. Each fixed point is refined by Newton on the simulated
section map, and its multipliers come from the variational equations (or central differences where
the section chart is singular at the fixed point).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from pdtk.derivations.hybrid import Guess, Model
from pdtk.errors import PdtkError
from pdtk.numerics import continuation, hybrid
from pdtk.numerics.fixedpoints import FixedPoint, multipliers, newton
from pdtk.numerics.system import NumericSystem


@dataclass
class FixedPointReport:
    label: str
    note: str
    found: bool
    message: str
    section: np.ndarray | None = None
    state: np.ndarray | None = None
    period: float | None = None
    fixed_point: FixedPoint | None = None
    expected: dict = field(default_factory=dict)

    @property
    def stable(self) -> bool | None:
        return None if self.fixed_point is None else self.fixed_point.stable()

    def as_dict(self, system: NumericSystem) -> dict:
        out: dict = {"label": self.label, "note": self.note, "found": self.found, "message": self.message}
        if self.found:
            fp = self.fixed_point
            out["section"] = {n: float(v) for n, v in zip(system.module.SECTION, self.section)}
            out["state"] = {n: float(v) for n, v in zip(system.module.STATE, self.state)}
            out["period"] = self.period
            out["multipliers"] = [
                {"re": float(m.real), "im": float(m.imag), "abs": float(abs(m))} for m in fp.multipliers
            ]
            out["spectral_radius"] = fp.spectral_radius
            out["stable"] = self.stable
            out["newton"] = {"iterations": fp.newton.iterations, "residual": fp.newton.residual}
        if self.expected:
            out["closed_form"] = self.expected
        return out


def section_jacobian(system: NumericSystem, s, p, method: str, **kw) -> np.ndarray:
    """Jacobian of the section map at ``s``: variational equations, or central differences.

    The differences shrink the step (1e-6, 1e-8, ..., 1e-12 relative) until two successive
    estimates agree. Below 1e-12 a double-precision state no longer resolves the motion, so a fixed
    point whose smooth neighbourhood is smaller than that (a wheel at rest within ~1e-8 of
    alpha = pi/n, where the rocking branch is |z| < dn z ~ 1e-17) is reported as unresolved.
    """
    if method == "variational":
        return hybrid.section_jacobian_variational(system, s, p, **kw)[0]
    scale = max(1.0, float(np.max(np.abs(s))))
    previous = None
    for k in range(4):
        step = 1e-6 * 1e-2**k * scale
        # the differences need map errors far below the step: tighten the absolute tolerance with it
        opts = {**kw, "atol": min(kw.get("atol", hybrid.DEFAULT_ATOL), 1e-8 * step)}
        jac = hybrid.jacobian_fd(lambda v, opts=opts: _checked_map(system, v, p, **opts).x, s, step=step)
        if previous is not None and np.allclose(jac, previous, rtol=1e-5, atol=1e-9):
            return jac
        previous = jac
    raise FloatingPointError(
        f"the section map is not smooth on any resolvable neighbourhood of s = {s} "
        "(finite differences do not settle down to steps of 1e-12)"
    )


def _checked_map(system, s, p, **kw):
    r = hybrid.section_map(system, s, p, **kw)
    if not r.success:
        raise FloatingPointError(r.message)
    return r


def refine(system: NumericSystem, p, guess: Guess, **kw) -> FixedPointReport:
    """Newton on the simulated section map from ``guess``; multipliers at the converged point."""
    s0 = np.asarray(guess.section, dtype=float)
    method = guess.jacobian

    def resid(s):
        return _checked_map(system, s, p, **kw).x - s

    def jac(s):
        return section_jacobian(system, s, p, method, **kw) - np.eye(s.size)

    res = newton(resid, jac, s0)
    if not res.converged:
        return FixedPointReport(
            guess.label,
            guess.note,
            False,
            f"no fixed point found: Newton did not converge ({res.message})",
            expected=guess.expected,
        )
    s = res.x
    r = _checked_map(system, s, p, **kw)
    try:
        jac_s = section_jacobian(system, s, p, method, **kw)
    except FloatingPointError as exc:
        return FixedPointReport(
            guess.label, guess.note, False, f"multipliers not resolved: {exc}", expected=guess.expected
        )
    fp = FixedPoint(s, jac_s, multipliers(jac_s), r.t if guess.has_period else None, res)
    state = system.from_section(s, p)
    return FixedPointReport(
        guess.label, guess.note, True, "converged", s, np.asarray(state), fp.period, fp, guess.expected
    )


def fixed_points(model: Model, params, system: NumericSystem | None = None, **kw) -> list[FixedPointReport]:
    """Every fixed point the model predicts at ``params``, each refined numerically.

    A guess made at other parameters (``Guess.anchor``) is first carried to ``params`` by
    continuation along the straight path between them; a family that folds back or ends on the
    way is reported as not found, with the reason. Guesses that converge to the same fixed point
    are reported once.
    """
    if model.guesses is None:
        raise PdtkError(
            f"model `{model.name}` declares no fixed-point guesses (no return map: a pure flow has no impacts)"
        )
    system = system or NumericSystem.of(model)
    p = system.params(params)
    reports: list[FixedPointReport] = []
    for guess in model.guesses(params):
        if guess.anchor:
            p0 = system.params(params.replace(**guess.anchor))
            if not np.array_equal(p0, p):
                s, why = carry(model, guess.section, p0, p)
                if s is None:
                    reports.append(FixedPointReport(guess.label, guess.note, False, why, expected=guess.expected))
                    continue
                guess = dataclasses.replace(guess, section=tuple(s))
        report = refine(system, p, guess, **kw)
        twin = next((r for r in reports if report.found and r.found and _same(r.section, report.section)), None)
        if twin is not None:
            report = FixedPointReport(guess.label, guess.note, False, f"the same fixed point as `{twin.label}`")
        reports.append(report)
    return reports


def carry(model: Model, s0, p0: np.ndarray, p1: np.ndarray) -> tuple[np.ndarray | None, str]:
    """A fixed point near ``s0`` at parameters ``p0`` followed to ``p1`` (pseudo-arclength
    continuation on the generated simulator, C when a compiler is available)."""
    from pdtk.codegen import fastest

    sim = fastest(model)
    step = continuation.simulator_step(sim, lambda t: p0 + t * (p1 - p0), rtol=1e-11, atol=1e-13)
    s, why, t = continuation.homotopy(step, np.asarray(s0, dtype=float))
    if s is None:

        def at(v):
            return ", ".join(f"{prm.name}={x:.6g}" for prm, x in zip(model.params, v))

        return None, f"no fixed point found: following it from ({at(p0)}), {why} at ({at(p0 + t * (p1 - p0))})"
    return s, why


def _same(a, b, tol: float = 1e-7) -> bool:
    return bool(np.max(np.abs(np.asarray(a) - np.asarray(b))) <= tol)
