"""Benchmarks (``pdtk bench``): pdtk's generated code against its peers, as ratios from one run.

Each benchmark returns a dict with the measured numbers, the target and whether it is met.
"""

from __future__ import annotations

import importlib

BENCHMARKS = {
    "c_return_map_vs_scipy": "pdtk.benchmarks.rimless_wheel_2d:c_return_map_vs_scipy",
    "numpy_batch_vs_python_loop": "pdtk.benchmarks.rimless_wheel_2d:numpy_batch_vs_python_loop",
    "basin_grid_1e6": "pdtk.benchmarks.rimless_wheel_2d:basin_grid_1e6",
    "regenerate_time": "pdtk.benchmarks.rimless_wheel_2d:regenerate_time",
    "simplest_basin_200": "pdtk.benchmarks.walker_2d:simplest_basin_200",
    "fig5_10_sweep": "pdtk.benchmarks.walker_2d:fig5_10_sweep",
    "disk_derive_both": "pdtk.benchmarks.rolling_disk:derive_both",
    "disk_c_fig_3_4_vs_pydy": "pdtk.benchmarks.rolling_disk:c_fig_3_4_vs_pydy",
    "disk_numpy_batch_vs_pydy": "pdtk.benchmarks.rolling_disk:numpy_batch_vs_pydy",
}


def fresh_process_seconds(code: str) -> tuple[float, float]:
    """Run ``code`` (which prints its own timing) in a new interpreter outside the checkout (``python
    -c`` puts the cwd on sys.path); returns (the printed seconds, seconds including start-up)."""
    import subprocess
    import sys
    import tempfile
    import time

    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=tmp)
    return float(out.stdout), time.perf_counter() - t0


def run_benchmarks(quick: bool = False, only: str | None = None) -> list[dict]:
    out = []
    for name, target in BENCHMARKS.items():
        if only and only not in name:
            continue
        module, func = target.split(":")
        result = getattr(importlib.import_module(module), func)(quick=quick)
        out.append({"name": name, **result})
    return out
