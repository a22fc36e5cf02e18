"""Parameter declarations: validation happens in one place and reports every problem at once."""

import math

import pytest

from pdtk import ParameterError
from pdtk.derivations.params import parse_number
from pdtk.derivations.rimless_wheel_2d import PARAMS


def test_defaults_are_the_seed_canonical_case():
    p = PARAMS.defaults()
    assert (p["n"], p["inertia"]) == (6, 0.5)
    assert p["slope"] == pytest.approx(math.pi / 15)
    assert p.vector == [6.0, math.pi / 15, 0.5]


@pytest.mark.parametrize(
    "text, value",
    [
        ("6", 6.0),
        ("pi/15", math.pi / 15),
        ("2/16", 0.125),
        ("-1e-3", -1e-3),
        ("(pi)/(3*2)", math.pi / 6),
        ("2**-1", 0.5),
    ],
)
def test_parse_number(text, value):
    assert parse_number(text) == pytest.approx(value, rel=1e-15)


@pytest.mark.parametrize("text", ["__import__('os')", "pi/0", "x", "", "1,2", "True"])
def test_parse_number_rejects(text):
    with pytest.raises(ValueError, match="cannot read"):
        parse_number(text)


@pytest.mark.parametrize(
    "values, fragment",
    [
        ({"n": 2}, "`n` (number of spokes) must be an integer >= 3; got 2"),
        ({"n": 6.5}, "`n` (number of spokes) must be an integer >= 3"),
        ({"slope": math.pi / 2}, "`slope` (ramp angle, rad) must be a finite number in [0, pi/2)"),
        ({"slope": -0.1}, "`slope`"),
        ({"inertia": -0.5}, "`inertia` (central inertia I_C/(m l^2)) must be a finite number in [0, 1]"),
        ({"inertia": float("nan")}, "`inertia`"),
        ({"slope": float("inf")}, "`slope`"),
        ({"slope": "abc"}, "`slope`"),
        ({"mass": 1}, "unknown parameter `mass` of model `rimless_wheel_2d`; known parameters: n, slope, inertia"),
    ],
)
def test_bad_values_name_the_parameter_and_range(values, fragment):
    with pytest.raises(ParameterError) as info:
        PARAMS.resolve(values)
    assert fragment in str(info.value)


def test_all_problems_reported_together():
    with pytest.raises(ParameterError) as info:
        PARAMS.resolve({"n": 1, "slope": 3, "inertia": -1, "foo": 2})
    assert len(info.value.problems) == 4


def test_assignment_strings():
    p = PARAMS.resolve(["n=10", "slope=pi/7"])
    assert p["n"] == 10 and p["slope"] == pytest.approx(math.pi / 7)
    with pytest.raises(ParameterError, match="must look like name=value"):
        PARAMS.resolve(["n10"])


def test_replace_revalidates():
    p = PARAMS.defaults()
    assert p.replace(n=8)["n"] == 8
    with pytest.raises(ParameterError):
        p.replace(n=2)
