"""Numerics layer and the generated runtimes on systems with known answers."""

import math

import numpy as np
import pytest
import sympy as sp

from pdtk.codegen import compile
from pdtk.derivations import rimless_wheel_2d as rw
from pdtk.derivations.hybrid import Guard, HybridSystem
from pdtk.derivations.params import Domain, Param, ParamSet
from pdtk.numerics import hybrid
from pdtk.numerics.fixedpoints import multipliers, newton
from pdtk.numerics.maps import bisect_boundary, iterate, solve_scalar
from pdtk.numerics.system import NumericSystem

# A bouncing ball x'' = -1 with restitution e: the floor is a non-terminal guard; the apex
# (v = 0 going down) is terminal but armed only below height h/2, so the higher apexes pass.
x, v = sp.symbols("x v", real=True)
e, h = sp.symbols("e h", positive=True)
BALL = HybridSystem(
    name="ball",
    params=ParamSet(
        (
            Param("e", e, "restitution", 0.9, Domain(0.0, 1.0, low_open=True)),
            Param("h", h, "arming height", 1.0, Domain(0.0, None, low_open=True)),
        ),
        model="ball",
    ),
    state=(x, v),
    rhs=sp.Matrix([v, -1]),
    guards=(
        Guard("floor", x, -1, sp.Matrix([x, -e * v]), "bounce", terminal=False),
        Guard("apex", v, -1, sp.Matrix([x, v]), "top of a flight", armed=h / 2 - x),
    ),
)


def ball_apex_time(e_, h_, v0):
    """Closed form: time and height of the first apex below h/2, launched from the floor at v0."""
    t, speed = 0.0, v0
    while speed**2 / 2 >= h_ / 2:  # apexes at or above h/2 are not armed: up, down, bounce
        t += 2 * speed
        speed *= e_
    return t + speed, speed**2 / 2


@pytest.mark.parametrize("backend", ["c", "numpy"])
def test_generated_runtime_non_terminal_and_armed_guards(backend, cc):
    sim = compile(BALL, backend)
    for e_, h_, v0 in ((0.9, 1.0, 1.5), (0.5, 0.3, 0.4), (0.7, 1.2, 0.8), (0.9, 0.2, 1.0)):
        t_exact, x_exact = ball_apex_time(e_, h_, v0)
        xe, t, guard, status = sim.flow(np.array([0.0, v0]), np.array([e_, h_]))
        assert status == 0 and guard == 1
        assert t == pytest.approx(t_exact, abs=1e-10)
        assert xe[0] == pytest.approx(x_exact, abs=1e-10)


def test_scipy_path_non_terminal_and_armed_guards():
    s = NumericSystem(compile(BALL, "numpy"))
    for e_, h_, v0 in ((0.9, 1.0, 1.5), (0.5, 0.3, 0.4), (0.7, 1.2, 0.8)):
        t_exact, x_exact = ball_apex_time(e_, h_, v0)
        fr = hybrid.flow_to_event(s, [0.0, v0], [e_, h_])
        assert fr.success and fr.guard == 1
        assert fr.t == pytest.approx(t_exact, abs=1e-9) and fr.x_minus[0] == pytest.approx(x_exact, abs=1e-9)


@pytest.fixture(scope="module")
def wheel():
    return NumericSystem.of(rw.MODEL)


@pytest.mark.parametrize(
    "n, slope, inertia, z", [(6, math.pi / 15, 0.5, 0.4), (7, 0.3, 0.3, 0.2), (4, 1.0, 0.8, 1.5), (10, 0.05, 0.1, -1.0)]
)
def test_variational_jacobian_matches_finite_differences(wheel, n, slope, inertia, z):
    p = np.array([n, slope, inertia])
    jv, _ = hybrid.section_jacobian_variational(wheel, [z], p)
    jf = hybrid.jacobian_fd(lambda s: hybrid.section_map(wheel, s, p).x, [z], step=1e-4)
    # the map is computed to ~1e-12, so central differences with h = 1e-4 carry ~1e-8 of noise
    assert jv[0, 0] == pytest.approx(jf[0, 0], rel=1e-6)


def test_full_state_jacobian_has_structural_zero(wheel):
    # theta just after a collision is always alpha - pi/n: one multiplier of the 2-D map is 0; at
    # the fixed point the other is mu^2 (the chart-independent multiplier)
    p = np.array([6, math.pi / 15, 0.5])
    x = wheel.from_section(np.array([16 / 15 * math.sin(math.pi / 15)]), p)
    jac, _ = hybrid.map_jacobian_variational(wheel, x, p)
    ev = multipliers(jac)
    assert abs(ev[-1]) < 1e-10 and ev[0].real == pytest.approx(4 / 9, abs=1e-9)


def test_newton_on_a_known_system():
    res = newton(
        lambda q: np.array([q[0] ** 2 - 2, q[0] * q[1] - 1]),
        lambda q: np.array([[2 * q[0], 0], [q[1], q[0]]]),
        [1.0, 1.0],
    )
    assert res.converged
    assert res.x == pytest.approx([math.sqrt(2), 1 / math.sqrt(2)], rel=1e-14)


def test_newton_reports_failure():
    res = newton(lambda q: np.array([q[0] ** 2 + 1]), lambda q: np.array([[2 * q[0]]]), [1.0], max_iter=20)
    assert not res.converged and res.message


def test_map_utilities():
    orbit = iterate(lambda s: 0.5 * s + 1, 10.0)
    assert orbit.converged and orbit.limit == pytest.approx(2.0, abs=1e-12)
    assert bisect_boundary(lambda s: s > math.pi, 0.0, 10.0) == pytest.approx(math.pi, rel=1e-13)
    assert bisect_boundary(lambda s: s > 1e-12, 0.0, 1.0) == pytest.approx(1e-12, rel=1e-12)
    assert solve_scalar(lambda s: s**3 - 8, 1.0, 1.5) == pytest.approx(2.0, rel=1e-13)


def test_simulate_runs_events_and_keeps_time(wheel):
    p = np.array([6, math.pi / 4, 0.5])
    t, xs, events, status = hybrid.simulate(wheel, wheel.from_section(np.array([2.0]), p), p, n_events=5)
    assert status == "ok" and len(events) == 5
    assert np.all(np.diff([ev[0] for ev in events]) > 0)
    assert np.all(np.diff(t) >= 0)
