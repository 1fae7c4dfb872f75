"""Every file podsim writes goes through here: checked early, written atomically, umask kept.

- :func:`check_file` and :func:`check_folder` fail before any work when an output target
  cannot be written (they create and remove a probe entry: permission bits say yes to root on
  a read-only mount, a probe does not).
- :func:`write_file` writes one file through a temporary file in the same folder, renamed into
  place: a reader sees the old file or the new one, never half of one.
- :func:`write_folder` writes a results folder as a whole: every file goes into a fresh
  temporary folder next to the target, with a manifest (:data:`MANIFEST`) listing them; that
  folder then takes the target's place. A target that exists must be empty or a results
  folder podsim wrote before (its manifest lists everything in it); it is replaced whole, so
  no file of an earlier run survives, and nothing podsim did not write is ever deleted.

New files and folders get the permissions the umask allows (``tempfile.mkstemp`` and
``mkdtemp`` would make them private, 0600 and 0700).
"""

from __future__ import annotations

import errno
import json
import os
import secrets
import shutil
from collections.abc import Callable, Iterable
from pathlib import Path

from podsim.core.errors import ArgumentError, Problem

#: A file's content: text, bytes, or a function that writes the file at the path it is given.
Content = str | bytes | Callable[[Path], object]

#: The file that marks a folder as podsim's results and lists what podsim wrote into it.
MANIFEST = "podsim-manifest.json"

_TRIES = 100  # fresh random names to try before giving up (a clash is a 1 in 2^48 event)


def _path(target: str | os.PathLike[str], option: str) -> Path:
    text = os.fspath(target)
    if text == "":  # Path("") would silently mean the current folder
        raise ArgumentError(Problem(option, text, "must not be empty; give a name"))
    return Path(text)


def _unwritable(option: str, target: Path, exc: OSError | str) -> ArgumentError:
    why = exc if isinstance(exc, str) else (exc.strerror or str(exc))
    return ArgumentError(Problem(option, str(target), f"cannot be written: {why}"))


def _fresh_dir(parent: Path, prefix: str) -> Path:
    """A new empty folder in ``parent``, permissions from the umask."""
    for _ in range(_TRIES):
        path = parent / f"{prefix}{secrets.token_hex(6)}"
        try:
            os.mkdir(path, 0o777)
            return path
        except FileExistsError:
            continue
    raise FileExistsError(errno.EEXIST, "no free temporary name", str(parent))


def _fresh_file(parent: Path, prefix: str) -> tuple[int, Path]:
    """A new empty file in ``parent`` opened for writing, permissions from the umask."""
    for _ in range(_TRIES):
        path = parent / f"{prefix}{secrets.token_hex(6)}.tmp"
        try:
            return os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666), path
        except FileExistsError:
            continue
    raise FileExistsError(errno.EEXIST, "no free temporary name", str(parent))


def check_file(path: str | os.PathLike[str], option: str = "path") -> Path:
    """Fail early, before any work, when ``path`` cannot be written as a file.

    Parameters
    ----------
    path : str or path
        The file to write; its folder must exist.
    option : str
        The argument's name in the error (``"-o"``, ``"--out"``, ...).

    Returns
    -------
    Path
        ``path`` as a Path.

    Raises
    ------
    ArgumentError
        When ``path`` is empty, is a folder, or its folder is missing or not writable.
    """
    p = _path(path, option)
    if p.is_dir():
        raise ArgumentError(Problem(option, str(p), "is a folder; give a file name"))
    if not p.parent.is_dir():
        raise _unwritable(option, p, f"the folder '{p.parent}' does not exist")
    try:
        fd, probe = _fresh_file(p.parent, f".{p.name}.")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise _unwritable(option, p, exc) from None
    return p


def _entries(folder: Path) -> set[str]:
    """Every file and folder below ``folder``, as relative POSIX paths (links not followed)."""
    out: set[str] = set()
    for root, dirs, files in os.walk(folder):
        rel = Path(root).relative_to(folder)
        out.update((rel / name).as_posix() for name in (*dirs, *files))
    return out


def _listed(names: Iterable[str]) -> set[str]:
    """The names and every folder above them."""
    out = set()
    for name in names:
        out.add(name)
        out.update(p.as_posix() for p in Path(name).parents if p != Path("."))
    return out


def _check_previous(folder: Path, option: str) -> None:
    """An existing target must be empty or a podsim results folder holding only its files."""
    found = _entries(folder)
    if not found:
        return
    if MANIFEST not in found:
        example = sorted(found)[0]
        raise ArgumentError(Problem(option, str(folder), (
            f"is a folder that podsim did not write ({len(found)} entries, e.g. '{example}'); "
            "give a new or empty folder, or one that holds the results of an earlier podsim "
            f"run (marked by {MANIFEST})")))
    try:
        listed = json.loads((folder / MANIFEST).read_text(encoding="utf-8"))["files"]
        allowed = _listed([str(n) for n in listed]) | {MANIFEST}
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise ArgumentError(Problem(option, str(folder), f"has a {MANIFEST} that cannot be "
                                    f"read ({exc}); remove the folder or choose another")) from None
    foreign = sorted(found - allowed)
    if foreign:
        shown = ", ".join(f"'{n}'" for n in foreign[:3]) + (", ..." if len(foreign) > 3 else "")
        raise ArgumentError(Problem(option, str(folder), (
            f"holds files podsim did not write ({shown}); the earlier results would be replaced "
            "as a whole, so move those files or choose another folder")))


def _target(p: Path) -> Path:
    """The real folder a target names (links resolved when it exists)."""
    return Path(os.path.realpath(p)) if p.exists() else p.absolute()


