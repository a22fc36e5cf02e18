"""Series in a small parameter, order by order: explicit expressions, integrals, implicit equations.

* :func:`expand` -- Taylor/Laurent/Puiseux series of an explicit expression.
* :func:`expand_integral` -- series of a parameter-dependent definite integral (limits may move).
* :func:`solve_implicit` -- branches ``x(eps)`` of ``F(x, eps) = 0``: the leading exponent and
  coefficient from the Newton polygon (so exponents are found, not assumed), then each further
  coefficient from one linear equation (regular perturbation in ``eps**(1/q)``).
* :func:`observed_order` -- the rate at which a truncation error shrinks, for checking a series
  against exact values.

The truncation order is always an argument; results carry it (``Series.order``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import mpmath
import sympy as sp

__all__ = [
    "Series",
    "expand",
    "expand_integral",
    "solve_implicit",
    "newton_polygon",
    "observed_order",
    "invert",
    "compose",
]


@dataclass(frozen=True)
class Series:
    """``sum(c * var**e for e, c in terms) + O(var**order)``; exponents are rationals, increasing."""

    var: sp.Symbol
    terms: tuple[tuple[sp.Rational, sp.Expr], ...]
    order: sp.Rational

    def expr(self) -> sp.Expr:
        """The truncated sum (without the O term)."""
        return sp.Add(*[c * self.var**e for e, c in self.terms])

    def coefficient(self, exponent) -> sp.Expr:
        exponent = sp.Rational(exponent)
        for e, c in self.terms:
            if e == exponent:
                return c
        if exponent >= self.order:
            raise ValueError(f"exponent {exponent} is beyond the truncation order {self.order}")
        return sp.S.Zero

    @property
    def leading(self) -> tuple[sp.Rational, sp.Expr]:
        return self.terms[0]

    def truncate(self, order) -> Series:
        order = sp.Rational(order)
        if order > self.order:
            raise ValueError(f"cannot truncate at {order}: series known only to O({self.var}**{self.order})")
        return Series(self.var, tuple((e, c) for e, c in self.terms if e < order), order)

    def subs(self, mapping: dict) -> Series:
        return Series(self.var, tuple((e, sp.simplify(c.subs(mapping))) for e, c in self.terms), self.order)

    def evaluate(self, eps, subs: dict | None = None, digits: int = 30) -> mpmath.mpf:
        """The truncated sum at ``var = eps`` (other symbols from ``subs``), with mpmath."""
        with mpmath.workdps(digits + 10):
            total = mpmath.mpf(0)
            for e, c in self.terms:
                cv = sp.N(c.subs(subs or {}), digits + 5)
                total += mpmath.mpf(str(cv)) * mpmath.power(mpmath.mpf(eps), mpmath.mpf(e.p) / e.q)
            return +total

    def __str__(self) -> str:
        return f"{sp.sstr(self.expr())} + O({self.var}**{self.order})"

    # -- arithmetic with order tracking: a result is known to the least relative order ---------
    @property
    def lowest(self) -> sp.Expr:
        """Leading exponent (the truncation order for a series with no known term)."""
        return self.terms[0][0] if self.terms else self.order

    @property
    def relative_order(self) -> sp.Expr:
        return self.order - self.lowest

    @classmethod
    def exact(cls, expr: sp.Expr, var: sp.Symbol) -> Series:
        """A finite sum of powers of ``var``, known to all orders."""
        return cls(var, tuple(_collect(expr, var).items()), sp.oo)

    def _q(self, other: Series | None = None) -> int:
        exps = [e for e, _ in self.terms] + ([e for e, _ in other.terms] if other is not None else [])
        finite = [o for o in (self.order, other.order if other is not None else sp.oo) if o.is_finite]
        return _lcm_den([*exps, *finite]) if exps or finite else 1

    def _result(self, expr: sp.Expr, lowest, rel, other: Series | None = None) -> Series:
        order = lowest + rel
        if order == sp.oo:
            return Series.exact(sp.expand(expr), self.var)
        return expand(expr, self.var, order, q=self._q(other))

    def __add__(self, other: Series) -> Series:
        order = min(self.order, other.order)
        terms = _collect(self.expr() + other.expr(), self.var)
        return Series(self.var, tuple((e, c) for e, c in terms.items() if e < order), order)

    def __neg__(self) -> Series:
        return Series(self.var, tuple((e, -c) for e, c in self.terms), self.order)

    def __sub__(self, other: Series) -> Series:
        return self + (-other)

    def __mul__(self, other: Series) -> Series:
        rel = min(self.relative_order, other.relative_order)
        return self._result(self.expr() * other.expr(), self.lowest + other.lowest, rel, other)

    def __truediv__(self, other: Series) -> Series:
        if not other.terms:
            raise ZeroDivisionError("division by a series with no known term")
        rel = min(self.relative_order, other.relative_order)
        return self._result(self.expr() / other.expr(), self.lowest - other.lowest, rel, other)

    def __pow__(self, power) -> Series:
        power = sp.Rational(power)
        if not self.terms:
            raise ValueError("power of a series with no known term")
        return self._result(self.expr() ** power, self.lowest * power, self.relative_order)


def is_zero(c) -> bool:
    """Exact zero, or a numeric coefficient (a Float) that is zero. (SymPy >= 1.13 makes
    ``Float(0) == 0`` False, so a plain comparison would keep numeric zeros.)"""
    c = sp.sympify(c)
    return c.is_zero is True or (c.is_Number and c == 0.0)


def _collect(expr: sp.Expr, var: sp.Symbol) -> dict[sp.Rational, sp.Expr]:
    out: dict[sp.Rational, sp.Expr] = {}
    for term in sp.Add.make_args(sp.expand(expr)):
        c, e = term.as_coeff_exponent(var)
        if c.has(var):
            raise ValueError(f"term {term} is not a power of {var} times a coefficient")
        e = sp.Rational(e)
        out[e] = out.get(e, sp.S.Zero) + c
    simplified = {e: sp.simplify(c) for e, c in sorted(out.items())}
    return {e: c for e, c in simplified.items() if not is_zero(c)}


def expand(expr: sp.Expr, var: sp.Symbol, order, q: int = 1) -> Series:
    """Series of ``expr`` in ``var`` about 0, with terms below ``var**order``.

    ``q > 1`` expands in ``t = var**(1/q)`` (for Puiseux series sympy cannot see directly).
    """
    order = sp.Rational(order)
    expr = sp.sympify(expr)
    if q == 1:
        n_req = int(sp.ceiling(order))
        for _ in range(6):  # sympy's n is an integer and, with fractional powers, approximate
            ser = sp.series(expr, var, 0, n_req)
            body, big_o = ser.removeO(), ser.getO()
            got = sp.oo if big_o is None else sp.Rational(big_o.expr.as_coeff_exponent(var)[1])
            if got >= order:
                break
            n_req += 1
        else:
            raise ValueError(f"sympy returned the series only to O({var}**{got}) < requested {order}")
        terms = _collect(body, var)
        return Series(var, tuple((e, c) for e, c in terms.items() if e < order), order)
    t = sp.Dummy("t", positive=True)
    inner = expand(expr.subs(var, t**q), t, order * q)
    terms = tuple((sp.Rational(e, q), c) for e, c in inner.terms)
    return Series(var, terms, order)


def expand_integral(
    integrand: sp.Expr, x: sp.Symbol, a: sp.Expr, b: sp.Expr, var: sp.Symbol, order, q: int = 1
) -> Series:
    """Series in ``var`` of ``integral(integrand, (x, a, b))``; the limits may depend on ``var``.

    The integral is mapped to ``s`` in [0, 1] (``x = a + (b - a) s``), the integrand expanded in
    ``var`` term by term, and each coefficient integrated exactly by sympy.
    """
    s = sp.Dummy("s")
    mapped = integrand.subs(x, a + (b - a) * s) * (b - a)
    ser = expand(mapped, var, order, q=q)
    terms = []
    for e, c in ser.terms:
        val = sp.simplify(sp.integrate(sp.expand(c), (s, 0, 1)))
        if not is_zero(val):
            terms.append((e, val))
    return Series(var, tuple(terms), ser.order)


def newton_polygon(points: dict[int, sp.Rational]) -> list[tuple[sp.Rational, list[int]]]:
    """Lower convex hull of ``{i: v_i}`` (degree in x -> leading exponent in eps).

    Returns ``(gamma, [i...])`` per edge: a branch ``x ~ c eps**gamma`` balances the terms ``i``.
    """
    pts = sorted((i, sp.Rational(v)) for i, v in points.items())
    hull: list[tuple[int, sp.Rational]] = []
    for pt in pts:
        while len(hull) >= 2:
            (x1, y1), (x2, y2) = hull[-2], hull[-1]
            if (y2 - y1) * (pt[0] - x1) >= (pt[1] - y1) * (x2 - x1):
                hull.pop()
            else:
                break
        hull.append(pt)
    edges = []
    for (x1, y1), (x2, y2) in zip(hull, hull[1:]):
        gamma = -(y2 - y1) / (x2 - x1)
        on_edge = [i for i, v in pts if v + gamma * i == y1 + gamma * x1]
        edges.append((sp.Rational(gamma), on_edge))
    return edges


def _lcm_den(values: Sequence[sp.Rational]) -> int:
    q = 1
    for v in values:
        q = q * sp.Rational(v).q // math.gcd(q, sp.Rational(v).q)
    return q


def solve_implicit(
    F: sp.Expr, x: sp.Symbol, var: sp.Symbol, order, *, branch: int = 0, exponent=None, degree: int = 6
) -> Series:
    """A branch ``x(var)`` of ``F(x, var) = 0`` as a series up to ``O(var**order)``.

    The leading exponent is read off the Newton polygon of ``F`` (Taylor in ``x`` to ``degree``,
    each coefficient's leading power of ``var``); pick an edge with ``exponent=`` (default: the
    largest exponent, the smallest root) and a root of its characteristic polynomial with
    ``branch``. Later coefficients follow one at a time from a linear equation, so the root must
    be simple.
    """
    order = sp.Rational(order)
    coeffs: dict[int, sp.Expr] = {}
    leading: dict[int, tuple[sp.Rational, sp.Expr]] = {}
    for i in range(degree + 1):
        ci = sp.diff(F, x, i).subs(x, 0) / sp.factorial(i)
        ci = sp.simplify(ci)
        if is_zero(ci):
            continue
        ser = sp.series(ci, var, 0, 1).removeO()
        lead = None
        for k in range(1, 12):
            if not is_zero(ser):
                terms = _collect(ser, var)
                if terms:
                    e0 = min(terms)
                    lead = (e0, terms[e0])
                    break
            ser = sp.series(ci, var, 0, 1 + 2 * k).removeO()
        if lead is None:
            continue
        coeffs[i] = ci
        leading[i] = lead
    edges = newton_polygon({i: v for i, (v, _) in leading.items()})
    if not edges:
        raise ValueError("no Newton-polygon edge: F has a single term in x")
    if exponent is None:
        gamma, on_edge = max(edges, key=lambda e: e[0])
    else:
        matches = [e for e in edges if e[0] == sp.Rational(exponent)]
        if not matches:
            raise ValueError(f"no Newton-polygon edge with exponent {exponent}; edges: {[e[0] for e in edges]}")
        gamma, on_edge = matches[0]
    X = sp.Symbol("X")
    i0 = min(on_edge)
    char = sp.Add(*[leading[i][1] * X ** (i - i0) for i in on_edge])
    if char.free_symbols == {X} and char.atoms(sp.Float):
        # numeric coefficients: roots at the coefficients' own precision (sympy's solve would round to 15 digits)
        digits = max(15, min(a._prec for a in char.atoms(sp.Float)) * 3 // 10)
        roots = [r for r in sp.Poly(char, X).nroots(n=digits) if not is_zero(r)]
    else:
        roots = [r for r in sp.solve(char, X) if not is_zero(r)]
    if branch >= len(roots):
        raise ValueError(f"edge with exponent {gamma} has {len(roots)} nonzero roots; branch {branch} requested")
    x0 = sp.simplify(roots[branch])
    v_min = leading[i0][0] + gamma * i0
    q = _lcm_den([gamma, *[v for v, _ in leading.values()]])
    t = sp.Dummy("t", positive=True)
    # G(Y, t) = F(t^(q gamma) (x0 + Y), t^q) / t^(q v_min): G(0, 0) = 0, dG/dY(0, 0) != 0
    Y = sp.Dummy("Y")
    G = (F.subs(x, t ** (q * gamma) * (x0 + Y)).subs(var, t**q)) * t ** (-q * v_min)
    dG = sp.diff(G, Y).subs(Y, 0)
    dG0 = sp.simplify(sp.limit(dG, t, 0))
    if is_zero(dG0):
        raise ValueError("the leading coefficient is a multiple root; regular continuation is not possible")
    n_terms = int((order - gamma) * q)
    y_sol = sp.S.Zero
    for k in range(1, n_terms):
        known = sp.series(G.subs(Y, y_sol), t, 0, k + 1).removeO()
        ck = _collect(known, t).get(sp.Rational(k), sp.S.Zero)
        ak = sp.simplify(-ck / dG0)
        y_sol = y_sol + ak * t**k
    terms = _collect(sp.expand(x0 + y_sol), t)
    out = tuple((gamma + sp.Rational(e, q), c) for e, c in terms.items() if gamma + sp.Rational(e, q) < order)
    return Series(var, out, order)


def invert(series: Series, new_var: sp.Symbol) -> Series:
    """The inverse function of ``y = series(x)`` as a (Puiseux) series in ``y = new_var``.

    With ``y = c x^p (1 + O(x^{N-p}))`` known to ``O(x^N)``, ``x(y)`` is known to
    ``O(y^{(N - p + 1)/p})``; the exponents come from the Newton polygon.
    """
    p = series.lowest
    if not series.terms or p <= 0:
        raise ValueError("can only invert a series vanishing at 0 with a known leading term")
    out_order = (series.order - p + 1) / p
    return solve_implicit(new_var - series.expr(), series.var, new_var, out_order)


def compose(outer: Series, inner: Series) -> Series:
    """``outer(inner(y))``: ``outer`` a series in x, ``inner`` gives x as a series in y (x -> 0).

    Orders are tracked: the truncation of ``outer`` and the error of ``inner`` both bound the result.
    """
    y = inner.var
    total = Series.exact(sp.S.Zero, y)
    power = Series.exact(sp.S.One, y)
    k_done = 0
    for e, c in outer.terms:
        if e != int(e) or e < 0:
            raise ValueError("compose: the outer series must have nonnegative integer exponents")
        while k_done < int(e):
            power = power * inner
            k_done += 1
        total = total + Series(y, tuple((ee, c * cc) for ee, cc in power.terms), power.order)
    limit = outer.order * inner.lowest
    return total.truncate(limit) if total.order > limit else total


def observed_order(eps_values: Sequence[float], errors: Sequence[float]) -> float:
    """Least-squares slope of ``log|error|`` against ``log eps``: the rate the error shrinks."""
    xs = [math.log(float(e)) for e in eps_values]
    ys = [math.log(abs(float(r))) for r in errors]
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    return sum((a - mx) * (b - my) for a, b in zip(xs, ys)) / sum((a - mx) ** 2 for a in xs)
