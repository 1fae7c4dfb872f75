"""Shared fixtures: the default design, sized once per session (sizing is deterministic), and
a verification cache of the session's own, so no test reads or fills the user's cache (the
command-line tests' subprocesses inherit it through the environment)."""

from __future__ import annotations

import os
from collections.abc import Iterator

import pytest

from podsim.design import Design, Intent, load
from podsim.sizing import size
from podsim.verify.cache import ENV


@pytest.fixture(scope="session", autouse=True)
def verification_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """The session's verification cache folder (``PODSIM_CACHE_DIR``); under pytest-xdist one
    folder for all the workers of the run (the cache is safe for concurrent writers)."""
    if os.environ.get("PYTEST_XDIST_WORKER"):
        shared = tmp_path_factory.getbasetemp().parent / "verification-cache"
        shared.mkdir(exist_ok=True)
        folder = str(shared)
    else:
        folder = str(tmp_path_factory.mktemp("cache"))
    before = os.environ.get(ENV)
    os.environ[ENV] = folder
    yield folder
    if before is None:
        os.environ.pop(ENV, None)
    else:
        os.environ[ENV] = before


@pytest.fixture(scope="session")
def intent() -> Intent:
    obj = load("industrial-pod-v1")
    assert isinstance(obj, Intent)
    return obj


@pytest.fixture(scope="session")
def design(intent: Intent) -> Design:
    return size(intent)
