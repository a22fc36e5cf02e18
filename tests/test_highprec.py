"""High-precision (mpmath) hybrid integration: toys with closed forms, falls, and the simplest walker."""

import mpmath
import numpy as np
import pytest
import sympy as sp

from pdtk.derivations.hybrid import Guard, HybridSystem, Section
from pdtk.derivations.params import Domain, Param, ParamSet
from pdtk.numerics import highprec as hp

# A ball y'' = -1 bouncing on a floor, carrying a harmonic oscillator (p, q)' = (q, -p). At the
# floor (terminal) the ball is kicked, v+ = -e v- + c, and the oscillator is halved and shifted,
# (p, q)+ = (p, q)-/2 + (1, 0). The flight time 2v depends on the state, so the section map's
# Jacobian has a saltation term; every quantity is in closed form (see `closed_form`). An optional
# non-terminal "apex" guard (v = 0 going down) kicks p by +1 halfway.
y, v, p, q = sp.symbols("y v p q", real=True)
e, c, H = sp.symbols("e c H", positive=True)
PARAMS = ParamSet(
    (
        Param("e", e, "restitution", 0.3, Domain(0.0, 1.0, low_open=True)),
        Param("c", c, "kick", 0.6, Domain(0.0, None, low_open=True)),
        Param("H", H, "height of the ceiling", 100.0, Domain(0.0, None, low_open=True)),
    ),
    model="kicked_ball",
)
SECTION = Section((v, p, q), sp.Matrix([v, p, q]), sp.Matrix([0, v, p, q]), "on the floor, going up")


def kicked_ball(apex: bool = False) -> HybridSystem:
    guards = [
        Guard("floor", y, -1, sp.Matrix([0, -e * v + c, p / 2 + 1, q / 2]), "bounce and kick", armed=-v),
        Guard("ceiling", y - H, 1, sp.Matrix([y, v, p, q]), "flew away", returns=False),
    ]
    if apex:
        guards.insert(0, Guard("apex", v, -1, sp.Matrix([y, v, p + 1, q]), "kick p", terminal=False))
    return HybridSystem("kicked_ball", PARAMS, (y, v, p, q), sp.Matrix([v, -1, q, -p]), tuple(guards), section=SECTION)


def closed_form(e_, c_, apex: bool):
    """Fixed point (v, p, q), period, section-map Jacobian and multipliers, at the current precision."""
    vs = c_ / (1 - e_)
    T = 2 * vs

    def rot(a):
        return mpmath.matrix([[mpmath.cos(a), mpmath.sin(a)], [-mpmath.sin(a), mpmath.cos(a)]])

    e1, J = mpmath.matrix([1, 0]), mpmath.matrix([[0, 1], [-1, 0]])  # J: d/dt (p, q) = J (p, q)
    shift = rot(vs) * e1 / 2 + e1 if apex else e1
    z = mpmath.lu_solve(mpmath.eye(2) - rot(T) / 2, shift)
    # d(p, q)+/dv: the flight (and apex) times move with v
    dz = J * (rot(T) * z + (rot(vs) * e1 / 2 if apex else mpmath.matrix([0, 0])))
    jac = mpmath.matrix(3, 3)
    jac[0, 0] = e_
    for i in range(2):
        jac[1 + i, 0] = dz[i]
        for j in range(2):
            jac[1 + i, 1 + j] = rot(T)[i, j] / 2
    mults = [e_, mpmath.exp(1j * T) / 2, mpmath.exp(-1j * T) / 2]
    return [vs, z[0], z[1]], T, jac, mults


def _close(a, b, tol):
    return abs(a - b) <= tol


@pytest.mark.parametrize("apex", [False, True])
def test_toy_fixed_point_to_30_digits(apex):
    """Newton at 40 digits reproduces the closed-form fixed point, period, Jacobian and multipliers."""
    with mpmath.workdps(40):
        e_, c_ = mpmath.mpf(3) / 10, mpmath.mpf(6) / 10
        s, T, jac, mults = closed_form(e_, c_, apex)
        fp = hp.MPHybrid(kicked_ball(apex), {"e": 0.3, "c": 0.6}, 40).fixed_point([0.9, 1.0, 0.0])
        tol = mpmath.mpf(10) ** -30
        assert all(_close(a, b, tol) for a, b in zip(fp.s, s))
        assert _close(fp.period, T, tol)
        assert mpmath.mnorm(fp.jacobian - jac, 1) <= tol
        for m in mults:
            assert min(abs(m - z) for z in fp.multipliers) <= tol
    assert mpmath.mp.dps == 15  # no precision leaks out


