"""Claims of Coleman 1998, chapter 5 (2D point-foot walker with a general mass distribution).

The equations are compared with the seed's printed (5.4)-(5.8), (5.17) at one sample point (the
derivation is symbolic; a sample point makes a typo visible as a number). Gaits come from two
paths: scipy (Newton on the section map, multipliers from variational equations with saltation)
and the generated C simulator (Newton and multipliers by central differences). Seed errors are
documented in ``docs/seed_errors.md`` (chapter 5); the claims marked ``seed_wrong`` confirm them.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import sympy as sp

from pdtk.claims import Claim
from pdtk.derivations import walker_2d as w
from pdtk.derivations.mechanics import equations_of_motion
from pdtk.derivations.params import SeedRef
from pdtk.studies import walker_2d as st

SCIPY = "scipy DOP853, Newton, variational + saltation"
C_FD = "generated C, Newton, central differences"
KANE, LAGRANGE = "Kane (derived)", "Lagrange (derived)"
PI_350 = math.pi / 350
# the reading guide's check point (its section 6), on the heelstrike guard theta_sw = pi - 2 theta_st
SAMPLE = {w.x: -0.0731, w.z: 0.8813, w.I: 0.0787, w.alpha: 0.0123}
STATE = {w.theta_st: 0.151, w.theta_sw: math.pi - 0.302, w.omega_st: 0.31, w.omega_sw: -0.47}


def _num(expr) -> float:
    return float(sp.sympify(expr).subs(SAMPLE).subs(STATE).subs(sp.pi, math.pi).evalf(20))


@functools.cache
def cf() -> w.ClosedForms:
    return w.closed_forms()


@functools.cache
def lagrange():
    return equations_of_motion(w.MECHANICS, "lagrange")


@functools.cache
def _t_impulse() -> np.ndarray:
    """T at the sample point from the impulse-momentum form, solved numerically."""
    form = w.heelstrike_impulse()
    m = np.array(form.mass_matrix.subs(SAMPLE).subs(STATE).evalf(20), dtype=float)
    j = np.array(form.contact_jacobian.subs(SAMPLE).subs(STATE).evalf(20), dtype=float)
    rel = np.array(form.relabel_jacobian.evalf(20), dtype=float)
    nb, k = m.shape[0] - 2, j.shape[0]
    big = np.block([[m, -j.T], [j, np.zeros((k, k))]])
    cols = []
    for u in np.eye(2):
        qd = np.concatenate([np.zeros(nb), u])
        sol = np.linalg.solve(big, np.concatenate([m @ qd, np.zeros(k)]))
        cols.append(rel @ sol[nb : nb + 2])
    return np.column_stack(cols)


def _t_impulse_entry(i: int, j: int) -> float:
    return float(_t_impulse()[i, j])


def _gravity_row(G: sp.Matrix, i: int) -> float:
    """Row i of G dotted with the trig basis of (5.8) at the sample point."""
    return _num(sum(G[i, k] * f for k, f in enumerate(w.GRAVITY_BASIS)))


def _velocity_row(V: sp.Matrix, i: int) -> float:
    rates = [w.omega_st**2, w.omega_sw**2, w.omega_st * w.omega_sw]
    return _num(sum(V[i, k] * r for k, r in enumerate(rates)))


def _gravity_lagrange(i: int) -> float:
    """-(Lagrange forcing) with the rates set to zero: the gravity terms of row i."""
    return _num(-lagrange().forcing[i].subs({w.omega_st: 0, w.omega_sw: 0}))


# -- gaits ------------------------------------------------------------------------------------


def fig55(slope: float = PI_350) -> dict:
    return dict(st.FIG_5_5, slope=slope)


def scipy_gait(params: dict, s0=st.SEED_GAIT):
    return st.gait("walker_2d", params, s0)


def c_gait(params: dict, s0=st.SEED_GAIT):
    return st.gait_c("walker_2d", params, s0)


def _sorted_real(mults) -> list[float]:
    """Real multipliers, largest first by modulus (the table lists three real ones)."""
    return [float(m.real) for m in sorted(mults, key=lambda m: -abs(m))]


@functools.cache
def x_study():
    return st.parameter_study("x", -0.001, 0.0015)


@functools.cache
def fold_x():
    return st.fold_in_x()


def _pair_gap(x: float, s0) -> tuple[float, complex, np.ndarray]:
    """Signed squared gap of the two negative-real-part multipliers at offset x: (m1 - m2)^2,
    positive while both are real, negative once they form a complex pair."""
    g = c_gait(dict(st.BASE, x=x), tuple(s0))
    pair = sorted((m for m in g.multipliers if m.real < 0), key=lambda m: m.imag)
    if len(pair) != 2:
        raise FloatingPointError(f"expected two multipliers with negative real part at x = {x}: {g.multipliers}")
    return float(((pair[0] - pair[1]) ** 2).real), pair[0], g.section


def coalescence() -> float:
    """Fig. 5.9: the value at which the two negative real multipliers meet (and turn complex) as x
    rises: the sign change of their squared gap, located by bisection in x on the C gaits."""
    pts = [p for p in x_study().points if -0.001 <= p.lam <= 0.0009]
    for a, b in zip(pts, pts[1:]):
        if np.all(np.abs(a.multipliers.imag) < 1e-12) and np.any(np.abs(b.multipliers.imag) > 1e-12):
            lo, hi, s0 = a.lam, b.lam, a.s
            for _ in range(40):
                mid = 0.5 * (lo + hi)
                gap, m, s_mid = _pair_gap(mid, s0)
                lo, hi = (mid, hi) if gap > 0 else (lo, mid)
                s0 = s_mid
            return float(m.real)
    raise FloatingPointError("the two negative multipliers never coalesce on -0.001 < x < 0.0009")


def fold_multiplier() -> float:
    """The scipy multiplier nearest +1 at the fold located by continuation (a fold has one)."""
    b = fold_x()
    rep = st.gait("walker_2d", dict(st.BASE, x=float(b.lam)), tuple(b.s))
    return float(min(rep.fixed_point.multipliers, key=lambda m: abs(m - 1)).real)


def local_trend(param: str, quantity: str, path: str = "c", rel: float = 0.02) -> str:
    """Whether ``quantity`` (sigma_max, period, |theta_st*|) grows as ``|param|`` grows from the
    base point of Figs 5.6-5.10 (gaits at base * (1 -+ rel))."""
    base = dict(st.BASE)
    vals = []
    for sign in (-1, 1):
        prm = dict(base, **{param: base[param] * (1 + sign * rel)})
        g = c_gait(prm) if path == "c" else scipy_gait(prm)
        if quantity == "sigma_max":
            vals.append(g.spectral_radius if path == "c" else g.fixed_point.spectral_radius)
        elif quantity == "period":
            vals.append(g.period)
        else:
            vals.append(abs(float(g.section[0])))
    return "increases" if vals[1] > vals[0] else "decreases"


def _pd_on(param: str, lo: float, hi: float):
    br = st.parameter_study(param, lo, hi)
    pds = [b for b in br.bifurcations if b.kind == "period_doubling"]
    if not pds:
        raise FloatingPointError(f"no period doubling in {param} on [{lo}, {hi}]: {br.status}")
    return pds[0]


def _pd_multiplier(param: str, lo: float, hi: float) -> float:
    b = _pd_on(param, lo, hi)
    rep = st.gait("walker_2d", dict(st.BASE, **{param: float(b.lam)}), tuple(b.s))
    return float(min(rep.fixed_point.multipliers, key=lambda m: abs(m + 1)).real)


def energy_drift() -> float:
    """|E(end) - E(start)| over one step of the Fig. 5.5 gait, generated C flow, numpy energy."""
    from pdtk.generated.walker_2d import walker_2d_np as gen

    p = st.vector("walker_2d", fig55())
    x0 = gen.from_section(np.array(scipy_gait(fig55()).section), p)
    sim = st.c_sim("walker_2d")
    xe, _, _, status = sim.flow(x0, p, rtol=1e-13, atol=1e-15)
    if status != 0:
        raise FloatingPointError(sim.status_message(status))
    return abs(float(gen.energy(xe, p)) - float(gen.energy(x0, p)))


def claims() -> list[Claim]:
    c = cf()
    out: list[Claim] = []
    add = out.append

    # --- equations of motion (5.4)-(5.8) ----------------------------------------------------
    add(
        Claim(
            "M11",
            "mass matrix M11 (eq. 5.6) at the sample point: the printed (1 + z^2 + x^2 - 2z) should be "
            "(1 + z^2 + x^2 - z)",
            analytic=lambda: _num(c.mass_matrix[0, 0]),
            numeric=lambda: _num(lagrange().mass_matrix[0, 0]),
            seed=SeedRef("M11 = 2((1+z^2+x^2-2z) + I + (1-z)cos th_sw + x sin th_sw)", "eq. 5.6"),
            seed_formula=lambda: _num(c.seed_mass_matrix[0, 0]),
            seed_wrong=True,
            tol=1e-12,
            analytic_label=KANE,
            numeric_label=LAGRANGE,
        )
    )
    add(
        Claim(
            "M22",
            "mass matrix M22 = I + x^2 + (1-z)^2, the swing leg about the hip (eq. 5.6's M22 = M12 - "
            "(1-z)cos th_sw - x sin th_sw with the corrected M11)",
            analytic=lambda: _num(c.mass_matrix[1, 1]),
            numeric=lambda: _num(lagrange().mass_matrix[1, 1]),
            seed=SeedRef("M22 = M12 - (1-z)cos th_sw - x sin th_sw, M12 = M11/2 - z", "eq. 5.6"),
            seed_formula=lambda: (
                _num(c.mass_matrix[0, 0] / 2 - w.z - (1 - w.z) * sp.cos(w.theta_sw)) - _num(w.x * sp.sin(w.theta_sw))
            ),
            tol=1e-12,
            analytic_label=KANE,
            numeric_label=LAGRANGE,
        )
    )
    for (i, j), printed, wrong in (
        ((0, 1), "V12 = x cos th_sw - (1-z) sin th_sw", False),
        ((0, 2), "V13 = -2 V12", True),
        ((1, 0), "V21 = V12", True),
    ):
        add(
            Claim(
                f"V{i + 1}{j + 1}",
                f"velocity matrix V{i + 1}{j + 1} (eq. 5.7) at the sample point"
                + (": the printed sign is wrong" if wrong else ""),
                analytic=lambda i=i, j=j: _num(c.V[i, j]),
                numeric=lambda i=i, j=j: _num(
                    -sp.expand(lagrange().forcing[i]).coeff([w.omega_st**2, w.omega_sw**2, w.omega_st * w.omega_sw][j])
                ),
                seed=SeedRef(printed, "eq. 5.7"),
                seed_formula=lambda i=i, j=j: _num(c.seed_V[i, j]),
                seed_wrong=wrong,
                tol=1e-12,
                analytic_label=KANE,
                numeric_label=LAGRANGE,
            )
        )
    for i in range(2):
        add(
            Claim(
                f"G{i + 1}",
                f"gravity row {i + 1} (eq. 5.8) at the sample point",
                analytic=lambda i=i: _gravity_row(c.G, i),
                numeric=lambda i=i: _gravity_lagrange(i),
                seed=SeedRef(f"G row {i + 1} of eq. 5.8", "eq. 5.8"),
                seed_formula=lambda i=i: _gravity_row(c.seed_G, i),
                tol=1e-12,
                analytic_label="G read off the Kane forcing",
                numeric_label="-(Lagrange forcing) at zero rates",
            )
        )

    # --- heelstrike (5.13)-(5.17) -------------------------------------------------------------
    for i, j in ((0, 0), (0, 1), (1, 0), (1, 1)):
        add(
            Claim(
                f"T{i + 1}{j + 1}",
                f"heelstrike matrix T{i + 1}{j + 1} (eq. 5.17) at the sample point on the guard",
                analytic=lambda i=i, j=j: _num(c.T[i, j]),
                numeric=lambda i=i, j=j: _t_impulse_entry(i, j),
                seed=SeedRef(f"T{i + 1}{j + 1} of eq. 5.17", "eq. 5.17"),
                seed_formula=lambda i=i, j=j: _num(c.seed_T[i, j]),
                seed_wrong=True,
                tol=1e-12,
                analytic_label="angular momentum about C and B (eqs 5.13-5.14)",
                numeric_label="impulse-momentum, extended coordinates",
                note="the printed (5.17) matches neither derivation (OCR damage or typos); see docs/seed_errors.md",
            )
        )
    add(
        Claim(
            "energy_between_heelstrikes",
            "energy drift over one swing phase of the Fig. 5.5 gait (generated C flow)",
            analytic=lambda: 0.0,
            numeric=energy_drift,
            tol=1e-10,
            analytic_label="conservative swing phase",
            numeric_label="generated C, rtol 1e-13",
        )
    )

    # --- Fig. 5.5 gait ---------------------------------------------------------------------------
    for k, (name, printed) in enumerate((("theta_st", "-0.1847"), ("omega_st", "0.2080"), ("omega_sw", "-0.0220"))):
        add(
            Claim(
                f"fig5_5_{name}",
                f"Fig. 5.5 gait {name} just after heelstrike, at slope pi/350 (the caption's 0.0090 is pi/350 "
                "rounded: see fig5_5_caption_slope)",
                analytic=lambda k=k: float(scipy_gait(fig55()).section[k]),
                numeric=lambda k=k: float(c_gait(fig55()).section[k]),
                seed=SeedRef(printed, "Fig. 5.5 caption, q*"),
                tol=1e-9,
                analytic_label=SCIPY,
                numeric_label=C_FD,
            )
        )
    add(
        Claim(
            "fig5_5_theta_sw",
            "Fig. 5.5 gait theta_sw just after heelstrike = pi - 2 theta_st (eq. 5.10)",
            analytic=lambda: float(scipy_gait(fig55()).state[1]),
            numeric=lambda: math.pi - 2 * float(c_gait(fig55()).section[0]),
            seed=SeedRef("3.5110", "Fig. 5.5 caption, q*"),
            tol=1e-9,
            analytic_label=SCIPY,
            numeric_label=C_FD,
        )
    )
    add(
        Claim(
            "fig5_5_period",
            "Fig. 5.5 step period tau* at slope pi/350",
            analytic=lambda: scipy_gait(fig55()).period,
            numeric=lambda: c_gait(fig55()).period,
            seed=SeedRef("3.278", "Fig. 5.5 caption"),
            tol=1e-9,
            analytic_label=SCIPY,
            numeric_label=C_FD,
        )
    )
    add(
        Claim(
            "fig5_5_sigma_max",
            "Fig. 5.5 largest multiplier modulus |sigma_max| at slope pi/350",
            analytic=lambda: scipy_gait(fig55()).fixed_point.spectral_radius,
            numeric=lambda: c_gait(fig55()).spectral_radius,
            seed=SeedRef("0.1611", "Fig. 5.5 caption"),
            seed_wrong=True,
            tol=1e-7,
            analytic_label=SCIPY,
            numeric_label=C_FD,
            note="0.1763 (0.1765 at slope 0.009); the seed's forward differences of step 1e-4 give 0.1720",
        )
    )
    add(
        Claim(
            "fig5_5_caption_slope",
            "Fig. 5.5 theta_st* at the caption's slope 0.0090 (the printed q* is the gait at pi/350)",
            analytic=lambda: float(scipy_gait(fig55(0.009)).section[0]),
            numeric=lambda: float(c_gait(fig55(0.009)).section[0]),
            seed=SeedRef("-0.1847", "Fig. 5.5 caption, q* with alpha = 0.0090"),
            seed_wrong=True,
            tol=1e-9,
            analytic_label=SCIPY,
            numeric_label=C_FD,
        )
    )

    # --- Table 5.1 (slope pi/350, x = -0.001) ------------------------------------------------------
    for k, printed in enumerate(("-0.9607", "0.2482", "-0.0099")):
        add(
            Claim(
                f"table5_1_sigma{k + 1}",
                f"Table 5.1 multiplier {k + 1} (by modulus) at slope pi/350, I = 0.0827, x = -0.001, z = 0.878",
                analytic=lambda k=k: _sorted_real(scipy_gait(st.BASE).fixed_point.multipliers)[k],
                numeric=lambda k=k: _sorted_real(c_gait(st.BASE).multipliers)[k],
                seed=SeedRef(printed, "Table 5.1"),
                seed_wrong=True,
                tol=1e-7,
                analytic_label=SCIPY,
                numeric_label=C_FD,
                note="ours -0.7143, 0.2256, -0.0173: the same pattern (one large negative, one positive, one "
                "small negative) but other values; |sigma| grows fast with x here (0.18 at x = 0)",
            )
        )

    # --- Fig. 5.9: root locus in x, and where the gaits end -------------------------------------------
    add(
        Claim(
            "fig5_9_coalescence",
            "Fig. 5.9: the two negative real multipliers coalesce near -0.1 as x rises, then turn complex",
            analytic=coalescence,
            seed=SeedRef("-0.1", "Fig. 5.9 caption (sigma ~ -0.1)"),
            analytic_label="continuation in x (generated C)",
        )
    )
    add(
        Claim(
            "fig5_9_fold_x",
            "Fig. 5.9: the gait family ends at a fold in x (no gait beyond it)",
            analytic=lambda: float(fold_x().lam),
            seed=SeedRef("0.00105", "Fig. 5.9 caption: no periodic solutions found for x >= 0.00105"),
            seed_wrong=True,
            analytic_label="pseudo-arclength continuation, fold located by secant on the arclength",
            note="the fold is at x = 0.000981 < 0.001: the seed's bound holds, but its root locus to x = 0.001 "
            "passes the end of the family",
        )
    )
    add(
        Claim(
            "fig5_9_fold_multiplier",
            "at the fold in x one multiplier is +1",
            analytic=lambda: 1.0,
            numeric=fold_multiplier,
            tol=1e-5,
            analytic_label="a fold of fixed points",
            numeric_label=SCIPY,
        )
    )

    # --- Figs 5.6-5.10: trends at the base point ---------------------------------------------------
    trends = (
        (
            "fig5_6",
            "inertia",
            "sigma_max",
            "increases",
            "Fig. 5.6 / Sec. 5.4: increasing I increases the maximum eigenvalue",
        ),
        ("fig5_6", "inertia", "period", "increases", "Fig. 5.6 / Sec. 5.4: ... the step period"),
        ("fig5_6", "inertia", "theta", "increases", "Fig. 5.6 / Sec. 5.4: ... and the stance leg angle"),
        (
            "fig5_8",
            "x",
            "sigma_max",
            "increases",
            "Fig. 5.8 / Sec. 5.4: offsetting the centre of mass (here aft) increases sigma",
        ),
        ("fig5_8", "x", "theta", "decreases", "Fig. 5.8 / Sec. 5.4: ... while the stance angle decreases"),
        (
            "fig5_8",
            "x",
            "period",
            "increases",
            "Fig. 5.8 / Sec. 5.4: the step period increases if it is moved backward",
        ),
        ("fig5_10", "slope", "sigma_max", "increases", "Fig. 5.10 / Sec. 5.4: sigma increases with the slope"),
        ("fig5_10", "slope", "period", "increases", "Fig. 5.10 / Sec. 5.4: the step period increases with slope"),
        ("fig5_10", "slope", "theta", "increases", "Fig. 5.10 / Sec. 5.4: the stance angle increases with slope"),
    )
    for fig, param, quantity, printed, place in trends:
        add(
            Claim(
                f"{fig}_{quantity}_vs_{param}",
                f"{place.split(':')[0]}: {quantity} as |{param}| grows from the base point (pi/350, 0.0827, "
                "-0.001, 0.878)",
                analytic=lambda p=param, q=quantity: local_trend(p, q, "c"),
                numeric=lambda p=param, q=quantity: local_trend(p, q, "scipy"),
                seed=SeedRef(printed, place),
                seed_wrong=_trend_wrong(fig, quantity),
                analytic_label=C_FD,
                numeric_label=SCIPY,
            )
        )
    add(
        Claim(
            "fig5_7_loses_stability",
            "Fig. 5.7: raising z destabilizes the gait near the hip: period doubling at z (x = -0.001)",
            analytic=lambda: float(_pd_on("z", 0.5, 0.97).lam),
            analytic_label="continuation in z, located by secant (generated C)",
            note="the family stays unstable up to z ~ 0.978 where it ends; the seed's re-stabilization very "
            "close to the hip is not on this family",
        )
    )
    add(
        Claim(
            "fig5_7_pd_multiplier",
            "at that period doubling one multiplier is -1",
            analytic=lambda: -1.0,
            numeric=lambda: _pd_multiplier("z", 0.5, 0.97),
            tol=1e-5,
            analytic_label="a period doubling",
            numeric_label=SCIPY,
        )
    )

    # --- Fig. 5.11: double-swing and single-swing gaits ----------------------------------------------
    for label, s0, printed, period, sigma, wrong in (
        ("double", w.GAIT_FIG_5_11_DOUBLE, ("-0.1924", "0.2043", "-0.3061"), "4.0059", "0.3503", (True, True)),
        ("single", w.GAIT_FIG_5_11_SINGLE, ("-0.1255", "0.2615", "-0.1641"), "1.0271", "0.8668", (True, True)),
    ):
        for k, name in enumerate(("theta_st", "omega_st", "omega_sw")):
            add(
                Claim(
                    f"fig5_11_{label}_{name}",
                    f"Fig. 5.11 {label}-swing gait {name} (I = 0.0001922, z = 0.998)",
                    analytic=lambda k=k, s0=s0: float(scipy_gait(st.FIG_5_11, s0).section[k]),
                    numeric=lambda k=k, s0=s0: float(c_gait(st.FIG_5_11, s0).section[k]),
                    seed=SeedRef(printed[k], "Fig. 5.11 caption, q*"),
                    tol=1e-9,
                    analytic_label=SCIPY,
                    numeric_label=C_FD,
                )
            )
        add(
            Claim(
                f"fig5_11_{label}_period",
                f"Fig. 5.11 {label}-swing gait step period",
                analytic=lambda s0=s0: scipy_gait(st.FIG_5_11, s0).period,
                numeric=lambda s0=s0: c_gait(st.FIG_5_11, s0).period,
                seed=SeedRef(period, "Fig. 5.11 caption"),
                seed_wrong=wrong[0],
                tol=1e-9,
                analytic_label=SCIPY,
                numeric_label=C_FD,
                note={
                    "double": "3.00566: the printed 4.0059 has its leading digit wrong",
                    "single": "1.027049: the last printed digit is one off",
                }[label],
            )
        )
        add(
            Claim(
                f"fig5_11_{label}_sigma_max",
                f"Fig. 5.11 {label}-swing gait |sigma_max|",
                analytic=lambda s0=s0: scipy_gait(st.FIG_5_11, s0).fixed_point.spectral_radius,
                numeric=lambda s0=s0: c_gait(st.FIG_5_11, s0).spectral_radius,
                seed=SeedRef(sigma, "Fig. 5.11 caption"),
                seed_wrong=wrong[1],
                tol=1e-7,
                analytic_label=SCIPY,
                numeric_label=C_FD,
            )
        )
    return out


def _trend_wrong(fig: str, quantity: str) -> bool:
    """Trends the computation contradicts at the base point (docs/seed_errors.md, ch. 5)."""
    return (fig, quantity) in {("fig5_10", "period")}
