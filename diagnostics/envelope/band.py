"""One band of a record: the edge taper, the ideal FFT band-pass and its complex and squared envelopes,
and the spectral kurtosis of that envelope (Antoni & Randall 2006).

Every function here works on the rfft of the tapered record (``_band_*``: last axis, a fast FFT length
``nfft`` of an ``n``-sample record); long arrays are worked through in pieces of :data:`_CHUNK` samples.
"""
from __future__ import annotations

import math

import numpy as np
from .. import _fft as sfft

from ..errors import InputError, check_range
from ..spectra import check_fs, check_signal

__all__ = ["squared_envelope", "band_kurtosis"]

#: samples per step of the loops that work through long arrays in pieces (bounded temporaries)
_CHUNK = 1 << 16


def _tapered(a, fraction=0.005):
    """Mean-removed copy of ``a`` (last axis) with raised-cosine ramps over ``fraction`` of each end.

    The FFT treats a record as periodic; the jump between its last and first sample (and the jump to
    the zero padding) is a broadband impulse that dominates the high-frequency, low-level bands of a
    kurtogram or a prewhitened signal. Short ramps remove it at a negligible loss of data.
    """
    n = a.shape[-1]
    r = max(4, int(round(fraction * n)))
    r = min(r, n // 4)
    out = a - a.mean(axis=-1, keepdims=True)
    if r > 0:
        ramp = 0.5 - 0.5 * np.cos(np.pi * (np.arange(r) + 0.5) / r)
        out[..., :r] *= ramp
        out[..., n - r:] *= ramp[::-1]
    return out


def _check_band(band, fs):
    if band is None:
        return 0.0, fs / 2.0
    try:
        lo, hi = (float(v) for v in band)
    except (TypeError, ValueError):
        raise InputError(f"band must be a pair (low_hz, high_hz), got {band!r}") from None
    check_range("band[0]", lo, 0.0, fs / 2.0, unit="Hz")
    check_range("band[1]", hi, lo, fs / 2.0, low_open=True, unit="Hz")
    return lo, hi


def _abs_max(band):
    """``np.max(np.abs(band), axis=-1, keepdims=True)`` in pieces of :data:`_CHUNK` samples."""
    peak = None
    for s in range(0, band.shape[-1], _CHUNK):
        part = np.max(np.abs(band[..., s:s + _CHUNK]), axis=-1, keepdims=True)
        peak = part if peak is None else np.maximum(peak, part)
    return peak


def _band_block(spec, nfft, n, fs, lo, hi):
    """The complex envelope of band ``[lo, hi]`` divided by its spectral peak, in single precision.

    Returns ``(c, peak, rate, valid)``: ``c`` (complex64, the whole zero-padded block, transformed in
    place), the band's peak magnitude ``peak`` (float64, keepdims), the envelope's sampling rate [Hz]
    and the number of samples that correspond to real data.
    """
    df = fs / nfft
    k0 = int(math.floor(lo / df))
    k1 = min(int(math.ceil(hi / df)), spec.shape[-1] - 1)
    k0 = max(k0, 1)  # drop DC (mean removed anyway)
    if k1 < k0:
        raise InputError(f"band [{lo:g}, {hi:g}] Hz is narrower than one frequency bin ({df:g} Hz)")
    m = k1 - k0 + 1
    # |c|^2 holds frequencies up to the band width m*df; its sampling rate must exceed 2*m*df
    length = sfft.next_fast_len(2 * m + 2, real=True)  # real-fast, so the SES keeps the record's resolution
    block = np.zeros(spec.shape[:-1] + (length,), dtype=np.complex64)
    band = spec[..., k0:k1 + 1]
    # single precision: the SES spans < 100 dB, float32 resolves ~140 dB; the result is float64. The band
    # is normalised by its peak first so float32's exponent range (subnormals below 1e-38) never bites:
    # the envelope is then exactly proportional to the signal at any scale. A band whose peak is below the
    # smallest normal float64 (2.2e-308) holds only subnormal values with a few bits of precision: it is
    # flushed to zero (as DSP hardware does), so the result stays scale-covariant.
    peak = _abs_max(band)
    normal = peak >= np.finfo(np.float64).tiny
    peak = np.where(normal, peak, 1.0)
    # divided in double precision and rounded into the block (no double-precision copy of the band)
    np.divide(band, peak, out=block[..., :m], where=normal, casting="same_kind")
    c = sfft.ifft(block, axis=-1, overwrite_x=True)  # in place: complex64 stays complex64
    c *= np.float32(2.0 * length / nfft)  # analytic-signal amplitude / peak
    return c, peak, length * df, max(1, int(math.floor(length * n / nfft)))


def _band_envelope(spec, nfft, n, fs, lo, hi):
    """Complex envelope of band ``[lo, hi]`` from the rfft ``spec`` (last axis), decimated losslessly.

    Returns ``(c, rate)``: the complex envelope (analytic signal shifted to baseband) cropped to the
    real-data samples, and its sampling rate [Hz].
    """
    c, peak, rate, valid = _band_block(spec, nfft, n, fs, lo, hi)
    return (c * peak)[..., :valid], rate


def _band_power(spec, nfft, n, fs, lo, hi):
    """Squared envelope ``|c|²`` [U²] of band ``[lo, hi]`` in double precision, as ``abs(_band_envelope)**2``
    to the last bit, written over the single-precision envelope's own memory (one float64 per complex64).

    Returns ``(buf, valid, rate)``: ``buf`` (float64, the block's length) holds the squared envelope in
    ``buf[..., :valid]`` and zeros after it; ``rate`` is its sampling rate [Hz].
    """
    c, peak, rate, valid = _band_block(spec, nfft, n, fs, lo, hi)
    buf = c.view(np.float64)  # buf[..., i] occupies the bytes of c[..., i]: each piece is read before written
    for s in range(0, valid, _CHUNK):
        part = c[..., s:min(s + _CHUNK, valid)]
        re = part.real.astype(np.float64)
        im = part.imag.astype(np.float64)
        re *= peak
        im *= peak
        re *= re
        im *= im
        re += im
        buf[..., s:s + re.shape[-1]] = re
    buf[..., valid:] = 0.0
    return buf, valid, rate


def band_kurtosis(x, fs, band, *, axis=-1):
    """Spectral kurtosis ``<|c|⁴>/<|c|²>² − 2`` of the complex envelope of ``x`` in ``band`` [-].

    0 for stationary Gaussian noise, −1 for a pure tone, large for impacts (Antoni & Randall 2006).
    Used on the *raw* signal in the band the prewhitened kurtogram chose: there, deterministic lines
    (gear mesh, waviness) give SK <= 0 while impacts give SK > 0. The first and last 2 % of the
    envelope (tapered ends) are left out.

    Parameters
    ----------
    x : array_like
        Signal [U]; leading axes are batch axes.
    fs : float
        Sampling rate [Hz].
    band : (float, float)
        Pass band [Hz].
    axis : int
        Time axis.
    """
    e, _ = squared_envelope(x, fs, band=band, axis=axis)
    return _sk_of_envelope(np.moveaxis(e, axis, -1))


def _sk_of_envelope(e):
    """SK from a squared envelope (last axis), its first and last 2 % left out."""
    cut = e.shape[-1] // 50
    core = e[..., cut:e.shape[-1] - cut] if e.shape[-1] > 10 * max(cut, 1) else e
    m2 = core.mean(axis=-1)
    m4 = (core * core).mean(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(m2 > 0, m4 / np.where(m2 > 0, m2 * m2, 1.0) - 2.0, 0.0)


def squared_envelope(x, fs, *, band=None, axis=-1):
    """Squared envelope ``|x_a(t)|²`` of ``x`` band-passed to ``band`` (ideal FFT filter, analytic signal).

    Parameters
    ----------
    x : array_like
        Signal [U].
    fs : float
        Sampling rate [Hz].
    band : (float, float), optional
        Pass band ``(low, high)`` [Hz], ``0 <= low < high <= fs/2``; default the whole band.
    axis : int
        Time axis.

    Returns
    -------
    env2 : ndarray
        Squared envelope [U²] along ``axis``, sampled at ``rate`` (decimated: the squared envelope of a
        band of width ``B`` has no content above ``B``).
    rate : float
        Sampling rate of ``env2`` [Hz].
    """
    fs = check_fs(fs)
    a = np.moveaxis(check_signal(x, axis), axis, -1)
    lo, hi = _check_band(band, fs)
    n = a.shape[-1]
    nfft = sfft.next_fast_len(n, real=True)
    spec = sfft.rfft(_tapered(a), n=nfft, axis=-1)
    buf, valid, rate = _band_power(spec, nfft, n, fs, lo, hi)
    return np.moveaxis(buf[..., :valid], -1, axis), rate
