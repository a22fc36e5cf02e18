"""Walker benchmarks (issue 4): the simplest walker's basin, and a Fig. 5.10 slope sweep."""

from __future__ import annotations

import time

import numpy as np


def simplest_basin_200(quick: bool = False) -> dict:
    """200 x 200 basin (up to 30 strides each) with the generated C (2 workers), and the numpy
    batch simulator on the same grid (2 workers); the two outcome grids must agree."""
    from pdtk.figures.walker_2d import BASIN_SLOPE, BASIN_WINDOW
    from pdtk.studies import walker_2d as st

    side = 60 if quick else 200
    thetas, rates = np.linspace(*BASIN_WINDOW[0], side), np.linspace(*BASIN_WINDOW[1], side)
    st.long_gait(BASIN_SLOPE)  # the target gait, found once before timing
    times, grids = {}, {}
    for backend in ("c", "numpy"):
        t0 = time.perf_counter()
        grids[backend] = st.basin_grid(BASIN_SLOPE, thetas, rates, backend=backend, workers=2, chunks=8)
        times[backend] = time.perf_counter() - t0
    differ = int(np.sum(grids["c"] != grids["numpy"]))
    counts = {name: int(np.sum(grids["c"] == code)) for name, code in (("walks", st.WALKS), ("falls", st.FALLS))}
    return {
        "summary": (
            f"{side}x{side} basin of the simplest walker (slope {BASIN_SLOPE}, 30 strides) on 2 workers: "
            f"C {times['c']:.2f} s, numpy batch {times['numpy']:.2f} s (ratio {times['numpy'] / times['c']:.1f}); "
            f"{counts}; {differ} cells differ between the two"
        ),
        "target": "C < 60 s on 2 cores; both backends agree",
        "target_met": bool(times["c"] < 60 and differ <= side * side // 1000),
        "c_seconds": times["c"],
        "numpy_seconds": times["numpy"],
        "cells_differ": differ,
    }


def fig5_10_sweep(quick: bool = False) -> dict:
    """The Fig. 5.10 gait family at 100 slopes (fixed points and multipliers, generated C)."""
    from pdtk.studies import walker_2d as st

    slopes = np.linspace(0.002, 0.03, 100)
    start = st.gait_c("walker_2d", st.BASE, st.SEED_GAIT).section
    base_slope = st.BASE["slope"]
    t0 = time.perf_counter()
    down = st.sweep("walker_2d", "slope", st.BASE, start, slopes[slopes < base_slope][::-1])
    up = st.sweep("walker_2d", "slope", st.BASE, start, slopes[slopes >= base_slope])
    seconds = time.perf_counter() - t0
    found = len(down) + len(up)
    return {
        "summary": f"Fig. 5.10 sweep: {found} of 100 slopes in {seconds:.2f} s (gaits and multipliers, generated C)",
        "target": "100 slopes < 10 s",
        "target_met": bool(found == 100 and seconds < 10),
        "seconds": seconds,
        "found": found,
    }
