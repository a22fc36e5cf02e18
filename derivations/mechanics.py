"""Mechanics layer: describe a system with sympy.physics.mechanics objects, derive its equations.

A model supplies a *kinematics builder*: a function that takes coordinate functions ``q(t)`` and
returns a :class:`Kinematics` (inertial frame, fixed origin, bodies, named points, gravity). From
that one description this module derives

* the equations of motion ``M(q) u' = F(q, u)`` with ``q' = u``, by Kane's method or Lagrange's
  (:func:`equations_of_motion`);
* the total energy ``T + V`` (:func:`energy`);
* impact (collision) maps from conservation of angular momentum about chosen points
  (:func:`impact_map`), for any number of degrees of freedom and bodies, planar or spatial.

Everything returned uses plain symbols (not ``dynamicsymbols``) so code generators can print it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import sympy as sp
from sympy.physics import mechanics as me

__all__ = [
    "Kinematics",
    "MechanicalSystem",
    "EquationsOfMotion",
    "Conservation",
    "ImpactMap",
    "equations_of_motion",
    "energy",
    "impact_map",
    "planar_rotation",
]


@dataclass
class Kinematics:
    """One configuration of a model, as sympy.physics.mechanics objects.

    ``origin`` is fixed in ``frame`` (the stance contact); ``points`` names further points that
    impacts refer to (the next contact point, a hip); ``gravity`` is the gravitational
    acceleration vector.
    """

    frame: me.ReferenceFrame
    origin: me.Point
    bodies: dict[str, me.RigidBody | me.Particle]
    gravity: me.Vector
    points: dict[str, me.Point] = field(default_factory=dict)

    def point(self, name: str) -> me.Point:
        return self.origin if name == "origin" else self.points[name]


@dataclass(frozen=True)
class MechanicalSystem:
    """What a model declares about its mechanics.

    ``build(q, frame, origin)`` receives a list of coordinate functions of time (one per name in
    ``coordinates``), the inertial frame and the stance-contact point, and returns the
    :class:`Kinematics`. The caller owns ``origin``'s velocity: fixed for the equations of motion,
    free (extended coordinates) for the impulse form of an impact. Two labellings of one
    configuration share the inertial frame. ``nondimensional`` maps the dimensional symbols used by
    ``build`` (mass, length, gravity, inertias) to their nondimensional replacements, e.g.
    ``{m: 1, l: 1, g: 1, I_C: inertia}`` for time ``tau = t*sqrt(g/l)``.
    """

    build: Callable[[Sequence[sp.Function], me.ReferenceFrame, me.Point], Kinematics]
    coordinates: tuple[str, ...]
    speeds: tuple[str, ...]
    nondimensional: dict[sp.Symbol, sp.Expr] = field(default_factory=dict)

    @property
    def q(self) -> tuple[sp.Symbol, ...]:
        return tuple(sp.Symbol(n, real=True) for n in self.coordinates)

    @property
    def u(self) -> tuple[sp.Symbol, ...]:
        return tuple(sp.Symbol(n, real=True) for n in self.speeds)


@dataclass(frozen=True)
class EquationsOfMotion:
    """``mass_matrix * u' = forcing`` and ``q' = u``, in plain symbols."""

    q: tuple[sp.Symbol, ...]
    u: tuple[sp.Symbol, ...]
    mass_matrix: sp.Matrix
    forcing: sp.Matrix
    method: str

    def accelerations(self) -> sp.Matrix:
        """``u' = M^{-1} F`` by LU solve. Simplified only when small: code generation's common
        subexpressions handle the rest, and ``simplify`` on a double pendulum takes minutes."""
        sol = self.mass_matrix.LUsolve(self.forcing)
        return sp.Matrix([light_simplify(e) for e in sol])

    def first_order(self) -> sp.Matrix:
        """The right-hand side of ``x' = f(x)`` with ``x = (q, u)``."""
        return sp.Matrix([*self.u, *self.accelerations()])

    def subs(self, mapping: dict) -> EquationsOfMotion:
        return EquationsOfMotion(
            self.q, self.u, self.mass_matrix.subs(mapping), self.forcing.subs(mapping), self.method
        )


def light_simplify(expr: sp.Expr, limit: int = 60) -> sp.Expr:
    """``simplify`` for small expressions, ``cancel`` of the combined fraction otherwise."""
    expr = sp.sympify(expr)
    if sp.count_ops(expr) <= limit:
        return sp.simplify(expr)
    return sp.together(expr)


