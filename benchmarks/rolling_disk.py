"""Benchmarks of issue 3 (rolling disk, disk with oblique masses), ratios measured in one run.

* deriving both models (equations, linearization, criteria; fresh process): target < 20 s;
* Fig. 3.4's case (tau 0 -> 5, rtol 1e-10) with the generated C simulator vs scipy ``solve_ivp``
  driving PyDy's fastest generated right-hand side (cython, else lambdify) for the same disk
  (best of RK45 and DOP853): target >= 50x;
* the numpy module's right-hand side on a batch of 1e5 states vs PyDy's per-call function:
  target >= 20x per state.

The PyDy peers need the ``bench`` extra (``pip install 'pdtk[bench]'``); without PyDy they report
``skipped`` with that reason.
"""

from __future__ import annotations

import functools
import math
import time

import numpy as np

RTOL, ATOL = 1e-10, 1e-12
SPEED, BANK = math.sqrt(100 / 3), 1e-3
NO_PYDY = "skipped: PyDy is not installed (pip install 'pdtk[bench]')"


def derive_both(quick: bool = False) -> dict:
    code = (
        "import time; t = time.perf_counter()\n"
        "from pdtk.derivations import rolling_disk, oblique_disk\n"
        "for m in (rolling_disk, oblique_disk):\n"
        "    m.MODEL.derive(); c = m.closed_forms(); c.critical_speed2; c.hurwitz\n"
        "print(time.perf_counter() - t)\n"
    )
    from pdtk.benchmarks import fresh_process_seconds

    inner, total = fresh_process_seconds(code)
    return {
        "summary": f"derive both models + closed forms: {inner:.1f} s ({total:.1f} s with interpreter start)",
        "target": "< 20 s",
        "target_met": bool(total < 20),
        "seconds": total,
    }


@functools.cache
def _pydy(generator: str):
    """PyDy's ODE function for the same disk (10 states: q and all five speeds), and the compile time."""
    from pydy.codegen.ode_function_generators import generate_ode_function

    from pdtk.derivations import nonholonomic as nh
    from pdtk.derivations import rolling_disk as rd

    km, q_t, u_t = nh.kanes_method(rd.MECHANICS)
    constants = [rd.m, rd.r, rd.g, rd.Ia, rd.Id]
    t0 = time.perf_counter()
    f = generate_ode_function(
        km.forcing_full, q_t, u_t, constants, mass_matrix=km.mass_matrix_full, generator=generator
    )
    return f, np.array([1.0, 1.0, 1.0, 0.5, 0.25]), time.perf_counter() - t0


def _pydy_best():
    """The fastest available PyDy backend: cython if it builds, else lambdify."""
    try:
        import pydy  # noqa: F401
    except ImportError:
        return None
    for gen in ("cython", "lambdify"):
        try:
            f, consts, build = _pydy(gen)
            f(np.zeros(10), 0.0, consts)
            return gen, f, consts, build
        except Exception:  # noqa: BLE001 - cython needs a compiler; fall back, and say so
            continue
    return None


def _pydy_initial() -> np.ndarray:
    # q = (phi, psi, theta, x, y), u = (phi', psi', theta', x', y'): rolling gives x' = theta' cos(phi)
    return np.array([0, BANK, 0, 0, 0, 0, 0, SPEED, SPEED, 0.0])


def c_fig_3_4_vs_pydy(quick: bool = False) -> dict:
    from scipy.integrate import solve_ivp

    from pdtk.codegen import compile as compile_model
    from pdtk.studies import rolling_disk as st

    best = _pydy_best()
    if best is None:
        return {"summary": NO_PYDY, "target": ">= 50x", "target_met": False, "skipped": NO_PYDY}
    gen, f, consts, build = best
    lib = compile_model("rolling_disk", "c")
    p = st.pvec("rolling_disk")
    x0 = st.upright(SPEED, BANK)
    reps = 50 if quick else 400
    t0 = time.perf_counter()
    for _ in range(reps):
        xc, tc, _, status = lib.flow(x0, p, t_max=5.0, rtol=RTOL, atol=ATOL)
    c_time = (time.perf_counter() - t0) / reps
    timings, finals = {}, {}
    for method in ("RK45", "DOP853"):
        n = 3 if quick else 10
        t0 = time.perf_counter()
        for _ in range(n):
            sol = solve_ivp(lambda t, y: f(y, t, consts), (0.0, 5.0), _pydy_initial(), method, rtol=RTOL, atol=ATOL)
        timings[method] = (time.perf_counter() - t0) / n
        finals[method] = sol.y[:, -1]
    method = min(timings, key=timings.get)
    peer = timings[method]
    ref = st.simulate_scipy("rolling_disk", p, x0, np.array([0.0, 5.0]), rtol=1e-13, atol=1e-15)[-1]
    err_c = float(np.max(np.abs(xc[:6] - ref[:6])))
    err_p = float(np.max(np.abs(finals[method][[0, 1, 2, 5, 6, 7]] - ref[:6])))
    ratio = peer / c_time
    return {
        "summary": (
            f"Fig. 3.4 (tau 0-5, rtol 1e-10): C {c_time * 1e3:.3f} ms, solve_ivp {method} + PyDy {gen} "
            f"{peer * 1e3:.1f} ms: {ratio:.0f}x (PyDy build {build:.1f} s; max state error vs DOP853 rtol 1e-13: "
            f"C {err_c:.1e}, PyDy {err_p:.1e})"
        ),
        "target": ">= 50x",
        "target_met": bool(ratio >= 50 and status == 2 and tc == 5.0),
        "c_seconds": c_time,
        "pydy_seconds": peer,
        "pydy_generator": gen,
        "pydy_method": method,
        "ratio": ratio,
    }


def numpy_batch_vs_pydy(quick: bool = False) -> dict:
    from pdtk.generated.rolling_disk import rolling_disk_np as gen

    best = _pydy_best()
    if best is None:
        return {"summary": NO_PYDY, "target": ">= 20x", "target_met": False, "skipped": NO_PYDY}
    name, f, consts, _ = best
    rng = np.random.default_rng(11)
    n = 100_000
    xs = rng.uniform(-1.0, 1.0, (n, 8))
    p = gen.params_array()
    t0 = time.perf_counter()
    batch = gen.rhs(xs, p)
    t_batch = (time.perf_counter() - t0) / n
    loop = 2000 if not quick else 500
    states = np.zeros((loop, 10))
    states[:, [0, 1, 2, 3, 4]] = xs[:loop][:, [0, 1, 2, 6, 7]]
    states[:, [5, 6, 7]] = xs[:loop, 3:6]
    states[:, 8] = np.cos(states[:, 0]) * states[:, 7]
    states[:, 9] = np.sin(states[:, 0]) * states[:, 7]
    t0 = time.perf_counter()
    peer = [f(s, 0.0, consts) for s in states]
    t_peer = (time.perf_counter() - t0) / loop
    agree = float(np.max(np.abs(np.array(peer)[:, 5:8] - batch[:loop, 3:6])))
    ratio = t_peer / t_batch
    return {
        "summary": (
            f"rhs on 1e5 states: numpy {t_batch * 1e9:.0f} ns/state, PyDy {name} per call {t_peer * 1e6:.1f} us: "
            f"{ratio:.0f}x (max |numpy - PyDy| accelerations {agree:.1e})"
        ),
        "target": ">= 20x",
        "target_met": bool(ratio >= 20 and agree < 1e-10),
        "numpy_seconds_per_state": t_batch,
        "pydy_seconds_per_call": t_peer,
        "ratio": ratio,
    }
