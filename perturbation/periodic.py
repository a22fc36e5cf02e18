"""Order-by-order expansion of periodic orbits (fixed points of a return map) and their multipliers.

For a hybrid system near a family of small-amplitude motions about a base state ``x_b`` (a walker
standing upright with its legs together, on a level slope), write the state as ``x_b + y`` with
``y = O(eps)``, the step time as ``tau = tau_0 + tau_1 eps + ...`` and the small parameter (the
slope) as an *unknown* series ``gamma = g_1 eps + g_2 eps^2 + ...``. With time scaled to
``s = t/tau`` in [0, 1] every order is a linear constant-coefficient ODE

    y_k' - tau_0 A y_k = F_k(s),

solved exactly with exponential polynomials (:mod:`.exppoly`). The fixed-point conditions (the
guard vanishes at s = 1 and the reset returns to the starting section point) give, at order 1, a
transcendental equation for ``tau_0`` whose roots are the gait families, and at each higher order a
linear system for that order's unknowns. Which powers of ``eps`` the slope takes (``g_1 = g_2 = 0``
for the simplest walker) comes out of these systems; inverting ``gamma(eps)`` with the Newton
polygon then gives the Puiseux series in ``gamma``.

The return-map Jacobian is expanded the same way (variational equations along the orbit, the
saltation matrix at the guard), and its eigenvalues follow from the characteristic polynomial.
Coefficients are computed with mpmath to ``dps`` digits.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mpmath
import sympy as sp

from pdtk.derivations.hybrid import HybridSystem
from pdtk.perturbation import tps
from pdtk.perturbation.exppoly import Exponents, ExpPoly, LinearFlow, zeros
from pdtk.perturbation.series import Series, compose, invert

EPS = sp.Symbol("epsilon", positive=True)


@dataclass
class OrbitExpansion:
    """One gait family: series in the amplitude ``eps`` (all lists indexed by the power of eps)."""

    tau0: mpmath.mpf
    section: list  # section[k][i]: coefficient of eps^k in section coordinate i (k = 0 is zeros)
    tau: list  # tau[k]
    gamma: list  # gamma[k]
    y: list = field(repr=False, default_factory=list)  # y[k]: vector of ExpPoly (orbit deviations)
    jacobian: list | None = None  # jacobian[k]: matrix (sympy) coefficient of eps^k of the section Jacobian
    system: object = None

    def series(self, values: list, order: int | None = None) -> sp.Expr:
        """A list of coefficients as a polynomial in eps (sympy Floats; rounding noise dropped)."""
        order = len(values) if order is None else order
        return sum((_float(v) * EPS**k for k, v in enumerate(values[:order])), sp.S.Zero)


class PeriodicExpansion:
    """Set up the expansion of ``system``'s fixed points about ``base`` in the parameter ``small``.

    ``amplitude = (i, sign)``: section coordinate ``i`` is ``sign * eps`` exactly (the expansion
    parameter is the amplitude of that coordinate). ``order``: the highest power of eps computed.
    """

    def __init__(
        self,
        system: HybridSystem,
        base: dict,
        small: sp.Symbol,
        amplitude: tuple[int, int],
        order: int,
        guard: str | None = None,
        dps: int = 40,
    ):
        self.sys = system
        self.order = order
        self.dps = dps
        self.small = small
        self.amp_index, self.amp_sign = amplitude
        self.guard = next(g for g in system.guards if (guard is None and g.returns) or g.name == guard)
        self.state = list(system.state)
        self.n = len(self.state)
        self.base = [sp.sympify(base[s]) for s in self.state]
        sec = system.section
        self.sec_syms = list(sec.coords)
        self.ns = len(self.sec_syms)
        self.Y = sp.symbols(f"Y0:{self.n}", real=True)
        self.G = sp.Symbol("G", real=True)
        shift = {s: b + y for s, b, y in zip(self.state, self.base, self.Y)}
        f = system.rhs.subs(shift).subs(small, self.G)
        self.P = self._homogeneous_parts(list(f), order)  # P[d]: list of n polynomials of degree d
        self.A = sp.Matrix([[sp.diff(self.P[1][i], y) for y in self.Y] for i in range(self.n)])
        self.b = sp.Matrix([sp.diff(self.P[1][i], self.G) for i in range(self.n)])
        # end conditions C(x_end, s0, gamma) = 0: guard, then to_section(reset(x_end)) - s0
        self.x_end = sp.symbols(f"X0:{self.n}", real=True)
        self.s0 = sp.symbols(f"S0:{self.ns}", real=True)
        to_end = dict(zip(self.state, self.x_end))
        reset = self.guard.reset.subs(to_end).subs(small, self.G)
        after = sec.to_section.subs(dict(zip(self.state, reset)))
        self.conditions = [self.guard.expr.subs(to_end).subs(small, self.G)] + [
            sp.simplify(after[i] - self.s0[i]) for i in range(self.ns)
        ]
        self.start = list(sec.from_section.subs(dict(zip(self.sec_syms, self.s0))))

    # -- Taylor expansion of the vector field ------------------------------------------------
    def _homogeneous_parts(self, exprs, order):
        t = sp.Dummy("t")
        scaled = {y: t * y for y in self.Y}
        scaled[self.G] = t * self.G
        parts = {d: [] for d in range(1, order + 1)}
        for e in exprs:
            ser = sp.series(e.xreplace(scaled), t, 0, order + 1).removeO()
            poly = sp.Poly(sp.expand(ser), t)
            for d in range(1, order + 1):
                parts[d].append(sp.expand(poly.coeff_monomial(t**d)))
            if sp.simplify(poly.coeff_monomial(1)) != 0:
                raise ValueError("the base state is not an equilibrium of the flow at zero small parameter")
        return parts

    # -- series of the vector field along the orbit ------------------------------------------
    def _monomial_terms(self, d):
        """(coefficient, exponent vector over (Y..., G)) of P[d], per component."""
        gens = [*self.Y, self.G]
        out = []
        for poly in self.P[d]:
            p = sp.Poly(poly, *gens)
            out.append([(mpmath.mpf(str(sp.N(c, self.dps + 5))), m) for m, c in zip(p.monoms(), p.coeffs())])
        return out

    def _field_order(self, m: int, ys: list, gs: list, reg: Exponents, skip_linear: bool) -> list[ExpPoly]:
        """Order-m coefficient of f(x_b + y(eps), gamma(eps)); with ``skip_linear`` only d >= 2."""
        out = zeros(reg, self.n)
        for d in range(2 if skip_linear else 1, min(m, self.order) + 1):
            for i, terms in enumerate(self._monomials[d]):
                out[i] = out[i] + self._poly_order(terms, m, ys, gs, reg)
        return out

    def _poly_order(self, terms, m, ys, gs, reg) -> ExpPoly:
        acc = ExpPoly(reg)
        for c, mono in terms:
            acc = acc + self._monomial_series(mono, m, ys, gs, reg).scale(c)
        return acc

    def _monomial_series(self, mono, m, ys, gs, reg) -> ExpPoly:
        """Order-m coefficient of prod y_i(eps)^a_i * gamma(eps)^b (each factor starts at order 1).

        Built recursively, one factor at a time, and memoised on (monomial, order): once a
        coefficient is computable it never changes (it only involves lower orders).
        """
        cache = self._mono_cache
        key = (mono, m)
        if key in cache:
            return cache[key]
        degree = sum(mono)
        if degree == 0:
            out = ExpPoly.const(reg, 1) if m == 0 else ExpPoly(reg)
        elif m < degree:
            out = ExpPoly(reg)
        else:
            i = next(j for j, a in enumerate(mono) if a)
            rest = tuple(a - (j == i) for j, a in enumerate(mono))
            out = ExpPoly(reg)
            for j in range(1, m - sum(rest) + 1):
                if i < self.n:
                    if j >= len(ys):
                        continue
                    factor = ys[j][i]
                    term = self._monomial_series(rest, m - j, ys, gs, reg) * factor
                else:
                    if j >= len(gs) or gs[j] == 0:
                        continue
                    term = self._monomial_series(rest, m - j, ys, gs, reg).scale(gs[j])
                out = out + term
        cache[key] = out
        return out

    # -- the order-1 problem: tau_0 and the leading terms ------------------------------------
    def leading_condition(self):
        """h(T): the order-1 fixed-point conditions are solvable iff h(tau_0) = 0 (sympy, in T)."""
        T, s = sp.symbols("T s", positive=True)
        unknown = [sp.Symbol(f"u{i}") for i in range(self.ns) if i != self.amp_index] + [sp.Symbol("g1")]
        s01 = []
        it = iter(unknown[:-1])
        for i in range(self.ns):
            s01.append(sp.Integer(self.amp_sign) if i == self.amp_index else next(it))
        g1 = unknown[-1]
        jac_start = sp.Matrix(self.start).jacobian(self.s0).subs({q: 0 for q in self.s0})
        y10 = jac_start * sp.Matrix(s01)
        A = self.A
        expA = (A * T).exp()
        # constant forcing T b g1 -> particular solution -A^{-1} b g1 (A invertible for pendulum-like bases)
        yp = -A.LUsolve(self.b) * g1
        y1 = expA * (y10 - yp) + yp
        lin = sp.Matrix([[sp.diff(c, v) for v in (*self.x_end, *self.s0, self.G)] for c in self.conditions])
        zero = {v: b for v, b in zip(self.x_end, self.base)}
        zero.update({q: 0 for q in self.s0})
        zero[self.G] = 0
        lin = lin.subs(zero)
        eqs = lin[:, : self.n] * y1 + lin[:, self.n : self.n + self.ns] * sp.Matrix(s01) + lin[:, -1] * g1
        eqs = [sp.simplify(sp.expand(e)) for e in eqs]
        mat, rhs = sp.linear_eq_to_matrix(eqs, unknown)
        aug = mat.row_join(rhs)
        return T, sp.simplify(aug.det()), mat, rhs, unknown

    def tau0_roots(self, lo: float, hi: float, samples: int = 4000) -> list:
        """Roots of the leading condition in (lo, hi): the gait families (simple roots)."""
        T, h, *_ = self.leading_condition()
        roots = []
        with mpmath.workdps(self.dps):
            fn = sp.lambdify(T, h, "mpmath")
            grid = [mpmath.mpf(lo) + (mpmath.mpf(hi) - lo) * i / samples for i in range(samples + 1)]
            vals = [fn(x) for x in grid]
            for a, b, fa, fb in zip(grid, grid[1:], vals, vals[1:]):
                if fa * fb < 0:
                    roots.append(mpmath.findroot(fn, (a, b), solver="anderson"))
        return roots

    # -- the full expansion ------------------------------------------------------------------
    def expand(self, tau0) -> OrbitExpansion:
        """All orders up to ``order`` for the family with leading step time ``tau0``."""
        with mpmath.workdps(self.dps):
            return self._expand(mpmath.mpf(tau0))

    def _numbers(self, expr):
        return mpmath.mpf(str(sp.N(expr, self.dps + 5)))

    def _expand(self, T) -> OrbitExpansion:
        reg = Exponents()
        self._mono_cache = {}
        self._monomials = {d: self._monomial_terms(d) for d in range(1, self.order + 1)}
        A = mpmath.matrix([[self._numbers(self.A[i, j]) for j in range(self.n)] for i in range(self.n)])
        b = [self._numbers(v) for v in self.b]
        flow = LinearFlow(A * T, reg)
        ys: list = [zeros(reg, self.n)]  # ys[0] = 0 (the base state)
        gs: list = [mpmath.mpf(0)]
        taus: list = [T]
        secs: list = [[mpmath.mpf(0)] * self.ns]
        unknown_names = [f"s{i}" for i in range(self.ns) if i != self.amp_index] + ["tau", "g"]
        fields: list = [zeros(reg, self.n)]  # fields[m]: order-m coefficient of f along the orbit
        for k in range(1, self.order + 1):
            # known forcing (unknowns set to zero) and unit responses for this order's unknowns
            nonlin = self._field_order(k, ys, gs, reg, skip_linear=True)
            known = [v.scale(T) for v in nonlin]
            for i in range(1, k - 1):
                known = [a + f.scale(taus[i]) for a, f in zip(known, fields[k - i])]
            f1 = fields[1] if k > 1 else None
            responses = {}
            # initial state: order-k part of from_section(s0(eps)) (linear chart assumed for the unknown part)
            start_known, start_unit = self._start_order(k, secs)
            base_sol = flow.solve(known, start_known)
            for name in unknown_names:
                if name == "tau":
                    forcing = f1 if k > 1 else zeros(reg, self.n)
                    y0 = [0] * self.n
                elif name == "g":
                    forcing = [ExpPoly.const(reg, T * bi) for bi in b]
                    y0 = [0] * self.n
                else:
                    forcing = zeros(reg, self.n)
                    y0 = start_unit[name]
                responses[name] = flow.solve(forcing, y0)
            if k == 1:
                responses.pop("tau")
            names = list(responses)
            u = sp.symbols(" ".join(f"U_{nm}" for nm in names)) if names else ()
            u = (u,) if isinstance(u, sp.Symbol) else tuple(u)
            y_end = [self._re(base_sol[i](1)) for i in range(self.n)]
            y_end_u = {nm: [self._re(responses[nm][i](1)) for i in range(self.n)] for nm in names}
            eqs = self._condition_order(k, ys, gs, secs, y_end, y_end_u, u, names)
            values = dict(zip(names, self._solve_linear(eqs, u, k)))
            y_k = base_sol
            for nm in names:
                y_k = [a + r.scale(values[nm]) for a, r in zip(y_k, responses[nm])]
            ys.append(y_k)
            gs.append(values.get("g", mpmath.mpf(0)))
            if k > 1:
                taus.append(values["tau"])
            sec_k = []
            for i in range(self.ns):
                sec_k.append(mpmath.mpf(self.amp_sign if k == 1 else 0) if i == self.amp_index else values[f"s{i}"])
            secs.append(sec_k)
            fields.append(
                [
                    a + c
                    for a, c in zip(
                        self._linear_field(A, b, y_k, gs[k]), self._field_order(k, ys, gs, reg, skip_linear=True)
                    )
                ]
            )
        return OrbitExpansion(T, secs, taus, gs, ys, system=self)

    @staticmethod
    def _re(z):
        return mpmath.re(z)

    # -- the return-map Jacobian along the expanded orbit -------------------------------------
    def jacobian(self, exp: OrbitExpansion, order: int | None = None) -> sp.Matrix:
        """The section-map Jacobian as a matrix of polynomials in eps, to ``order``.

        Variational equations Phi' = tau Df(x(s)) Phi, expanded like the orbit; then
        DP = D(to_section . reset) . S . Phi(1) . D(from_section) with the saltation matrix S.
        """
        order = self.order - 1 if order is None else order
        with mpmath.workdps(self.dps):
            return self._jacobian(exp, order)

    def _jacobian(self, exp: OrbitExpansion, order: int) -> sp.Matrix:
        T = exp.tau0
        reg = exp.y[1][0].reg
        self._mono_cache = {}
        n = self.n
        gens = [*self.Y, self.G]
        Q = {}
        for d in range(1, order + 1):
            rows = []
            for i in range(n):
                row = []
                for j in range(n):
                    poly = sp.Poly(sp.diff(self.P[d + 1][i], self.Y[j]), *gens) if d + 1 <= self.order else None
                    row.append(
                        []
                        if poly is None
                        else [
                            (mpmath.mpf(str(sp.N(c, self.dps + 5))), mono)
                            for mono, c in zip(poly.monoms(), poly.coeffs())
                        ]
                    )
                rows.append(row)
            Q[d] = rows
        A = mpmath.matrix([[self._numbers(self.A[i, j]) for j in range(n)] for i in range(n)])
        flow = LinearFlow(A * T, reg)
        # [Df]_m along the orbit: every homogeneous part of degree d <= m contributes at order m
        # (a degree-2 monomial y_1 y_3 is order 4)
        dfs = {0: [[ExpPoly.const(reg, A[i, j]) for j in range(n)] for i in range(n)]}
        for m in range(1, order + 1):
            dfs[m] = [[ExpPoly(reg) for _ in range(n)] for _ in range(n)]
            for d in range(1, m + 1):
                for i in range(n):
                    for c in range(n):
                        if Q[d][i][c]:
                            dfs[m][i][c] = dfs[m][i][c] + self._poly_order(Q[d][i][c], m, exp.y, exp.gamma, reg)
        phis = {0: [flow.homogeneous([1 if r == c else 0 for r in range(n)]) for c in range(n)]}  # columns
        for k in range(1, order + 1):
            cols = []
            for c in range(n):
                forcing = zeros(reg, n)
                for i_t in range(k + 1):
                    for j in range(k + 1 - i_t):
                        l_ = k - i_t - j
                        if (i_t, j, l_) == (0, 0, k) or l_ < 0 or l_ >= k + 1:
                            continue
                        if l_ == k:
                            continue
                        tau_i = exp.tau[i_t] if i_t < len(exp.tau) else 0
                        if tau_i == 0:
                            continue
                        col = phis[l_][c]
                        for r in range(n):
                            acc = ExpPoly(reg)
                            for q in range(n):
                                if dfs[j][r][q].terms:
                                    acc = acc + dfs[j][r][q] * col[q]
                            forcing[r] = forcing[r] + acc.scale(tau_i)
                cols.append(flow.solve(forcing, [0] * n))
            phis[k] = cols
        n_tps = order + 1
        phi1 = [
            [tps.TPS([self._re(phis[k][c][r](1)) for k in range(order + 1)], n_tps) for c in range(n)] for r in range(n)
        ]
        # saltation and reset at the end state, and the chart, in truncated-power-series arithmetic.
        # grad(g).f vanishes at eps = 0 (the base state is at rest), so the end state carries one
        # order more than the result and the saltation quotient is taken with valuation shifts.
        n_ext = n_tps + 1
        x_end = [
            tps.TPS([self._base_value(i)] + [self._re(exp.y[k][i](1)) for k in range(1, n_ext)], n_ext)
            for i in range(n)
        ]
        s0 = [tps.TPS([0] + [exp.section[k][i] for k in range(1, n_ext)], n_ext) for i in range(self.ns)]
        gam = tps.TPS([0] + list(exp.gamma[1:n_ext]), n_ext)
        X = self.x_end
        to_end = dict(zip(self.state, X))
        args = [*X, *self.s0, self.G]
        vals = [*x_end, *s0, gam]

        def evaluate(mat, length):
            return [
                [_as_tps(tps.lambdify(args, mat[i, j])(*vals), length) for j in range(mat.cols)]
                for i in range(mat.rows)
            ]

        f = evaluate(self.sys.rhs.subs(to_end).subs(self.small, self.G), n_ext)
        grad = evaluate(sp.Matrix([self.guard.expr.subs(to_end).subs(self.small, self.G)]).jacobian(X), n_ext)[0]
        rate = grad[0] * f[0][0]
        for i in range(1, n):
            rate = rate + grad[i] * f[i][0]
        salt = [
            [tps.TPS([1 if r == c else 0], n_tps) - tps.divide(f[r][0] * grad[c], rate, CHOP) for c in range(n)]
            for r in range(n)
        ]
        salt = [[tps.TPS(e.c[:n_tps], n_tps) for e in row] for row in salt]
        reset = self.guard.reset.subs(to_end).subs(self.small, self.G)
        after = self.sys.section.to_section.subs(dict(zip(self.state, reset)))
        d_after = [[tps.TPS(e.c[:n_tps], n_tps) for e in row] for row in evaluate(after.jacobian(X), n_ext)]
        right = [
            [tps.TPS(e.c[:n_tps], n_tps) for e in row]
            for row in evaluate(sp.Matrix(self.start).jacobian(self.s0), n_ext)
        ]
        prod = _matmul(_matmul(_matmul(d_after, salt), phi1), right)
        return sp.Matrix(
            [
                [sum((_float(c) * EPS**k for k, c in enumerate(prod[i][j].c)), sp.S.Zero) for j in range(len(prod[0]))]
                for i in range(len(prod))
            ]
        )

    def multipliers(self, jac: sp.Matrix, order: int) -> list:
        """Eigenvalue series of a Jacobian given as polynomials in eps (roots of its
        characteristic polynomial, continued from the eps = 0 eigenvalues)."""
        lam = sp.Symbol("lam")
        with mpmath.workdps(self.dps):
            j0 = mpmath.matrix(
                [
                    [mpmath.mpf(str(sp.N(jac[i, j].subs(EPS, 0), self.dps))) for j in range(jac.cols)]
                    for i in range(jac.rows)
                ]
            )
            ev0 = mpmath.eig(j0)[0]
        charpoly = sp.expand((lam * sp.eye(jac.rows) - jac).det())
        out = []
        X = sp.Symbol("X")
        for v in ev0:
            lam0 = _float(v)
            out.append((lam0, chop(charpoly.subs(lam, lam0 + X))))
        return out

    def _solve_linear(self, eqs, u, k):
        """This order's unknowns; at order 1 the system is overdetermined and consistent only at a
        root tau_0 of the leading condition (least squares, residual checked)."""
        mat, rhs = sp.linear_eq_to_matrix(eqs, list(u))
        A = mpmath.matrix([[self._numbers(mat[i, j]) for j in range(mat.cols)] for i in range(mat.rows)])
        r = mpmath.matrix([self._numbers(rhs[i]) for i in range(rhs.rows)])
        if A.rows == A.cols:
            x = mpmath.lu_solve(A, r)
        else:
            x, _ = mpmath.qr_solve(A, r)
        residual = mpmath.norm(A * x - r)
        if residual > mpmath.mpf(10) ** (-(self.dps - 12)) * max(1, mpmath.norm(r)):
            raise ArithmeticError(f"order {k}: the fixed-point conditions are inconsistent (residual {residual})")
        return [x[i] for i in range(A.cols)]

    def _linear_field(self, A, b, y_k, g_k):
        reg = y_k[0].reg
        out = []
        for i in range(self.n):
            acc = ExpPoly.const(reg, b[i] * g_k)
            for j in range(self.n):
                if A[i, j] != 0:
                    acc = acc + y_k[j].scale(A[i, j])
            out.append(acc)
        return out

    def _start_order(self, k, secs):
        """Order-k part of x(0) - x_b: the known part and the response to each unknown s0 component."""
        jac = sp.Matrix(self.start).jacobian(self.s0).subs({q: 0 for q in self.s0})
        jac = [[self._numbers(jac[i, j]) for j in range(self.ns)] for i in range(self.n)]
        known = [mpmath.mpf(0)] * self.n
        if k == 1:
            known = [jac[i][self.amp_index] * self.amp_sign for i in range(self.n)]
        nonlinear = any(sp.diff(e, q, 2) != 0 for e in self.start for q in self.s0)
        if nonlinear:
            raise NotImplementedError("a section chart nonlinear in the section coordinates")
        unit = {f"s{j}": [jac[i][j] for i in range(self.n)] for j in range(self.ns) if j != self.amp_index}
        return known, unit

    def _condition_order(self, k, ys, gs, secs, y_end, y_end_u, u, names):
        """Order-k coefficients of the end conditions, as linear equations in this order's unknowns.

        The conditions are evaluated in truncated-power-series arithmetic; being affine in the
        order-k unknowns, they are evaluated with every unknown at 0 and at 1 in turn.
        """
        fns = self._condition_functions()

        def coefficients(unit: str | None):
            n_tps = k + 1
            x_end = []
            for i in range(self.n):
                c = [self._base_value(i)] + [self._re(ys[j][i](1)) for j in range(1, k)]
                c.append(y_end[i] + (y_end_u[unit][i] if unit else 0))
                x_end.append(tps.TPS(c, n_tps))
            s0 = []
            for i in range(self.ns):
                c = [0] + [secs[j][i] for j in range(1, k)]
                if i == self.amp_index:
                    c.append(self.amp_sign if k == 1 else 0)
                else:
                    c.append(1 if unit == f"s{i}" else 0)
                s0.append(tps.TPS(c, n_tps))
            gam = tps.TPS([0] + list(gs[1:k]) + [1 if unit == "g" else 0], n_tps)
            return [tps.TPS.__add__(tps.TPS([0], n_tps), f(*x_end, *s0, gam)).c[k] for f in fns]

        base = coefficients(None)
        eqs = []
        for i, b0 in enumerate(base):
            e = _float_any(b0)
            for nm, sym in zip(names, u):
                e += (_float_any(coefficients(nm)[i]) - _float_any(b0)) * sym
            eqs.append(e)
        return eqs

    def _base_value(self, i):
        return mpmath.mpf(str(sp.N(self.base[i], self.dps + 5)))

    def _condition_functions(self):
        if not hasattr(self, "_cond_fns"):
            args = [*self.x_end, *self.s0, self.G]
            self._cond_fns = [tps.lambdify(args, c) for c in self.conditions]
        return self._cond_fns


CHOP = mpmath.mpf(10) ** -28  # coefficients computed at 40 digits: anything below this is rounding noise


def _float(v) -> sp.Float:
    """An mpmath number as a 40-digit sympy Float, with rounding noise (and noise imaginary parts) removed."""
    re, im = mpmath.re(v), mpmath.im(v)
    if abs(im) > CHOP:
        raise ArithmeticError(f"complex coefficient {v} where a real one was expected")
    return sp.S.Zero if abs(re) < CHOP else sp.Float(mpmath.nstr(re, 40), 40)


def chop(expr: sp.Expr) -> sp.Expr:
    """Drop numeric coefficients below CHOP (and tiny imaginary parts) from an expanded expression."""
    expr = sp.expand(expr)
    return expr.xreplace(
        {
            a: (sp.S.Zero if abs(complex(a)) < float(CHOP) else sp.re(a))
            for a in expr.atoms(sp.Number)
            if not a.is_Integer
        }
    )


def _as_tps(v, n):
    return v if isinstance(v, tps.TPS) else tps.TPS([v], n)


def _matmul(a, b):
    rows, inner, cols = len(a), len(b), len(b[0])
    out = []
    for i in range(rows):
        row = []
        for j in range(cols):
            acc = a[i][0] * b[0][j]
            for k in range(1, inner):
                acc = acc + a[i][k] * b[k][j]
            row.append(acc)
        out.append(row)
    return out


def _float_any(v) -> sp.Float:
    return sp.Float(mpmath.nstr(mpmath.re(v), 45), 45)


def _compositions(total: int, parts: int):
    """Tuples of ``parts`` positive integers summing to ``total``."""
    if parts == 0:
        if total == 0:
            yield ()
        return
    for first in range(1, total - parts + 2):
        for rest in _compositions(total - first, parts - 1):
            yield (first, *rest)


def eps_series(exp: OrbitExpansion, values: list) -> Series:
    """Coefficients (index = power of eps) as a Series in eps, truncated where they were computed."""
    terms = tuple((sp.Integer(k), _float(v)) for k, v in enumerate(values) if _float(v) != 0)  # exact S.Zero
    return Series(EPS, terms, sp.Integer(len(values)))


def to_puiseux(exp: OrbitExpansion, values: list) -> Series:
    """A quantity known as a series in eps, re-expanded in the small parameter (a Puiseux series).

    ``gamma(eps)`` is inverted by the Newton polygon (so the exponent, 1/3 for the simplest
    walker, is found, not assumed); orders are tracked through the inversion and composition.
    """
    eps_of_gamma = invert(eps_series(exp, exp.gamma), exp.system.small)
    return compose(eps_series(exp, values), eps_of_gamma)
