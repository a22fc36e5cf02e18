"""Pseudo-arclength continuation of fixed points of a return map in one parameter.

The unknowns are ``(s, lam)``: section coordinates and the parameter. Each step predicts along the
tangent of ``G(s, lam) = P^k(s; lam) - s = 0`` and corrects with Newton on ``G`` plus the arclength
condition, so folds are passed. Along the branch three test functions are monitored, and where one
changes sign between two points the zero is located by a secant iteration on the arclength
(each trial point corrected back onto the branch):

* a **fold**: the parameter component of the tangent (a multiplier crosses +1);
* a **period doubling**: ``det(DP + I)`` (a real multiplier crosses -1; the period-2k orbit is
  born there and :func:`switch_period_doubling` starts it);
* a **torus** (Neimark-Sacker) point: ``|m|^2 - 1`` of the complex pair.

Jacobians are central differences of the map (the map is any callable; pdtk passes the generated C
simulator, whose errors are far below the difference step), so a 100-point continuation of a walker
takes well under a second of map evaluations.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from pdtk.numerics.fixedpoints import multipliers as sorted_multipliers

__all__ = [
    "BranchPoint",
    "Bifurcation",
    "Branch",
    "MapFunction",
    "simulator_step",
    "correct",
    "continue_branch",
    "homotopy",
    "switch_period_doubling",
]


@dataclass
class BranchPoint:
    lam: float
    s: np.ndarray
    period: float
    multipliers: np.ndarray
    jacobian: np.ndarray = field(repr=False, default=None)
    tangent: np.ndarray = field(repr=False, default=None)

    @property
    def stable(self) -> bool:
        return bool(np.all(np.abs(self.multipliers) < 1.0))

    @property
    def spectral_radius(self) -> float:
        return float(np.max(np.abs(self.multipliers)))


@dataclass
class Bifurcation:
    kind: str  # "fold", "period_doubling", "torus"
    lam: float
    s: np.ndarray
    multipliers: np.ndarray
    residual: float = 0.0  # |test function| at the located point


@dataclass
class Branch:
    points: list[BranchPoint] = field(default_factory=list)
    bifurcations: list[Bifurcation] = field(default_factory=list)
    status: str = ""
    period: int = 1

    @property
    def complete(self) -> bool:
        return self.status.startswith("reached")

    def lams(self) -> np.ndarray:
        return np.array([p.lam for p in self.points])


class MapFunction:
    """``P^k(s; lam)`` from a one-step map ``step(s, lam) -> (s_next, time)``, with derivatives."""

    def __init__(self, step: Callable, k: int = 1, h: float = 1e-6):
        self.step, self.k, self.h = step, k, h

    def __call__(self, s, lam):
        s = np.asarray(s, dtype=float)
        total = 0.0
        for _ in range(self.k):
            s, t = self.step(s, lam)
            total += t
        return np.asarray(s, dtype=float), total

    def residual(self, s, lam):
        return self(s, lam)[0] - s

    def jacobians(self, s, lam):
        """(dP/ds, dP/dlam) by central differences."""
        s = np.asarray(s, dtype=float)
        cols = []
        for j in range(s.size):
            h = self.h * max(1.0, abs(s[j]))
            e = np.zeros_like(s)
            e[j] = h
            cols.append((self(s + e, lam)[0] - self(s - e, lam)[0]) / (2 * h))
        hl = self.h * max(1.0, abs(lam))
        dlam = (self(s, lam + hl)[0] - self(s, lam - hl)[0]) / (2 * hl)
        return np.column_stack(cols), dlam


def simulator_step(sim, params_at: Callable[[float], np.ndarray], **opts) -> Callable:
    """``step(s, lam)`` of a compiled simulator (C or numpy module) whose parameter vector is
    ``params_at(lam)``; a failed map (fall, no event) raises ``FloatingPointError`` with its reason."""

    def step(s, lam):
        out, t, _, status = sim.section_map(np.asarray(s, dtype=float), params_at(lam), **opts)
        status = int(np.asarray(status).ravel()[0])
        if status != 0:
            raise FloatingPointError(sim.status_message(status) if hasattr(sim, "status_message") else status)
        return np.asarray(out, dtype=float).ravel(), float(np.asarray(t).ravel()[0])

    return step


def _tangent(ds_mat: np.ndarray, dlam: np.ndarray, previous: np.ndarray | None) -> np.ndarray:
    m = ds_mat.shape[0]
    big = np.hstack([ds_mat - np.eye(m), dlam[:, None]])
    _, _, vt = np.linalg.svd(big)
    t = vt[-1]
    if previous is not None and t @ previous < 0:
        t = -t
    return t / np.linalg.norm(t)


def correct(fmap: MapFunction, s, lam, tol: float = 1e-10, max_iter: int = 30):
    """Newton at fixed ``lam``; returns (s, converged)."""
    s = np.asarray(s, dtype=float)
    for _ in range(max_iter):
        try:
            r = fmap.residual(s, lam)
        except FloatingPointError:
            return s, False
        if np.linalg.norm(r) < tol:
            return s, True
        try:
            jac, _ = fmap.jacobians(s, lam)
            s = s - np.linalg.solve(jac - np.eye(s.size), r)
        except (FloatingPointError, np.linalg.LinAlgError):
            return s, False
    try:
        return s, bool(np.linalg.norm(fmap.residual(s, lam)) < tol)
    except FloatingPointError:
        return s, False


class _Tracer:
    """The predictor-corrector of one branch (weighted arclength, ``scale`` on (s, lam))."""

    def __init__(self, fmap: MapFunction, scale: np.ndarray, tol: float):
        self.fmap, self.scale, self.tol = fmap, scale, tol

    def point(self, z: np.ndarray, previous_tangent: np.ndarray | None) -> BranchPoint:
        s, lam = z[:-1], z[-1]
        jac, dlam = self.fmap.jacobians(s, lam)
        _, period = self.fmap(s, lam)
        t = _tangent(jac, dlam, None)
        t = t / np.linalg.norm(t * self.scale)
        if previous_tangent is not None and t @ (previous_tangent * self.scale**2) < 0:
            t = -t
        return BranchPoint(lam, s.copy(), period, sorted_multipliers(jac), jac, t)

    def corrected(self, z: np.ndarray, t: np.ndarray, ds: float) -> np.ndarray | None:
        """The branch point at weighted arclength ``ds`` along ``t`` from ``z`` (None: no convergence)."""
        z_pred = z + ds * t
        zc = z_pred.copy()
        w = t * self.scale**2
        for _ in range(12):
            sc, lc = zc[:-1], zc[-1]
            try:
                r = self.fmap.residual(sc, lc)
                jac_s, jac_l = self.fmap.jacobians(sc, lc)
            except FloatingPointError:
                return None
            big = np.vstack([np.hstack([jac_s - np.eye(sc.size), jac_l[:, None]]), w[None, :]])
            try:
                dz = np.linalg.solve(big, -np.append(r, (zc - z_pred) @ w))
            except np.linalg.LinAlgError:
                return None
            zc = zc + dz
            if np.linalg.norm(dz * self.scale) < self.tol * 10:
                try:
                    ok = np.linalg.norm(self.fmap.residual(zc[:-1], zc[-1])) < self.tol * 10
                except FloatingPointError:
                    return None
                return zc if ok else None
        return None


def _fold_test(p: BranchPoint) -> float:
    return float(p.tangent[-1])


def _pd_test(p: BranchPoint) -> float:
    return float(np.linalg.det(p.jacobian + np.eye(p.jacobian.shape[0])))


def _torus_test(p: BranchPoint) -> float | None:
    pairs = [m for m in p.multipliers if m.imag > 1e-9]
    return float(np.prod([abs(m) ** 2 - 1.0 for m in pairs])) if pairs else None


TESTS = {"fold": _fold_test, "period_doubling": _pd_test, "torus": _torus_test}


def _locate(tracer: _Tracer, a: BranchPoint, b: BranchPoint, kind: str, tol: float = 1e-11) -> Bifurcation:
    """The zero of ``kind``'s test function between consecutive points ``a`` and ``b``: secant
    (Illinois) iteration on the arclength from ``a``, each trial corrected onto the branch."""
    test = TESTS[kind]
    za = np.append(a.s, a.lam)
    length = float(np.linalg.norm((np.append(b.s, b.lam) - za) * tracer.scale))
    lo, hi, f_lo, f_hi = 0.0, length, test(a), test(b)
    best, f_best = (b, f_hi) if abs(f_hi) < abs(f_lo) else (a, f_lo)
    side = 0
    for _ in range(60):
        sigma = hi - f_hi * (hi - lo) / (f_hi - f_lo) if f_hi != f_lo else 0.5 * (lo + hi)
        if not lo < sigma < hi:
            sigma = 0.5 * (lo + hi)
        z = tracer.corrected(za, a.tangent, sigma)
        if z is None:
            break
        p = tracer.point(z, a.tangent)
        f = test(p)
        if f is None:
            break
        if abs(f) < abs(f_best):
            best, f_best = p, f
        if f * f_lo > 0:
            lo, f_lo = sigma, f
            f_hi = f_hi / 2 if side == -1 else f_hi
            side = -1
        else:
            hi, f_hi = sigma, f
            f_lo = f_lo / 2 if side == 1 else f_lo
            side = 1
        if hi - lo < tol * max(1.0, length):
            break
    return Bifurcation(kind, best.lam, best.s, best.multipliers, abs(f_best))


def _detect(tracer: _Tracer, a: BranchPoint, b: BranchPoint) -> list[Bifurcation]:
    out = []
    for kind, test in TESTS.items():
        fa, fb = test(a), test(b)
        if fa is not None and fb is not None and fa * fb < 0:
            out.append(_locate(tracer, a, b, kind))
    return out


def continue_branch(
    fmap: MapFunction,
    s0,
    lam0: float,
    lam_end: float,
    *,
    ds: float = 1e-3,
    ds_min: float = 1e-7,
    ds_max: float = 5e-2,
    max_points: int = 2000,
    tol: float = 1e-10,
    lam_scale: float = 1.0,
    stop_on_fold: bool = False,
    locate: bool = True,
) -> Branch:
    """Follow the branch through ``(s0, lam0)`` towards ``lam_end`` (folds are followed through).

    ``lam_scale`` weights the parameter in the arclength (a slope of order 0.01 needs ~100).
    ``locate=False`` reports bifurcations at the nearer branch point instead of refining them.
    """
    branch = Branch(period=fmap.k)
    s, ok = correct(fmap, s0, lam0, tol)
    if not ok:
        branch.status = f"no fixed point near the start at parameter {lam0}"
        return branch
    scale = np.ones(len(s) + 1)
    scale[-1] = lam_scale
    tracer = _Tracer(fmap, scale, tol)
    direction = np.sign(lam_end - lam0) or 1.0
    bp = tracer.point(np.append(s, lam0), None)
    if bp.tangent[-1] * direction < 0:
        bp.tangent = -bp.tangent
    branch.points.append(bp)
    while len(branch.points) < max_points:
        prev = branch.points[-1]
        z = np.append(prev.s, prev.lam)
        zc = tracer.corrected(z, prev.tangent, ds)
        if zc is None:
            ds *= 0.5
            if ds < ds_min:
                branch.status = f"continuation failed near parameter {prev.lam:.8g} (corrector did not converge)"
                return branch
            continue
        try:
            bp_new = tracer.point(zc, prev.tangent)
        except FloatingPointError:
            ds *= 0.5
            continue
        for kind, test in TESTS.items():
            fa, fb = test(prev), test(bp_new)
            if fa is None or fb is None or fa * fb >= 0:
                continue
            if locate:
                bif = _locate(tracer, prev, bp_new, kind)
            else:
                near = prev if abs(fa) < abs(fb) else bp_new
                bif = Bifurcation(kind, near.lam, near.s, near.multipliers, min(abs(fa), abs(fb)))
            branch.bifurcations.append(bif)
            if kind == "fold" and stop_on_fold:
                branch.points.append(bp_new)
                branch.status = f"stopped at a fold near parameter {bif.lam:.10g}"
                return branch
        branch.points.append(bp_new)
        lam_new = bp_new.lam
        if (lam_new - lam_end) * direction >= 0 and bp_new.tangent[-1] * direction > 0:
            branch.status = "reached the end of the parameter range"
            return branch
        if (lam_new - lam0) * direction < 0:
            branch.status = "turned back (fold) and returned to the start of the range"
            return branch
        ds = min(ds * 1.5, ds_max)
    branch.status = "point budget used up"
    return branch


def homotopy(step_at: Callable, s0, *, tol: float = 1e-10, ds: float = 0.05) -> tuple[np.ndarray | None, str, float]:
    """Carry a fixed point of ``step_at(s, 0)`` to one of ``step_at(s, 1)`` along the branch in
    the homotopy parameter ``t`` (the caller maps t to a path in parameter space).

    Returns ``(s, "reached", 1.0)``, or ``(None, reason, t)`` when the branch folds back or ends
    at ``t`` first.
    """
    fmap = MapFunction(step_at)
    branch = continue_branch(fmap, s0, 0.0, 1.0, ds=ds, ds_max=0.2, tol=tol, stop_on_fold=True, locate=True)
    if not branch.complete:
        folds = [b.lam for b in branch.bifurcations if b.kind == "fold"]
        where = folds[-1] if folds else (branch.points[-1].lam if branch.points else 0.0)
        kind = "the branch folds back" if folds else branch.status
        return None, kind, where
    last = branch.points[-1]
    s, ok = correct(fmap, last.s, 1.0, tol)
    return (s, "reached", 1.0) if ok else (None, "Newton failed at the end of the path", 1.0)


def switch_period_doubling(
    step: Callable,
    bif: Bifurcation,
    *,
    amplitude: float = 1e-3,
    dlam: float = 1e-5,
    tol: float = 1e-10,
    k: int = 1,
) -> tuple[np.ndarray, float] | None:
    """A point on the period-2k branch born at a period doubling of the period-k branch: Newton on
    P^2k started off the period-k orbit along the eigenvector of the multiplier -1, on either side
    of the bifurcation."""
    one = MapFunction(step, k=k)
    jac, _ = one.jacobians(bif.s, bif.lam)
    evals, evecs = np.linalg.eig(jac)
    v = np.real(evecs[:, np.argmin(np.abs(evals + 1.0))])
    two = MapFunction(step, k=2 * k)
    for side in (1.0, -1.0):
        lam = bif.lam + side * dlam
        s_one, ok1 = correct(one, bif.s, lam, tol)
        for scale in (1.0, 3.0, 10.0, 30.0):  # the orbit's size is not known in advance
            for sign in (1.0, -1.0):
                # near the bifurcation P^2 - I is nearly singular along v: a loose tolerance would
                # accept points still creeping towards the period-k orbit (also a fixed point of P^2)
                start = (s_one if ok1 else bif.s) + sign * scale * amplitude * v
                s2, ok = correct(two, start, lam, tol * 1e-3, max_iter=60)
                if ok and np.linalg.norm(one(s2, lam)[0] - s2) > 1e-2 * amplitude:
                    return s2, lam
    return None
