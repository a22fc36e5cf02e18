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
    ],
)
def test_benchmark_target(name):
    (result,) = run_benchmarks(only=name)
    print(result["summary"])
    assert result["target_met"], result["summary"]
