"""A disk rolling without slip on a level plane (Coleman 1998, Sec. 3.2 and App. D).

Physics: a rigid axisymmetric disk of mass ``m`` and radius ``r`` with diametral moment ``I_d`` and
axial moment ``I_a`` about its centre ``G`` rolls without slip on a horizontal plane; gravity along
``-z``. The seed's thin uniform disk is ``I_d = J m r^2, I_a = 2J m r^2`` with ``2J = 1/2``; the hoop
is ``I_a = m r^2, I_d = m r^2/2``.

Conventions (the seed's): 3-1-2 Euler angles (App. D) -- heading ``phi`` about ``z_f``, bank
``psi`` about ``x_h``, pitch ``theta`` about ``y_b`` (the axle); rolling forward in ``+x`` is
``theta' > 0``. Time ``tau = t sqrt(g/r)``, inertias in ``m r^2``, ``lambda^2 = 1/(I_a/(m r^2) + 1)``
(eq. 3.5 for the thin disk). The state is the seed's (3.1) followed by the contact point on the
ground: ``(phi, psi, theta, phi', psi', theta', x, y)``.

Derived here (nothing transcribed): the rotation matrices of (D.1)-(D.4), the equations of motion
by Kane's method with the two rolling constraints (:mod:`pdtk.derivations.nonholonomic`), the
energy, the linearization about upright rolling, its characteristic polynomial and criterion,
the steady circular motions and the centre of the wobble (3.10)-(3.12), (3.25)-(3.27).
"""

from __future__ import annotations

import dataclasses
import functools

import mpmath
import sympy as sp
from sympy.physics import mechanics as me

from pdtk.derivations import nonholonomic as nh
from pdtk.derivations import stability
from pdtk.derivations.hybrid import HybridSystem, Model, Output
from pdtk.derivations.mechanics import Kinematics
from pdtk.derivations.params import Constraint, Domain, Param, Params, ParamSet, SeedRef

# ---------------------------------------------------------------------------------------------
# Symbols: nondimensional parameters, state, and the dimensional symbols of the derivation
axial = sp.Symbol("I_a", nonnegative=True)  # I_a/(m r^2): the seed's 2J for the thin disk
diametral = sp.Symbol("I_d", positive=True)  # I_d/(m r^2): the seed's J
phi, psi, theta, x, y = sp.symbols("phi psi theta x y", real=True)
phi_dot, psi_dot, theta_dot = sp.symbols("phi_dot psi_dot theta_dot", real=True)
STATE = (phi, psi, theta, phi_dot, psi_dot, theta_dot, x, y)
m, r, g, Ia, Id = sp.symbols("m r g Ia Id", positive=True)

PARAMS = ParamSet(
    model="rolling_disk",
    params=(
        Param(
            "axial",
            axial,
            "axial moment of inertia I_a/(m r^2)",
            0.5,
            Domain(low=0.0, high=1.0),
            "2J",
            SeedRef("0.5", "Ch. 3, Fig. 3.4 caption (2J = 0.5)"),
        ),
        Param(
            "diametral",
            diametral,
            "diametral moment of inertia I_d/(m r^2)",
            0.25,
            Domain(low=0.0, low_open=True),
            "J",
            SeedRef("0.25", "Ch. 3, Sec. 3.2 (J = I_xx/(m r^2), 2J = 0.5)"),
        ),
    ),
    # all mass within the rim: I_a <= m r^2; principal moments (I_d, I_a, I_d): triangle I_a <= 2 I_d
    constraints=(
        Constraint("the triangle inequality axial <= 2*diametral", axial <= 2 * diametral, ("axial", "diametral")),
    ),
)

# The reference motion of the closed forms (an initial condition, not a parameter of the flow).
speed, bank0, heading_rate0, bank_rate0 = sp.symbols("theta_dot0 psi0 phi_dot0 psi_dot0", real=True)
REFERENCE = ParamSet(
    model="rolling_disk reference motion",
    params=(
        Param(
            "speed",
            speed,
            "pitch rate theta'_0 of the upright rolling (forward: > 0, as the criteria assume)",
            5.773502691896258,
            Domain(low=0.0, low_open=True),
            "θ̇₀",
            SeedRef("sqrt(100/3)", "Sec. 3.4.1: theta0'^2 = 100 lambda^2/2"),
        ),
        Param("bank", bank0, "initial bank perturbation", 0.001, Domain(), "Δψ₀", SeedRef("0.001", "Sec. 3.4.1")),
        Param("heading_rate", heading_rate0, "initial heading-rate perturbation", 0.0, Domain(), "φ̇₀"),
        Param("bank_rate", bank_rate0, "initial bank-rate perturbation", 0.0, Domain(), "ψ̇₀"),
    ),
)


