"""Nonholonomic mechanics: Kane's method with velocity constraints (rolling without slip).

A model declares a :class:`NonholonomicSystem`: a kinematics builder (the same
``build(q, frame, origin) -> Kinematics`` as :mod:`pdtk.derivations.mechanics`, with velocities
written through ``q(t)'``), which coordinates have *dependent* rates (the contact point on the
ground), and the velocity constraints (for rolling: :func:`no_slip`). The speeds are the rates of
the coordinates, ``u_i = q_i'``; the dependent ones are eliminated, so the state is
``(q_independent, u_independent, q_dependent)`` and

    q_ind' = u,   M(q) u' = F(q, u),   q_dep' = A(q) u.

``sympy.physics.mechanics.KanesMethod(u_dependent=..., velocity_constraints=...)`` does the
projection onto the admissible motions; the mass matrix it returns holds the differentiated
constraints in its last rows, which :func:`equations_of_motion` folds back into an ``n - m``
square system. A later 3D rimless wheel or walker reuses this with its own builder.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import sympy as sp
from sympy.physics import mechanics as me

from pdtk.derivations.mechanics import Kinematics, light_simplify

__all__ = ["NonholonomicSystem", "NonholonomicEquations", "no_slip", "trig_normal", "equations_of_motion", "energy"]


@dataclass(frozen=True)
class NonholonomicSystem:
    """What a nonholonomic model declares about its mechanics.

    ``constraints(kin)`` returns expressions linear and homogeneous in the rates ``q(t)'`` that
    vanish on admissible motions (one per dependent coordinate). ``nondimensional`` maps the
    dimensional symbols of ``build`` to their nondimensional replacements.
    """

    build: Callable[[Sequence[sp.Function], me.ReferenceFrame, me.Point], Kinematics]
    coordinates: tuple[str, ...]
    dependent: tuple[str, ...]
    constraints: Callable[[Kinematics], Sequence[sp.Expr]]
    nondimensional: dict[sp.Symbol, sp.Expr] = field(default_factory=dict)

    @property
    def independent(self) -> tuple[str, ...]:
        return tuple(c for c in self.coordinates if c not in self.dependent)

    @property
    def q(self) -> tuple[sp.Symbol, ...]:
        return tuple(sp.Symbol(n, real=True) for n in self.independent)

    @property
    def u(self) -> tuple[sp.Symbol, ...]:
        return tuple(sp.Symbol(f"{n}_dot", real=True) for n in self.independent)

    @property
    def q_dep(self) -> tuple[sp.Symbol, ...]:
        return tuple(sp.Symbol(n, real=True) for n in self.dependent)

    @property
    def state(self) -> tuple[sp.Symbol, ...]:
        return (*self.q, *self.u, *self.q_dep)


@dataclass(frozen=True)
class NonholonomicEquations:
    """``M u' = F``, ``q' = u`` and ``q_dep' = dependent_rates``, in plain symbols."""

    q: tuple[sp.Symbol, ...]
    u: tuple[sp.Symbol, ...]
    q_dep: tuple[sp.Symbol, ...]
    mass_matrix: sp.Matrix
    forcing: sp.Matrix
    dependent_rates: sp.Matrix
    method: str = "kane, with the velocity constraints"

    def accelerations(self) -> sp.Matrix:
        """``u' = M^-1 F``. Up to three speeds by Cramer's rule put in :func:`trig_normal` form
        (the disk's phi'' shrinks from 136 operations to 15); larger systems by LU solve."""
        if len(self.u) > 3:
            return sp.Matrix([light_simplify(e) for e in self.mass_matrix.LUsolve(self.forcing)])
        det = self.mass_matrix.det()
        return (self.mass_matrix.adjugate() * self.forcing).applyfunc(lambda e: trig_normal(e / det, self.q))

    def first_order(self) -> sp.Matrix:
        """Right-hand side in the state order ``(q, u, q_dep)``."""
        return sp.Matrix([*self.u, *self.accelerations(), *self.dependent_rates])

    def subs(self, mapping: dict) -> NonholonomicEquations:
        return NonholonomicEquations(
            self.q,
            self.u,
            self.q_dep,
            self.mass_matrix.subs(mapping),
            self.forcing.subs(mapping),
            self.dependent_rates.subs(mapping),
            self.method,
        )


