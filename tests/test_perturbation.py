"""The perturbation layer on problems with known series."""

import math

import mpmath
import pytest
import sympy as sp

from pdtk.perturbation import Series, expand, expand_integral, newton_polygon, observed_order, solve_implicit

eps = sp.Symbol("epsilon", positive=True)
x = sp.Symbol("x")


def test_expand_taylor_laurent_puiseux():
    s = expand(sp.exp(eps) / eps, eps, 3)
    assert [e for e, _ in s.terms] == [-1, 0, 1, 2]
    assert s.coefficient(2) == sp.Rational(1, 6)
    p = expand(sp.sqrt(eps) * (1 + eps) ** sp.Rational(1, 3), eps, sp.Rational(7, 2))
    assert [e for e, _ in p.terms] == [sp.Rational(1, 2), sp.Rational(3, 2), sp.Rational(5, 2)]
    assert p.coefficient(sp.Rational(3, 2)) == sp.Rational(1, 3)
    q = expand(sp.sqrt(1 + sp.sqrt(eps)), eps, 2, q=2)
    assert q.coefficient(sp.Rational(1, 2)) == sp.Rational(1, 2)
    assert q.coefficient(1) == -sp.Rational(1, 8)


def test_truncation_order_is_enforced():
    s = expand(sp.sin(eps), eps, 6)
    assert s.truncate(4).order == 4 and len(s.truncate(4).terms) == 2
    with pytest.raises(ValueError, match="truncation order"):
        s.coefficient(7)
    with pytest.raises(ValueError):
        s.truncate(9)


def test_expand_integral_with_moving_limits():
    # integral_0^eps cos(t) dt = sin(eps)
    t = sp.Symbol("t")
    s = expand_integral(sp.cos(t), t, 0, eps, eps, 8)
    assert sp.simplify(s.expr() - sp.sin(eps).series(eps, 0, 8).removeO()) == 0


def test_newton_polygon_edges():
    edges = newton_polygon({0: 4, 1: 1, 2: 2})
    assert [e[0] for e in edges] == [3, -1]


def test_implicit_regular_root():
    # x = eps + x^2: x = eps + eps^2 + 2 eps^3 + 5 eps^4 + 14 eps^5 (Catalan numbers)
    s = solve_implicit(x - eps - x**2, x, eps, 6)
    assert [c for _, c in s.terms] == [1, 1, 2, 5, 14]


def test_implicit_puiseux_exponents_are_found():
    # x^3 = eps (1 + x): x = eps^(1/3) + eps^(2/3)/3 + ...
    s = solve_implicit(x**3 - eps * (1 + x), x, eps, sp.Rational(5, 3))
    assert s.leading == (sp.Rational(1, 3), 1)
    assert s.coefficient(sp.Rational(2, 3)) == sp.Rational(1, 3)
    with mpmath.workdps(30):
        e0 = mpmath.mpf("1e-6")
        exact = mpmath.findroot(lambda v: v**3 - e0 * (1 + v), 0.01)
        assert abs(s.evaluate(e0) - exact) < 1e-9  # next term is O(eps^(5/3)) ~ 1e-10


def test_implicit_picks_the_edge():
    # eps x^2 - x + 1 = 0: small root 1 + eps + 2 eps^2..., large root ~ 1/eps
    F = eps * x**2 - x + 1
    small = solve_implicit(F, x, eps, 3)
    large = solve_implicit(F, x, eps, 1, exponent=-1)
    assert [c for _, c in small.terms] == [1, 1, 2]
    assert large.leading == (-1, 1)


def test_observed_order():
    ns = [100, 200, 400]
    assert observed_order([1 / n for n in ns], [3.0 / n**3 for n in ns]) == pytest.approx(3.0)
    assert math.isfinite(observed_order([0.1, 0.01], [1e-2, 1e-4]))


def test_series_arithmetic_tracks_orders():
    a = expand(sp.exp(eps), eps, 4)  # known to O(eps^4)
    b = expand(sp.sqrt(eps) * (1 + eps), eps, sp.Rational(5, 2))  # relative order 2
    prod = a * b
    assert prod.order == sp.Rational(5, 2)  # sqrt(eps) leading, relative order min(4, 2)
    exact = expand(sp.exp(eps) * sp.sqrt(eps) * (1 + eps), eps, sp.Rational(5, 2))
    assert sp.simplify(prod.expr() - exact.expr()) == 0
    quot = Series.exact(2 * eps, eps) / b
    assert quot.lowest == sp.Rational(1, 2) and quot.order == sp.Rational(5, 2)
    assert sp.simplify(quot.expr() - expand(2 * sp.sqrt(eps) / (1 + eps), eps, sp.Rational(5, 2)).expr()) == 0
    root = a ** sp.Rational(1, 2)
    assert root.order == 4 and root.coefficient(1) == sp.Rational(1, 2)


def test_walker_jacobian_series_is_right_order_by_order():
    """The simplest walker's section-map Jacobian as a series in eps, truncated after eps^2 and
    after eps^4, against the mpmath Jacobian at gamma(eps): errors shrink as eps^4 and eps^6
    (a missing cross term y_1 y_3 once left an eps^4 error in the eps^4 truncation)."""
    import mpmath
    import numpy as np

    from pdtk.derivations import walker_2d as w
    from pdtk.numerics.highprec import MPHybrid
    from pdtk.perturbation.periodic import EPS, PeriodicExpansion

    system = w.SIMPLEST_WALKER.derive()
    base = {w.theta_st: 0, w.theta_sw: sp.pi, w.omega_st: 0, w.omega_sw: 0}
    pe = PeriodicExpansion(system, base, w.alpha, (0, -1), order=5)
    ex = pe.expand(sorted(pe.tau0_roots(0.5, 6.6))[1])
    jac = pe.jacobian(ex, 4)
    epss = (0.01, 0.005)
    numeric = []
    for e in epss:
        slope = mpmath.mpf(sum(float(c) * e**k for k, c in enumerate(ex.gamma)))
        start = [sum(float(s[i]) * e**k for k, s in enumerate(ex.section)) for i in range(3)]
        numeric.append(np.array(MPHybrid(system, {"slope": slope}, 25).fixed_point(start).jacobian.tolist(), float))
    for keep, rate in ((2, 4), (4, 6)):
        trunc = jac.applyfunc(
            lambda x, keep=keep: sum(x.coeff(EPS, k) * EPS**k for k in range(1, keep + 1)) + x.subs(EPS, 0)
        )
        errs = [np.max(np.abs(n - np.array(trunc.subs(EPS, e).evalf(25), float))) for e, n in zip(epss, numeric)]
        assert math.log(errs[0] / errs[1]) / math.log(2) == pytest.approx(rate, abs=0.1)