def _time_symbols(system: MechanicalSystem, suffix: str = ""):
    q_t = [me.dynamicsymbols(n + suffix) for n in system.coordinates]
    u_t = [me.dynamicsymbols(n + suffix) for n in system.speeds]
    return q_t, u_t


def _to_plain(expr, q_t, u_t, q, u):
    """Replace q(t)', u(t)' and q(t), u(t) by plain symbols (derivatives first)."""
    t = me.dynamicsymbols._t
    repl = {}
    repl.update({qt.diff(t): ui for qt, ui in zip(q_t, u)})
    repl.update({ut.diff(t): sp.Symbol(f"{ui}_dot", real=True) for ut, ui in zip(u_t, u)})
    repl.update(dict(zip(u_t, u)))
    repl.update(dict(zip(q_t, q)))
    return expr.xreplace(repl) if isinstance(expr, sp.Basic) else expr.subs(repl)


def _fixed_origin(frame: me.ReferenceFrame, name: str = "O") -> me.Point:
    origin = me.Point(name)
    origin.set_vel(frame, 0)
    return origin


def _build_fixed(system: MechanicalSystem, q_t, frame: me.ReferenceFrame | None = None) -> Kinematics:
    frame = frame or me.ReferenceFrame("N")
    return system.build(q_t, frame, _fixed_origin(frame))


def _gravity_loads(kin: Kinematics):
    return [(b.masscenter, b.mass * kin.gravity) for b in kin.bodies.values()]


def equations_of_motion(system: MechanicalSystem, method: str = "kane", dimensional: bool = False) -> EquationsOfMotion:
    """Derive ``M(q) u' = F(q, u)`` (with ``q' = u``) by Kane's or Lagrange's method.

    The two methods are independent algorithms on the same description; tests check they agree.
    """
    if method not in ("kane", "lagrange"):
        raise ValueError(f"`method` must be 'kane' or 'lagrange'; got {method!r}")
    q_t, u_t = _time_symbols(system)
    kin = _build_fixed(system, q_t)
    t = me.dynamicsymbols._t
    bodies = list(kin.bodies.values())
    if method == "kane":
        kd = [qt.diff(t) - ut for qt, ut in zip(q_t, u_t)]
        km = me.KanesMethod(kin.frame, q_ind=q_t, u_ind=u_t, kd_eqs=kd)
        km.kanes_equations(bodies, _gravity_loads(kin))
        mass, forcing = km.mass_matrix, km.forcing
    else:
        lag = sp.S.Zero
        for b in bodies:
            b.potential_energy = -b.mass * b.masscenter.pos_from(kin.origin).dot(kin.gravity)
            lag += me.Lagrangian(kin.frame, b)
        lm = me.LagrangesMethod(lag, q_t)
        lm.form_lagranges_equations()
        # LagrangesMethod writes M q'' = F in terms of q(t)'' ; with u = q' this is M u' = F.
        qdd = {qt.diff(t, 2): ut.diff(t) for qt, ut in zip(q_t, u_t)}
        qd = {qt.diff(t): ut for qt, ut in zip(q_t, u_t)}
        mass = lm.mass_matrix.xreplace(qdd).xreplace(qd)
        forcing = lm.forcing.xreplace(qdd).xreplace(qd)
    q, u = system.q, system.u
    mass = sp.Matrix(_to_plain(mass, q_t, u_t, q, u))
    forcing = sp.Matrix(_to_plain(forcing, q_t, u_t, q, u))
    eom = EquationsOfMotion(q, u, mass.applyfunc(sp.trigsimp), forcing.applyfunc(sp.trigsimp), method)
    if not dimensional and system.nondimensional:
        eom = eom.subs(system.nondimensional)
    return eom


def energy(system: MechanicalSystem, dimensional: bool = False) -> sp.Expr:
    """Total mechanical energy ``T + V`` (potential measured from the origin), in plain symbols."""
    q_t, u_t = _time_symbols(system)
    kin = _build_fixed(system, q_t)
    t = me.dynamicsymbols._t
    total = sp.S.Zero
    for b in kin.bodies.values():
        total += b.kinetic_energy(kin.frame)
        total -= b.mass * b.masscenter.pos_from(kin.origin).dot(kin.gravity)
    total = total.xreplace({qt.diff(t): ut for qt, ut in zip(q_t, u_t)})
    total = sp.trigsimp(sp.expand(_to_plain(total, q_t, u_t, system.q, system.u)))
    if not dimensional and system.nondimensional:
        total = total.subs(system.nondimensional)
    return sp.simplify(total)


