"""Generated code: deterministic, strict C99, sanitizer-clean, and the same map as scipy."""

import ctypes  # noqa: F401  (ctypes loading is exercised through CLibrary)
import hashlib
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from pdtk.codegen import c99, compile, numpy_backend, render_files
from pdtk.codegen.cbuild import SANITIZE_FLAGS, STRICT_FLAGS, build
from pdtk.codegen.regenerate import generated_root, regenerate
from pdtk.derivations import rimless_wheel_2d as rw
from pdtk.numerics import hybrid
from pdtk.numerics.system import NumericSystem

SYSTEM = rw.MODEL.derive()


def test_render_is_deterministic_within_a_process():
    assert render_files(rw.MODEL) == render_files(rw.MODEL)


def test_render_is_deterministic_across_hash_seeds(tmp_path):
    code = (
        "import hashlib; from pdtk.codegen import render_files; "
        "print(hashlib.sha256(''.join(render_files('rimless_wheel_2d').values()).encode()).hexdigest())"
    )
    digests = set()
    for seed in ("1", "4242"):
        out = subprocess.run(
            [sys.executable, "-c", code],
            capture_output=True,
            text=True,
            check=True,
            env={**os.environ, "PYTHONHASHSEED": seed},
            cwd=tmp_path,
        )
        digests.add(out.stdout.strip())
    here = hashlib.sha256("".join(render_files("rimless_wheel_2d").values()).encode()).hexdigest()
    assert digests == {here}


def test_committed_generated_files_are_current():
    reports = regenerate(["rimless_wheel_2d"], generated_root(), check=True)
    assert reports[0].changed == []


def test_numpy_module_needs_no_sympy(tmp_path):
    code = (
        "import sys; sys.modules['sympy'] = None; sys.modules['symengine'] = None\n"
        "from pdtk.generated.rimless_wheel_2d import rimless_wheel_2d_np as m\n"
        "p = m.params_array(); print(m.section_map([0.3], p)[0][0])"
    )
    # cwd outside the checkout: `python -c` puts the working directory first on sys.path
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=tmp_path)
    assert float(out.stdout) == pytest.approx(4 / 9 * (0.3 + 4 * (2 / 3) * math.sin(math.pi / 15) * 0.5), rel=1e-9)


def test_c_compiles_strict(cc, tmp_path):
    header, source = c99.render(SYSTEM)
    (tmp_path / "rimless_wheel_2d.h").write_text(header)
    (tmp_path / "rimless_wheel_2d.c").write_text(source)
    for opt in ("-O0", "-O2"):
        proc = subprocess.run(
            [cc, *STRICT_FLAGS, opt, "-c", "rimless_wheel_2d.c", "-o", "w.o"],
            cwd=tmp_path,
            capture_output=True,
            text=True,
        )
        assert proc.returncode == 0, proc.stderr


DRIVER = r"""
#include <stdio.h>
#include "rimless_wheel_2d.h"
int main(void)
{
    static const double ns[] = {3, 4, 5, 6, 7, 10}, js[] = {0.0, 0.5, 1.0};
    static const double zs[] = {-2.0, -0.3, -0.01, 0.0, 0.01, 0.3, 2.0};
    unsigned a, b, c, d;
    for (a = 0; a < 6; ++a) for (b = 0; b < 3; ++b) for (c = 0; c < 3; ++c) for (d = 0; d < 7; ++d) {
        struct rimless_wheel_2d_params p;
        struct rimless_wheel_2d_options opt;
        struct rimless_wheel_2d_event ev;
        double s = zs[d], out = 0.0;
        int st;
        p.n = ns[a]; p.inertia = js[b]; p.slope = (0.3 + 0.9 * c) * 3.141592653589793 / ns[a];
        rimless_wheel_2d_default_options(&opt);
        st = rimless_wheel_2d_section_map(&p, &opt, &s, &out, &ev);
        printf("%g %g %.17g %.17g %d %.17g %.17g\n", p.n, p.inertia, p.slope, s, st, out, ev.t);
    }
    {   /* status codes */
        struct rimless_wheel_2d_params p;
        struct rimless_wheel_2d_options opt;
        double x[2] = {0.0, 0.0}, y[2], s = 0.0, out;
        rimless_wheel_2d_default_params(&p);
        rimless_wheel_2d_default_options(&opt);
        p.n = 2.5;
        printf("bad_params %d %d\n", rimless_wheel_2d_return_map(&p, x, y), rimless_wheel_2d_check_params(&p));
        rimless_wheel_2d_default_params(&p);
        x[0] = 0.0 / 0.0;
        printf("nan_input %d\n", rimless_wheel_2d_return_map(&p, x, y));
        p.slope = 3.141592653589793 / 6; opt.t_max = 50.0;
        printf("vertical %d\n", rimless_wheel_2d_section_map(&p, &opt, &s, &out, 0));
    }
    return 0;
}
"""


