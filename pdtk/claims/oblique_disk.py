"""Claims of Coleman 1998, Sec. 3.3 and Sec. 3.4.2 (the disk with oblique masses).

As for the disk: closed form (mpmath), linear model (the generated Jacobian), nonlinear flow
(generated C). The speed of Fig. 3.5 is settled by simulation: the printed results belong to
theta0' = 10 (100 x the bound 3.23), not to the stated theta0'^2 = 100 rho^2(1 + rho^2)/(2(1 - rho^2)).
"""

from __future__ import annotations

import functools
import math

import numpy as np
import sympy as sp

from pdtk.claims import Claim
from pdtk.claims.rolling_disk import SIM, energy_drift, linear_mismatch, three_ways
from pdtk.derivations import oblique_disk as od
from pdtk.derivations import rolling_disk as rd
from pdtk.derivations.params import SeedRef
from pdtk.perturbation import observed_order
from pdtk.studies import rolling_disk as st

MODEL = "oblique_disk"
FIG = {"inertia": 0.5, "A": 0.5, "B": 0.5, "C": 0.25}  # Sec. 3.4.2
SPEED = 10.0  # theta0'^2 = 100 x the bound (3.23) = 100
STATED = math.sqrt(500 / 3)  # theta0'^2 = 100 rho^2 (1 + rho^2)/(2 (1 - rho^2)) as printed
BANK = 1e-3
LIN = "generated Jacobian at upright rolling (numpy eig)"
CASES = ((0.5, 0.5, 0.5, 0.25), (1.0, 0.3, 0.6, 0.2), (0.2, 0.5, 0.2, 0.1))


@functools.cache
def cf() -> od.ClosedForms:
    return od.closed_forms()


def closed(expr, speed=SPEED, bank=BANK, heading_rate=0.0, bank_rate=0.0, **params) -> float:
    ref = {"speed": speed, "bank": bank, "heading_rate": heading_rate, "bank_rate": bank_rate}
    return float(cf().evaluate(expr, {**FIG, **params}, ref))


def seed(name: str, speed=SPEED, heading_rate=0.0, bank_rate=0.0) -> float:
    """(3.21)-(3.22) as printed, normalised by their P, at Fig. 3.5's inertias."""
    s = cf().seed_pqrs()
    subs = {cf().rho2: 1 / (FIG["inertia"] + 1), od.A: FIG["A"], od.B: FIG["B"], od.C: FIG["C"]}
    subs.update({rd.speed: speed, rd.bank0: BANK, rd.heading_rate0: heading_rate, rd.bank_rate0: bank_rate})
    return float((s[name] / s["P"]).subs(subs))


def p_fig(**params) -> np.ndarray:
    return st.pvec(MODEL, **{**FIG, **params})


@functools.cache
def settled(speed: float = SPEED, bank: float = BANK) -> np.ndarray:
    return st.settled(MODEL, p_fig(), speed, bank)


def equations_mismatch() -> str:
    """Which of (3.13)-(3.15) the generated C accelerations violate at random states (numpy)."""
    sim = st.c_sim(MODEL)
    p = p_fig()
    eqs = cf().seed_equations()
    args = [rd.psi, rd.phi_dot, rd.psi_dot, rd.theta_dot, *rd.ACCEL]
    fns = [sp.lambdify(args, e.subs({od.J2: 0.5, od.A: 0.5, od.B: 0.5, od.C: 0.25}), "math") for e in eqs]
    worst = [0.0, 0.0, 0.0]
    for x in np.random.default_rng(9).uniform(-1.2, 1.2, (200, 8)):
        acc = sim.rhs(x, p)[3:6]
        for k, f in enumerate(fns):
            worst[k] = max(worst[k], abs(f(x[1], x[3], x[4], x[5], *acc)))
    return " ".join(lbl for lbl, w in zip(cf().seed_labels, worst) if w > 1e-9) or "none"


def settle_order() -> float:
    banks = (2e-3, 1e-3, 5e-4)
    errs = [abs(settled(SPEED, b)[1] - closed(cf().psi_ss, bank=b)) for b in banks]
    return float(observed_order(banks, errs))


def boundary(j2: float, a: float, b: float, c: float) -> str:
    p = st.pvec(MODEL, inertia=j2, A=a, B=b, C=c)
    crit = closed(cf().critical_speed2, inertia=j2, A=a, B=b, C=c)
    return f"{st.outcome(MODEL, p, math.sqrt(0.95 * crit))} below, {st.outcome(MODEL, p, math.sqrt(1.05 * crit))} above"


