"""Seed figures reproduced with matplotlib (``pdtk figure NAME``), written atomically.

Each figure plots pdtk's closed forms together with independent numerics (simulated maps,
Newton fixed points, iterated basins), so a figure is also a visual cross-check.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from pdtk.atomic import atomic_path
from pdtk.errors import PdtkError


@dataclass(frozen=True)
class Figure:
    name: str
    title: str
    module: str
    function: str

    def render(self, quick: bool = False):
        return getattr(importlib.import_module(self.module), self.function)(quick=quick)


def _rw(name: str, title: str, function: str) -> Figure:
    return Figure(name, title, "pdtk.figures.rimless_wheel_2d", function)


def _wk(name: str, title: str, function: str) -> Figure:
    return Figure(name, title, "pdtk.figures.walker_2d", function)


def _disk(name: str, title: str, function: str) -> Figure:
    return Figure(name, title, "pdtk.figures.rolling_disk", function)


FIGURES: dict[str, Figure] = {
    f.name: f
    for f in [
        _rw("fig2.10", "Return map P(z) at alpha = pi/15, pi/6, pi/4 (Coleman Fig. 2.10)", "fig_2_10"),
        _rw("fig2.14", "Fixed points of P against the slope (Coleman Fig. 2.14)", "fig_2_14"),
        _rw("fig2.16", "Critical slope alpha_c against n for several inertias (Coleman Fig. 2.16)", "fig_2_16"),
        _rw(
            "fig2.17", "Basins of the stop and the limit cycle in the (alpha, z) plane (Coleman Fig. 2.17)", "fig_2_17"
        ),
        _rw("fig2.26", "Energy balance: KE lost per collision vs PE gained per step (Coleman Fig. 2.26)", "fig_2_26"),
        _rw("fig2.31", "Average speed and acceleration at the limit cycle against n (Coleman Fig. 2.31)", "fig_2_31"),
        _wk("fig5.5", "2D walker gait: leg angles over one step, phase portrait (Coleman Fig. 5.5)", "fig_5_5"),
        _wk("fig5.6", "Gait family against the leg inertia I (Coleman Fig. 5.6)", "fig_5_6"),
        _wk("fig5.7", "Gait family against the centre-of-mass height z (Coleman Fig. 5.7)", "fig_5_7"),
        _wk("fig5.8", "Gait family against the centre-of-mass offset x (Coleman Fig. 5.8)", "fig_5_8"),
        _wk("fig5.9", "Root locus of the multipliers against x, up to the fold (Coleman Fig. 5.9)", "fig_5_9"),
        _wk("fig5.10", "Gait family against the slope (Coleman Fig. 5.10)", "fig_5_10"),
        _wk("fig5.11", "Double-swing and single-swing gaits (Coleman Fig. 5.11)", "fig_5_11"),
        _wk("fig5.13", "The simplest walker's gait at slope 0.009 (Coleman Fig. 5.13)", "fig_5_13"),
        _wk("simplest.bifurcation", "Simplest walker: period doubling into chaos against the slope", "bifurcation"),
        _wk("simplest.basin", "Simplest walker: basin of attraction in (theta, theta') at slope 0.009", "basin"),
        _disk("fig3.4", "Uniform rolling disk after a bank disturbance (Coleman Fig. 3.4)", "fig_3_4"),
        _disk("fig3.5", "Disk with oblique masses after a bank disturbance (Coleman Fig. 3.5)", "fig_3_5"),
        _disk("disk.stability", "Critical speed against the inertias, disk and oblique masses", "stability_diagram"),
    ]
}


def _normalise(name: str) -> str:
    key = name.lower().replace("_", ".")
    if key in FIGURES:
        return key
    return f"fig{key.removeprefix('fig').strip('.')}"


def _target(key: str, fmt: str, out: str | None) -> Path:
    """Where the figure goes: ``out`` itself, or ``<out>/<key>.<fmt>`` when ``out`` is a folder."""
    if not out:
        return Path(f"{key}.{fmt}")
    path = Path(out)
    if path.is_dir() or out.endswith(("/", os.sep)):
        return path / f"{key}.{fmt}"
    return path


def make_figure(
    name: str,
    fmt: str = "png",
    out: str | None = None,
    quick: bool = False,
    progress: Callable[[str], None] | None = None,
) -> Path:
    """Render figure ``name`` to ``out`` (a file, or a folder for ``<name>.<fmt>`` in it; default
    ``<name>.<fmt>`` here) and return the path."""
    key = _normalise(name)
    if key not in FIGURES:
        raise PdtkError(f"unknown figure `{name}`; known figures: {', '.join(FIGURES)}")
    if fmt not in ("png", "pdf"):
        raise PdtkError(f"`--format` must be png or pdf; got {fmt!r}")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise PdtkError("figures need matplotlib: pip install 'pdtk[plot]'") from None
    target = _target(key, fmt, out)
    fig = FIGURES[key].render(quick=quick)
    with atomic_path(target) as tmp:
        fig.savefig(tmp, format=fmt, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return target