def _driver_rows(exe):
    out = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout.splitlines()
    grid = [list(map(float, line.split())) for line in out if line[0].isdigit()]
    status = {line.split()[0]: [int(v) for v in line.split()[1:]] for line in out if not line[0].isdigit()}
    return grid, status


@pytest.fixture(scope="module")
def sanitized_run(cc):
    header, source = c99.render(SYSTEM)
    exe = build(
        "rimless_wheel_2d",
        header,
        source,
        shared=False,
        extra_sources={"driver.c": DRIVER},
        flags=[*STRICT_FLAGS, "-O1", "-g", *SANITIZE_FLAGS],
    )
    return _driver_rows(exe)


def test_sanitizers_clean_and_status_codes(sanitized_run):
    grid, status = sanitized_run
    assert len(grid) == 6 * 3 * 3 * 7
    assert status["bad_params"] == [1, 1]  # ERR_PARAMS; first invalid parameter is n (index 1)
    assert status["nan_input"] == [5]  # BAD_INPUT
    assert status["vertical"] == [2]  # at rest at the vertical: no event within t_max


@pytest.fixture(scope="module")
def backends(cc):
    return compile(rw.MODEL, "c"), numpy_backend.load(SYSTEM), NumericSystem(numpy_backend.load(SYSTEM))


def test_c_numpy_scipy_and_closed_form_agree_on_a_grid(sanitized_run, backends):
    """n in {3,...,10}, 2J in {0, 0.5, 1}, slopes below, near and above pi/n, rocking and uphill starts."""
    clib, npm, scipy_sys = backends
    cf = rw.closed_forms()
    grid, _ = sanitized_run
    compared = 0
    for nv, j2, a, z0, status, z_c, t_c in grid:
        p = np.array([nv, a, j2])
        # the sanitized driver and the ctypes library are the same code
        out, t, _, st = clib.section_map(np.array([z0]), p)
        assert st == status
        if status != 0:
            continue
        assert out[0] == pytest.approx(z_c, abs=1e-15) and t == pytest.approx(t_c, abs=1e-12)
        z_np, t_np, _, st_np = npm.section_map(np.array([z0]), p)
        assert st_np == 0
        assert abs(z_np[0] - z_c) <= 1e-13 and abs(t_np - t_c) <= 1e-11
        r = hybrid.section_map(scipy_sys, [z0], p)
        assert r.success
        assert abs(r.x[0] - z_c) <= 1e-9 * max(1, abs(z_c)) and abs(r.t - t_c) <= 1e-8 * max(1.0, t_c)
        exact = float(cf.evaluate(cf.return_map, rw.PARAMS.resolve({"n": nv, "slope": a, "inertia": j2}), z=z0))
        assert abs(exact - z_c) <= 1e-9 * max(1, abs(exact))
        compared += 1
    assert compared >= 300


def test_numpy_batch_equals_scalar_calls(backends):
    _, npm, _ = backends
    rng = np.random.default_rng(1)
    z = rng.uniform(-3, 3, size=(64, 1))
    a = rng.uniform(0, 1.2, size=64)
    p = npm.params_array(n=7, slope=a, inertia=0.3)
    zb, tb, gb, sb = npm.section_map(z, p)
    for i in range(64):
        zi, ti, gi, si = npm.section_map(z[i], p[i])
        assert (si, gi) == (sb[i], gb[i])
        assert zi[0] == pytest.approx(zb[i, 0], abs=1e-14) and ti == pytest.approx(tb[i], abs=1e-13)


