"""The 2D rimless spoked wheel on a slope (Coleman 1998, chapter 2 and appendix C).

Physics, as the seed describes it (Sec. 2.2, Fig. 2.2): a rigid wheel of mass ``m``, central
moment of inertia ``I_C`` and ``n`` evenly spaced spokes of length ``l`` rolls on a ramp of angle
``alpha``. The stance spoke is a frictionless hinge; collisions are instantaneous and plastic, the
trailing spoke leaves without impulse.

Conventions (the seed's):

* ``theta`` is the stance spoke's angle from the vertical, counterclockwise positive; downhill
  rolling is ``theta' > 0`` and the stance interval is ``I = [alpha - pi/n, alpha + pi/n]``.
* Nondimensional: ``tau = t*sqrt(g/l)``, speeds in ``sqrt(g*l)``, energies in ``m*g*l``; the
  inertia parameter is ``2J = I_C/(m l^2)`` and ``lambda^2 = 1/(2J+1)``.
* The Poincaré section is "just after a collision"; its chart is the measure of angular velocity
  ``z = theta'^2 sgn(theta')`` (eq. 2.20): ``z >= 0`` sits at ``theta = alpha - pi/n`` and ``z < 0``
  at ``theta = alpha + pi/n`` (eq. 2.16).

What is derived here (nothing is transcribed): the stance equation (2.2) by Kane's method, the
impact ratio ``mu`` (2.8) from conservation of angular momentum about the new contact point
(2.5-2.6), the collision guards from the spoke-tip height above the ramp, and the exact return
map (2.25) from the energy first integral (2.11), including the branch the seed misses for
``alpha > pi/n`` (docs/seed_errors.md, FLAG-1).

Special case the seed argues (Sec. 2.6.3): for ``mu <= 0`` (``n = 3`` with ``2J <= 1/2``) the
support transfer would reverse the rotation; the wheel instead makes infinitely many collisions in
zero time and stops dead on two spokes. The reset therefore uses ``max(mu, 0)``.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import mpmath
import sympy as sp
from sympy.physics import mechanics as me

from pdtk.derivations.hybrid import Guard, Guess, HybridSystem, Model, Section
from pdtk.derivations.mechanics import (
    Conservation,
    Kinematics,
    MechanicalSystem,
    energy,
    equations_of_motion,
    impact_map,
    planar_rotation,
)
from pdtk.derivations.params import Domain, Param, Params, ParamSet, SeedRef
from pdtk.errors import UndefinedError

# ---------------------------------------------------------------------------------------------
# Parameters (nondimensional) and the dimensional symbols of the derivation
n = sp.Symbol("n", positive=True)
alpha = sp.Symbol("alpha", nonnegative=True)
J2 = sp.Symbol("2J", nonnegative=True)  # the seed's 2J = I_C/(m l^2)
theta, omega = sp.symbols("theta omega", real=True)  # omega = theta' (d/dtau)
z = sp.Symbol("z", real=True)

m, l, g, I_C = sp.symbols("m l g I_C", positive=True)

PARAMS = ParamSet(
    model="rimless_wheel_2d",
    params=(
        Param(
            "n",
            n,
            "number of spokes",
            6,
            Domain(low=3, integer=True),
            "n",
            SeedRef("6", "Ch. 2, Figs 2.5-2.29 (canonical case)"),
        ),
        Param(
            "slope",
            alpha,
            "ramp angle, rad",
            math.pi / 15,
            Domain(low=0.0, high=math.pi / 2, high_open=True, high_text="pi/2"),
            "α",
            SeedRef("pi/15", "Ch. 2, Figs 2.5-2.11"),
        ),
        Param(
            "inertia",
            J2,
            "central inertia I_C/(m l^2)",
            0.5,
            Domain(low=0.0, high=1.0),
            "2J",
            SeedRef("0.5", "Ch. 2, eq. 2.3 and all figures (uniform disk)"),
        ),
    ),
)
# inertia <= 1: every mass element lies within the spoke radius l, so I_C <= m l^2 (Sec. 2.6.3).

STATE = (theta, omega)
BETA = 2 * sp.pi / n  # angle between spokes


def _kinematics(q, frame: me.ReferenceFrame, tip: me.Point) -> Kinematics:
    """Wheel pivoting on the stance tip A; C at distance l along the stance spoke.

    ``frame`` is inertial: ``frame.x`` horizontal, ``frame.y`` up.
    """
    (th,) = q
    wheel_frame = planar_rotation(frame, "W", th)
    centre = tip.locatenew("C", l * wheel_frame.y)
    centre.v2pt_theory(tip, frame, wheel_frame)
    wheel = me.RigidBody("wheel", centre, wheel_frame, m, (me.inertia(wheel_frame, 0, 0, I_C), centre))
    # Spoke tips next to the stance spoke: downhill ("next", at theta - 2pi/n) and uphill ("prev").
    nxt = centre.locatenew("B", -l * (sp.sin(BETA) * wheel_frame.x + sp.cos(BETA) * wheel_frame.y))
    prv = centre.locatenew("P", -l * (-sp.sin(BETA) * wheel_frame.x + sp.cos(BETA) * wheel_frame.y))
    for p in (nxt, prv):
        p.v2pt_theory(centre, frame, wheel_frame)
    return Kinematics(frame, tip, {"wheel": wheel}, -g * frame.y, {"next": nxt, "prev": prv})


MECHANICS = MechanicalSystem(_kinematics, ("theta",), ("omega",), {m: 1, l: 1, g: 1, I_C: J2})


def slope_normal(frame: me.ReferenceFrame) -> me.Vector:
    """Unit normal of the ramp; the ramp descends towards -N.x (the direction of theta' > 0)."""
    return -sp.sin(alpha) * frame.x + sp.cos(alpha) * frame.y


def _planar_normal(kin: Kinematics) -> me.Vector:
    return kin.frame.z


@functools.cache
def impacts():
    """Impact maps of a downhill and an uphill support transfer (eqs 2.4-2.7)."""
    down = impact_map(
        MECHANICS,
        lambda q: [q[0] - BETA],
        [Conservation(("wheel",), "next", ("wheel",), "origin", _planar_normal, "H about the new contact B (eq. 2.5)")],
    )
    up = impact_map(
        MECHANICS,
        lambda q: [q[0] + BETA],
        [Conservation(("wheel",), "prev", ("wheel",), "origin", _planar_normal, "H about the new (uphill) contact")],
    )
    return down, up


@functools.cache
def tip_heights() -> tuple[sp.Expr, sp.Expr]:
    """Heights above the ramp of the next (downhill) and previous (uphill) spoke tips, in units of l."""
    frame = me.ReferenceFrame("N")
    origin = me.Point("A")
    origin.set_vel(frame, 0)
    kin = _kinematics([me.dynamicsymbols("theta")], frame, origin)
    normal = slope_normal(kin.frame)
    out = []
    for name in ("next", "prev"):
        h = kin.points[name].pos_from(kin.origin).dot(normal)
        h = sp.trigsimp(h).xreplace({me.dynamicsymbols("theta"): theta}).subs(l, 1)
        out.append(h)
    return out[0], out[1]


def _build() -> HybridSystem:
    eom = equations_of_motion(MECHANICS, "kane")
    rhs = eom.first_order()
    down, up = impacts()
    h_next, h_prev = tip_heights()
    mu_raw = down.matrix[0, 0]
    dead_stop = sp.Piecewise((mu_raw, mu_raw > 0), (0, True))  # Sec. 2.6.3: mu <= 0 stops the wheel
    guards = (
        Guard(
            "downhill",
            h_next,
            -1,
            sp.Matrix([down.q_plus[0], dead_stop * omega]),
            "next spoke tip reaches the ramp (theta = alpha + pi/n); support moves downhill",
        ),
        Guard(
            "uphill",
            h_prev,
            -1,
            sp.Matrix([up.q_plus[0], dead_stop * omega]),
            "previous spoke tip reaches the ramp (theta = alpha - pi/n); support moves uphill",
        ),
    )
    section = Section(
        coords=(z,),
        to_section=sp.Matrix([omega * sp.Abs(omega)]),
        from_section=sp.Matrix(
            [
                sp.Piecewise((alpha - sp.pi / n, z >= 0), (alpha + sp.pi / n, True)),
                sp.Piecewise((sp.sqrt(z), z >= 0), (-sp.sqrt(-z), True)),
            ]
        ),
        doc="z = theta'^2 sgn(theta') just after a collision (eq. 2.20); z >= 0 at theta = alpha - pi/n",
    )
    return HybridSystem(
        name="rimless_wheel_2d",
        params=PARAMS,
        state=STATE,
        rhs=rhs,
        guards=guards,
        section=section,
        energy=energy(MECHANICS),
        eom=eom,
        state_doc=("theta: stance-spoke angle from the vertical, rad", "omega: theta' = d theta/d tau"),
        notes=("tau = t sqrt(g/l); lambda^2 = 1/(2J+1)",),
    )


@functools.cache
def linearized() -> HybridSystem:
    """McGeer's linear analysis (Sec. 2.12): the stance flow to first order in theta
    (theta'' = lambda^2 theta, eq. 2.68) with the same collisions and section."""
    from pdtk.perturbation import expand

    system = MODEL.derive()
    rhs = system.rhs.applyfunc(lambda e: expand(e, theta, 2).expr())
    energy_lin = expand(system.energy, theta, 3).expr()  # cos(theta) -> 1 - theta^2/2
    return dataclasses.replace(
        system,
        name="rimless_wheel_2d_linear",
        rhs=rhs,
        energy=energy_lin,
        eom=None,
        notes=(*system.notes, "linearized stance flow (McGeer; Coleman Sec. 2.12)"),
    )


# ---------------------------------------------------------------------------------------------
# Closed forms


class ClosedForms:
    """Closed forms of chapter 2, derived from the model's energy integral and impact map.

    Every attribute is a sympy expression in ``n``, ``alpha``, ``2J`` (and ``z`` where noted);
    :meth:`evaluate` turns one into an mpmath number at given parameters.
    """

    def __init__(self, system: HybridSystem):
        th0, th1 = alpha - sp.pi / n, alpha + sp.pi / n  # post-collision, pre-collision angles downhill
        self.theta_post, self.theta_pre = th0, th1
        # lambda^2: theta'' = lambda^2 sin(theta) (eq. 2.2), read off the derived flow.
        self.lambda2 = sp.simplify(system.rhs[1] / sp.sin(theta))
        down, _ = impacts()
        self.mu = sp.simplify(down.matrix[0, 0])  # eq. 2.8
        self.mu_eff = sp.Max(self.mu, 0)
        mu2 = self.mu_eff**2
        # Energy first integral (2.11): speed^2 at angle th having started at th_start with speed^2 w2.
        e = system.energy
        w2 = sp.Symbol("w2")
        th_start, th_end = sp.symbols("theta_s theta_e")
        v2 = sp.Symbol("v2")
        e_start = e.subs({theta: th_start, omega: sp.sqrt(w2)})
        e_end = e.subs({theta: th_end, omega: sp.sqrt(v2)})
        speed2 = sp.solve(sp.Eq(e_start, e_end), v2)[0]
        self.speed2 = sp.Lambda((th_start, w2, th_end), sp.simplify(speed2))
        # Kinetic energy as a function of speed^2 (for the energy balance, Sec. 2.10).
        self.kinetic = sp.Lambda(w2, sp.simplify((e - e.subs(omega, 0)).subs(omega, sp.sqrt(w2))))
        self.potential = sp.Lambda(th_start, e.subs({omega: 0, theta: th_start}))

        # Pass thresholds: the wheel crosses the stance interval iff speed^2 stays positive, i.e. its
        # energy exceeds the pseudo-potential maximum over I (theta = 0 if 0 in I, else theta0).
        def threshold(start, barrier):
            return sp.simplify(sp.solve(sp.Eq(self.speed2(start, w2, barrier), 0), w2)[0])

        self.dn_z = threshold(th0, 0)  # eq. 2.21: reaches the vertical in infinite time
        self.up_z = -threshold(th1, 0)
        self.dn_theta_dot, self.up_theta_dot = sp.sqrt(self.dn_z), -sp.sqrt(-self.up_z)  # eqs 2.17-2.18
        shallow = alpha <= sp.pi / n  # 0 in I: the barrier is the vertical; else it is theta0 itself
        # Gain of speed^2 over one step (c = 4 lambda^2 sin(alpha) sin(pi/n)); on steep slopes the
        # uphill pass threshold -threshold(th1, th0) is exactly -c.
        self.c = sp.simplify(sp.expand_trig(sp.simplify(self.speed2(th0, w2, th1) - w2)))
        if sp.simplify(threshold(th1, th0) - self.c) != 0:
            raise RuntimeError("derivation inconsistency: steep uphill threshold is not -c")
        self.branch_pass = mu2 * (z + self.c)  # eq. 2.25 (1)
        self.branch_rock = -mu2 * z  # eq. 2.25 (2)
        # Shallow slopes (0 in I): pass iff beyond the separatrices. Steep slopes: every downhill
        # start passes; an uphill start passes iff z < -c (else it turns back: FLAG-1).
        undefined = (sp.nan, True)  # z = dn z, up z: vertical in infinite time; z = -c steep: grazing
        self.return_map_shallow = sp.Piecewise(
            (self.branch_pass, z > self.dn_z),
            (self.branch_rock, (z > self.up_z) & (z < self.dn_z)),
            (self.branch_pass, z < self.up_z),
            undefined,
        )
        self.return_map_steep = sp.Piecewise(
            (self.branch_pass, z >= 0), (self.branch_rock, z > -self.c), (self.branch_pass, z < -self.c), undefined
        )
        self.return_map = sp.Piecewise((self.return_map_shallow, shallow), (self.return_map_steep, True))
        # Fixed points (2.26) and multipliers (2.27).
        self.z_lc = sp.simplify(sp.solve(sp.Eq(z, self.branch_pass.subs(self.mu_eff, self.mu)), z)[0])
        self.z_stop = sp.S.Zero
        self.multiplier_lc = sp.diff(self.branch_pass, z).subs(self.mu_eff, self.mu)
        self.multiplier_stop = sp.diff(self.branch_rock, z).subs(self.mu_eff, self.mu)
        self.theta_dot_lc = sp.sqrt(self.z_lc)
        # Critical slope (2.28)-(2.29): the limit cycle exists iff lc z* > dn z  <=>  g < 0.
        self.g = sp.simplify(-(self.z_lc - self.dn_z) / (2 * self.lambda2))
        self.g_seed = (
            1
            - sp.cos(sp.pi / n) * sp.cos(alpha)
            - (1 + self.mu**2) / (1 - self.mu**2) * sp.sin(sp.pi / n) * sp.sin(alpha)
        )
        # Special sequences (App. C): backward orbits under the pass branch, z -> z/mu^2 - c.
        k, mm = sp.symbols("k m", integer=True, nonnegative=True)
        self.m = mm
        s_m = sp.summation(self.mu ** (-2 * k), (k, 0, mm - 1))
        self.S_m = sp.simplify(s_m)
        self.dn_z_m = self.dn_z / self.mu ** (2 * mm) - self.c * self.S_m  # C.8
        self.up_z_m = self.up_z / self.mu ** (2 * mm) - self.c * self.S_m  # C.10
        self.up_zbar = -self.dn_z / self.mu**2  # C.12: turns back and emerges exactly at dn z
        self.up_zbar_m = self.up_zbar / self.mu ** (2 * mm) - self.c * self.S_m
        # Energy per step (2.49)-(2.52), in units of m g l.
        self.dKE = sp.simplify(self.kinetic(sp.Abs(z) / self.mu**2) - self.kinetic(sp.Abs(z)))
        self.dPE = sp.simplify(sp.expand_trig(self.potential(th0) - self.potential(th1)))
        # Seed (2.59) and corrected asymptotics of xi at large n (Sec. 2.10; docs/seed_errors.md).
        self.xi_star = sp.sin(alpha)  # eq. 2.60
        # Linear (McGeer) analysis, Sec. 2.12: theta'' = lambda^2 theta, from the linearized energy.
        e_lin = linearized().energy
        v2_lin = sp.solve(
            sp.Eq(e_lin.subs({theta: th0, omega: sp.sqrt(w2)}), e_lin.subs({theta: th1, omega: sp.sqrt(v2)})), v2
        )[0]
        w = sp.Symbol("w", positive=True)
        self.linear_map = sp.Lambda(w, self.mu * sp.sqrt(sp.expand(v2_lin.subs(w2, w**2))))  # eq. 2.75
        self.linear_z_lc = sp.simplify(sp.solve(sp.Eq(w2, self.mu**2 * v2_lin), w2)[0])  # eq. 2.76 squared
        self.linear_theta_dot_lc = sp.sqrt(self.linear_z_lc)
        # Period (eq. 2.72): theta = A e^{lambda tau} + B e^{-lambda tau} from (th0, w); E = e^{lambda dtau}
        # is the root of A E^2 - th1 E + B = 0 that is > 1 (positive time).
        lam = sp.sqrt(self.lambda2)
        big_e = sp.Symbol("E", positive=True)
        roots = sp.solve(sp.Eq((th0 + w / lam) / 2 * big_e + (th0 - w / lam) / 2 / big_e, th1), big_e)
        sample = {n: 6, alpha: sp.Rational(1, 5), J2: sp.Rational(1, 2), w: sp.Rational(1, 2)}
        self.linear_exp_period = sp.Lambda(w, next(r for r in roots if r.subs(sample).evalf() > 1))
        self.linear_period = sp.Lambda(w, sp.log(self.linear_exp_period(w)) / lam)
        # Critical slope (eq. 2.80): the cycle just reaches the vertical, w* = lambda (pi/n - alpha);
        # of the two roots the larger is spurious.
        crit = sp.solve(sp.Eq(self.linear_z_lc, self.lambda2 * (sp.pi / n - alpha) ** 2), alpha)
        self.linear_alpha_c = sp.simplify(min(crit, key=lambda r: float(r.subs(sample))))
        self.linear_alpha_c_seed = (sp.pi / n) * (1 - self.mu) / (1 + self.mu)  # eq. 2.80 as printed

    def in_seed_variables(self, expr: sp.Expr) -> sp.Expr:
        """``expr`` written with lambda^2 and mu instead of 2J and cos(2 pi/n) (the seed's notation)."""
        lam2, mu = sp.Symbol("lambda^2", positive=True), sp.Symbol("mu")
        out = sp.sympify(expr).subs(J2, 1 / lam2 - 1)
        out = out.subs(sp.cos(2 * sp.pi / n), 1 + (mu - 1) / lam2)
        return out.applyfunc(sp.simplify) if isinstance(out, sp.MatrixBase) else sp.simplify(sp.factor(out))

    def summary(self) -> dict[str, sp.Expr]:
        """The closed forms ``pdtk derive`` prints (in lambda^2, mu), in the seed's order."""
        return {k: self.in_seed_variables(v) for k, v in self._summary().items()}

    def _summary(self) -> dict[str, sp.Expr]:
        return {
            "lambda^2 (eq. 2.3)": self.lambda2,
            "mu (eq. 2.8)": self.mu,
            "dn z (eq. 2.21)": self.dn_z,
            "up z (eq. 2.21)": self.up_z,
            "c = step gain of z": self.c,
            "P(z), alpha <= pi/n (eq. 2.25)": self.return_map_shallow,
            "P(z), alpha > pi/n (eq. 2.25 corrected: uphill starts with -c < z < 0 turn back)": self.return_map_steep,
            "lc z* (eq. 2.26)": self.z_lc,
            "DP(lc z*) (eq. 2.27)": self.multiplier_lc,
            "DP(stp z*) (eq. 2.27)": self.multiplier_stop,
            "g(alpha) < 0 <=> limit cycle (eq. 2.29)": self.g,
            "dn z_m (eq. C.8)": self.dn_z_m,
            "up z_m (eq. C.10)": self.up_z_m,
            "up zbar (App. C)": self.up_zbar,
            "up zbar_m (eq. C.12)": self.up_zbar_m,
            "KE lost per collision (eq. 2.49)": self.dKE,
            "PE released per step (eq. 2.50)": self.dPE,
            "alpha_c, linear analysis (eq. 2.80)": self.linear_alpha_c,
        }

    # -- numeric evaluation -----------------------------------------------------------------
    @staticmethod
    def subs(params) -> dict:
        """Symbol -> value for validated parameters (a plain mapping is validated here first)."""
        if not isinstance(params, Params):
            params = PARAMS.resolve(params)
        return {
            n: sp.Integer(int(params["n"])),
            alpha: sp.Float(params["slope"], 40),
            J2: sp.Float(params["inertia"], 40),
        }

    def evaluate(self, expr: sp.Expr, params, digits: int = 30, **extra) -> mpmath.mpf:
        """Evaluate ``expr`` at ``params`` and extra symbols given by name (``z=...``, ``m=...``)."""
        values = self.subs(params)
        by_name = {str(sym): sym for sym in sp.sympify(expr).free_symbols}
        for k, v in extra.items():
            if k in by_name:
                values[by_name[k]] = sp.Float(v, 40) if isinstance(v, float) else sp.sympify(v)
        with mpmath.workdps(digits + 10):
            val = sp.N(sp.sympify(expr).subs(values), digits + 5)
            if val.has(sp.nan) or val is sp.nan or not val.is_number:
                raise UndefinedError(
                    f"the expression has no value at {dict(params)} {extra or ''}: a return map "
                    "is undefined on a separatrix (dn z, up z) or at a grazing start (z = -c)"
                )
            return mpmath.mpf(str(val)) if val.is_real else mpmath.mpc(str(sp.re(val)), str(sp.im(val)))

    def alpha_c(self, params, digits: int = 30) -> mpmath.mpf:
        """Critical slope: the root of g(alpha) = 0 bracketed in (0, pi/n] (eq. 2.30)."""
        nv = int(params["n"])
        with mpmath.workdps(digits + 10):
            mu = self.evaluate(self.mu, params, digits)
            if mu <= 0:  # no limit cycle below pi/n: the wheel stops at every collision (Sec. 2.6.3)
                return +mpmath.pi / nv
            g = sp.lambdify(alpha, self.g_seed.subs({n: nv, J2: sp.Float(params["inertia"], 40)}), "mpmath")
            hi = mpmath.pi / nv
            if abs(g(hi)) < mpmath.mpf(10) ** (-(digits + 5)):
                return hi  # mu = 0: alpha_c = pi/n exactly
            root = mpmath.findroot(g, (mpmath.mpf(0), hi), solver="anderson")
            return +root

    def period(self, params, z_value, digits: int = 20) -> mpmath.mpf:
        """Time between collisions starting downhill with measure z >= 0 and passing (eq. 2.61)."""
        with mpmath.workdps(digits + 10):
            a = self.evaluate(self.theta_post, params, digits)
            b = self.evaluate(self.theta_pre, params, digits)
            lam2 = self.evaluate(self.lambda2, params, digits)
            zz = mpmath.mpf(z_value)

            def f(t):
                return 1 / mpmath.sqrt(zz + 2 * lam2 * (mpmath.cos(a) - mpmath.cos(t)))

            pts = [a, b] if not (a < 0 < b) else [a, mpmath.mpf(0), b]
            return mpmath.quad(f, pts)

    def limit_cycle(self, params, digits: int = 20) -> dict:
        """Fixed point, period, average speed and average acceleration of the limit cycle."""
        with mpmath.workdps(digits + 10):
            zs = self.evaluate(self.z_lc, params, digits)
            mu = self.evaluate(self.mu, params, digits)
            dtau = self.period(params, zs, digits)
            nv = int(params["n"])
            th_dot = mpmath.sqrt(zs)
            lam2 = self.evaluate(self.lambda2, params, digits)
            a = self.evaluate(self.theta_post, params, digits)
            b = self.evaluate(self.theta_pre, params, digits)
            pre = th_dot / mu
            if a < 0 < b:  # theta' dips to its minimum at the vertical
                vmin = mpmath.sqrt(zs + 2 * lam2 * (mpmath.cos(a) - 1))
                variation = (th_dot - vmin) + (pre - vmin)
            else:
                variation = pre - th_dot
            return {
                "z": zs,
                "theta_dot": th_dot,
                "period": dtau,
                "v_avg": 2 * mpmath.pi / nv / dtau,  # eq. 2.63
                "vdot_avg": (1 - mu) / mu * th_dot / dtau,  # eq. 2.64 (net change, as printed)
                "mean_abs_accel": variation / dtau,  # (1/dtau) * integral |theta''| dtau
            }

    def basin(self, params, z_value) -> str:
        """Which fixed point z goes to, from the closed-form intervals (Tables 2.2, 2.3)."""
        ev = functools.partial(self.evaluate, params=params)
        a = float(params["slope"])
        nv = int(params["n"])
        mu = float(ev(self.mu))
        if mu <= 0:
            return "stop" if a < math.pi / nv else "limit_cycle"
        if a >= math.pi / nv:
            return "limit_cycle"
        alpha_c = float(self.alpha_c(params, 15))
        dn, up = float(ev(self.dn_z)), float(ev(self.up_z))
        if a < alpha_c:
            return "stop"
        if z_value > dn:
            return "limit_cycle"
        zbar = float(ev(self.up_zbar))
        if up < z_value < zbar:
            return "limit_cycle"
        if zbar < z_value < dn:
            return "stop"
        # Below up z: alternating bands up z_m < z < up zbar_m (lc) and up zbar_{m+1} < z < up z_m (stop).
        mm = 1
        upper = up
        while mm < 200:
            zbar_m = float(ev(self.up_zbar_m, m=mm))
            zm = float(ev(self.up_z_m, m=mm))
            if zbar_m < z_value < upper:
                return "stop"
            if zm < z_value < zbar_m:
                return "limit_cycle"
            upper = zm
            mm += 1
        raise ValueError("z below the resolved bands")


@functools.cache
def closed_forms() -> ClosedForms:
    return ClosedForms(MODEL.derive())


def guesses(params) -> list[Guess]:
    """The fixed points the closed forms predict at ``params`` (eqs 2.26-2.30), as Newton starts."""
    cf = closed_forms()
    nv, a = int(params["n"]), float(params["slope"])
    mu = float(cf.evaluate(cf.mu, params))
    out = []
    lc_exists = a > math.pi / nv or (mu > 0 and a > float(cf.alpha_c(params, 20)))
    if lc_exists:
        zs = float(cf.evaluate(cf.z_lc.subs(cf.mu, cf.mu_eff), params)) if mu > 0 else 0.0
        lc = cf.limit_cycle(params) if mu > 0 else None
        out.append(
            Guess(
                "limit_cycle",
                (zs,),
                "steady rolling (eq. 2.26)",
                {"z": zs, "multipliers": [max(mu, 0.0) ** 2], **({"period": float(lc["period"])} if lc else {})},
                jacobian="variational" if zs > 0 else "fd",
            )
        )
    if a < math.pi / nv:
        out.append(
            Guess(
                "stop",
                (0.0,),
                "at rest on two spokes (eq. 2.26)",
                {"z": 0.0, "multipliers": [-(max(mu, 0.0) ** 2)]},
                has_period=False,
                jacobian="fd",
            )
        )
    return out


MODEL = Model(
    name="rimless_wheel_2d",
    title="2D rimless spoked wheel on a slope",
    source="Coleman 1998, ch. 2 and App. C",
    params=PARAMS,
    build=_build,
    closed_forms=closed_forms,
    guesses=guesses,
    doc=__doc__ or "",
)
