"""The frequency weightings of ISO 8041-1 / ISO 2631-1 (and Wb of ISO 2631-4 / EN 12299).

Each weighting is the product of four analog filters (ISO 8041-1 Formulae (1)-(5)), s = j 2 pi f,
w_i = 2 pi f_i, Q1 = Q2 = 1/sqrt(2)::

    band limit, high-pass  Hh(s) = 1 / (1 + w1 / (Q1 s) + (w1 / s)^2)
    band limit, low-pass   Hl(s) = 1 / (1 + s / (Q2 w2) + (s / w2)^2)
    a-v transition         Ht(s) = K (1 + s / w3) / (1 + s / (Q4 w4) + (s / w4)^2)
    upward step            Hs(s) = (1 + s / (Q5 w5) + (s / w5)^2)
                                   / (1 + s / (Q6 w6) + (s / w6)^2) (w5 / w6)^2
    W(s) = Hh Hl Ht Hs

An infinite f3 drops Ht's numerator factor; infinite f4 drops Ht (K stays); infinite f5 and f6
drop Hs. The weighting factor is |W(j 2 pi f)|.

Parameters (:data:`WEIGHTINGS`, each with its source): the corner frequencies and Q values of
ISO 2631-1 Table 3 / ISO 8041-1 Table 1 as reproduced in public code (several independent
implementations agree); Wb from ISO 2631-4 / ISO 8041-1 (K = 1.024). Checked: these formulae
reproduce the ISO 8041-1:2017 Annex B design-goal factors at the exact band centres
f = 10^(n/10) Hz to the tables' four printed figures for every band of Wk, Wd, Wb, Wc, We, Wj
(n = -10..26) and Wf (n = -17..3) (tests/validation/test_comfort_weightings.py).

Time-domain filtering (:func:`weight`):

* ``"exact"`` (default): the record's FFT times the analog W(j 2 pi f) at each bin, back by
  the inverse FFT. The record is zero-padded to at least twice its length (next power of two),
  so the result is the linear (not circular) response from rest before the first sample, of
  the filter band-limited to fs/2: the gain is exact at every bin below Nyquist, for any fs.
  ``periodic=True`` skips the padding and treats the record as one period of a periodic signal
  (exact for a record of whole periods; no start transient).
* ``"bilinear"``: a causal digital filter (:func:`sos`): the bilinear transform of the analog
  filter with each section's corner frequencies prewarped (w -> 2 fs tan(w / (2 fs))). Its
  gain is within 1 % of |W| at the band centres up to fs/20 (measured at fs = 1 and 2 kHz in
  the tests); above, the 100 Hz band limit is squeezed toward Nyquist, and at fs/5 the gain
  is 13 % (fs = 500 Hz) to 34 % (2 kHz) low, where |W| has fallen below 1.5 % of its peak.
  It needs every finite corner below fs/2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from podsim.comfort import _args
from podsim.core.errors import ArgumentError, Problem

INF = math.inf
#: Q of the band-limiting filters (Butterworth).
Q_BAND = 1.0 / math.sqrt(2.0)

_ISO2631 = ("ISO 2631-1:1997 Table 3 / ISO 8041-1:2017 Table 1 (parameters as reproduced in "
            "public code); checked against ISO 8041-1 Annex B")


@dataclass(frozen=True)
class Weighting:
    """One frequency weighting's parameters (corner frequencies [Hz], Q values, gain K)."""

    name: str
    use: str
    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: float
    q5: float
    f6: float
    q6: float
    k: float
    source: str

    def sections(self, warp: float | None = None) -> list[tuple[np.ndarray, np.ndarray]]:
        """The analog sections (numerator, denominator) as polynomials in s (highest power
        first); with ``warp`` = fs every corner is prewarped for the bilinear transform."""

        def w(f: float) -> float:
            omega = 2.0 * math.pi * f
            return omega if warp is None else 2.0 * warp * math.tan(omega / (2.0 * warp))

        w1, w2 = w(self.f1), w(self.f2)
        out = [(np.array([1.0, 0.0, 0.0]), np.array([1.0, w1 / Q_BAND, w1**2])),
               (np.array([w2**2]), np.array([1.0, w2 / Q_BAND, w2**2]))]
        if math.isfinite(self.f4):
            w4 = w(self.f4)
            num = (np.array([self.k * w4**2 / w(self.f3), self.k * w4**2])
                   if math.isfinite(self.f3) else np.array([self.k * w4**2]))
            out.append((num, np.array([1.0, w4 / self.q4, w4**2])))
        else:
            out.append((np.array([self.k]), np.array([1.0])))
        if math.isfinite(self.f5):
            w5, w6 = w(self.f5), w(self.f6)
            out.append((np.array([1.0, w5 / self.q5, w5**2]),
                        np.array([1.0, w6 / self.q6, w6**2])))
        return out

    def corners(self) -> list[float]:
        """The finite corner frequencies [Hz]."""
        return [f for f in (self.f1, self.f2, self.f3, self.f4, self.f5, self.f6)
                if math.isfinite(f)]