def check_folder(out_dir: str | os.PathLike[str], option: str = "--out") -> Path:
    """Fail early, before any work, when ``out_dir`` cannot become a results folder.

    A missing folder (and its missing parents) will be created; an existing one must be empty
    or hold only the files of an earlier podsim run (see the module docstring).

    Parameters
    ----------
    out_dir : str or path
        The results folder.
    option : str
        The argument's name in the error.

    Returns
    -------
    Path
        ``out_dir`` as a Path.

    Raises
    ------
    ArgumentError
        When ``out_dir`` is empty, is a file, holds files podsim did not write, contains the
        current folder, or cannot be created or replaced.
    """
    p = _path(out_dir, option)
    if p.exists() and not p.is_dir():
        raise ArgumentError(Problem(option, str(p), "exists and is not a folder"))
    target = _target(p)
    if p.is_dir():
        _check_previous(p, option)
        if Path.cwd().resolve().is_relative_to(target):
            raise ArgumentError(Problem(option, str(p), "contains the current folder, which "
                                        "would be replaced; give another folder"))
        where = target.parent
    else:
        where = next(a for a in target.parents if a.exists())
        if not where.is_dir():
            raise _unwritable(option, p, f"'{where}' is a file, not a folder")
    try:
        os.rmdir(_fresh_dir(where, ".podsim-probe-"))
    except OSError as exc:
        raise _unwritable(option, p, exc) from None
    return p


def _write(target: Path, content: Content) -> None:
    if isinstance(content, str):
        target.write_text(content, encoding="utf-8")
    elif isinstance(content, bytes):
        target.write_bytes(content)
    else:
        content(target)


def write_file(path: str | os.PathLike[str], content: Content, option: str = "path",
               parents: bool = False) -> Path:
    """Write one file atomically: into a temporary file in the same folder, then renamed.

    Parameters
    ----------
    path : str or path
        The file to write (replaced when it exists).
    content : str, bytes or callable
        Text (UTF-8), bytes, or a function that writes the file at the path it is given.
    option : str
        The argument's name in the error.
    parents : bool
        Create missing folders above ``path``.

    Returns
    -------
    Path

    Raises
    ------
    ArgumentError
        When the file cannot be written (nothing is left behind).
    """
    p = _path(path, option)
    if p.is_dir():
        raise ArgumentError(Problem(option, str(p), "is a folder; give a file name"))
    tmp: Path | None = None
    try:
        if parents:
            p.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = _fresh_file(p.parent, f".{p.name}.")
        if callable(content):
            os.close(fd)
            content(tmp)
        else:
            data = content.encode("utf-8") if isinstance(content, str) else content
            with os.fdopen(fd, "wb") as fh:
                fh.write(data)
                fh.flush()
                os.fsync(fh.fileno())
        os.replace(tmp, p)
        tmp = None
    except OSError as exc:
        raise _unwritable(option, p, exc) from None
    finally:
        if tmp is not None:
            tmp.unlink(missing_ok=True)
    return p


def _checked_names(files: Iterable[str]) -> list[str]:
    names = list(files)
    for name in names:
        rel = Path(name)
        if rel.is_absolute() or ".." in rel.parts or not rel.parts or name == MANIFEST:
            raise ArgumentError(Problem("files", name, "must be a relative path inside the "
                                        f"folder (not '..', not {MANIFEST})"))
    return names


def _swap(new: Path, target: Path, option: str) -> None:
    """Put the folder ``new`` at ``target``, replacing an earlier results folder there."""
    if target.exists():
        _check_previous(target, option)  # again: it may have changed while podsim worked
    try:
        os.rename(new, target)  # atomic when target is missing or an empty folder
        return
    except OSError as exc:
        if exc.errno not in (errno.ENOTEMPTY, errno.EEXIST):
            raise
    # A non-empty earlier results folder: move it aside, move the new one in, drop the old.
    old = _fresh_dir(target.parent, ".podsim-old-")
    os.rename(target, old)  # onto the empty fresh folder
    try:
        os.rename(new, target)
    except OSError:
        os.rename(old, target)
        raise
    shutil.rmtree(old, ignore_errors=True)


def write_folder(out_dir: str | os.PathLike[str], files: dict[str, Content],
                 option: str = "--out") -> list[Path]:
    """Write ``files`` as one results folder (see the module docstring).

    Parameters
    ----------
    out_dir : str or path
        The results folder; created, or replaced whole when it holds an earlier run.
    files : dict
        Relative names (``/`` for subfolders) to contents (see :data:`Content`).
    option : str
        The argument's name in the error.

    Returns
    -------
    list of Path
        The files written, in the order given.

    Raises
    ------
    ArgumentError
        Naming ``option`` when the folder cannot be written; nothing is left behind, and an
        earlier results folder is kept as it was.
    """
    from podsim.core.provenance import podsim_version

    p = check_folder(out_dir, option)
    names = _checked_names(files)
    target = _target(p)
    manifest = {"written_by": "podsim", "podsim_version": podsim_version(),
                "files": sorted(names)}
    tmp: Path | None = None
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = _fresh_dir(target.parent, ".podsim-new-")
        for name in names:
            dest = tmp / name
            dest.parent.mkdir(parents=True, exist_ok=True)
            _write(dest, files[name])
        (tmp / MANIFEST).write_text(json.dumps(manifest, indent=1) + "\n", encoding="utf-8")
        _swap(tmp, target, option)
        tmp = None
    except OSError as exc:
        raise _unwritable(option, p, exc) from None
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
    return [p / name for name in names]
