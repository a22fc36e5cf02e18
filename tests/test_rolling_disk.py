"""Rolling disk and disk with oblique masses: derivation against an independent Newton-Euler route,
App. D, closed forms, bad input, generated code (standalone C with sanitizers, numpy without sympy)."""

import hashlib
import math
import os
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp
from sympy.physics import mechanics as me

from pdtk.codegen import render_files
from pdtk.codegen.cbuild import SANITIZE_FLAGS, STRICT_FLAGS
from pdtk.codegen.regenerate import generated_root, regenerate
from pdtk.derivations import nonholonomic as nh
from pdtk.derivations import oblique_disk as od
from pdtk.derivations import rolling_disk as rd
from pdtk.derivations import stability
from pdtk.errors import ParameterError
from pdtk.studies import rolling_disk as st

DISK = rd.MODEL.derive()
OBLIQUE = od.MODEL.derive()
RNG = np.random.default_rng(17)


def _at(expr, values):
    return complex(sp.N(sp.sympify(expr).subs(values), 30))


def _random_states(n):
    names = (rd.psi, rd.phi_dot, rd.psi_dot, rd.theta_dot)
    return [{s: sp.Rational(int(v * 1000), 1000) for s, v in zip(names, RNG.uniform(-1.2, 1.2, 4))} for _ in range(n)]


def newton_euler_accelerations():
    """Independent route (the seed's): angular momentum about the contact point, the contact force
    eliminated by Newton's law, v_G = omega x r_{G/D} written directly (no Kane, no constraints)."""
    t = me.dynamicsymbols._t
    ph, ps, th = me.dynamicsymbols("phi psi theta")
    n = me.ReferenceFrame("N")
    _, b, w = nh.euler_312(n, ph, ps, th)
    omega = w.ang_vel_in(n)
    r_gd = b.z  # from D to G, r = 1
    v_g = omega.cross(r_gd)
    a_g = v_g.dt(n)
    ia, idm = rd.axial, rd.diametral
    h_g = me.inertia(w, idm, ia, idm).dot(omega)
    eq = h_g.dt(n) - (-r_gd).cross(a_g + n.z)  # dH_G/dt = r_{D/G} x (m a_G + m g k), m = g = 1
    acc = [q.diff(t, 2) for q in (ph, ps, th)]
    comps = [eq.dot(v) for v in (b.x, b.y, b.z)]
    sol = sp.solve(comps, acc, dict=True)[0]
    plain = {q.diff(t): s for q, s in zip((ph, ps, th), (rd.phi_dot, rd.psi_dot, rd.theta_dot))}
    plain.update({ph: rd.phi, ps: rd.psi, th: rd.theta})
    return [sol[a].subs(plain) for a in acc]


def test_kane_agrees_with_newton_euler_for_general_inertia():
    ours = dict(zip(DISK.state, DISK.rhs))
    theirs = newton_euler_accelerations()
    params = {rd.axial: sp.Rational(3, 10), rd.diametral: sp.Rational(7, 10)}
    for values in _random_states(6):
        values = {**values, **params, rd.phi: sp.Rational(1, 3), rd.theta: sp.Rational(-2, 7)}
        for v, other in zip((rd.phi_dot, rd.psi_dot, rd.theta_dot), theirs):
            assert abs(_at(ours[v], values) - _at(other, values)) < 1e-25


def test_rolling_constraint_moves_the_contact_along_the_heading():
    rhs = dict(zip(DISK.state, DISK.rhs))
    assert sp.simplify(rhs[rd.x] - rd.theta_dot * sp.cos(rd.phi)) == 0
    assert sp.simplify(rhs[rd.y] - rd.theta_dot * sp.sin(rd.phi)) == 0


@pytest.mark.parametrize("system", [DISK, OBLIQUE], ids=["disk", "oblique"])
def test_energy_is_a_first_integral(system):
    grad = sp.Matrix([system.energy]).jacobian(list(system.state))
    rate = (grad * system.rhs)[0]
    params = {p.symbol: sp.Rational(k + 2, 9) for k, p in enumerate(system.params)}
    for values in _random_states(5):
        assert abs(_at(rate, {**values, **params})) < 1e-25


