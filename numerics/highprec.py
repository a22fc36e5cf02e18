"""High-precision (mpmath) integration of a HybridSystem: a second, independent numeric path.

Used to certify fixed points of section maps to many digits (issue 4, "Digits that matter"). It
shares nothing with the scipy path or the generated runtimes except the sympy description:

* the flow is integrated by a Taylor series method whose coefficients come from automatic
  differentiation of the sympy right-hand side (recurrences for +, *, /, powers, sin/cos, exp,
  log), in mpmath arithmetic at ``dps`` digits. Order ~1.15 dps and a step from the last two
  coefficients keep the local truncation error near 10^-dps. ``mpmath.odefun`` (also Taylor,
  but with coefficients from finite differences of Euler steps at (order+1) times the precision)
  takes 7 s for one stride of the simplest walker at 30 digits without variational equations;
  this takes 0.05 s (0.35 s with them, at 40 digits) and its error control is explicit;
* the Taylor polynomial of each step is the dense output: guards are sampled on it and a sign
  change in the guard's direction is refined with ``mpmath.findroot`` (bracketing, 10 extra digits);
* Jacobians come from the variational equations integrated alongside (state plus n x ns
  tangent columns), with the saltation correction at events, as in :mod:`pdtk.numerics.hybrid`:
  ``DP = DR (I - f grad(g)^T / (grad(g) . f)) Phi``.

Guard semantics mirror the scipy path: a guard fires where ``direction * g`` goes from <= 0 to > 0
and ``armed > 0`` there (no ``armed``: always armed); a guard the state starts on (after a reset
or a section point) does not fire at the start. Terminal guards end the flow; a terminal guard
with ``returns=False`` (a fall) raises :class:`NoReturnError` from the maps, and no event before
``t_max`` raises :class:`NoEventError`.

The error estimate of :func:`certify_fixed_point` is the difference between two complete,
independent computations at two precisions (different orders, steps and rounding): it estimates
the error of the lower-precision result, so it is conservative for the reported higher one.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import mpmath
import sympy as sp

from pdtk.derivations.hybrid import HybridSystem, Model
from pdtk.errors import PdtkError

__all__ = [
    "HighPrecError",
    "NoEventError",
    "NoReturnError",
    "NewtonError",
    "TaylorTape",
    "MPHybrid",
    "FlowEvent",
    "SectionStep",
    "MPFixedPoint",
    "CertifiedValue",
    "Certificate",
    "exact_params",
    "certify_fixed_point",
]


class HighPrecError(PdtkError):
    """The high-precision integration could not produce the requested map value."""


class NoEventError(HighPrecError):
    """No armed terminal guard fired before ``t_max``."""


class NoReturnError(HighPrecError):
    """A terminal guard with ``returns=False`` fired (e.g. the walker fell): no section point."""


class NewtonError(HighPrecError):
    """Newton's method on the section map did not converge."""


# ---------------------------------------------------------------------------------------------
# Taylor coefficients by automatic differentiation of sympy expressions


