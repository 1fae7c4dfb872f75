"""Output targets (podsim.core.files): checked early, written atomically, replaced whole,
nothing of the user's deleted, permissions from the umask."""

from __future__ import annotations

import json
import os
import stat
from collections.abc import Iterator
from pathlib import Path

import pytest

from podsim.core import files
from podsim.core.errors import ArgumentError
from podsim.core.jsonsafe import write_atomic


@pytest.fixture
def umask_022() -> Iterator[None]:
    old = os.umask(0o022)
    try:
        yield
    finally:
        os.umask(old)


def _mode(path: Path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


@pytest.mark.parametrize("check", [files.check_file, files.check_folder])
def test_empty_name_is_an_error_not_the_current_folder(check: object) -> None:
    with pytest.raises(ArgumentError, match="must not be empty"):
        check("", "--out")  # type: ignore[operator]


def test_unwritable_targets_fail_before_any_work(tmp_path: Path) -> None:
    with pytest.raises(ArgumentError, match="cannot be written"):
        files.check_folder("/proc/podsim-x", "--out")
    with pytest.raises(ArgumentError, match="cannot be written"):
        files.check_file("/proc/podsim-x.json", "--out")
    a_file = tmp_path / "a_file"
    a_file.write_text("keep me")
    with pytest.raises(ArgumentError, match="not a folder"):
        files.check_folder(a_file)
    with pytest.raises(ArgumentError, match="is a file, not a folder"):
        files.check_folder(a_file / "below")
    with pytest.raises(ArgumentError, match="is a folder"):
        files.check_file(tmp_path)
    with pytest.raises(ArgumentError, match="does not exist"):
        files.check_file(tmp_path / "missing" / "x.toml")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]  # probes left nothing


def test_write_file_is_atomic_and_honours_the_umask(tmp_path: Path, umask_022: None) -> None:
    target = tmp_path / "x.json"
    files.write_file(target, "one")
    assert target.read_text() == "one" and _mode(target) == 0o644
    files.write_file(target, b"two")
    assert target.read_text() == "two"

    def broken(path: Path) -> None:
        path.write_text("half")
        raise OSError(28, "No space left on device")

    with pytest.raises(ArgumentError, match="No space left"):
        files.write_file(target, broken)
    assert target.read_text() == "two"  # the old file survives a failed write
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.json"]


def test_json_writer_goes_through_the_same_writer(tmp_path: Path, umask_022: None) -> None:
    target = write_atomic(tmp_path / "sub" / "doc.json", {"a": float("nan")})
    assert json.loads(target.read_text()) == {"a": None} and _mode(target) == 0o644


def test_folder_is_written_whole_with_a_manifest(tmp_path: Path, umask_022: None) -> None:
    out = tmp_path / "deep" / "run"
    written = files.write_folder(out, {"a.txt": "A", "figures/f.png": b"\x89PNG",
                                       "b.nc": lambda p: p.write_bytes(b"nc")})
    assert [p.relative_to(out).as_posix() for p in written] == ["a.txt", "figures/f.png",
                                                                "b.nc"]
    manifest = json.loads((out / files.MANIFEST).read_text())
    assert manifest["files"] == ["a.txt", "b.nc", "figures/f.png"]
    assert _mode(out) == 0o755 and _mode(out / "figures") == 0o755  # not mkdtemp's 0700
    assert _mode(out / "a.txt") == 0o644
    assert not [p for p in out.parent.iterdir() if p.name.startswith(".podsim-")]


def test_rerun_leaves_no_stale_file(tmp_path: Path) -> None:
    out = tmp_path / "run"
    files.write_folder(out, {"summary.json": "1", "figures/old.png": b"old"})
    files.write_folder(out, {"summary.json": "2", "figures/new.png": b"new"})
    found = sorted(p.relative_to(out).as_posix() for p in out.rglob("*"))
    assert found == ["figures", "figures/new.png", files.MANIFEST, "summary.json"]
    assert (out / "summary.json").read_text() == "2"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_an_empty_folder_is_used(tmp_path: Path) -> None:
    out = tmp_path / "empty"
    out.mkdir()
    files.write_folder(out, {"a.txt": "A"})
    assert (out / "a.txt").read_text() == "A"


def test_a_folder_podsim_did_not_write_is_refused(tmp_path: Path) -> None:
    mine = tmp_path / "thesis"
    mine.mkdir()
    (mine / "chapter1.tex").write_text("precious")
    with pytest.raises(ArgumentError, match="podsim did not write"):
        files.write_folder(mine, {"a.txt": "A"})
    assert sorted(p.name for p in mine.iterdir()) == ["chapter1.tex"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["thesis"]


def test_user_files_added_to_a_results_folder_block_the_rerun(tmp_path: Path) -> None:
    out = tmp_path / "run"
    files.write_folder(out, {"summary.json": "1"})
    (out / "notes.txt").write_text("my notes")
    with pytest.raises(ArgumentError, match=r"notes\.txt"):
        files.check_folder(out)
    with pytest.raises(ArgumentError, match=r"notes\.txt"):
        files.write_folder(out, {"summary.json": "2"})
    assert (out / "notes.txt").read_text() == "my notes"
    assert (out / "summary.json").read_text() == "1"


def test_a_broken_manifest_is_refused(tmp_path: Path) -> None:
    out = tmp_path / "run"
    out.mkdir()
    (out / files.MANIFEST).write_text("{not json")
    with pytest.raises(ArgumentError, match="cannot be read"):
        files.check_folder(out)


def test_a_failed_write_keeps_the_earlier_results(tmp_path: Path) -> None:
    out = tmp_path / "run"
    files.write_folder(out, {"summary.json": "1"})

    def broken(path: Path) -> None:
        raise OSError(28, "No space left on device")

    with pytest.raises(ArgumentError, match="No space left"):
        files.write_folder(out, {"summary.json": "2", "results.nc": broken})
    assert (out / "summary.json").read_text() == "1"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_the_current_folder_is_not_replaced(tmp_path: Path,
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    out = tmp_path / "run"
    files.write_folder(out, {"summary.json": "1"})
    monkeypatch.chdir(out)
    with pytest.raises(ArgumentError, match="current folder"):
        files.check_folder(".")


@pytest.mark.parametrize("name", ["../escape.txt", "/abs.txt", files.MANIFEST])
def test_names_stay_inside_the_folder(tmp_path: Path, name: str) -> None:
    with pytest.raises(ArgumentError, match="relative path"):
        files.write_folder(tmp_path / "run", {name: "x"})
    assert list(tmp_path.iterdir()) == []
