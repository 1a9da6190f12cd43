"""Shared fixtures: the proved records, computed once per test session."""

from __future__ import annotations

import pytest

from derivations.claims import verify_all


@pytest.fixture(scope="session")
def records():
    return {rec.id: rec for rec in verify_all()}