class TaylorTape:
    """Taylor coefficients of ``exprs`` along a series of ``inputs``, from the sympy expression tree.

    Compiled once at the current mpmath precision (``consts`` maps parameter symbols to exact
    sympy numbers); :meth:`ode_series` then gives the Taylor polynomial of the solution of
    ``inputs' = exprs`` through a point. Each node appends its k-th coefficient from the lower
    ones (standard recurrences), so one series of order N costs O(N^2) per node.
    """

    def __init__(self, exprs: Sequence[sp.Expr], inputs: Sequence[sp.Symbol], consts: dict[sp.Symbol, sp.Expr]):
        self.inputs = tuple(inputs)
        self._consts = dict(consts)
        self._vars = [[] for _ in self.inputs]
        self._var_of = dict(zip(self.inputs, self._vars))
        self._lists: list[list] = list(self._vars)  # every series, cleared before each use
        self._ops: list[Callable[[int], None]] = []
        self._memo: dict[sp.Expr, object] = {}
        self._sincos: dict[sp.Expr, tuple[list, list]] = {}
        self.outputs = [self._node(sp.sympify(e)) for e in exprs]

    # -- compilation: a node is either an mpf constant or a list of coefficients --

    def _new(self) -> list:
        out: list = []
        self._lists.append(out)
        return out

    def _const(self, expr: sp.Expr):
        value = sp.N(expr.xreplace(self._consts), mpmath.mp.dps + 10)
        if not value.is_real:
            raise NotImplementedError(f"constant {expr} is not real")
        return mpmath.mpf(value)

    def _node(self, expr: sp.Expr):
        if expr in self._memo:
            return self._memo[expr]
        if not (expr.free_symbols & set(self.inputs)):
            node = self._const(expr)
        elif isinstance(expr, sp.Symbol):
            node = self._var_of[expr]
        elif isinstance(expr, sp.Add):
            node = self._add(expr)
        elif isinstance(expr, sp.Mul):
            node = self._mul(expr.args)
        elif isinstance(expr, sp.Pow):
            node = self._pow(expr)
        elif isinstance(expr, (sp.sin, sp.cos)):
            s, c = self._sin_cos(expr.args[0])
            node = s if isinstance(expr, sp.sin) else c
        elif isinstance(expr, sp.exp):
            node = self._exp(self._node(expr.args[0]))
        elif isinstance(expr, sp.log):
            node = self._log(self._node(expr.args[0]))
        else:
            raise NotImplementedError(f"no Taylor rule for {type(expr).__name__} in {expr}")
        self._memo[expr] = node
        return node

    def _split(self, factors) -> tuple[object, list]:
        """Constant factor and the list of non-constant factors of a product."""
        c, rest = mpmath.mpf(1), []
        for f in factors:
            if f.free_symbols & set(self.inputs):
                rest.append(f)
            else:
                c *= self._node(f)
        return c, rest

    def _add(self, expr: sp.Add):
        c0, terms = mpmath.mpf(0), []
        for arg in expr.args:
            c, rest = self._split(sp.Mul.make_args(arg))
            if not rest:
                c0 += c
            else:
                terms.append((c, self._mul(rest)))
        out = self._new()

        def op(k, terms=terms, c0=c0, out=out):
            s = c0 if k == 0 else mpmath.mpf(0)
            for c, a in terms:
                s += a[k] if c == 1 else c * a[k]
            out.append(s)

        self._ops.append(op)
        return out

    def _mul(self, factors):
        c, rest = self._split(factors)
        num = [self._node(f) for f in rest if not (isinstance(f, sp.Pow) and _negative_power(f))]
        den = [self._node(1 / f) for f in rest if isinstance(f, sp.Pow) and _negative_power(f)]
        node = self._product(num) if num else None
        if den:
            node = self._div(node, self._product(den))
        if node is None:
            return c
        if c == 1:
            return node
        out = self._new()
        self._ops.append(lambda k, a=node, c=c, out=out: out.append(c * a[k]))
        return out

    def _product(self, nodes):
        node = nodes[0]
        for other in nodes[1:]:
            node = self._times(node, other)
        return node

    def _times(self, a, b):
        if not isinstance(a, list) or not isinstance(b, list):
            raise AssertionError("constants are split off before products")
        out = self._new()
        self._ops.append(lambda k, a=a, b=b, out=out: out.append(mpmath.fdot(a[: k + 1], b[k::-1])))
        return out

    def _div(self, a, b):
        """``a / b`` (``a`` None: ``1 / b``): c_k = (a_k - sum_{j>=1} b_j c_{k-j}) / b_0."""
        out = self._new()

        def op(k, a=a, b=b, out=out):
            ak = a[k] if a is not None else mpmath.mpf(1 if k == 0 else 0)
            if k:
                ak -= mpmath.fdot(b[1 : k + 1], out[k - 1 :: -1])
            out.append(ak / b[0])

        self._ops.append(op)
        return out

    def _pow(self, expr: sp.Pow):
        base, ex = expr.args
        if ex.free_symbols & set(self.inputs):
            return self._node(sp.exp(ex * sp.log(base)))
        if _negative_power(expr):
            return self._div(None, self._node(1 / expr))
        if ex.is_Integer:
            n = int(ex)
            b = self._node(base)
            out, sq = None, b
            while n:  # binary powering with series products
                if n & 1:
                    out = sq if out is None else self._times(out, sq)
                n >>= 1
                if n:
                    sq = self._times(sq, sq)
            return out
        r = self._const(ex)
        u = self._node(base)
        out = self._new()

        def op(k, u=u, r=r, out=out):
            if k == 0:
                out.append(u[0] ** r)
                return
            w = [(r * (k - j) - j) * u[k - j] for j in range(k)]
            out.append(mpmath.fdot(w, out[:k]) / (k * u[0]))

        self._ops.append(op)
        return out

    def _weighted(self, u):
        """j * u_j (j >= 1, index 0 unused): shared by the sin/cos, exp and log recurrences."""
        ju = self._new()
        self._ops.append(lambda k, u=u, ju=ju: ju.append(k * u[k]))
        return ju

    def _sin_cos(self, arg: sp.Expr):
        if arg in self._sincos:
            return self._sincos[arg]
        u = self._node(arg)
        ju, s, c = self._weighted(u), self._new(), self._new()

        def op(k, ju=ju, s=s, c=c, u=u):
            if k == 0:
                s.append(mpmath.sin(u[0]))
                c.append(mpmath.cos(u[0]))
                return
            w = ju[1 : k + 1]
            s.append(mpmath.fdot(w, c[k - 1 :: -1]) / k)
            c.append(-mpmath.fdot(w, s[k - 1 :: -1]) / k)

        self._ops.append(op)
        self._sincos[arg] = (s, c)
        return s, c

    def _exp(self, u):
        ju, e = self._weighted(u), self._new()

        def op(k, ju=ju, e=e, u=u):
            e.append(mpmath.exp(u[0]) if k == 0 else mpmath.fdot(ju[1 : k + 1], e[k - 1 :: -1]) / k)

        self._ops.append(op)
        return e

    def _log(self, u):
        lg, jl = self._new(), self._new()  # jl: j * lg_j, appended with lg's own coefficient

        def op(k, u=u, lg=lg, jl=jl):
            if k == 0:
                lg.append(mpmath.log(u[0]))
            else:
                lg.append((u[k] - mpmath.fdot(jl[1:k], u[k - 1 : 0 : -1]) / k) / u[0])
            jl.append(k * lg[k])

        self._ops.append(op)
        return lg

    # -- evaluation --

    def ode_series(self, y0: Sequence, order: int) -> list[list]:
        """Taylor coefficients (in t, orders 0..order) of the solution of ``inputs' = exprs`` through y0."""
        for lst in self._lists:
            lst.clear()
        for v, y in zip(self._vars, y0):
            v.append(y)
        zero = mpmath.mpf(0)
        for k in range(order):
            for op in self._ops:
                op(k)
            for v, f in zip(self._vars, self.outputs):
                fk = f[k] if isinstance(f, list) else (f if k == 0 else zero)
                v.append(fk / (k + 1))
        return [list(v) for v in self._vars]


