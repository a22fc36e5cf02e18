"""The 2D straight-legged point-foot walker (Coleman 1998, chapter 5) and the simplest walker.

Physics (Sec. 5.1.1, Fig. 5.2): two identical rigid legs of length ``l``, mass ``M``, centre of mass
at (X_cm, Z_cm) in leg coordinates (Z along the leg from the foot, X forward), central inertia
``I_cm``, a frictionless hip hinge, a ramp of slope ``alpha``. Heelstrike is plastic; the trailing
leg leaves without impulse; the swing foot may pass through the ramp near mid-stance (scuffing is
ignored, as the seed does).

Conventions (the seed's): ``theta_st`` is the stance leg's angle from the slope normal, positive
when the hip is downhill of the foot; ``theta_sw`` is the swing leg's angle relative to the stance
leg, ``pi`` when the legs are together. Nondimensional: ``tau = t sqrt(g/l)``, ``I = I_cm/(M l^2)``,
``(x, z) = (X_cm, Z_cm)/l``.

Derived here: the swing-phase equations (5.4)-(5.8) by Kane's method; the heelstrike guard from the
swing-foot height above the ramp (its heelstrike factor, which excludes the legs-parallel scuffing
root); the heelstrike map from the two angular-momentum balances (5.13)-(5.14): the whole walker
about the new contact point, and the old stance leg about the hip. The post-impact labelling swaps
the legs: ``theta_st+ = theta_st + theta_sw - pi``, ``theta_sw+ = 2 pi - theta_sw`` (on the guard
this is the seed's (5.11) with the 2 pi wrap of theta_sw made explicit).

``simplest_walker`` (Sec. 5.5) is this model with point masses (x = 0, z = 1/(1+eta),
I = eta/(1+eta)^2), taken to the limit eta -> 0 by the toolkit.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import sympy as sp
from sympy.physics import mechanics as me
from sympy.simplify.fu import TR9

from pdtk.derivations.hybrid import Guard, Guess, HybridSystem, Model, Section
from pdtk.derivations.mechanics import (
    Conservation,
    Kinematics,
    MechanicalSystem,
    energy,
    equations_of_motion,
    impact_map,
    impulse_form,
    planar_rotation,
)
from pdtk.derivations.params import Domain, Param, ParamSet, SeedRef
from pdtk.errors import ParameterError

alpha = sp.Symbol("alpha", real=True)
I = sp.Symbol("I", nonnegative=True)
x = sp.Symbol("x", real=True)
z = sp.Symbol("z", real=True)
eta = sp.Symbol("eta", positive=True)
theta_st, theta_sw, omega_st, omega_sw = sp.symbols("theta_st theta_sw omega_st omega_sw", real=True)
STATE = (theta_st, theta_sw, omega_st, omega_sw)
M, l, g, I_cm, X, Z = sp.symbols("M l g I_cm X Z", positive=True)

PARAMS = ParamSet(
    model="walker_2d",
    params=(
        Param(
            "slope",
            alpha,
            "ramp angle, rad",
            0.009,
            Domain(
                low=-math.pi / 2, high=math.pi / 2, low_open=True, high_open=True, low_text="-pi/2", high_text="pi/2"
            ),
            "α",
            SeedRef("0.0090", "Fig. 5.5 caption"),
        ),
        Param(
            "inertia",
            I,
            "leg inertia about its centre of mass, I_cm/(M l^2)",
            0.0827,
            Domain(0.0, 1.0),
            "I",
            SeedRef("0.0827", "Fig. 5.5 caption"),
        ),
        Param(
            "x",
            x,
            "centre-of-mass offset forward of the leg line, X_cm/l",
            0.0,
            Domain(-1.0, 1.0),
            "x",
            SeedRef("0.0000", "Fig. 5.5 caption"),
        ),
        Param(
            "z",
            z,
            "centre-of-mass height along the leg from the foot, Z_cm/l",
            0.878,
            Domain(0.0, 1.0),
            "z",
            SeedRef("0.8780", "Fig. 5.5 caption"),
        ),
    ),
)


def _kinematics(q, frame: me.ReferenceFrame, foot: me.Point) -> Kinematics:
    """Stance foot at ``foot``; frame.x horizontal downhill, frame.y up; angles clockwise-positive."""
    th_st, th_sw = q
    stance = planar_rotation(frame, "S", -(alpha + th_st))  # S.y: foot -> hip, S.x: forward
    swing = planar_rotation(stance, "W", -th_sw)  # W.y: hip -> swing foot (pi = legs together)
    hip = foot.locatenew("hip", l * stance.y)
    com_st = foot.locatenew("G_st", Z * stance.y + X * stance.x)
    com_sw = hip.locatenew("G_sw", (l - Z) * swing.y - X * swing.x)  # the same leg, hanging (eq. B.13)
    swing_foot = hip.locatenew("swing_foot", l * swing.y)
    com_st.v2pt_theory(foot, frame, stance)
    hip.v2pt_theory(foot, frame, stance)
    com_sw.v2pt_theory(hip, frame, swing)
    swing_foot.v2pt_theory(hip, frame, swing)
    legs = {
        "stance": me.RigidBody("stance", com_st, stance, M, (me.inertia(stance, 0, 0, I_cm), com_st)),
        "swing": me.RigidBody("swing", com_sw, swing, M, (me.inertia(swing, 0, 0, I_cm), com_sw)),
    }
    return Kinematics(frame, foot, legs, -g * frame.y, {"hip": hip, "swing_foot": swing_foot})


MECHANICS = MechanicalSystem(
    _kinematics, ("theta_st", "theta_sw"), ("omega_st", "omega_sw"), {M: 1, l: 1, g: 1, I_cm: I, X: x, Z: z}
)


def relabel(q):
    """Post-heelstrike coordinates of the same configuration: the legs swap roles."""
    th_st, th_sw = q
    return [th_st + th_sw - sp.pi, 2 * sp.pi - th_sw]


def _normal(kin: Kinematics) -> me.Vector:
    return kin.frame.z


HEELSTRIKE = [
    Conservation(
        ("stance", "swing"),
        "swing_foot",
        ("stance", "swing"),
        "origin",
        _normal,
        "whole walker about the new contact point C (eq. 5.13)",
    ),
    Conservation(
        ("stance",), "hip", ("swing",), "hip", _normal, "old stance leg (the new swing leg) about the hip B (eq. 5.14)"
    ),
]


@functools.cache
def heelstrike():
    return impact_map(MECHANICS, relabel, HEELSTRIKE)


@functools.cache
def heelstrike_impulse():
    """The same impact by impulse-momentum in extended coordinates (independent check)."""
    return impulse_form(MECHANICS, relabel, "swing_foot")


@functools.cache
def geometry():
    """Swing-foot height above the ramp, its heelstrike factor, and the hip height (all in l)."""
    frame = me.ReferenceFrame("N")
    foot = me.Point("A")
    foot.set_vel(frame, 0)
    q_t = [me.dynamicsymbols("theta_st"), me.dynamicsymbols("theta_sw")]
    kin = _kinematics(q_t, frame, foot)
    plain = dict(zip(q_t, (theta_st, theta_sw)))
    normal = sp.sin(alpha) * frame.x + sp.cos(alpha) * frame.y  # the ramp descends towards +x
    height = sp.trigsimp(kin.points["swing_foot"].pos_from(foot).dot(normal)).xreplace(plain).subs(l, 1)
    hip = sp.trigsimp(kin.points["hip"].pos_from(foot).dot(frame.y)).xreplace(plain).subs(l, 1)
    # h = 2 cos(theta_sw/2) cos(theta_st + theta_sw/2): the first factor vanishes when the legs pass
    # each other (the scuffing root); heelstrike is the factor that depends on the stance angle.
    product = TR9(height)
    factors = [f for f in sp.Mul.make_args(product) if f.has(theta_st)]
    if len(factors) != 1:
        raise RuntimeError(f"unexpected swing-foot height {height}")
    return height, factors[0], hip


def _section() -> Section:
    s_th, s_om, s_ow = sp.symbols("theta_st omega_st omega_sw", real=True)
    return Section(
        coords=(s_th, s_om, s_ow),
        to_section=sp.Matrix([theta_st, omega_st, omega_sw]),
        from_section=sp.Matrix([s_th, sp.pi - 2 * s_th, s_om, s_ow]),
        doc="(theta_st, theta_st', theta_sw') just after heelstrike; theta_sw = pi - 2 theta_st there (eq. 5.10)",
    )


def _guards(system_reset: sp.Matrix) -> tuple[Guard, ...]:
    _, heel, hip = geometry()
    identity = sp.Matrix(STATE)
    return (
        # The heelstrike factor has the sign of the foot height only once the swing leg is ahead of
        # the stance leg (theta_sw < pi); armed there, it skips both the lift-off just after
        # heelstrike and the mid-stance scuffing root (on the guard this is theta_st > 0, eq. 5.10).
        Guard(
            "heelstrike",
            heel,
            -1,
            system_reset,
            "swing foot reaches the ramp ahead of the stance foot (eqs 5.9-5.10); the legs swap",
            armed=sp.pi - theta_sw,
        ),
        Guard("fall", hip, -1, identity, "the stance leg reaches the horizontal: the walker has fallen", returns=False),
    )


def _build() -> HybridSystem:
    eom = equations_of_motion(MECHANICS, "kane")
    imp = heelstrike()
    reset = sp.Matrix([*imp.q_plus, *imp.u_plus])
    return HybridSystem(
        name="walker_2d",
        params=PARAMS,
        state=STATE,
        rhs=eom.first_order(),
        guards=_guards(reset),
        section=_section(),
        energy=energy(MECHANICS),
        eom=eom,
        state_doc=(
            "theta_st: stance leg from the slope normal, rad",
            "theta_sw: swing leg from the stance leg, rad",
            "omega_st = theta_st'",
            "omega_sw = theta_sw'",
        ),
        notes=("tau = t sqrt(g/l); I = I_cm/(M l^2); (x, z) = (X_cm, Z_cm)/l",),
    )


# ---------------------------------------------------------------------------------------------
# Closed forms: the seed's matrices, for comparison with the derivation


class ClosedForms:
    """The derived equations in the seed's form (5.4): M q'' + V (rates^2) + G (trig) = 0, and T."""

    def __init__(self, system: HybridSystem):
        eom = system.eom
        c, s = sp.cos(theta_sw), sp.sin(theta_sw)
        self.mass_matrix = eom.mass_matrix.applyfunc(sp.expand)
        # forcing F = -(V w + G y): read V off the rate monomials and G off the gravity monomials
        rates = [omega_st**2, omega_sw**2, omega_st * omega_sw]
        forcing = sp.expand(eom.forcing.applyfunc(lambda e: sp.expand(sp.expand_trig(e))))
        self.V = sp.Matrix([[sp.simplify(-f.coeff(r)) for r in rates] for f in forcing])
        rest = [sp.simplify(f - sum(-self.V[i, j] * rates[j] for j in range(3))) for i, f in enumerate(forcing)]
        self.G = sp.Matrix([_coefficients(-r, GRAVITY_BASIS) for r in rest])
        self.seed_mass_matrix = _seed_m(c, s)
        self.seed_V = sp.Matrix([[0, x * c - (1 - z) * s, -2 * (x * c - (1 - z) * s)], [x * c - (1 - z) * s, 0, 0]])
        self.seed_G = sp.Matrix([[-x, -(1 + z), x, -(1 - z)], [0, 0, x, -(1 - z)]])
        imp = heelstrike()
        self.T = imp.matrix  # u+ = T(q-) u-
        self.seed_T = _seed_t()

    def summary(self) -> dict[str, sp.Expr]:
        def diff(a, b):
            return (a - b).applyfunc(lambda e: sp.simplify(sp.expand_trig(e)))

        return {
            "M (eq. 5.6, derived)": self.mass_matrix,
            "M - M as printed (eq. 5.6; the typo in M11)": diff(self.mass_matrix, self.seed_mass_matrix),
            "V (eq. 5.7, derived)": self.V,
            "V - V as printed (eq. 5.7; signs of V13, V21)": diff(self.V, self.seed_V),
            "G (eq. 5.8, derived)": self.G,
            "G - G as printed (eq. 5.8)": diff(self.G, self.seed_G),
            "T (eq. 5.17, derived; in theta_st-, theta_sw-)": self.T,
        }


