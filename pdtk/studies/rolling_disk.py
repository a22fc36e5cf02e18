"""Numeric experiments on the rolling disk and the disk with oblique masses (Coleman 1998, ch. 3).

Shared by claims, figures and benchmarks. Both models have the state
``(phi, psi, theta, phi', psi', theta', x, y)``. Simulations use the generated C simulator
(``trajectory``); the independent integrator is scipy's DOP853 on the generated numpy kernels;
the linear model is the generated ``rhs_jacobian`` at the upright motion.
"""

from __future__ import annotations

import functools

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

PSI, PHI_DOT, PSI_DOT, THETA_DOT = 1, 3, 4, 5
LINEAR = (PSI, PHI_DOT, PSI_DOT, THETA_DOT)  # the reduced linear state of the closed forms


@functools.cache
def c_sim(model: str):
    from pdtk.codegen import fastest

    return fastest(model)


@functools.cache
def np_module(model: str):
    from pdtk.codegen import compile as compile_model

    return compile_model(model, "numpy")


def pvec(model: str, **values) -> np.ndarray:
    """Validated parameter vector (ParameterError on bad input)."""
    from pdtk.models import get_model

    return np.asarray(get_model(model).params.resolve(values).vector, dtype=float)


def upright(speed: float, bank: float = 0.0, heading_rate: float = 0.0, bank_rate: float = 0.0) -> np.ndarray:
    """Upright rolling at pitch rate ``speed`` plus perturbations (the seed's Delta psi_0 etc.)."""
    return np.array([0.0, bank, 0.0, heading_rate, bank_rate, speed, 0.0, 0.0])


def simulate(model: str, p, x0, times, rtol: float = 1e-12, atol: float = 1e-14) -> np.ndarray:
    """States at ``times`` from the generated C simulator (numpy module if no compiler)."""
    sim = c_sim(model)
    out = sim.trajectory(np.asarray(x0, float), np.asarray(p, float), np.asarray(times, float), rtol=rtol, atol=atol)
    xs, reached, status = out
    if status != 0 or reached != len(times):
        raise RuntimeError(f"{model}: simulation failed with status {status} after {reached} of {len(times)} samples")
    return xs


def simulate_scipy(model: str, p, x0, times, rtol: float = 1e-12, atol: float = 1e-14) -> np.ndarray:
    """The same flow with scipy DOP853 on the numpy right-hand side (an independent integrator)."""
    mod = np_module(model)
    p = np.asarray(p, float)
    sol = solve_ivp(
        lambda t, y: mod.rhs(y, p), (0.0, float(times[-1])), x0, "DOP853", t_eval=times, rtol=rtol, atol=atol
    )
    if not sol.success:
        raise RuntimeError(sol.message)
    return sol.y.T


def crossings(t: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Times of upward zero crossings of the samples ``f(t)`` (linear interpolation)."""
    i = np.nonzero((f[:-1] < 0) & (f[1:] >= 0))[0]
    return t[i] - f[i] * (t[i + 1] - t[i]) / (f[i + 1] - f[i])


def oscillation(t: np.ndarray, f: np.ndarray) -> tuple[float, float]:
    """(centre, period) of a steady oscillation: mean over whole periods between upward crossings."""
    centre = float(np.mean(f))
    for _ in range(3):
        c = crossings(t, f - centre)
        if c.size < 2:
            raise RuntimeError("fewer than two periods sampled")
        fine = np.linspace(c[0], c[-1], 200001)
        centre = float(np.trapezoid(np.interp(fine, t, f), fine) / (c[-1] - c[0]))
    return centre, float((c[-1] - c[0]) / (c.size - 1))


def centre_of_wobble(model: str, p, speed: float, bank: float, t_end: float = 5.0, samples: int = 5001):
    """Simulated centre of psi and phi' and the period of the wobble (Fig. 3.4)."""
    t = np.linspace(0.0, t_end, samples)
    xs = simulate(model, p, upright(speed, bank), t)
    psi_c, period = oscillation(t, xs[:, PSI])
    phi_c, _ = oscillation(t, xs[:, PHI_DOT])
    return psi_c, phi_c, period


def pitch_rate_ratios(model: str, p, speed: float, bank: float, t_end: float = 5.0) -> dict[str, float]:
    """The seed's second-order observations (Sec. 3.4.2, last paragraph): how much smaller the
    pitch-rate change is than the other states' (oscillation amplitudes over tau <= t_end, and the
    changes from the start to the final state)."""
    t = np.linspace(0.0, t_end, 5001)
    xs = simulate(model, p, upright(speed, bank), t)
    amp = (np.max(xs, axis=0) - np.min(xs, axis=0)) / 2
    end = simulate(model, p, upright(speed, bank), [60.0])[-1]
    d_pitch = end[THETA_DOT] - speed
    return {
        "bank/pitch amplitude": amp[PSI] / amp[THETA_DOT],
        "bank rate/pitch amplitude": amp[PSI_DOT] / amp[THETA_DOT],
        "heading rate/pitch amplitude": amp[PHI_DOT] / amp[THETA_DOT],
        "bank change/pitch change": (end[PSI] - bank) / d_pitch,
        "heading rate/pitch change": abs(end[PHI_DOT]) / d_pitch,
    }


def damped_wobble(model: str, p, speed: float, bank: float, t_end: float = 10.0) -> tuple[float, float]:
    """(decay rate, damped angular frequency) of psi about its final value, from the simulated
    peaks: the slope of log(peak) against time, and pi over the mean spacing of maxima and minima."""
    t = np.linspace(0.0, t_end, 40001)
    xs = simulate(model, p, upright(speed, bank), t)
    dev = xs[:, PSI] - simulate(model, p, upright(speed, bank), [60.0])[-1, PSI]
    i = np.nonzero((np.abs(dev[1:-1]) > np.abs(dev[:-2])) & (np.abs(dev[1:-1]) >= np.abs(dev[2:])))[0] + 1
    y0, y1, y2 = np.abs(dev[i - 1]), np.abs(dev[i]), np.abs(dev[i + 1])
    shift = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)  # parabola through the three samples
    tp = t[i] + shift * (t[1] - t[0])
    peak = y1 - 0.25 * (y0 - y2) * shift
    keep = (tp > 1.0) & (peak > 1e-12)
    slope = np.polyfit(tp[keep], np.log(peak[keep]), 1)[0]
    return float(-slope), float(np.pi / np.mean(np.diff(tp[keep])))


