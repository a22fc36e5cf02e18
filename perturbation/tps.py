"""Truncated power series with mpmath coefficients: fast numeric Taylor arithmetic in one variable.

``TPS([c0, c1, ...], n)`` is ``c0 + c1 e + ... + O(e^n)``. Arithmetic, integer powers, ``sin``,
``cos``, ``exp`` and ``sqrt`` are supported, which is enough to push a series through the guard,
reset and saltation expressions of a model (evaluated with :func:`lambdify`).
"""

from __future__ import annotations

import mpmath
import sympy as sp


class TPS:
    __slots__ = ("c", "n")

    def __init__(self, coeffs, n: int):
        self.n = n
        c = [
            mpmath.mpc(v) if isinstance(v, complex) else mpmath.mpf(v) if not isinstance(v, mpmath.mpc) else v
            for v in list(coeffs)[:n]
        ]
        self.c = c + [mpmath.mpf(0)] * (n - len(c))

    @staticmethod
    def _lift(other, n):
        return other if isinstance(other, TPS) else TPS([other], n)

    def __add__(self, other):
        o = self._lift(other, self.n)
        return TPS([a + b for a, b in zip(self.c, o.c)], min(self.n, o.n))

    __radd__ = __add__

    def __neg__(self):
        return TPS([-a for a in self.c], self.n)

    def __sub__(self, other):
        return self + (-self._lift(other, self.n))

    def __rsub__(self, other):
        return self._lift(other, self.n) - self

    def __mul__(self, other):
        if not isinstance(other, TPS):
            return TPS([a * other for a in self.c], self.n)
        n = min(self.n, other.n)
        out = [mpmath.mpf(0)] * n
        for i, a in enumerate(self.c[:n]):
            if a == 0:
                continue
            for j in range(n - i):
                out[i + j] += a * other.c[j]
        return TPS(out, n)

    __rmul__ = __mul__

    def reciprocal(self):
        if self.c[0] == 0:
            raise ZeroDivisionError("series with zero constant term has no reciprocal")
        inv = [mpmath.mpf(0)] * self.n
        inv[0] = 1 / self.c[0]
        for k in range(1, self.n):
            inv[k] = -sum(self.c[j] * inv[k - j] for j in range(1, k + 1)) / self.c[0]
        return TPS(inv, self.n)

    def __truediv__(self, other):
        if not isinstance(other, TPS):
            return self * (1 / mpmath.mpf(other) if not isinstance(other, mpmath.mpc) else 1 / other)
        return self * other.reciprocal()

    def __rtruediv__(self, other):
        return self._lift(other, self.n) * self.reciprocal()

    def __pow__(self, k):
        if isinstance(k, TPS) or int(k) != k:
            return exp(log(self) * k)
        k = int(k)
        if k < 0:
            return (self ** (-k)).reciprocal()
        out = TPS([1], self.n)
        base = self
        while k:
            if k & 1:
                out = out * base
            base = base * base
            k >>= 1
        return out

    def _nilpotent(self):
        return TPS([0, *self.c[1:]], self.n)

    def __repr__(self):
        return f"TPS({[mpmath.nstr(v, 8) for v in self.c]})"


def divide(a: TPS, b: TPS, tol) -> TPS:
    """``a / b`` when ``b`` starts at a power ``e^v`` (v >= 0) and ``a`` vanishes to the same order.

    The quotient is known to ``n - v`` terms. Leading coefficients below ``tol`` count as zero.
    """
    n = min(a.n, b.n)
    v = next((i for i, c in enumerate(b.c[:n]) if abs(c) > tol), None)
    if v is None:
        raise ZeroDivisionError("division by a series that vanishes to every computed order")
    if any(abs(c) > tol * 1e6 for c in a.c[:v]):
        raise ZeroDivisionError("the quotient has a pole (numerator does not vanish to the denominator's order)")
    m = n - v
    return TPS(a.c[v:n], m) * TPS(b.c[v:n], m).reciprocal()


def _series_fn(x: TPS, derivs):
    """f(c0 + h) = sum f^(j)(c0) h^j / j! for the nilpotent part h."""
    h = x._nilpotent()
    out = TPS([derivs(0)], x.n)
    power = TPS([1], x.n)
    fact = mpmath.mpf(1)
    for j in range(1, x.n):
        power = power * h
        fact *= j
        out = out + power * (derivs(j) / fact)
    return out


def sin(x):
    if not isinstance(x, TPS):
        return mpmath.sin(x)
    s, c = mpmath.sin(x.c[0]), mpmath.cos(x.c[0])
    return _series_fn(x, lambda j: [s, c, -s, -c][j % 4])


def cos(x):
    if not isinstance(x, TPS):
        return mpmath.cos(x)
    s, c = mpmath.sin(x.c[0]), mpmath.cos(x.c[0])
    return _series_fn(x, lambda j: [c, -s, -c, s][j % 4])


def exp(x):
    if not isinstance(x, TPS):
        return mpmath.exp(x)
    e = mpmath.exp(x.c[0])
    return _series_fn(x, lambda j: e)


def log(x):
    if not isinstance(x, TPS):
        return mpmath.log(x)
    c0 = x.c[0]
    return _series_fn(x, lambda j: mpmath.log(c0) if j == 0 else (-1) ** (j - 1) * mpmath.factorial(j - 1) / c0**j)


def sqrt(x):
    if not isinstance(x, TPS):
        return mpmath.sqrt(x)
    return exp(log(x) * mpmath.mpf("0.5"))


MODULE = {"sin": sin, "cos": cos, "exp": exp, "log": log, "sqrt": sqrt, "pi": mpmath.pi}


def lambdify(args, expr):
    """A function of TPS (or mpmath) arguments evaluating the sympy ``expr``."""
    return sp.lambdify(args, expr, modules=[MODULE, "mpmath"])