@dataclass(frozen=True)
class Conservation:
    """Angular momentum about a point is unchanged through an impact (no impulsive moment about it).

    ``pre_bodies`` about ``pre_point`` in the pre-impact labelling equals ``post_bodies`` about
    ``post_point`` in the post-impact labelling. ``axis`` picks one component (a function of the
    pre-impact :class:`Kinematics` returning a vector, e.g. a hinge axis or the planar normal);
    ``None`` keeps all three components.
    """

    pre_bodies: tuple[str, ...]
    pre_point: str
    post_bodies: tuple[str, ...]
    post_point: str
    axis: Callable[[Kinematics], me.Vector] | None = None
    note: str = ""


@dataclass(frozen=True)
class ImpactMap:
    """``q+ = relabel(q-)``, ``u+ = T(q-) u-``, in plain symbols of the pre-impact state."""

    q_plus: sp.Matrix
    u_plus: sp.Matrix
    matrix: sp.Matrix  # T(q-): u+ = T u-


def _angular_momentum(kin: Kinematics, names: Sequence[str], point: me.Point) -> me.Vector:
    total = me.Vector(0)
    for name in names:
        total += kin.bodies[name].angular_momentum(point, kin.frame)
    return total


def impact_map(
    system: MechanicalSystem,
    relabel: Callable[[Sequence[sp.Expr]], Sequence[sp.Expr]],
    conservation: Sequence[Conservation],
    dimensional: bool = False,
) -> ImpactMap:
    """Derive the velocity jump of a plastic impact from conservation of angular momentum.

    ``relabel(q)`` gives the post-impact coordinates of the same physical configuration (the new
    stance contact becomes the origin). Each :class:`Conservation` contributes one equation per
    kept component; together they must determine the post-impact speeds uniquely.
    """
    q_pre_t, _ = _time_symbols(system)
    q_post_t, _ = _time_symbols(system, "_post")
    frame = me.ReferenceFrame("N")
    kin_pre = _build_fixed(system, q_pre_t, frame)
    kin_post = _build_fixed(system, q_post_t, frame)
    t = me.dynamicsymbols._t
    q, u = system.q, system.u
    u_post = tuple(sp.Symbol(f"{n}_post", real=True) for n in system.speeds)
    q_plus = [sp.sympify(e) for e in relabel(q)]
    pre_repl = {**{qt.diff(t): ui for qt, ui in zip(q_pre_t, u)}, **dict(zip(q_pre_t, q))}
    post_repl = {**{qt.diff(t): ui for qt, ui in zip(q_post_t, u_post)}, **dict(zip(q_post_t, q_plus))}
    equations = []
    for c in conservation:
        h_pre = _angular_momentum(kin_pre, c.pre_bodies, kin_pre.point(c.pre_point))
        h_post = _angular_momentum(kin_post, c.post_bodies, kin_post.point(c.post_point))
        if c.axis is None:
            diff = (h_pre - h_post).to_matrix(kin_pre.frame)
            comps = list(diff)
        else:
            axis = c.axis(kin_pre)
            comps = [(h_pre - h_post).dot(axis)]
        for e in comps:
            e = sp.sympify(e).xreplace(post_repl).xreplace(pre_repl)
            equations.append(sp.expand(e))
    a_mat, b_vec = sp.linear_eq_to_matrix(equations, list(u_post))
    if a_mat.shape[0] != len(u_post):
        raise ValueError(f"impact: {a_mat.shape[0]} conservation equations for {len(u_post)} unknown speeds")
    a_mat = a_mat.applyfunc(lambda e: sp.trigsimp(sp.expand_trig(e)))
    b_vec = b_vec.applyfunc(lambda e: sp.trigsimp(sp.expand_trig(e)))
    sol = a_mat.LUsolve(b_vec)
    sol = sol.applyfunc(light_simplify)
    jac = sol.jacobian(list(u)).applyfunc(light_simplify)
    q_plus_m = sp.Matrix(q_plus)
    if not dimensional and system.nondimensional:
        sol = sol.subs(system.nondimensional).applyfunc(light_simplify)
        jac = jac.subs(system.nondimensional).applyfunc(light_simplify)
        q_plus_m = q_plus_m.subs(system.nondimensional)
    return ImpactMap(q_plus_m, sol, jac)