GRAVITY_BASIS = (
    sp.cos(alpha + theta_st),
    sp.sin(alpha + theta_st),
    sp.cos(alpha + theta_st + theta_sw),
    sp.sin(alpha + theta_st + theta_sw),
)


def _coefficients(expr: sp.Expr, basis) -> list[sp.Expr]:
    """Constant coefficients k with expr = sum(k_j basis_j) (an identity in the angles)."""
    ks = sp.symbols(f"k0:{len(basis)}")
    residual = sp.expand(sp.expand_trig(expr - sum(k * f for k, f in zip(ks, basis))))
    gens = [sp.sin(alpha), sp.cos(alpha), sp.sin(theta_st), sp.cos(theta_st), sp.sin(theta_sw), sp.cos(theta_sw)]
    sol = sp.solve(sp.Poly(residual, *gens).coeffs(), ks, dict=True)
    if not sol:
        raise RuntimeError(f"{expr} is not a combination of {basis}")
    return [sp.simplify(sol[0].get(k, 0)) for k in ks]


def _seed_m(c, s) -> sp.Matrix:
    """Eq. 5.6 as printed."""
    m11 = 2 * ((1 + z**2 + x**2 - 2 * z) + I + (1 - z) * c + x * s)
    m12 = m11 / 2 - z
    return sp.Matrix([[m11, m12], [m12, m12 - (1 - z) * c - x * s]])


