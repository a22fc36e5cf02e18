"""Claims of Coleman 1998, chapter 2 and appendix C (2D rimless wheel).

Defaults are the seed's canonical case 2J = 0.5, n = 6. Analytic values come from the closed forms
pdtk derived (:mod:`pdtk.derivations.rimless_wheel_2d`); numeric values integrate the equations of
motion (:mod:`pdtk.studies.rimless_wheel_2d`): scipy for fixed points, multipliers and periods,
the generated simulator for bisections and long orbits. Seed errors are documented in
``docs/seed_errors.md``; the claims marked ``seed_wrong`` confirm them.
"""

from __future__ import annotations

import functools
import math

import mpmath
import sympy as sp

from pdtk.claims import Claim
from pdtk.derivations import rimless_wheel_2d as rw
from pdtk.derivations.params import SeedRef
from pdtk.perturbation import Series, expand, expand_integral, observed_order, solve_implicit
from pdtk.studies import rimless_wheel_2d as st

PI = math.pi
P = st.params
SCIPY = "scipy DOP853, Newton on the section map"
SIM = "generated simulator (C), bisection on the outcome"


@functools.cache
def cf() -> rw.ClosedForms:
    return rw.closed_forms()


def ev(expr, prm, **extra) -> float:
    return float(cf().evaluate(expr, prm, **extra))


def z_lc(prm) -> float:
    return ev(cf().z_lc, prm)


@functools.cache
def lc_numeric(n: int, slope: float, inertia: float = 0.5):
    prm = P(n, slope, inertia)
    return st.fixed_point(prm, z_lc(prm) * 1.3)


@functools.cache
def lc_closed(n: int, slope: float, inertia: float = 0.5) -> dict:
    with mpmath.workdps(30):
        return {k: float(v) for k, v in cf().limit_cycle(P(n, slope, inertia), 20).items()}


@functools.cache
def lc_kin(n: int, slope: float, inertia: float = 0.5) -> dict:
    prm = P(n, slope, inertia)
    return st.limit_cycle_kinematics(prm, float(lc_numeric(n, slope, inertia).section[0]))


def alpha_c_closed(n: int, inertia: float, digits: int = 30):
    with mpmath.workdps(digits + 5):
        return cf().alpha_c(P(n, 0.1, inertia), digits)


@functools.cache
def zeta_series():
    """Series in zeta = 1/n with lambda2 = 1/(2J+1) as the inertia parameter."""
    c = cf()
    zeta, lam2 = sp.Symbol("zeta", positive=True), sp.Symbol("lambda2", positive=True)
    sub = {rw.n: 1 / zeta, rw.J2: 1 / lam2 - 1}
    mu = expand(sp.simplify(c.mu.subs(sub)), zeta, 7)
    z_star = expand(sp.simplify(c.z_lc.subs(sub)), zeta, 4)
    a_c = solve_implicit(sp.simplify(c.g_seed.subs(sub)), rw.alpha, zeta, 8)
    # period (eq. 2.61) as a Puiseux series: integrand expanded in zeta, integrated term by term
    th = sp.Symbol("theta_s")
    integrand = 1 / sp.sqrt(sp.simplify(c.z_lc.subs(sub)) + 2 * lam2 * (sp.cos(rw.alpha - sp.pi * zeta) - sp.cos(th)))
    period = expand_integral(
        integrand, th, rw.alpha - sp.pi * zeta, rw.alpha + sp.pi * zeta, zeta, sp.Rational(15, 2), q=2
    )
    mu_hi = expand(sp.simplify(c.mu.subs(sub)), zeta, 9)
    z_hi = expand(sp.simplify(c.z_lc.subs(sub)), zeta, 6)
    v_avg = Series.exact(2 * sp.pi * zeta, zeta) / period  # eq. 2.63
    vdot = (Series.exact(sp.Integer(1), zeta) - mu_hi) / mu_hi * z_hi ** sp.Rational(1, 2) / period  # eq. 2.64
    return {
        "zeta": zeta,
        "lambda2": lam2,
        "mu": mu,
        "z_lc": z_star,
        "alpha_c": a_c,
        "period": period,
        "v_avg": v_avg,
        "vdot_avg": vdot,
    }