def _negative_power(e: sp.Expr) -> bool:
    return isinstance(e, sp.Pow) and e.exp.is_number and bool(e.exp < 0)


def _horner(coeffs: list, s):
    v = coeffs[-1]
    for c in reversed(coeffs[:-1]):
        v = v * s + c
    return v


# ---------------------------------------------------------------------------------------------
# The hybrid system at a fixed precision


def exact_params(system: HybridSystem, params: dict | None) -> dict[sp.Symbol, sp.Expr]:
    """Validated parameters as exact sympy numbers: a float means its shortest decimal (0.009 = 9/1000).

    Strings may be expressions (``"pi/15"``); validation is the model's own (``ParamSet.resolve``).
    """
    params = dict(params or {})
    system.params.resolve(params)  # raises ParameterError listing every problem
    out = {}
    for p in system.params:
        raw = params.get(p.name, p.default)
        if isinstance(raw, str):
            out[p.symbol] = sp.sympify(raw, rational=True)
        elif isinstance(raw, int):
            out[p.symbol] = sp.Integer(raw)
        else:
            out[p.symbol] = sp.Rational(repr(float(raw)))
    return out


@dataclass
class FlowEvent:
    """The first armed terminal event: time, guard index, state just before it, tangent columns."""

    t: object
    guard: int
    x_minus: list
    phi_minus: object | None = None  # mpmath matrix n x ns, or None
    events: list = field(default_factory=list)  # (t, guard) of every event on the way, the last included


@dataclass
class SectionStep:
    """One step of the section map: the next section point, time of flight, and its Jacobian."""

    s: list
    t: object
    guard: int
    jacobian: object | None = None