def _seed_t() -> sp.Matrix:
    """Eq. 5.17 as printed, in the pre-impact stance angle (theta_st-)."""
    c2, s2, s4 = sp.cos(2 * theta_st), sp.sin(2 * theta_st), sp.sin(4 * theta_st)
    t12 = I * (I + 2 * x**2 + (2 * z - 1) * (z - 1)) + x**2 * (x**2 - 3 * z + 1) + z**2 * (z**2 + 3 * (1 - z)) - z
    t11 = ((1 + z) * I - z**2 * (2 - z) + x**2 + z * (1 + x**2)) * c2 + x * (I - z * (1 - z) + x**2) * s2 + t12
    t21 = (
        (2 * z**2 * (2 - z) - 2 * z * (1 + x**2) * I + 2 * x * z * s2 + 2 * z * (1 - z) * c2) * c2
        - 2 * z**2 * (1 - z)
        + 2 * z * (x**2 + I)
    )
    t22 = ((1 - z) * I + z**2 * (2 - z) + x**2 - z * (1 + x**2)) * c2 + x * (I + z * (1 - z) + x**2) * s2 - t12
    d = (
        (x**2 + (1 - z) ** 2) * c2**2
        - x * (1 - z) * s4
        + I * (I + 2 * (x**2 - z * (1 - z) + 1))
        + z**2 * ((1 - z) ** 2 + 2 * x**2 + 1)
        + x**2 * (x**2 - 2 * z + 1)
        - 2 * z
        + 1
    )
    return sp.Matrix([[t11, t12], [t21, t22]]) / d