def claims() -> list[Claim]:
    c = cf()
    out: list[Claim] = []
    add = out.append
    p15, p4, p_c = P(6, PI / 15), P(6, PI / 4), P(6, PI / 6)
    mu = c.mu

    # --- the model --------------------------------------------------------------------------
    add(
        Claim(
            "mu_impulse",
            "collision ratio mu at n = 7, 2J = 0.3: angular momentum about B vs "
            "impulse-momentum in extended coordinates",
            analytic=lambda: ev(mu, P(7, 0.1, 0.3)),
            numeric=lambda: _mu_impulse(P(7, 0.1, 0.3)),
            analytic_label="eqs 2.5-2.7 derived",
            numeric_label="numpy solve of M_e, J_c system",
            tol=1e-14,
        )
    )
    add(
        Claim(
            "mu_formula",
            "collision ratio mu at n = 6, 2J = 0.5 (eq. 2.8)",
            analytic=lambda: ev(mu, p15),
            numeric=lambda: _mu_impulse(p15),
            seed=SeedRef("2/3", "eq. 2.8: (2J + cos(2pi/n))/(2J + 1)"),
            tol=1e-14,
        )
    )
    add(
        Claim(
            "interval_low",
            "stance interval I, lower end alpha - pi/n at alpha = pi/15",
            analytic=lambda: ev(c.theta_post, p15),
            numeric=lambda: _post_collision_theta(p15),
            seed=SeedRef("-0.3142", "Fig. 2.5 caption"),
            numeric_label="theta after a simulated collision",
        )
    )
    add(
        Claim(
            "interval_high",
            "stance interval I, upper end alpha + pi/n at alpha = pi/15",
            analytic=lambda: ev(c.theta_pre, p15),
            numeric=lambda: _pre_collision_theta(p15),
            seed=SeedRef("0.733", "Fig. 2.5 caption"),
            numeric_label="theta at a simulated collision",
        )
    )

    # --- separatrices, return map -------------------------------------------------------------
    add(
        Claim(
            "dn_theta_dot",
            "downhill separatrix speed dn theta' at alpha = pi/15 (eq. 2.17)",
            analytic=lambda: ev(c.dn_theta_dot, p15),
            numeric=lambda: st.separatrix_speed(p15),
            seed=SeedRef("0.255", "Fig. 2.9 caption"),
            tol=1e-9,
            numeric_label=SIM,
        )
    )
    add(
        Claim(
            "up_theta_dot",
            "uphill separatrix speed up theta' at alpha = pi/15 (eq. 2.18)",
            analytic=lambda: ev(c.up_theta_dot, p15),
            numeric=lambda: st.separatrix_speed(p15, False),
            seed=SeedRef("-0.585", "Fig. 2.9 caption"),
            tol=1e-9,
            numeric_label=SIM,
        )
    )
    add(
        Claim(
            "dn_z",
            "dn z at alpha = pi/15 (eq. 2.21)",
            analytic=lambda: ev(c.dn_z, p15),
            numeric=lambda: st.separatrix_speed(p15) ** 2,
            seed=SeedRef("0.0653", "Fig. 2.26 caption"),
            tol=1e-9,
            numeric_label=SIM,
        )
    )
    add(
        Claim(
            "up_z",
            "up z at alpha = pi/15 (eq. 2.21)",
            analytic=lambda: ev(c.up_z, p15),
            numeric=lambda: -(st.separatrix_speed(p15, False) ** 2),
            tol=1e-9,
            numeric_label=SIM,
        )
    )
    add(
        Claim(
            "up_z_at_pi_over_n",
            "up z at alpha = pi/n: -4 lambda^2 sin^2(pi/n) (Sec. 2.6.3)",
            analytic=lambda: ev(c.up_z, p_c),
            numeric=lambda: -(st.separatrix_speed(p_c, False) ** 2),
            seed=SeedRef("-0.6667", "Sec. 2.6.3: -4 lambda^2 sin^2(pi/n) = -2/3"),
            tol=1e-9,
        )
    )
    add(
        Claim(
            "fig_2_10b_caption",
            "Fig. 2.10(b) caption: up z = -sqrt(4 lambda^2 sin^2(pi/n)) at alpha = pi/n",
            analytic=lambda: ev(c.up_z, p_c),
            numeric=lambda: -(st.separatrix_speed(p_c, False) ** 2),
            seed=SeedRef("-0.8165", "Fig. 2.10(b) caption (a square root too many)"),
            seed_wrong=True,
            tol=1e-9,
            note="docs/seed_errors.md #4",
        )
    )
    for z0, expect in ((0.09, "pass"), (0.0484, "rock")):
        add(
            Claim(
                f"first_return_{z0}",
                f"P(z0) for z0 = {z0} (Fig. 2.6/2.9 start theta' = {math.sqrt(z0):.2f})",
                analytic=lambda z0=z0: ev(c.return_map, p15, z=z0),
                numeric=lambda z0=z0: st.step(p15, z0),
                tol=1e-9,
                numeric_label="generated simulator",
                note=f"{expect} branch of eq. 2.25",
            )
        )
    for z0 in (-0.09, -0.36, -0.81):
        add(
            Claim(
                f"steep_reversal_{z0}",
                f"alpha = pi/4 > pi/n, uphill start z0 = {z0}: the wheel turns back, P = -mu^2 z",
                analytic=lambda z0=z0: ev(c.return_map, p4, z=z0),
                numeric=lambda z0=z0: st.step(p4, z0),
                seed=SeedRef("mu^2 (z + c) for all z when alpha > pi/n", "eq. 2.25 branch (1)"),
                seed_formula=lambda z0=z0: ev(c.branch_pass, p4, z=z0),
                seed_wrong=True,
                tol=1e-9,
                note="docs/seed_errors.md #1 (FLAG-1)",
            )
        )
    add(
        Claim(
            "steep_pass",
            "alpha = pi/4, z0 = -1.44 passes uphill: branch (1) holds there",
            analytic=lambda: ev(c.return_map, p4, z=-1.44),
            numeric=lambda: st.step(p4, -1.44),
            seed=SeedRef("mu^2 (z + c)", "eq. 2.25 branch (1)"),
            seed_formula=lambda: _seed_branch_1(p4, -1.44),
            tol=1e-9,
        )
    )
    add(
        Claim(
            "dz_dtau",
            "rate of z = theta'^2 along a flight: 2 lambda^2 sqrt|z| sin(theta) (eq. 2.22)",
            analytic=lambda: _dz_dtau_formula(p15, 2.0),
            numeric=lambda: st.dz_dtau(p15, 0.3)[0],
            seed=SeedRef("lambda^2 sqrt|z| sin(theta)", "eq. 2.22"),
            seed_formula=lambda: _dz_dtau_formula(p15, 1.0),
            seed_wrong=True,
            tol=1e-7,
            note="docs/seed_errors.md #2; numeric by central differences (h = 1e-4, error ~1e-9)",
        )
    )

    # --- fixed points and multipliers ----------------------------------------------------------
    add(
        Claim(
            "lc_z_pi15",
            "limit cycle lc z* at alpha = pi/15 (eq. 2.26)",
            analytic=lambda: z_lc(p15),
            numeric=lambda: float(lc_numeric(6, PI / 15).section[0]),
            seed=SeedRef("0.2218", "Fig. 2.23 caption"),
            numeric_label=SCIPY,
        )
    )
    add(
        Claim(
            "lc_z_pi15_fig226",
            "lc z* = (16/15) sin(pi/15) (Fig. 2.26)",
            analytic=lambda: z_lc(p15),
            numeric=lambda: 16 / 15 * math.sin(PI / 15),
            seed=SeedRef("0.222", "Fig. 2.26 caption"),
            numeric_label="the caption's closed form",
            tol=1e-14,
        )
    )
    add(
        Claim(
            "lc_z_pi4",
            "limit cycle lc z* at alpha = pi/4 (eq. 2.26)",
            analytic=lambda: z_lc(p4),
            numeric=lambda: float(lc_numeric(6, PI / 4).section[0]),
            seed=SeedRef("0.7542", "Figs 2.24-2.25"),
            numeric_label=SCIPY,
        )
    )
    add(
        Claim(
            "lc_multiplier",
            "multiplier of the limit cycle = mu^2 (eq. 2.27), n = 6, alpha = pi/15",
            analytic=lambda: ev(c.multiplier_lc, p15),
            numeric=lambda: float(lc_numeric(6, PI / 15).fixed_point.multipliers[0].real),
            seed=SeedRef("0.4444", "eq. 2.27 with mu = 2/3"),
            numeric_label="variational equations + saltation",
        )
    )
    add(
        Claim(
            "lc_multiplier_n7",
            "multiplier of the limit cycle = mu^2, n = 7, 2J = 0.3, alpha = 0.3",
            analytic=lambda: ev(c.multiplier_lc, P(7, 0.3, 0.3)),
            numeric=lambda: float(lc_numeric(7, 0.3, 0.3).fixed_point.multipliers[0].real),
            numeric_label="variational equations + saltation",
        )
    )
    add(
        Claim(
            "stop_multiplier",
            "multiplier of the stop = -mu^2 (eq. 2.27)",
            analytic=lambda: ev(c.multiplier_stop, p15),
            numeric=lambda: _stop_multiplier(p15),
            seed=SeedRef("-0.4444", "eq. 2.27 with mu = 2/3"),
            numeric_label="central differences of the simulated map at z = 0",
            tol=1e-8,
        )
    )
    add(
        Claim(
            "stop_rate_sign",
            "approach to the stop alternates: Delta z_k = (-mu^2)^k Delta z_0 (eq. 2.48 says mu^2k)",
            analytic=lambda: ev(c.multiplier_stop, p15),
            numeric=lambda: _stop_multiplier(p15),
            seed=SeedRef("0.4444", "eq. 2.48 applied to the stop"),
            seed_wrong=True,
            tol=1e-8,
            note="docs/seed_errors.md #16",
        )
    )

    # --- critical slope --------------------------------------------------------------------------
    add(
        Claim(
            "g_matches_seed",
            "derived existence function equals eq. 2.29 (sympy difference)",
            analytic=lambda: float(sp.simplify(c.g - c.g_seed) != 0),
            numeric=lambda: 0.0,
            tol=0.0,
            analytic_label="1 if the expressions differ",
            numeric_label="expected 0",
        )
    )
    add(
        Claim(
            "alpha_c_n6",
            "critical slope alpha_c, n = 6 (root of eq. 2.29)",
            analytic=lambda: alpha_c_closed(6, 0.5),
            numeric=lambda: st.alpha_c(6, 0.5),
            seed=SeedRef("0.107", "Sec. 2.8 and Fig. 2.27"),
            numeric_label="simulated P(dn z+) = dn z",
            tol=2e-9,
        )
    )
    add(
        Claim(
            "alpha_c_30_digits",
            "alpha_c(n = 6, 2J = 0.5) to 30 digits: residual of g at the root",
            analytic=lambda: _g_residual(6, 0.5),
            numeric=lambda: 0.0,
            tol=1e-30,
            analytic_label="|g(alpha_c)| with mpmath at 40 digits",
        )
    )
    for nv, j2, seed in ((3, 0.5, "pi/3"), (4, 0.0, "pi/4")):
        add(
            Claim(
                f"alpha_c_mu0_n{nv}",
                f"mu = 0 (n = {nv}, 2J = {j2}): alpha_c = pi/n (Sec. 2.6.3)",
                analytic=lambda nv=nv, j2=j2: alpha_c_closed(nv, j2),
                seed=SeedRef(seed, "Sec. 2.6.3"),
                seed_tol=1e-15,
            )
        )
        add(
            Claim(
                f"dead_stop_n{nv}",
                f"mu = 0 (n = {nv}, 2J = {j2}): one collision stops the wheel (behaviors 10, 11)",
                analytic=lambda: 0.0,
                numeric=lambda nv=nv, j2=j2: max(abs(st.step(P(nv, 0.2, j2), z)) for z in (2.0, 0.5, -1.0)),
                analytic_label="P(z) = 0",
                numeric_label="max |P(z)| over z in {2, 0.5, -1}",
                tol=1e-12,
            )
        )
    add(
        Claim(
            "mu_negative_n3",
            "n = 3, 2J = 0: mu = (2J - 1/2)/(2J + 1) = -0.5 (Sec. 2.6.3)",
            analytic=lambda: ev(mu, P(3, 0.1, 0.0)),
            numeric=lambda: _mu_impulse(P(3, 0.1, 0.0)),
            seed=SeedRef("-0.5", "Sec. 2.6.3"),
            tol=1e-14,
        )
    )
    add(
        Claim(
            "no_lc_at_0.053",
            "alpha = 0.053 < alpha_c: the orbit from z0 = 2 stops (Fig. 2.27)",
            analytic=lambda: c.basin(P(6, 0.053), 2.0),
            numeric=lambda: st.classify(P(6, 0.053), 2.0)[0],
            seed=SeedRef("stop", "Fig. 2.27 caption: no limit cycle at alpha = 0.053"),
        )
    )
    add(
        Claim(
            "lc_at_0.3083",
            "alpha = 0.3083: lc z* (a limit cycle exists, Fig. 2.27)",
            analytic=lambda: z_lc(P(6, 0.3083)),
            numeric=lambda: st.classify(P(6, 0.3083), 2.0)[1],
            numeric_label="iterated generated map from z0 = 2",
            tol=1e-9,
        )
    )
    for j2, row in ALPHA_C_TABLE.items():
        for nv in row:
            add(
                Claim(
                    f"alpha_c_table_2J{j2:g}_n{nv}",
                    f"alpha_c(n = {nv}, 2J = {j2:g}) (Fig. 2.16)",
                    analytic=lambda nv=nv, j2=j2: alpha_c_closed(nv, j2),
                    numeric=lambda nv=nv, j2=j2: st.alpha_c(nv, j2),
                    numeric_label="simulated P(dn z+) = dn z",
                    tol=2e-9,
                    rtol=1e-7,
                    slow=nv >= 20,
                )
            )

    # --- basins, special sequences ---------------------------------------------------------------
    for z0, seed, place in (
        (0.09, "limit_cycle", "Figs 2.6, 2.9: gamma_1 from (-0.314, 0.30)"),
        (0.0484, "stop", "Figs 2.6, 2.9: gamma_2 from (-0.314, 0.22) rocks"),
    ):
        add(
            Claim(
                f"basin_{z0}",
                f"alpha = pi/15, z0 = {z0}: final state",
                analytic=lambda z0=z0: c.basin(p15, z0),
                numeric=lambda z0=z0: st.classify(p15, z0)[0],
                seed=SeedRef(seed, place),
                numeric_label="iterated generated map",
            )
        )
    for a, z0, seed, place in (
        (PI / 50, 1.0, "stop", "Fig. 2.21 (behavior 3)"),
        (PI / 50, -0.1, "stop", "Fig. 2.22 (behavior 5)"),
        (PI / 15, -0.9, "limit_cycle", "Fig. 2.23 (behavior 6)"),
        (PI / 4, 0.0, "limit_cycle", "Fig. 2.24 (behavior 1)"),
        (PI / 4, 2.0, "limit_cycle", "Fig. 2.25 (behavior 2)"),
    ):
        add(
            Claim(
                f"behavior_{place.split()[1]}",
                f"alpha = {a:.4f}, z0 = {z0}: final state",
                analytic=lambda a=a, z0=z0: c.basin(P(6, a), z0),
                numeric=lambda a=a, z0=z0: st.classify(P(6, a), z0)[0],
                seed=SeedRef(seed, place),
                numeric_label="iterated generated map",
            )
        )
    add(
        Claim(
            "behavior_6_limit",
            "Fig. 2.23: limit reached from z0 = -0.9 at alpha = pi/15",
            analytic=lambda: z_lc(p15),
            numeric=lambda: st.classify(p15, -0.9)[1],
            seed=SeedRef("0.2218", "Fig. 2.23 caption"),
            tol=1e-9,
        )
    )
    add(
        Claim(
            "behavior_1_limit",
            "Fig. 2.24: limit reached from z0 = 0 at alpha = pi/4",
            analytic=lambda: z_lc(p4),
            numeric=lambda: st.classify(p4, 0.0)[1],
            seed=SeedRef("0.7542", "Fig. 2.24 caption"),
            tol=1e-9,
        )
    )
    add(
        Claim(
            "up_zbar",
            "up zbar = -dn z/mu^2 at alpha = pi/15 (App. C, item 3)",
            analytic=lambda: ev(c.up_zbar, p15),
            numeric=lambda: _preimage_of_dn(p15),
            numeric_label="z with P_sim(z) = dn z_sim",
            tol=1e-8,
        )
    )
    for m in (1, 2, 3):
        add(
            Claim(
                f"up_z_{m}",
                f"up z_{m}: P^{m}(up z_{m}) = up z at alpha = pi/15 (eq. C.10)",
                analytic=lambda m=m: ev(c.up_z_m, p15, m=m),
                numeric=lambda m=m: st.preimage(
                    p15, -(st.separatrix_speed(p15, False) ** 2), m, ev(c.up_z_m, p15, m=m) * 0.99
                ),
                numeric_label="secant on the simulated P^m",
                tol=1e-8,
                rtol=1e-9,
            )
        )
        add(
            Claim(
                f"up_zbar_{m}",
                f"up zbar_{m}: P^{m}(up zbar_{m}) = up zbar at alpha = pi/15 (eq. C.12)",
                analytic=lambda m=m: ev(c.up_zbar_m, p15, m=m),
                numeric=lambda m=m: st.preimage(p15, _preimage_of_dn(p15), m, ev(c.up_zbar_m, p15, m=m) * 0.99),
                numeric_label="secant on the simulated P^m",
                tol=1e-8,
                rtol=1e-9,
            )
        )
    pslow = P(6, PI / 50)
    add(
        Claim(
            "dn_z_2_c4",
            "dn z_2 at alpha = pi/50 < alpha_c: eq. C.4, first line",
            analytic=lambda: ev(c.dn_z_m, pslow, m=2),
            numeric=lambda: st.preimage(pslow, st.separatrix_speed(pslow) ** 2, 2, ev(c.dn_z_m, pslow, m=2) * 1.01),
            seed=SeedRef("dn z_1/mu^2 - c (1 + 1/mu^2)", "eq. C.4, first line"),
            seed_formula=lambda: _c4_first_line(pslow),
            seed_wrong=True,
            tol=1e-8,
            rtol=1e-9,
            note="docs/seed_errors.md #6",
        )
    )
    add(
        Claim(
            "dn_z_2_c4_second",
            "dn z_2 at alpha = pi/50: eq. C.4, second line (= C.8)",
            analytic=lambda: ev(c.dn_z_m, pslow, m=2),
            numeric=lambda: st.preimage(pslow, st.separatrix_speed(pslow) ** 2, 2, ev(c.dn_z_m, pslow, m=2) * 1.01),
            seed=SeedRef("dn z/mu^4 - c (1 + 1/mu^2)", "eq. C.4, second line"),
            seed_formula=lambda: _c4_second_line(pslow),
            seed_tol=1e-8,
            tol=1e-8,
            rtol=1e-9,
        )
    )
    add(
        Claim(
            "h_1_eq_2_43",
            "bounding curve h_1 (eq. 2.43) vs the up zbar_1 it is said to trace, alpha = pi/15",
            analytic=lambda: ev(c.up_zbar_m, p15, m=1),
            numeric=lambda: st.preimage(p15, _preimage_of_dn(p15), 1, ev(c.up_zbar_m, p15, m=1) * 0.99),
            seed=SeedRef("h_1(alpha)", "eqs 2.43-2.44"),
            seed_formula=lambda: _h_m(p15, 1),
            seed_wrong=True,
            tol=1e-8,
            note="docs/seed_errors.md #5",
        )
    )
    add(
        Claim(
            "f_1_eq_2_41",
            "bounding curve f_1 (eq. 2.41) vs the up z_1 it is said to trace, alpha = pi/15",
            analytic=lambda: ev(c.up_z_m, p15, m=1),
            numeric=lambda: st.preimage(p15, -(st.separatrix_speed(p15, False) ** 2), 1, ev(c.up_z_m, p15, m=1) * 0.99),
            seed=SeedRef("f_1(alpha)", "eqs 2.41-2.42"),
            seed_formula=lambda: _f_m(p15, 1),
            seed_wrong=True,
            tol=1e-8,
            note="docs/seed_errors.md #5",
        )
    )
    add(
        Claim(
            "table_2_2",
            "Table 2.2 at alpha = pi/15: outcome at the midpoints of the 9 bands down to up z_3",
            analytic=lambda: _table_2_2(closed=True),
            numeric=lambda: _table_2_2(closed=False),
            seed=SeedRef("lc,stop,lc,stop,lc,stop,lc,stop,lc", "Table 2.2 / eqs 2.33-2.34, rows for m = 1..3"),
            numeric_label="iterated generated map",
        )
    )

    # --- energy ------------------------------------------------------------------------------------
    add(
        Claim(
            "dKE_slope",
            "kinetic energy lost per collision / |z|: (1 - mu^2)/(2 lambda^2 mu^2) (eq. 2.49)",
            analytic=lambda: ev(c.dKE / sp.Abs(rw.z), p15, z=0.5),
            numeric=lambda: _dke_slope(p15, 0.5),
            seed=SeedRef("0.9375", "Fig. 2.26 caption"),
            numeric_label="simulated collision, energy kernel",
        )
    )
    add(
        Claim(
            "dPE",
            "potential energy released per step 2 sin(alpha) sin(pi/n) at alpha = pi/15 (eq. 2.50)",
            analytic=lambda: ev(c.dPE, p15),
            numeric=lambda: st.collision_energy(p15, 0.5)[1],
            seed=SeedRef("0.2079", "Fig. 2.26 caption"),
            numeric_label="simulated flight, energy kernel",
        )
    )
    for nv in (6, 10, 75, 200):
        add(
            Claim(
                f"xi_star_n{nv}",
                f"energy loss per revolution per unit perimeter at the limit cycle, n = {nv} (eq. 2.60)",
                analytic=lambda: math.sin(PI / 15),
                numeric=lambda nv=nv: _xi_at_lc(nv),
                seed=SeedRef("0.2079", "Fig. 2.28 caption"),
                tol=1e-8,
                numeric_label="n simulated collisions",
            )
        )
    add(
        Claim(
            "xi_eq_2_57",
            "xi after one revolution from z0 = 1, n = 10, alpha = pi/15 (eq. 2.57)",
            analytic=lambda: _xi_257(10, 1.0),
            numeric=lambda: st.energy_loss_per_revolution(P(10, PI / 15), 1.0),
            tol=1e-9,
            numeric_label="n simulated collisions",
        )
    )
    add(
        Claim(
            "xi_eq_2_60_printed",
            "xi* as printed on the second line of eq. 2.60 (n (lc z*)^2), n = 6",
            analytic=lambda: math.sin(PI / 15),
            numeric=lambda: _xi_at_lc(6),
            seed=SeedRef("(1-mu^2)/(4 lambda^2 mu^2 n sin(pi/n)) n (lc z*)^2", "eq. 2.60, second line"),
            seed_formula=lambda: _xi_260_printed(6),
            seed_wrong=True,
            tol=1e-8,
            note="docs/seed_errors.md #13",
        )
    )
    add(
        Claim(
            "xi_large_n_seed",
            "large-n xi from z0 = 1 at n = 2000 (eq. 2.59 truncation)",
            analytic=lambda: _xi_257(2000, 1.0),
            numeric=lambda: st.energy_loss_per_revolution(P(2000, PI / 15), 1.0),
            seed=SeedRef("(pi/n)^2 (z0/sin(pi/n) + 4 lambda^2 sin alpha)", "eq. 2.59"),
            seed_formula=lambda: _xi_259(2000, 1.0),
            seed_wrong=True,
            tol=1e-10,
            rtol=1e-7,
            slow=True,
            note="docs/seed_errors.md #12",
        )
    )
    add(
        Claim(
            "xi_large_n_order",
            "corrected xi ~ (pi/n) z0 + 2 pi^2 lambda^2 sin(alpha)/n: error order in 1/n",
            analytic=lambda: 2.0,
            numeric=lambda: _xi_asymptotic_order(),
            tol=0.02,
            analytic_label="O(n^-2) error (next term)",
            numeric_label="fit over n = 1e3..8e3 of eq. 2.57",
        )
    )

    # --- speeds ------------------------------------------------------------------------------------
    for nv, a, label in (
        (6, PI / 15, "6_pi15"),
        (6, PI / 4, "6_pi4"),
        (10, PI / 15, "10_pi15"),
        (16, 2 / 16, "16_2over16"),
        (200, PI / 15, "200_pi15"),
    ):
        add(
            Claim(
                f"period_{label}",
                f"time between collisions at the limit cycle, n = {nv}, alpha = {a:.4f} (eq. 2.61)",
                analytic=lambda nv=nv, a=a: lc_closed(nv, a)["period"],
                numeric=lambda nv=nv, a=a: lc_numeric(nv, a).period,
                tol=1e-9,
                numeric_label=SCIPY,
            )
        )
        add(
            Claim(
                f"v_avg_{label}",
                f"average speed (2 pi/n)/dtau at the limit cycle, n = {nv}, alpha = {a:.4f} (eq. 2.63)",
                analytic=lambda nv=nv, a=a: lc_closed(nv, a)["v_avg"],
                numeric=lambda nv=nv, a=a: lc_kin(nv, a)["v_avg"],
                tol=1e-9,
                numeric_label=SCIPY,
            )
        )
    add(
        Claim(
            "vdot_avg_net",
            "average acceleration, eq. 2.64 as evaluated (net change), n = 6, alpha = pi/15",
            analytic=lambda: lc_closed(6, PI / 15)["vdot_avg"],
            numeric=lambda: lc_kin(6, PI / 15)["vdot_avg"],
            tol=1e-9,
        )
    )
    add(
        Claim(
            "vdot_avg_abs",
            "mean |theta''| over a step (eq. 2.64 writes integral |dtheta'/dtau|), n = 6, alpha = pi/15",
            analytic=lambda: lc_closed(6, PI / 15)["mean_abs_accel"],
            numeric=lambda: lc_kin(6, PI / 15)["mean_abs_accel"],
            seed=SeedRef("0.105876", "eq. 2.64 (net change, as evaluated)"),
            seed_wrong=True,
            seed_tol=1e-6,
            tol=1e-9,
            note="docs/seed_errors.md #14",
        )
    )
    add(
        Claim(
            "vdot_limit",
            "vdot_avg -> lambda^2 sin(alpha) as n -> infinity, alpha = pi/7 (Sec. 2.11)",
            analytic=lambda: 2 / 3 * math.sin(PI / 7),
            numeric=_vdot_extrapolated,
            seed=SeedRef("0.2893", "Fig. 2.31 caption and Sec. 2.11"),
            tol=1e-6,
            numeric_label="simulated cycles at n = 400, 800, Richardson in 1/n^2",
        )
    )

    # --- perturbation: zeta = 1/n ---------------------------------------------------------------
    add(
        Claim(
            "mu_series_zeta2",
            "mu ~ 1 + c2 zeta^2: coefficient c2 = -2 pi^2 lambda^2 at lambda^2 = 2/3",
            analytic=lambda: float(
                zeta_series()["mu"].coefficient(2).subs(zeta_series()["lambda2"], sp.Rational(2, 3))
            ),
            numeric=lambda: _fit_mu_coefficient(),
            seed=SeedRef("-(lambda^2/2)(2 pi)^2", "eq. 2.58"),
            seed_formula=lambda: -(2 / 3) / 2 * (2 * PI) ** 2,
            tol=1e-5,
            numeric_label="(mu(n) - 1) n^2 at n = 1e5 (exact mu)",
        )
    )
    add(
        Claim(
            "mu_series_eq_4_29",
            "mu ~ 1 - 4 lambda^2 pi^2/n^2 as printed in eq. 4.29",
            analytic=lambda: float(
                zeta_series()["mu"].coefficient(2).subs(zeta_series()["lambda2"], sp.Rational(2, 3))
            ),
            numeric=lambda: _fit_mu_coefficient(),
            seed=SeedRef("-4 lambda^2 pi^2", "eq. 4.29 (Ch. 4)"),
            seed_formula=lambda: -4 * PI**2 * 2 / 3,
            seed_wrong=True,
            tol=1e-5,
            note="docs/seed_errors.md #21: that is mu^2",
        )
    )
    add(
        Claim(
            "mu_series_order",
            "mu series to O(zeta^7): truncation error shrinks as zeta^8",
            analytic=lambda: 8.0,
            numeric=lambda: _order(lambda nv: _mu_exact(nv), "mu", order=7),
            tol=0.05,
        )
    )
    add(
        Claim(
            "z_lc_series_order",
            "lc z* ~ sin(alpha)/(pi zeta) + ... to O(zeta^4): error shrinks as zeta^5",
            analytic=lambda: 5.0,
            numeric=lambda: _order(lambda nv: _zlc_exact(nv), "z_lc"),
            tol=0.05,
        )
    )
    add(
        Claim(
            "alpha_c_leading",
            "alpha_c ~ pi^3 lambda^2 / n^3: leading exponent from the Newton polygon",
            analytic=lambda: float(zeta_series()["alpha_c"].leading[0]),
            numeric=lambda: _alpha_c_slope(),
            seed=SeedRef("3", "eq. 4.29 gamma_c ~ lambda^2 pi^3/n^3"),
            tol=1e-3,
            numeric_label="slope of log alpha_c vs log n, n = 1000..8000",
        )
    )
    add(
        Claim(
            "alpha_c_order_sec_2_11",
            "order of alpha_c in 1/n as stated in Sec. 2.11",
            analytic=lambda: float(zeta_series()["alpha_c"].leading[0]),
            numeric=lambda: _alpha_c_slope(),
            seed=SeedRef("1.5", "Sec. 2.11 (before eq. 2.67): alpha_c ~ O(1/n^(3/2))"),
            seed_wrong=True,
            tol=1e-3,
            note="docs/seed_errors.md #15",
        )
    )
    add(
        Claim(
            "alpha_c_series_order",
            "alpha_c series to O(zeta^8): error shrinks as zeta^9",
            analytic=lambda: 9.0,
            numeric=lambda: _order(lambda nv: alpha_c_closed(nv, 0.5, 60), "alpha_c", ns=(100, 200, 400, 800)),
            tol=0.1,
        )
    )
    add(
        Claim(
            "alpha_c_linear_limit",
            "linear alpha_c (eq. 2.80) / exact alpha_c -> 1: error order in 1/n",
            analytic=lambda: 2.0,
            numeric=_linear_alpha_c_order,
            tol=0.05,
            analytic_label="ratio - 1 = O(zeta^2) from the series",
        )
    )
    add(
        Claim(
            "v_avg_leading",
            "v_avg ~ sqrt(n sin(alpha)/pi) (eq. 2.66): ratio at n = 2000, alpha = pi/7",
            analytic=lambda: 1.0,
            numeric=lambda: lc_closed(2000, PI / 7)["v_avg"] / math.sqrt(2000 * math.sin(PI / 7) / PI),
            tol=2e-3,
            numeric_label="closed-form cycle (quadrature)",
            slow=False,
        )
    )
    out += _cycle_linear_and_series_claims()
    return out


