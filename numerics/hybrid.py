"""Hybrid integration with scipy: flow to an event, apply resets, return maps and their Jacobians.

This is pdtk's *independent* numeric path: scipy's ``solve_ivp`` (DOP853 by default) with its own
event location, driven only by the model's expression kernels (see :mod:`pdtk.numerics.system`).
Guards follow scipy's convention (``direction`` +1: from negative to positive). Jacobians of the
return map come from the variational equations with the saltation correction at the event,

    DP = DR(x-) [I - f(x-) grad(g)^T / (grad(g) . f(x-))] Phi(t*),

or from central finite differences; both are offered so each checks the other.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from pdtk.numerics.system import NumericSystem

DEFAULT_RTOL = 1e-12
DEFAULT_ATOL = 1e-13


@dataclass
class FlowResult:
    """Outcome of integrating to the first terminal event (no reset applied).

    ``status`` is ``"ok"``, ``"no_event"`` (nothing fired before ``t_max``) or ``"failed"``.
    """

    status: str
    message: str
    t: float
    guard: int
    x_minus: np.ndarray
    phi: np.ndarray | None = None
    t_samples: np.ndarray | None = None
    x_samples: np.ndarray | None = None
    events: list = field(default_factory=list)

    @property
    def success(self) -> bool:
        return self.status == "ok"


@dataclass
class MapResult:
    """One step of a return map: next state, time of flight, guard that fired, status."""

    status: str
    message: str
    x: np.ndarray
    t: float
    guard: int

    @property
    def success(self) -> bool:
        return self.status == "ok"


def _events(system: NumericSystem, p, nx: int, skip: set[int], x0):
    """scipy event functions; a guard within rounding of zero at the segment start is shifted to
    exactly zero there, so a reset landing 1e-16 on the far side does not hide the next crossing."""
    out = []
    tiny = 64 * np.finfo(float).eps * max(1.0, float(np.max(np.abs(x0))))
    for g in system.guards:
        if g.index in skip:
            continue
        g_start = float(g.value(x0, p))
        offset = g_start if abs(g_start) <= tiny else 0.0

        def ev(t, y, g=g, offset=offset):  # bind now (late-binding closures)
            return float(g.value(y[:nx], p)) - offset

        ev.terminal = True
        ev.direction = g.direction
        ev.guard = g.index
        out.append(ev)
    return out


def flow_to_event(
    system: NumericSystem,
    x0,
    p,
    *,
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
    t_max: float = 1000.0,
    variational: bool = False,
    method: str = "DOP853",
    dense: bool = False,
    max_events: int = 10_000,
) -> FlowResult:
    """Integrate from ``x0`` until a terminal guard fires; non-terminal guards reset and continue.

    With ``variational=True`` the state-transition matrix is integrated alongside; for a
    non-terminal event on the way it is propagated through that event's saltation matrix.
    """
    nx = system.nx
    p = np.asarray(p, dtype=float)
    x = np.asarray(x0, dtype=float).copy()
    t0 = 0.0
    phi = np.eye(nx) if variational else None
    ts, xs, log = [], [], []

    def fun(t, y):
        dx = system.rhs(y[:nx], p)
        if not variational:
            return dx
        ph = y[nx:].reshape(nx, nx)
        return np.concatenate([dx, (system.jacobian(y[:nx], p) @ ph).ravel()])

    skip: set[int] = set()  # a guard whose root was not armed, disabled for a short segment past it
    t_end = t_max
    first_step = None
    for _ in range(max_events):
        y0 = x if not variational else np.concatenate([x, phi.ravel()])
        events = _events(system, p, nx, skip, x)
        sol = solve_ivp(
            fun,
            (t0, t_end),
            y0,
            method=method,
            rtol=rtol,
            atol=atol,
            events=events,
            dense_output=False,
            first_step=first_step,
        )
        if dense:
            ts.append(sol.t)
            xs.append(sol.y[:nx].T)
        if sol.status == -1:
            return FlowResult(
                "failed", sol.message, float(sol.t[-1]), -1, sol.y[:nx, -1], None, *_samples(ts, xs, dense), events=log
            )
        fired = [(te[0], ev.guard, ye[0]) for te, ev, ye in zip(sol.t_events, events, sol.y_events) if len(te)]
        if not fired and t_end < t_max:
            # past the unarmed root: re-enable every guard and go on
            x, t0, skip, t_end = sol.y[:nx, -1], float(sol.t[-1]), set(), t_max
            if variational:
                phi = sol.y[nx:, -1].reshape(nx, nx)
            continue
        if not fired:
            return FlowResult(
                "no_event",
                f"no event before t_max = {t_max}",
                float(sol.t[-1]),
                -1,
                sol.y[:nx, -1],
                None,
                *_samples(ts, xs, dense),
                events=log,
            )
        t_ev, k, y_ev = min(fired, key=lambda f: f[0])
        g = system.guards[k]
        x_minus = y_ev[:nx]
        if t_ev == t0 and skip == set():
            # A root exactly at the start: genuine only if the flow moves into the guard. If it moves
            # away, the step left the guard and came back; retry with a shorter first step.
            if g.direction * float(g.rate(x, p)) < 0.0:
                first_step = (first_step or 1e-3) / 16.0
                if first_step > 1e-14:
                    continue
        first_step = None
        phi_ev = y_ev[nx:].reshape(nx, nx) if variational else None
        if float(g.armed(x_minus, p)) <= 0.0:
            # not armed here (e.g. scuffing, or a walker's guard just after heelstrike): integrate a
            # short segment with this guard disabled so the same root is not found again
            x, t0, skip = x_minus, t_ev, {k}
            t_end = min(t_max, t_ev + 1e-9 * max(1.0, abs(t_ev)))
            if variational:
                phi = phi_ev
            continue
        skip, t_end = set(), t_max
        log.append((t_ev, k, x_minus.copy()))
        if g.terminal:
            return FlowResult("ok", "event", float(t_ev), k, x_minus, phi_ev, *_samples(ts, xs, dense), events=log)
        x_plus = g.reset(x_minus, p)
        if variational:
            phi = reset_jacobian_with_saltation(system, k, x_minus, p) @ phi_ev
        x, t0 = np.asarray(x_plus, dtype=float), t_ev
    return FlowResult("failed", f"more than {max_events} events", t0, -1, x, None, *_samples(ts, xs, dense), events=log)


def _samples(ts, xs, dense):
    if not dense or not ts:
        return None, None
    return np.concatenate(ts), np.concatenate(xs)


def saltation(system: NumericSystem, k: int, x_minus, p) -> np.ndarray:
    """``I - f grad(g)^T / (grad(g) . f)`` at the event state: projects out the event-time variation."""
    f = system.rhs(x_minus, p)
    grad = system.guards[k].grad(x_minus, p)
    denom = float(grad @ f)
    if denom == 0.0:
        raise FloatingPointError(f"guard `{system.guards[k].name}` is grazed (grad(g).f = 0): no saltation")
    return np.eye(system.nx) - np.outer(f, grad) / denom


def reset_jacobian_with_saltation(system: NumericSystem, k: int, x_minus, p) -> np.ndarray:
    return system.guards[k].reset_jacobian(x_minus, p) @ saltation(system, k, x_minus, p)


def return_map(system: NumericSystem, x, p, **kw) -> MapResult:
    """Flow to the first terminal event, then apply its reset."""
    fr = flow_to_event(system, x, p, **kw)
    if not fr.success:
        return MapResult(fr.status, fr.message, fr.x_minus, fr.t, fr.guard)
    if not system.guards[fr.guard].returns:
        g = system.guards[fr.guard]
        return MapResult("no_return", f"event `{g.name}` does not return to the section", fr.x_minus, fr.t, fr.guard)
    x_plus = np.asarray(system.guards[fr.guard].reset(fr.x_minus, p), dtype=float)
    return MapResult("ok", "ok", x_plus, fr.t, fr.guard)


def section_map(system: NumericSystem, s, p, **kw) -> MapResult:
    """The return map in section coordinates."""
    x = system.from_section(np.asarray(s, dtype=float), p)
    r = return_map(system, x, p, **kw)
    if r.success:
        r.x = np.asarray(system.to_section(r.x, p), dtype=float)
    return r


def map_jacobian_variational(system: NumericSystem, x, p, **kw) -> tuple[np.ndarray, MapResult]:
    """Jacobian of the full-state return map at ``x`` from the variational equations."""
    fr = flow_to_event(system, x, p, variational=True, **kw)
    if not fr.success:
        raise FloatingPointError(f"return map failed at x = {x}: {fr.message}")
    jac = reset_jacobian_with_saltation(system, fr.guard, fr.x_minus, p) @ fr.phi
    x_plus = np.asarray(system.guards[fr.guard].reset(fr.x_minus, p), dtype=float)
    return jac, MapResult("ok", "ok", x_plus, fr.t, fr.guard)


def section_jacobian_variational(system: NumericSystem, s, p, **kw) -> tuple[np.ndarray, MapResult]:
    """Jacobian of the section map: D(to_section) . DP . D(from_section)."""
    s = np.asarray(s, dtype=float)
    x = system.from_section(s, p)
    jac, r = map_jacobian_variational(system, x, p, **kw)
    js = system.to_section_jacobian(r.x, p) @ jac @ system.from_section_jacobian(s, p)
    r.x = np.asarray(system.to_section(r.x, p), dtype=float)
    return js, r


def jacobian_fd(fn, s, step: float = 1e-6) -> np.ndarray:
    """Central finite differences of ``fn`` (returning an array) at ``s``; relative step per coordinate."""
    s = np.asarray(s, dtype=float)
    cols = []
    for j in range(s.size):
        h = step * max(1.0, abs(s[j]))
        sp_, sm = s.copy(), s.copy()
        sp_[j] += h
        sm[j] -= h
        cols.append((np.asarray(fn(sp_)) - np.asarray(fn(sm))) / (2 * h))
    return np.column_stack(cols)


def simulate(
    system: NumericSystem,
    x0,
    p,
    *,
    n_events: int,
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
    t_max_per_event: float = 1000.0,
    dense: bool = True,
):
    """Run ``n_events`` terminal events (each followed by its reset); returns samples and events.

    Returns ``(t, x, events, status)`` with ``events`` a list of ``(t, guard, x_minus, x_plus)``
    and the samples concatenated over segments (time keeps running across resets).
    """
    p = np.asarray(p, dtype=float)
    x = np.asarray(x0, dtype=float)
    t_offset = 0.0
    ts, xs, events = [], [], []
    status = "ok"
    for _ in range(n_events):
        fr = flow_to_event(system, x, p, rtol=rtol, atol=atol, t_max=t_max_per_event, dense=dense)
        if dense and fr.t_samples is not None:
            ts.append(fr.t_samples + t_offset)
            xs.append(fr.x_samples)
        if not fr.success:
            status = fr.status
            break
        x_plus = np.asarray(system.guards[fr.guard].reset(fr.x_minus, p), dtype=float)
        events.append((t_offset + fr.t, fr.guard, fr.x_minus, x_plus))
        t_offset += fr.t
        x = x_plus
    t = np.concatenate(ts) if ts else np.zeros(0)
    xx = np.concatenate(xs) if xs else np.zeros((0, system.nx))
    return t, xx, events, status