def test_oblique_without_masses_is_the_thin_disk():
    disk = dict(zip(DISK.state, DISK.rhs))
    obl = dict(zip(OBLIQUE.state, OBLIQUE.rhs))
    j2 = sp.Rational(3, 5)
    for values in _random_states(4):
        a = {**values, rd.axial: j2, rd.diametral: j2 / 2}
        b = {**values, od.J2: j2, od.A: 0, od.B: 0, od.C: 0}
        for v in (rd.phi_dot, rd.psi_dot, rd.theta_dot):
            assert abs(_at(disk[v], a) - _at(obl[v], b)) < 1e-25


def test_euler_312_frames_and_angular_velocity():
    rot = rd.derived_rotations()
    c, s = sp.cos(rd.theta), sp.sin(rd.theta)
    assert rot["R2"] == sp.Matrix([[c, 0, -s], [0, 1, 0], [s, 0, c]])  # the corrected (D.2)
    assert rot["R3"] == rd.seed_rotations()["R3"] and rot["R1"] == rd.seed_rotations()["R1"]
    n = me.ReferenceFrame("N")
    _, _, w = nh.euler_312(n, *me.dynamicsymbols("phi psi theta"))
    t = me.dynamicsymbols._t
    ph, ps, th = me.dynamicsymbols("phi psi theta")
    omega = w.ang_vel_in(n).to_matrix(w)
    cp, sp_, ct, st_ = sp.cos(ps), sp.sin(ps), sp.cos(th), sp.sin(th)
    seed = sp.Matrix(  # (D.18)-(D.19)
        [
            ct * ps.diff(t) - st_ * cp * ph.diff(t),
            sp_ * ph.diff(t) + th.diff(t),
            ct * cp * ph.diff(t) + st_ * ps.diff(t),
        ]
    )
    assert (omega - seed).applyfunc(sp.simplify) == sp.zeros(3, 1)


def test_classical_criteria():
    cf = rd.closed_forms()
    crit = cf.critical_speed2
    assert crit.subs({rd.axial: sp.Rational(1, 2), rd.diametral: sp.Rational(1, 4)}) == sp.Rational(1, 3)
    assert crit.subs({rd.axial: 1, rd.diametral: sp.Rational(1, 2)}) == sp.Rational(1, 4)  # hoop
    uniform = cf.dimensional_critical_speed2.subs({rd.Ia: rd.m * rd.r**2 / 2, rd.Id: rd.m * rd.r**2 / 4})
    assert sp.simplify(uniform - rd.g / (3 * rd.r)) == 0  # Omega^2 > g/(3 r)
    wobble = cf.dimensional_omega2.subs({rd.Ia: rd.m * rd.r**2 / 2, rd.Id: rd.m * rd.r**2 / 4})
    assert sp.simplify(wobble - (12 * rd.speed**2 - 4 * rd.g / rd.r) / 5) == 0  # (4/5)(3 Omega^2 - g/r)
    assert cf.zero_roots == 2 and cf.damping == 0  # neutral wobble: no s^1 term
    assert sp.simplify(cf.thin(cf.critical_speed2) - cf.lam2 / 2) == 0  # (3.12)


def test_oblique_closed_forms_match_the_seed_where_it_is_right():
    cf = od.closed_forms()
    seed = cf.seed_pqrs()
    for name in ("Q", "R"):
        assert sp.simplify(cf.thin(getattr(cf, name)) - seed[name] / seed["P"]) == 0
    bank_only = {rd.heading_rate0: 0, rd.bank_rate0: 0}
    assert sp.simplify(cf.thin(cf.S).subs(bank_only) - (seed["S"] / seed["P"]).subs(bank_only)) == 0
    assert sp.simplify(cf.thin(cf.S) - seed["S"] / seed["P"]) != 0  # the phi'_0 term (seed_errors.md)
    crit = -cf.rho2 * (1 + cf.rho2 * (2 * od.B - 1)) / (2 * (cf.rho2 - 1))  # (3.23)
    assert sp.simplify(cf.thin(cf.critical_speed2) - crit) == 0
    m = cf.massless_disk  # (3.24) divided by B + AB - C^2
    d = od.B + od.A * od.B - od.C**2
    assert sp.simplify(m["Q"] - od.C * rd.speed / d) == 0 and sp.simplify(m["R"] + od.B / d) == 0
    # the corrected (3.14) differs from the printed one only in the phi'' coefficient's 2 s c -> cos 2psi
    diff = rd.trig_reduce(sp.expand(cf.seed_equations()[1] - cf.corrected_3_14()))
    assert diff != 0 and sp.simplify(diff.subs(rd.ACCEL[0], 0)) == 0


