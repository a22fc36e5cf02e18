"""Claims of Coleman 1998, Sec. 3.2, Sec. 3.4.1 and App. D (the rolling disk).

Three ways for each number of Sec. 3.4: the closed form pdtk derived (mpmath), the linear model
(the generated ``rhs_jacobian`` at upright rolling, eigen-decomposed by numpy) and the nonlinear
flow simulated by the generated C code (:mod:`pdtk.studies.rolling_disk`). Seed errors are in
docs/seed_errors.md ("Chapter 3").
"""

from __future__ import annotations

import functools
import math

import numpy as np
import sympy as sp

from pdtk.claims import Claim
from pdtk.derivations import rolling_disk as rd
from pdtk.derivations.params import SeedRef
from pdtk.perturbation import observed_order
from pdtk.studies import rolling_disk as st

MODEL = "rolling_disk"
SPEED = math.sqrt(100 / 3)  # Sec. 3.4.1: theta0'^2 = 100 lambda^2/2, lambda^2 = 2/3
BANK = 1e-3
SIM = "generated C simulator, rtol 1e-12"
LIN = "generated Jacobian at upright rolling (numpy eig)"
INERTIAS = ((0.5, 0.25, "thin uniform disk"), (1.0, 0.5, "hoop"), (0.5, 0.4, "thick disk"), (0.2, 0.3, "rod-like"))


@functools.cache
def cf() -> rd.ClosedForms:
    return rd.closed_forms()


def closed(expr, speed=SPEED, bank=BANK, heading_rate=0.0, **params) -> float:
    ref = {"speed": speed, "bank": bank, "heading_rate": heading_rate}
    return float(cf().evaluate(expr, params, ref))


@functools.cache
def wobble(bank: float = BANK, **params):
    return st.centre_of_wobble(MODEL, st.pvec(MODEL, **params), SPEED, bank)


def rotation_check(name: str) -> str:
    """Entries of the seed's matrix that differ from the derived one at random angles (numpy)."""
    seed = sp.lambdify((rd.phi, rd.psi, rd.theta), rd.seed_rotations()[name], "numpy")
    ours = sp.lambdify((rd.phi, rd.psi, rd.theta), rd.derived_rotations()[name], "numpy")
    rng = np.random.default_rng(3)
    bad = np.zeros((3, 3), dtype=bool)
    for angles in rng.uniform(-3, 3, (20, 3)):
        bad |= np.abs(np.array(seed(*angles), float) - np.array(ours(*angles), float)) > 1e-12
    return " ".join(f"({i + 1},{j + 1})" for i, j in zip(*np.nonzero(bad))) or "none"


def seed_equation_mismatch() -> float:
    """max |derived - (3.2)-(3.4)| of the accelerations at random states: generated C rhs against
    the seed's equations solved with numpy (thin disk 2J = 0.5, lambda^2 = 2/3)."""
    sim = st.c_sim(MODEL)
    p = st.pvec(MODEL)
    l2 = 2 / 3
    rng = np.random.default_rng(5)
    worst = 0.0
    for x in rng.uniform(-1.2, 1.2, (200, 8)):
        _, ps, _, pd, sd, td, _, _ = x
        s, c = math.sin(ps), math.cos(ps)
        m = np.array([[0, 1 + l2, 0], [c, 0, 0], [s, 0, 1]])  # unknowns (phi'', psi'', theta'')
        f = np.array([2 * c * pd * td + (1 + l2) * s * c * pd**2 + 2 * l2 * s, -2 * sd * td, -(1 + l2) * c * pd * sd])
        worst = max(worst, float(np.max(np.abs(np.linalg.solve(m, f) - sim.rhs(x, p)[3:6]))))
    return worst