def _cycle_linear_and_series_claims() -> list[Claim]:
    """The limit-cycle table (guide §3, NL and LIN columns), eqs 2.51-2.52, and the zeta series of
    the period, v_avg and vdot_avg."""
    c = cf()
    out: list[Claim] = []
    add = out.append
    cases = (
        (6, PI / 15, "6_pi15"),
        (6, PI / 4, "6_pi4"),
        (10, PI / 15, "10_pi15"),
        (16, 2 / 16, "16_2over16"),
        (200, PI / 15, "200_pi15"),
    )
    for nv, a, label in cases:
        add(
            Claim(
                f"lc_z_{label}",
                f"limit cycle lc z*, n = {nv}, alpha = {a:.4f} (eq. 2.26)",
                analytic=lambda nv=nv, a=a: z_lc(P(nv, a)),
                numeric=lambda nv=nv, a=a: float(lc_numeric(nv, a).section[0]),
                numeric_label=SCIPY,
                rtol=1e-10,
            )
        )
        add(
            Claim(
                f"lc_theta_dot_{label}",
                f"limit cycle lc theta* = sqrt(lc z*), n = {nv}, alpha = {a:.4f}",
                analytic=lambda nv=nv, a=a: lc_closed(nv, a)["theta_dot"],
                numeric=lambda nv=nv, a=a: float(lc_numeric(nv, a).state[1]),
                numeric_label=SCIPY,
            )
        )
        add(
            Claim(
                f"vdot_avg_{label}",
                f"average acceleration (eq. 2.64), n = {nv}, alpha = {a:.4f}",
                analytic=lambda nv=nv, a=a: lc_closed(nv, a)["vdot_avg"],
                numeric=lambda nv=nv, a=a: lc_kin(nv, a)["vdot_avg"],
                numeric_label=SCIPY,
                rtol=1e-9,
            )
        )
    for nv, a, label in cases[:2] + cases[3:4]:
        add(
            Claim(
                f"linear_z_{label}",
                f"linear analysis: lc theta*^2 (eq. 2.76), n = {nv}, alpha = {a:.4f}",
                analytic=lambda nv=nv, a=a: ev(c.linear_z_lc, P(nv, a)),
                numeric=lambda nv=nv, a=a: float(
                    st.LINEAR.fixed_point(P(nv, a), ev(c.linear_z_lc, P(nv, a)) * 1.2).section[0]
                ),
                numeric_label="Newton on the simulated linearized map (theta'' = lambda^2 theta)",
            )
        )
        add(
            Claim(
                f"linear_period_{label}",
                f"linear analysis: time between collisions (eq. 2.72), n = {nv}, alpha = {a:.4f}",
                analytic=lambda nv=nv, a=a: ev(c.linear_period(c.linear_theta_dot_lc), P(nv, a)),
                numeric=lambda nv=nv, a=a: st.LINEAR.period(P(nv, a), ev(c.linear_z_lc, P(nv, a))),
                numeric_label="simulated linearized flight",
            )
        )
        add(
            Claim(
                f"linear_v_avg_{label}",
                f"linear analysis: average speed (eq. 2.78), n = {nv}, alpha = {a:.4f}",
                analytic=lambda nv=nv, a=a: 2 * PI / nv / ev(c.linear_period(c.linear_theta_dot_lc), P(nv, a)),
                numeric=lambda nv=nv, a=a: 2 * PI / nv / st.LINEAR.period(P(nv, a), ev(c.linear_z_lc, P(nv, a))),
                numeric_label="simulated linearized flight",
            )
        )
    add(
        Claim(
            "linear_alpha_c_n6",
            "linear analysis: critical slope at n = 6 (eq. 2.80)",
            analytic=lambda: ev(c.linear_alpha_c, P(6, 0.1)),
            numeric=lambda: st.LINEAR.alpha_c(6, 0.5),
            seed=SeedRef("(pi/n) (1 - mu)^2/(1 - mu^2)", "eq. 2.80"),
            seed_formula=lambda: _eq_2_80(6),
            numeric_label="simulated linearized P(dn z+) = dn z",
            tol=2e-9,
        )
    )
    add(
        Claim(
            "linear_alpha_c_matches_2_80",
            "derived linear critical slope equals eq. 2.80 (sympy difference)",
            analytic=lambda: float(sp.simplify(c.linear_alpha_c - c.linear_alpha_c_seed) != 0),
            numeric=lambda: 0.0,
            tol=0.0,
            analytic_label="1 if the expressions differ",
        )
    )
    add(
        Claim(
            "energy_balance_z",
            "fixed point from the energy balance dKE = dPE (eqs 2.51-2.52) at alpha = pi/15",
            analytic=lambda: _energy_balance_z(P(6, PI / 15)),
            numeric=lambda: float(lc_numeric(6, PI / 15).section[0]),
            seed=SeedRef("0.222", "Fig. 2.26 caption: (16/15) sin(pi/15)"),
            numeric_label=SCIPY,
        )
    )
    add(
        Claim(
            "behavior_6_orbit",
            "Fig. 2.23 orbit from z0 = -0.9, alpha = pi/15: third iterate (up, rock, down)",
            analytic=lambda: _closed_orbit(P(6, PI / 15), -0.9, 3),
            numeric=lambda: _sim_orbit(P(6, PI / 15), -0.9, 3),
            numeric_label="generated simulator",
            tol=1e-9,
        )
    )
    add(
        Claim(
            "alpha_c_n1000",
            "alpha_c(n = 1000, 2J = 0.5): closed form vs simulation",
            analytic=lambda: alpha_c_closed(1000, 0.5),
            numeric=lambda: st.alpha_c(1000, 0.5),
            seed=SeedRef("pi^3 lambda^2/n^3", "eq. 4.29"),
            seed_formula=lambda: PI**3 * (2 / 3) / 1000**3,
            seed_tol=1e-13,
            tol=1e-15,
            rtol=1e-7,
            numeric_label="simulated P(dn z+) = dn z",
        )
    )
    # zeta series of the cycle: leading terms against the seed's asymptotics, and error orders
    zs = zeta_series
    add(
        Claim(
            "period_series_leading",
            "tau* ~ 2 (pi/n)^(3/2)/sqrt(sin alpha): leading exponent of the period series",
            analytic=lambda: float(zs()["period"].leading[0]),
            numeric=lambda: _period_slope(),
            seed=SeedRef("3/2", "eq. 2.65 and eq. 4.29"),
            tol=2e-3,
            numeric_label="slope of log tau* vs log(1/n), n = 1e3..8e3 (quadrature)",
        )
    )
    add(
        Claim(
            "period_series_order",
            "period series to O(zeta^(11/2)): error shrinks as zeta^(11/2)",
            analytic=lambda: _next_exponent("period", sp.Rational(11, 2)),
            numeric=lambda: _cycle_order("period", sp.Rational(11, 2), LARGE_N),
            tol=0.05,
        )
    )
    add(
        Claim(
            "v_avg_series_order",
            "v_avg series to O(zeta^(7/2)): error shrinks as zeta^(7/2)",
            analytic=lambda: _next_exponent("v_avg", sp.Rational(7, 2)),
            numeric=lambda: _cycle_order("v_avg", sp.Rational(7, 2), LARGE_N),
            tol=0.05,
        )
    )
    add(
        Claim(
            "vdot_avg_series_limit",
            "vdot_avg series: leading term lambda^2 sin(alpha) at alpha = pi/7 (Sec. 2.11)",
            analytic=lambda: float(
                zs()["vdot_avg"].coefficient(0).subs({zs()["lambda2"]: sp.Rational(2, 3), rw.alpha: sp.pi / 7})
            ),
            numeric=lambda: _vdot_extrapolated(),
            seed=SeedRef("0.2893", "Fig. 2.31 caption"),
            tol=1e-6,
            numeric_label="simulated cycles at n = 400, 800, Richardson in 1/n^2",
        )
    )
    add(
        Claim(
            "vdot_avg_series_order",
            "vdot_avg series to O(zeta^3): error shrinks as zeta^3 (cos alpha term)",
            analytic=lambda: _next_exponent("vdot_avg", 3),
            numeric=lambda: _cycle_order("vdot_avg", 3),
            tol=0.05,
        )
    )
    return out