def test_numpy_reports_bad_input_per_element(backends):
    _, npm, _ = backends
    p = npm.params_array(n=np.array([6, 2.5, 6]), slope=0.2, inertia=np.array([0.5, 0.5, -1.0]))
    _, _, _, status = npm.section_map(np.array([[0.3], [0.3], [0.3]]), p)
    assert list(status) == [0, 1, 1]
    _, _, _, status = npm.return_map(np.array([[np.nan, 0.1], [0.0, 0.1]]), npm.params_array())
    assert list(status) == [5, 0]


def test_llvm_backend_matches_numpy():
    llvm = compile(rw.MODEL, "llvm")
    npm = numpy_backend.load(SYSTEM)
    z = np.linspace(-2, 2, 41)[:, None]
    p = npm.params_array(n=5, slope=0.25, inertia=0.7)
    a, b = llvm.section_map(z, p), npm.section_map(z, p)
    assert np.array_equal(a[3], b[3])
    assert np.max(np.abs(a[0] - b[0])) < 1e-13


def test_unknown_backend_lists_valid_ones():
    with pytest.raises(ValueError, match="numpy, c, llvm"):
        compile(rw.MODEL, "fortran")


def test_readme_example_program(cc, tmp_path):
    """docs/examples/rimless_orbit.c, as the README shows it, converges to lc z* = 0.7542 (Fig. 2.24)."""
    import pathlib

    import pdtk.generated.rimless_wheel_2d as gen_pkg

    here = pathlib.Path(__file__).resolve().parents[1]
    src = here / "docs" / "examples" / "rimless_orbit.c"
    gen = pathlib.Path(gen_pkg.__file__).parent
    exe = tmp_path / "orbit"
    subprocess.run(
        [cc, *STRICT_FLAGS, "-O2", "-I", str(gen), str(src), str(gen / "rimless_wheel_2d.c"), "-o", str(exe), "-lm"],
        check=True,
    )
    lines = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout.splitlines()
    assert len(lines) == 40
    assert float(lines[-1].split("z = ")[1].split()[0]) == pytest.approx(0.75424723326565, abs=1e-9)


@pytest.mark.parametrize(
    "values",
    [
        {"slope": math.pi / 2},
        {"slope": math.nextafter(math.pi / 2, 0)},
        {"slope": 0.0},
        {"slope": -1e-300},
        {"inertia": 1.0},
        {"inertia": math.nextafter(1.0, 2)},
        {"n": 3},
        {"n": 3.0000000001},
        {"n": float("nan")},
    ],
)
def test_generated_parameter_checks_match_the_declaration(values, backends):
    """The emitted domain checks accept and reject exactly what ParamSet.resolve does, at the edges."""
    from pdtk import ParameterError

    clib, npm, _ = backends
    p = dict(zip(rw.PARAMS.names, rw.PARAMS.defaults().vector)) | values
    vec = np.array([p[k] for k in rw.PARAMS.names])
    try:
        rw.PARAMS.resolve(p)
        valid = True
    except ParameterError:
        valid = False
    assert bool(npm.params_valid(vec)) is valid
    assert (clib.check_params(vec) == 0) is valid


def test_c_and_numpy_orbits_agree_on_walking_and_falling(cc):
    """The generated orbit() of both backends: same stride counts, same last section point, same
    outcome (settled on the gait, or fallen with the last section point kept)."""
    c, n = compile("simplest_walker", "c"), compile("simplest_walker", "numpy")
    p = np.array([0.009])
    for s0, walks in (([-0.2003, 0.1998, -0.0158], True), ([-0.19, 0.2, -0.015], False)):
        rc, rn = c.orbit(np.array(s0), p, max_maps=60, tol=1e-8), n.orbit(np.array(s0), p, max_maps=60, tol=1e-8)
        assert rc[1] == rn[1] and rc[2] == rn[2] == walks and rc[3] == rn[3] == (0 if walks else 6)
        assert np.allclose(rc[0], rn[0], atol=1e-8)