#: The weightings by name.
WEIGHTINGS: dict[str, Weighting] = {w.name: w for w in (
    Weighting("Wk", "vertical (z), seat surface, ISO 2631-1", 0.4, 100.0, 12.5, 12.5, 0.63,
              2.37, 0.91, 3.35, 0.91, 1.0, _ISO2631),
    Weighting("Wd", "horizontal (x, y), ISO 2631-1; floor x, y, EN 12299", 0.4, 100.0, 2.0, 2.0,
              0.63, INF, 1.0, INF, 1.0, 1.0, _ISO2631),
    Weighting("Wc", "fore-aft (x) at the seat back, ISO 2631-1", 0.4, 100.0, 8.0, 8.0, 0.63,
              INF, 1.0, INF, 1.0, 1.0, _ISO2631),
    Weighting("We", "rotational, ISO 2631-1", 0.4, 100.0, 1.0, 1.0, 0.63, INF, 1.0, INF, 1.0,
              1.0, _ISO2631),
    Weighting("Wj", "vertical (x) at the head, recumbent, ISO 2631-1", 0.4, 100.0, INF, INF,
              1.0, 3.75, 0.91, 5.32, 0.91, 1.0, _ISO2631),
    Weighting("Wf", "vertical (z), motion sickness, ISO 2631-1", 0.08, 0.63, INF, 0.25, 0.86,
              0.0625, 0.80, 0.10, 0.80, 1.0, _ISO2631),
    Weighting("Wb", "vertical (z), rail vehicles, ISO 2631-4 / EN 12299", 0.4, 100.0, 16.0,
              16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 1.024,
              "ISO 2631-4:2001 / ISO 8041-1:2017 Table 1 (K = 1.024; parameters as reproduced "
              "in public code); checked against ISO 8041-1 Annex B"),
)}


def get(name: Any) -> Weighting:
    """The weighting called ``name`` (a key of :data:`WEIGHTINGS`).

    Parameters
    ----------
    name : str
        ``"Wk"``, ``"Wd"``, ``"Wb"``, ``"Wc"``, ``"We"``, ``"Wj"`` or ``"Wf"``.

    Returns
    -------
    Weighting

    Raises
    ------
    ArgumentError
        For a name that is not a known weighting.
    """
    if not isinstance(name, str) or name not in WEIGHTINGS:
        raise ArgumentError(Problem("weighting", name, "is not a weighting; known: "
                                    + ", ".join(WEIGHTINGS)))
    return WEIGHTINGS[name]


def response(name: str, f: Any) -> np.ndarray:
    """The complex weighting W(j 2 pi f) (module docstring).

    Parameters
    ----------
    name : str
        The weighting (:data:`WEIGHTINGS`).
    f : array_like
        Frequencies [Hz], finite and >= 0.

    Returns
    -------
    numpy.ndarray of complex
        W at each frequency (same shape as ``f``); W(0) = 0.

    Raises
    ------
    ArgumentError
        For an unknown weighting or a negative or non-finite frequency.
    """
    w = get(name)
    freq = _args.frequencies(f)
    s = 2j * math.pi * freq
    out = np.ones(freq.shape, dtype=complex)
    for num, den in w.sections():
        out *= np.polyval(num, s) / np.polyval(den, s)
    return out