# The term after the truncation has a coefficient up to ~75 times the truncated one's (cos(alpha)
# terms), so at n = 1000 it shifts a fitted slope by ~0.04: fit from n = 1000 on, tolerance 0.05.
LARGE_N = (1000, 2000, 4000, 8000)


def _eq_2_80(nv: int) -> float:
    mu = ev(cf().mu, P(nv, 0.1))
    return PI / nv * (1 - mu) ** 2 / (1 - mu**2)


def _energy_balance_z(prm) -> float:
    """Solve (1 - mu^2)/(2 lambda^2 mu^2) z = 2 sin(alpha) sin(pi/n) for z (eq. 2.52)."""
    c = cf()
    zz = sp.Symbol("zz", positive=True)
    sol = sp.solve(sp.Eq(c.dKE.subs(rw.z, zz), c.dPE), zz)[0]
    return ev(sol, prm)


def _closed_orbit(prm, z0: float, m: int) -> float:
    z = z0
    for _ in range(m):
        z = ev(cf().return_map, prm, z=z)
    return z


def _sim_orbit(prm, z0: float, m: int) -> float:
    z = z0
    for _ in range(m):
        z = st.step(prm, z)
    return z


def _next_exponent(name: str, order) -> float:
    """Exponent of the first term the series has at or beyond ``order`` (what a truncation at
    ``order`` leaves out)."""
    ser = zeta_series()[name]
    return float(min(e for e, _ in ser.terms if e >= sp.Rational(order)))


