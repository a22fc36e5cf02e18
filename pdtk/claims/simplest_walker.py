"""Claims of Coleman 1998, Sec. 5.5 (the simplest walker), and what the seed defers to Garcia,
Chatterjee, Ruina and Coleman (1998): both period-one gaits, their small-slope Puiseux series,
period doubling to chaos and the loss of the walking attractor.

Paths: the limit equations are checked against the general walker at a tiny foot mass; gaits
come from scipy (variational equations with saltation) and the generated C simulator; the
digits that matter are certified by the mpmath Taylor integrator (:mod:`pdtk.numerics.highprec`)
at 30 and 40 digits; series come from :mod:`pdtk.derivations.walker_asymptotics` and are checked
order by order against C gaits at shrinking slopes.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import sympy as sp

from pdtk.claims import Claim
from pdtk.derivations import walker_2d as w
from pdtk.derivations.params import SeedRef
from pdtk.perturbation.series import Series
from pdtk.studies import walker_2d as st

SCIPY = "scipy DOP853, Newton, variational + saltation"
C_FD = "generated C, Newton, central differences"
MP = "mpmath Taylor integration, 40 digits (error: 40 vs 30 digits)"
FIG_5_13 = {"slope": 0.009}
SERIES_ORDER = 7  # in eps; the Jacobian to eps^6
STATE = {w.theta_st: 0.21, w.theta_sw: 2.9, w.omega_st: -0.33, w.omega_sw: 0.41, w.alpha: 0.013}
ETA_SMALL = sp.Rational(1, 10**9)


def _num(expr, extra: dict | None = None) -> float:
    e = sp.sympify(expr).subs(extra or {}).subs(STATE)
    return float(e.evalf(30))


@functools.cache
def simplest():
    return w.SIMPLEST_WALKER.derive()


@functools.cache
def general_point_masses(eta) -> sp.Matrix:
    """The general walker's right-hand side with point masses at foot/hip mass ratio eta."""
    return w.MODEL.derive().rhs.subs(w.POINT_MASSES).subs(w.eta, eta)


@functools.cache
def point_mass_t(eta: float) -> sp.Matrix:
    """Heelstrike matrix T of the general walker with point masses (eta > 0), on the guard."""
    return w.heelstrike().matrix.subs(w.POINT_MASSES).subs(w.eta, eta)


def _guard_state(theta: float) -> dict:
    return {w.theta_st: theta, w.theta_sw: math.pi - 2 * theta}


def _seed_5_26(theta: float, eta: float, i: int) -> float:
    c2 = math.cos(2 * theta)
    d = 2 + eta * math.sin(2 * theta) ** 2
    return [2 * c2 / d, 2 * c2 * (c2 - 1) / d][i]


def _limit_t(i: int, j: int, theta: float) -> float:
    """Entry of d(rates+)/d(rates-) of the simplest walker's reset (eta -> 0 limit) on the guard."""
    reset = simplest().guard("heelstrike").reset
    rates = sp.Matrix(reset[2:, :]).jacobian([w.omega_st, w.omega_sw])
    return float(rates[i, j].subs(_guard_state(theta)).evalf(30))


# -- gaits ------------------------------------------------------------------------------------

LONG0, SHORT0 = (-0.2003, 0.1998, -0.0158), (-0.1939, 0.2039, -0.0151)


def scipy_gait(s0=LONG0, params=FIG_5_13):
    return st.gait("simplest_walker", params, s0)


def c_gait(s0=LONG0, params=FIG_5_13):
    return st.gait_c("simplest_walker", params, s0)


@functools.cache
def certificate(gait: str):
    from pdtk.numerics.highprec import certify_fixed_point

    return certify_fixed_point(w.SIMPLEST_WALKER, FIG_5_13, LONG0 if gait == "long" else SHORT0)


def _cert_value(gait: str, name: str):
    return certificate(gait)[name].value


def _max_relative_error(gait: str) -> float:
    worst = 0.0
    for q in certificate(gait).quantities:
        if q.zero:
            continue
        worst = max(worst, float(abs(q.error) / abs(q.value)))
    return worst


def _sorted_multipliers(values) -> list[complex]:
    return sorted((complex(v) for v in values), key=lambda m: (-abs(m), -m.real, -m.imag))


# -- series -----------------------------------------------------------------------------------


@functools.cache
def series():
    from pdtk.derivations.walker_asymptotics import expansion

    return expansion(SERIES_ORDER)


GAMMAS = tuple(1e-3 / 4**k for k in range(8))
FLOOR = 1e-8  # both errors of a pair must exceed this (C gaits are good to ~1e-11)


