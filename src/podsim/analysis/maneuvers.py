"""Maneuver profiles a(t): cruise, constant, linear, jerk-limited S-curve, tabulated (MODEL.md §9).

Every profile here is piecewise linear in time, so it is stored the same way: knots t_k with the
acceleration just before and just after each knot (a jump is a knot whose two values differ) and
straight lines between knots. a(t) = 0 before the first knot and after the last. From that one
form each profile knows its own a(t), the speed change v(t) = int_0^t a and distance s(t), its
mean over [0, T], its peak, its largest jerk and its breakpoints - which the exact time solver
needs, because the matrix exponential with first-order hold is exact on straight pieces.

Sign: a > 0 accelerates the pod forwards (+x); braking is the same profile with a < 0.

Bad parameters (a negative mean, a jerk too low for the mean, an unreadable CSV file) raise
:class:`~podsim.core.errors.ArgumentError` naming the parameter, the value and the rule.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from podsim.core.constants import G0
from podsim.core.errors import ArgumentError, Problem
from podsim.core.units import parse_quantity

KINDS = ("cruise", "constant", "linear", "scurve", "table")

#: Default jerk limit of the S-curve [m/s^3]. The smallest round value above the limit a
#: 0.5 g mean over 10 s allows at all (4 a_mean / T = 1.96 m/s^3, a triangle) that still gives
#: a plateau; its peak, 0.68 g, stays below Hyperloop Alpha's 1 g propulsion limit (eds.md).
DEFAULT_JERK = 2.5


@dataclass(frozen=True)
class ManeuverDefaults:
    """The default maneuver of MODEL.md §9, in one place: a mean acceleration of 0.5 g
    (Hyperloop Alpha's passenger limit) over T = 10 s, simulated to 15 s, S-curves limited to
    :data:`DEFAULT_JERK`."""

    mean_accel: float = 0.5 * G0  # [m/s^2]
    duration: float = 10.0  # [s]
    t_end: float = 15.0  # [s]
    jerk: float = DEFAULT_JERK  # [m/s^3]


#: The default maneuver (see :class:`ManeuverDefaults`).
DEFAULT = ManeuverDefaults()


@dataclass(frozen=True)
class Profile:
    """A piecewise-linear acceleration history.

    Attributes
    ----------
    kind : "cruise" | "constant" | "linear" | "scurve" | "table".
    direction : "accelerating" | "braking" (braking profiles have a <= 0).
    times : knot times [s], non-decreasing, first >= 0.
    before, after : acceleration just before / just after each knot [m/s^2]; ``before[0]`` and
        ``after[-1]`` are 0 (the pod cruises outside the maneuver).
    duration : the maneuver's length T [s] (the last knot).
    settings : what built the profile (mean, jerk limit, source file), for provenance.
    """

    kind: str
    direction: str
    times: np.ndarray
    before: np.ndarray
    after: np.ndarray
    duration: float
    settings: dict[str, Any] = field(default_factory=dict)

    @property
    def name(self) -> str:
        return f"{self.direction}-{self.kind}"

    def accel(self, t: Any, side: str = "right") -> np.ndarray:
        """a(t) [m/s^2]; at a jump ``side="right"`` gives a(t+), ``"left"`` a(t-)."""
        t = np.asarray(t, dtype=float)
        out = np.zeros_like(t)
        for k in range(len(self.times) - 1):
            t0, t1 = self.times[k], self.times[k + 1]
            if t1 <= t0:
                continue
            a0, a1 = self.after[k], self.before[k + 1]
            inside = (t > t0) & (t < t1)
            out = np.where(inside, a0 + (a1 - a0) * (t - t0) / (t1 - t0), out)
        # Values at the knots themselves, by the side asked for.
        values = self.after if side == "right" else self.before
        for k, tk in enumerate(self.times):
            out = np.where(t == tk, values[k], out)
        return out

    def speed(self, t: Any) -> np.ndarray:
        """Speed change v(t) = int_0^t a dt [m/s] (exact: trapezoids of straight pieces)."""
        return self._integral(np.asarray(t, dtype=float), order=1)

    def distance(self, t: Any) -> np.ndarray:
        """Distance s(t) = int_0^t v dt [m] relative to cruising at the initial speed."""
        return self._integral(np.asarray(t, dtype=float), order=2)

    def _integral(self, t: np.ndarray, order: int) -> np.ndarray:
        v = np.zeros_like(t)
        s = np.zeros_like(t)
        v_k = s_k = 0.0
        for k in range(len(self.times) - 1):
            t0, t1 = self.times[k], self.times[k + 1]
            h = t1 - t0
            if h <= 0.0:
                continue
            a0 = self.after[k]
            j = (self.before[k + 1] - a0) / h
            tau = np.clip(t - t0, 0.0, h)
            active = t > t0
            v = np.where(active, v_k + a0 * tau + 0.5 * j * tau**2, v)
            s = np.where(active, s_k + v_k * tau + 0.5 * a0 * tau**2 + j * tau**3 / 6.0, s)
            s_k += v_k * h + 0.5 * a0 * h**2 + j * h**3 / 6.0
            v_k += a0 * h + 0.5 * j * h**2
        if len(self.times):
            after_end = t > self.times[-1]
            s = np.where(after_end, s_k + v_k * (t - self.times[-1]), s)
            v = np.where(after_end, v_k, v)
        return v if order == 1 else s

    @property
    def mean(self) -> float:
        """Mean acceleration over [0, T] [m/s^2]."""
        if self.duration <= 0.0:
            return 0.0
        return float(self.speed(np.array([self.duration]))[0] / self.duration) + 0.0  # no -0

    @property
    def peak(self) -> float:
        """The acceleration of largest magnitude, with its sign [m/s^2]."""
        values = np.concatenate([self.before, self.after])
        return float(values[np.argmax(np.abs(values))]) + 0.0 if values.size else 0.0

    @property
    def jerk(self) -> float:
        """Largest |da/dt| between jumps [m/s^3]; ``inf`` when the profile has a jump."""
        if np.any(np.abs(self.after - self.before) > 0.0):
            return math.inf
        h = np.diff(self.times)
        slopes = [abs(self.before[k + 1] - self.after[k]) / h[k] for k in range(h.size) if h[k] > 0]
        return float(max(slopes, default=0.0))

    def breakpoints(self) -> np.ndarray:
        """Times where a(t) jumps or changes slope [s] (the knots)."""
        return np.unique(self.times)

    def braking(self) -> Profile:
        """The same profile with the sign of a reversed."""
        other = "braking" if self.direction == "accelerating" else "accelerating"
        return replace(self, direction=other, before=-self.before, after=-self.after)

    def describe(self) -> dict[str, Any]:
        """Plain description for results and provenance."""
        return {
            "kind": self.kind, "direction": self.direction, "name": self.name,
            "duration_s": self.duration, "mean_accel_m_s2": self.mean,
            "peak_accel_m_s2": self.peak, "max_jerk_m_s3": self.jerk,
            "breakpoints_s": self.breakpoints().tolist(), **self.settings,
        }


def _profile(kind: str, times: list[float], before: list[float], after: list[float],
             duration: float, braking: bool, **settings: Any) -> Profile:
    p = Profile(kind, "accelerating", np.asarray(times, float), np.asarray(before, float),
                np.asarray(after, float), float(duration), settings)
    return p.braking() if braking else p


def _check(field_name: str, value: float, rule: str, ok: bool) -> None:
    if not ok:
        raise ArgumentError(Problem(field_name, value, rule))


def _check_common(mean: float, duration: float) -> None:
    _check("duration", duration, "must be a finite time > 0 s",
           math.isfinite(duration) and duration > 0.0)
    _check("mean_accel", mean, "must be a finite acceleration >= 0 (braking is set apart, "
           "by the braking flag)", math.isfinite(mean) and mean >= 0.0)


def cruise(duration: float, braking: bool = False) -> Profile:
    """a = 0 throughout (MODEL.md §9): from equilibrium nothing should move (claim 4).

    Parameters
    ----------
    duration : float
        The maneuver's length T [s], > 0.
    braking : bool
        Only labels the profile (the two directions are the same run).

    Returns
    -------
    Profile
        Of kind ``"cruise"``.

    Raises
    ------
    DesignError
        For a duration that is not a finite positive time.

    Examples
    --------
    >>> from podsim import maneuvers
    >>> p = maneuvers.cruise(10.0)
    >>> p.name, float(p.accel(5.0))
    ('accelerating-cruise', 0.0)
    """
    _check_common(0.0, duration)
    return _profile("cruise", [0.0, duration], [0.0, 0.0], [0.0, 0.0], duration, braking)


def constant(mean: float, duration: float, braking: bool = False) -> Profile:
    """a = a_mean for t in [0, T), 0 otherwise: a step on and a step off (MODEL.md §9).

    Parameters
    ----------
    mean : float
        Mean acceleration a_mean [m/s^2], >= 0 (the direction is ``braking``'s).
    duration : float
        The maneuver's length T [s], > 0.
    braking : bool
        Brake: the same profile with a <= 0.

    Returns
    -------
    Profile
        Of kind ``"constant"``.

    Raises
    ------
    DesignError
        For a negative or non-finite mean or a duration that is not a finite positive time.

    Examples
    --------
    >>> from podsim import maneuvers
    >>> p = maneuvers.constant(4.903325, 10.0, braking=True)
    >>> float(p.accel(2.0)), float(p.accel(11.0)), round(p.mean, 6)
    (-4.903325, 0.0, -4.903325)
    """
    _check_common(mean, duration)
    return _profile("constant", [0.0, duration], [0.0, mean], [mean, 0.0], duration, braking)


def linear(mean: float, duration: float, start: float | None = None,
           braking: bool = False) -> Profile:
    """a(t) = a0 + j t on [0, T] with mean a_mean, so j = 2 (a_mean - a0) / T.

    The default a0 = 2 a_mean falls to 0 at T (MODEL.md §9): for a 0.5 g mean the peak is 1 g,
    Hyperloop Alpha's propulsion limit. The profile jumps to a0 at t = 0.

    Parameters
    ----------
    mean : float
        Mean acceleration a_mean [m/s^2], >= 0.
    duration : float
        The maneuver's length T [s], > 0.
    start : float, optional
        a0 [m/s^2], in [0, 2 a_mean] so that a(T) >= 0; default 2 a_mean.
    braking : bool
        Brake: the same profile with a <= 0.

    Returns
    -------
    Profile
        Of kind ``"linear"``.

    Raises
    ------
    DesignError
        For a bad mean, duration or start.

    Examples
    --------
    >>> from podsim import maneuvers
    >>> p = maneuvers.linear(4.903325, 10.0)
    >>> round(float(p.accel(0.0)), 5), round(float(p.accel(5.0)), 6), round(p.mean, 6)
    (9.80665, 4.903325, 4.903325)
    """
    _check_common(mean, duration)
    a0 = 2.0 * mean if start is None else float(start)
    _check("start_accel", a0, "must be a finite acceleration >= 0", math.isfinite(a0) and a0 >= 0)
    a_end = 2.0 * mean - a0
    _check("start_accel", a0, f"must be at most 2 x mean = {2 * mean:g} m/s^2 so that a(T) = "
           f"2 a_mean - a0 stays >= 0 (it would be {a_end:g})", a_end >= -1e-12 * max(1.0, mean))
    return _profile("linear", [0.0, duration], [0.0, max(a_end, 0.0)], [a0, 0.0], duration,
                    braking, start_accel_m_s2=a0)


def scurve(mean: float, duration: float, jerk: float = DEFAULT_JERK,
           braking: bool = False) -> Profile:
    """Jerk-limited trapezoid: a rises at +J to a_p, holds, falls at -J to 0 at T.

    The mean over [0, T] is a_p (T - t_j) / T with t_j = a_p / J, so
    a_p = (J T - sqrt(J^2 T^2 - 4 J a_mean T)) / 2, which needs J >= 4 a_mean / T (then the
    profile is a triangle). Ride-comfort standards limit jerk rather than only acceleration
    (EN 12299); the default J is :data:`DEFAULT_JERK`.

    Parameters
    ----------
    mean : float
        Mean acceleration a_mean [m/s^2], >= 0.
    duration : float
        The maneuver's length T [s], > 0.
    jerk : float
        Jerk limit J [m/s^3], at least 4 a_mean / T.
    braking : bool
        Brake: the same profile with a <= 0.

    Returns
    -------
    Profile
        Of kind ``"scurve"``; its settings hold the plateau a_p.

    Raises
    ------
    DesignError
        For a bad mean or duration, or a jerk too low for the mean.

    Examples
    --------
    >>> from podsim import maneuvers
    >>> p = maneuvers.scurve(4.903325, 10.0, jerk=2.5)
    >>> round(p.peak, 4), round(p.jerk, 9), round(p.mean, 6)
    (6.6977, 2.5, 4.903325)
    """
    _check_common(mean, duration)
    _check("jerk", jerk, "must be a finite jerk > 0 m/s^3", math.isfinite(jerk) and jerk > 0.0)
    need = 4.0 * mean / duration
    _check("jerk", jerk, f"is too low for a mean of {mean:g} m/s^2 over {duration:g} s: it must "
           f"be at least 4 a_mean / T = {need:g} m/s^3", jerk >= need)
    if mean == 0.0:
        return _profile("scurve", [0.0, duration], [0.0, 0.0], [0.0, 0.0], duration, braking,
                        jerk_limit_m_s3=jerk)
    disc = max(jerk**2 * duration**2 - 4.0 * jerk * mean * duration, 0.0)
    a_p = 0.5 * (jerk * duration - math.sqrt(disc))
    t_j = a_p / jerk
    times = [0.0, t_j, duration - t_j, duration]
    values = [0.0, a_p, a_p, 0.0]
    return _profile("scurve", times, values, values, duration, braking, jerk_limit_m_s3=jerk,
                    plateau_accel_m_s2=a_p)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


#: What a CSV profile's header looks like.
HEADER_EXAMPLE = "time [s], accel [m/s^2]"


def _scales(where: str, header: list[str]) -> list[float]:
    """SI factors of the two columns from the header's bracketed units."""
    if all(_is_number(c) for c in header):
        raise ArgumentError(Problem(f"{where}: line 1", header, (
            "must be a header naming each column's unit in brackets, e.g. "
            f"'{HEADER_EXAMPLE}' (a file without one would lose its first row)")))
    if len(header) != 2:
        raise ArgumentError(Problem(f"{where}: header", header,
                                    f"must have two columns: time, accel ('{HEADER_EXAMPLE}')"))
    scales = []
    for col, kind, example in zip(header, ("time", "acceleration"), ("time [s]", "accel [g]"),
                                  strict=True):
        unit = col.split("[", 1)[1].split("]", 1)[0].strip() if "[" in col else ""
        if not unit:
            raise ArgumentError(Problem(f"{where}: header", col, (
                f"must give the column's unit in brackets, e.g. '{example}'")))
        try:
            if kind == "acceleration" and unit == "g":
                scales.append(G0)
            else:
                scales.append(parse_quantity(f"1 {unit}", kind))
        except ValueError as exc:
            raise ArgumentError(Problem(f"{where}: header", col, str(exc))) from None
    return scales


def table(path: Path | str, braking: bool = False) -> Profile:
    """A piecewise-linear profile from a CSV file with a header and two columns: time and
    acceleration, each column's unit in brackets (``time [s], accel [m/s^2]``; ``[g]`` means
    standard gravity). Repeat a time to make a jump. a = 0 before the first and after the
    last row; the duration is the last time.

    Parameters
    ----------
    path : str or path
        The CSV file.
    braking : bool
        Negate the accelerations (the file gives a brake as positive values).

    Returns
    -------
    Profile
        Of kind ``"table"``, with the file as its ``source`` setting.

    Raises
    ------
    ArgumentError
        For a file that cannot be read, a header without units, and rows that are not two
        finite numbers with non-decreasing times from 0 on; the line is named.

    Examples
    --------
    >>> from pathlib import Path
    >>> from podsim import maneuvers
    >>> rows = ["time [s], accel [g]", "0, 0", "1, 0.2", "3, 0.2", "4, 0"]
    >>> _ = Path("brake.csv").write_text(chr(10).join(rows))
    >>> p = maneuvers.table("brake.csv", braking=True)
    >>> p.duration, round(float(p.accel(2.0)), 6)
    (4.0, -1.96133)
    """
    where = str(path)
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            rows = [r for r in csv.reader(fh) if r and any(c.strip() for c in r)]
    except (OSError, UnicodeDecodeError) as exc:
        why = exc.strerror if isinstance(exc, OSError) else "not UTF-8 text"
        raise ArgumentError(Problem("profile", where, f"cannot be read: {why}")) from None
    if not rows:
        raise ArgumentError(Problem("profile", where, f"is empty; it needs a header "
                                    f"('{HEADER_EXAMPLE}') and at least two rows"))
    header, body = rows[0], rows[1:]
    scales = _scales(where, [c.strip() for c in header])
    if len(body) < 2:
        raise ArgumentError(Problem("profile", where, "needs a header row and at least two rows"))
    t: list[float] = []
    a: list[float] = []
    for n, row in enumerate(body, start=2):
        if len(row) != 2:
            raise ArgumentError(Problem(f"{where}: line {n}", row, "must have two values"))
        try:
            t_n, a_n = (float(v) * s for v, s in zip(row, scales, strict=True))
        except ValueError:
            raise ArgumentError(Problem(f"{where}: line {n}", row,
                                      "values must be numbers")) from None
        if not (math.isfinite(t_n) and math.isfinite(a_n)):
            raise ArgumentError(Problem(f"{where}: line {n}", row, "values must be finite"))
        if t and t_n < t[-1]:
            raise ArgumentError(Problem(f"{where}: line {n}", row[0], "times must not decrease"))
        if len(t) >= 2 and t_n == t[-1] == t[-2]:
            raise ArgumentError(Problem(f"{where}: line {n}", row[0], "a time appears 3 times"))
        t.append(t_n)
        a.append(a_n)
    if t[0] < 0.0:
        raise ArgumentError(Problem(f"{where}: line 2", t[0], "times must be >= 0 s"))
    if t[-1] <= t[0]:
        raise ArgumentError(Problem("profile", where, "the times must span a duration > 0"))
    # Collapse repeated times into one knot with a jump.
    times: list[float] = []
    before: list[float] = []
    after: list[float] = []
    for t_n, a_n in zip(t, a, strict=True):
        if times and t_n == times[-1]:
            after[-1] = a_n
        else:
            times.append(t_n)
            before.append(a_n)
            after.append(a_n)
    before[0] = 0.0
    after[-1] = 0.0
    return _profile("table", times, before, after, times[-1], braking, source=where)


#: The named profiles of MODEL.md §9: kind -> builder(mean, duration, braking, jerk).
STANDARD: dict[str, Any] = {
    "cruise": lambda mean, duration, braking, jerk: cruise(duration, braking),
    "constant": lambda mean, duration, braking, jerk: constant(mean, duration, braking),
    "linear": lambda mean, duration, braking, jerk: linear(mean, duration, braking=braking),
    "scurve": lambda mean, duration, braking, jerk: scurve(mean, duration, jerk, braking),
}


def standard(kind: str, mean: float, duration: float, braking: bool = False,
             jerk: float = DEFAULT_JERK) -> Profile:
    """The named profile of MODEL.md §9 (``kind`` a key of :data:`STANDARD`).

    Parameters
    ----------
    kind : {"cruise", "constant", "linear", "scurve"}
        Which profile.
    mean : float
        Mean acceleration a_mean [m/s^2], >= 0.
    duration : float
        The maneuver's length T [s], > 0.
    braking : bool
        Brake: the same profile with a <= 0.
    jerk : float
        The S-curve's jerk limit [m/s^3] (the other profiles do not use it).

    Returns
    -------
    Profile

    Raises
    ------
    ArgumentError
        For an unknown ``kind``.
    DesignError
        For a bad mean, duration or jerk.

    Examples
    --------
    >>> from podsim import maneuvers
    >>> [maneuvers.standard(k, 4.903325, 10.0).name for k in ("constant", "scurve")]
    ['accelerating-constant', 'accelerating-scurve']
    """
    try:
        builder = STANDARD[kind]
    except KeyError:
        raise ArgumentError(Problem("profile", kind, f"must be one of {', '.join(STANDARD)} "
                                  "or a CSV file")) from None
    profile: Profile = builder(mean, duration, braking, jerk)
    return profile


def profile(name: str, *, mean_accel: float | None = None, duration: float | None = None,
            jerk: float | None = None, braking: bool = False) -> Profile:
    """The profile a user asks for: a name of :data:`STANDARD` or the path of a CSV file
    (:func:`table`), with :data:`DEFAULT` for what is not given.

    Parameters
    ----------
    name : str
        ``cruise``, ``constant``, ``linear``, ``scurve``, or a file ending in ``.csv``.
    mean_accel : float, optional
        Mean acceleration over [0, T] [m/s^2], >= 0; default ``DEFAULT.mean_accel``.
    duration : float, optional
        The maneuver's length T [s]; default ``DEFAULT.duration``.
    jerk : float, optional
        The S-curve's jerk limit [m/s^3]; default ``DEFAULT.jerk``.
    braking : bool
        Brake instead of accelerate.

    Returns
    -------
    Profile

    Raises
    ------
    ArgumentError
        For an unknown name, a parameter out of range (naming ``mean_accel``, ``duration``,
        ``jerk``), a CSV file given with ``mean_accel``, ``duration`` or ``jerk`` (the file
        gives a(t) and its length), or a bad CSV file.
    """
    if name not in STANDARD:
        if not name.lower().endswith(".csv"):
            raise ArgumentError(Problem("profile", name, f"must be one of "
                                        f"{', '.join(STANDARD)} or a .csv file"))
        given = [(k, v) for k, v in (("mean_accel", mean_accel), ("duration", duration),
                                     ("jerk", jerk)) if v is not None]
        if given:
            raise ArgumentError([Problem(k, v, "does not apply to a CSV profile (the file "
                                         "gives a(t) and its duration)") for k, v in given])
        return table(Path(name), braking=braking)
    return standard(name, DEFAULT.mean_accel if mean_accel is None else mean_accel,
                    DEFAULT.duration if duration is None else duration, braking,
                    DEFAULT.jerk if jerk is None else jerk)


def unused_settings(kinds: Iterable[str], duration: float, *, jerk: float | None = None,
                    t_end: float | None = None) -> list[Problem]:
    """Settings that the runs of profiles ``kinds`` will ignore or cut short, as warnings.

    Parameters
    ----------
    kinds : iterable of str
        The profiles' kinds (``Profile.kind``: ``scurve``, ``table``, ...).
    duration : float
        The maneuver's length T [s].
    jerk : float, optional
        A jerk limit that was asked for [m/s^3].
    t_end : float, optional
        A simulated time that was asked for [s].

    Returns
    -------
    list of Problem
        One per setting (``jerk``, ``t_end``) with what happens to it; empty when every
        setting takes effect.
    """
    kinds = list(kinds)
    out = []
    if jerk is not None and "scurve" not in kinds:
        out.append(Problem("jerk", jerk, f"is ignored: only the S-curve has a jerk limit, and "
                           f"no scurve profile is run (profiles: {', '.join(kinds)})"))
    if t_end is not None and t_end < duration:
        out.append(Problem("t_end", t_end, f"is shorter than the maneuver ({duration:g} s): "
                           "the run stops before the maneuver ends"))
    return out