def trig_normal(expr: sp.Expr, angles) -> sp.Expr:
    """``expr``, rational in the sines and cosines of ``angles``, as numerator over denominator
    reduced modulo sin^2 + cos^2 - 1 for each angle (sin^2 -> 1 - cos^2), common factors cancelled.
    A normal form: zero iff ``expr`` vanishes identically. Polynomial algebra, so it takes a fraction
    of a second where ``trigsimp`` or ``simplify`` take seconds to minutes."""
    pairs = [(sp.Dummy(f"s_{a}"), sp.Dummy(f"c_{a}")) for a in angles]
    expr = sp.sympify(expr).xreplace({sp.tan(a): sp.sin(a) / sp.cos(a) for a in angles})
    rep, back = {}, {}
    for a, (s, c) in zip(angles, pairs):
        rep.update({sp.sin(a): s, sp.cos(a): c})
        back.update({s: sp.sin(a), c: sp.cos(a)})
    num, den = sp.fraction(sp.cancel(sp.together(sp.expand_trig(expr).xreplace(rep))))
    basis = [s**2 + c**2 - 1 for s, c in pairs]
    gens = [g for pair in pairs for g in pair]

    def reduce(poly):
        return sp.reduced(sp.expand(poly), basis, *gens)[1] if gens else poly

    num, den = sp.fraction(sp.cancel(reduce(num) / reduce(den)))
    if num == 0:
        return sp.S.Zero
    return sp.factor(num).xreplace(back) / sp.factor(den).xreplace(back)


def no_slip(kin: Kinematics, body: str, contact: str, directions: Sequence[me.Vector]) -> list[sp.Expr]:
    """Rolling without slip: the velocity of ``body``'s material point at the (geometric) point
    ``contact`` has no component along ``directions`` (the ground plane)."""
    b = kin.bodies[body]
    r = kin.point(contact).pos_from(b.masscenter)
    v = b.masscenter.vel(kin.frame) + b.frame.ang_vel_in(kin.frame).cross(r)
    return [v.dot(d) for d in directions]


def _setup(system: NonholonomicSystem):
    t = me.dynamicsymbols._t
    q_t = [me.dynamicsymbols(n) for n in system.coordinates]
    rates = {n: me.dynamicsymbols(f"{n}_dot") for n in system.coordinates}
    frame = me.ReferenceFrame("N")
    origin = me.Point("O")
    origin.set_vel(frame, 0)
    kin = system.build(q_t, frame, origin)
    kd = {qt.diff(t): rates[n] for qt, n in zip(q_t, system.coordinates)}
    u_ind = [rates[n] for n in system.independent]
    u_dep = [rates[n] for n in system.dependent]
    cons = [sp.expand(sp.sympify(c).xreplace(kd)) for c in system.constraints(kin)]
    if len(cons) != len(u_dep):
        raise ValueError(f"{len(cons)} velocity constraints for {len(u_dep)} dependent speeds")
    c_mat, rhs = sp.linear_eq_to_matrix(cons, u_dep)
    solved = c_mat.LUsolve(rhs).applyfunc(lambda e: sp.trigsimp(sp.expand(e)))
    a_mat = solved.jacobian(u_ind)
    if any(not sp.expand(e).is_zero for e in solved - a_mat * sp.Matrix(u_ind)):
        raise ValueError("velocity constraints must be homogeneous in the speeds (no explicit time)")
    plain = {
        **{rates[n]: s for n, s in zip(system.independent, system.u)},
        **{qt: sp.Symbol(n, real=True) for qt, n in zip(q_t, system.coordinates)},
    }
    return t, q_t, kd, kin, u_ind, u_dep, cons, a_mat, plain