def disk_geometry(q, frame: me.ReferenceFrame, origin: me.Point):
    """Bank frame, body frame, contact point D at (x, y, 0) and centre G (r from D along z_b),
    with G's velocity from differentiating its position (the rolling constraints come separately)."""
    ph, ps, th, xx, yy = q
    _, bank, body = nh.euler_312(frame, ph, ps, th)
    contact = origin.locatenew("D", xx * frame.x + yy * frame.y)
    centre = contact.locatenew("G", r * bank.z)
    centre.set_vel(frame, centre.pos_from(origin).dt(frame))
    return bank, body, contact, centre


def _kinematics(q, frame: me.ReferenceFrame, origin: me.Point) -> Kinematics:
    _, body, contact, centre = disk_geometry(q, frame, origin)
    disk = me.RigidBody("disk", centre, body, m, (me.inertia(body, Id, Ia, Id), centre))
    return Kinematics(frame, origin, {"disk": disk}, -g * frame.z, {"contact": contact, "centre": centre})


def _rolling(kin: Kinematics) -> list[sp.Expr]:
    return nh.no_slip(kin, "disk", "contact", (kin.frame.x, kin.frame.y))


MECHANICS = nh.NonholonomicSystem(
    _kinematics,
    ("phi", "psi", "theta", "x", "y"),
    ("x", "y"),
    _rolling,
    {m: 1, r: 1, g: 1, Ia: axial, Id: diametral},
)


STATE_DOC = (
    "phi: heading, rad (3-1-2 Euler angles, App. D)",
    "psi: bank, rad",
    "theta: pitch (rolling angle), rad",
    "phi_dot = phi'",
    "psi_dot = psi'",
    "theta_dot = theta' (forward rolling > 0)",
    "x: contact point on the ground, units of r",
    "y: contact point on the ground, units of r",
)


def centre_outputs() -> tuple[Output, ...]:
    """The disk centre G above the contact point (x, y): x_G, y_G, z_G in units of r."""
    frame = me.ReferenceFrame("F")
    _, bank, _ = nh.euler_312(frame, phi, psi, theta)
    rel = bank.z.to_matrix(frame)
    return (
        Output("x_G", x + rel[0], "centre of the disk, ground x (units of r)"),
        Output("y_G", y + rel[1], "centre of the disk, ground y"),
        Output("z_G", rel[2], "height of the centre (cos psi)"),
    )


def _build() -> HybridSystem:
    eom = nh.equations_of_motion(MECHANICS)
    e = nh.energy(MECHANICS)
    return HybridSystem(
        name="rolling_disk",
        params=PARAMS,
        state=STATE,
        rhs=eom.first_order(),
        guards=(),
        energy=e,
        eom=eom,
        state_doc=STATE_DOC,
        notes=("tau = t sqrt(g/r); inertias in m r^2; lambda^2 = 1/(I_a + 1) (eq. 3.5)",),
        outputs=(*centre_outputs(), Output("energy", e, "total energy T + V in m g r")),
    )


# ---------------------------------------------------------------------------------------------
# App. D as printed (for the comparison with the derived rotation matrices)


def seed_rotations() -> dict[str, sp.Matrix]:
    """R3, R1, R2 (D.2) and R (D.4) exactly as the seed prints them."""
    cf, sf = sp.cos(phi), sp.sin(phi)
    cs, ss = sp.cos(psi), sp.sin(psi)
    ct, st = sp.cos(theta), sp.sin(theta)
    return {
        "R3": sp.Matrix([[cf, sf, 0], [-sf, cf, 0], [0, 0, 1]]),
        "R1": sp.Matrix([[1, 0, 0], [0, cs, ss], [0, -ss, cs]]),
        "R2": sp.Matrix([[ct, -st, 0], [0, 1, 0], [st, 0, ct]]),
        "R": sp.Matrix(
            [
                [ct * cf - st * sf * ss, ct * sf + st * sf * cs, st * cs],
                [-cs * sf, cf * cs, ss],
                [st * cf, sf * st - cf * ss * ct, cs * ct],
            ]
        ),
    }