def claims() -> list[Claim]:
    c = cf()
    out: list[Claim] = []
    add = out.append
    add(
        Claim(
            "eqs_3_13_to_3_15",
            "derived equations vs (3.13)-(3.15) as printed: equations that differ (3.14: '2 s(psi) c(psi)' "
            "in the phi'' coefficient should be cos(2 psi))",
            analytic=lambda: " ".join(k for k, v in c.seed_comparison().items() if not v.is_zero) or "none",
            numeric=equations_mismatch,
            seed=SeedRef("none", "eqs 3.13-3.15"),
            seed_wrong=True,
            numeric_label="printed equations on the C accelerations, 200 states",
        )
    )
    add(
        Claim(
            "eqs_3_13_reduces_to_3_2",
            "with A = B = C = 0 the derived equations are the disk's (3.2)-(3.4) (rho^2 = lambda^2)",
            analytic=_reduces,
            seed=SeedRef("none", "Sec. 3.3, last paragraph"),
        )
    )
    add(
        Claim(
            "linear_3_16_to_3_18",
            "printed linearized equations (3.16)-(3.18) on the derived linearization: equations that differ",
            analytic=lambda: " ".join(k for k, v in c.seed_linear_residuals().items() if not v.is_zero) or "none",
            numeric=lambda: linear_mismatch(MODEL, c, p_fig(), {od.J2: 0.5, od.A: 0.5, od.B: 0.5, od.C: 0.25}),
            seed=SeedRef("none", "eqs 3.16-3.18"),
            numeric_label=LIN + ", 50 random perturbations",
        )
    )
    for name, place in (("Q", "eq. 3.21"), ("R", "eq. 3.21")):
        add(
            Claim(
                f"{name}_3_21",
                f"{name}/P of the bank equation (3.20), Fig. 3.5 inertias, theta0' = 10",
                analytic=lambda name=name: closed(getattr(c, name)),
                numeric=lambda name=name: st.wobble_coefficients(MODEL, p_fig(), SPEED)["QR".index(name)],
                seed=SeedRef(f"{name}/P as printed", place),
                seed_formula=lambda name=name: seed(name),
                tol=1e-11,
                rtol=1e-12,
                numeric_label=LIN,
            )
        )
    add(
        Claim(
            "S_3_22_heading_rate",
            "S/P (eq. 3.22) with a heading-rate perturbation phi'_0 = 0.01: the printed phi'_0 term is wrong",
            analytic=lambda: closed(c.S, heading_rate=0.01),
            numeric=lambda: (
                st.wobble_coefficients(MODEL, p_fig(), SPEED)[1]
                * st.linear_centre(MODEL, p_fig(), SPEED, [BANK, 0.01, 0, 0])[0]
            ),
            seed=SeedRef("S/P as printed", "eq. 3.22"),
            seed_formula=lambda: seed("S", heading_rate=0.01),
            seed_wrong=True,
            tol=1e-12,
            numeric_label=LIN + ": R x centre",
        )
    )
    add(
        Claim(
            "S_3_22_bank",
            "S/P (eq. 3.22) with the bank perturbation only (the seed's test): agrees",
            analytic=lambda: closed(c.S),
            numeric=lambda: (
                st.wobble_coefficients(MODEL, p_fig(), SPEED)[1]
                * st.linear_centre(MODEL, p_fig(), SPEED, [BANK, 0, 0, 0])[0]
            ),
            seed=SeedRef("S/P as printed", "eq. 3.22"),
            seed_formula=lambda: seed("S"),
            tol=1e-12,
            numeric_label=LIN + ": R x centre",
        )
    )
    wobble = functools.partial(st.damped_wobble, MODEL, p_fig(), SPEED, BANK)
    add(
        Claim(
            "decay_rate",
            "the wobble decays at the rate Q/2 (eq. 3.20, roots -Q/2 +- i sqrt(R - Q^2/4)), Fig. 3.5 at theta0' = 10",
            analytic=lambda: closed(c.Q / 2),
            numeric=lambda: wobble()[0],
            rtol=1e-4,
            tol=0.0,
            numeric_label=SIM + ", slope of log(peak |psi - psi_ss|)",
        )
    )
    add(
        Claim(
            "damped_frequency",
            "damped wobble frequency sqrt(R - Q^2/4), Fig. 3.5 at theta0' = 10",
            analytic=lambda: closed(sp.sqrt(c.R - c.Q**2 / 4)),
            numeric=lambda: wobble()[1],
            rtol=1e-5,
            tol=0.0,
            numeric_label=SIM + ", spacing of the peaks",
        )
    )
    add(
        Claim(
            "criterion_3_23",
            "critical speed^2 (3.23): (rho^2/2)(1 + rho^2(2B - 1))/(1 - rho^2), Fig. 3.5 inertias",
            analytic=lambda: closed(c.critical_speed2),
            numeric=lambda: st.critical_speed2_linear(MODEL, p_fig()),
            seed=SeedRef("1", "eq. 3.23 with rho^2 = 2/3, B = 1/2"),
            tol=1e-12,
            numeric_label=LIN + ", root of R",
        )
    )
    add(
        Claim(
            "massless_disk_3_24",
            "massless disk (2J = 0): R/P = -B/(B + AB - C^2) < 0, always unstable (eq. 3.24)",
            analytic=lambda: float(c.massless_disk["R"].subs({od.A: 0.5, od.B: 0.5, od.C: 0.25})),
            numeric=lambda: st.wobble_coefficients(MODEL, p_fig(inertia=0.0), SPEED)[1],
            seed=SeedRef("-B/(B + AB - C^2)", "eq. 3.24"),
            seed_formula=lambda: -0.5 / (0.5 + 0.25 - 0.0625),
            tol=1e-12,
            numeric_label=LIN + " at inertia = 0",
        )
    )
    for j2, a, b, cc in CASES:
        add(
            Claim(
                f"boundary_2J{j2}_A{a}_B{b}_C{cc}",
                f"2J = {j2}, A = {a}, B = {b}, C = {cc}: simulated at 0.95 and 1.05 x the critical speed^2 (3.23)",
                analytic=lambda: "grows below, decays above",
                numeric=functools.partial(boundary, j2, a, b, cc),
                numeric_label=SIM + ", bank-rate kick 1e-4, tau <= 80",
            )
        )
    add(
        Claim(
            "boundary_C_negative",
            "C = -0.25 (Q < 0 for forward rolling): grows even at 4 x the critical speed^2",
            analytic=lambda: "grows",
            numeric=lambda: st.outcome(MODEL, p_fig(C=-0.25), 2.0),
            numeric_label=SIM,
        )
    )
    lin = functools.partial(st.linear_centre, MODEL, p_fig(), SPEED, [BANK, 0, 0, 0])
    out += three_ways(
        "psi_ss",
        "steady bank psi_ss = S/R after the wobble dies out, Fig. 3.5 at theta0' = 10 (eq. 3.28)",
        lambda: closed(c.psi_ss),
        lambda: lin()[0],
        lambda: settled()[1],
        SeedRef("0.001010101010", "eq. 3.28 (= 1/990)"),
        SeedRef("0.001010101016", "Sec. 3.4.2, after eq. 3.28 (MATLAB)"),
        simulated_wrong=True,
        sim_tol=5e-11,
        note="tau = 60; linear and nonlinear differ by O(Delta psi_0^3), 1.2e-11 here (psi_ss_order); C at rtol "
        "1e-12 and scipy at 1e-13 agree to 2e-15, the seed's MATLAB value is 6e-12 off",
    )
    add(
        Claim(
            "psi_ss_order",
            "simulated psi_ss tends to S/R with error O(Delta psi_0^3) as Delta psi_0 -> 0",
            analytic=lambda: 3.0,
            numeric=settle_order,
            tol=0.1,
            numeric_label="observed order over Delta psi_0 = 2e-3, 1e-3, 5e-4",
        )
    )
    out += three_ways(
        "phi_dot_ss",
        "steady heading rate phi'_ss (eqs 3.19, 3.29), theta0' = 10 (the printed formula gives pdtk's value; "
        "the printed number is off in the 7th digit)",
        lambda: closed(c.phi_dot_star),
        lambda: lin()[1],
        lambda: settled()[3],
        SeedRef("-0.00006734011", "eq. 3.29"),
        SeedRef("-0.00006734009", "Sec. 3.4.2, after eq. 3.29 (MATLAB)"),
        linear_wrong=True,
    )
    add(
        Claim(
            "fig_3_5_stated_speed",
            "Fig. 3.5 at the speed as stated, theta0'^2 = 100 rho^2(1 + rho^2)/(2(1 - rho^2)) = 500/3: psi_ss "
            "(simulated) is not the printed 1/990",
            analytic=lambda: closed(c.psi_ss, speed=STATED),
            numeric=lambda: settled(STATED)[1],
            seed=SeedRef("0.001010101010", "Sec. 3.4.2 (stated speed) with eq. 3.28"),
            seed_wrong=True,
            tol=1e-10,
            numeric_label=SIM,
        )
    )
    ratios = functools.partial(st.pitch_rate_ratios, MODEL, p_fig(), SPEED, BANK)
    for key, seed_value in (("bank change", "150"), ("heading rate", "1000")):
        add(
            Claim(
                f"pitch_change_vs_{key.replace(' ', '_')}",
                f"the steady pitch-rate change is about {seed_value} x smaller than the steady {key}",
                numeric=lambda key=key: ratios()[f"{key}/pitch change"],
                seed=SeedRef(seed_value, "Sec. 3.4.2, last paragraph ('about')"),
                seed_tol=0.1 * float(seed_value),
                numeric_label=SIM + ", tau = 60",
            )
        )
    add(
        Claim(
            "energy_drift",
            "energy over Fig. 3.5's run (tau <= 5): |E - E0| below 1e-10 (conservative: the wobble's energy "
            "goes into heading and pitch rates)",
            analytic=lambda: 0.0,
            numeric=lambda: energy_drift(MODEL, **FIG),
            tol=1e-10,
            numeric_label=SIM,
        )
    )
    return out


def _reduces() -> str:
    """Residuals of (3.2)-(3.4) (rho^2 for lambda^2) on the derived oblique equations at A = B = C = 0."""
    import dataclasses

    sysm = cf().system
    bare = dataclasses.replace(sysm, eom=sysm.eom.subs({od.A: 0, od.B: 0, od.C: 0}))
    eqs = [e.subs(rd.axial, od.J2) for e in rd.closed_forms().seed_equations()]
    res = rd.residuals(bare, eqs)
    return " ".join(lbl for lbl, v in zip(rd.ClosedForms.seed_labels, res) if not v.is_zero) or "none"
