"""Every claim of `pdtk verify` also runs here (slow ones under the `slow` marker)."""

import pytest

from pdtk.claims import PASS, SEED_WRONG, Claim, claim_models, claims_for, evaluate, printed_tolerance
from pdtk.derivations.params import SeedRef

ALL = [c for m in claim_models() for c in claims_for(m)]


@pytest.mark.parametrize("claim", [pytest.param(c, id=c.id, marks=[pytest.mark.slow] if c.slow else []) for c in ALL])
def test_claim(claim):
    result = evaluate(claim)
    assert result.status in (PASS, SEED_WRONG), result.message
    if claim.seed_wrong:
        assert result.status == SEED_WRONG


def test_every_seed_value_cites_its_place():
    for c in ALL:
        if c.seed is not None:
            assert c.seed.place.strip(), c.id


def test_claim_ids_are_unique_and_prefixed():
    ids = [c.id for c in ALL]
    assert len(ids) == len(set(ids))
    assert all("/" in i for i in ids)


@pytest.mark.parametrize(
    "text, tol", [("0.7542", 5e-5), ("0.107", 5e-4), ("-0.585", 5e-4), ("2.06794e-5", 5e-11), ("3", 1e-12)]
)
def test_printed_tolerance(text, tol):
    assert printed_tolerance(text) == pytest.approx(tol, rel=1e-6)


def test_a_claim_can_fail():
    bad = Claim("x", "deliberately inconsistent", analytic=lambda: 1.0, numeric=lambda: 1.1, tol=1e-3)
    assert evaluate(bad).status == "FAIL"
    wrong_seed = Claim("y", "seed disagrees", analytic=lambda: 0.5, numeric=lambda: 0.5, seed=SeedRef("0.6", "here"))
    assert evaluate(wrong_seed).status == "FAIL"
    stale = Claim(
        "z",
        "marked wrong but agrees",
        analytic=lambda: 0.5,
        numeric=lambda: 0.5,
        seed=SeedRef("0.5", "here"),
        seed_wrong=True,
    )
    assert evaluate(stale).status == "FAIL"
    broken = Claim("w", "raises", analytic=lambda: 1 / 0)
    assert evaluate(broken).status == "ERROR"