def test_toy_saltation_matters():
    """The v column of the Jacobian is wrong without the saltation term (the test can fail)."""
    system = kicked_ball()
    mh = hp.MPHybrid(system, {"e": 0.3, "c": 0.6}, 30)
    with mpmath.workdps(30):
        s = [mpmath.mpf(2), mpmath.mpf(1) / 3, mpmath.mpf(-1) / 4]
        step = mh.section_map(s, jacobian=True)
        x0 = mh._from_s(s, mh.p)
        ev = mh.flow(x0, mpmath.matrix(mh._dfrom_s(s, mh.p)))
        no_saltation = mpmath.matrix(mh._guards[0]["dreset"](ev.x_minus, mh.p)) * ev.phi_minus
        # central differences of the map at 30 digits
        h = mpmath.mpf(10) ** -12
        for j in range(3):
            sp_, sm = list(s), list(s)
            sp_[j] += h
            sm[j] -= h
            col = [(a - b) / (2 * h) for a, b in zip(mh.section_map(sp_).s, mh.section_map(sm).s)]
            assert all(_close(step.jacobian[i, j], col[i], mpmath.mpf(10) ** -18) for i in range(3))
        # rows 1.. of the full-state Jacobian are the section coordinates (v, p, q)
        assert max(abs(no_saltation[1 + i, 0] - step.jacobian[i, 0]) for i in range(3)) > 0.1


def test_toy_certificate_bounds_its_error():
    """The two-precision error estimate covers the true error; a low precision is not certified."""
    cert = hp.certify_fixed_point(kicked_ball(True), {"e": 0.3, "c": 0.6}, [0.9, 1.0, 0.0], dps=(30, 40))
    with mpmath.workdps(50):
        s, T, _, mults = closed_form(mpmath.mpf(3) / 10, mpmath.mpf(6) / 10, True)
        exact = dict(zip(("v", "p", "q", "period"), [*s, T]))
        for name, value in exact.items():
            q_ = cert[name]
            assert abs(q_.value - value) <= q_.error  # the 40-digit value is within the estimate
            assert q_.certified(12) and q_.digits >= 25
    assert cert.certified(12)
    low = hp.certify_fixed_point(kicked_ball(True), {"e": 0.3, "c": 0.6}, [0.9, 1.0, 0.0], dps=(8, 10))
    assert not low.certified(12)
    assert all(q_.digits < 12 for q_ in low.quantities if not q_.zero)
    d = cert.as_dict()
    assert d["certified"] and d["quantities"]["period"]["certified_12"]
    assert "period" in cert.table()


def test_toy_fall_and_no_event_raise():
    system = kicked_ball()
    fast = hp.MPHybrid(system, {"e": 0.3, "c": 0.6, "H": 1.0}, 25)
    with pytest.raises(hp.NoReturnError, match="ceiling"):
        fast.section_map([2, 0, 0])  # apex at 2 > H = 1: the ball leaves
    assert fast.section_map([1, 0, 0]).t == pytest.approx(2.0, abs=1e-20)  # apex 1/2 < H
    short = hp.MPHybrid(system, {"e": 0.3, "c": 0.6}, 25, t_max=3.0)
    with pytest.raises(hp.NoEventError, match="t_max"):
        short.section_map([2, 0, 0])  # lands at t = 4
    with pytest.raises(hp.NewtonError):
        hp.MPHybrid(system, {"e": 0.3, "c": 0.6}, 25).fixed_point([0.9, 1.0, 0.0], max_iter=1)


# The bouncing ball of test_numerics: the floor is non-terminal; the apex (v = 0 going down) is
# terminal but armed only below height h/2, so the higher apexes pass. No section chart.
x, u = sp.symbols("x u", real=True)
r, h = sp.symbols("r h", positive=True)
BALL = HybridSystem(
    name="ball",
    params=ParamSet(
        (
            Param("r", r, "restitution", 0.9, Domain(0.0, 1.0, low_open=True)),
            Param("h", h, "arming height", 1.0, Domain(0.0, None, low_open=True)),
        ),
        model="ball",
    ),
    state=(x, u),
    rhs=sp.Matrix([u, -1]),
    guards=(
        Guard("floor", x, -1, sp.Matrix([x, -r * u]), "bounce", terminal=False),
        Guard("apex", u, -1, sp.Matrix([x, u]), "top of a flight", armed=h / 2 - x),
    ),
)


