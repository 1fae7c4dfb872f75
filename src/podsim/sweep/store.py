"""The on-disk result store of a sweep: one Zarr (format 3) dataset that fills as points finish.

A sweep folder holds ``sweep.zarr`` and whatever files its creator adds (the sweep's
definition, say). The dataset, as xarray opens it:

- dimension ``point`` (coordinate 0..N-1) and the extra dimensions of the :class:`Layout`
  (modes, elements, ...) with their coordinate values;
- one float64 variable per parameter, dims ``(point,)``, filled at creation, attributes
  ``role = "parameter"``, ``units``, ``description`` and any extra attributes given;
- one float64 variable per measure, dims ``(point, *dims)``, NaN until computed, attributes
  ``role = "measure"``, ``units``, ``description``;
- ``status`` int8: 0 pending, 1 done, 2 failed; ``error``: "" unless failed, then the
  exception's type and message, whole; ``seconds``: each point's compute time in its worker;
- attributes: the caller's provenance, plus ``sweep_format``, ``created``, ``block``, the
  variable order (``parameters``, ``measures``) and ``runs`` (JSON: one entry per run or
  resume with its executor, workers, start, end and outcome).

The results (measures, status, error, seconds) are chunked along ``point`` by the block size
(the parameters, written once, are one chunk each), and a block's results are written as
whole chunks, the measures first and ``status`` last. Zarr's local store writes each chunk
file through a temporary file renamed into place, so a process killed at any moment leaves
every chunk old or new: a point whose status is 1 is complete, every other point is computed
again on resume. Only one process writes (the runner holds a lock on the store while it runs).

The writes go through zarr's arrays, all the chunks of one block but ``status`` at once, then
``status`` (xarray's region writes cost five times as much per block). Zarr spends about a
millisecond of CPU per chunk written or read, so the block size sets the cost of a sweep's
bookkeeping: a few hundred blocks is cheap, tens of thousands is not.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import re
import secrets
import shutil
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from podsim.core.errors import ArgumentError, MissingDependency, Problem

if TYPE_CHECKING:
    import xarray as xr

#: The folder of the dataset inside a sweep folder.
DATASET = "sweep.zarr"
#: The version of this layout, written as the ``sweep_format`` attribute.
FORMAT = 1

PENDING, DONE, FAILED = 0, 1, 2

#: The store's own variables and attributes: no parameter, measure or dimension takes them.
_RESERVED_NAMES = frozenset({"point", "status", "error", "seconds"})
_RESERVED_ATTRS = frozenset({"sweep_format", "created", "block", "parameters", "measures",
                             "runs"})
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_.\-]*$")
_ERRORS_SHOWN = 5  # failed points listed in a Status

Role = Literal["parameter", "measure"]
Scalar = str | float | int


def _zarr() -> Any:
    try:
        import zarr
    except ImportError:  # pragma: no cover - depends on the installation
        raise MissingDependency("the sweep result store needs zarr>=3: "
                                "pip install 'podsim[sweep]'") from None
    return zarr


@dataclass(frozen=True)
class Variable:
    """One parameter or measure of a sweep.

    Parameters
    ----------
    name : str
        The variable's name in the dataset (letters, digits, ``_ . -``; not a name the store
        uses itself: point, status, error, seconds).
    units : str
        Its units, as text ("m", "Hz", "1" for none).
    description : str
        One line saying what it is.
    role : {"parameter", "measure"}
        A parameter is an input (one value per point), a measure a result.
    dims : tuple of str
        The measure's dimensions after ``point`` (each named in :attr:`Layout.coords`);
        parameters have none.
    attrs : mapping
        Further attributes stored with it (a parameter's field path, say).
    """

    name: str
    units: str
    description: str
    role: Role
    dims: tuple[str, ...] = ()
    attrs: Mapping[str, Scalar] = field(default_factory=dict)


@dataclass(frozen=True)
class Layout:
    """The variables of a sweep: parameters in the order of the sample's columns, measures,
    and the coordinate values of every dimension a measure uses after ``point``."""

    parameters: tuple[Variable, ...]
    measures: tuple[Variable, ...]
    coords: Mapping[str, Sequence[Scalar]] = field(default_factory=dict)

    def shape(self, measure: Variable) -> tuple[int, ...]:
        """The shape of one point's value of ``measure`` (``()`` for a scalar)."""
        return tuple(len(self.coords[d]) for d in measure.dims)


@dataclass(frozen=True)
class PointResult:
    """What computing one point gave: its measures (``message`` empty), or the reason it
    failed (``values`` empty); ``seconds`` is the compute time in the worker [s], NaN when
    unknown (a worker that died)."""

    values: Mapping[str, np.ndarray]
    message: str
    seconds: float

    @property
    def ok(self) -> bool:
        """True when the point was computed."""
        return not self.message

    @classmethod
    def done(cls, values: Mapping[str, np.ndarray], seconds: float) -> PointResult:
        """A computed point."""
        return cls(values, "", seconds)

    @classmethod
    def failed(cls, message: str, seconds: float = math.nan) -> PointResult:
        """A failed point; ``message`` must not be empty."""
        if not message:
            raise ValueError("a failed point needs a message")
        return cls({}, message, seconds)


@dataclass(frozen=True)
class Status:
    """How far a sweep is: counts of points, the first failures and the runs so far."""

    total: int
    done: int
    failed: int
    pending: int
    #: The first few failed points as (index, message).
    errors: tuple[tuple[int, str], ...]
    #: The compute time of every point computed so far [s] (in the workers, summed).
    seconds: float
    #: One entry per run or resume (executor, workers, started, ended, outcome, points).
    runs: tuple[dict[str, Any], ...]

    @property
    def finished(self) -> bool:
        """True when no point is pending (failed points count as finished)."""
        return self.pending == 0


def _check_name(name: object, where: str) -> str:
    if not isinstance(name, str) or not _NAME.match(name) or name in _RESERVED_NAMES:
        raise ArgumentError(Problem(where, name, "must be a name of letters, digits, '_', '.' "
                                    "or '-' starting with a letter or '_', and not one of "
                                    + ", ".join(sorted(_RESERVED_NAMES))))
    return name


def _check_attrs(attrs: Mapping[str, Any], where: str, reserved: frozenset[str]) -> None:
    for key, value in attrs.items():
        if not isinstance(key, str) or key in reserved:
            raise ArgumentError(Problem(where, key, "must be a text key, not one of "
                                        + ", ".join(sorted(reserved))))
        if isinstance(value, bool) or not isinstance(value, str | int | float) or (
                isinstance(value, float) and not math.isfinite(value)):
            raise ArgumentError(Problem(f"{where}[{key!r}]", value,
                                        "must be text, a whole number or a finite number"))


def _coord_values(dim: str, values: Sequence[Scalar]) -> np.ndarray:
    found = np.asarray(list(values))
    if found.ndim != 1 or found.size == 0 or found.dtype.kind not in "iufU":
        raise ArgumentError(Problem(f"coords[{dim!r}]", list(values)[:5],
                                    "must be a non-empty list of numbers or of texts"))
    if found.dtype.kind == "U":
        return found.astype(object)  # Python texts: zarr's variable-length strings
    return found.astype(np.float64 if found.dtype.kind == "f" else np.int64)


def _check_layout(layout: Layout) -> None:
    if not isinstance(layout, Layout):
        raise ArgumentError(Problem("layout", type(layout).__name__, "must be a Layout"))
    seen: set[str] = set()
    for group, role in ((layout.parameters, "parameter"), (layout.measures, "measure")):
        for var in group:
            where = f"layout.{role}s"
            if not isinstance(var, Variable):
                raise ArgumentError(Problem(where, type(var).__name__, "must hold Variables"))
            _check_name(var.name, f"{where}.name")
            if var.name in seen or var.name in layout.coords:
                raise ArgumentError(Problem(f"{where}.name", var.name, "is used twice"))
            seen.add(var.name)
            if var.role != role:
                raise ArgumentError(Problem(f"{where}[{var.name!r}].role", var.role,
                                            f"must be {role!r}"))
            if not isinstance(var.units, str) or not isinstance(var.description, str):
                raise ArgumentError(Problem(f"{where}[{var.name!r}]", var.units,
                                            "units and description must be texts"))
            if role == "parameter" and var.dims:
                raise ArgumentError(Problem(f"{where}[{var.name!r}].dims", var.dims,
                                            "must be empty: a parameter has one value per "
                                            "point"))
            for dim in var.dims:
                if dim not in layout.coords:
                    raise ArgumentError(Problem(f"{where}[{var.name!r}].dims", dim,
                                                "must be a dimension named in layout.coords"))
            _check_attrs(var.attrs, f"{where}[{var.name!r}].attrs",
                         frozenset({"role", "units", "description"}))
    if not layout.measures:
        raise ArgumentError(Problem("layout.measures", (), "must name at least one measure"))
    for dim in layout.coords:
        _check_name(dim, "layout.coords")


def _check_empty_target(path: Path, option: str) -> None:
    if path.exists() and not path.is_dir():
        raise ArgumentError(Problem(option, str(path), "exists and is not a folder"))
    if path.is_dir() and any(path.iterdir()):
        raise ArgumentError(Problem(option, str(path), "is a folder that is not empty; a new "
                                    "sweep needs a new or empty folder (resume an earlier "
                                    "sweep from its own folder)"))


def _check_files(files: Mapping[str, str | bytes]) -> None:
    for name, content in files.items():
        rel = Path(name)
        if (not isinstance(name, str) or rel.is_absolute() or ".." in rel.parts
                or not rel.parts or rel.parts[0] == DATASET):
            raise ArgumentError(Problem("files", name, "must be a relative path inside the "
                                        f"folder (not '..', not inside {DATASET})"))
        if not isinstance(content, str | bytes):
            raise ArgumentError(Problem(f"files[{name!r}]", type(content).__name__,
                                        "must be text or bytes"))


def utc_now() -> str:
    """The time now, UTC, ISO 8601 to the second (as the store records times)."""
    return datetime.now(UTC).isoformat(timespec="seconds")


def create_store(directory: str | os.PathLike[str], X: np.ndarray, layout: Layout,
                 attrs: Mapping[str, Scalar], *, block: int,
                 files: Mapping[str, str | bytes] | None = None,
                 option: str = "--out") -> Store:
    """Create a sweep folder: every point pending, the parameters filled in.

    Everything is written into a temporary folder next to ``directory`` that then takes its
    place, so a failure leaves nothing behind.

    Parameters
    ----------
    directory : str or path
        The sweep folder: new (its missing parents are created) or an empty folder.
    X : ndarray, shape (N, P)
        The sample: row ``i`` is point ``i``, column ``j`` parameter ``j`` of the layout
        (SI values, finite).
    layout : Layout
        The parameters and measures.
    attrs : mapping
        Provenance stored as dataset attributes (podsim version, hashes, method, seed, ...):
        text or numbers.
    block : int
        Points per block (>= 1): the unit of work of a worker and the chunk length on disk.
    files : mapping, optional
        Further files to write into the folder, by relative name (text or bytes).
    option : str
        The name of the folder's option in errors.

    Returns
    -------
    Store

    Raises
    ------
    ArgumentError
        When the folder exists and is not empty, or an argument breaks its rule (named).
    """
    zarr = _zarr()
    target = Path(os.fspath(directory))
    if not os.fspath(directory):
        raise ArgumentError(Problem(option, "", "must not be empty; give a folder"))
    _check_empty_target(target, option)
    _check_layout(layout)
    data = np.asarray(X)
    if data.ndim != 2 or data.shape[0] == 0 or data.shape[1] != len(layout.parameters) \
            or data.dtype.kind not in "iuf":
        raise ArgumentError(Problem("X", getattr(data, "shape", None), (
            f"must be a numeric array of shape (points >= 1, {len(layout.parameters)}): one "
            "row per point, one column per parameter")))
    data = data.astype(np.float64)
    if not np.isfinite(data).all():
        raise ArgumentError(Problem("X", "non-finite values", "every parameter value must "
                                    "be finite"))
    if isinstance(block, bool) or not isinstance(block, int) or block < 1:
        raise ArgumentError(Problem("block", block, "must be a whole number >= 1"))
    _check_attrs(attrs, "attrs", _RESERVED_ATTRS)
    files = dict(files or {})
    _check_files(files)

    parent = target.absolute().parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
        tmp = parent / f".{target.name}.creating-{secrets.token_hex(6)}"
        tmp.mkdir()
    except OSError as exc:
        raise ArgumentError(Problem(option, str(target), f"cannot be written: "
                                    f"{exc.strerror or exc}")) from None
    try:
        _write_new(zarr, tmp / DATASET, data, layout, attrs, block)
        for name, content in files.items():
            path = tmp / name
            path.parent.mkdir(parents=True, exist_ok=True)
            if isinstance(content, str):
                path.write_text(content, encoding="utf-8")
            else:
                path.write_bytes(content)
        _check_empty_target(target, option)  # again: it may have changed meanwhile
        os.rename(tmp, target)  # atomic onto a missing or empty folder
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        raise ArgumentError(Problem(option, str(target), f"cannot be written: "
                                    f"{exc.strerror or exc}")) from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return open_store(target, option)


def _write_new(zarr: Any, path: Path, X: np.ndarray, layout: Layout,
               attrs: Mapping[str, Scalar], block: int) -> None:
    """The arrays and metadata of a new dataset; only the parameters' and coordinates'
    chunks are written (the others hold their fill value until a block arrives)."""
    n = X.shape[0]
    group = zarr.open_group(str(path), mode="w-", zarr_format=3)
    group.attrs.update({**attrs, "sweep_format": FORMAT, "created": utc_now(), "block": block,
                        "parameters": [v.name for v in layout.parameters],
                        "measures": [v.name for v in layout.measures], "runs": "[]"})

    def array(name: str, dims: tuple[str, ...], shape: tuple[int, ...], dtype: Any,
              fill: Any, chunks: tuple[int, ...], var_attrs: Mapping[str, Any]) -> Any:
        return group.create_array(name, shape=shape, chunks=chunks, dtype=dtype,
                                  fill_value=fill, dimension_names=dims,
                                  attributes=dict(var_attrs))

    # The parameters and the point coordinate are written once and always read whole: one
    # chunk each (a chunk per block would cost zarr's per-chunk overhead for nothing).
    array("point", ("point",), (n,), np.int64, 0, (n,),
          {"description": "index of the point in the sample"})[:] = np.arange(n)
    for dim, values in layout.coords.items():
        found = _coord_values(dim, values)
        text = found.dtype.kind == "O"
        array(dim, (dim,), found.shape, str if text else found.dtype, "" if text else 0,
              found.shape, {})[:] = found
    for j, var in enumerate(layout.parameters):
        array(var.name, ("point",), (n,), np.float64, np.nan, (n,),
              {"role": "parameter", "units": var.units, "description": var.description,
               **var.attrs})[:] = X[:, j]
    for var in layout.measures:
        shape = layout.shape(var)
        array(var.name, ("point", *var.dims), (n, *shape), np.float64, np.nan,
              (block, *shape), {"role": "measure", "units": var.units,
                                "description": var.description, **var.attrs})
    array("status", ("point",), (n,), np.int8, PENDING, (block,),
          {"description": "0 pending, 1 done, 2 failed", "flag_values": [0, 1, 2],
           "flag_meanings": "pending done failed"})
    array("error", ("point",), (n,), str, "", (block,),
          {"description": "why the point failed (exception type and message); empty unless "
                          "failed"})
    array("seconds", ("point",), (n,), np.float64, np.nan, (block,),
          {"units": "s", "description": "compute time of the point in its worker"})


def open_store(directory: str | os.PathLike[str], option: str = "directory") -> Store:
    """Open a sweep folder written by :func:`create_store`.

    Parameters
    ----------
    directory : str or path
        The sweep folder.
    option : str
        The name of the folder's argument in errors.

    Returns
    -------
    Store

    Raises
    ------
    ArgumentError
        When ``directory`` is not a sweep folder (naming it).
    """
    zarr = _zarr()
    path = Path(os.fspath(directory))
    meta = path / DATASET / "zarr.json"
    if not meta.is_file():
        raise ArgumentError(Problem(option, str(path), f"is not a sweep folder (it has no "
                                    f"{DATASET}/zarr.json)"))
    try:
        group = zarr.open_group(str(path / DATASET), mode="r+", zarr_format=3)
        attrs = dict(group.attrs)
        if attrs.get("sweep_format") != FORMAT:
            raise ValueError(f"sweep_format is {attrs.get('sweep_format')!r}, not {FORMAT}")
        layout = _read_layout(group, attrs)
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise ArgumentError(Problem(option, str(path), f"is not a sweep folder this version "
                                    f"of podsim can read ({exc})")) from None
    return Store(path, layout, int(attrs["block"]), group)


def _read_layout(group: Any, attrs: Mapping[str, Any]) -> Layout:
    def variable(name: str, role: Role) -> Variable:
        arr = group[name]
        extra = dict(arr.attrs)
        if extra.pop("role", None) != role:
            raise ValueError(f"variable {name!r} is not a {role}")
        units, description = str(extra.pop("units", "")), str(extra.pop("description", ""))
        return Variable(name, units, description, role, tuple(arr.metadata.dimension_names[1:]),
                        extra)

    parameters = tuple(variable(n, "parameter") for n in attrs["parameters"])
    measures = tuple(variable(n, "measure") for n in attrs["measures"])
    dims = {d for m in measures for d in m.dims}
    coords = {d: group[d][:].tolist() for d in sorted(dims)}
    return Layout(parameters, measures, coords)


class Store:
    """An open sweep folder: its layout, its points' state, and the writing of results.

    Use :func:`create_store` or :func:`open_store` to get one.
    """

    def __init__(self, directory: Path, layout: Layout, block: int, group: Any) -> None:
        #: The sweep folder.
        self.directory = directory
        #: The variables.
        self.layout = layout
        #: Points per block (the chunk length).
        self.block = block
        self._group = group
        self._arrays = {name: group[name] for name in
                        [*(v.name for v in layout.measures), "status", "error", "seconds"]}
        self.size = int(group["status"].shape[0])
        self._shapes = {v.name: layout.shape(v) for v in layout.measures}

    @property
    def path(self) -> Path:
        """The Zarr dataset's folder."""
        return self.directory / DATASET

    def __repr__(self) -> str:
        return f"Store({str(self.directory)!r}, points={self.size}, block={self.block})"

    def dataset(self, load: bool = True) -> xr.Dataset:
        """The dataset as it is on disk now.

        Parameters
        ----------
        load : bool
            Read every value into memory (a snapshot); False opens it lazily.

        Returns
        -------
        xarray.Dataset
        """
        import xarray as xr

        ds = xr.open_dataset(self.path, engine="zarr", consolidated=False, chunks=None,
                             zarr_format=3)
        order = [*(v.name for v in self.layout.parameters),
                 *(v.name for v in self.layout.measures), "status", "error", "seconds"]
        ds = ds[order]
        return ds.load() if load else ds

    def parameters(self) -> np.ndarray:
        """The sample as an (N, P) array (the parameters' columns in the layout's order)."""
        return np.stack([self._group[v.name][:] for v in self.layout.parameters], axis=1)

    def _status(self) -> np.ndarray:
        return np.asarray(self._arrays["status"][:])

    def pending(self, retry_failed: bool = False) -> np.ndarray:
        """The indices of the points still to compute, ascending.

        Parameters
        ----------
        retry_failed : bool
            Include the failed points.

        Returns
        -------
        ndarray of int
        """
        status = self._status()
        wanted = (status == PENDING) | ((status == FAILED) if retry_failed else False)
        return np.flatnonzero(wanted)

    def status(self) -> Status:
        """Counts of done, failed and pending points, the first failures and the runs.

        Returns
        -------
        Status
        """
        status = self._status()
        failed = np.flatnonzero(status == FAILED)
        errors: tuple[tuple[int, str], ...] = ()
        if failed.size:
            first = failed[:_ERRORS_SHOWN]
            messages = self._arrays["error"][int(first[0]):int(first[-1]) + 1]
            errors = tuple((int(i), str(messages[i - first[0]])) for i in first)
        seconds = np.asarray(self._arrays["seconds"][:])
        finished = seconds[status != PENDING]
        return Status(total=self.size, done=int(np.count_nonzero(status == DONE)),
                      failed=int(failed.size),
                      pending=int(np.count_nonzero(status == PENDING)), errors=errors,
                      seconds=float(np.nansum(finished)), runs=tuple(self.runs()))

    def runs(self) -> list[dict[str, Any]]:
        """The runs recorded so far, oldest first (read from disk: another process may have
        run the sweep since this store was opened)."""
        group = _zarr().open_group(str(self.path), mode="r", zarr_format=3)
        return list(json.loads(str(group.attrs.get("runs", "[]"))))

    def record_run(self, entry: Mapping[str, Any], index: int | None = None) -> int:
        """Add a run's entry to the ``runs`` attribute, or replace entry ``index``.

        Parameters
        ----------
        entry : mapping
            JSON-serialisable facts about the run (executor, workers, times, outcome).
        index : int, optional
            The entry to replace; default appends.

        Returns
        -------
        int
            The entry's index.
        """
        runs = self.runs()
        if index is None:
            runs.append(dict(entry))
            index = len(runs) - 1
        else:
            runs[index] = dict(entry)
        group = _zarr().open_group(str(self.path), mode="r+", zarr_format=3)
        group.attrs.update({"runs": json.dumps(runs)})
        return index

    @contextlib.contextmanager
    def lock(self, option: str = "directory") -> Iterator[None]:
        """Hold the store's writer lock (an advisory lock on the dataset's folder, freed by
        the system when the process ends, even killed) and clear what an interrupted chunk
        write left (``*.partial`` files, which no reader uses).

        Raises
        ------
        ArgumentError
            When another process holds it (a sweep running on this folder).
        """
        try:
            import fcntl
        except ImportError:  # pragma: no cover - not on Windows: no lock there
            yield
            return
        fd = os.open(self.path, os.O_RDONLY)
        try:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                raise ArgumentError(Problem(option, str(self.directory), (
                    "is being computed by another process; wait for it to end or stop "
                    "it first"))) from None
            for leftover in self.path.rglob("*.partial"):
                leftover.unlink(missing_ok=True)
            yield
        finally:
            os.close(fd)  # frees the lock

    def _block_range(self, indices: np.ndarray) -> tuple[int, int]:
        if indices.ndim != 1 or indices.size == 0:
            raise ValueError("a block needs at least one point")
        start = int(indices[0]) // self.block * self.block
        stop = min(start + self.block, self.size)
        if (int(indices[0]) < 0 or int(indices[-1]) >= stop
                or np.any(np.diff(indices) <= 0)):
            raise ValueError(f"points {indices.tolist()} are not ascending points of one block "
                             f"of {self.block}")
        return start, stop

    def write_block(self, indices: Sequence[int] | np.ndarray,
                    results: Sequence[PointResult]) -> tuple[int, int]:
        """Write the results of points of one block, as whole chunks: measures, ``error`` and
        ``seconds`` first, ``status`` last.

        A point whose values do not fit the layout (an unknown measure, a wrong shape) is
        written as failed, saying why; a measure it does not return stays NaN. When
        ``indices`` is not the whole block, the block's other points keep what they had.

        Parameters
        ----------
        indices : sequence of int
            Ascending point indices, all in one block.
        results : sequence of PointResult
            One per index.

        Returns
        -------
        (int, int)
            How many of the points were written done and how many failed.
        """
        idx = np.asarray(indices, dtype=np.int64)
        if len(results) != idx.size:
            raise ValueError(f"{idx.size} points but {len(results)} results")
        start, stop = self._block_range(idx)
        whole = idx.size == stop - start
        local = idx - start
        if whole:
            chunks = self._fresh(stop - start)
        else:
            chunks = self._read(start, stop)
        done = failed = 0
        for k, result in zip(local, results, strict=True):
            message = result.message or self._misfit(result.values)
            if not whole:  # a row read from disk: cleared first (fresh rows are NaN)
                for name in self._shapes:
                    chunks[name][k] = np.nan
            if not message:
                for name, value in result.values.items():
                    chunks[name][k] = value
            chunks["error"][k] = message
            chunks["seconds"][k] = result.seconds
            chunks["status"][k] = FAILED if message else DONE
            failed += bool(message)
            done += not message
        self._write(start, stop, chunks)
        return done, failed

    def _misfit(self, values: Mapping[str, np.ndarray]) -> str:
        """Why ``values`` cannot be stored ("" when they can)."""
        for name, value in values.items():
            shape = self._shapes.get(name)
            if shape is None:
                return (f"the point function returned {name!r}, which is not a measure of this "
                        f"sweep (its measures: {', '.join(self._shapes)})")
            if np.shape(value) != shape:
                dims = next(v.dims for v in self.layout.measures if v.name == name)
                return (f"the point function returned {name!r} with shape {np.shape(value)}; "
                        f"this sweep stores shape {shape} per point"
                        + (f" (dimensions {', '.join(dims)})" if dims else ""))
        return ""

    def _fresh(self, length: int) -> dict[str, np.ndarray]:
        chunks = {v.name: np.full((length, *self.layout.shape(v)), np.nan)
                  for v in self.layout.measures}
        chunks["error"] = np.full(length, "", dtype=object)
        chunks["seconds"] = np.full(length, np.nan)
        chunks["status"] = np.zeros(length, dtype=np.int8)
        return chunks

    def _concurrent(self) -> bool:
        """Whether zarr's asynchronous arrays are reachable: they are zarr 3's internals
        (``Array._async_array``, ``zarr.core.sync``), so another version falls back to the
        public, one-variable-at-a-time access, with the same result."""
        try:
            from zarr.core.sync import sync  # noqa: F401
        except ImportError:
            return False
        return all(hasattr(a, "_async_array") for a in self._arrays.values())

    def _read(self, start: int, stop: int) -> dict[str, np.ndarray]:
        if not self._concurrent():
            chunks = {name: np.array(arr[start:stop]) for name, arr in self._arrays.items()}
            chunks["error"] = chunks["error"].astype(object)
            return chunks
        from zarr.core.sync import sync

        async def read() -> list[Any]:
            import asyncio

            return list(await asyncio.gather(*[
                arr._async_array.getitem(slice(start, stop)) for arr in self._arrays.values()]))

        found = sync(read())
        chunks = {name: np.array(value) for name, value in zip(self._arrays, found,
                                                               strict=True)}
        chunks["error"] = chunks["error"].astype(object)
        return chunks

    def _write(self, start: int, stop: int, chunks: Mapping[str, np.ndarray]) -> None:
        # All of a block's chunks but status at once (one round trip through zarr's event
        # loop instead of one per variable: half the time), then status once they are on disk.
        if not self._concurrent():
            for name, arr in self._arrays.items():
                if name != "status":
                    arr[start:stop] = chunks[name]
            self._arrays["status"][start:stop] = chunks["status"]
            return
        from zarr.core.sync import sync

        async def write() -> None:
            import asyncio

            await asyncio.gather(*[arr._async_array.setitem(slice(start, stop), chunks[name])
                                   for name, arr in self._arrays.items() if name != "status"])
            await self._arrays["status"]._async_array.setitem(slice(start, stop),
                                                              chunks["status"])

        sync(write())
