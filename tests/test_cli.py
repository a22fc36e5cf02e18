"""The command line: tables, JSON, exit codes, and one clear line for bad input."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from pdtk.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_list(capsys):
    code, out, _ = run(capsys, "list")
    assert code == 0 and "rimless_wheel_2d" in out and "--param slope" in out
    code, out, _ = run(capsys, "list", "--json")
    names = {m["name"] for m in json.loads(out)}
    assert "rimless_wheel_2d" in names


def test_derive_shows_equations_and_closed_forms(capsys):
    code, out, _ = run(capsys, "derive", "rimless_wheel_2d")
    assert code == 0
    assert "omega' = sin(theta)/(2J + 1)" in out
    assert "mu (eq. 2.8): mu" in out and "lc z* (eq. 2.26)" in out
    code, out, _ = run(capsys, "derive", "rimless_wheel_2d", "--json")
    info = json.loads(out)
    assert info["equations_of_motion"]["method"] == "kane"


def test_limit_cycle_json_has_every_fixed_point(capsys):
    code, out, _ = run(capsys, "limit-cycle", "rimless_wheel_2d", "--json")
    assert code == 0
    fps = {f["label"]: f for f in json.loads(out)["fixed_points"]}
    assert set(fps) == {"limit_cycle", "stop"}
    lc, stop = fps["limit_cycle"], fps["stop"]
    assert lc["section"]["z"] == pytest.approx(16 / 15 * math.sin(math.pi / 15), abs=1e-10)  # Fig. 2.26
    assert lc["multipliers"][0]["re"] == pytest.approx(4 / 9, abs=1e-9) and lc["stable"]
    assert lc["period"] == pytest.approx(2.2239535488626, abs=1e-9)
    assert stop["period"] is None and stop["multipliers"][0]["re"] == pytest.approx(-4 / 9, abs=1e-7)
    assert stop["stable"]


def test_limit_cycle_steep_slope_has_only_the_limit_cycle(capsys):
    code, out, _ = run(capsys, "limit-cycle", "rimless_wheel_2d", "--param", "slope=pi/4", "--json")
    labels = [f["label"] for f in json.loads(out)["fixed_points"]]
    assert labels == ["limit_cycle"]
    code, out, _ = run(capsys, "limit-cycle", "rimless_wheel_2d", "--param", "slope=0.05")
    assert "stop" in out and "limit_cycle" not in out


def test_verify_subset_and_json(capsys):
    code, out, _ = run(capsys, "verify", "rimless_wheel_2d", "--claim", "lc_z_pi")
    assert code == 0 and "0.2218 (Fig. 2.23 caption)" in out and "pass" in out
    code, out, _ = run(capsys, "verify", "rimless_wheel_2d", "--claim", "steep_reversal", "--json")
    data = json.loads(out)
    assert data["failed"] == 0 and {c["status"] for c in data["claims"]} == {"seed wrong"}


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (
            ["limit-cycle", "rimless_wheel_2d", "--param", "n=2"],
            "`n` (number of spokes) must be an integer >= 3; got '2'",
        ),
        (["limit-cycle", "rimless_wheel_2d", "--param", "slope=2"], "must be a finite number in [0, pi/2)"),
        (["limit-cycle", "rimless_wheel_2d", "--param", "inertia=-1"], "`inertia`"),
        (["limit-cycle", "rimless_wheel_2d", "--param", "slope=nan"], "`slope`"),
        (["limit-cycle", "rimless_wheel_2d", "--param", "spokes=6"], "unknown parameter `spokes`"),
        (["limit-cycle", "rimless_wheel_2d", "--param", "n6"], "must look like name=value"),
        (["limit-cycle", "bicycle"], "unknown model `bicycle`; known models: rimless_wheel_2d"),
        (["derive", "bicycle"], "unknown model `bicycle`"),
        (["verify", "bicycle"], "unknown model `bicycle`"),
    ],
)
def test_bad_input_is_one_clear_line_with_status_2(capsys, argv, fragment):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert fragment in err and "Traceback" not in err


def test_console_script_exit_status_and_no_traceback(tmp_path):
    # cwd outside the checkout: `python -m` puts the working directory first on sys.path
    proc = subprocess.run(
        [sys.executable, "-m", "pdtk", "limit-cycle", "rimless_wheel_2d", "--param", "n=2.5"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert proc.returncode == 2
    assert proc.stderr.startswith("pdtk: error: parameter `n`") and "Traceback" not in proc.stderr


def test_codegen_writes_standalone_files(capsys, tmp_path):
    code, out, _ = run(capsys, "codegen", "rimless_wheel_2d", "--lang", "c", "--out", str(tmp_path))
    assert code == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rimless_wheel_2d.c", "rimless_wheel_2d.h"]
    code, out, _ = run(capsys, "codegen", "rimless_wheel_2d", "--lang", "numpy", "--out", str(tmp_path))
    assert (tmp_path / "rimless_wheel_2d_np.py").is_file()


def test_regenerate_check_detects_a_stale_file(capsys, tmp_path):
    code, _, _ = run(capsys, "regenerate", "--dir", str(tmp_path))
    assert code == 0
    code, out, _ = run(capsys, "regenerate", "--check", "--dir", str(tmp_path))
    assert code == 0 and "up to date" in out
    path = tmp_path / "rimless_wheel_2d" / "rimless_wheel_2d.c"
    path.write_text(path.read_text() + "/* edited */\n")
    code, out, err = run(capsys, "regenerate", "--check", "--dir", str(tmp_path))
    assert code == 1 and "differs" in out and str(path) in out


def test_every_source_folder_is_a_listed_package():
    """A new model's generated folder (or any new subfolder with code) must ship in the wheel."""
    tomllib = pytest.importorskip("tomllib")  # Python >= 3.11
    root = Path(__file__).resolve().parents[1]
    config = tomllib.loads((root / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(config["packages"])
    for package, folder in config["package-dir"].items():
        for path in (root / folder).rglob("*"):
            if path.is_dir() and any(path.glob("*.py")) and "__pycache__" not in path.parts:
                name = ".".join([package, *path.relative_to(root / folder).parts])
                assert name in listed, f"{name} ({path}) is missing from pyproject's packages"
