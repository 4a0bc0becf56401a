"""Shared fixtures of the capture tests: the shipped library, loaded once."""

from __future__ import annotations

import pytest

import facs_engine as fe


@pytest.fixture(scope="session")
def library():
    return fe.load_library()
