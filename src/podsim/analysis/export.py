"""Write time responses to NetCDF-4 and CSV: what to keep, and small files.

What a file keeps (``keep``):

* ``"summary"``: no time traces. Per run the measures of :func:`summary` (peak, its time,
  dynamic peak and settling time per DOF; peak velocity and acceleration per DOF; smallest gap
  and its time per gap element; peak force per element; the smallest cushion and magnet gaps
  and the touchdown flag) and the run's provenance: the profile exactly (its knots, in
  ``profile_knots``), its settings, the solver and its settings, the touchdown time and element.
  A few kB per run.
* ``"signals"``: the summary and the traces named in ``signals`` over time (default
  :data:`DEFAULT_SIGNALS`: displacement, gap and the profile's acceleration).
* ``"full"``: the summary and every trace of :data:`TRACES`.

Several runs go in one file along a ``maneuver`` dimension; the run's own attributes (profile,
solver, settings, touchdown, nonlinear flag, ...) become variables along it, so every run keeps
its own values. Attributes that hold JSON are strict JSON: no ``NaN`` or ``Infinity`` (a
non-finite number is written ``null``, as :mod:`podsim.core.jsonsafe` does).

NetCDF-4 (HDF5) through the ``netCDF4`` library, the format's reference implementation, which
every netCDF tool reads: float64 kept as it is (lossless), zlib level :data:`COMPLEVEL`, the
time traces chunked along time (:data:`CHUNK_SAMPLES` samples of one run per chunk, so reading
a window of one run reads only that), byte shuffle on the DOF and profile traces (smooth
signals; it saves ~12 % there) and not on the gap and force traces (the pod's mirror-image
elements repeat values that zlib finds only unshuffled; shuffle costs ~25 % there). No fill
value: NaN (a nonlinear run after its touchdown) is stored as NaN and reads back bit for bit.
CSV is one table per run, units in brackets, floats written with ``repr`` (exact round trip).
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from podsim.core.errors import ArgumentError, MissingDependency, Problem
from podsim.core.files import write_file
from podsim.core.jsonsafe import plain

if TYPE_CHECKING:
    import xarray

#: What a results file keeps (see the module docstring).
KEEP = ("summary", "signals", "full")
#: Every time trace of a run -> the dimension beside ``time`` (None: a single column).
TRACES: dict[str, str | None] = {
    "displacement": "dof", "velocity": "dof", "acceleration": "dof", "quasi_static": "dof",
    "dynamic": "dof", "gap": "gap_element", "force": "element", "profile_accel": None,
    "profile_speed": None,
}
#: The traces ``keep="signals"`` writes unless told otherwise: the motion of every DOF, the gap
#: of every element (the touchdown margins) and the input a(t).
DEFAULT_SIGNALS = ("displacement", "gap", "profile_accel")
#: Per-run attributes, written as variables along ``maneuver`` when runs are combined.
RUN_ATTRS = ("profile", "direction", "mean_accel_m_s2", "duration_s", "solver", "settings",
             "profile_settings", "profile_knots", "nonlinear", "touchdown_time_s",
             "touchdown_element")
#: Attributes whose value is a JSON text.
JSON_ATTRS = ("settings", "profile_settings", "profile_knots", "operating_point", "signals")
_RUN_UNITS = {"mean_accel_m_s2": "m/s^2", "duration_s": "s", "touchdown_time_s": "s"}
#: zlib level. On the study's runs (every trace) 4 gave the smallest file, 38.0 MB; 6 and 9 no
#: smaller at ~10 % more CPU time, 1 a 4 % larger one.
COMPLEVEL = 4
#: Samples per chunk along time: 4096 (4 s at 1 ms), 0.2-0.9 MB per chunk of a 7-DOF run.
CHUNK_SAMPLES = 4096
#: Bytes per value: float64 in NetCDF (before compression); in the CSV typically 21 (``repr``
#: of a float and its separator: 20.6 on average over the study's braking-linear run, at most
#: 25, "-1.2345678901234567e-100,").
NETCDF_BYTES_PER_VALUE = 8
CSV_BYTES_PER_VALUE = 21
CSV_MAX_BYTES_PER_VALUE = 25


def estimate_bytes(n_samples: int, n_signals: int,
                   per_value: int = NETCDF_BYTES_PER_VALUE) -> int:
    """Uncompressed size of ``n_samples`` rows of ``n_signals`` columns.

    Parameters
    ----------
    n_samples : int
        Rows: output times of a run (``t_end / dt + 1``).
    n_signals : int
        Columns per row (:func:`columns` counts them for a model).
    per_value : int
        Bytes per value: :data:`NETCDF_BYTES_PER_VALUE` (float64) or :data:`CSV_BYTES_PER_VALUE`.

    Returns
    -------
    int
        Bytes. An upper bound for NetCDF (compression gives about half on maneuvers, nothing on
        noise-like signals); about right for CSV.

    Raises
    ------
    ArgumentError
        When a count is negative.
    """
    for name, value in (("n_samples", n_samples), ("n_signals", n_signals),
                        ("per_value", per_value)):
        if int(value) < 0:
            raise ArgumentError(Problem(name, value, "must be >= 0"))
    return int(n_samples) * int(n_signals) * int(per_value)


def columns(signals: Sequence[str], n_dof: int, n_gap: int, n_element: int) -> int:
    """Columns per sample of the traces ``signals`` for a model of ``n_dof`` DOFs, ``n_gap``
    gap elements and ``n_element`` elements, time included.

    Parameters
    ----------
    signals : sequence of str
        Names from :data:`TRACES` (``list(TRACES)`` for a full table).
    n_dof, n_gap, n_element : int
        The model's sizes (``model.size``, ``len(model.gap_elements())``,
        ``len(model.elements)``).

    Returns
    -------
    int
        The number of columns, time included.

    Raises
    ------
    ArgumentError
        Naming ``signals`` when a name is not a trace.
    """
    width = {"dof": n_dof, "gap_element": n_gap, "element": n_element, None: 1}
    return 1 + sum(width[TRACES[name]] for name in _signals(signals))


def attr_json(value: Any) -> str:
    """``value`` as strict, compact JSON for an attribute: keys sorted, non-finite numbers
    ``null``, other objects as their ``str``.

    Parameters
    ----------
    value : any
        Plain data (dicts, lists, numbers, strings, NumPy values).

    Returns
    -------
    str
        JSON that ``json.loads`` reads without ``NaN`` or ``Infinity``.
    """
    return json.dumps(plain(value), sort_keys=True, default=str, allow_nan=False)


def _strict(text: str) -> str:
    """A JSON attribute re-encoded strictly (an older run may hold ``NaN`` or ``Infinity``)."""
    return attr_json(json.loads(text))


def _signals(signals: Sequence[str] | None) -> tuple[str, ...]:
    if signals is None:
        return DEFAULT_SIGNALS
    if isinstance(signals, str):
        raise ArgumentError(Problem("signals", signals, "must be a list of trace names, "
                                    f"such as {list(DEFAULT_SIGNALS)}"))
    names = tuple(dict.fromkeys(signals))
    unknown = [s for s in names if s not in TRACES]
    if unknown or not names:
        raise ArgumentError(Problem("signals", list(signals),
                                    f"must name one or more of {', '.join(TRACES)}"))
    return names


def _kept(keep: str, signals: Sequence[str] | None) -> tuple[str, ...]:
    """The traces ``keep`` keeps, checked."""
    if keep not in KEEP:
        raise ArgumentError(Problem("keep", keep, f"must be one of {', '.join(KEEP)}"))
    if signals is not None and keep != "signals":
        raise ArgumentError(Problem("signals", list(signals),
                                    f"chooses traces for keep='signals' only (keep='{keep}')"))
    return {"summary": (), "signals": _signals(signals), "full": tuple(TRACES)}[keep]


def summary(ds: xarray.Dataset) -> xarray.Dataset:
    """One run's summary: its measures and provenance, no time traces.

    Uses :func:`podsim.analysis.measures.measures` for the peak, dynamic peak, settling time
    and the smallest cushion and magnet gaps, so the file says what ``summary.json`` says.
    NaN means: a settling time the run did not reach, a dynamic part that is undefined (a
    nonlinear run where the load has no static balance), a gap kind the design does not have.
    After a touchdown (nonlinear run) the samples are NaN and the touching element's smallest
    gap is the touchdown gap, as in the measures.

    Parameters
    ----------
    ds : xarray.Dataset
        A run from :func:`podsim.analysis.timeresponse.simulate`.

    Returns
    -------
    xarray.Dataset
        Variables along ``dof``, ``gap_element`` and ``element`` and scalars; the run's
        coordinates (without ``time``) and attributes, JSON attributes strict.
    """
    import xarray as xr

    from podsim.analysis.measures import measures
    from podsim.models.nonlinear import TOUCHDOWN_GAP

    found = measures(ds)
    t = ds["time"].values
    keys = [str(d) for d in ds["dof"].values]

    def per_dof(name: str) -> np.ndarray:
        values = getattr(found, name)
        return np.array([np.nan if values[k] is None else values[k] for k in keys], dtype=float)

    q_abs = np.abs(ds["displacement"].values)
    gap = ds["gap"].values
    min_gap = np.fmin.reduce(gap, axis=0) if gap.shape[1] else np.zeros(0)
    names = [str(n) for n in ds["gap_element"].values]
    hit = str(ds.attrs.get("touchdown_element", ""))
    if math.isfinite(float(ds.attrs.get("touchdown_time_s", math.nan))) and hit in names:
        i = names.index(hit)
        min_gap[i] = min(float(min_gap[i]), TOUCHDOWN_GAP)
    dof_units = "the DOF's unit (dof_unit)"
    out = xr.Dataset(
        {
            "peak": ("dof", per_dof("peak"), {"long_name": f"largest |displacement|, in "
                                              f"{dof_units}"}),
            "peak_time": ("dof", t[_argmax(q_abs)], {"units": "s",
                                                    "long_name": "time of the peak"}),
            "dynamic_peak": ("dof", per_dof("dynamic_peak"),
                             {"long_name": f"largest |dynamic part|, in {dof_units}; "
                              "NaN: undefined"}),
            "settling_time": ("dof", per_dof("settling_time"),
                              {"units": "s", "long_name": "time after which the dynamic part "
                               f"stays within {found.settling_fraction:g} of its peak; "
                               "NaN: not settled"}),
            "peak_velocity": ("dof", _peak(ds["velocity"].values),
                              {"long_name": f"largest |velocity|, in {dof_units} per s"}),
            "peak_acceleration": ("dof", _peak(ds["acceleration"].values),
                                  {"long_name": f"largest |acceleration|, in {dof_units} "
                                   "per s^2"}),
            "start_gap": ("gap_element", gap[0] if len(gap) else np.zeros(gap.shape[1]),
                          {"units": "m", "long_name": "gap at the first sample"}),
            "min_gap": ("gap_element", min_gap, {"units": "m", "long_name": "smallest gap"}),
            "min_gap_time": ("gap_element", t[_argmax(-gap)],
                             {"units": "s", "long_name": "time of the smallest gap"}),
            "peak_force": ("element", _peak(ds["force"].values),
                           {"units": "N", "long_name": "largest |force change from static|"}),
            "min_cushion_gap": ((), _nan(found.min_cushion_gap),
                                {"units": "m", "long_name": "smallest gap of any cushion"}),
            "min_magnet_gap": ((), _nan(found.min_magnet_gap),
                               {"units": "m", "long_name": "smallest gap of any magnet array"}),
            "touchdown": ((), bool(found.touchdown),
                          {"long_name": "a gap closes (reaches zero, or the touchdown gap in a "
                           "nonlinear run)"}),
        },
        coords={name: c for name, c in ds.coords.items() if "time" not in c.dims},
        attrs=_clean_attrs(ds.attrs),
    )
    return out


def _peak(values: np.ndarray) -> np.ndarray:
    """max |x| down each column, NaN samples (after a touchdown) left out."""
    if values.shape[0] == 0:
        return np.full(values.shape[1:], np.nan)
    return np.asarray(np.fmax.reduce(np.abs(values), axis=0))


def _argmax(values: np.ndarray) -> np.ndarray:
    """Row of the largest value down each column, NaN samples left out."""
    return np.argmax(np.where(np.isnan(values), -np.inf, values), axis=0)


def _nan(value: float | None) -> float:
    return math.nan if value is None else float(value)


def _clean_attrs(attrs: Mapping[str, Any]) -> dict[str, Any]:
    out = dict(attrs)
    for name in JSON_ATTRS:
        if isinstance(out.get(name), str) and out[name]:
            out[name] = _strict(out[name])
    return out


def select(ds: xarray.Dataset, keep: str = "summary",
           signals: Sequence[str] | None = None) -> xarray.Dataset:
    """One run reduced to what ``keep`` keeps: its :func:`summary`, plus the chosen traces.

    Parameters
    ----------
    ds : xarray.Dataset
        A run from :func:`podsim.analysis.timeresponse.simulate`.
    keep : {"summary", "signals", "full"}
        See the module docstring.
    signals : sequence of str, optional
        The traces for ``keep="signals"`` (names of :data:`TRACES`); default
        :data:`DEFAULT_SIGNALS`.

    Returns
    -------
    xarray.Dataset
        The summary variables, and for ``"signals"``/``"full"`` the traces with ``time``;
        attributes ``keep`` and ``signals`` (a JSON list) say which.

    Raises
    ------
    ArgumentError
        Naming ``keep`` or ``signals`` when they are not one of the choices.
    """
    traces = _kept(keep, signals)
    out = summary(ds)
    if traces:
        out = out.merge(ds[list(traces)], compat="identical", combine_attrs="override")
    out.attrs["keep"] = keep
    out.attrs["signals"] = attr_json(list(traces))
    return out


def combine(runs: Mapping[str, xarray.Dataset]) -> xarray.Dataset:
    """One Dataset of several runs of the same model along a ``maneuver`` dimension.

    The per-run attributes (:data:`RUN_ATTRS`, and any other attribute whose value differs
    between the runs) become variables along ``maneuver``; the others stay attributes.

    Parameters
    ----------
    runs : mapping of str to xarray.Dataset
        Run name -> run (or its :func:`select`); runs with traces need one time grid.

    Returns
    -------
    xarray.Dataset
        The runs along ``maneuver`` (labelled by the names).

    Raises
    ------
    ArgumentError
        When there are no runs, when they have different time grids, or when they are not of
        the same model (different DOFs or elements).
    """
    import xarray as xr

    names = list(runs)
    if not names:
        raise ArgumentError(Problem("runs", {}, "must hold at least one run"))
    first = runs[names[0]]
    for name in names[1:]:
        ds = runs[name]
        if ("time" in ds.dims) != ("time" in first.dims) or (
                "time" in ds.dims and not np.array_equal(ds["time"].values,
                                                         first["time"].values)):
            raise ArgumentError(Problem("runs", name, f"has another time grid than "
                                        f"'{names[0]}'; combine runs of one grid"))
    every = dict.fromkeys(a for ds in runs.values() for a in ds.attrs)
    per_run = [a for a in every if a in RUN_ATTRS or len({_key(runs[n].attrs.get(a))
                                                          for n in names}) > 1]
    parts = []
    for name in names:
        attrs = _clean_attrs(runs[name].attrs)
        extra = {a: ((), attrs.get(a, _missing(runs, a)), _run_attrs(a)) for a in per_run}
        part = runs[name].assign(extra)
        part.attrs = {}
        parts.append(part)
    try:
        out = xr.concat(parts, dim=xr.DataArray(names, dims="maneuver", name="maneuver"),
                        data_vars="all", coords="minimal", compat="equals",
                        join="exact")
    except ValueError as exc:
        raise ArgumentError(Problem("runs", names, "must be runs of one model (the same DOFs "
                                    f"and elements): {exc}")) from None
    out.attrs = {k: v for k, v in _clean_attrs(first.attrs).items() if k not in per_run}
    return out


def _key(value: Any) -> Any:
    """A hashable stand-in for an attribute value (NaN equal to NaN)."""
    if isinstance(value, float | np.floating) and math.isnan(value):
        return "nan"
    if isinstance(value, np.ndarray):
        return tuple(value.tolist())
    return value


def _missing(runs: Mapping[str, Any], attr: str) -> Any:
    """The value a run lacking ``attr`` gets: of the type the other runs have."""
    value = next(ds.attrs[attr] for ds in runs.values() if attr in ds.attrs)
    if isinstance(value, str):
        return ""
    if isinstance(value, bool | np.bool_ | int | np.integer):
        return 0
    return math.nan


def _run_attrs(name: str) -> dict[str, str]:
    attrs = {"long_name": f"the run's {name}"}
    if name in _RUN_UNITS:
        attrs["units"] = _RUN_UNITS[name]
    return attrs


def write_results(runs: Mapping[str, xarray.Dataset] | xarray.Dataset, path: Path,
                  keep: str = "summary", signals: Sequence[str] | None = None) -> Path:
    """Write runs to a compressed NetCDF-4 file, keeping what ``keep`` says.

    Parameters
    ----------
    runs : xarray.Dataset or mapping of str to xarray.Dataset
        One run (written as it is, no ``maneuver`` dimension) or runs by name (combined along
        ``maneuver``, :func:`combine`).
    path : path
        The file; written to a temporary file next to it, then renamed into place.
    keep : {"summary", "signals", "full"}
        What to keep (module docstring): ``"summary"`` a few kB per run; ``"signals"`` the
        summary and the chosen traces; ``"full"`` every trace (about 5 MB per 15 s run of the
        7-DOF model at 1 ms).
    signals : sequence of str, optional
        Traces for ``keep="signals"``; default :data:`DEFAULT_SIGNALS`.

    Returns
    -------
    Path
        ``path``. ``xarray.open_dataset(path)`` reads it back, the values bit for bit.

    Raises
    ------
    ArgumentError
        For a bad ``keep`` or ``signals``, no runs, runs of different grids or models.
    TypeError
        When ``runs`` is neither a Dataset nor a mapping of them.
    MissingDependency
        Without the ``netCDF4`` package.
    OSError
        When ``path`` cannot be written.
    """
    import xarray as xr

    if isinstance(runs, xr.Dataset):
        ds = select(runs, keep, signals)
    elif isinstance(runs, Mapping):
        by_name = cast("Mapping[str, xarray.Dataset]", runs)
        if not by_name:
            raise ArgumentError(Problem("runs", {}, "must hold at least one run"))
        for name, run in by_name.items():
            if not isinstance(run, xr.Dataset):
                raise TypeError(f"run '{name}' is a {type(run).__name__}, not an "
                                "xarray.Dataset")
        ds = combine({name: select(run, keep, signals) for name, run in by_name.items()})
    else:
        raise TypeError(f"expected an xarray.Dataset or a mapping of them, not "
                        f"{type(runs).__name__}")
    try:
        import netCDF4  # noqa: F401
    except ImportError:
        raise MissingDependency("writing results needs the netCDF4 package "
                                "(pip install netCDF4)") from None
    return write_file(path, lambda tmp: ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4",
                                                     encoding=encoding(ds)))


def encoding(ds: xarray.Dataset) -> dict[str, dict[str, Any]]:
    """The NetCDF-4 encoding of every numeric variable: no fill value; for time traces zlib,
    chunks along time and shuffle where it helps (module docstring).

    Parameters
    ----------
    ds : xarray.Dataset
        What :func:`write_results` writes.

    Returns
    -------
    dict
        Variable name -> encoding for ``Dataset.to_netcdf``.
    """
    out: dict[str, dict[str, Any]] = {}
    for name, var in ds.variables.items():
        if var.dtype.kind not in "fiub":
            continue  # strings: variable length, not filtered
        enc: dict[str, Any] = {"_FillValue": None} if var.dtype.kind == "f" else {}
        if "time" in var.dims:
            chunks = tuple(min(CHUNK_SAMPLES, n) if d == "time" else
                           (1 if d == "maneuver" else n) for d, n in zip(var.dims, var.shape,
                                                                        strict=True))
            shuffle = not {"gap_element", "element"} & set(var.dims)
            enc.update(zlib=True, complevel=COMPLEVEL, shuffle=shuffle, chunksizes=chunks)
        out[str(name)] = enc
    return out


def to_netcdf(ds: xarray.Dataset, path: Path) -> Path:
    """Write ``ds`` as it is to ``path`` (NetCDF-3, float64, uncompressed: about 11 MB per 15 s
    7-DOF run) through a temporary file. :func:`write_results` writes smaller files; this one
    needs nothing beyond scipy to read.

    Parameters
    ----------
    ds : xarray.Dataset
        A run, or runs from :func:`combine`.
    path : path
        The file.

    Returns
    -------
    Path
        ``path``.
    """
    return write_file(path, lambda tmp: ds.to_netcdf(tmp, engine="scipy"))


#: CSV column of each trace: (name suffix, unit suffix) after the DOF's name and unit.
_DOF_COLUMNS = {"displacement": ("", ""), "velocity": ("_velocity", "/s"),
                "acceleration": ("_acceleration", "/s^2"),
                "quasi_static": ("_quasi_static", ""), "dynamic": ("_dynamic", "")}


def csv_text(ds: xarray.Dataset, keep: str = "full",
             signals: Sequence[str] | None = None) -> str:
    """One run as CSV.

    ``"signals"`` and ``"full"``: one wide table, a row per sample: time, then the chosen traces
    in the order time, profile_accel, profile_speed, every DOF (its displacement, velocity,
    acceleration, quasi-static and dynamic parts), every gap, every element force; units in
    brackets in the header. ``"summary"``: a long table ``quantity,item,unit,value`` with the
    measures of :func:`summary` (an empty value: none, such as a settling time not reached)
    and the run's profile, solver and design.

    Parameters
    ----------
    ds : xarray.Dataset
        A run from :func:`podsim.analysis.timeresponse.simulate`.
    keep : {"summary", "signals", "full"}
        What to keep; default ``"full"`` (every trace: about 22 MB for a 15 s 7-DOF run at
        1 ms, :func:`estimate_bytes` with :data:`CSV_BYTES_PER_VALUE`).
    signals : sequence of str, optional
        Traces for ``keep="signals"``; default :data:`DEFAULT_SIGNALS`.

    Returns
    -------
    str
        The CSV text; floats written with ``repr``, which reads back exactly.

    Raises
    ------
    ArgumentError
        Naming ``keep`` or ``signals`` when they are not one of the choices.
    """
    traces = _kept(keep, signals)
    if keep == "summary":
        return _summary_csv(summary(ds))
    columns_: list[tuple[str, np.ndarray]] = [("time [s]", ds["time"].values)]
    for name, unit in (("profile_accel", "m/s^2"), ("profile_speed", "m/s")):
        if name in traces:
            columns_.append((f"{name} [{unit}]", ds[name].values))
    dof_vars = [v for v in _DOF_COLUMNS if v in traces]
    for i, (dof, unit) in enumerate(zip(ds["dof"].values, ds["dof_unit"].values, strict=True)):
        for var in dof_vars:
            suffix, per = _DOF_COLUMNS[var]
            columns_.append((f"{dof}{suffix} [{unit}{per}]", ds[var].values[:, i]))
    for var, coord, unit in (("gap", "gap_element", "m"), ("force", "element", "N")):
        if var in traces:
            for i, name in enumerate(ds[coord].values):
                columns_.append((f"{var}_{name} [{unit}]", ds[var].values[:, i]))
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow([c[0] for c in columns_])
    data = np.column_stack([c[1] for c in columns_]).tolist()
    buf.write("".join(",".join(map(repr, row)) + "\n" for row in data))
    return buf.getvalue()


def _summary_csv(s: xarray.Dataset) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(["quantity", "item", "unit", "value"])
    for attr in ("design", "design_sha256", "model", "profile", "direction", "solver",
                 "touchdown_element", "profile_knots"):
        writer.writerow(["run", attr, "", s.attrs.get(attr, "")])
    dof_units = [str(u) for u in s["dof_unit"].values]
    per = {"peak_velocity": "/s", "peak_acceleration": "/s^2"}
    for name, var in s.data_vars.items():
        if var.dims == ("dof",):
            items = [str(d) for d in s["dof"].values]
            units = [var.attrs.get("units", u + per.get(str(name), "")) for u in dof_units]
        elif var.dims:
            items = [str(e) for e in s[var.dims[0]].values]
            units = [var.attrs.get("units", "")] * len(items)
        else:
            items, units = [""], [var.attrs.get("units", "")]
        for item, unit, value in zip(items, units, np.atleast_1d(var.values).tolist(),
                                     strict=True):
            writer.writerow([name, item, unit, _cell(value)])
    return buf.getvalue()


def _cell(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    f = float(value)
    return repr(f) if math.isfinite(f) else ""