def linear_mismatch(model: str, closed_forms, p, values: dict) -> str:
    """Which printed linear equations the generated Jacobian violates (numpy, random perturbations)."""
    args = [rd.psi, rd.phi_dot, rd.psi_dot, rd.theta_dot, *rd.ACCEL, rd.speed]
    eqs = [sp.lambdify(args, e.subs(values), "math") for e in closed_forms.seed_linear_equations()]
    a = st.jacobian(model, p, SPEED)
    worst = [0.0] * len(eqs)
    for x in np.random.default_rng(13).uniform(-1, 1, (50, 4)):
        dx = a @ x
        acc = (dx[1], dx[2], dx[3])  # phi'', psi'', theta''
        for k, f in enumerate(eqs):
            worst[k] = max(worst[k], abs(f(*x, *acc, SPEED)))
    return " ".join(lbl for lbl, w in zip(closed_forms.linear_labels, worst) if w > 1e-9) or "none"


def energy_drift(model: str = MODEL, **params) -> float:
    p = st.pvec(model, **params)
    t = np.linspace(0.0, 5.0, 501)
    xs = st.simulate(model, p, st.upright(SPEED if model == MODEL else 10.0, BANK), t)
    e = st.np_module(model).energy(xs, p)
    return float(np.max(np.abs(e - e[0])))


def integral_drift() -> float:
    """Drift of the two rolling first integrals over Fig. 3.4's run (scipy transports (a, b))."""
    k = sp.lambdify(rd.psi, cf().first_integral_matrix.subs({rd.axial: 0.5, rd.diametral: 0.25}), "numpy")
    t = np.linspace(0.0, 5.0, 201)
    xs = st.simulate(MODEL, st.pvec(MODEL), st.upright(SPEED, BANK), t)
    ints = st.transported_integrals(lambda s: np.array(k(s), float), xs)
    return float(np.max(np.abs(ints - ints[0])))


def steady_circle_drift() -> float:
    """A nonlinear steady circle (psi = 0.3, phi' = 0.8, theta' from the closed form) stays put."""
    th = closed(cf().steady_theta_dot.subs({rd.psi: 0.3, rd.phi_dot: 0.8}))
    x0 = np.array([0.0, 0.3, 0.0, 0.8, 0.0, th, 0.0, 0.0])
    xs = st.simulate(MODEL, st.pvec(MODEL), x0, np.linspace(0, 5, 51))
    cols = [1, 3, 4, 5]  # psi, phi', psi', theta'
    return float(np.max(np.abs(xs[:, cols] - x0[cols])))


def centre_order() -> float:
    """Observed order of |simulated centre - linear psi*| as Delta psi_0 halves."""
    banks = (2e-3, 1e-3, 5e-4)
    errs = [abs(wobble(b)[0] - closed(cf().psi_star, bank=b)) for b in banks]
    return float(observed_order(banks, errs))


def boundary(axial: float, diametral: float) -> str:
    p = st.pvec(MODEL, axial=axial, diametral=diametral)
    crit = closed(cf().critical_speed2, axial=axial, diametral=diametral)
    return f"{st.outcome(MODEL, p, math.sqrt(0.95 * crit))} below, {st.outcome(MODEL, p, math.sqrt(1.05 * crit))} above"


def three_ways(
    key: str,
    what: str,
    closed_value,
    linear_value,
    simulated,
    seed_linear: SeedRef,
    seed_simulated: SeedRef,
    linear_wrong: bool = False,
    simulated_wrong: bool = False,
    sim_tol: float = 1e-10,
    note: str = "",
) -> list[Claim]:
    """A number of Sec. 3.4 three ways: closed form vs linear model (against the seed's linear
    value), closed form vs nonlinear simulation, and the seed's simulated value vs pdtk's."""
    return [
        Claim(
            f"{key}_linear",
            f"{what}: closed form vs linear model",
            analytic=closed_value,
            numeric=linear_value,
            seed=seed_linear,
            seed_wrong=linear_wrong,
            tol=1e-15,
            numeric_label=LIN + ", projection on ker A",
        ),
        Claim(
            f"{key}_sim",
            f"{what}: closed form (linear) vs nonlinear simulation",
            analytic=closed_value,
            numeric=simulated,
            tol=sim_tol,
            numeric_label=SIM,
            note=note,
        ),
        Claim(
            f"{key}_seed_numerics",
            f"{what}: the seed's simulation vs pdtk's",
            numeric=simulated,
            seed=seed_simulated,
            seed_wrong=simulated_wrong,
            numeric_label=SIM,
        ),
    ]


