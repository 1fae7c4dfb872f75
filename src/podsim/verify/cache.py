"""A cache of verification results (:func:`podsim.verify.compare.verify`), keyed by what
decides them.

MuJoCo and the Kane's-method derivation take seconds per view, and a study repeats them for a
design that has not changed. A result is stored under a key made of everything it depends on:
the explicit design's hash, the view, the comparison's settings, podsim's version, a digest of
podsim's own source files and shipped data (so any change to the code invalidates it, released
or not), and the versions of Python, numpy, scipy, MuJoCo and sympy. Anything else changed
gives a new key, so a stale result is never read; old entries are simply never read again.

Entries are written to a temporary file in the cache folder and renamed into place, so
concurrent writers (two studies at once) leave one whole entry and a reader never sees half of
one. An entry that cannot be read, or whose stored key differs from the one asked for, counts
as missing. The folder is :func:`default_folder` (``PODSIM_CACHE_DIR`` or the user's cache
folder), created private to the user: entries are Python pickles, which are only ever read from
a folder nobody else can write.
"""

from __future__ import annotations

import hashlib
import json
import os
import pickle
import platform
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from podsim.core.provenance import podsim_version
from podsim.equilibrium import Equilibrium
from podsim.verify.compare import Verification, verify

#: Bumped when the layout of an entry changes.
FORMAT = 1
#: The environment variable naming the cache folder (empty: no cache).
ENV = "PODSIM_CACHE_DIR"

_SOURCE = Path(__file__).resolve().parents[1]  # the podsim package
_SUFFIXES = (".py", ".json", ".toml")


def default_folder() -> Path | None:
    """The cache folder: ``$PODSIM_CACHE_DIR`` when set (an empty value turns the cache off:
    None), else ``podsim`` in the user's cache folder (``$XDG_CACHE_HOME``, ``%LOCALAPPDATA%``
    or ``~/.cache``)."""
    if ENV in os.environ:
        value = os.environ[ENV].strip()
        return Path(value).expanduser() if value else None
    base = os.environ.get("XDG_CACHE_HOME") or os.environ.get("LOCALAPPDATA")
    root = Path(base) if base else Path.home() / ".cache"
    return root / "podsim"


@cache
def source_digest() -> str:
    """SHA-256 over podsim's source files and shipped data (path and content of each)."""
    h = hashlib.sha256()
    for path in sorted(p for p in _SOURCE.rglob("*") if p.suffix in _SUFFIXES and p.is_file()):
        h.update(path.relative_to(_SOURCE).as_posix().encode())
        h.update(b"\0")
        h.update(path.read_bytes())
        h.update(b"\0")
    return h.hexdigest()


def _engine_versions() -> dict[str, str]:
    """The installed versions (from the packages' metadata: a cache hit imports neither
    MuJoCo nor sympy)."""
    from importlib.metadata import PackageNotFoundError, version

    out = {"python": platform.python_version()}
    for name in ("numpy", "scipy", "mujoco", "sympy"):
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = "missing"
    return out


def key_of(eq: Equilibrium, view: str) -> dict[str, object]:
    """Everything a verification of ``view`` at ``eq`` depends on (the module docstring); the
    arguments of :func:`~podsim.verify.compare.verify` are its defaults."""
    from podsim.design import design_hash
    from podsim.verify.mujoco_model import MujocoSettings

    return {"format": FORMAT, "what": "verification", "design_sha256": design_hash(eq.design),
            "view": view, "static_loads": True, "response": True,
            "mujoco": MujocoSettings().to_dict(), "podsim": podsim_version(),
            "source_sha256": source_digest(), "engines": _engine_versions()}


@dataclass(frozen=True)
class Cached:
    """A verification and where it came from."""

    result: Verification
    #: True when it was read from the cache.
    hit: bool
    #: Where it came from, in words (for the report).
    source: str


def _entry(folder: Path, key: dict[str, object]) -> Path:
    text = json.dumps(key, sort_keys=True, separators=(",", ":"))
    return folder / "verify" / f"{hashlib.sha256(text.encode()).hexdigest()}.pickle"


def _read(path: Path, key: dict[str, object]) -> Verification | None:
    try:
        with path.open("rb") as f:
            stored = pickle.load(f)
    except FileNotFoundError:
        return None
    except Exception:  # a damaged or foreign entry is a miss; it is overwritten
        return None
    if (not isinstance(stored, dict) or stored.get("key") != key
            or not isinstance(stored.get("result"), Verification)):
        return None
    return stored["result"]


def _write(path: Path, key: dict[str, object], result: Verification) -> None:
    """Write the entry atomically (a temporary file in the same folder, renamed)."""
    path.parent.mkdir(mode=0o700, parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.{os.urandom(4).hex()}.tmp")
    try:
        with tmp.open("wb") as f:
            pickle.dump({"key": key, "result": result}, f, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def cached_verify(eq: Equilibrium, view: str, folder: Path | None) -> Cached:
    """:func:`~podsim.verify.compare.verify` of ``view`` at ``eq``, read from the cache in
    ``folder`` when it holds it, else computed and stored there.

    Parameters
    ----------
    eq : Equilibrium
        The trim of the explicit design.
    view : str
        "3dof" or "7dof".
    folder : Path or None
        The cache folder (None: no cache, always computed).

    Returns
    -------
    Cached
        The result, whether it was read from the cache, and its source in words. A cache that
        cannot be written does not fail the verification; the source says so.

    Raises
    ------
    EngineMissingError
        When MuJoCo or sympy is not installed (nothing is cached then).
    """
    if folder is None:
        return Cached(verify(eq, view), False, "computed (no cache)")
    key = key_of(eq, view)
    path = _entry(folder, key)
    found = _read(path, key)
    if found is not None:
        return Cached(found, True, f"read from the verification cache in {folder}")
    result = verify(eq, view)
    try:
        _write(path, key, result)
    except OSError as exc:
        return Cached(result, False, f"computed (cache in {folder} not written: "
                                     f"{exc.strerror or exc})")
    return Cached(result, False, f"computed and stored in the verification cache in {folder}")


__all__ = ["ENV", "Cached", "cached_verify", "default_folder", "key_of", "source_digest"]
