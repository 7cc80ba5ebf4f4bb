"""Spectra of accelerometer signals: amplitude spectrum and Welch PSD.

Every function has the scipy.signal shape ``f(x, fs, ..., axis=-1)``, checks its arguments first and
raises :class:`diagnostics.errors.InputError` (a ``ValueError``) naming the parameter, the allowed range
and the value given. Transforms are padded to a fast FFT length (:func:`scipy.fft.next_fast_len`), so
odd and prime record lengths cost no more than their neighbours.

Conventions (used by :mod:`diagnostics.envelope` and :mod:`diagnostics.harmonics` too):

* The *amplitude spectrum* is single-sided and corrected for the window's coherent gain, so a
  stationary tone ``a·cos(2π f0 t)`` whose frequency falls on a bin shows a peak of height ``a``
  (in the signal's unit). Off-bin tones lose at most the window's scalloping loss (1.42 dB for Hann);
  zero-padding (``nfft``) reduces that.
* The PSD is one-sided [unit²/Hz] (scipy's ``scaling="density"``).
"""
from __future__ import annotations

import functools

import numpy as np
from . import _fft as sfft

from .errors import InputError, check_range

__all__ = ["amplitude_spectrum", "welch_psd", "strongest_lines", "check_signal", "check_fs"]


def check_fs(fs) -> float:
    """Validate a sampling rate ``fs`` [Hz] (0 < fs <= 10 MHz) and return it as a float."""
    if isinstance(fs, bool) or not np.isscalar(fs):
        raise InputError(f"fs must be a positive number of Hz, got {fs!r}")
    return check_range("fs", fs, 0, 1e7, low_open=True, unit="Hz")


def check_signal(x, axis=-1, *, name="x", min_samples=8) -> np.ndarray:
    """Return ``x`` as a float64 array after checking it is finite and long enough along ``axis``.

    Raises :class:`InputError` for non-numeric input, a bad axis, fewer than ``min_samples`` samples
    along ``axis``, or NaN/inf values (with the count of bad samples).
    """
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a numeric array, got {type(x).__name__}") from None
    if a.ndim == 0:
        raise InputError(f"{name} must have at least one dimension, got a scalar")
    if not isinstance(axis, (int, np.integer)) or not -a.ndim <= axis < a.ndim:
        raise InputError(f"axis must be an integer in [{-a.ndim}, {a.ndim - 1}], got {axis!r}")
    n = a.shape[axis]
    if n < min_samples:
        raise InputError(f"{name} must have at least {min_samples} samples along axis {axis}, got {n}")
    bad = ~np.isfinite(a)
    if bad.any():
        raise InputError(f"{name} must be finite, got {int(bad.sum())} NaN/inf samples")
    return a


def _get_window(window, n):
    """``scipy.signal.get_window(window, n, fftbins=True)``; the periodic Hann window is computed here so
    that the common path never imports :mod:`scipy.signal` (whose import costs more than an analysis)."""
    if isinstance(window, str) and window.lower() in ("hann", "hanning"):
        if n == 1:
            return np.ones(1)
        # scipy's general_cosine, periodic form, bit-identical (0.5 + 0.5 cos), computed in one array
        w = np.linspace(-np.pi, np.pi, n + 1)
        np.cos(w, out=w)
        w *= 0.5
        w += 0.5
        return w[:-1]
    if isinstance(window, str) and window.lower() in ("boxcar", "rect", "rectangular", "ones"):
        return np.ones(n)
    import scipy.signal as ss

    return ss.get_window(window, n, fftbins=True)


@functools.lru_cache(maxsize=16)
def _cached_window(window, n):
    w = _get_window(window, n)
    w.flags.writeable = False
    return w


#: windows longer than this are computed per call, not cached (one of a 60 s record at 51.2 kHz is 25 MB)
_CACHE_MAX = 1 << 17


def _window(window, n) -> np.ndarray:
    try:
        if n > _CACHE_MAX:
            hash(window)  # the same errors as the cached path
            return _get_window(window, n)
        return _cached_window(window, n)
    except TypeError:  # unhashable specification: no cache
        try:
            return _get_window(window, n)
        except (ValueError, TypeError) as exc:
            raise InputError(f"window must be a scipy.signal window name, got {window!r} ({exc})") from None
    except ValueError as exc:
        raise InputError(f"window must be a scipy.signal window name, got {window!r} ({exc})") from None


