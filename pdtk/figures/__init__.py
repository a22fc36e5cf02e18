"""Seed figures reproduced with matplotlib (``pdtk figure NAME``), written atomically.

Each figure plots pdtk's closed forms together with independent numerics (simulated maps,
Newton fixed points, iterated basins), so a figure is also a visual cross-check.
"""

from __future__ import annotations

import importlib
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
        _disk("fig3.4", "Uniform rolling disk after a bank disturbance (Coleman Fig. 3.4)", "fig_3_4"),
        _disk("fig3.5", "Disk with oblique masses after a bank disturbance (Coleman Fig. 3.5)", "fig_3_5"),
        _disk("figdisk.stability", "Critical speed against the inertias, disk and oblique masses", "stability_diagram"),
    ]
}


def _normalise(name: str) -> str:
    key = name.lower().replace("_", ".").removeprefix("fig").strip(".")
    return f"fig{key}"


def make_figure(
    name: str,
    fmt: str = "png",
    out: str | None = None,
    quick: bool = False,
    progress: Callable[[str], None] | None = None,
) -> Path:
    """Render figure ``name`` to ``out`` (default ``<name>.<fmt>``) and return the path."""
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
    fig = FIGURES[key].render(quick=quick)
    target = Path(out) if out else Path(f"{key}.{fmt}")
    with atomic_path(target) as tmp:
        fig.savefig(tmp, format=fmt, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return target
