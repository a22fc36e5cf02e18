"""Performance targets of the foundation issue, measured as ratios in one run (``pytest -m bench``)."""

import pytest

from pdtk.benchmarks import run_benchmarks

pytestmark = pytest.mark.bench


@pytest.mark.parametrize(
    "name",
    [
        "c_return_map_vs_scipy",
        "numpy_batch_vs_python_loop",
        "basin_grid_1e6",
        "regenerate_time",
        "simplest_basin_200",
        "fig5_10_sweep",
        "disk_derive_both",
        "disk_c_fig_3_4_vs_pydy",
        "disk_numpy_batch_vs_pydy",
    ],
)
def test_benchmark_target(name):
    (result,) = run_benchmarks(only=name)
    print(result["summary"])
    if result.get("skipped"):
        pytest.skip(result["skipped"])
    assert result["target_met"], result["summary"]
