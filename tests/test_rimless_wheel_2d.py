"""Closed forms of the 2D rimless wheel: internal consistency (the claims compare with numerics)."""

import math

import mpmath
import numpy as np
import pytest
import sympy as sp

from pdtk import ParameterError
from pdtk.derivations import rimless_wheel_2d as rw
from pdtk.errors import UndefinedError

CF = rw.closed_forms()
P15 = rw.PARAMS.resolve({"slope": math.pi / 15})


def ev(expr, prm=P15, **kw):
    return float(CF.evaluate(expr, prm, **kw))


def test_return_map_branches_and_undefined_points():
    dn, up, c = ev(CF.dn_z), ev(CF.up_z), ev(CF.c)
    mu2 = ev(CF.mu) ** 2
    assert ev(CF.return_map, z=dn + 0.1) == pytest.approx(mu2 * (dn + 0.1 + c))
    assert ev(CF.return_map, z=0.5 * dn) == pytest.approx(-mu2 * 0.5 * dn)
    assert ev(CF.return_map, z=0.5 * up) == pytest.approx(-mu2 * 0.5 * up)
    assert ev(CF.return_map, z=up - 0.1) == pytest.approx(mu2 * (up - 0.1 + c))
    exact_dn = CF.dn_z.subs(CF.subs(P15))  # exactly on the separatrix (a float is a hair off it)
    with pytest.raises(UndefinedError, match="separatrix"):
        CF.evaluate(CF.return_map, P15, z=exact_dn)


def test_steep_map_has_the_reversal_branch():
    p = rw.PARAMS.resolve({"slope": math.pi / 4})
    c = ev(CF.c, p)
    assert ev(CF.return_map, p, z=-0.5 * c) == pytest.approx(ev(CF.mu, p) ** 2 * 0.5 * c)
    with pytest.raises(UndefinedError):
        CF.evaluate(CF.return_map, p, z=-CF.c.subs(CF.subs(p)))  # grazing start


@pytest.mark.parametrize("m", [1, 2, 3, 5])
def test_sequences_are_preimages_under_the_closed_form_map(m):
    with mpmath.workdps(40):
        for seq, target in ((CF.up_z_m, CF.up_z), (CF.up_zbar_m, CF.up_zbar)):
            z = CF.evaluate(seq, P15, 35, m=m)
            for _ in range(m):
                z = CF.evaluate(CF.return_map, P15, 35, z=z)
            assert abs(z - CF.evaluate(target, P15, 35)) < 1e-25
    slow = rw.PARAMS.resolve({"slope": math.pi / 50})
    with mpmath.workdps(40):
        z = CF.evaluate(CF.dn_z_m, slow, 35, m=m)
        for _ in range(m):
            z = CF.evaluate(CF.return_map, slow, 35, z=z)
        assert abs(z - CF.evaluate(CF.dn_z, slow, 35)) < 1e-25


def test_ordering_2_31_2_32():
    """up z_m < up zbar_m < up z < up zbar < 0, and up z_{m+1} < up zbar_{m+1} < up z_m (alpha_c < alpha < pi/n)."""
    up, zbar = ev(CF.up_z), ev(CF.up_zbar)
    assert up < zbar < 0
    prev = up
    for m in range(1, 6):
        zm, zbm = ev(CF.up_z_m, m=m), ev(CF.up_zbar_m, m=m)
        assert zm < zbm < prev
        prev = zm


def test_basin_classification_matches_iterating_the_closed_form_map():
    dn = ev(CF.dn_z)
    for z0 in np.linspace(-5, 2, 29):
        if min(abs(z0 - b) for b in (dn, ev(CF.up_z), ev(CF.up_zbar))) < 1e-6:
            continue
        z = z0
        for _ in range(40):  # mu^80 ~ 1e-14
            z = ev(CF.return_map, z=z)
        assert CF.basin(P15, z0) == ("stop" if abs(z) < 1e-12 else "limit_cycle")


def test_alpha_c_is_bracketed_and_has_30_digits():
    with mpmath.workdps(40):
        a = CF.alpha_c(P15, 30)
        assert 0 < a < mpmath.pi / 6
        g = CF.g_seed.subs({rw.n: 6, rw.J2: sp.Rational(1, 2), rw.alpha: sp.Float(str(a), 40)})
        assert abs(sp.N(g, 40)) < 1e-30
    # the spurious root above pi/n (n = 3, 2J = 1, g(pi/2) > 0, guide section 2.7) is not returned
    p3 = rw.PARAMS.resolve({"n": 3, "inertia": 1.0})
    assert float(CF.alpha_c(p3, 20)) < math.pi / 3


def test_linear_closed_forms_equal_the_seed():
    assert sp.simplify(CF.linear_alpha_c - CF.linear_alpha_c_seed) == 0  # eq. 2.80
    w = sp.Symbol("w", positive=True)
    seed_275 = CF.mu * sp.sqrt(w**2 + 4 * CF.lambda2 * rw.alpha * sp.pi / rw.n)  # eq. 2.75
    assert sp.simplify(CF.linear_map(w) ** 2 - seed_275**2) == 0  # both sides are >= 0


def test_summary_is_in_the_seed_variables():
    summary = CF.summary()
    assert str(summary["mu (eq. 2.8)"]) == "mu"
    assert str(summary["DP(lc z*) (eq. 2.27)"]) == "mu**2"


def test_closed_forms_validate_plain_mappings():
    with pytest.raises(ParameterError, match="`n`"):
        CF.evaluate(CF.mu, {"n": 2})
    assert float(CF.evaluate(CF.mu, {"n": 4, "inertia": 0.0})) == pytest.approx(0.0, abs=1e-30)