@functools.cache
def numeric_gaits(name: str) -> tuple:
    """C gaits of family ``name`` at the slopes GAMMAS (started from the series)."""
    g = series()[name]
    return tuple(st.gait_c("simplest_walker", {"slope": y}, g.section(y)) for y in GAMMAS)


@functools.cache
def numeric_multipliers(name: str, gammas: tuple) -> tuple:
    """Multipliers of family ``name`` at ``gammas`` by the mpmath Taylor integrator at 25 digits
    (variational equations; the series' high orders need errors far below double precision's
    finite differences), the zero one dropped."""
    from pdtk.numerics.highprec import MPHybrid

    g = series()[name]
    out = []
    for y in gammas:
        fp = MPHybrid(simplest(), {"slope": y}, 25).fixed_point(g.section(y))
        out.append(tuple(complex(m) for m in fp.multipliers if abs(m) > 1e-6))
    return tuple(out)


def _truncated(ser: Series, k: int) -> Series:
    return Series(ser.var, ser.terms[:k], ser.terms[k][0])


def _quantity(name: str, q: str):
    g = series()[name]
    return {"theta": g.theta, "omega_st": g.omega_st, "omega_sw": g.omega_sw, "period": g.period}[q]


def _numeric_quantity(c, q: str) -> float:
    return {"theta": c.section[0], "omega_st": c.section[1], "omega_sw": c.section[2], "period": c.period}[q]


def observed(name: str, q: str, k: int) -> float:
    """Rate at which the error of the series of ``q`` truncated after ``k`` terms shrinks with the
    slope: log ratio of errors at the smallest consecutive pair of GAMMAS above the noise FLOOR."""
    tr = _truncated(_quantity(name, q), k)
    errs = [abs(float(tr.evaluate(y)) - _numeric_quantity(c, q)) for y, c in zip(GAMMAS, numeric_gaits(name))]
    pairs = [i for i in range(len(errs) - 1) if min(errs[i], errs[i + 1]) > FLOOR]
    if not pairs:
        raise FloatingPointError(f"{q} truncated after {k} terms: every error is below {FLOOR}")
    i = pairs[-1]
    return math.log(errs[i] / errs[i + 1]) / math.log(GAMMAS[i] / GAMMAS[i + 1])


MULT_GAMMAS = (1e-6, 5e-7, 2.5e-7)


def observed_multiplier(name: str, j: int, k: int) -> float:
    """As :func:`observed` for multiplier ``j`` (continued from its slope-0 value), mpmath gaits."""
    tr = _truncated(series()[name].multipliers[j], k)
    values = numeric_multipliers(name, MULT_GAMMAS)
    errs = []
    for y, mults in zip(MULT_GAMMAS, values):
        pred = complex(tr.evaluate(y))
        errs.append(min(abs(m - pred) for m in mults))
    return math.log(errs[-2] / errs[-1]) / math.log(MULT_GAMMAS[-2] / MULT_GAMMAS[-1])


def richardson(name: str, q: str, exponent: float) -> float:
    """The slope -> 0 limit of q / gamma^exponent from the two smallest GAMMAS, removing the next
    correction (relative order gamma^(2/3))."""
    (y1, c1), (y2, c2) = list(zip(GAMMAS, numeric_gaits(name)))[-2:]
    v1, v2 = _numeric_quantity(c1, q) / y1**exponent, _numeric_quantity(c2, q) / y2**exponent
    r = (y1 / y2) ** (2 / 3)
    return (r * v2 - v1) / (r - 1)


def leading_exponent(name: str) -> float:
    """d log|theta*| / d log gamma between the two smallest GAMMAS (C gaits)."""
    (y1, c1), (y2, c2) = list(zip(GAMMAS, numeric_gaits(name)))[-2:]
    return math.log(abs(c1.section[0]) / abs(c2.section[0])) / math.log(y1 / y2)


# -- bifurcations -------------------------------------------------------------------------------


def _cycle_multiplier(bif, k: int) -> float:
    """Real multiplier nearest -1 of the period-k orbit through ``bif.s`` at ``bif.lam``, from the
    product of scipy variational Jacobians along the orbit."""
    from pdtk.numerics import hybrid

    system = st.scipy_system("simplest_walker")
    p = np.array([float(bif.lam)])
    s = np.asarray(bif.s, dtype=float)
    jac = np.eye(s.size)
    for _ in range(k):
        j, r = hybrid.section_jacobian_variational(system, s, p)
        jac = j @ jac
        s = r.x  # already in section coordinates
    return float(min(np.linalg.eigvals(jac), key=lambda m: abs(m + 1)).real)


