"""Linear stability of steady motions: linearization, characteristic polynomial, Routh-Hurwitz.

Symbolic throughout, so a criterion comes out as a closed form in the model's parameters.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import sympy as sp

__all__ = ["linearize", "characteristic_polynomial", "hurwitz_conditions", "zero_projector"]


def linearize(rhs: sp.Matrix, state: Sequence[sp.Symbol], at: Mapping[sp.Symbol, sp.Expr]) -> sp.Matrix:
    """``A = df/dx`` at the point ``at`` (a steady motion; symbols not in ``at`` stay free)."""
    jac = rhs.jacobian(list(state))
    return jac.subs(dict(at)).applyfunc(lambda e: sp.simplify(sp.cancel(e)))


def characteristic_polynomial(a: sp.Matrix, s: sp.Symbol) -> tuple[int, sp.Poly]:
    """``det(s I - A) = s^k p(s)`` with ``p(0) != 0``: returns ``(k, p)``, ``p`` monic in ``s``.

    The ``k`` zero roots belong to the family of steady motions (and any first integrals); ``p``
    decides the stability of the family.
    """
    poly = sp.Poly(sp.factor(a.charpoly(s).as_expr()), s)
    k = 0
    while poly.eval(0).is_zero or sp.simplify(poly.eval(0)) == 0:
        poly = sp.Poly(sp.cancel(poly.as_expr() / s), s)
        k += 1
    coeffs = [sp.factor(c) for c in poly.all_coeffs()]
    lead = coeffs[0]
    return k, sp.Poly([sp.factor(sp.cancel(c / lead)) for c in coeffs], s)


def hurwitz_conditions(poly: sp.Poly) -> list[sp.Expr]:
    """Routh-Hurwitz: all roots of ``poly`` (positive leading coefficient) have negative real
    parts iff every returned expression is positive (the leading principal minors of the Hurwitz
    matrix, the last one being ``a_n`` times the previous)."""
    a = poly.all_coeffs()  # a[0] s^n + a[1] s^(n-1) + ... + a[n]
    n = len(a) - 1

    def coef(i: int) -> sp.Expr:
        return a[i] if 0 <= i <= n else sp.S.Zero

    hurwitz = sp.Matrix(n, n, lambda i, j: coef(2 * j - i + 1))
    return [sp.factor(hurwitz[:k, :k].det()) for k in range(1, n + 1)]


def zero_projector(a: sp.Matrix) -> sp.Matrix:
    """Spectral projector onto the kernel of ``A`` (eigenvalue 0 assumed semisimple).

    For ``x' = A x`` with the other eigenvalues decaying, ``P x0`` is where the motion settles; with
    them purely oscillatory it is the centre of the oscillation.
    """
    right = sp.Matrix.hstack(*a.nullspace(simplify=True))
    left = sp.Matrix.hstack(*a.T.nullspace(simplify=True))
    gram = (left.T * right).applyfunc(sp.simplify)
    if gram.det().is_zero:
        raise ValueError("eigenvalue 0 is not semisimple (a Jordan block): no projector")
    return (right * gram.inv() * left.T).applyfunc(lambda e: sp.simplify(sp.cancel(e)))
