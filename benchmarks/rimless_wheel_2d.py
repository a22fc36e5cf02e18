"""Benchmarks of the foundation issue, on the 2D rimless wheel.

* generated C return map, called in a loop from C, vs scipy ``solve_ivp`` + sympy ``lambdify``
  computing the same map at the same tolerance (rtol 1e-10): target >= 100x;
* the numpy module on a batch of 1e6 initial conditions vs a Python loop over the same generated
  code one state at a time: target >= 20x per state;
* the 1e6-point basin grid of Fig. 2.17 on 2 cores: target < 60 s;
* ``pdtk regenerate`` for this model (fresh process, imports included): target < 10 s.
"""

from __future__ import annotations

import math
import subprocess
import time

import numpy as np

PI = math.pi
RTOL, ATOL = 1e-10, 1e-12


def _initial_conditions(count: int, seed: int = 7) -> np.ndarray:
    """Post-collision measures z spread over rolling, rocking and uphill starts (alpha = pi/15)."""
    rng = np.random.default_rng(seed)
    return rng.uniform(-2.5, 2.5, count)


DRIVER = r"""
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "rimless_wheel_2d.h"
int main(int argc, char **argv)
{
    long count, reps, i, r, failures = 0;
    double *z, sum = 0.0, out;
    struct rimless_wheel_2d_params p;
    struct rimless_wheel_2d_options opt;
    clock_t t0;
    FILE *f;
    if (argc != 4) return 2;
    count = atol(argv[1]);
    reps = atol(argv[2]);
    z = malloc(sizeof(double) * (size_t)count);
    f = fopen(argv[3], "r");
    if (!z || !f) return 2;
    for (i = 0; i < count; ++i)
        if (fscanf(f, "%lf", &z[i]) != 1) return 2;
    fclose(f);
    rimless_wheel_2d_default_params(&p);
    rimless_wheel_2d_default_options(&opt);
    opt.rtol = 1e-10; opt.atol = 1e-12;
    t0 = clock();
    for (r = 0; r < reps; ++r)
        for (i = 0; i < count; ++i) {
            if (rimless_wheel_2d_section_map(&p, &opt, &z[i], &out, 0) != 0) ++failures;
            sum += out;
        }
    printf("%.9f %.17g %ld\n", (double)(clock() - t0) / CLOCKS_PER_SEC / (double)(reps * count), sum / reps, failures);
    free(z);
    return 0;
}
"""


def _scipy_lambdify_map():
    """The competitor: the same model's expressions through sympy.lambdify, integrated by scipy."""
    import sympy as sp
    from scipy.integrate import solve_ivp

    from pdtk.derivations import rimless_wheel_2d as rw

    system = rw.MODEL.derive()
    prm = rw.PARAMS.defaults()
    values = rw.ClosedForms.subs(prm)
    args = list(system.state)
    rhs = sp.lambdify(args, list(system.rhs.subs(values)), "math")
    guards = [sp.lambdify(args, g.expr.subs(values), "math") for g in system.guards]
    resets = [sp.lambdify(args, list(g.reset.subs(values)), "math") for g in system.guards]
    to_x = sp.lambdify([rw.z], list(system.section.from_section.subs(values)), "numpy")
    events = []
    for k, g in enumerate(system.guards):

        def ev(t, y, k=k):
            return guards[k](*y)

        ev.terminal, ev.direction = True, g.direction
        events.append(ev)

    def section_map(z: float) -> float:
        with np.errstate(invalid="ignore"):  # numpy.select evaluates the unused sqrt branch too
            x0 = [float(v) for v in to_x(z)]
        sol = solve_ivp(lambda t, y: rhs(*y), (0.0, 1000.0), x0, method="RK45", rtol=RTOL, atol=ATOL, events=events)
        k = next(i for i, te in enumerate(sol.t_events) if len(te))
        theta, omega = resets[k](*sol.y_events[k][0])
        return omega * abs(omega)

    return section_map