def kanes_method(system: NonholonomicSystem):
    """The ``KanesMethod`` of ``system`` after ``kanes_equations`` (dimensional symbols), with its
    coordinate and speed functions: for peers that take sympy.physics.mechanics objects (PyDy)."""
    t, q_t, kd, kin, u_ind, u_dep, cons, a_mat, plain = _setup(system)
    return _kane(kin, kd, u_ind, u_dep, cons), q_t, [*u_ind, *u_dep]


def _kane(kin, kd, u_ind, u_dep, cons):
    km = me.KanesMethod(
        kin.frame,
        q_ind=[qd.args[0] for qd in kd],
        u_ind=u_ind,
        u_dependent=u_dep,
        kd_eqs=[qd - r for qd, r in kd.items()],
        velocity_constraints=cons,
    )
    loads = [(b.masscenter, b.mass * kin.gravity) for b in kin.bodies.values()]
    km.kanes_equations(list(kin.bodies.values()), loads)
    return km


def equations_of_motion(system: NonholonomicSystem, dimensional: bool = False) -> NonholonomicEquations:
    """Kane's equations projected on the admissible motions, reduced to the independent speeds."""
    t, q_t, kd, kin, u_ind, u_dep, cons, a_mat, plain = _setup(system)
    km = _kane(kin, kd, u_ind, u_dep, cons)
    n = len(u_ind)
    mass, forcing = km.mass_matrix, km.forcing
    dep = dict(zip(u_dep, a_mat * sp.Matrix(u_ind)))
    # Fold u_dep' = A u' + A' u (the constraint rows) into the dynamic rows.
    m11, m12 = mass[:n, :n], mass[:n, n:]
    a_dot = a_mat.diff(t).xreplace(kd).xreplace(dep)
    reduced_m = m11 + m12 * a_mat
    reduced_f = forcing[:n, :].xreplace(dep) - m12 * a_dot * sp.Matrix(u_ind)
    tidy = lambda e: sp.trigsimp(sp.expand(sp.sympify(e).xreplace(plain)))  # noqa: E731
    eom = NonholonomicEquations(
        system.q,
        system.u,
        system.q_dep,
        reduced_m.applyfunc(tidy),
        reduced_f.applyfunc(tidy),
        (a_mat * sp.Matrix(u_ind)).applyfunc(tidy),
    )
    if not dimensional and system.nondimensional:
        eom = eom.subs(system.nondimensional)
    return eom


def energy(system: NonholonomicSystem, dimensional: bool = False) -> sp.Expr:
    """Total energy ``T + V`` on admissible motions (potential from the origin's height)."""
    t, q_t, kd, kin, u_ind, u_dep, cons, a_mat, plain = _setup(system)
    dep = dict(zip(u_dep, a_mat * sp.Matrix(u_ind)))
    total = sp.S.Zero
    for b in kin.bodies.values():
        total += b.kinetic_energy(kin.frame)
        total -= b.mass * b.masscenter.pos_from(kin.origin).dot(kin.gravity)
    total = sp.trigsimp(sp.expand(sp.sympify(total).xreplace(kd).xreplace(dep).xreplace(plain)))
    if not dimensional and system.nondimensional:
        total = total.subs(system.nondimensional)
    return sp.simplify(total)


def euler_312(frame: me.ReferenceFrame, heading, bank, pitch, names=("H", "B", "W")):
    """The frames of 3-1-2 Euler angles (Coleman 1998, App. D, Table D.1): heading about
    ``frame.z``, bank about the heading frame's x, pitch about the bank frame's y.

    Returns (heading frame, bank frame, body frame); ``body.dcm(frame)`` is the derived R of (D.1).
    """
    h = frame.orientnew(names[0], "Axis", (heading, frame.z))
    b = h.orientnew(names[1], "Axis", (bank, h.x))
    w = b.orientnew(names[2], "Axis", (pitch, b.y))
    return h, b, w
