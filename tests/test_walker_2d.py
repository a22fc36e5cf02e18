"""The 2D walkers: derivation cross-checks, heelstrike detection, gaits, bad input, continuation."""

import json
import math

import numpy as np
import pytest
import sympy as sp

from pdtk.analysis import fixed_points, refine
from pdtk.cli import main
from pdtk.derivations import walker_2d as w
from pdtk.derivations.hybrid import Guess
from pdtk.derivations.mechanics import equations_of_motion
from pdtk.errors import ParameterError
from pdtk.numerics.continuation import MapFunction, continue_branch, homotopy, switch_period_doubling
from pdtk.studies import walker_2d as st

RNG = np.random.default_rng(5)


def _points(k=4):
    for _ in range(k):
        th, sw, om, ow = RNG.uniform(-0.4, 0.4), RNG.uniform(2.6, 3.6), RNG.uniform(-1, 1), RNG.uniform(-1, 1)
        yield {
            w.theta_st: th,
            w.theta_sw: sw,
            w.omega_st: om,
            w.omega_sw: ow,
            w.alpha: RNG.uniform(0, 0.1),
            w.I: RNG.uniform(0.01, 0.2),
            w.x: RNG.uniform(-0.1, 0.1),
            w.z: RNG.uniform(0.5, 0.99),
        }


def _value(expr, point):
    return complex(sp.sympify(expr).subs(point).evalf(20))


def test_kane_and_lagrange_give_the_same_equations():
    kane = w.MODEL.derive().eom
    lag = equations_of_motion(w.MECHANICS, "lagrange")
    for pt in _points():
        for i in range(2):
            assert _value(kane.forcing[i] - lag.forcing[i], pt) == pytest.approx(0, abs=1e-12)
            for j in range(2):
                assert _value(kane.mass_matrix[i, j] - lag.mass_matrix[i, j], pt) == pytest.approx(0, abs=1e-12)


def test_heelstrike_by_angular_momentum_equals_impulse_momentum():
    form = w.heelstrike_impulse()
    T = w.heelstrike().matrix
    for pt in _points(3):
        m = np.array(form.mass_matrix.subs(pt).evalf(20), dtype=float)
        jc = np.array(form.contact_jacobian.subs(pt).evalf(20), dtype=float)
        rel = np.array(form.relabel_jacobian.evalf(20), dtype=float)
        k = jc.shape[0]
        big = np.block([[m, -jc.T], [jc, np.zeros((k, k))]])
        for col, u in enumerate(np.eye(2)):
            qd = np.concatenate([[0.0, 0.0], u])
            sol = np.linalg.solve(big, np.concatenate([m @ qd, np.zeros(k)]))
            expected = rel @ sol[2:4]
            got = [_value(T[r, col], pt).real for r in range(2)]
            assert got == pytest.approx(expected, abs=1e-12)


def test_heelstrike_loses_kinetic_energy():
    """A plastic impact dissipates: kinetic energy after heelstrike <= before, on the guard (the
    potential is measured from the stance foot, so it jumps with the relabelling)."""
    system = w.MODEL.derive()
    reset = system.guard("heelstrike").reset
    kinetic = system.energy - system.energy.subs({w.omega_st: 0, w.omega_sw: 0})
    for pt in _points(3):
        pt[w.theta_sw] = math.pi - 2 * pt[w.theta_st]
        after = {s: reset[i].subs(pt) for i, s in enumerate(w.STATE)}
        after.update({k: v for k, v in pt.items() if k not in w.STATE})
        assert 0 < _value(kinetic, after).real < _value(kinetic, pt).real


def test_relabel_puts_the_guard_onto_the_section():
    """After heelstrike theta_sw+ = pi - 2 theta_st+ (eq. 5.10 in the new labels)."""
    th = sp.Symbol("th")
    q_plus = w.relabel([th, sp.pi - 2 * th])
    assert sp.simplify(q_plus[1] - (sp.pi - 2 * q_plus[0])) == 0


def test_heelstrike_guard_is_the_stance_dependent_factor_of_the_foot_height():
    height, heel, _ = w.geometry()
    for pt in _points(3):
        assert _value(height, pt).real == pytest.approx(
            2 * math.cos(pt[w.theta_sw] / 2) * _value(heel, pt).real, abs=1e-12
        )


def test_the_scuffing_root_does_not_end_the_step():
    """From just after heelstrike the swing foot passes the ramp (legs parallel) mid-step; the
    step ends only at the heelstrike with the stance leg past the slope normal."""
    sim = st.c_sim("walker_2d")
    p = st.vector("walker_2d", st.FIG_5_5)
    x0 = np.array([-0.1849, math.pi + 2 * 0.1849, 0.2081, -0.0221])
    xe, t, guard, status = sim.flow(x0, p)
    assert status == 0 and guard == 0
    assert xe[0] > 0 and xe[1] == pytest.approx(math.pi - 2 * xe[0], abs=1e-9)
    assert t > 3.0


