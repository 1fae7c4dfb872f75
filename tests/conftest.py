"""Shared fixtures: the default design, sized once per session (sizing is deterministic)."""

from __future__ import annotations

import pytest

from podsim.design import Design, Intent, load
from podsim.sizing import size


@pytest.fixture(scope="session")
def intent() -> Intent:
    obj = load("industrial-pod-v1")
    assert isinstance(obj, Intent)
    return obj


@pytest.fixture(scope="session")
def design(intent: Intent) -> Design:
    return size(intent)