def derived_rotations() -> dict[str, sp.Matrix]:
    """The same matrices from the frame definitions (e_child = R e_parent)."""
    f = me.ReferenceFrame("F")
    h, b, w = nh.euler_312(f, phi, psi, theta)
    return {"R3": h.dcm(f), "R1": b.dcm(h), "R2": w.dcm(b), "R": w.dcm(f).applyfunc(sp.expand)}


def misprinted_entries(name: str) -> str:
    """1-based (row,col) entries where the seed's matrix differs from the derived one."""
    seed, ours = seed_rotations()[name], derived_rotations()[name]
    bad = [f"({i + 1},{j + 1})" for i in range(3) for j in range(3) if not sp.simplify(seed[i, j] - ours[i, j]).is_zero]
    return " ".join(bad) or "none"


# ---------------------------------------------------------------------------------------------
# Closed forms


HURWITZ_LABEL = (
    "Routh-Hurwitz determinants (all > 0 <=> asymptotically stable;"
    " all 0 when nothing dissipates: then at best neutral stability)"
)


class ClosedForms:
    """Closed forms of Sec. 3.2 from the derived flow: linearization about upright rolling at
    ``theta' = theta_dot0``, characteristic polynomial, criterion, steady circles, wobble centre.

    The linear analysis uses the reduced state ``(psi, phi', psi', theta')``: the flow does not
    depend on ``phi``, ``theta`` or the contact point.
    """

    params = PARAMS
    s = sp.Symbol("s")

    def __init__(self, system: HybridSystem):
        self.system = system
        rhs = dict(zip(system.state, system.rhs))
        self.lin_state = (psi, phi_dot, psi_dot, theta_dot)
        lin_rhs = sp.Matrix([rhs[v] for v in self.lin_state])
        ignorable = {phi, theta, x, y} & set().union(*(e.free_symbols for e in lin_rhs))
        if ignorable:
            raise RuntimeError(f"flow depends on {ignorable}: the reduced linear analysis does not apply")
        self.upright = {psi: 0, phi_dot: 0, psi_dot: 0, theta_dot: speed}
        self.A = stability.linearize(lin_rhs, self.lin_state, self.upright)
        self.zero_roots, self.char_poly = stability.characteristic_polynomial(self.A, self.s)
        self.hurwitz = stability.hurwitz_conditions(self.char_poly)
        coeffs = self.char_poly.all_coeffs()
        self.damping = coeffs[-2] if len(coeffs) > 2 else sp.S.Zero  # s^1 coefficient of the wobble factor
        self.omega2 = sp.factor(coeffs[-1])  # wobble frequency squared (3.27 is this, not omega)
        self.period = 2 * sp.pi / sp.sqrt(self.omega2)
        w2 = sp.Symbol("w2")
        in_w2 = sp.together(self.omega2.subs(speed**2, w2))
        if in_w2.has(speed):
            raise RuntimeError("the wobble's stiffness depends on the sign of the speed")
        self.critical_speed2 = _linear_root(sp.numer(in_w2), w2)  # criterion: theta_dot0^2 > this (3.12)
        # Where the linear motion settles (or oscillates about): the projector on ker A (3.10, 3.25).
        x0 = sp.Matrix([bank0, heading_rate0, bank_rate0, 0])
        centre = stability.zero_projector(self.A) * x0
        self.psi_star = sp.factor(centre[0])
        self.phi_dot_star = sp.factor(centre[1])
        # Steady circular rolling of the nonlinear flow: psi' = 0, psi'' = 0 (phi'', theta'' vanish).
        acc = {v: rhs[v] for v in (phi_dot, psi_dot, theta_dot)}
        self.steady_theta_dot = _linear_root(sp.numer(sp.together(acc[psi_dot].subs(psi_dot, 0))), theta_dot)
        steady = {psi_dot: 0, theta_dot: self.steady_theta_dot}
        if any(trig_reduce(acc[v].subs(steady)) != 0 for v in (phi_dot, theta_dot)):
            raise RuntimeError("phi'' or theta'' does not vanish on the steady circles")
        # Rolling first integrals: spin a = theta' + sin(psi) phi' and b = cos(psi) phi' obey a linear
        # ODE in psi, d(a, b)/dpsi = K(psi) (a, b) (Chaplygin); K derived from the flow. Transporting
        # (a, b) along K back to psi = 0 gives two conserved quantities.
        self.first_integral_matrix = self._integral_matrix(acc)
        self.dimensional_critical_speed2 = self._dimensional_criterion()

    def _integral_matrix(self, acc) -> sp.Matrix | None:
        """K(psi), or None where the rates are not of that form (the disk with oblique masses)."""
        a, b = sp.symbols("a b", real=True)
        self.integral_symbols = (a, b)
        back = {phi_dot: b / sp.cos(psi), theta_dot: a - sp.tan(psi) * b}
        a_dot = acc[theta_dot] + sp.sin(psi) * acc[phi_dot] + sp.cos(psi) * psi_dot * phi_dot
        b_dot = sp.cos(psi) * acc[phi_dot] - sp.sin(psi) * psi_dot * phi_dot
        k = []
        for e in (a_dot, b_dot):
            sample = {v: sp.Rational(i + 2, 7) for i, v in enumerate(sorted(e.free_symbols, key=str))}
            if not sp.N(e.subs(psi_dot, 0).subs(sample), 30).is_zero:  # nonzero at a point: not of this form
                return None
            per = sp.simplify(sp.expand(sp.cancel(e.xreplace(back) / psi_dot)))
            if psi_dot in per.free_symbols:
                return None
            k.append([sp.simplify(per.diff(a)), sp.simplify(per.diff(b))])
        return sp.Matrix(k)

    dimensional = {axial: Ia / (m * r**2), diametral: Id / (m * r**2)}

    def _dimensional_criterion(self) -> sp.Expr:
        """theta'^2 > ... in rad^2/s^2 (t, not tau): tau = t sqrt(g/r), inertias back in m r^2."""
        return sp.factor(self.critical_speed2.subs(self.dimensional) * g / r)

    @property
    def dimensional_omega2(self) -> sp.Expr:
        """Wobble frequency squared in 1/s^2 at pitch rate ``Omega`` rad/s (``speed`` read as Omega)."""
        return sp.factor(self.omega2.subs(self.dimensional).subs(speed, speed * sp.sqrt(r / g)) * g / r)

    # -- the seed's notation -------------------------------------------------------------------
    lam2 = sp.Symbol("lambda^2", positive=True)

    def thin(self, expr):
        """``expr`` for the thin disk (I_d = I_a/2) in lambda^2 = 1/(I_a + 1)."""
        out = sp.sympify(expr).subs(diametral, axial / 2).subs(axial, 1 / self.lam2 - 1)
        return out.applyfunc(sp.factor) if isinstance(out, sp.MatrixBase) else sp.factor(sp.simplify(out))

    def seed_equations(self) -> list[sp.Expr]:
        """(3.2)-(3.4) as printed, in the state symbols (second derivatives as psi_ddot etc.)."""
        pdd, sdd, tdd = ACCEL
        l2 = 1 / (axial + 1)
        s, c = sp.sin(psi), sp.cos(psi)
        return [
            (1 + l2) * sdd - 2 * c * phi_dot * theta_dot - (1 + l2) * s * c * phi_dot**2 - 2 * l2 * s,
            c * pdd + 2 * psi_dot * theta_dot,
            tdd + s * pdd + (1 + l2) * c * phi_dot * psi_dot,
        ]

    linear_labels = ("eq. 3.7", "eq. 3.8", "eq. 3.9")

    def seed_linear_equations(self) -> list[sp.Expr]:
        """(3.7)-(3.9) as printed, in the perturbations (psi, phi', psi', theta') and ACCEL."""
        pdd, sdd, tdd = ACCEL
        l2 = 1 / (axial + 1)
        return [(1 + l2) * sdd - 2 * speed * phi_dot - 2 * l2 * psi, pdd + 2 * speed * psi_dot, tdd]

    def seed_linear_residuals(self) -> dict[str, sp.Expr]:
        """Each printed linear equation on the derived linearization: zero where it is right."""
        rows = dict(zip(self.lin_state, self.A * sp.Matrix(self.lin_state)))
        acc = dict(zip(ACCEL, (rows[phi_dot], rows[psi_dot], rows[theta_dot])))
        out = {}
        for label, e in zip(self.linear_labels, self.seed_linear_equations()):
            out[label] = sp.factor(sp.cancel(e.subs(acc).subs(diametral, axial / 2)))
        return out

    def seed_comparison(self) -> dict[str, sp.Expr]:
        """Each printed equation on the derived motion (thin disk): zero where the seed is right."""
        eqs = [e.subs(diametral, axial / 2) for e in self.seed_equations()]
        system = dataclasses.replace(self.system, eom=self.system.eom.subs({diametral: axial / 2}))
        return dict(zip(self.seed_labels, residuals(system, eqs)))

    seed_labels = ("eq. 3.2", "eq. 3.3", "eq. 3.4")

    criterion_place = "eq. 3.12"
    seed_variable = "thin disk, lambda^2"

    def summary(self) -> dict[str, sp.Expr]:
        v, eq = self.seed_variable, self.criterion_place
        return {
            "reduced linear state": sp.Matrix(self.lin_state),
            "A = df/dx at upright rolling theta' = theta_dot0": self.A,
            f"characteristic polynomial / s^{self.zero_roots}": self.char_poly.as_expr(),
            HURWITZ_LABEL: sp.Matrix(self.hurwitz),
            f"wobble frequency^2 (eq. 3.27; {v})": self.thin(self.omega2),
            f"criterion theta_dot0^2 > ({eq})": self.critical_speed2,
            f"criterion ({eq}; {v})": self.thin(self.critical_speed2),
            "criterion, dimensional (theta' in rad/s)": self.dimensional_critical_speed2,
            "wobble frequency^2, dimensional (1/s^2; theta_dot0 in rad/s)": self.dimensional_omega2,
            f"psi* (eq. 3.25; {v})": self.thin(self.psi_star),
            f"phi'* (eqs 3.10, 3.26; {v})": self.thin(self.phi_dot_star),
            "steady circle theta'(psi, phi')": self.steady_theta_dot,
            "printed equations on the derived motion (0: right)": sp.Matrix(list(self.seed_comparison().values())),
            "printed linearized equations on the derived linearization (0: right)": sp.Matrix(
                list(self.seed_linear_residuals().values())
            ),
        }

    # -- numbers --------------------------------------------------------------------------------
    def subs(self, params, reference=None) -> dict:
        if not isinstance(params, Params):
            params = self.params.resolve(params)
        out = {p.symbol: sp.Float(params[p.name], 40) for p in self.params}
        if reference is not None:
            if not isinstance(reference, Params):
                reference = REFERENCE.resolve(reference)
            out.update({p.symbol: sp.Float(reference[p.name], 40) for p in REFERENCE})
        return out

    def evaluate(self, expr, params, reference=None, digits: int = 30):
        """``expr`` at validated parameters (and reference motion) with mpmath."""
        with mpmath.workdps(digits + 10):
            val = sp.N(sp.sympify(expr).subs(self.subs(params, reference)), digits + 5)
            return mpmath.mpf(str(val))