@dataclass
class MPFixedPoint:
    """A fixed point of the section map at one precision."""

    dps: int
    s: list
    period: object
    jacobian: object
    multipliers: list
    iterations: int
    residual: object
    seconds: float


class MPHybrid:
    """A HybridSystem's flow, guards, resets and section chart as mpmath callables at ``dps`` digits.

    Every public method runs inside ``mpmath.workdps(dps)``; the global precision is never changed.
    ``samples`` guard evaluations per Taylor step and the step cap ``h_max`` set how finely the
    guards are scanned for sign changes.
    """

    def __init__(
        self,
        system: HybridSystem,
        params: dict | None = None,
        dps: int = 30,
        *,
        t_max: float = 100.0,
        h_max: float = 0.5,
        samples: int = 4,
    ):
        self.system, self.dps = system, int(dps)
        self.t_max, self.h_max, self.samples = t_max, h_max, samples
        self.order = math.ceil(1.15 * self.dps) + 2  # minimises cost ~ order^2 / step (Jorba & Zou 2005)
        self.exact = exact_params(system, params)
        state = list(system.state)
        sec = system.section
        coords = list(sec.coords) if sec is not None else []
        self.n, self.ns = len(state), len(coords)
        psyms = list(self.exact)
        with mpmath.workdps(self.dps):
            self.p = [mpmath.mpf(sp.N(self.exact[s], self.dps + 10)) for s in psyms]
            self._tape = TaylorTape(list(system.rhs), state, self.exact)
            phi = sp.Matrix(self.n, self.ns, lambda i, j: sp.Dummy(f"phi_{i}_{j}"))
            ext = list(system.rhs) + list(system.rhs_jacobian * phi)
            self._tape_var = TaylorTape(ext, state + list(phi), self.exact)

        def fn(expr, args=(state,)):
            return sp.lambdify([*args, psyms], expr, "mpmath")

        self._rhs = fn(list(system.rhs))
        self._guards = []
        for g in system.guards:
            grad = sp.Matrix([g.expr]).jacobian(state)
            self._guards.append(
                {
                    "guard": g,
                    "g": fn(g.expr),
                    "grad": fn(list(grad)),
                    "armed": fn(g.armed) if g.armed is not None else None,
                    "reset": fn(list(g.reset)),
                    "dreset": fn(g.reset.jacobian(state).tolist()),
                }
            )
        if sec is not None:
            self._to_s = fn(list(sec.to_section))
            self._dto_s = fn(sec.to_section.jacobian(state).tolist())
            self._from_s = fn(list(sec.from_section), (coords,))
            self._dfrom_s = fn(sec.from_section.jacobian(coords).tolist(), (coords,))

    # -- pieces --

    def _step(self, coeffs: list, y) -> object:
        """Step size: the last two coefficients below 10^-dps relative to max(1, |y|)."""
        tol = mpmath.mpf(10) ** (-self.dps) * max(1, max(abs(v) for v in y))
        h = mpmath.mpf(self.h_max)
        for k in (self.order - 1, self.order):
            ck = max(abs(c[k]) for c in coeffs)
            if ck:
                h = min(h, (tol / ck) ** (mpmath.mpf(1) / k))
        return h

    def _levels(self, x, start: bool) -> list:
        """direction * g per guard; on a guard at a segment start, its sign is the flow's (no firing there)."""
        out = []
        tiny = mpmath.mpf(10) ** (6 - self.dps) * max(1, max(abs(v) for v in x))
        for gd in self._guards:
            d = gd["guard"].direction
            level = d * gd["g"](x, self.p)
            if start and abs(level) <= tiny:
                f = self._rhs(x, self.p)
                rate = d * mpmath.fdot(gd["grad"](x, self.p), f)
                level = mpmath.mpf(1) if rate > 0 else mpmath.mpf(-1)
            out.append(level)
        return out

    def _root(self, gd, coeffs, a, b):
        """Root of the guard on the step's Taylor polynomial in [a, b], to 10 extra digits."""
        d = gd["guard"].direction
        state = coeffs[: self.n]
        with mpmath.workdps(self.dps + 10):
            try:
                root = mpmath.findroot(
                    lambda s: d * gd["g"]([_horner(c, s) for c in state], self.p), (a, b), solver="anderson"
                )
            except (ValueError, ZeroDivisionError) as exc:
                raise HighPrecError(f"guard `{gd['guard'].name}`: root not refined in [{a}, {b}]: {exc}") from exc
        if not a <= root <= b:
            raise HighPrecError(f"guard `{gd['guard'].name}`: root {root} left its bracket [{a}, {b}]")
        return root

    def _saltation_reset(self, k: int, x_minus) -> object:
        """``DR (I - f grad(g)^T / (grad(g) . f))`` at the event state."""
        gd = self._guards[k]
        f = mpmath.matrix(self._rhs(x_minus, self.p))
        grad = mpmath.matrix(gd["grad"](x_minus, self.p))
        denom = (grad.T * f)[0]
        if denom == 0:
            raise HighPrecError(f"guard `{gd['guard'].name}` is grazed (grad(g).f = 0): no saltation")
        sal = mpmath.eye(self.n) - f * grad.T / denom
        return mpmath.matrix(gd["dreset"](x_minus, self.p)) * sal

    # -- flow and maps --

    def flow(self, x0: Sequence, phi0=None, max_events: int = 10_000, max_steps: int = 100_000) -> FlowEvent:
        """Integrate from ``x0`` to the first armed terminal event; non-terminal guards reset and go on.

        With ``phi0`` (n x ns) the tangent columns are integrated alongside and propagated
        through the saltation matrix of every non-terminal event.
        """
        with mpmath.workdps(self.dps):
            n, var = self.n, phi0 is not None
            tape = self._tape_var if var else self._tape
            x = [mpmath.mpf(v) for v in x0]
            phi = mpmath.matrix(phi0) if var else None
            t, log = mpmath.mpf(0), []
            levels = self._levels(x, True)
            for _ in range(max_steps):
                if len(log) >= max_events:
                    raise HighPrecError(f"{self.system.name}: more than {max_events} events")
                if t >= self.t_max:
                    raise NoEventError(f"{self.system.name}: no terminal event before t_max = {self.t_max}")
                y = x + ([phi[i, j] for i in range(n) for j in range(self.ns)] if var else [])
                coeffs = tape.ode_series(y, self.order)
                h = min(self._step(coeffs, y), self.t_max - t)
                if not h > mpmath.mpf(10) ** (-self.dps):
                    raise HighPrecError(f"{self.system.name}: step size underflow at t = {mpmath.nstr(t, 8)}")
                event = None
                a = mpmath.mpf(0)
                for j in range(1, self.samples + 1):
                    b = h * j / self.samples
                    xb = [_horner(c, b) for c in coeffs[:n]]
                    new = self._levels(xb, False)
                    roots = sorted(
                        (self._root(gd, coeffs, a, b), k)
                        for k, gd in enumerate(self._guards)
                        if levels[k] <= 0 < new[k]
                    )
                    for r, k in roots:
                        gd = self._guards[k]
                        xr = [_horner(c, r) for c in coeffs[:n]]
                        if gd["armed"] is None or gd["armed"](xr, self.p) > 0:
                            event = (r, k)
                            break
                    levels, a = new, b
                    if event is not None:
                        break
                sigma = event[0] if event else h
                y = [_horner(c, sigma) for c in coeffs]
                x, t = y[:n], t + sigma
                if var:
                    phi = mpmath.matrix(n, self.ns)
                    for i in range(n):
                        for jj in range(self.ns):
                            phi[i, jj] = y[n + i * self.ns + jj]
                if event is None:
                    continue
                k = event[1]
                log.append((t, k))
                gd = self._guards[k]
                if gd["guard"].terminal:
                    return FlowEvent(t, k, x, phi, log)
                if var:
                    phi = self._saltation_reset(k, x) * phi
                x = list(gd["reset"](x, self.p))
                levels = self._levels(x, True)
            raise HighPrecError(f"{self.system.name}: more than {max_steps} Taylor steps")

    def section_map(self, s: Sequence, jacobian: bool = False) -> SectionStep:
        """The return map in section coordinates (and its Jacobian by variational equations)."""
        if self.system.section is None:
            raise ValueError(f"{self.system.name}: no Poincare section chart")
        with mpmath.workdps(self.dps):
            s = [mpmath.mpf(v) for v in s]
            x0 = self._from_s(s, self.p)
            phi0 = mpmath.matrix(self._dfrom_s(s, self.p)) if jacobian else None
            ev = self.flow(x0, phi0)
            gd = self._guards[ev.guard]
            if not gd["guard"].returns:
                raise NoReturnError(
                    f"{self.system.name}: guard `{gd['guard'].name}` fired at t = {mpmath.nstr(ev.t, 8)}; "
                    "it does not return to the section"
                )
            x_plus = list(gd["reset"](ev.x_minus, self.p))
            s_next = list(self._to_s(x_plus, self.p))
            jac = None
            if jacobian:
                dp = self._saltation_reset(ev.guard, ev.x_minus) * ev.phi_minus
                jac = mpmath.matrix(self._dto_s(x_plus, self.p)) * dp
            return SectionStep(s_next, ev.t, ev.guard, jac)

    def fixed_point(self, guess: Sequence, *, tol=None, max_iter: int = 20) -> MPFixedPoint:
        """Newton on ``P(s) - s`` with the variational Jacobian; stops when the step is below ``tol``.

        ``tol`` defaults to 10^-(0.8 dps) relative to max(1, |s|): convergence is quadratic, so the
        point after such a step is good to the working precision. The Jacobian, multipliers and
        period are evaluated again at the converged point.
        """
        t0 = time.perf_counter()
        with mpmath.workdps(self.dps):
            tol = mpmath.mpf(10) ** -int(0.8 * self.dps) if tol is None else mpmath.mpf(tol)
            s = mpmath.matrix([mpmath.mpf(str(v)) if isinstance(v, float) else mpmath.mpf(v) for v in guess])
            eye = mpmath.eye(self.ns)
            iterations = 0
            while iterations < max_iter:
                iterations += 1
                step = self.section_map(list(s), jacobian=True)
                delta = mpmath.lu_solve(step.jacobian - eye, s - mpmath.matrix(step.s))
                s = s + delta
                if mpmath.norm(delta, mpmath.inf) <= tol * max(1, mpmath.norm(s, mpmath.inf)):
                    break
            else:
                raise NewtonError(
                    f"{self.system.name}: Newton did not converge in {max_iter} iterations at {self.dps} digits "
                    f"(last step {mpmath.nstr(mpmath.norm(delta, mpmath.inf), 3)})"
                )
            final = self.section_map(list(s), jacobian=True)
            residual = mpmath.norm(mpmath.matrix(final.s) - s, mpmath.inf)
            if residual > tol * max(1, mpmath.norm(s, mpmath.inf)):
                raise NewtonError(f"{self.system.name}: residual {mpmath.nstr(residual, 3)} after Newton")
            mults = _sorted_eigenvalues(final.jacobian)
            return MPFixedPoint(
                self.dps, list(s), final.t, final.jacobian, mults, iterations, residual, time.perf_counter() - t0
            )


