"""Write a folder of results all at once, so a failure leaves no partial output."""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

from podsim.core.errors import DesignError, Problem

#: A file's content: text, bytes, or a function that writes the file at the path it is given.
Content = str | bytes | Callable[[Path], object]


def check_folder(out_dir: Path, option: str = "--out") -> None:
    """Fail early, before any work, when ``out_dir`` cannot be a results folder."""
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise DesignError(Problem(option, str(out_dir), "exists and is not a folder"))


def write_folder(out_dir: Path, files: dict[str, Content], option: str = "--out") -> list[Path]:
    """Write ``files`` (relative names, ``/`` for subfolders) into a fresh temporary folder
    next to ``out_dir``, then move each into place. Other files in ``out_dir`` are kept.

    Raises
    ------
    DesignError
        Naming ``option`` when the folder cannot be written.
    """
    out_dir = Path(out_dir)
    check_folder(out_dir, option)
    try:
        out_dir.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=".podsim-", dir=out_dir.parent))
    except OSError as exc:
        raise DesignError(Problem(option, str(out_dir), f"cannot be written: {exc}")) from None
    written = []
    try:
        for name, content in files.items():
            target = tmp / name
            target.parent.mkdir(parents=True, exist_ok=True)
            if isinstance(content, str):
                target.write_text(content, encoding="utf-8")
            elif isinstance(content, bytes):
                target.write_bytes(content)
            else:
                content(target)
        out_dir.mkdir(exist_ok=True)
        for name in files:
            final = out_dir / name
            final.parent.mkdir(parents=True, exist_ok=True)
            os.replace(tmp / name, final)
            written.append(final)
    except OSError as exc:
        raise DesignError(Problem(option, str(out_dir), f"cannot be written: {exc}")) from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return written
