"""Compile generated C and call it through ctypes (for tests, benchmarks and ``compile(backend="c")``)."""

from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from pdtk.errors import PdtkError

STRICT_FLAGS = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"]
SANITIZE_FLAGS = ["-fsanitize=address,undefined", "-fno-omit-frame-pointer", "-fno-sanitize-recover=all"]


def compiler() -> str:
    """The C compiler to use: ``$CC``, else cc/gcc/clang from PATH."""
    for cand in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if cand and shutil.which(cand):
            return cand
    raise PdtkError("no C compiler found (set CC or install gcc/clang) for the C backend")


def cache_dir() -> Path:
    root = os.environ.get("PDTK_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME", os.path.expanduser("~/.cache")), "pdtk"
    )
    path = Path(root)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError:
        path = Path(tempfile.gettempdir()) / "pdtk-cache"
        path.mkdir(parents=True, exist_ok=True)
    return path


def build(
    name: str,
    header: str,
    source: str,
    *,
    shared: bool = True,
    flags: list[str] | None = None,
    extra_sources: dict[str, str] | None = None,
    out_dir: Path | None = None,
) -> Path:
    """Compile ``source`` (with ``header`` beside it) and return the library or executable path.

    Results are cached by a hash of the inputs and flags, so repeated calls are free.
    """
    flags = list(flags if flags is not None else [*STRICT_FLAGS, "-O2"])
    extra_sources = extra_sources or {}
    key = hashlib.sha256(
        "\0".join(
            [name, header, source, *flags, str(shared), *sorted(f"{k}\0{v}" for k, v in extra_sources.items())]
        ).encode()
    ).hexdigest()[:16]
    out_dir = out_dir or cache_dir() / f"{name}-{key}"
    target = out_dir / (f"lib{name}.so" if shared else name)
    if target.exists():
        return target
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / f"{name}.h").write_text(header)
    (out_dir / f"{name}.c").write_text(source)
    srcs = [str(out_dir / f"{name}.c")]
    for fname, text in extra_sources.items():
        (out_dir / fname).write_text(text)
        srcs.append(str(out_dir / fname))
    tmp = out_dir / f".{target.name}.{os.getpid()}.tmp"
    cmd = [compiler(), *flags, *(["-shared", "-fPIC"] if shared else []), "-o", str(tmp), *srcs, "-lm"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise PdtkError(f"C compilation failed: {' '.join(cmd)}\n{proc.stderr.strip()}")
    os.replace(tmp, target)
    return target


class CLibrary:
    """ctypes view of one generated model library: the same surface as the numpy module, unbatched.

    Methods take numpy arrays (``x`` of shape (nx,), ``p`` of shape (np,)) and return numpy arrays.
    """

    def __init__(self, path: Path, prefix: str, nx: int, nparams: int, guards: list[str], ns: int, n_outputs: int = 0):
        self.lib = ctypes.CDLL(str(path))
        self.prefix, self.nx, self.np, self.guards, self.ns = prefix, nx, nparams, guards, ns
        self.n_outputs = n_outputs
        dptr = ctypes.POINTER(ctypes.c_double)

        class Options(ctypes.Structure):
            _fields_ = [
                ("rtol", ctypes.c_double),
                ("atol", ctypes.c_double),
                ("t_max", ctypes.c_double),
                ("h_init", ctypes.c_double),
                ("max_steps", ctypes.c_long),
            ]

        class Event(ctypes.Structure):
            _fields_ = [
                ("guard", ctypes.c_int),
                ("t", ctypes.c_double),
                ("steps", ctypes.c_long),
                ("events", ctypes.c_long),
            ]

        self.Options, self.Event = Options, Event
        L = self.lib
        for fn, args, res in [
            ("rhs", [dptr, dptr, dptr], None),
            ("check_params", [dptr], ctypes.c_int),
            ("flow", [dptr, ctypes.POINTER(Options), dptr, dptr, ctypes.POINTER(Event)], ctypes.c_int),
            ("return_map_opt", [dptr, ctypes.POINTER(Options), dptr, dptr, ctypes.POINTER(Event)], ctypes.c_int),
            ("status_message", [ctypes.c_int], ctypes.c_char_p),
            *[(f"guard_{g}", [dptr, dptr], ctypes.c_double) for g in guards],
            *[(f"reset_{g}", [dptr, dptr, dptr], None) for g in guards],
            (
                "trajectory",
                [dptr, ctypes.POINTER(Options), dptr, ctypes.c_long, dptr, dptr, ctypes.POINTER(ctypes.c_long)],
                ctypes.c_int,
            ),
            *([("outputs", [dptr, dptr, dptr], None)] if hasattr(L, f"{prefix}_outputs") else []),
            *(
                [
                    ("section_map", [dptr, ctypes.POINTER(Options), dptr, dptr, ctypes.POINTER(Event)], ctypes.c_int),
                    ("to_section", [dptr, dptr, dptr], None),
                    ("from_section", [dptr, dptr, dptr], None),
                    (
                        "orbit",
                        [dptr, ctypes.POINTER(Options), dptr, ctypes.c_long, ctypes.c_double, ctypes.c_int]
                        + [dptr, ctypes.POINTER(ctypes.c_long), ctypes.POINTER(ctypes.c_int)],
                        ctypes.c_int,
                    ),
                ]
                if ns
                else []
            ),
        ]:
            f = getattr(L, f"{prefix}_{fn}")
            f.argtypes, f.restype = args, res
        self._dptr = dptr

    def _d(self, a, n=None) -> tuple[np.ndarray, object]:
        arr = np.ascontiguousarray(a, dtype=float)
        if n is not None and arr.shape != (n,):
            raise ValueError(f"expected an array of shape ({n},); got {arr.shape}")
        return arr, arr.ctypes.data_as(self._dptr)

    def options(self, rtol=1e-10, atol=1e-12, t_max=1000.0, max_steps=1000000, h_init=0.0):
        return self.Options(rtol, atol, t_max, h_init, max_steps)

    def rhs(self, x, p) -> np.ndarray:
        x, xp = self._d(x, self.nx)
        p, pp = self._d(p, self.np)
        out = np.empty(self.nx)
        getattr(self.lib, f"{self.prefix}_rhs")(pp, xp, out.ctypes.data_as(self._dptr))
        return out

    def guard(self, name: str, x, p) -> float:
        x, xp = self._d(x, self.nx)
        p, pp = self._d(p, self.np)
        return getattr(self.lib, f"{self.prefix}_guard_{name}")(pp, xp)

    def reset(self, name: str, x, p) -> np.ndarray:
        x, xp = self._d(x, self.nx)
        p, pp = self._d(p, self.np)
        out = np.empty(self.nx)
        getattr(self.lib, f"{self.prefix}_reset_{name}")(pp, xp, out.ctypes.data_as(self._dptr))
        return out

    def check_params(self, p) -> int:
        p, pp = self._d(p, self.np)
        return getattr(self.lib, f"{self.prefix}_check_params")(pp)

    def _mapcall(self, fn: str, x, p, n_in, n_out, **opts):
        x, xp = self._d(x, n_in)
        p, pp = self._d(p, self.np)
        out = np.empty(n_out)
        ev = self.Event()
        opt = self.options(**opts)
        status = getattr(self.lib, f"{self.prefix}_{fn}")(
            pp, ctypes.byref(opt), xp, out.ctypes.data_as(self._dptr), ctypes.byref(ev)
        )
        return out, ev.t, ev.guard, status

    def flow(self, x, p, **opts):
        """(x_event, t, guard, status) like the numpy module's ``flow``."""
        return self._mapcall("flow", x, p, self.nx, self.nx, **opts)

    def return_map(self, x, p, **opts):
        return self._mapcall("return_map_opt", x, p, self.nx, self.nx, **opts)

    def section_map(self, s, p, **opts):
        return self._mapcall("section_map", s, p, self.ns, self.ns, **opts)

    def orbit(self, s0, p, max_maps=100, tol=1e-10, settle=2, **opts):
        """(s_last, maps, converged, status) like the numpy module's ``orbit`` (one state)."""
        s0, sp_ = self._d(s0, self.ns)
        p, pp = self._d(p, self.np)
        out = np.empty(self.ns)
        maps, conv = ctypes.c_long(0), ctypes.c_int(0)
        status = getattr(self.lib, f"{self.prefix}_orbit")(
            pp,
            ctypes.byref(self.options(**opts)),
            sp_,
            int(max_maps),
            float(tol),
            int(settle),
            out.ctypes.data_as(self._dptr),
            ctypes.byref(maps),
            ctypes.byref(conv),
        )
        return out, int(maps.value), bool(conv.value), status

    def trajectory(self, x0, p, times, **opts):
        """(xs, reached, status) like the numpy module's ``trajectory`` (one initial state)."""
        x0, xp = self._d(x0, self.nx)
        p, pp = self._d(p, self.np)
        times, tp = self._d(times)
        xs = np.empty((times.size, self.nx))
        reached = ctypes.c_long(0)
        opt = self.options(**opts)
        status = getattr(self.lib, f"{self.prefix}_trajectory")(
            pp, ctypes.byref(opt), xp, times.size, tp, xs.ctypes.data_as(self._dptr), ctypes.byref(reached)
        )
        return xs, reached.value, status

    def outputs(self, x, p) -> np.ndarray:
        """The model's declared outputs of the state ``x`` (contact point, energy, ...)."""
        f = getattr(self.lib, f"{self.prefix}_outputs")
        x, xp = self._d(x, self.nx)
        p, pp = self._d(p, self.np)
        out = np.empty(self.n_outputs)
        f(pp, xp, out.ctypes.data_as(self._dptr))
        return out

    def status_message(self, status: int) -> str:
        return getattr(self.lib, f"{self.prefix}_status_message")(status).decode()