def _sorted_eigenvalues(jac) -> list:
    """Eigenvalues by decreasing modulus, a conjugate pair's positive imaginary part first."""
    ev = mpmath.eig(jac, left=False, right=False)
    return sorted(ev, key=lambda z: (-round(float(abs(z)), 10), -float(mpmath.im(z))))


# ---------------------------------------------------------------------------------------------
# Certification: the same fixed point at two precisions, their difference as the error estimate


@dataclass
class CertifiedValue:
    """One quantity: value at the highest precision, the estimated error, and what it certifies.

    ``error`` is |value(high dps) - value(lower dps)|. A quantity whose value is below its error
    is ``zero`` (certified only as |value| <= error, absolutely); otherwise ``digits`` counts the
    significant digits with error < 0.5 * 10^-digits * |value|.
    """

    name: str
    value: object  # mpf or mpc
    error: object
    values: dict = field(default_factory=dict)  # dps -> value of each run

    @property
    def zero(self) -> bool:
        return abs(self.value) <= self.error

    @property
    def relative_error(self):
        return None if self.zero else self.error / abs(self.value)

    @property
    def digits(self) -> int:
        if self.zero:
            return 0
        if self.error == 0:
            return min(self.values)  # agreement to every digit of the lower precision
        return max(0, int(mpmath.floor(mpmath.log10(abs(self.value) / (2 * self.error)))))

    def certified(self, digits: int = 12) -> bool:
        """``digits`` significant digits (relative error < 0.5e-digits), or zero to 0.5e-digits absolutely."""
        bound = mpmath.mpf(10) ** (-digits) / 2
        return bool(self.error < bound) if self.zero else bool(self.error < bound * abs(self.value))

    def text(self, extra: int = 3) -> str:
        """The value to its certified digits plus ``extra`` more (complex: both parts)."""
        n = max(self.digits + extra, 6)
        return mpmath.nstr(self.value, n)


