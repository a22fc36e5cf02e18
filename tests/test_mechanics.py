"""The mechanics layer: two independent derivations of every equation must agree."""

import sympy as sp

from pdtk.derivations import rimless_wheel_2d as rw
from pdtk.derivations.mechanics import energy, equations_of_motion, impulse_form, solve_impulse


def test_kane_and_lagrange_agree():
    kane = equations_of_motion(rw.MECHANICS, "kane").accelerations()
    lagrange = equations_of_motion(rw.MECHANICS, "lagrange").accelerations()
    assert sp.simplify(kane - lagrange) == sp.zeros(1, 1)


def test_stance_equation_is_inverted_pendulum():
    # eq. 2.2: theta'' = lambda^2 sin(theta), lambda^2 = 1/(2J+1)
    acc = equations_of_motion(rw.MECHANICS).accelerations()[0]
    assert sp.simplify(acc - sp.sin(rw.theta) / (rw.J2 + 1)) == 0


def test_dimensional_form_is_one_call_away():
    eom = equations_of_motion(rw.MECHANICS, dimensional=True)
    acc = eom.accelerations()[0]
    assert sp.simplify(acc - rw.m * rw.g * rw.l * sp.sin(rw.theta) / (rw.I_C + rw.m * rw.l**2)) == 0


def test_energy_is_conserved_by_the_flow():
    system = rw.MODEL.derive()
    e = energy(rw.MECHANICS)
    rate = (sp.Matrix([e]).jacobian(list(system.state)) * system.rhs)[0]
    assert sp.simplify(rate) == 0


def test_impact_by_angular_momentum_equals_impulse_momentum():
    down, up = rw.impacts()
    for impact, relabel, contact in (
        (down, lambda q: [q[0] - rw.BETA], "next"),
        (up, lambda q: [q[0] + rw.BETA], "prev"),
    ):
        form = impulse_form(rw.MECHANICS, relabel, contact)
        via_impulse = solve_impulse(form, [rw.omega])
        assert sp.simplify(via_impulse - impact.u_plus) == sp.zeros(1, 1)


def test_mu_matches_seed_eq_2_8():
    down, _ = rw.impacts()
    mu = down.matrix[0, 0]
    seed = (rw.J2 + sp.cos(2 * sp.pi / rw.n)) / (rw.J2 + 1)  # eq. 2.8
    assert sp.simplify(mu - seed) == 0


def test_guards_are_spoke_tip_heights():
    # the next tip touches the ramp at theta = alpha + pi/n, the previous at alpha - pi/n (eq. 2.4)
    h_next, h_prev = rw.tip_heights()
    assert sp.simplify(h_next.subs(rw.theta, rw.alpha + sp.pi / rw.n)) == 0
    assert sp.simplify(h_prev.subs(rw.theta, rw.alpha - sp.pi / rw.n)) == 0
    # positive inside the stance interval
    mid = {rw.theta: 0.2, rw.n: 6, rw.alpha: 0.2}
    assert float(h_next.subs(mid)) > 0 and float(h_prev.subs(mid)) > 0