def amplitude_spectrum(x, fs, *, window="hann", nfft=None, detrend="constant", axis=-1):
    """Single-sided amplitude spectrum, corrected for the window's coherent gain.

    Parameters
    ----------
    x : array_like
        Signal [any unit U], finite; the transform runs along ``axis``; leading axes are batch axes
        (e.g. windows × samples).
    fs : float
        Sampling rate [Hz].
    window : str or tuple
        Any :func:`scipy.signal.get_window` specification; ``"boxcar"`` for none.
    nfft : int, optional
        FFT length (>= number of samples); default the next fast FFT length above the record length.
    detrend : {"constant", None}
        Remove the mean before transforming (default) or not.
    axis : int
        Time axis.

    Returns
    -------
    f : ndarray, shape (nfft//2 + 1,)
        Frequencies [Hz].
    amplitude : ndarray
        Peak amplitudes [U]; ``axis`` now indexes ``f``.
    """
    fs = check_fs(fs)
    a = check_signal(x, axis)
    a = np.moveaxis(a, axis, -1)
    n = a.shape[-1]
    if nfft is None:
        nfft = sfft.next_fast_len(n, real=True)
    elif isinstance(nfft, bool) or not isinstance(nfft, (int, np.integer)) or nfft < n:
        raise InputError(f"nfft must be an integer >= the number of samples ({n}), got {nfft!r}")
    if detrend == "constant":
        a = a - a.mean(axis=-1, keepdims=True)
    elif detrend is not None:
        raise InputError(f"detrend must be 'constant' or None, got {detrend!r}")
    else:
        a = a.copy()
    w = _window(window, n)
    w_sum = w.sum()
    a *= w
    del w
    spec = sfft.rfft(a, n=int(nfft), axis=-1)
    del a
    spec = np.abs(spec)
    spec *= 2.0 / w_sum
    spec[..., 0] *= 0.5
    if nfft % 2 == 0:
        spec[..., -1] *= 0.5
    f = sfft.rfftfreq(int(nfft), 1.0 / fs)
    return f, np.moveaxis(spec, -1, axis)


def welch_psd(x, fs, *, segment_s=None, nperseg=None, overlap=0.5, window="hann", axis=-1):
    """One-sided Welch power spectral density [U²/Hz] (wraps :func:`scipy.signal.welch`).

    Parameters
    ----------
    x : array_like
        Signal [U].
    fs : float
        Sampling rate [Hz].
    segment_s : float, optional
        Segment length [s]; alternative to ``nperseg``. Default: 1/8 of the record, at least 64
        samples, rounded up to a fast FFT length.
    nperseg : int, optional
        Segment length [samples], 8 <= nperseg <= record length.
    overlap : float
        Fractional overlap in [0, 0.95].
    window : str or tuple
        Window specification.
    axis : int
        Time axis.

    Returns
    -------
    f : ndarray
        Frequencies [Hz].
    psd : ndarray
        PSD [U²/Hz]; ``axis`` indexes ``f``. Its integral over ``f`` is the signal's variance.
    """
    fs = check_fs(fs)
    a = check_signal(x, axis)
    n = a.shape[axis]
    if nperseg is not None and segment_s is not None:
        raise InputError("give segment_s or nperseg, not both")
    if segment_s is not None:
        seg = check_range("segment_s", segment_s, 8.0 / fs, n / fs, unit="s")
        nperseg = int(round(seg * fs))
    if nperseg is None:
        nperseg = min(n, sfft.next_fast_len(max(64, n // 8), real=True))
    if isinstance(nperseg, bool) or not isinstance(nperseg, (int, np.integer)) or not 8 <= nperseg <= n:
        raise InputError(f"nperseg must be an integer in [8, {n}], got {nperseg!r}")
    ov = check_range("overlap", overlap, 0.0, 0.95)
    noverlap = int(round(ov * nperseg))
    nfft = sfft.next_fast_len(int(nperseg), real=True)
    import scipy.signal as ss

    f, p = ss.welch(a, fs=fs, window=_window(window, int(nperseg)), nperseg=int(nperseg), noverlap=noverlap,
                    nfft=nfft, detrend="constant", scaling="density", axis=axis)
    return f, p


def strongest_lines(f, amplitude, n_lines=3, *, f_min_hz=1.0, min_separation_bins=3):
    """The ``n_lines`` largest local maxima of a one-dimensional spectrum, strongest first.

    Parameters
    ----------
    f : array_like
        Frequencies [Hz], ascending, evenly spaced (as :func:`amplitude_spectrum` returns them).
    amplitude : array_like
        Spectrum on ``f`` [any unit U].
    n_lines : int
        How many lines to return (fewer when the spectrum has fewer maxima).
    f_min_hz : float
        Maxima below this frequency [Hz] are ignored (DC and the window's main lobe).
    min_separation_bins : int
        A maximum within this many bins of a stronger line already taken is skipped (window side lobes).

    Returns
    -------
    list of (float, float)
        ``(frequency [Hz], amplitude [U])`` pairs.
    """
    f = np.asarray(f, dtype=float)
    a = np.asarray(amplitude, dtype=float)
    if f.ndim != 1 or a.shape != f.shape:
        raise InputError(f"f and amplitude must be 1-D of one length, got shapes {f.shape} and {a.shape}")
    if a.size < 3:
        return []
    peaks = np.flatnonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:])) + 1
    peaks = peaks[f[peaks] >= f_min_hz]
    taken = []
    for i in peaks[np.argsort(a[peaks], kind="stable")[::-1]]:
        if all(abs(int(i) - j) > min_separation_bins for j in taken):
            taken.append(int(i))
        if len(taken) == n_lines:
            break
    return [(float(f[i]), float(a[i])) for i in taken]