@dataclass
class Certificate:
    """A fixed point, period and multipliers certified by two high-precision computations."""

    model: str
    params: dict
    dps: tuple[int, ...]
    quantities: list[CertifiedValue]
    runs: list[MPFixedPoint]
    seconds: float

    def __getitem__(self, name: str) -> CertifiedValue:
        for q in self.quantities:
            if q.name == name:
                return q
        raise KeyError(name)

    def certified(self, digits: int = 12) -> bool:
        return all(q.certified(digits) for q in self.quantities)

    def table(self, digits: int = 12) -> str:
        rows = [f"{self.model} {self.params}: fixed point at dps {self.dps} in {self.seconds:.1f} s"]
        rows.append(f"{'quantity':<14} {'value':<52} {'est. error':<10} {'digits':>6}  {digits} digits?")
        for q in self.quantities:
            dig = "zero" if q.zero else str(q.digits)
            ok = "yes" if q.certified(digits) else "NO"
            rows.append(f"{q.name:<14} {q.text():<52} {mpmath.nstr(q.error, 2):<10} {dig:>6}  {ok}")
        return "\n".join(rows)

    def as_dict(self, digits: int = 12) -> dict:
        def num(v, n):
            if isinstance(v, mpmath.mpc):
                return {"re": mpmath.nstr(v.real, n), "im": mpmath.nstr(v.imag, n)}
            return mpmath.nstr(v, n)

        return {
            "model": self.model,
            "params": self.params,
            "dps": list(self.dps),
            "seconds": self.seconds,
            "certified": self.certified(digits),
            "quantities": {
                q.name: {
                    "value": num(q.value, max(self.dps)),
                    "error": mpmath.nstr(q.error, 3),
                    "digits": q.digits,
                    "zero": q.zero,
                    f"certified_{digits}": q.certified(digits),
                }
                for q in self.quantities
            },
            "runs": [
                {"dps": r.dps, "iterations": r.iterations, "residual": mpmath.nstr(r.residual, 3), "seconds": r.seconds}
                for r in self.runs
            ],
        }