def attractor_lost_numpy() -> float:
    """Independent estimate of where the attractor is lost: the numpy batch simulator iterates 48
    slopes around the C estimate from a state on the attractor below it; the first slope whose
    walker falls within the strides, averaged with the last that walks."""
    from pdtk.generated.simplest_walker import simplest_walker_np as gen

    good, bad = st.attractor_lost()
    ok, s = st.walks(good - 1e-5, st._settled(good - 1e-5), 2000)
    if not ok:
        raise FloatingPointError("the C walker falls below the estimate")
    slopes = np.linspace(good - 2e-5, bad + 2e-5, 49)
    _, maps, _, status = gen.orbit(
        np.broadcast_to(s, (slopes.size, 3)), slopes[:, None], max_maps=2000, tol=0.0, rtol=1e-10, atol=1e-12
    )
    walking = (status == 0) & (maps == 2000)
    first_fall = int(np.argmax(~walking))
    if walking.all() or first_fall == 0:
        raise FloatingPointError("no switch from walking to falling on the numpy grid")
    return 0.5 * (slopes[first_fall - 1] + slopes[first_fall])


def claims() -> list[Claim]:
    out: list[Claim] = []
    add = out.append

    # --- the point-mass limit (5.22)-(5.27) ---------------------------------------------------------
    add(
        Claim(
            "eq5_23",
            "stance equation in the limit eta -> 0 (eq. 5.23): theta_st'' = sin(alpha + theta_st)",
            analytic=lambda: _num(simplest().rhs[2]),
            numeric=lambda: _num(general_point_masses(ETA_SMALL)[2]),
            seed=SeedRef("theta_st'' - sin(alpha + theta_st) = 0", "eq. 5.23"),
            seed_formula=lambda: _num(sp.sin(w.alpha + w.theta_st)),
            tol=1e-8,
            analytic_label="limit eta -> 0 of the general walker (sympy)",
            numeric_label="general walker, point masses, eta = 1e-9",
        )
    )
    add(
        Claim(
            "eq5_24",
            "swing equation in the limit (eq. 5.24)",
            analytic=lambda: _num(simplest().rhs[3]),
            numeric=lambda: _num(general_point_masses(ETA_SMALL)[3]),
            seed=SeedRef(
                "theta_sw'' + (theta_st'^2 - cos(alpha + theta_st)) sin theta_sw + sin(alpha + theta_st) = 0",
                "eq. 5.24",
            ),
            seed_formula=lambda: _num(
                -(w.omega_st**2 - sp.cos(w.alpha + w.theta_st)) * sp.sin(w.theta_sw) - sp.sin(w.alpha + w.theta_st)
            ),
            tol=1e-8,
            analytic_label="limit eta -> 0 of the general walker (sympy)",
            numeric_label="general walker, point masses, eta = 1e-9",
        )
    )
    for i, name in enumerate(("T11", "T21")):
        add(
            Claim(
                f"eq5_26_{name}",
                f"heelstrike {name} with point masses at eta = 0.3, theta_st- = 0.2 (eq. 5.26 holds for eta > 0)",
                analytic=lambda i=i: float(point_mass_t(0.3)[i, 0].subs(_guard_state(0.2)).evalf(30)),
                seed=SeedRef(f"{name} = 2cos2th{'' if i == 0 else ' (cos2th - 1)'}/(2 + eta sin^2 2th)", "eq. 5.26"),
                seed_formula=lambda i=i: _seed_5_26(0.2, 0.3, i),
                analytic_label="general heelstrike (5.13)-(5.14), point masses",
            )
        )
    add(
        Claim(
            "eq5_26_second_column",
            "the pre-heelstrike swing rate has no effect (eq. 5.26's zero second column), eta = 0.3",
            analytic=lambda: max(abs(float(point_mass_t(0.3)[i, 1].subs(_guard_state(0.2)).evalf(30))) for i in (0, 1)),
            seed=SeedRef("0", "eq. 5.26"),
            tol=1e-14,
            seed_tol=1e-14,
            analytic_label="general heelstrike (5.13)-(5.14), point masses",
        )
    )
    for i, name in enumerate(("T11", "T21")):
        add(
            Claim(
                f"eq5_27_{name}",
                f"heelstrike {name} of the simplest walker (eq. 5.27) at theta_st- = 0.2",
                analytic=lambda i=i: _limit_t(i, 0, 0.2),
                seed=SeedRef("cos 2th" if i == 0 else "cos 2th (cos 2th - 1)", "eq. 5.27"),
                seed_formula=lambda i=i: [math.cos(0.4), math.cos(0.4) * (math.cos(0.4) - 1)][i],
                analytic_label="the eta -> 0 reset",
            )
        )

    # --- Fig. 5.13 gait -------------------------------------------------------------------------------
    for k, (name, printed, wrong) in enumerate(
        (("theta_st", "-0.1999", True), ("omega_st", "0.2002", True), ("omega_sw", "-0.0158", False))
    ):
        add(
            Claim(
                f"fig5_13_{name}",
                f"Fig. 5.13 gait {name} just after heelstrike (slope 0.009)",
                analytic=lambda k=k: float(scipy_gait().section[k]),
                numeric=lambda k=k: float(c_gait().section[k]),
                seed=SeedRef(printed, "Fig. 5.13 caption, q*"),
                seed_wrong=wrong,
                tol=1e-9,
                analytic_label=SCIPY,
                numeric_label=C_FD,
                note="-0.2003109, 0.1998325: the printed pair looks like these two swapped" if k < 2 else "",
            )
        )
    add(
        Claim(
            "fig5_13_theta_sw",
            "Fig. 5.13 theta_sw just after heelstrike = pi - 2 theta_st",
            analytic=lambda: float(scipy_gait().state[1]),
            numeric=lambda: math.pi - 2 * float(c_gait().section[0]),
            seed=SeedRef("3.5414", "Fig. 5.13 caption, q*"),
            seed_wrong=True,
            tol=1e-9,
            analytic_label=SCIPY,
            numeric_label=C_FD,
        )
    )
    add(
        Claim(
            "fig5_13_period",
            "Fig. 5.13 step period (slope 0.009)",
            analytic=lambda: scipy_gait().period,
            numeric=lambda: c_gait().period,
            seed=SeedRef("3.7987", "Fig. 5.13 caption"),
            seed_wrong=True,
            tol=1e-9,
            analytic_label=SCIPY,
            numeric_label=C_FD,
        )
    )
    add(
        Claim(
            "fig5_13_sigma_max",
            "Fig. 5.13 |sigma_max| (slope 0.009)",
            analytic=lambda: scipy_gait().fixed_point.spectral_radius,
            numeric=lambda: c_gait().spectral_radius,
            seed=SeedRef("0.5182", "Fig. 5.13 caption"),
            seed_wrong=True,
            tol=1e-7,
            analytic_label=SCIPY,
            numeric_label=C_FD,
        )
    )

    # --- digits that matter: certified by high-precision integration ------------------------------------
    for gait, s0 in (("long", LONG0), ("short", SHORT0)):
        for k, name in enumerate(("theta_st", "omega_st", "omega_sw")):
            add(
                Claim(
                    f"certified_{gait}_{name}",
                    f"{gait}-period gait {name} at slope 0.009, certified (40 digits vs 30)",
                    analytic=lambda gait=gait, name=name: _cert_value(gait, name),
                    numeric=lambda k=k, s0=s0: float(scipy_gait(s0).section[k]),
                    tol=1e-11,
                    analytic_label=MP,
                    numeric_label=SCIPY,
                )
            )
        add(
            Claim(
                f"certified_{gait}_period",
                f"{gait}-period gait step period at slope 0.009, certified",
                analytic=lambda gait=gait: _cert_value(gait, "period"),
                numeric=lambda s0=s0: scipy_gait(s0).period,
                tol=1e-10,
                analytic_label=MP,
                numeric_label=SCIPY,
            )
        )
        add(
            Claim(
                f"certified_{gait}_sigma_max",
                f"{gait}-period gait |sigma_max| at slope 0.009, certified",
                analytic=lambda gait=gait: max(
                    abs(complex(q.value)) for q in certificate(gait).quantities if q.name.startswith("multiplier")
                ),
                numeric=lambda s0=s0: scipy_gait(s0).fixed_point.spectral_radius,
                tol=1e-9,
                analytic_label=MP,
                numeric_label=SCIPY,
            )
        )
        add(
            Claim(
                f"certified_{gait}_12_digits",
                f"{gait}-period gait: largest relative error estimate of the certified quantities (< 5e-13 "
                "means 12 significant digits)",
                analytic=lambda gait=gait: _max_relative_error(gait),
                numeric=lambda: 0.0,
                tol=5e-13,
                analytic_label="|value(40 digits) - value(30 digits)| / |value|",
            )
        )

    # --- small-slope series (Puiseux in gamma^(1/3)) ------------------------------------------------------
    for name in ("long", "short"):
        add(
            Claim(
                f"series_{name}_tau0",
                f"{name}-period gait: step period as slope -> 0 (root of the order-one condition)",
                analytic=lambda name=name: float(series()[name].tau0),
                numeric=lambda name=name: richardson(name, "period", 0.0),
                tol=1e-7,
                analytic_label="perturbation layer, order-one condition",
                numeric_label="C gaits at slopes 1e-3/4^k, extrapolated",
            )
        )
        add(
            Claim(
                f"series_{name}_exponent",
                f"{name}-period gait: theta* ~ gamma^e, e found by the Newton polygon",
                analytic=lambda name=name: float(series()[name].theta.leading[0]),
                numeric=lambda name=name: leading_exponent(name),
                tol=1e-3,
                analytic_label="Newton polygon of gamma(eps)",
                numeric_label="d log theta* / d log gamma, C gaits",
            )
        )
        add(
            Claim(
                f"series_{name}_theta_coefficient",
                f"{name}-period gait: leading coefficient of theta* in gamma^(1/3)",
                analytic=lambda name=name: float(series()[name].theta.leading[1]),
                numeric=lambda name=name: richardson(name, "theta", 1 / 3),
                tol=1e-5,
                analytic_label="perturbation layer",
                numeric_label="C gaits, theta*/gamma^(1/3) extrapolated",
            )
        )
        for q in ("theta", "omega_st", "omega_sw", "period"):
            for k in range(1, len(_quantity(name, q).terms)):
                add(
                    Claim(
                        f"series_{name}_{q}_order{k}",
                        f"{name}-period gait: {q} series truncated after {k} term(s): the error shrinks as "
                        f"gamma^(next exponent)",
                        analytic=lambda name=name, q=q, k=k: float(_quantity(name, q).terms[k][0]),
                        numeric=lambda name=name, q=q, k=k: observed(name, q, k),
                        tol=0.02,
                        analytic_label="exponent of the first dropped term",
                        numeric_label="observed rate against C gaits",
                    )
                )
        for j in range(2):
            for k in range(1, len(series()[name].multipliers[j].terms)):
                add(
                    Claim(
                        f"series_{name}_multiplier{j + 1}_order{k}",
                        f"{name}-period gait: multiplier {j + 1} series truncated after {k} term(s): the error "
                        "shrinks as gamma^(next exponent)",
                        analytic=lambda name=name, j=j, k=k: float(series()[name].multipliers[j].terms[k][0]),
                        numeric=lambda name=name, j=j, k=k: observed_multiplier(name, j, k),
                        tol=0.02,
                        analytic_label="exponent of the first dropped term",
                        numeric_label="observed rate against mpmath (25 digits) multipliers",
                    )
                )

    # --- bifurcations --------------------------------------------------------------------------------
    labels = ("period_doubling", "period2_doubling", "period4_doubling")
    for level, label in enumerate(labels):
        k = 2**level
        add(
            Claim(
                label,
                f"the period-{k} gait loses stability by period doubling at slope (born: period {2 * k})",
                analytic=lambda level=level: float(st.cascade()[level].lam),
                analytic_label="continuation on the C map, located by secant on the arclength",
                note="checked by the companion claim: a multiplier -1 there by the scipy path",
            )
        )
        add(
            Claim(
                f"{label}_multiplier",
                f"at that slope the period-{k} gait has a multiplier -1",
                analytic=lambda: -1.0,
                numeric=lambda level=level, k=k: _cycle_multiplier(st.cascade()[level], k),
                tol=1e-5,
                analytic_label="a period doubling",
                numeric_label="scipy variational Jacobians over the cycle",
            )
        )
    add(
        Claim(
            "feigenbaum_ratio",
            "ratio of successive period-doubling intervals (tends to Feigenbaum's 4.669 down the cascade)",
            analytic=lambda: float(
                (st.cascade()[1].lam - st.cascade()[0].lam) / (st.cascade()[2].lam - st.cascade()[1].lam)
            ),
            analytic_label="from the located period doublings",
        )
    )
    add(
        Claim(
            "attractor_lost",
            "slope above which the walker falls from its attractor (walking ceases)",
            analytic=lambda: float(sum(st.attractor_lost()) / 2),
            numeric=attractor_lost_numpy,
            tol=2e-6,
            slow=True,
            analytic_label="C orbits (2000 strides), bisection",
            numeric_label="numpy batch orbits (2000 strides) on a grid of 49 slopes",
        )
    )
    return out
