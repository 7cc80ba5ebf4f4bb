"""Condition indicators of an acceleration signal, and the ISO 20816-3 velocity severity zone.

Statistical indicators (all along ``axis``, vectorised over leading axes, e.g. windows × samples):

* ``rms = sqrt(mean(x²))`` of the mean-removed signal [U]
* ``peak = max |x − mean|`` [U]; ``ppv`` = peak-to-peak value ``max x − min x`` [U]
* ``crest_factor = peak / rms`` [-]
* ``kurtosis`` — Pearson's (non-excess) fourth standardised moment, 3 for Gaussian noise, 1.5 for a
  sine, large for impulsive signals (:func:`scipy.stats.kurtosis` with ``fisher=False``) [-]
* ``skewness`` — third standardised moment [-]

Velocity severity (ISO 20816-3:2022, *Mechanical vibration — Measurement and evaluation of machine
vibration — Part 3: Industrial machines with a power rating above 15 kW and operating speeds between
120 r/min and 30 000 r/min*): the broadband r.m.s. vibration velocity on the bearing housing in
10–1000 Hz (2–1000 Hz for machines running below 600 r/min) [mm/s], obtained here from acceleration
by integration in the frequency domain (``V(f) = A(f)/(j2πf)``, Parseval sum over the band). The
zone boundaries are those of ISO 20816-3:2022 Annex A, **Table A.1** (group 1: large machines,
300 kW–50 MW, or electrical machines with shaft height ≥ 315 mm) and **Table A.2** (group 2:
medium machines, 15–300 kW, or shaft height 160–315 mm), each for rigid and flexible support
(unchanged from ISO 10816-3:2009 Tables A.1/A.2):

============  ========  ====  ====  ====
group         support    A/B   B/C   C/D   [mm/s r.m.s.]
============  ========  ====  ====  ====
1             rigid      2.3   4.5   7.1
1             flexible   3.5   7.1  11.0
2             rigid      1.4   2.8   4.5
2             flexible   2.3   4.5   7.1
============  ========  ====  ====  ====

Zone A: newly commissioned machines; B: unrestricted long-term operation; C: restricted operation;
D: vibration severe enough to cause damage.
"""
from __future__ import annotations

import numpy as np
from . import _fft as sfft

from .errors import InputError, check_range
from .spectra import check_fs, check_signal

__all__ = [
    "rms",
    "peak",
    "peak_to_peak",
    "crest_factor",
    "kurtosis",
    "skewness",
    "time_indicators",
    "velocity_rms",
    "iso20816_zone",
    "ISO20816_3_BOUNDARIES_MM_S",
    "STANDARD_GRAVITY",
]

#: m/s² per g (CGPM 1901)
STANDARD_GRAVITY = 9.80665

#: (group, support) -> (A/B, B/C, C/D) boundaries [mm/s r.m.s.], ISO 20816-3:2022 Tables A.1 and A.2
ISO20816_3_BOUNDARIES_MM_S = {
    (1, "rigid"): (2.3, 4.5, 7.1),
    (1, "flexible"): (3.5, 7.1, 11.0),
    (2, "rigid"): (1.4, 2.8, 4.5),
    (2, "flexible"): (2.3, 4.5, 7.1),
}

_FLAT = 1e-12  # relative standard deviation below which a signal counts as constant
_UNIT_TO_SI = {"m/s^2": 1.0, "m/s2": 1.0, "g": STANDARD_GRAVITY, "mm/s^2": 1e-3}


def _prep(x, axis):
    """The checked signal with time on the last axis. Subnormal samples (|x| < 2.2e-308, a few bits of
    precision at most) are flushed to zero, as DSP hardware does: the scale-free indicators would otherwise
    depend on which of them survive a rescaling."""
    a = np.moveaxis(check_signal(x, axis, min_samples=2), axis, -1)
    sub = (a != 0.0) & (np.abs(a) < np.finfo(np.float64).tiny)
    return np.where(sub, 0.0, a) if sub.any() else a