def _linear_root(expr: sp.Expr, var: sp.Symbol) -> sp.Expr:
    """The root of ``expr``, which must be linear in ``var`` (faster than ``solve`` on big trig)."""
    expr = sp.expand(expr)
    if not sp.expand(expr.diff(var, 2)).is_zero:
        raise RuntimeError(f"not linear in {var}")
    return sp.factor(sp.cancel(sp.expand_trig(-expr.subs(var, 0) / expr.diff(var))))


ACCEL = sp.symbols("phi_ddot psi_ddot theta_ddot", real=True)


def trig_reduce(expr: sp.Expr) -> sp.Expr:
    """:func:`~pdtk.derivations.nonholonomic.trig_normal` in the bank angle: zero iff ``expr``
    vanishes identically."""
    return nh.trig_normal(expr, (psi,))


def residuals(system: HybridSystem, equations) -> list[sp.Expr]:
    """Each equation (linear in ACCEL) on the derived motion: ``f + s^T M^-1 F`` times det M,
    reduced by :func:`trig_reduce`; zero where the equation follows from the derived ones."""
    mass, forcing = system.eom.mass_matrix, system.eom.forcing
    det, adj = sp.expand(mass.det()), mass.adjugate()
    out = []
    for e in equations:
        e = sp.expand(e)
        coef = sp.Matrix([e.coeff(a) for a in ACCEL])
        rest = e - sum(k * a for k, a in zip(coef, ACCEL))
        out.append(trig_reduce(rest * det + (coef.T * adj * forcing)[0]))
    return out


@functools.cache
def closed_forms() -> ClosedForms:
    return ClosedForms(MODEL.derive())


MODEL = Model(
    name="rolling_disk",
    title="disk rolling without slip on a level plane (general axisymmetric inertia)",
    source="Coleman 1998, Sec. 3.2, App. D",
    params=PARAMS,
    build=_build,
    closed_forms=closed_forms,
    doc=__doc__ or "",
)
