"""Small-slope asymptotics of the simplest walker's period-one gaits (the perturbation layer).

The gaits are expanded about the walker standing still with its legs together on a level ramp, in
the amplitude ``eps = -theta_st*`` of the post-heelstrike stance angle, with the slope an unknown
series ``gamma(eps)`` (:class:`~pdtk.perturbation.periodic.PeriodicExpansion`). The order-one
conditions select the step time ``tau_0`` of each family: ``tau_0 = pi`` (the short-period gait)
and the root of ``tan(tau/2) = -3 tanh(tau/2)`` near 3.812 (the long-period gait). The slope comes
out as ``gamma = g_3 eps^3 + g_5 eps^5 + ...`` (``g_1 = g_2 = 0`` is found, not assumed), so
inverting it gives Puiseux series in ``gamma^(1/3)``: ``theta* ~ gamma^(1/3)``,
``tau* - tau_0 ~ gamma^(2/3)``.

Garcia, Chatterjee, Ruina and Coleman (1998) publish the leading terms; the seed (Coleman 1998,
Sec. 5.5) defers them to that paper, so pdtk derives them here.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import mpmath
import sympy as sp

from pdtk.derivations import walker_2d as w
from pdtk.derivations.hybrid import Guess
from pdtk.perturbation.periodic import EPS, OrbitExpansion, PeriodicExpansion, eps_series, to_puiseux
from pdtk.perturbation.series import Series, compose, invert, solve_implicit

GAMMA = w.alpha
GUESS_ORDER = 3  # leading order: enough for Newton at small slopes
ANCHOR_SLOPE = 0.002  # guesses are made here and carried to larger slopes by continuation


@dataclass(frozen=True)
class GaitSeries:
    """One period-one gait family as Puiseux series in the slope ``gamma``."""

    name: str
    tau0: mpmath.mpf
    theta: Series  # theta_st just after heelstrike
    omega_st: Series
    omega_sw: Series
    period: Series
    multipliers: tuple[Series, ...]  # the nonzero ones, each continued from its eps = 0 value
    slope_in_eps: Series  # gamma(eps)
    expansion: OrbitExpansion

    def section(self, gamma: float) -> tuple[float, float, float]:
        return tuple(float(s.evaluate(gamma)) for s in (self.theta, self.omega_st, self.omega_sw))


def _base() -> dict:
    return {w.theta_st: 0, w.theta_sw: sp.pi, w.omega_st: 0, w.omega_sw: 0}


@functools.cache
def expansion(order: int = 7, multiplier_order: int | None = None) -> dict[str, GaitSeries]:
    """Both gaits to ``O(eps^order)``; the Jacobian to ``eps^multiplier_order`` inclusive (default
    order - 1; 0 skips the multipliers). Keys: ``"short"`` and ``"long"`` (by the leading step time)."""
    system = w.SIMPLEST_WALKER.derive()
    pe = PeriodicExpansion(system, _base(), GAMMA, (0, -1), order=order)
    roots = sorted(pe.tau0_roots(0.5, 6.6))
    if len(roots) != 2:
        raise RuntimeError(f"expected two gait families with tau_0 < 6.6, found tau_0 = {roots}")
    m_order = order - 1 if multiplier_order is None else multiplier_order
    out = {}
    for name, tau0 in zip(("short", "long"), roots):
        ex = pe.expand(tau0)
        eps_of_gamma = invert(eps_series(ex, ex.gamma), GAMMA)
        coord = [compose(eps_series(ex, [s[i] for s in ex.section]), eps_of_gamma) for i in range(3)]
        mults = ()
        if m_order > 0:
            jac = pe.jacobian(ex, m_order)
            X = sp.Symbol("X")
            mults = tuple(
                compose(solve_implicit(F, X, EPS, m_order + 1) + Series.exact(lam0, EPS), eps_of_gamma)
                for lam0, F in pe.multipliers(jac, m_order)
                if abs(lam0) > 1e-20
            )
        out[name] = GaitSeries(
            name,
            tau0,
            *coord,
            to_puiseux(ex, ex.tau),
            mults,
            eps_series(ex, ex.gamma),
            ex,
        )
    return out


def simplest_gait_guesses(params) -> list[Guess]:
    """Newton starts for both period-one gaits from the leading-order series, made at a slope no
    larger than ``ANCHOR_SLOPE`` (where the series is accurate) and carried to ``params`` by
    continuation in the slope."""
    gamma = float(params["slope"])
    anchor = min(gamma, ANCHOR_SLOPE)
    gaits = expansion(GUESS_ORDER, 0)
    notes = {
        "long": "tau_0 = 3.812... as slope -> 0; stable for small slopes",
        "short": "tau_0 = pi as slope -> 0; unstable",
    }
    return [
        Guess(
            f"{name}-period gait",
            gaits[name].section(anchor),
            notes[name],
            {},
            anchor={"slope": anchor},
        )
        for name in ("long", "short")
    ]


class SeriesForms:
    """The closed forms ``pdtk derive simplest_walker`` prints: both gaits' Puiseux series."""

    def __init__(self, order: int = 7):
        self.gaits = expansion(order)

    def summary(self) -> dict[str, sp.Expr]:
        out = {}
        for name, g in self.gaits.items():
            quantities = [("theta_st*", g.theta), ("theta_st'*", g.omega_st), ("theta_sw'*", g.omega_sw)]
            quantities += [("tau*", g.period)] + [(f"multiplier {k + 1}", m) for k, m in enumerate(g.multipliers)]
            for label, ser in quantities:
                out[f"{name}-period gait {label}"] = ser.expr() + sp.Order(GAMMA**ser.order, (GAMMA, 0))
        return out
