"""The rolling disk carrying two oblique ("crooked") masses on a frictionless fork (Coleman 1998,
Sec. 3.3).

Physics, as the seed describes it (Fig. 3.3): a thin uniform disk (diametral moment ``J``, axial
``2J``, in ``m_T r^2``) rolls without slip; two identical planar bodies, fixed symmetrically about the
disk plane with their centres of mass at the disk centre ``G``, are carried by a massless fork
that does not pitch with the disk (same heading and bank) and slides frictionlessly on the ground at
``E = D + L i_b``. ``i_b`` is horizontal, so ``E`` stays on the ground, the normal force there does no
work and ``L`` drops out. The masses' inertia about ``G`` in the bank frame is
``[[A, 0, C], [0, A + B, 0], [C, 0, B]] m_T r^2`` (planar: ``I_yy = I_xx + I_zz``); ``m_T`` is the total
mass, all of it at ``G``, so how it is split between disk and masses does not enter.

Conventions as in :mod:`pdtk.derivations.rolling_disk`; ``rho^2 = 1/(2J + 1)``. The parameter
``inertia`` is the seed's ``2J`` (the disk's axial moment over ``m_T r^2``; the seed's "re-define
J = I_xx^G/(m_T r^2)" must mean the disk's moment, otherwise ``J = A``).

Derived here: the equations of motion (the seed's 3.13-3.15 contain typos, see
docs/seed_errors.md), the linearization (3.16)-(3.18), P, Q, R, S of (3.20)-(3.22), the criterion
(3.23), the massless-disk limit (3.24) and the steady state (3.28)-(3.29).
"""

from __future__ import annotations

import functools

import sympy as sp
from sympy.physics import mechanics as me

from pdtk.derivations import nonholonomic as nh
from pdtk.derivations import rolling_disk as rd
from pdtk.derivations.hybrid import HybridSystem, Model, Output
from pdtk.derivations.mechanics import Kinematics
from pdtk.derivations.params import Constraint, Domain, Param, ParamSet, SeedRef
from pdtk.derivations.rolling_disk import ACCEL, STATE, phi_dot, psi, psi_dot, speed, theta_dot

J2 = sp.Symbol("2J", nonnegative=True)
A, B, C = sp.symbols("A B C", real=True)
Jd, Ixx, Izz, Ixz = sp.symbols("J_d I_xx I_zz I_xz", real=True)
m, r, g = rd.m, rd.r, rd.g  # m is the total mass m_T

PARAMS = ParamSet(
    model="oblique_disk",
    params=(
        Param(
            "inertia",
            J2,
            "disk's axial moment of inertia over m_T r^2",
            0.5,
            Domain(low=0.0, high=1.0),
            "2J",
            SeedRef("0.5", "Fig. 3.5 caption (2J = 0.5)"),
        ),
        Param("A", A, "masses' I_xx^G/(m_T r^2)", 0.5, Domain(low=0.0), "A", SeedRef("0.5", "Sec. 3.4.2")),
        Param("B", B, "masses' I_zz^G/(m_T r^2)", 0.5, Domain(low=0.0), "B", SeedRef("0.5", "Sec. 3.4.2")),
        Param(
            "C", C, "masses' product of inertia I_xz^G/(m_T r^2)", 0.25, Domain(), "C", SeedRef("0.25", "Sec. 3.4.2")
        ),
    ),
    # Sec. 3.3: positive definiteness A > 0, B > 0, AB > C^2; the semidefinite boundary is kept so that
    # A = B = C = 0 (no masses) reduces to the disk as the seed says.
    constraints=(Constraint("positive semidefiniteness A*B >= C**2", A * B - C**2 >= 0, ("A", "B", "C")),),
)


def _kinematics(q, frame: me.ReferenceFrame, origin: me.Point) -> Kinematics:
    """The disk (pitching body frame) and the masses fixed in the bank frame, both centred at G."""
    bank, body, contact, centre = rd.disk_geometry(q, frame, origin)
    disk = me.RigidBody("disk", centre, body, m, (me.inertia(body, Jd, 2 * Jd, Jd), centre))
    masses = me.RigidBody("masses", centre, bank, 0, (me.inertia(bank, Ixx, Ixx + Izz, Izz, 0, 0, Ixz), centre))
    return Kinematics(
        frame, origin, {"disk": disk, "masses": masses}, -g * frame.z, {"contact": contact, "centre": centre}
    )