def rms(x, *, axis=-1):
    """Root-mean-square of the mean-removed signal [U]."""
    a = _prep(x, axis)
    return np.sqrt(np.var(a, axis=-1))


def peak(x, *, axis=-1):
    """Largest absolute deviation from the mean [U]."""
    a = _prep(x, axis)
    return np.max(np.abs(a - a.mean(axis=-1, keepdims=True)), axis=-1)


def peak_to_peak(x, *, axis=-1):
    """Peak-to-peak value (PPV) ``max x − min x`` [U]."""
    a = _prep(x, axis)
    return np.ptp(a, axis=-1)


def crest_factor(x, *, axis=-1):
    """Peak over RMS [-] (0 for a constant signal)."""
    a = _prep(x, axis)
    r = np.sqrt(np.var(a, axis=-1))
    p = np.max(np.abs(a - a.mean(axis=-1, keepdims=True)), axis=-1)
    ok = r > _FLAT * np.max(np.abs(a), axis=-1)  # rounding noise of a constant is not a signal
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(ok, p / np.where(ok, r, 1.0), 0.0)


def _moment_ratio(a, order):
    d = a - a.mean(axis=-1, keepdims=True)
    m2 = np.mean(d * d, axis=-1)
    mk = np.mean(d ** order, axis=-1)
    ok = m2 > _FLAT ** 2  # a is scaled to max |a| = 1: below this it is a constant plus rounding
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(ok, mk / np.where(ok, m2, 1.0) ** (order / 2.0), 0.0)


def kurtosis(x, *, axis=-1):
    """Pearson kurtosis ``m4/m2²`` [-]: 3 for Gaussian noise (0 returned for a constant signal)."""
    a = _prep(x, axis)
    scale = np.max(np.abs(a), axis=-1, keepdims=True)
    a = a / np.where(scale > 0, scale, 1.0)  # scale first: the ratio is scale-free, overflow is not
    return _moment_ratio(a, 4)


def skewness(x, *, axis=-1):
    """Skewness ``m3/m2^1.5`` [-] (0 for a constant signal)."""
    a = _prep(x, axis)
    scale = np.max(np.abs(a), axis=-1, keepdims=True)
    a = a / np.where(scale > 0, scale, 1.0)
    return _moment_ratio(a, 3)


def time_indicators(x, *, axis=-1) -> dict:
    """All statistical indicators at once (one pass over the data, same definitions as the single
    functions): ``rms, peak, ppv, crest_factor, kurtosis, skewness``."""
    a = _prep(x, axis)
    hi, lo = a.max(axis=-1), a.min(axis=-1)
    scale = np.maximum(np.abs(hi), np.abs(lo))
    s = np.where(scale > 0, scale, 1.0)
    d = a / s[..., None]
    d -= d.mean(axis=-1, keepdims=True)
    pk = np.maximum(d.max(axis=-1), -d.min(axis=-1))  # max |d| without an array of |d|
    d2 = d * d
    m2 = d2.mean(axis=-1)
    m3 = np.multiply(d2, d, out=d).mean(axis=-1)  # d is not needed any more: it holds d³
    m4 = np.multiply(d2, d2, out=d2).mean(axis=-1)
    ok = m2 > _FLAT ** 2
    safe = np.where(ok, m2, 1.0)
    r = np.sqrt(m2) * s
    return {
        "rms": r,
        "peak": pk * s,
        "ppv": hi - lo,
        "crest_factor": np.where(ok, pk / np.sqrt(safe), 0.0),
        "kurtosis": np.where(ok, m4 / (safe * safe), 0.0),
        "skewness": np.where(ok, m3 / safe ** 1.5, 0.0),
    }