def weighting(name: str, f: Any) -> np.ndarray:
    """The weighting factor |W(j 2 pi f)| (module docstring).

    Parameters
    ----------
    name : str
        The weighting (:data:`WEIGHTINGS`).
    f : array_like
        Frequencies [Hz], finite and >= 0.

    Returns
    -------
    numpy.ndarray
        |W| at each frequency (same shape as ``f``).

    Raises
    ------
    ArgumentError
        As :func:`response`.
    """
    return np.abs(response(name, f))


def zpk(name: str) -> tuple[np.ndarray, np.ndarray, float]:
    """The analog filter of a weighting as zeros, poles [rad/s] and gain
    (``scipy.signal.freqs_zpk`` reproduces :func:`response`).

    Parameters
    ----------
    name : str
        The weighting (:data:`WEIGHTINGS`).

    Returns
    -------
    (zeros, poles, gain)

    Raises
    ------
    ArgumentError
        For an unknown weighting.
    """
    return _zpk(get(name).sections())


def _signal() -> Any:
    """scipy.signal, imported on first use: it pulls in scipy.stats, about a second of every
    command's start-up otherwise."""
    from scipy import signal

    return signal


def _zpk(sections: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray, float]:
    zeros, poles, gain = [], [], 1.0
    sps = _signal()
    for num, den in sections:
        z, p, k = sps.tf2zpk(num, den)
        zeros.extend(z)
        poles.extend(p)
        gain *= float(k)
    return np.asarray(zeros, dtype=complex), np.asarray(poles, dtype=complex), gain


def sos(name: str, fs: float) -> np.ndarray:
    """A causal digital filter of a weighting for ``scipy.signal.sosfilt``: the bilinear
    transform of the analog filter, each corner prewarped (module docstring).

    Parameters
    ----------
    name : str
        The weighting (:data:`WEIGHTINGS`).
    fs : float
        Sample rate [Hz]; every finite corner frequency must be below fs/2.

    Returns
    -------
    numpy.ndarray
        Second-order sections, shape (n, 6).

    Raises
    ------
    ArgumentError
        For an unknown weighting, a bad rate or a corner at or above fs/2.
    """
    w = get(name)
    rate = _args.rate(fs)
    top = max(w.corners())
    if top >= rate / 2.0:
        raise ArgumentError(Problem("fs", fs, f"must exceed twice the highest corner of {name} "
                                    f"({top:g} Hz) for the bilinear filter; use the exact "
                                    "method instead"))
    z, p, k = _zpk(w.sections(warp=rate))
    sps = _signal()
    zd, pd, kd = sps.bilinear_zpk(z, p, k, rate)
    return np.asarray(sps.zpk2sos(zd, pd, kd))


#: The methods of :func:`weight`.
METHODS = ("exact", "bilinear")


def weight(name: str, signal: Any, fs: float, method: str = "exact",
           periodic: bool = False) -> np.ndarray:
    """The frequency-weighted time signal (module docstring for the methods).

    Parameters
    ----------
    name : str
        The weighting (:data:`WEIGHTINGS`).
    signal : array_like
        Acceleration samples [m/s^2] on a uniform grid, 1-D, finite.
    fs : float
        Sample rate [Hz].
    method : {"exact", "bilinear"}
        The exact analog gain applied in the frequency domain, or the causal digital filter.
    periodic : bool
        ``"exact"`` only: treat the record as one period (no zero padding).

    Returns
    -------
    numpy.ndarray
        The weighted signal [m/s^2], the same length as ``signal``.

    Raises
    ------
    ArgumentError
        For an unknown weighting or method, a bad rate or a bad signal.
    """
    rate = _args.rate(fs)
    x = _args.signal(signal)
    if method not in METHODS:
        raise ArgumentError(Problem("method", method, "must be one of " + ", ".join(METHODS)))
    if method == "bilinear":
        if periodic:
            raise ArgumentError(Problem("periodic", periodic,
                                        "applies to the exact method only"))
        return np.asarray(_signal().sosfilt(sos(name, rate), x))
    n = x.size if periodic else 1 << math.ceil(math.log2(2 * x.size))
    spectrum = np.fft.rfft(x, n)
    spectrum *= response(name, np.fft.rfftfreq(n, 1.0 / rate))
    return np.fft.irfft(spectrum, n)[: x.size]
