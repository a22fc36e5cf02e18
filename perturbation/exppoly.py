"""Exponential polynomials: exact solutions of linear constant-coefficient ODEs with such forcing.

An :class:`ExpPoly` is ``sum_k c_k s^m_k exp(lambda_k s)`` with complex coefficients held in mpmath
(so coefficients come out to as many digits as asked). Products of exponential polynomials are
exponential polynomials, so regular perturbation of a flow whose linear part is constant needs
nothing else: each order is ``y' - B y = F(s)`` with ``F`` known, solved exactly by
:func:`solve_linear` (diagonalising ``B``; resonant terms gain a power of ``s``).

Exponents are shared through an :class:`Exponents` registry so equal exponents reached by
different products (``T - T`` and ``iT - iT``) merge into one term.
"""

from __future__ import annotations

from collections.abc import Sequence

import mpmath


class Exponents:
    """The distinct exponent values of one computation, merged when equal to ``digits`` digits
    (values are hashed after rounding, so lookups are O(1))."""

    def __init__(self, digits: int = 24):
        self.values: list = []
        self.scale = mpmath.mpf(10) ** digits
        self._index: dict = {}
        self._sums: dict = {}

    def add(self, i: int, j: int) -> int:
        """Index of values[i] + values[j] (cached: products of exponential polynomials repeat)."""
        key = (i, j) if i <= j else (j, i)
        out = self._sums.get(key)
        if out is None:
            out = self._sums[key] = self.index(self.values[i] + self.values[j])
        return out

    def index(self, value) -> int:
        value = mpmath.mpc(value)
        key = (int(mpmath.nint(value.real * self.scale)), int(mpmath.nint(value.imag * self.scale)))
        idx = self._index.get(key)
        if idx is None:
            idx = self._index[key] = len(self.values)
            self.values.append(value)
        return idx


class ExpPoly:
    """``sum c s^m exp(lam s)`` with terms keyed by (exponent index, m)."""

    __slots__ = ("reg", "terms")

    def __init__(self, reg: Exponents, terms: dict | None = None):
        self.reg = reg
        self.terms = {k: v for k, v in (terms or {}).items() if v != 0}

    @classmethod
    def const(cls, reg: Exponents, c) -> ExpPoly:
        return cls(reg, {(reg.index(0), 0): mpmath.mpc(c)})

    @classmethod
    def exp(cls, reg: Exponents, lam, c=1) -> ExpPoly:
        return cls(reg, {(reg.index(lam), 0): mpmath.mpc(c)})

    def copy(self) -> ExpPoly:
        return ExpPoly(self.reg, dict(self.terms))

    def __add__(self, other: ExpPoly) -> ExpPoly:
        out = dict(self.terms)
        for k, v in other.terms.items():
            out[k] = out.get(k, 0) + v
        return ExpPoly(self.reg, out)

    def __sub__(self, other: ExpPoly) -> ExpPoly:
        return self + other.scale(-1)

    def scale(self, c) -> ExpPoly:
        c = mpmath.mpc(c)
        return ExpPoly(self.reg, {k: v * c for k, v in self.terms.items()})

    def __mul__(self, other) -> ExpPoly:
        if not isinstance(other, ExpPoly):
            return self.scale(other)
        out: dict = {}
        add = self.reg.add
        for (e1, m1), c1 in self.terms.items():
            for (e2, m2), c2 in other.terms.items():
                k = (add(e1, e2), m1 + m2)
                out[k] = out.get(k, 0) + c1 * c2
        return ExpPoly(self.reg, out)

    __rmul__ = __mul__

    def derivative(self) -> ExpPoly:
        out: dict = {}
        for (e, m), c in self.terms.items():
            lam = self.reg.values[e]
            if lam != 0:
                out[(e, m)] = out.get((e, m), 0) + c * lam
            if m:
                out[(e, m - 1)] = out.get((e, m - 1), 0) + c * m
        return ExpPoly(self.reg, out)

    def __call__(self, s):
        s = mpmath.mpf(s)
        total = mpmath.mpc(0)
        for (e, m), c in self.terms.items():
            total += c * s**m * mpmath.exp(self.reg.values[e] * s)
        return total


def zeros(reg: Exponents, n: int) -> list[ExpPoly]:
    return [ExpPoly(reg) for _ in range(n)]


def mat_apply(mat, vec: Sequence[ExpPoly]) -> list[ExpPoly]:
    """Constant matrix times a vector of exponential polynomials."""
    n = len(vec)
    out = []
    for i in range(mat.rows):
        acc = ExpPoly(vec[0].reg)
        for j in range(n):
            if mat[i, j] != 0:
                acc = acc + vec[j].scale(mat[i, j])
        out.append(acc)
    return out


class LinearFlow:
    """Exact solutions of ``y' = B y + F(s)`` for a constant diagonalisable ``B`` (mpmath matrix)."""

    def __init__(self, B, reg: Exponents):
        self.reg = reg
        self.n = B.rows
        evals, vecs = mpmath.eig(B)
        self.mu = [mpmath.mpc(v) for v in evals]
        self.V = vecs
        self.Vinv = mpmath.inverse(vecs)
        self.mu_idx = [reg.index(m) for m in self.mu]

    def homogeneous(self, y0: Sequence) -> list[ExpPoly]:
        """``exp(B s) y0``."""
        w0 = self.Vinv * mpmath.matrix([mpmath.mpc(v) for v in y0])
        modes = [ExpPoly.exp(self.reg, self.mu[i], w0[i]) for i in range(self.n)]
        return mat_apply(self.V, modes)

    def particular(self, forcing: Sequence[ExpPoly]) -> list[ExpPoly]:
        """A particular solution (each eigen-component solved term by term)."""
        w_forcing = mat_apply(self.Vinv, forcing)
        modes = []
        for i in range(self.n):
            mu = self.mu[i]
            sol: dict = {}
            for (e, m), c in w_forcing[i].terms.items():
                if e == self.mu_idx[i]:  # resonance: w' - mu w = c s^m e^{mu s}  ->  c s^{m+1}/(m+1) e^{mu s}
                    sol[(e, m + 1)] = sol.get((e, m + 1), 0) + c / (m + 1)
                    continue
                d = self.reg.values[e] - mu
                coef = c / d  # top power; lower powers from (lam - mu) c_j + (j+1) c_{j+1} = 0
                sol[(e, m)] = sol.get((e, m), 0) + coef
                for j in range(m - 1, -1, -1):
                    coef = -(j + 1) * coef / d
                    sol[(e, j)] = sol.get((e, j), 0) + coef
            modes.append(ExpPoly(self.reg, sol))
        return mat_apply(self.V, modes)

    def solve(self, forcing: Sequence[ExpPoly], y0: Sequence) -> list[ExpPoly]:
        """The solution with ``y(0) = y0``."""
        part = self.particular(forcing)
        start = [y0[i] - part[i](0) for i in range(self.n)]
        hom = self.homogeneous(start)
        return [part[i] + hom[i] for i in range(self.n)]