@dataclass(frozen=True)
class ImpulseForm:
    """An impact in extended coordinates ``q_e = (base translation, q)``.

    ``mass_matrix`` is the free system's ``M_e(q)``; ``contact_jacobian`` is ``d r_c / d q_e`` of the
    new contact point. The plastic impact solves
    ``[[M_e, -J^T], [J, 0]] [q_e'+, impulse] = [M_e q_e'-, 0]`` with the base at rest before it.
    """

    coordinates: tuple[sp.Symbol, ...]
    mass_matrix: sp.Matrix
    contact_jacobian: sp.Matrix
    relabel_jacobian: sp.Matrix  # d q+ / d q: maps post-impact velocities to the new labelling


def impulse_form(
    system: MechanicalSystem,
    relabel: Callable[[Sequence[sp.Expr]], Sequence[sp.Expr]],
    contact: str,
    spatial: bool = False,
    dimensional: bool = False,
) -> ImpulseForm:
    """Impulse-momentum description of an impact at the named ``contact`` point.

    An independent route to the impact map (Hurmuzlu-Marghitu; Westervelt-Grizzle): the same
    bodies, no choice of points about which momentum is conserved. Tests check it agrees with
    :func:`impact_map`.
    """
    q_t, _ = _time_symbols(system)
    axes = ("x", "y", "z") if spatial else ("x", "y")
    base_t = [me.dynamicsymbols(f"base_{a}") for a in axes]
    frame = me.ReferenceFrame("N")
    fixed = _fixed_origin(frame, "F")
    origin = fixed.locatenew("O", sum((b * getattr(frame, a) for b, a in zip(base_t, axes)), me.Vector(0)))
    origin.set_vel(
        frame, sum((b.diff(me.dynamicsymbols._t) * getattr(frame, a) for b, a in zip(base_t, axes)), me.Vector(0))
    )
    kin = system.build(q_t, frame, origin)
    t = me.dynamicsymbols._t
    qe_t = [*base_t, *q_t]
    speeds = [sp.Symbol(f"{c}_dot", real=True) for c in (*[f"base_{a}" for a in axes], *system.coordinates)]
    coords = tuple(sp.Symbol(f"base_{a}", real=True) for a in axes) + system.q
    kinetic = sum((b.kinetic_energy(frame) for b in kin.bodies.values()), sp.S.Zero)
    kinetic = kinetic.xreplace({c.diff(t): v for c, v in zip(qe_t, speeds)})
    mass = sp.hessian(sp.expand(kinetic), speeds)
    r_c = kin.point(contact).pos_from(fixed).to_matrix(frame)[: len(axes), :]
    jac = r_c.jacobian(qe_t)
    plain = dict(zip(qe_t, coords))
    mass = mass.xreplace(plain).applyfunc(sp.trigsimp)
    jac = jac.xreplace(plain).applyfunc(sp.trigsimp)
    rel = sp.Matrix([sp.sympify(e) for e in relabel(system.q)]).jacobian(list(system.q))
    if not dimensional and system.nondimensional:
        mass, jac, rel = (mat.subs(system.nondimensional) for mat in (mass, jac, rel))
    return ImpulseForm(coords, mass, jac, rel)


def solve_impulse(form: ImpulseForm, u_minus: Sequence[sp.Expr]) -> sp.Matrix:
    """Post-impact speeds in the new labelling, symbolically (base at rest before the impact)."""
    nb = len(form.coordinates) - len(u_minus)
    qd_minus = sp.Matrix([0] * nb + list(u_minus))
    m, j = form.mass_matrix, form.contact_jacobian
    k = j.shape[0]
    lhs = sp.Matrix(sp.BlockMatrix([[m, -j.T], [j, sp.zeros(k, k)]]))
    rhs = sp.Matrix([*(m * qd_minus), *([0] * k)])
    sol = lhs.LUsolve(rhs)
    qd_plus = sol[nb : len(form.coordinates), :]
    return (form.relabel_jacobian * qd_plus).applyfunc(sp.simplify)


def planar_rotation(parent: me.ReferenceFrame, name: str, angle: sp.Expr) -> me.ReferenceFrame:
    """A frame rotated counterclockwise by ``angle`` about ``parent.z`` (the planar normal)."""
    frame = parent.orientnew(name, "Axis", (angle, parent.z))
    return frame