MECHANICS = nh.NonholonomicSystem(
    _kinematics,
    rd.MECHANICS.coordinates,
    rd.MECHANICS.dependent,
    rd.MECHANICS.constraints,
    {m: 1, r: 1, g: 1, Jd: J2 / 2, Ixx: A, Izz: B, Ixz: C},
)


def _build() -> HybridSystem:
    eom = nh.equations_of_motion(MECHANICS)
    e = nh.energy(MECHANICS)
    return HybridSystem(
        name="oblique_disk",
        params=PARAMS,
        state=STATE,
        rhs=eom.first_order(),
        guards=(),
        energy=e,
        eom=eom,
        state_doc=rd.STATE_DOC,
        notes=("tau = t sqrt(g/r); inertias in m_T r^2; rho^2 = 1/(2J + 1)",),
        outputs=(*rd.centre_outputs(), Output("energy", e, "total energy T + V in m_T g r")),
    )


class ClosedForms(rd.ClosedForms):
    """Sec. 3.3 closed forms: the disk's, plus the bank equation P psi'' + Q psi' + R psi = S."""

    params = PARAMS
    rho2 = sp.Symbol("rho^2", positive=True)
    criterion_place = "eq. 3.23"
    seed_variable = "rho^2"
    dimensional = {J2: 2 * Jd / (m * r**2), A: Ixx / (m * r**2), B: Izz / (m * r**2), C: Ixz / (m * r**2)}

    def __init__(self, system: HybridSystem):
        super().__init__(system)
        # (3.20)-(3.22): after the heading equation is integrated once (3.19), the bank obeys
        # P psi'' + Q psi' + R psi = S. Normalised to P = 1, Q and R are the coefficients of the
        # wobble factor of the characteristic polynomial and S = R psi_ss with psi_ss the centre
        # the linear motion settles to (the projector on ker A).
        if self.zero_roots != 2 or self.char_poly.degree() != 2:
            raise RuntimeError(f"expected s^2 (s^2 + Q s + R); got s^{self.zero_roots} ({self.char_poly})")
        self.P = sp.S.One
        self.Q = sp.factor(self.damping)
        self.R = sp.factor(self.omega2)
        self.S = sp.factor(self.R * self.psi_star)
        self.psi_ss = sp.factor(self.S / self.R)
        # rational in 2J with a denominator AB + B - C^2 at 2J = 0: the limit is the value there
        self.massless_disk = {
            k: sp.factor(sp.cancel(v).subs(J2, 0))
            for k, v in (("P", self.P), ("Q", self.Q), ("R", self.R), ("S", self.S))
        }

    def thin(self, expr):
        """``expr`` in the seed's rho^2 = 1/(2J + 1)."""
        out = sp.sympify(expr).subs(J2, 1 / self.rho2 - 1)
        return out.applyfunc(sp.factor) if isinstance(out, sp.MatrixBase) else sp.factor(sp.simplify(out))

    def seed_pqrs(self) -> dict[str, sp.Expr]:
        """(3.21)-(3.22) as printed, in rho^2."""
        p2 = self.rho2
        w = speed
        return {
            "P": 4 * p2**2 * (A * B - C**2) / (1 - p2**2) + 2 * p2 * (B / (1 - p2) + A / (1 + p2)) + 1,
            "Q": 4 * C * p2**2 * w / (1 - p2**2),
            "R": 2 * ((2 * w**2 - p2) / (1 + p2) - 2 * B * p2**2 / (1 - p2**2)),
            "S": 2
            * w
            / (1 + p2)
            * (2 * (rd.bank0 * w + rd.heading_rate0) + 2 * p2 * (B * rd.heading_rate0 + C * rd.bank_rate0) / (1 - p2)),
        }

    def seed_equations(self) -> list[sp.Expr]:
        """(3.13)-(3.15) as printed."""
        pdd, sdd, tdd = ACCEL
        p2 = 1 / (J2 + 1)
        s, c = sp.sin(psi), sp.cos(psi)
        return [
            (1 + p2 * (1 + 2 * A)) * sdd
            + 2 * p2 * C * c * pdd
            - (1 + p2 * (1 + 2 * A)) * s * c * phi_dot**2
            - 2 * c * phi_dot * theta_dot
            - 2 * p2 * s,
            (p2 * (2 * (A + 2 * B) - 1) + 2 * (1 - p2 * (1 + 2 * A)) * s * c + 1) * pdd
            + 4 * C * p2 * (c * sdd - s * psi_dot**2)
            + 8 * A * p2 * c * s * psi_dot * phi_dot
            + 4 * (1 - p2) * c * psi_dot * theta_dot,
            tdd + s * pdd + (1 + p2) * c * phi_dot * psi_dot,
        ]

    seed_labels = ("eq. 3.13", "eq. 3.14", "eq. 3.15")
    linear_labels = ("eq. 3.16", "eq. 3.17", "eq. 3.18")

    def seed_linear_equations(self) -> list[sp.Expr]:
        """(3.16)-(3.18) as printed."""
        pdd, sdd, tdd = ACCEL
        p2 = 1 / (J2 + 1)
        return [
            (1 + p2 * (1 + 2 * A)) * sdd + 2 * C * p2 * pdd - 2 * speed * phi_dot - 2 * p2 * psi,
            (1 + p2 * (2 * B - 1)) * pdd + 2 * C * p2 * sdd + 2 * (1 - p2) * speed * psi_dot,
            tdd,
        ]

    def seed_comparison(self) -> dict[str, sp.Expr]:
        """Each printed equation on the derived motion: zero where the seed is right."""
        return dict(zip(self.seed_labels, rd.residuals(self.system, self.seed_equations())))

    def corrected_3_14(self) -> sp.Expr:
        """The heading equation in the seed's form (3.14): the combination of the derived equations
        without theta'' and without gravity (E_1 - sin psi E_3), scaled so that its psi' theta' term
        is the seed's 4(1 - rho^2) cos psi psi' theta'."""
        mass, forcing = self.system.eom.mass_matrix, self.system.eom.forcing
        eqs = [sum(mass[i, j] * ACCEL[j] for j in range(3)) - forcing[i] for i in range(3)]
        combo = sp.expand(eqs[0] - sp.sin(psi) * eqs[2])
        scale = sp.cancel(4 * (1 - 1 / (J2 + 1)) * sp.cos(psi) / combo.coeff(psi_dot).coeff(theta_dot))
        return sp.expand(sp.trigsimp(sp.expand(scale * combo)))

    def summary(self) -> dict[str, sp.Expr]:
        out = super().summary()
        differs = sp.Symbol("differs")
        key = "printed equations on the derived motion (0: right)"
        out[key] = out[key].applyfunc(lambda e: 0 if e.is_zero else differs)
        corrected = self.corrected_3_14()
        out["(3.14) derived in the seed's form"] = self.thin(corrected)
        out["(3.14) printed minus derived"] = self.thin(rd.trig_reduce(sp.expand(self.seed_equations()[1] - corrected)))
        out.update(
            {
                "P psi'' + Q psi' + R psi = S (eq. 3.20), normalised P = 1": sp.Matrix(
                    [self.P, self.Q, self.R, self.S]
                ),
                "same in rho^2 (eqs 3.21-3.22)": sp.Matrix([self.thin(v) for v in (self.Q, self.R, self.S)]),
                "psi_ss = S/R (eq. 3.28)": self.thin(self.psi_ss),
                "massless disk 2J -> 0 (eq. 3.24): P, Q, R, S": sp.Matrix(list(self.massless_disk.values())),
            }
        )
        return out


@functools.cache
def closed_forms() -> ClosedForms:
    return ClosedForms(MODEL.derive())


MODEL = Model(
    name="oblique_disk",
    title="rolling disk with two oblique masses on a frictionless fork",
    source="Coleman 1998, Sec. 3.3",
    params=PARAMS,
    build=_build,
    closed_forms=closed_forms,
    doc=__doc__ or "",
)