def settled(model: str, p, speed: float, bank: float, t_end: float = 60.0) -> np.ndarray:
    """The state after the wobble has died out (Fig. 3.5)."""
    return simulate(model, p, upright(speed, bank), [t_end])[-1]


# -- the linear model from the generated Jacobian ---------------------------------------------------
def jacobian(model: str, p, speed: float) -> np.ndarray:
    """``df/dx`` on the reduced state (psi, phi', psi', theta') at upright rolling."""
    jac = np_module(model).rhs_jacobian(upright(speed), np.asarray(p, float))
    return jac[np.ix_(LINEAR, LINEAR)]


def wobble_eigenvalues(model: str, p, speed: float) -> np.ndarray:
    """The two nonzero eigenvalues of the linearization (the wobble)."""
    ev = np.linalg.eigvals(jacobian(model, p, speed))
    return ev[np.argsort(np.abs(ev))][-2:]


def wobble_coefficients(model: str, p, speed: float) -> tuple[float, float]:
    """(Q, R) with s^2 + Q s + R the wobble factor, from the numeric eigenvalues."""
    s1, s2 = wobble_eigenvalues(model, p, speed)
    return float(np.real(-(s1 + s2))), float(np.real(s1 * s2))


def linear_centre(model: str, p, speed: float, x0_reduced) -> np.ndarray:
    """Where the linear motion settles / oscillates about: the spectral projection on ker A, from
    the numeric Jacobian's eigen-decomposition."""
    a = jacobian(model, p, speed)
    w, v = np.linalg.eig(a)
    zero = np.abs(w) < 1e-9 * max(1.0, np.max(np.abs(w)))
    coeff = np.linalg.solve(v, np.asarray(x0_reduced, float))
    return np.real(v[:, zero] @ coeff[zero])


def critical_speed2_linear(model: str, p, lo: float = 1e-3, hi: float = 100.0) -> float:
    """theta'_0^2 where the wobble factor's constant R changes sign (numeric linear model)."""
    return float(brentq(lambda w2: wobble_coefficients(model, p, np.sqrt(w2))[1], lo, hi, xtol=1e-14, rtol=1e-13))


# -- stability boundaries by simulation -------------------------------------------------------------
def outcome(model: str, p, speed: float, kick: float = 1e-4, t_end: float = 80.0) -> str:
    """'grows', 'decays' or 'neutral': the bank after a bank-rate kick (which does not shift the
    centre). Unstable upright rolling of this conservative system does not simply fall: the bank
    makes large excursions (0.1-0.8 rad) and comes back, so 'grows' means |psi| leaves 100 kick."""
    t = np.linspace(0.0, t_end, 4001)
    xs = simulate(model, p, upright(speed, bank_rate=kick), t, rtol=1e-10, atol=1e-13)
    psi = xs[:, PSI]
    if np.max(np.abs(psi)) > 100 * kick:
        return "grows"
    n = t.size // 8
    early, late = np.max(np.abs(psi[:n] - psi[-1])), np.max(np.abs(psi[-n:] - psi[-1]))
    return "decays" if late < 0.5 * early else "neutral"  # neutral keeps late ~ early


# -- first integrals of rolling ---------------------------------------------------------------------
def transported_integrals(k_matrix, xs: np.ndarray) -> np.ndarray:
    """For each state, (a, b) = (theta' + sin psi phi', cos psi phi') carried along
    d(a, b)/dpsi = K(psi)(a, b) back to psi = 0: constant along a rolling motion."""
    out = []
    for x in xs:
        psi, pd, td = x[PSI], x[PHI_DOT], x[THETA_DOT]
        y0 = [td + np.sin(psi) * pd, np.cos(psi) * pd]
        if psi == 0.0:
            out.append(y0)
            continue
        sol = solve_ivp(lambda s, y: k_matrix(s) @ y, (psi, 0.0), y0, "DOP853", rtol=1e-13, atol=1e-16)
        out.append(sol.y[:, -1])
    return np.asarray(out)