def _cycle_exact(name: str, nv: int):
    with mpmath.workdps(40):
        lc = cf().limit_cycle(P(nv, PI / 15), 35)
        return {"period": lc["period"], "v_avg": lc["v_avg"], "vdot_avg": lc["vdot_avg"]}[name]


def _cycle_order(name: str, order, ns=(100, 200, 400, 800)) -> float:
    zs = zeta_series()
    ser = zs[name].truncate(order)
    errs = []
    with mpmath.workdps(40):
        for nv in ns:
            approx = ser.evaluate(
                mpmath.mpf(1) / nv, {zs["lambda2"]: sp.Rational(2, 3), rw.alpha: sp.Float(PI / 15, 40)}, digits=35
            )
            errs.append(_cycle_exact(name, nv) - approx)
    return observed_order([1 / nv for nv in ns], errs)


def _period_slope() -> float:
    ns = (1000, 2000, 4000, 8000)
    return observed_order([1 / nv for nv in ns], [float(_cycle_exact("period", nv)) for nv in ns])


# ---- numeric helpers (each integrates or solves independently of the closed forms) -------------
# Fig. 2.16's inertias; n = 3 at 2J = 1/2 and n = 4 at 2J = 0 have mu = 0 (alpha_c = pi/n, claimed
# separately); n = 3 at 2J = 1/3 has mu < 0 (the wheel stops at every collision).
ALPHA_C_TABLE = {1 / 3: (4, 5, 6, 8, 10, 20), 0.5: (4, 5, 6, 8, 10, 20, 100), 1.0: (3, 4, 5, 6, 8, 10, 20), 0.0: (5, 6)}