def test_stability_helpers():
    s, a, b, c = sp.symbols("s a b c", positive=True)
    assert stability.hurwitz_conditions(sp.Poly(s**3 + a * s**2 + b * s + c, s)) == [a, a * b - c, c * (a * b - c)]
    jordan = sp.Matrix([[0, 1], [0, 0]])
    with pytest.raises(ValueError, match="semisimple"):
        stability.zero_projector(jordan)
    proj = stability.zero_projector(sp.Matrix([[0, 0], [1, -1]]))
    assert proj * proj == proj


@pytest.mark.parametrize(
    "model, values, needle",
    [
        ("rolling_disk", {"axial": 0.8, "diametral": 0.3}, "triangle inequality axial <= 2*diametral"),
        ("rolling_disk", {"diametral": 0.0}, "parameter `diametral`"),
        ("rolling_disk", {"axial": 1.5}, "parameter `axial`"),
        ("oblique_disk", {"A": 0.5, "B": 0.5, "C": 0.6}, "positive semidefiniteness A*B >= C**2"),
        ("oblique_disk", {"B": -0.1}, "parameter `B`"),
    ],
)
def test_bad_parameters_name_the_condition(model, values, needle):
    from pdtk.models import get_model

    with pytest.raises(ParameterError, match=None) as info:
        get_model(model).params.resolve(values)
    assert needle in str(info.value)


def test_negative_speed_is_refused_by_the_closed_forms():
    with pytest.raises(ParameterError, match="parameter `speed`.*> 0"):
        rd.closed_forms().evaluate(rd.closed_forms().psi_star, {}, {"speed": -5.0})


def test_bad_parameters_from_the_cli(capsys):
    from pdtk.cli import main

    assert main(["limit-cycle", "oblique_disk", "--param", "C=2"]) == 2
    assert "positive semidefiniteness A*B >= C**2" in capsys.readouterr().err
    assert main(["limit-cycle", "rolling_disk"]) == 2  # a pure flow has no return map: a clear error
    assert "pure flow" in capsys.readouterr().err


def test_c_numpy_and_scipy_trajectories_agree():
    p = st.pvec("rolling_disk")
    x0 = st.upright(math.sqrt(100 / 3), 1e-3)
    t = np.linspace(0.0, 5.0, 11)
    xc = st.simulate("rolling_disk", p, x0, t)
    xn, reached, status = st.np_module("rolling_disk").trajectory(x0, p, t, rtol=1e-12, atol=1e-14)
    xs = st.simulate_scipy("rolling_disk", p, x0, t)
    assert status == 0 and reached == t.size
    assert np.max(np.abs(xc - xn)) < 1e-12
    assert np.max(np.abs(xc - xs)) < 1e-9


def test_trajectory_reports_bad_input():
    mod = st.np_module("rolling_disk")
    with pytest.raises(ValueError, match="non-decreasing"):
        mod.trajectory(np.zeros(8), mod.params_array(), [1.0, 0.5])
    _, reached, status = mod.trajectory(np.zeros(8), mod.params_array(axial=2.0), [1.0])
    assert status == mod.ERR_PARAMS and reached == 0


@pytest.mark.parametrize("model", ["rolling_disk", "oblique_disk"])
def test_committed_files_current_and_deterministic(model, tmp_path):
    assert regenerate([model], generated_root(), check=True)[0].changed == []
    code = (
        "import hashlib; from pdtk.codegen import render_files; "
        f"print(hashlib.sha256(''.join(render_files('{model}').values()).encode()).hexdigest())"
    )
    here = hashlib.sha256("".join(render_files(model).values()).encode()).hexdigest()
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        env={**os.environ, "PYTHONHASHSEED": "977"},
        cwd=tmp_path,
    )
    assert out.stdout.strip() == here