@pytest.mark.parametrize("r_, h_, v0", [("0.9", "1", "1.5"), ("0.5", "0.3", "0.4"), ("0.7", "1.2", "0.8")])
def test_unarmed_roots_and_non_terminal_resets(r_, h_, v0):
    """Apexes at or above h/2 are not armed; each bounce starts on the floor guard without firing."""
    mh = hp.MPHybrid(BALL, {"r": r_, "h": h_}, 30)
    with mpmath.workdps(30):
        rr, hh, speed = mpmath.mpf(r_), mpmath.mpf(h_), mpmath.mpf(v0)
        t, bounces = 0, 0
        while speed**2 / 2 >= hh / 2:
            t, speed, bounces = t + 2 * speed, speed * rr, bounces + 1
        ev = mh.flow([0, v0])
        assert ev.guard == 1 and len(ev.events) == bounces + 1
        assert abs(ev.t - (t + speed)) < mpmath.mpf(10) ** -25
        assert abs(ev.x_minus[0] - speed**2 / 2) < mpmath.mpf(10) ** -25


def test_blow_up_is_an_error():
    """x' = x^2 from 1 blows up at t = 1: the steps shrink to nothing and the flow says so."""
    w = sp.Symbol("w", real=True)
    pset = ParamSet((Param("a", sp.Symbol("a"), "unused", 1.0, Domain(0.0, None)),), model="blow_up")
    blow = HybridSystem("blow_up", pset, (w,), sp.Matrix([w**2]), (Guard("never", w + 10, -1, sp.Matrix([w])),))
    with pytest.raises(hp.HighPrecError, match="step size underflow at t = 1.0"):
        hp.MPHybrid(blow, {}, 20).flow([1])


def test_taylor_tape_against_mpmath_taylor():
    """Every recurrence (products, quotients, powers, sin/cos, exp, log) against mpmath.taylor."""
    t, u, a = sp.symbols("t u a", real=True)
    f = sp.sin(t + a) * sp.exp(t / 2) / (2 + sp.cos(t)) + sp.log(3 + t) ** 2 + sp.sqrt(1 + t) + t**3
    f = f + (2 + t) ** -2 + (1 + t) ** t + a * t / (1 + t**2)
    with mpmath.workdps(30):
        tape = hp.TaylorTape([1, f], [t, u], {a: sp.Rational(1, 3)})
        series = tape.ode_series([mpmath.mpf(0), mpmath.mpf(0)], 20)[1]
        fn = sp.lambdify(t, f.subs(a, sp.Rational(1, 3)), "mpmath")
        ref = mpmath.taylor(fn, 0, 19)
        assert all(abs(series[k + 1] - ref[k] / (k + 1)) < mpmath.mpf(10) ** -20 for k in range(19))
    with pytest.raises(NotImplementedError, match="Abs"):
        hp.TaylorTape([sp.Abs(t)], [t], {})


def test_exact_params_and_validation():
    system = kicked_ball()
    ex = hp.exact_params(system, {"e": 0.3, "c": "pi/10"})
    assert ex[e] == sp.Rational(3, 10) and ex[c] == sp.pi / 10 and ex[H] == 100
    with pytest.raises(ValueError, match="restitution"):
        hp.exact_params(system, {"e": 1.5})


# ---------------------------------------------------------------------------------------------
# The simplest walker at slope 0.009 (issue 4, "Digits that matter")

GAITS = {"long": (-0.2003, 0.1998, -0.0158), "short": (-0.1939, 0.2039, -0.0151)}


@pytest.fixture(scope="module")
def walker():
    from pdtk.derivations.walker_2d import SIMPLEST_WALKER

    return SIMPLEST_WALKER


@pytest.fixture(scope="module")
def certificates(walker):
    return {k: hp.certify_fixed_point(walker, {"slope": 0.009}, g, dps=(30, 40)) for k, g in GAITS.items()}


@pytest.mark.slow
def test_simplest_walker_falls(walker):
    mh = hp.MPHybrid(walker.derive(), {"slope": 0.009}, 25)
    with pytest.raises(hp.NoReturnError, match="fall"):
        mh.section_map([-0.2, 0.05, 0.0])  # too slow: falls backwards
    with pytest.raises(hp.NoReturnError, match="fall"):
        mh.section_map([-0.2, 0.6, 0.0])  # too fast: falls forwards