def _mu_impulse(prm) -> float:
    import numpy as np

    from pdtk.derivations.mechanics import impulse_form

    form = impulse_form(rw.MECHANICS, lambda q: [q[0] - rw.BETA], "next")
    sub = {**cf().subs(prm), rw.theta: sp.Float(0.3)}
    m = np.array(form.mass_matrix.subs(sub).evalf(), dtype=float)
    j = np.array(form.contact_jacobian.subs(sub).evalf(), dtype=float)
    k = j.shape[0]
    lhs = np.block([[m, -j.T], [j, np.zeros((k, k))]])
    qd = np.array([0.0, 0.0, 1.0])
    sol = np.linalg.solve(lhs, np.concatenate([m @ qd, np.zeros(k)]))
    return float(sol[2])


def _post_collision_theta(prm) -> float:
    import numpy as np

    s = st.scipy_system()
    p = np.asarray(prm.vector)
    x = s.from_section(np.array([0.5]), p)
    from pdtk.numerics import hybrid

    return float(hybrid.return_map(s, x, p).x[0])


def _pre_collision_theta(prm) -> float:
    import numpy as np

    from pdtk.numerics import hybrid

    s = st.scipy_system()
    p = np.asarray(prm.vector)
    return float(hybrid.flow_to_event(s, s.from_section(np.array([0.5]), p), p).x_minus[0])