def test_numpy_module_needs_no_sympy(tmp_path):
    code = (
        "import sys; sys.modules['sympy'] = None; sys.modules['symengine'] = None\n"
        "from pdtk.generated.oblique_disk import oblique_disk_np as m\n"
        "xs, n, s = m.trajectory([0, 1e-3, 0, 0, 0, 10, 0, 0], m.params_array(), [0.0, 1.0]); print(s, n)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=tmp_path)
    assert out.stdout.split() == ["0", "2"]


DRIVER = r"""
#include <stdio.h>
#include "@M@.h"
int main(void)
{
    struct @M@_params p;
    struct @M@_options opt;
    double x0[@U@_NX] = {0, 1e-3, 0, 0, 0, 5.773502691896258, 0, 0}, times[3] = {0.0, 2.5, 5.0};
    double xs[3 * @U@_NX], out[@U@_NO];
    long reached;
    int status;
    @M@_default_params(&p);
    @M@_default_options(&opt);
    status = @M@_trajectory(&p, &opt, x0, 3, times, xs, &reached);
    @M@_outputs(&p, xs + 2 * @U@_NX, out);
    printf("%d %ld %.17g %.17g %.17g\n", status, reached, xs[2 * @U@_NX + 1], out[@U@_NO - 1], xs[2 * @U@_NX + 6]);
    p.@BAD@;
    printf("%d\n", @M@_trajectory(&p, &opt, x0, 3, times, xs, &reached));
    return 0;
}
"""


@pytest.mark.parametrize("model, bad", [("rolling_disk", "axial = 3.0"), ("oblique_disk", "C = 5.0")])
def test_codegen_output_compiles_standalone(model, bad, cc, tmp_path):
    from pdtk.cli import main

    assert main(["codegen", model, "--lang", "c", "--out", str(tmp_path)]) == 0
    (tmp_path / "main.c").write_text(DRIVER.replace("@M@", model).replace("@U@", model.upper()).replace("@BAD@", bad))
    exe = tmp_path / "run"
    cmd = [cc, *STRICT_FLAGS, *SANITIZE_FLAGS, "-O1", "-o", str(exe), "main.c", f"{model}.c", "-lm"]
    proc = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True)
    if proc.returncode != 0 and "sanitize" in proc.stderr:
        pytest.skip("sanitizer runtime unavailable")
    assert proc.returncode == 0, proc.stderr
    run = subprocess.run([str(exe)], capture_output=True, text=True, check=True)
    first, second = run.stdout.splitlines()
    status, reached, psi, energy, x = first.split()
    assert (status, reached) == ("0", "3")
    mod = st.np_module(model)
    x0 = st.upright(5.773502691896258, 1e-3)
    xs, _, _ = mod.trajectory(x0, mod.params_array(), [0.0, 2.5, 5.0])
    assert float(psi) == pytest.approx(xs[-1, 1], abs=1e-12)
    assert float(x) == pytest.approx(xs[-1, 6], abs=1e-9)
    assert float(energy) == pytest.approx(float(mod.energy(x0, mod.params_array())), abs=1e-10)
    assert second == "1"  # ERR_PARAMS


def test_trajectory_of_a_hybrid_model_ends_at_its_first_terminal_event():
    """The sampler added to every runtime: before the first collision it is the flow, then it stops."""
    from pdtk.codegen import compile as compile_model
    from pdtk.derivations import rimless_wheel_2d as rw

    p = np.asarray(rw.PARAMS.defaults().vector)
    x0 = np.array([-math.pi / 6 + math.pi / 15, 1.0])  # just after a collision, rolling downhill
    _, t_event, _, status = compile_model("rimless_wheel_2d", "numpy").flow(x0, p)
    assert status == 0
    times = np.array([0.0, 0.3, 0.6, 0.9, 1.2, 1.5]) * t_event
    expect = int(np.sum(times < t_event))
    for backend in ("numpy", "c"):
        xs, reached, status = compile_model("rimless_wheel_2d", backend).trajectory(x0, p, times)
        assert (status, reached) == (0, expect)
        assert np.all(np.isnan(xs[reached:])) and np.all(np.isfinite(xs[:reached]))


def test_steady_circles_linearize_to_the_kernel_of_the_linear_model():
    """The nonlinear steady circles theta'(psi, phi') tend, for small psi and phi', to the family of
    constant solutions of the linearization (the direction psi* : phi'* of the projector)."""
    cf = rd.closed_forms()
    eps, a, b = sp.symbols("epsilon a b", positive=True)
    small = sp.limit(cf.steady_theta_dot.subs({rd.psi: eps * a, rd.phi_dot: eps * b}), eps, 0)
    ratio = sp.simplify(cf.psi_star / cf.phi_dot_star)  # psi*/phi'* on ker A
    assert sp.simplify(small.subs(a, ratio * b) - rd.speed) == 0