@functools.cache
def closed_forms() -> ClosedForms:
    return ClosedForms(MODEL.derive())


# ---------------------------------------------------------------------------------------------
# The simplest walker: the point-mass limit, derived from the general model


SIMPLEST_PARAMS = ParamSet(
    model="simplest_walker",
    params=(
        Param(
            "slope",
            alpha,
            "ramp angle, rad (the only parameter)",
            0.009,
            Domain(
                low=-math.pi / 2, high=math.pi / 2, low_open=True, high_open=True, low_text="-pi/2", high_text="pi/2"
            ),
            "α (γ in Garcia et al. 1998)",
            SeedRef("0.009", "Fig. 5.13 caption"),
        ),
    ),
)

POINT_MASSES = {x: 0, z: 1 / (1 + eta), I: eta / (1 + eta) ** 2}  # Sec. 5.5: M = m_f + m_h/2, eta = 2 m_f/m_h


def _limit(expr: sp.Expr) -> sp.Expr:
    """eta -> 0 of an expression of the general walker with point masses."""
    e = sp.together(sp.sympify(expr).subs(POINT_MASSES))
    return sp.simplify(sp.limit(e, eta, 0))


def _build_simplest() -> HybridSystem:
    general = MODEL.derive()
    rhs = general.rhs.applyfunc(_limit)
    reset = general.guard("heelstrike").reset.applyfunc(_limit)
    return dataclasses.replace(
        general,
        name="simplest_walker",
        params=SIMPLEST_PARAMS,
        rhs=rhs,
        guards=_guards(reset),
        energy=None,
        eom=None,
        notes=("tau = t sqrt(g/l); point masses at hip and feet, foot/hip mass ratio eta -> 0 (Sec. 5.5)",),
    )