def _iso_band(shaft_hz, band_hz):
    if band_hz is not None:
        lo, hi = (float(v) for v in band_hz)
        check_range("band_hz[0]", lo, 0.0, None, low_open=True, unit="Hz")
        check_range("band_hz[1]", hi, lo, None, low_open=True, unit="Hz")
        return lo, hi
    if shaft_hz is not None and check_range("shaft_hz", shaft_hz, 0.0, 1e4, low_open=True, unit="Hz") * 60.0 < 600.0:
        return 2.0, 1000.0  # ISO 20816-3 §5.3: below 600 r/min the band starts at 2 Hz
    return 10.0, 1000.0


def velocity_rms(x, fs, *, units="m/s^2", shaft_hz=None, band_hz=None, axis=-1):
    """Broadband r.m.s. vibration velocity [mm/s] from acceleration, ISO 20816-3 band.

    Parameters
    ----------
    x : array_like
        Acceleration in ``units``.
    fs : float
        Sampling rate [Hz]; must exceed twice the band's upper edge.
    units : {"m/s^2", "g", "mm/s^2"}
        Unit of ``x``.
    shaft_hz : float, optional
        Shaft speed [Hz]; below 10 Hz (600 r/min) the band is 2–1000 Hz, else 10–1000 Hz.
    band_hz : (float, float), optional
        Explicit band [Hz] overriding the ISO choice.
    axis : int
        Time axis.

    Returns
    -------
    ndarray
        Velocity r.m.s. in the band [mm/s] (the integration is exact for each spectral line: a tone
        ``A·sin(2πft)`` [m/s²] gives ``A/(2πf√2)·1000`` mm/s).
    """
    fs = check_fs(fs)
    if units not in _UNIT_TO_SI:
        raise InputError(f"units must be one of {sorted(_UNIT_TO_SI)}, got {units!r}")
    lo, hi = _iso_band(shaft_hz, band_hz)
    if fs <= 2.0 * hi:
        raise InputError(f"fs must exceed {2 * hi:g} Hz for a velocity band up to {hi:g} Hz, got {fs:g}")
    a = _prep(x, axis) * _UNIT_TO_SI[units]
    n = a.shape[-1]
    nfft = sfft.next_fast_len(n, real=True)
    spec = sfft.rfft(a - a.mean(axis=-1, keepdims=True), n=nfft, axis=-1)
    f = sfft.rfftfreq(nfft, 1.0 / fs)
    sel = (f >= lo) & (f <= hi)
    if not sel.any():
        raise InputError(f"the record is too short ({n} samples) to resolve the band [{lo:g}, {hi:g}] Hz")
    v = spec[..., sel] / (2j * np.pi * f[sel])
    # Parseval for the zero-padded one-sided spectrum: mean square over the n real samples
    ms = 2.0 * np.sum(np.abs(v) ** 2, axis=-1) / (nfft * n)
    return np.sqrt(ms) * 1e3


def iso20816_zone(velocity_mm_s, *, group=2, support="rigid"):
    """ISO 20816-3 evaluation zone ``"A"``–``"D"`` of a velocity r.m.s. [mm/s].

    Boundaries from ISO 20816-3:2022 Annex A, Table A.1 (group 1) and Table A.2 (group 2); see the
    module docstring. Works element-wise on arrays (returns an array of str) or on a scalar (str).
    """
    if group not in (1, 2):
        raise InputError(f"group must be 1 or 2 (ISO 20816-3 machine group), got {group!r}")
    if support not in ("rigid", "flexible"):
        raise InputError(f"support must be 'rigid' or 'flexible', got {support!r}")
    v = np.asarray(velocity_mm_s, dtype=float)
    if np.any(~np.isfinite(v)) or np.any(v < 0):
        raise InputError(f"velocity_mm_s must be finite and >= 0, got {velocity_mm_s!r}")
    ab, bc, cd = ISO20816_3_BOUNDARIES_MM_S[(group, support)]
    zone = np.where(v < ab, "A", np.where(v < bc, "B", np.where(v < cd, "C", "D")))
    return str(zone) if zone.ndim == 0 else zone
