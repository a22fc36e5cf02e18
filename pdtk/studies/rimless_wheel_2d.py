"""Numeric experiments on the 2D rimless wheel, independent of its closed forms.

Everything here integrates the equations of motion: with scipy (:mod:`pdtk.numerics.hybrid`) where
Jacobians and digits matter, and with the generated C library (or numpy module when no compiler
is available) where many map evaluations are needed. Claims and figures compare these numbers
with the closed forms of :mod:`pdtk.derivations.rimless_wheel_2d`.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from pdtk.analysis import refine
from pdtk.derivations import rimless_wheel_2d as rw
from pdtk.derivations.hybrid import Guess
from pdtk.numerics import hybrid
from pdtk.numerics.maps import bisect_boundary, compose, iterate, solve_scalar
from pdtk.numerics.system import NumericSystem

DOWNHILL, UPHILL = 0, 1  # guard indices of the model


def params(n: int = 6, slope: float = math.pi / 15, inertia: float = 0.5):
    return rw.PARAMS.resolve({"n": n, "slope": slope, "inertia": inertia})


class Wheel:
    """Numeric experiments on one hybrid system (the wheel, or its linearization), by simulation.

    ``scipy`` integrates with scipy (fixed points, Jacobians, energies); ``fast`` is the generated
    simulator (C if a compiler is available, else numpy) for bisections and long orbits.
    """

    def __init__(self, build):
        self._build = build

    @functools.cached_property
    def system(self):
        return self._build()

    @functools.cached_property
    def scipy(self) -> NumericSystem:
        from pdtk.codegen import compile as compile_model

        return NumericSystem(compile_model(self.system, "numpy"))

    @functools.cached_property
    def fast(self):
        from pdtk.codegen import fastest

        return fastest(self.system)

    def step(self, prm, z: float) -> float:
        """One collision of the generated simulator in the section chart z; raises if undefined."""
        out, _, _, status = self.fast.section_map(np.array([z]), _vec(prm), rtol=1e-12, atol=1e-14)
        if status != 0:
            raise FloatingPointError(f"section map undefined at z = {z} (status {status})")
        return float(np.asarray(out).ravel()[0])

    def first_guard(self, prm, z: float) -> int:
        """Which guard ends the flight from the section point z: 0 downhill (passes), 1 uphill;
        -1 if none within the time budget (the wheel came to the vertical)."""
        x = self.scipy.from_section(np.array([z]), _vec(prm))
        _, _, guard, status = self.fast.flow(x, _vec(prm), rtol=1e-12, atol=1e-14)
        return int(guard) if status == 0 else -1

    def separatrix_speed(self, prm, downhill: bool = True) -> float:
        """Post-collision speed that just reaches the vertical (bisection on the outcome), signed."""
        if downhill:
            return bisect_boundary(lambda w: self.first_guard(prm, w * w) == DOWNHILL, 0.0, 10.0, tol=1e-15)
        # z = -0.0 would be charted at the downhill end, so the bracket starts just below zero
        return -bisect_boundary(lambda w: self.first_guard(prm, -w * w) == UPHILL, 1e-12, 10.0, tol=1e-15)

    def fixed_point(self, prm, z0: float, label: str = "limit_cycle", jacobian: str = "variational"):
        """Newton on the scipy section map from z0; returns the FixedPointReport."""
        return refine(self.scipy, _vec(prm), Guess(label, (z0,), jacobian=jacobian))

    def alpha_c(self, n: int, inertia: float) -> float:
        """Critical slope from simulation: where a start just above the downhill separatrix stops
        gaining speed, P(dn z+) = dn z (the limit-cycle fixed point meets dn z)."""

        def gain(a: float) -> float:
            prm = params(n, a, inertia)
            zs = self.separatrix_speed(prm) ** 2 * (1 + 1e-9) + 1e-300
            return self.step(prm, zs) - zs

        # Near pi/n the separatrix energy is below what the integration resolves; stay 1e-3 away.
        hi = math.pi / n * (1 - 1e-3)
        lo = hi * 1e-6
        if gain(hi) <= 0:
            raise FloatingPointError(f"alpha_c is within 1e-3 of pi/n (n = {n}, 2J = {inertia}); not resolved")
        return brentq(gain, lo, hi, xtol=1e-15, rtol=4e-15, maxiter=200)

    def period(self, prm, z: float) -> float:
        """Time of flight from the section point z (scipy)."""
        r = hybrid.section_map(self.scipy, [z], _vec(prm))
        if not r.success:
            raise FloatingPointError(r.message)
        return float(r.t)


WHEEL = Wheel(rw.MODEL.derive)
LINEAR = Wheel(rw.linearized)


def scipy_system() -> NumericSystem:
    return WHEEL.scipy


def fast():
    return WHEEL.fast


def _vec(prm) -> np.ndarray:
    return np.asarray(prm.vector, dtype=float)


step, first_guard, separatrix_speed, fixed_point, alpha_c = (
    WHEEL.step,
    WHEEL.first_guard,
    WHEEL.separatrix_speed,
    WHEEL.fixed_point,
    WHEEL.alpha_c,
)


def classify(prm, z0: float, max_iter: int = 200_000) -> tuple[str, float]:
    """Iterate the generated map from z0 until it settles: ("stop" | "limit_cycle", limit)."""
    orbit = iterate(lambda z: step(prm, z), z0, max_iter=max_iter, tol=1e-12, keep=4)
    if not orbit.converged:
        return "undecided", orbit.last
    return ("stop" if abs(orbit.limit) < 1e-9 else "limit_cycle"), orbit.limit


def preimage(prm, target: float, m: int, guess: float) -> float:
    """z with P^m(z) = target, by secant iteration on the simulated map."""
    f = compose(lambda z: step(prm, z), m)
    return solve_scalar(lambda z: f(z) - target, guess, guess * (1 + 1e-3))


def collision_energy(prm, z: float) -> tuple[float, float, float]:
    """Simulate one flight and collision from z >= 0.

    Returns (kinetic energy lost at the collision, potential energy released during the flight,
    post-collision z). The pseudo-potential is measured from the stance foot, so it jumps at a
    collision; the kinetic energy does not depend on the labelling.
    """
    s, p = scipy_system(), _vec(prm)
    x0 = s.from_section(np.array([z]), p)
    fr = hybrid.flow_to_event(s, x0, p)
    if not fr.success:
        raise FloatingPointError(fr.message)
    x_plus = s.guards[fr.guard].reset(fr.x_minus, p)
    return (
        s.kinetic(fr.x_minus, p) - s.kinetic(x_plus, p),
        s.potential(x0, p) - s.potential(fr.x_minus, p),
        float(s.to_section(x_plus, p)[0]),
    )


def energy_loss_per_revolution(prm, z0: float) -> float:
    """xi of eq. 2.54: kinetic energy lost over n collisions from z0, per unit perimeter.

    Flights come from the generated simulator (n can be large); energies from the model's energy
    kernel.
    """
    sim, kern, p = fast(), scipy_system(), _vec(prm)
    nv = int(prm["n"])
    lost, z = 0.0, z0
    for _ in range(nv):
        x = kern.from_section(np.array([z]), p)
        xm, _, guard, status = sim.flow(x, p, rtol=1e-12, atol=1e-14)
        if status != 0:
            raise FloatingPointError(f"flight from z = {z} failed (status {status})")
        xp = kern.guards[guard].reset(xm, p)
        lost += kern.kinetic(xm, p) - kern.kinetic(xp, p)
        z = float(kern.to_section(xp, p)[0])
    return lost / (2 * nv * math.sin(math.pi / nv))


def limit_cycle_kinematics(prm, z_star: float) -> dict:
    """Period, average speed, net average acceleration and mean |theta''| of the simulated cycle.

    The mean |theta''| needs the turning point of theta' (where theta'' = 0), located as an event.
    """
    s, p = scipy_system(), _vec(prm)
    x0 = s.from_section(np.array([z_star]), p)
    fr = hybrid.flow_to_event(s, x0, p)

    def accel(t, y):
        return s.rhs(y, p)[1]

    sol = solve_ivp(lambda t, y: s.rhs(y, p), (0.0, fr.t), x0, method="DOP853", rtol=1e-13, atol=1e-14, events=accel)
    rates = [x0[1], *[y[1] for y in sol.y_events[0]], fr.x_minus[1]]
    variation = float(np.sum(np.abs(np.diff(rates))))
    return {
        "period": fr.t,
        "v_avg": 2 * math.pi / prm["n"] / fr.t,
        "vdot_avg": (fr.x_minus[1] - x0[1]) / fr.t,
        "mean_abs_accel": variation / fr.t,
    }


def dz_dtau(prm, z: float, frac: float = 0.3) -> tuple[float, float, float]:
    """dz/dtau of z = theta'^2 along a simulated flight from z, by central differences in time.

    Returns (dz/dtau, theta, theta') at the time ``frac`` of the flight.
    """
    s, p = scipy_system(), _vec(prm)
    x0 = s.from_section(np.array([z]), p)
    fr = hybrid.flow_to_event(s, x0, p)
    tm, h = frac * fr.t, 1e-4
    sol = solve_ivp(
        lambda t, y: s.rhs(y, p), (0.0, tm + h), x0, method="DOP853", rtol=1e-13, atol=1e-14, dense_output=True
    )
    xa, xb, xc = sol.sol(tm - h), sol.sol(tm + h), sol.sol(tm)
    return (xb[1] ** 2 - xa[1] ** 2) / (2 * h), float(xc[0]), float(xc[1])


# ---- basins of attraction (Fig. 2.17), by iterating the generated numpy map -------------------
STOP, LIMIT_CYCLE, UNDECIDED = 0, 1, -1


def basin_chunk(
    n: int, inertia: float, alphas, zs, *, tol: float = 1e-5, rtol: float = 1e-6, max_iter: int = 400
) -> np.ndarray:
    """Final state of every (alpha, z0) of a grid: iterate the generated numpy section map until
    successive iterates agree to ``tol``; 0 = stop, 1 = limit cycle, -1 = undecided (map undefined
    on the way, or no convergence within ``max_iter``). No closed form is used."""
    from pdtk.generated.rimless_wheel_2d import rimless_wheel_2d_np as gen

    alphas, zs = np.asarray(alphas, dtype=float), np.asarray(zs, dtype=float)
    aa, zz = np.meshgrid(alphas, zs, indexing="ij")
    p = gen.params_array(n=float(n), slope=aa.ravel(), inertia=float(inertia))
    s, _, converged, status = gen.orbit(zz.ravel()[:, None], p, max_maps=max_iter, tol=tol, rtol=rtol, atol=rtol * 1e-3)
    code = np.where(np.abs(s[:, 0]) <= 10 * tol, STOP, LIMIT_CYCLE).astype(np.int8)
    code[~converged | (status != 0)] = UNDECIDED
    return code.reshape(aa.shape)


def basin_grid(
    n: int,
    inertia: float,
    alphas,
    zs,
    *,
    chunks: int = 16,
    workers: int | None = None,
    store=None,
    scheduler: str | None = None,
    progress=None,
    **kw,
) -> np.ndarray:
    """Fig. 2.17 basin codes on the grid alphas x zs, split over the sweep executor by alpha rows."""
    from pdtk.numerics.executor import run_tasks

    alphas = np.asarray(alphas, dtype=float)
    pieces = np.array_split(np.arange(alphas.size), min(chunks, alphas.size))
    tasks = [((n, inertia, int(ix[0]), int(ix[-1]), len(zs)), (n, inertia, alphas[ix], zs)) for ix in pieces if ix.size]
    results = run_tasks(_basin_task, tasks, store=store, workers=workers, scheduler=scheduler, progress=progress)
    return np.concatenate([results[key] for key, _ in tasks], axis=0)


def _basin_task(n, inertia, alphas, zs):
    return basin_chunk(n, inertia, alphas, zs)