def _match(reference: list, other: list) -> list:
    """``other`` reordered so each entry is the nearest to the reference entry (greedy)."""
    pool, out = list(other), []
    for z in reference:
        best = min(range(len(pool)), key=lambda i: abs(pool[i] - z))
        out.append(pool.pop(best))
    return out


def certify_fixed_point(
    system_or_model: HybridSystem | Model,
    params: dict | None,
    guess: Sequence[float],
    dps: Sequence[int] = (30, 40),
    **options,
) -> Certificate:
    """Fixed point, period and multipliers of the section map at each precision in ``dps``.

    Each precision runs Newton from ``guess`` independently. Values are those of the highest
    precision; the error of each is its difference from the next-lower precision. ``options``
    go to :class:`MPHybrid` (``t_max``, ``h_max``, ``samples``).
    """
    dps = tuple(sorted(int(d) for d in dps))
    if len(dps) < 2:
        raise ValueError("certification needs at least two precisions")
    system = system_or_model.derive() if isinstance(system_or_model, Model) else system_or_model
    t0 = time.perf_counter()
    runs = [MPHybrid(system, params, d, **options).fixed_point(guess) for d in dps]
    hi, lo = runs[-1], runs[-2]
    names = [str(c) for c in system.section.coords]
    pairs = [(n, hi.s[i], lo.s[i]) for i, n in enumerate(names)] + [("period", hi.period, lo.period)]
    pairs += [
        (f"multiplier {i + 1}", a, b)
        for i, (a, b) in enumerate(zip(hi.multipliers, _match(hi.multipliers, lo.multipliers)))
    ]
    quantities = []
    for name, a, b in pairs:
        with mpmath.workdps(hi.dps):
            quantities.append(CertifiedValue(name, a, abs(a - b), {hi.dps: a, lo.dps: b}))
    exact = exact_params(system, params)
    shown = {p.name: str(exact[p.symbol]) for p in system.params}
    return Certificate(system.name, shown, dps, quantities, runs, time.perf_counter() - t0)