def test_energy_is_conserved_between_heelstrikes():
    from pdtk.generated.walker_2d import walker_2d_np as gen

    p = st.vector("walker_2d", st.FIG_5_5)
    x0 = np.array([-0.1849, math.pi + 2 * 0.1849, 0.2081, -0.0221])
    xe, *_ = st.c_sim("walker_2d").flow(x0, p, rtol=1e-12, atol=1e-14)
    assert abs(gen.energy(xe, p) - gen.energy(x0, p)) < 1e-10


def test_simplest_walker_is_the_point_mass_limit():
    rhs = w.SIMPLEST_WALKER.derive().rhs
    a, th, sw, om = w.alpha, w.theta_st, w.theta_sw, w.omega_st
    assert sp.simplify(rhs[2] - sp.sin(a + th)) == 0  # eq. 5.23
    assert sp.simplify(rhs[3] - (-(om**2 - sp.cos(a + th)) * sp.sin(sw) - sp.sin(a + th))) == 0  # eq. 5.24


def test_simplest_walker_has_both_gaits(capsys):
    assert main(["limit-cycle", "simplest_walker", "--param", "slope=0.009", "--json"]) == 0
    gaits = {g["label"]: g for g in json.loads(capsys.readouterr().out)["fixed_points"]}
    long_, short = gaits["long-period gait"], gaits["short-period gait"]
    assert long_["found"] and short["found"]
    assert long_["stable"] and not short["stable"]
    assert long_["period"] > short["period"]
    assert long_["section"]["theta_st"] == pytest.approx(-0.200310900544247, abs=1e-9)


def test_gaits_past_the_series_anchor_are_reached_by_continuation():
    reports = fixed_points(w.SIMPLEST_WALKER, w.SIMPLEST_PARAMS.resolve({"slope": 0.016}))
    long_ = next(r for r in reports if r.label.startswith("long"))
    assert long_.found and not long_.stable  # past the period doubling at 0.01509
    assert min(long_.fixed_point.multipliers, key=lambda m: m.real).real < -1


def test_no_gait_beyond_the_fold_is_reported_with_the_reason():
    reports = fixed_points(w.MODEL, w.PARAMS.resolve({"x": 0.002}))
    main_gait = reports[0]
    assert not main_gait.found and "folds back" in main_gait.message and "x=0.00098" in main_gait.message


@pytest.mark.parametrize("model", ["walker_2d", "simplest_walker"])
def test_gaits_need_a_downhill_slope(model, capsys):
    assert main(["limit-cycle", model, "--param", "slope=-0.01"]) == 2
    err = capsys.readouterr().err
    assert "slope = -0.01" in err and "slope > 0" in err and "Traceback" not in err


def test_nonphysical_inertia_is_rejected_by_name():
    with pytest.raises(ParameterError, match="inertia"):
        w.PARAMS.resolve({"inertia": -0.1})


def test_a_falling_start_is_not_a_gait():
    system = st.scipy_system("simplest_walker")
    report = refine(system, np.array([0.009]), Guess("fall", (-0.5, 0.05, 0.0)))
    assert not report.found and "no fixed point found" in report.message


# -- continuation on a map with known bifurcations: s -> lam - s^2 ---------------------------------


def _quadratic(s, lam):
    return np.array([lam - s[0] ** 2]), 1.0


def test_continuation_locates_fold_and_period_doubling():
    fmap = MapFunction(_quadratic)
    br = continue_branch(fmap, np.array([0.4]), 0.56, 2.0, ds=0.05, lam_scale=1.0)  # s = 0.4 at lam = 0.56
    pd = [b for b in br.bifurcations if b.kind == "period_doubling"]
    assert len(pd) == 1 and pd[0].lam == pytest.approx(0.75, abs=1e-8) and pd[0].s[0] == pytest.approx(0.5, abs=1e-8)
    back = continue_branch(fmap, np.array([0.4]), 0.56, -1.0, ds=0.05)
    folds = [b for b in back.bifurcations if b.kind == "fold"]
    assert len(folds) == 1 and folds[0].lam == pytest.approx(-0.25, abs=1e-8)
    two = switch_period_doubling(_quadratic, pd[0])
    assert two is not None
    s2, lam2 = two
    assert lam2 > 0.75  # the period-2 orbit s = (1 +- sqrt(4 lam - 3))/2 exists above 3/4
    assert s2[0] == pytest.approx((1 + math.copysign(1, s2[0] - 0.5) * math.sqrt(4 * lam2 - 3)) / 2, abs=1e-8)


def test_homotopy_reports_a_fold():
    s, why, t = homotopy(lambda s, t: _quadratic(s, 0.56 - 2 * t), np.array([0.4]))  # lam from 0.56 to -1.44
    assert s is None and "folds back" in why
    assert 0.56 - 2 * t == pytest.approx(-0.25, abs=1e-8)