# ---------------------------------------------------------------------------------------------
# Fixed-point guesses: the seed's gaits (Figs 5.5, 5.11, 5.13), refined by Newton


FIG_5_5 = {"slope": 0.009, "inertia": 0.0827, "x": 0.0, "z": 0.878}  # Fig. 5.5 caption
FIG_5_11 = {"slope": 0.009, "inertia": 0.0001922, "x": 0.0, "z": 0.998}  # Fig. 5.11 caption


def _require_downhill(model: str, params) -> None:
    slope = float(params["slope"])
    if slope <= 0:
        raise ParameterError(
            [
                f"{model}: slope = {slope:g}: a passive gait needs a downhill slope (slope > 0); "
                "every heelstrike loses energy that only gravity can restore"
            ]
        )


# The seed's printed gaits, section (theta_st, theta_st', theta_sw') just after heelstrike
GAIT_FIG_5_5 = (-0.1847, 0.2080, -0.0220)  # Fig. 5.5 caption, q*
GAIT_FIG_5_11_DOUBLE = (-0.1924, 0.2043, -0.3061)  # Fig. 5.11 caption, double swing
GAIT_FIG_5_11_SINGLE = (-0.1255, 0.2615, -0.1641)  # Fig. 5.11 caption, single swing


def guesses(params) -> list[Guess]:
    """The seed's gaits as Newton starts at their own parameters (Figs 5.5, 5.11: section
    (theta_st, theta_st', theta_sw') as printed), carried to ``params`` by continuation."""
    _require_downhill("walker_2d", params)
    return [
        Guess("gait", GAIT_FIG_5_5, "the period-one gait of Fig. 5.5", anchor=FIG_5_5),
        Guess("double-swing gait", GAIT_FIG_5_11_DOUBLE, "Fig. 5.11's double-swing gait", anchor=FIG_5_11),
        Guess("single-swing gait", GAIT_FIG_5_11_SINGLE, "Fig. 5.11's single-swing gait", anchor=FIG_5_11),
    ]


def simplest_guesses(params) -> list[Guess]:
    """Both period-one gaits, from the small-slope series (:mod:`.walker_asymptotics`)."""
    _require_downhill("simplest_walker", params)
    from pdtk.derivations.walker_asymptotics import simplest_gait_guesses

    return simplest_gait_guesses(params)


MODEL = Model(
    name="walker_2d",
    title="2D straight-legged point-foot walker (general mass distribution)",
    source="Coleman 1998, ch. 5",
    params=PARAMS,
    build=_build,
    closed_forms=closed_forms,
    guesses=guesses,
    doc=__doc__ or "",
)


def simplest_closed_forms():
    """The small-slope series of both gaits (:mod:`.walker_asymptotics`)."""
    from pdtk.derivations.walker_asymptotics import SeriesForms

    return SeriesForms()


SIMPLEST_WALKER = Model(
    name="simplest_walker",
    title="the simplest walking model (point masses, eta -> 0)",
    source="Coleman 1998, Sec. 5.5; Garcia et al. 1998",
    params=SIMPLEST_PARAMS,
    build=_build_simplest,
    closed_forms=simplest_closed_forms,
    guesses=simplest_guesses,
    parent="walker_2d",
    fixed={"x": 0.0, "z": 1.0, "inertia": 0.0},
    doc=__doc__ or "",
)