@pytest.mark.slow
def test_simplest_walker_certified_to_12_digits(certificates):
    long, short = certificates["long"], certificates["short"]
    for cert in (long, short):
        print(cert.table())
        assert cert.certified(12)
        assert cert.seconds < 180
        assert cert["multiplier 3"].zero  # rank 2: the impact forgets omega_sw-
    assert abs(long["multiplier 1"].value.imag) > 0.5 and abs(long["multiplier 1"].value) < 1  # stable
    assert short["multiplier 1"].value.real > 4  # unstable
    assert long["period"].value > short["period"].value


@pytest.mark.slow
def test_simplest_walker_variational_jacobian_matches_differences(walker, certificates):
    """Saltation at heelstrike: the variational Jacobian against central differences at 40 digits."""
    mh = hp.MPHybrid(walker.derive(), {"slope": 0.009}, 40)
    s = certificates["long"].runs[-1].s
    with mpmath.workdps(40):
        jac = mh.section_map(s, jacobian=True).jacobian
        h = mpmath.mpf(10) ** -13
        for j in range(3):
            sp_, sm = list(s), list(s)
            sp_[j] += h
            sm[j] -= h
            col = [(a - b) / (2 * h) for a, b in zip(mh.section_map(sp_).s, mh.section_map(sm).s)]
            assert all(abs(jac[i, j] - col[i]) < mpmath.mpf(10) ** -20 for i in range(3))


@pytest.mark.slow
def test_simplest_walker_stride_matches_mpmath_odefun(walker, certificates):
    """mpmath's own Taylor integrator (finite-difference coefficients) over one certified stride."""
    mh = hp.MPHybrid(walker.derive(), {"slope": 0.009}, 30)
    run = certificates["long"].runs[-1]
    with mpmath.workdps(30):
        x0 = mh._from_s(run.s, mh.p)
        ev = mh.flow(x0)
        end = mpmath.odefun(lambda t, x: mh._rhs(x, mh.p), 0, x0)(run.period)
        assert abs(ev.t - run.period) < mpmath.mpf(10) ** -27
        assert max(abs(a - b) for a, b in zip(ev.x_minus, end)) < mpmath.mpf(10) ** -27


def _floats(cert):
    s = np.array([float(cert[n].value) for n in ("theta_st", "omega_st", "omega_sw")])
    mults = np.array([complex(cert[f"multiplier {i}"].value) for i in (1, 2, 3)])
    return s, float(cert["period"].value), mults


@pytest.mark.slow
def test_simplest_walker_agrees_with_scipy(walker, certificates):
    from pdtk.analysis import refine
    from pdtk.derivations.hybrid import Guess
    from pdtk.numerics.system import NumericSystem

    system = NumericSystem.of(walker)
    for label, guess in GAITS.items():
        s, tau, mults = _floats(certificates[label])
        rep = refine(system, np.array([0.009]), Guess(label, guess))
        assert rep.found
        assert np.max(np.abs(rep.section - s)) < 1e-10
        assert abs(rep.period - tau) < 1e-10
        for m in mults:
            assert np.min(np.abs(rep.fixed_point.multipliers - m)) < 1e-10 * max(1.0, abs(m))


@pytest.mark.slow
def test_simplest_walker_agrees_with_generated_c(walker, certificates, cc):
    """Newton on the generated C stride map (DOPRI5, rtol 1e-13) lands on the certified gaits."""
    from pdtk.codegen import compile
    from pdtk.numerics.fixedpoints import multipliers, newton
    from pdtk.numerics.hybrid import jacobian_fd

    sim = compile("simplest_walker", "c")
    par = np.array([0.009])

    def stride(x):
        out, t, guard, status = sim.section_map(x, par, rtol=1e-13, atol=1e-14)
        assert status == 0 and guard == 0, sim.status_message(status)
        return out, t

    for label, guess in GAITS.items():
        s, tau, mults = _floats(certificates[label])
        res = newton(lambda x: stride(x)[0] - x, lambda x: jacobian_fd(lambda z: stride(z)[0], x) - np.eye(3), guess)
        assert res.converged
        assert np.max(np.abs(res.x - s)) < 1e-10
        assert abs(stride(res.x)[1] - tau) < 1e-10
        # finite differences of a 1e-13 map resolve the multipliers to ~1e-6 only
        fd = multipliers(jacobian_fd(lambda z: stride(z)[0], s, step=1e-5))
        for m in mults:
            assert np.min(np.abs(fd - m)) < 1e-5 * max(1.0, abs(m))
