"""Numeric experiments on the 2D walkers (Coleman 1998, ch. 5), shared by claims, figures, benchmarks.

A gait is a fixed point of the section map ``(theta_st, theta_st', theta_sw')`` just after
heelstrike. Two independent paths compute it: scipy (DOP853 with variational equations and
saltation, :mod:`pdtk.analysis`) and the generated C simulator (Newton and continuation on
central differences of the map, orbits and basins). Parameter studies follow one gait family by
pseudo-arclength continuation (:mod:`pdtk.numerics.continuation`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from pdtk.analysis import FixedPointReport, refine
from pdtk.derivations import walker_2d as w
from pdtk.derivations.hybrid import Guess, Model
from pdtk.numerics.continuation import (
    Bifurcation,
    Branch,
    BranchPoint,
    MapFunction,
    continue_branch,
    correct,
    simulator_step,
)
from pdtk.numerics.continuation import switch_period_doubling as _switch
from pdtk.numerics.fixedpoints import multipliers as sorted_multipliers
from pdtk.numerics.system import NumericSystem

PI_350 = math.pi / 350
# Figs 5.6-5.10 and Table 5.1 (captions): the base of the parameter studies
BASE = {"slope": PI_350, "inertia": 0.0827, "x": -0.001, "z": 0.878}
FIG_5_5 = w.FIG_5_5
FIG_5_11 = w.FIG_5_11
SEED_GAIT = w.GAIT_FIG_5_5  # Fig. 5.5 (theta_st, theta_st', theta_sw'), a Newton start
MODELS: dict[str, Model] = {"walker_2d": w.MODEL, "simplest_walker": w.SIMPLEST_WALKER}
MAP_TOL = {"rtol": 1e-12, "atol": 1e-14}  # continuation differences the map with steps of 1e-6


def vector(model: str, params: dict) -> np.ndarray:
    """The parameter vector of ``model`` (validated)."""
    return np.asarray(MODELS[model].params.resolve(params).vector, dtype=float)


@functools.cache
def c_sim(model: str):
    from pdtk.codegen import fastest

    return fastest(MODELS[model])


@functools.cache
def scipy_system(model: str) -> NumericSystem:
    return NumericSystem.of(MODELS[model])


# -- gaits -----------------------------------------------------------------------------------


@functools.cache
def _gait(model: str, params: tuple, s0: tuple) -> FixedPointReport:
    report = refine(scipy_system(model), vector(model, dict(params)), Guess("gait", s0))
    if not report.found:
        raise FloatingPointError(f"{model} at {dict(params)}: {report.message}")
    return report


def gait(model: str, params: dict, s0) -> FixedPointReport:
    """The gait near ``s0`` by the scipy path (Newton; multipliers from variational equations)."""
    return _gait(model, tuple(sorted(params.items())), tuple(float(v) for v in s0))


@dataclass(frozen=True)
class CGait:
    section: np.ndarray
    period: float
    multipliers: np.ndarray

    @property
    def spectral_radius(self) -> float:
        return float(np.max(np.abs(self.multipliers)))


@functools.cache
def _gait_c(model: str, params: tuple, s0: tuple) -> CGait:
    p = vector(model, dict(params))
    fmap = MapFunction(simulator_step(c_sim(model), lambda _: p, **MAP_TOL))
    s, ok = correct(fmap, np.asarray(s0), 0.0, tol=1e-12)
    if not ok:
        raise FloatingPointError(f"{model} at {dict(params)}: Newton on the C map did not converge from {s0}")
    jac, _ = fmap.jacobians(s, 0.0)
    return CGait(s, fmap(s, 0.0)[1], sorted_multipliers(jac))


def gait_c(model: str, params: dict, s0) -> CGait:
    """The gait near ``s0`` by the generated C simulator (Newton, central differences)."""
    return _gait_c(model, tuple(sorted(params.items())), tuple(float(v) for v in s0))


# -- continuation ----------------------------------------------------------------------------


def stepper(model: str, param: str, fixed: dict):
    """``step(s, value)`` of the C section map with ``param`` = value, the others from ``fixed``."""
    names = MODELS[model].params.names
    base = vector(model, fixed)
    k = names.index(param)

    def params_at(value):
        p = base.copy()
        p[k] = value
        return p

    return simulator_step(c_sim(model), params_at, **MAP_TOL)


def branch(
    model: str, param: str, fixed: dict, s0, lo: float, hi: float, *, scale: float | None = None, **kw
) -> Branch:
    """The gait family through the gait near ``s0`` at ``fixed``, continued in ``param`` towards
    ``lo`` and towards ``hi`` from ``fixed[param]``; points in arclength order from the ``lo`` end
    (past a fold the parameter turns back, so they are not sorted by the parameter).

    ``scale`` weights the parameter in the arclength (default: 0.3 / the range width).
    """
    start = fixed[param]
    fmap = MapFunction(stepper(model, param, fixed))
    scale = 0.3 / (hi - lo) if scale is None else scale
    ds_max = kw.pop("ds_max", 0.01)
    down, up = (
        continue_branch(fmap, s0, start, end, lam_scale=scale, ds=2e-3, ds_max=ds_max, **kw)
        if end != start
        else Branch()
        for end in (lo, hi)
    )
    return Branch(
        points=down.points[::-1] + up.points[1 if down.points else 0 :],
        bifurcations=down.bifurcations[::-1] + up.bifurcations,
        status=f"towards {lo:g}: {down.status or 'start'}; towards {hi:g}: {up.status or 'start'}",
    )


def sweep(model: str, param: str, fixed: dict, s0, values) -> list[BranchPoint]:
    """Gaits at each of ``values`` of ``param`` in turn (natural continuation: Newton from the
    secant extrapolation of the previous two), with multipliers; stops where Newton fails."""
    fmap = MapFunction(stepper(model, param, fixed))
    out: list[BranchPoint] = []
    guess = np.asarray(s0, dtype=float)
    for v in values:
        if len(out) >= 2:
            a, b = out[-2], out[-1]
            guess = b.s + (b.s - a.s) * (v - b.lam) / (b.lam - a.lam)
        s, ok = correct(fmap, guess, v, tol=1e-11)
        if not ok:
            break
        jac, _ = fmap.jacobians(s, v)
        out.append(BranchPoint(float(v), s, fmap(s, v)[1], sorted_multipliers(jac), jac))
        guess = s
    return out


def parameter_study(param: str, lo: float, hi: float, base: dict | None = None) -> Branch:
    """Figs 5.6-5.10: the Fig.-5.5-like gait family against one parameter about ``BASE``."""
    base = dict(BASE if base is None else base)
    start = gait_c("walker_2d", base, SEED_GAIT).section
    return branch("walker_2d", param, base, start, lo, hi)


def fold_in_x(base: dict | None = None) -> Bifurcation:
    """Fig. 5.9: the largest centre-of-mass offset x with a gait (a fold of the family)."""
    base = dict(BASE if base is None else base)
    start = gait_c("walker_2d", base, SEED_GAIT).section
    fmap = MapFunction(stepper("walker_2d", "x", base))
    br = continue_branch(fmap, start, base["x"], 0.01, ds=1e-3, lam_scale=300.0, ds_max=0.02, stop_on_fold=True)
    folds = [b for b in br.bifurcations if b.kind == "fold"]
    if not folds:
        raise FloatingPointError(f"no fold in x found: {br.status}")
    return folds[0]


# -- the simplest walker: both gaits, period doubling, the walking attractor -----------------

SIMPLEST_START = 0.002  # series starts are accurate here


def simplest_start(name: str, slope: float = SIMPLEST_START) -> np.ndarray:
    """The gait ``name`` ("long" or "short") of the simplest walker at a small slope, from the
    leading-order series refined by Newton on the C map."""
    from pdtk.derivations.walker_asymptotics import GUESS_ORDER, expansion

    guess = expansion(GUESS_ORDER, 0)[name].section(slope)
    return gait_c("simplest_walker", {"slope": slope}, guess).section


@functools.cache
def simplest_branch(name: str, slope_end: float = 0.03, slope_start: float = SIMPLEST_START) -> Branch:
    """The period-one gait ``name`` continued in the slope from ``slope_start`` to ``slope_end``."""
    fmap = MapFunction(stepper("simplest_walker", "slope", {}))
    return continue_branch(
        fmap, simplest_start(name, slope_start), slope_start, slope_end, ds=1e-3, lam_scale=30.0, ds_max=0.01
    )


@functools.cache
def cascade(levels: int = 3, slope_end: float = 0.03) -> tuple[Bifurcation, ...]:
    """The period doublings of the long-period gait: period 1 -> 2, 2 -> 4, ... (``levels`` of
    them), each found on the branch born at the previous one."""
    step = stepper("simplest_walker", "slope", {})
    found = []
    br = simplest_branch("long", slope_end)
    k = 1
    for _ in range(levels):
        pds = [b for b in br.bifurcations if b.kind == "period_doubling" and b.residual < 1e-6]
        if not pds:
            raise FloatingPointError(f"no period doubling on the period-{k} branch ({br.status})")
        found.append(pds[0])
        start = _switch(step, pds[0], k=k)
        if start is None:
            raise FloatingPointError(f"could not start the period-{2 * k} branch at slope {pds[0].lam}")
        k *= 2
        br = continue_branch(
            MapFunction(step, k=k), start[0], start[1], slope_end, ds=1e-4, lam_scale=30.0, ds_max=0.01
        )
    return tuple(found)


def walks(slope: float, s0, strides: int) -> tuple[bool, np.ndarray]:
    """Iterate the C section map ``strides`` times from ``s0``: (did not fall, last section point)."""
    sim = c_sim("simplest_walker")
    s, maps, _, status = sim.orbit(
        np.asarray(s0, dtype=float), np.array([slope]), max_maps=strides, tol=0.0, rtol=1e-10, atol=1e-12
    )
    return status == 0 and maps == strides, s


@functools.cache
def attractor_lost(lo: float = 0.0185, hi: float = 0.0195, step: float = 5e-5, strides: int = 2000) -> tuple:
    """The slope where the simplest walker's walking attractor disappears (it falls from every
    state on the former attractor). The slope rises from ``lo`` in ``step`` increments, each run
    started where the previous one ended; the first falling slope is then bracketed by bisection,
    restarting from the last state on the attractor. Returns (last walking, first falling)."""
    ok, s = walks(lo, _settled(lo), strides)
    if not ok:
        raise FloatingPointError(f"the walker falls already at slope {lo}")
    good = lo
    g = lo
    while g < hi:
        g = round(g + step, 12)
        ok, s_new = walks(g, s, strides)
        if not ok:
            break
        good, s = g, s_new
    else:
        raise FloatingPointError(f"the walker still walks at slope {hi}")
    bad = g
    while bad - good > 1e-7:
        mid = 0.5 * (good + bad)
        ok, s_new = walks(mid, s, strides)
        if ok:
            good, s = mid, s_new
        else:
            bad = mid
    return good, bad


RAMP_FROM = 0.014  # below the first period doubling: the attractor is the long-period gait


def _settled(slope: float) -> np.ndarray:
    """A point on the attractor at ``slope``: the long-period gait below RAMP_FROM; above it,
    walked up from there in slope increments of 2.5e-5 (100 strides each)."""
    s = long_gait(min(slope, RAMP_FROM))
    for g in np.arange(RAMP_FROM, slope, 2.5e-5):
        ok, s = walks(float(g), s, 100)
        if not ok:
            raise FloatingPointError(f"the walker fell at slope {g} while walking up to {slope}")
    return s


def bifurcation_diagram(slopes, transient: int = 300, keep: int = 64) -> np.ndarray:
    """theta_st just after heelstrike on the attractor: ``keep`` iterates after ``transient`` ones,
    for every slope (all slopes iterated together by the numpy batch simulator, each started next
    to the period-one long gait, which is on or near the attractor). Fallen walkers give NaN."""
    from pdtk.generated.simplest_walker import simplest_walker_np as gen

    slopes = np.asarray(slopes, dtype=float)
    branch = simplest_branch("long")
    lam = branch.lams()
    s = np.array([np.interp(slopes, lam, [p.s[i] for p in branch.points]) for i in range(3)]).T * (1 + 1e-6)
    p = slopes[:, None]
    out = np.full((slopes.size, keep), np.nan)
    alive = np.ones(slopes.size, dtype=bool)
    for i in range(transient + keep):
        idx = np.flatnonzero(alive)
        s_new, _, _, status = gen.section_map(s[idx], p[idx], rtol=1e-9, atol=1e-11)
        fell = status != 0
        s[idx[~fell]] = s_new[~fell]
        alive[idx[fell]] = False
        if i >= transient:
            out[alive, i - transient] = s[alive, 0]
    return out


# -- basin of attraction of the simplest walker ----------------------------------------------

FALLS, WALKS, UNDECIDED = 0, 1, 2


def heelstrike_state(theta, rate) -> np.ndarray:
    """Section points just after heelstrike from the stance angle and rate (theta_sw' from the
    simplest walker's heelstrike, eq. 5.27: theta_sw'+ = (cos 2 theta - 1) theta_st'+)."""
    theta, rate = np.broadcast_arrays(np.asarray(theta, float), np.asarray(rate, float))
    return np.stack([theta, rate, (np.cos(2 * theta) - 1) * rate], axis=-1)


def basin_chunk(backend: str, slope: float, thetas, rates, strides: int = 30, tol: float = 1e-6) -> np.ndarray:
    """Outcome of every (theta, rate) of a grid after up to ``strides`` steps: WALKS (settled on
    the gait), FALLS, or UNDECIDED (still walking, not settled)."""
    tt, rr = np.meshgrid(np.asarray(thetas, float), np.asarray(rates, float), indexing="ij")
    s0 = heelstrike_state(tt.ravel(), rr.ravel())
    p = np.array([slope])
    target = long_gait(slope)
    opts = {"max_maps": strides, "tol": tol, "settle": 2, "rtol": 1e-8, "atol": 1e-10}
    if backend == "c":
        sim = c_sim("simplest_walker")
        results = [sim.orbit(s, p, **opts) for s in s0]
        last = np.array([r[0] for r in results])
        converged = np.array([r[2] for r in results])
        status = np.array([r[3] for r in results])
    else:
        from pdtk.generated.simplest_walker import simplest_walker_np as gen

        last, _, converged, status = gen.orbit(s0, np.broadcast_to(p, (len(s0), 1)), **opts)
    near = np.max(np.abs(last - target), axis=-1) < 1e-3
    code = np.full(len(s0), UNDECIDED, dtype=np.int8)
    code[status != 0] = FALLS
    code[(status == 0) & converged & near] = WALKS
    return code.reshape(tt.shape)


@functools.cache
def long_gait(slope: float) -> np.ndarray:
    """The long-period gait of the simplest walker at any slope on its branch (C path)."""
    if slope <= SIMPLEST_START:
        return simplest_start("long", slope)
    nearest = min(simplest_branch("long").points, key=lambda q: abs(q.lam - slope))
    return gait_c("simplest_walker", {"slope": slope}, nearest.s).section


def basin_grid(
    slope: float,
    thetas,
    rates,
    *,
    backend: str = "c",
    chunks: int = 16,
    workers: int | None = None,
    store=None,
    progress=None,
) -> np.ndarray:
    """The basin on the grid thetas x rates, split by rows over the sweep executor."""
    from pdtk.numerics.executor import run_tasks

    thetas = np.asarray(thetas, dtype=float)
    pieces = np.array_split(np.arange(thetas.size), min(chunks, thetas.size))
    tasks = [
        ((backend, slope, int(ix[0]), int(ix[-1]), len(rates)), (backend, slope, thetas[ix], np.asarray(rates)))
        for ix in pieces
        if ix.size
    ]
    results = run_tasks(basin_chunk, tasks, store=store, workers=workers, progress=progress)
    return np.concatenate([results[key] for key, _ in tasks], axis=0)