def claims() -> list[Claim]:
    c = cf()
    out: list[Claim] = []
    add = out.append
    add(
        Claim(
            "eqs_3_2_to_3_4",
            "derived equations of motion vs (3.2)-(3.4) as printed (thin disk): equations that differ",
            analytic=lambda: " ".join(k for k, v in c.seed_comparison().items() if not v.is_zero) or "none",
            numeric=lambda: "none" if seed_equation_mismatch() < 1e-12 else "differ",
            seed=SeedRef("none", "eqs 3.2-3.4"),
            analytic_label="Kane, nonholonomic; residual of each printed equation",
            numeric_label="C rhs vs numpy solve of the printed equations, 200 states",
        )
    )
    add(
        Claim(
            "linear_3_7_to_3_9",
            "printed linearized equations (3.7)-(3.9) on the derived linearization: equations that differ",
            analytic=lambda: " ".join(k for k, v in c.seed_linear_residuals().items() if not v.is_zero) or "none",
            numeric=lambda: linear_mismatch(MODEL, c, st.pvec(MODEL), {rd.axial: 0.5}),
            seed=SeedRef("none", "eqs 3.7-3.9"),
            numeric_label=LIN + ", 50 random perturbations",
        )
    )
    add(
        Claim(
            "app_d_R2",
            "App. D (D.2): entries of R2(theta) as printed that differ from the derived rotation",
            analytic=lambda: rd.misprinted_entries("R2"),
            numeric=lambda: rotation_check("R2"),
            seed=SeedRef("none", "App. D, eq. D.2 (as printed)"),
            seed_wrong=True,
        )
    )
    add(
        Claim(
            "app_d_R",
            "App. D (D.4): entries of R = R2 R1 R3 as printed that differ from the derived product",
            analytic=lambda: rd.misprinted_entries("R"),
            numeric=lambda: rotation_check("R"),
            seed=SeedRef("none", "App. D, eq. D.4 (as printed)"),
            seed_wrong=True,
        )
    )
    add(
        Claim(
            "app_d_R1_R3",
            "App. D (D.2): R1(psi) and R3(phi) as printed agree with the derived rotations",
            analytic=lambda: rd.misprinted_entries("R1") + " / " + rd.misprinted_entries("R3"),
            numeric=lambda: rotation_check("R1") + " / " + rotation_check("R3"),
            seed=SeedRef("none / none", "App. D, eq. D.2"),
        )
    )
    add(
        Claim(
            "criterion_3_12",
            "critical speed^2 of upright rolling, thin disk 2J = 0.5: lambda^2/2 (eq. 3.12)",
            analytic=lambda: closed(c.critical_speed2),
            numeric=lambda: st.critical_speed2_linear(MODEL, st.pvec(MODEL)),
            seed=SeedRef("1/3", "eq. 3.12 with lambda^2 = 2/3 (Sec. 3.4.1)"),
            tol=1e-12,
            numeric_label=LIN,
        )
    )
    for ax, di, label in INERTIAS:
        add(
            Claim(
                f"boundary_{label.replace(' ', '_').replace('-', '_')}",
                f"{label} (I_a = {ax}, I_d = {di}): simulated at 0.95 and 1.05 x the critical speed^2 "
                "I_d/(I_a (I_a + 1))",
                analytic=lambda: "grows below, neutral above",
                numeric=functools.partial(boundary, ax, di),
                numeric_label=SIM + ", bank-rate kick 1e-4, tau <= 80",
            )
        )
    lin = functools.partial(st.linear_centre, MODEL, st.pvec(MODEL), SPEED, [BANK, 0, 0, 0])
    out += three_ways(
        "psi_star",
        "centre psi* of the wobble, Fig. 3.4 (eq. 3.25)",
        lambda: closed(c.psi_star),
        lambda: lin()[0],
        lambda: wobble()[0],
        SeedRef("0.00101010", "eq. 3.25 (= 1/990)"),
        SeedRef("0.00101007", "Sec. 3.4.1, after eq. 3.25 (MATLAB)"),
        simulated_wrong=True,
        note="tau <= 5, 7 periods; the difference is O(Delta psi_0^3): see psi_star_order",
    )
    add(
        Claim(
            "psi_star_order",
            "the simulated centre tends to the linear psi* as Delta psi_0 -> 0 with error O(Delta psi_0^3) "
            "(the flow is odd in (psi, phi, phi', psi', y), so the centre is odd in Delta psi_0)",
            analytic=lambda: 3.0,
            numeric=centre_order,
            tol=0.05,
            numeric_label="observed order over Delta psi_0 = 2e-3, 1e-3, 5e-4",
        )
    )
    out += three_ways(
        "phi_dot_star",
        "centre phi'* of the heading rate (eqs 3.10, 3.26)",
        lambda: closed(c.phi_dot_star),
        lambda: lin()[1],
        lambda: wobble()[1],
        SeedRef("-0.00011675", "eq. 3.26"),
        SeedRef("-0.00011673", "Sec. 3.4.1, after eq. 3.26 (MATLAB)"),
        linear_wrong=True,
        simulated_wrong=True,
    )
    add(
        Claim(
            "omega_3_27",
            "eq. 3.27 is the wobble frequency squared: omega = sqrt(2(2 theta0'^2 - lambda^2)/(1 + lambda^2))",
            analytic=lambda: math.sqrt(closed(c.omega2)),
            numeric=lambda: float(np.max(np.abs(np.imag(st.wobble_eigenvalues(MODEL, st.pvec(MODEL), SPEED))))),
            seed=SeedRef("0.706", "eq. 3.27 ('frequency of oscillation')"),
            seed_wrong=True,
            tol=1e-12,
            numeric_label=LIN,
        )
    )
    add(
        Claim(
            "period_3_27",
            "the seed's 0.706 is the period 2 pi/omega: closed form vs nonlinear simulation",
            analytic=lambda: closed(c.period),
            numeric=lambda: wobble()[2],
            seed=SeedRef("0.706", "eq. 3.27"),
            tol=1e-7,
            numeric_label=SIM + ", upward crossings",
            note="the nonlinear period differs from the linear one by O(Delta psi_0^2)",
        )
    )
    add(
        Claim(
            "period_seed_numerics",
            "the seed's simulated 'omega' (a period) against pdtk's simulated period",
            numeric=lambda: wobble()[2],
            seed=SeedRef("0.704", "Sec. 3.4.1, after eq. 3.27 (MATLAB)"),
            seed_wrong=True,
            numeric_label=SIM,
        )
    )
    ratios = functools.partial(st.pitch_rate_ratios, MODEL, st.pvec(MODEL), SPEED, BANK)
    for key, seed_value in (("bank", "80"), ("bank rate", "750"), ("heading rate", "1000")):
        add(
            Claim(
                f"pitch_amplitude_vs_{key.replace(' ', '_')}",
                f"pitch-rate oscillation (second order) is about {seed_value} x smaller than the {key}'s "
                "(amplitudes over tau <= 5)",
                numeric=lambda key=key: ratios()[f"{key}/pitch amplitude"],
                seed=SeedRef(seed_value, "Sec. 3.4.2, last paragraph ('about')"),
                seed_tol=0.1 * float(seed_value),
                numeric_label=SIM,
            )
        )
    add(
        Claim(
            "energy_drift",
            "energy over Fig. 3.4's run (tau <= 5): |E - E0| below 1e-10",
            analytic=lambda: 0.0,
            numeric=energy_drift,
            tol=1e-10,
            numeric_label=SIM,
        )
    )
    add(
        Claim(
            "rolling_integrals_drift",
            "the two rolling first integrals (spin components carried along d(a,b)/dpsi = K(psi)(a,b) to "
            "psi = 0) over Fig. 3.4's run: drift below 1e-10",
            analytic=lambda: 0.0,
            numeric=integral_drift,
            tol=1e-10,
            numeric_label=SIM + "; scipy DOP853 rtol 1e-13 for the transport",
        )
    )
    add(
        Claim(
            "steady_circle",
            "a nonlinear steady circle (psi = 0.3, phi' = 0.8, theta' closed form) stays steady for tau <= 5",
            analytic=lambda: 0.0,
            numeric=steady_circle_drift,
            tol=1e-10,
            numeric_label=SIM,
        )
    )
    return out