def c_return_map_vs_scipy(quick: bool = False) -> dict:
    import tempfile
    from pathlib import Path

    from pdtk.codegen import c99
    from pdtk.codegen.cbuild import STRICT_FLAGS, build
    from pdtk.derivations import rimless_wheel_2d as rw

    system = rw.MODEL.derive()
    header, source = c99.render(system)
    exe = build(
        "rimless_wheel_2d",
        header,
        source,
        shared=False,
        extra_sources={"bench.c": DRIVER},
        flags=[*STRICT_FLAGS, "-O2"],
    )
    zs = _initial_conditions(200 if quick else 2000)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "z.txt"
        path.write_text("\n".join(repr(float(v)) for v in zs))
        out = subprocess.run(
            [str(exe), str(zs.size), "20" if not quick else "5", str(path)], capture_output=True, text=True, check=True
        ).stdout.split()
    c_per_map, c_sum, failures = float(out[0]), float(out[1]), int(out[2])
    competitor = _scipy_lambdify_map()
    sub = zs[: 100 if quick else 300]
    t0 = time.perf_counter()
    scipy_vals = [competitor(float(z)) for z in sub]
    scipy_per_map = (time.perf_counter() - t0) / sub.size
    # equal accuracy: both against the closed-form map
    cf = rw.closed_forms()
    import sympy as sp

    exact = sp.lambdify(rw.z, cf.return_map.subs(cf.subs(rw.PARAMS.defaults())), "numpy")
    with np.errstate(invalid="ignore"):
        ref = np.array([float(exact(z)) for z in sub])
    from pdtk.codegen import compile as compile_model

    clib = compile_model(rw.MODEL, "c")
    p = np.asarray(rw.PARAMS.defaults().vector)
    c_vals = np.array([clib.section_map(np.array([z]), p, rtol=RTOL, atol=ATOL)[0][0] for z in sub])
    ratio = scipy_per_map / c_per_map
    return {
        "summary": (
            f"C {c_per_map * 1e6:.2f} us/map, scipy+lambdify {scipy_per_map * 1e6:.0f} us/map: "
            f"{ratio:.0f}x; max error vs closed form: C {np.nanmax(np.abs(c_vals - ref)):.1e}, "
            f"scipy {np.nanmax(np.abs(np.array(scipy_vals) - ref)):.1e} (rtol 1e-10)"
        ),
        "target": ">= 100x",
        "target_met": bool(ratio >= 100 and failures == 0),
        "c_seconds_per_map": c_per_map,
        "scipy_seconds_per_map": scipy_per_map,
        "ratio": ratio,
        "c_failures": failures,
        "c_checksum": c_sum,
    }


def numpy_batch_vs_python_loop(quick: bool = False) -> dict:
    from pdtk.generated.rimless_wheel_2d import rimless_wheel_2d_np as gen

    n_batch = 100_000 if quick else 1_000_000
    zs = _initial_conditions(n_batch)[:, None]
    p = gen.params_array()
    t0 = time.perf_counter()
    batch, _, _, status = gen.section_map(zs, p, rtol=RTOL, atol=ATOL)
    t_batch = (time.perf_counter() - t0) / n_batch
    loop_n = 300 if quick else 2000
    t0 = time.perf_counter()
    loop = [gen.section_map(zs[i], p, rtol=RTOL, atol=ATOL)[0][0] for i in range(loop_n)]
    t_loop = (time.perf_counter() - t0) / loop_n
    agree = float(np.max(np.abs(np.array(loop) - batch[:loop_n, 0])))
    ratio = t_loop / t_batch
    return {
        "summary": (
            f"batch of {n_batch:.0e}: {t_batch * 1e6:.2f} us/state, Python loop: {t_loop * 1e6:.0f} us/state"
            f": {ratio:.0f}x (max |batch - loop| = {agree:.1e}, {int(np.sum(status != 0))} failures)"
        ),
        "target": ">= 20x",
        "target_met": bool(ratio >= 20 and agree < 1e-12),
        "batch_seconds_per_state": t_batch,
        "loop_seconds_per_state": t_loop,
        "ratio": ratio,
    }


def basin_grid_1e6(quick: bool = False) -> dict:
    from pdtk.studies import rimless_wheel_2d as st

    side = 200 if quick else 1000
    alphas = np.linspace(0.0, 0.75, side)
    zs = np.linspace(-4.0, 2.0, side)
    t0 = time.perf_counter()
    codes = st.basin_grid(6, 0.5, alphas, zs, workers=2, chunks=32)
    seconds = time.perf_counter() - t0
    undecided = int(np.sum(codes < 0))
    return {
        "summary": (
            f"{side * side:.0e}-point basin grid (Fig. 2.17) on 2 workers: {seconds:.1f} s; "
            f"{int(np.sum(codes == 0))} stop, {int(np.sum(codes == 1))} limit cycle, {undecided} undecided"
        ),
        "target": "< 60 s on 2 cores" + (" (quick: 4e4 points)" if quick else ""),
        "target_met": bool(seconds < 60 and undecided == 0),
        "seconds": seconds,
        "points": side * side,
    }


def regenerate_time(quick: bool = False) -> dict:
    code = (
        "import time; t = time.perf_counter(); from pdtk.codegen import render_files; "
        "render_files('rimless_wheel_2d'); print(time.perf_counter() - t)"
    )
    from pdtk.benchmarks import fresh_process_seconds

    inner, total = fresh_process_seconds(code)
    return {
        "summary": f"derive + render C and numpy: {inner:.2f} s ({total:.2f} s with interpreter start)",
        "target": "< 10 s",
        "target_met": bool(total < 10),
        "seconds": total,
    }