def _seed_branch_1(prm, z: float) -> float:
    """Eq. 2.25 branch (1) as printed: mu^2 (z + 4 lambda^2 sin(alpha) sin(pi/n))."""
    mu2, lam2 = ev(cf().mu, prm) ** 2, ev(cf().lambda2, prm)
    return mu2 * (z + 4 * lam2 * math.sin(prm["slope"]) * math.sin(PI / prm["n"]))


def _dz_dtau_formula(prm, factor: float) -> float:
    """factor * lambda^2 sqrt|z| sin(theta) at the sampled point of st.dz_dtau (factor 2 is correct)."""
    _, th, rate = st.dz_dtau(prm, 0.3)
    lam2 = ev(cf().lambda2, prm)
    return factor * lam2 * abs(rate) * math.sin(th)


def _stop_multiplier(prm) -> float:
    h = 1e-6
    return (st.step(prm, h) - st.step(prm, -h)) / (2 * h)


def _g_residual(nv: int, j2: float) -> float:
    with mpmath.workdps(40):
        a = alpha_c_closed(nv, j2, 35)
        g = cf().g_seed.subs({rw.n: nv, rw.J2: sp.Float(j2, 45), rw.alpha: sp.Float(str(a), 45)})
        return float(abs(sp.N(g, 40)))


