"""Pseudo-arclength continuation of fixed points of a return map in one parameter.

The unknowns are ``(s, lam)``: section coordinates and the parameter. Each step predicts along the
tangent of ``G(s, lam) = P^k(s; lam) - s = 0`` and corrects with Newton on ``G`` plus the arclength
condition, so folds are passed. Along the branch the multipliers are monitored:

* a **fold** is where the tangent's parameter component changes sign (a multiplier crosses +1);
* a **period doubling** is where a real multiplier crosses -1 (the period-2k orbit is born there and
  :func:`switch_period_doubling` starts it);
* a **torus** (Neimark-Sacker) point is where a complex pair crosses the unit circle.

Jacobians are central differences of the map (the map is any callable; pdtk passes the generated C
simulator, whose errors are far below the difference step), so a 100-point continuation of a walker
takes well under a second of map evaluations.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from pdtk.numerics.fixedpoints import multipliers as sorted_multipliers


@dataclass
class BranchPoint:
    lam: float
    s: np.ndarray
    period: float
    multipliers: np.ndarray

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


@dataclass
class Branch:
    points: list[BranchPoint] = field(default_factory=list)
    bifurcations: list[Bifurcation] = field(default_factory=list)
    status: str = ""
    period: int = 1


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
    return s, bool(np.linalg.norm(fmap.residual(s, lam)) < tol)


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
) -> Branch:
    """Follow the branch through ``(s0, lam0)`` towards ``lam_end`` (folds are followed through).

    ``lam_scale`` weights the parameter in the arclength (a slope of order 0.01 needs ~100).
    """
    branch = Branch(period=fmap.k)
    s, ok = correct(fmap, s0, lam0, tol)
    if not ok:
        branch.status = f"no fixed point near the start at parameter {lam0}"
        return branch
    scale = np.ones(len(s) + 1)
    scale[-1] = lam_scale

    def point(s_, lam_):
        jac, dlam = fmap.jacobians(s_, lam_)
        _, period = fmap(s_, lam_)
        return BranchPoint(lam_, s_.copy(), period, sorted_multipliers(jac)), jac, dlam

    bp, jac, dlam = point(s, lam0)
    branch.points.append(bp)
    direction = np.sign(lam_end - lam0) or 1.0
    t = _tangent(jac, dlam, None)
    t /= np.linalg.norm(t * scale)  # unit length in the weighted arclength
    if t[-1] * direction < 0:
        t = -t
    z = np.append(s, lam0)
    while len(branch.points) < max_points:
        z_pred = z + ds * t
        zc = z_pred.copy()
        converged = False
        for _ in range(12):
            sc, lc = zc[:-1], zc[-1]
            try:
                r = fmap.residual(sc, lc)
                jac_s, jac_l = fmap.jacobians(sc, lc)
            except FloatingPointError:
                break
            arc = ((zc - z_pred) * scale**2) @ t
            big = np.vstack([np.hstack([jac_s - np.eye(sc.size), jac_l[:, None]]), (t * scale**2)[None, :]])
            try:
                dz = np.linalg.solve(big, -np.append(r, arc))
            except np.linalg.LinAlgError:
                break
            zc = zc + dz
            if np.linalg.norm(dz * scale) < tol * 10:
                converged = np.linalg.norm(fmap.residual(zc[:-1], zc[-1])) < tol * 10
                break
        if not converged:
            ds *= 0.5
            if ds < ds_min:
                branch.status = f"continuation failed near parameter {z[-1]:.8g} (corrector did not converge)"
                return branch
            continue
        s_new, lam_new = zc[:-1], zc[-1]
        bp_new, jac, dlam = point(s_new, lam_new)
        t_new = _tangent(jac, dlam, None)
        t_new = t_new / np.linalg.norm(t_new * scale)
        if t_new @ (t * scale**2) < 0:
            t_new = -t_new
        prev = branch.points[-1]
        for bif in _detect(prev, bp_new, t, t_new):
            branch.bifurcations.append(bif)
            if bif.kind == "fold" and stop_on_fold:
                branch.points.append(bp_new)
                branch.status = f"stopped at a fold near parameter {bif.lam:.8g}"
                return branch
        branch.points.append(bp_new)
        z, t = zc, t_new
        if (lam_new - lam_end) * direction >= 0 and t[-1] * direction > 0:
            branch.status = "reached the end of the parameter range"
            return branch
        if (lam_new - lam0) * direction < 0:
            branch.status = "turned back (fold) and returned to the start of the range"
            return branch
        ds = min(ds * 1.5, ds_max)
    branch.status = "point budget used up"
    return branch


def _detect(a: BranchPoint, b: BranchPoint, ta, tb) -> list[Bifurcation]:
    """Bifurcations between consecutive branch points (located by linear interpolation)."""
    out = []

    def interp(fa, fb):
        w = fa / (fa - fb)
        return a.lam + w * (b.lam - a.lam), a.s + w * (b.s - a.s), w

    if ta[-1] * tb[-1] < 0:
        lam, s, _ = interp(ta[-1], tb[-1])
        out.append(Bifurcation("fold", lam, s, b.multipliers))

    def pd_test(p):
        real = [m.real for m in p.multipliers if abs(m.imag) < 1e-9]
        return np.prod([m + 1.0 for m in real]) if real else 1.0

    fa, fb = pd_test(a), pd_test(b)
    if fa * fb < 0:
        lam, s, _ = interp(fa, fb)
        out.append(Bifurcation("period_doubling", lam, s, b.multipliers))

    def ns_test(p):
        cplx = [m for m in p.multipliers if m.imag > 1e-9]
        return np.prod([abs(m) ** 2 - 1.0 for m in cplx]) if cplx else None

    na, nb = ns_test(a), ns_test(b)
    if na is not None and nb is not None and na * nb < 0:
        lam, s, _ = interp(na, nb)
        out.append(Bifurcation("torus", lam, s, b.multipliers))
    return out


def switch_period_doubling(
    step: Callable,
    bif: Bifurcation,
    jac_at: Callable,
    *,
    amplitude: float = 1e-3,
    dlam: float = 1e-5,
    tol: float = 1e-10,
) -> tuple[np.ndarray, float] | None:
    """A point on the period-2 branch born at a period doubling: Newton on P^2 started off the
    period-1 orbit along the eigenvector of the multiplier -1, on either side of the bifurcation."""
    jac = jac_at(bif.s, bif.lam)
    evals, evecs = np.linalg.eig(jac)
    v = np.real(evecs[:, np.argmin(np.abs(evals + 1.0))])
    two = MapFunction(step, k=2)
    one = MapFunction(step, k=1)
    for side in (1.0, -1.0):
        lam = bif.lam + side * dlam
        s_one, ok1 = correct(one, bif.s, lam, tol)
        for sign in (1.0, -1.0):
            s2, ok = correct(two, (s_one if ok1 else bif.s) + sign * amplitude * v, lam, tol)
            if ok and (not ok1 or np.linalg.norm(s2 - s_one) > 10 * amplitude * 1e-2):
                return s2, lam
    return None
