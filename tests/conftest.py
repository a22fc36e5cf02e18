"""Shared fixtures. Tests import the installed ``pdtk`` (never the source folders directly)."""

import shutil

import pytest


@pytest.fixture(scope="session")
def cc():
    """Path of a C compiler; tests that need one are skipped (with a reason) when none exists."""
    for cand in ("cc", "gcc", "clang"):
        path = shutil.which(cand)
        if path:
            return path
    pytest.skip("no C compiler on PATH")