def _preimage_of_dn(prm) -> float:
    dn = st.separatrix_speed(prm) ** 2
    return st.preimage(prm, dn, 1, -dn / 0.4)


def _c4_first_line(prm) -> float:
    """Eq. C.4 first line as printed: dn z_2 = dn z_1/mu^2 - c (1 + 1/mu^2)."""
    c = cf()
    mu2 = ev(c.mu, prm) ** 2
    return ev(c.dn_z_m, prm, m=1) / mu2 - ev(c.c, prm) * (1 + 1 / mu2)


def _c4_second_line(prm) -> float:
    c = cf()
    mu2 = ev(c.mu, prm) ** 2
    return ev(c.dn_z, prm) / mu2**2 - ev(c.c, prm) * (1 + 1 / mu2)


def _f_m(prm, m: int) -> float:
    """Eqs 2.41-2.42 as printed."""
    c = cf()
    mu2, lam2 = ev(c.mu, prm) ** 2, ev(c.lambda2, prm)
    a, nv = prm["slope"], prm["n"]
    return (
        2
        * lam2
        / ((mu2 - 1) * mu2 ** (m - 1))
        * (
            (mu2 - 1) * (1 - math.cos(a) * math.cos(PI / nv))
            - (3 * mu2 - 2 * mu2**m - 1) * math.sin(a) * math.sin(PI / nv)
        )
    )


def _h_m(prm, m: int) -> float:
    """Eqs 2.43-2.44 as printed."""
    c = cf()
    mu2, lam2 = ev(c.mu, prm) ** 2, ev(c.lambda2, prm)
    a, nv = prm["slope"], prm["n"]
    return (
        2
        * lam2
        / ((mu2 - 1) * mu2**m)
        * (
            (mu2 - 1) * (math.cos(a) * math.cos(PI / nv) - 1)
            - (2 * mu2**2 + mu2 - 2 * mu2 ** (m + 1) - 1) * math.sin(a) * math.sin(PI / nv)
        )
    )


def _table_2_2(closed: bool) -> str:
    """Outcomes at the midpoints of the bands of Table 2.2 (z > dn z first, then downwards)."""
    c, prm = cf(), P(6, PI / 15)
    bounds = [ev(c.dn_z, prm) + 0.5, ev(c.dn_z, prm), ev(c.up_zbar, prm), ev(c.up_z, prm)]
    for m in (1, 2, 3):
        bounds += [ev(c.up_zbar_m, prm, m=m), ev(c.up_z_m, prm, m=m)]
    mids = [0.5 * (a + b) for a, b in zip(bounds, bounds[1:])]
    res = []
    for z0 in mids:
        outcome = c.basin(prm, z0) if closed else st.classify(prm, z0)[0]
        res.append("lc" if outcome == "limit_cycle" else outcome)
    return ",".join(res)


def _dke_slope(prm, z: float) -> float:
    lost, _, z_plus = st.collision_energy(prm, z)
    return lost / abs(z_plus)


def _xi_at_lc(nv: int) -> float:
    prm = P(nv, PI / 15)
    zs = float(st.fixed_point(prm, z_lc(prm) * 1.1).section[0])
    return st.energy_loss_per_revolution(prm, zs)


def _xi_257(nv: int, z0: float) -> float:
    """Eq. 2.57 (checked to match direct summation; see docs)."""
    c = cf()
    prm = P(nv, PI / 15)
    with mpmath.workdps(40):
        mu2 = mpmath.mpf(str(sp.N(c.mu.subs(c.subs(prm)), 45))) ** 2
        lam2 = mpmath.mpf(str(sp.N(c.lambda2.subs(c.subs(prm)), 45)))
        a, pn = mpmath.mpf(prm["slope"]), mpmath.pi / nv
        xi = (1 / (2 * lam2)) * (
            z0 * (1 - mu2**nv) / (2 * nv * mpmath.sin(pn))
            + 2 * lam2 * mpmath.sin(a) / nv * (nv - (1 - mu2**nv) * mu2 / (1 - mu2))
        )
        return float(xi)


def _xi_259(nv: int, z0: float) -> float:
    lam2 = 2 / 3
    return (PI / nv) ** 2 * (z0 / math.sin(PI / nv) + 4 * lam2 * math.sin(PI / 15))


def _xi_260_printed(nv: int) -> float:
    prm = P(nv, PI / 15)
    c = cf()
    mu2, lam2, zs = ev(c.mu, prm) ** 2, ev(c.lambda2, prm), z_lc(prm)
    return (1 - mu2) / (4 * lam2 * mu2 * nv * math.sin(PI / nv)) * nv * zs**2


def _xi_asymptotic_order() -> float:
    ns = (1000, 2000, 4000, 8000)
    lam2, a = 2 / 3, PI / 15
    errs = [_xi_257(nv, 1.0) - ((PI / nv) * 1.0 + 2 * PI**2 * lam2 * math.sin(a) / nv) for nv in ns]
    return observed_order([1 / nv for nv in ns], errs)


def _vdot_extrapolated() -> float:
    v1 = lc_kin(400, PI / 7)["vdot_avg"]
    v2 = lc_kin(800, PI / 7)["vdot_avg"]
    return (4 * v2 - v1) / 3


def _mu_exact(nv: int):
    with mpmath.workdps(60):
        return (mpmath.mpf("0.5") + mpmath.cos(2 * mpmath.pi / nv)) / mpmath.mpf("1.5")


def _fit_mu_coefficient() -> float:
    nv = 100000
    with mpmath.workdps(40):
        return float((_mu_exact(nv) - 1) * nv**2)


def _zlc_exact(nv: int):
    with mpmath.workdps(60):
        prm = P(nv, PI / 15)
        return cf().evaluate(cf().z_lc, prm, 50)


def _order(exact, name: str, ns=(200, 400, 800, 1600), order=None) -> float:
    zs = zeta_series()
    ser = zs[name] if order is None else zs[name].truncate(order)
    errs = []
    with mpmath.workdps(60):
        for nv in ns:
            approx = ser.evaluate(
                mpmath.mpf(1) / nv, {zs["lambda2"]: sp.Rational(2, 3), rw.alpha: sp.Float(PI / 15, 50)}, digits=50
            )
            errs.append(exact(nv) - approx)
    return observed_order([1 / nv for nv in ns], errs)


def _alpha_c_slope() -> float:
    ns = (1000, 2000, 4000, 8000)
    vals = [float(alpha_c_closed(nv, 0.5, 30)) for nv in ns]
    return observed_order([1 / nv for nv in ns], vals)


def _linear_alpha_c_order() -> float:
    ns = (100, 200, 400, 800)
    errs = []
    for nv in ns:
        prm = P(nv, 0.1, 0.5)
        lin = float(cf().evaluate(cf().linear_alpha_c, prm))
        errs.append(float(alpha_c_closed(nv, 0.5, 30)) / lin - 1)
    return observed_order([1 / nv for nv in ns], errs)
