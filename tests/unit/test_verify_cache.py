"""The verification cache: a hit returns what was stored for exactly the same key, any change
of a key part misses, damaged entries are misses, writes are atomic and concurrent writers
leave one whole entry, and a cache that cannot be written does not fail the verification.

The engines are replaced by a counting stand-in (the real verification is
tests/validation's); what is tested here is only the cache around it.
"""

from __future__ import annotations

import pickle
import threading
from pathlib import Path
from typing import Any

import pytest

import podsim.verify.cache as cache
from podsim.design import Design
from podsim.equilibrium import Equilibrium, solve
from podsim.verify.compare import Check, ModeRow, Verification


def _verification(view: str) -> Verification:
    row = ModeRow(1, False, "pure roll", 3.28006, 3.28007, 3.28006, 3.0e-6, 0.0, 0.9999991,
                  1.0, 1, 1)
    check = Check("frequency, ours vs MuJoCo (relative)", 3.0e-6, 0.005, True)
    return Verification("industrial-pod", "0" * 64, view, ["heave", "pitch", "roll"], [row],
                        {}, {"shift": {}}, None, [check], {"mujoco": "test"})


@pytest.fixture(scope="module")
def eq(design: Design) -> Equilibrium:
    return solve(design)


@pytest.fixture
def computed(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The views the stand-in engine was asked for."""
    calls: list[str] = []

    def fake(eq: Equilibrium, view: str) -> Verification:
        calls.append(view)
        return _verification(view)

    monkeypatch.setattr(cache, "verify", fake)
    return calls


def test_a_hit_returns_what_was_stored_and_says_so(tmp_path: Path, eq: Equilibrium,
                                                   computed: list[str]) -> None:
    first = cache.cached_verify(eq, "3dof", tmp_path)
    again = cache.cached_verify(eq, "3dof", tmp_path)
    assert computed == ["3dof"]
    assert not first.hit and "computed and stored" in first.source
    assert again.hit and "read from the verification cache" in again.source
    assert str(tmp_path) in again.source
    assert again.result.to_dict() == first.result.to_dict()
    # the other view is its own entry
    assert not cache.cached_verify(eq, "7dof", tmp_path).hit
    assert computed == ["3dof", "7dof"]
    assert len(list((tmp_path / "verify").glob("*.pickle"))) == 2


def test_no_folder_means_no_cache(eq: Equilibrium, computed: list[str]) -> None:
    assert not cache.cached_verify(eq, "3dof", None).hit
    assert not cache.cached_verify(eq, "3dof", None).hit
    assert computed == ["3dof", "3dof"]


@pytest.mark.parametrize("change", ["design", "podsim", "source", "engine", "settings"])
def test_any_change_of_the_key_misses(tmp_path: Path, eq: Equilibrium, computed: list[str],
                                      monkeypatch: pytest.MonkeyPatch, change: str) -> None:
    cache.cached_verify(eq, "3dof", tmp_path)
    target = eq
    if change == "design":
        moved = eq.design.replace({"body.mass": eq.design.body.mass * 1.001})
        target = solve(moved)
    elif change == "podsim":
        monkeypatch.setattr(cache, "podsim_version", lambda: "99.0")
    elif change == "source":
        monkeypatch.setattr(cache, "source_digest", lambda: "f" * 64)
    elif change == "engine":
        real = cache._engine_versions
        monkeypatch.setattr(cache, "_engine_versions", lambda: {**real(), "mujoco": "0.0.1"})
    else:
        real_key = cache.key_of
        monkeypatch.setattr(cache, "key_of", lambda e, v: {**real_key(e, v),
                                                            "response": False})
    assert not cache.cached_verify(target, "3dof", tmp_path).hit
    assert computed == ["3dof", "3dof"]


def test_source_digest_covers_the_package_files() -> None:
    digest = cache.source_digest()
    assert len(digest) == 64 and digest == cache.source_digest()
    files = [p for p in cache._SOURCE.rglob("*.py")]
    assert Path(cache.__file__).resolve() in {p.resolve() for p in files}


def test_a_damaged_or_foreign_entry_is_a_miss_and_replaced(tmp_path: Path, eq: Equilibrium,
                                                           computed: list[str]) -> None:
    cache.cached_verify(eq, "3dof", tmp_path)
    (entry,) = (tmp_path / "verify").glob("*.pickle")
    entry.write_bytes(b"not a pickle")
    assert not cache.cached_verify(eq, "3dof", tmp_path).hit
    assert cache.cached_verify(eq, "3dof", tmp_path).hit  # rewritten whole
    # an entry stored under another key (a hash clash, a hand-copied file) is not trusted
    entry.write_bytes(pickle.dumps({"key": {"other": 1}, "result": _verification("3dof")}))
    assert not cache.cached_verify(eq, "3dof", tmp_path).hit
    assert computed == ["3dof", "3dof", "3dof"]


def test_concurrent_writers_leave_one_whole_entry(tmp_path: Path, eq: Equilibrium) -> None:
    key = cache.key_of(eq, "3dof")
    path = cache._entry(tmp_path, key)
    errors: list[BaseException] = []

    def write() -> None:
        try:
            for _ in range(20):
                cache._write(path, key, _verification("3dof"))
        except BaseException as exc:  # reported by the assertion below
            errors.append(exc)

    threads = [threading.Thread(target=write) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    found = cache._read(path, key)
    assert found is not None and found.to_dict() == _verification("3dof").to_dict()
    assert [p.name for p in path.parent.iterdir()] == [path.name]  # no temporary file left


def test_an_unwritable_cache_does_not_fail_the_verification(
        tmp_path: Path, eq: Equilibrium, computed: list[str],
        monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(*args: Any) -> None:
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(cache, "_write", refuse)
    found = cache.cached_verify(eq, "3dof", tmp_path)
    assert not found.hit and "not written: Permission denied" in found.source
    assert found.result.view == "3dof"


def test_default_folder(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv(cache.ENV, str(tmp_path / "mine"))
    assert cache.default_folder() == tmp_path / "mine"
    monkeypatch.setenv(cache.ENV, "  ")
    assert cache.default_folder() is None  # empty: cache off
    monkeypatch.delenv(cache.ENV)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache.default_folder() == tmp_path / "xdg" / "podsim"
