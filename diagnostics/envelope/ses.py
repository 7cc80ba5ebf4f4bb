"""The squared envelope spectrum (SES) of one band, memory-bounded: single-precision envelope and
transform over the envelope block's own memory, a Hann window computed in pieces (Randall & Antoni
2011, §3.3; Smith & Randall 2015)."""
from __future__ import annotations

import functools

import numpy as np
from .. import _fft as sfft

from ..errors import check_range
from ..spectra import check_fs, check_signal
from .band import _CHUNK, _band_block, _check_band, _tapered

__all__ = ["squared_envelope_spectrum"]

#: windows up to this length are cached (records repeat lengths); longer ones are computed per call: a
#: cached window of a 60 s record at 51.2 kHz would hold 25 MB for the life of the process
_CACHE_MAX = 1 << 17


def _hann(m):
    """Symmetric Hann window of ``m`` points without its zero end points (``np.hanning(m + 2)[1:-1]``)."""
    return _hann_cached(m) if m <= _CACHE_MAX else _hann_computed(m)


@functools.lru_cache(maxsize=8)
def _hann_cached(m):
    w = _hann_computed(m)
    w.flags.writeable = False
    return w


def _hann_computed(m):
    """``np.hanning(m + 2)[1:-1]`` computed in one array (the same values bit for bit)."""
    big = m + 2
    t = np.arange(1 - big, big, 2, dtype=np.float64)
    t *= np.pi
    t /= big - 1
    np.cos(t, out=t)
    t *= 0.5
    t += 0.5
    return t[1:-1]


def _hann_pieces(m):
    """``(start, stop, window piece)`` over :func:`_hann` ``(m)`` in pieces of :data:`_CHUNK` samples (a long
    window is computed piece by piece, never as one array)."""
    w = _hann(m) if m <= _CACHE_MAX else None
    big = m + 2
    for s in range(0, m, _CHUNK):
        e = min(s + _CHUNK, m)
        if w is not None:
            yield s, e, w[s:e]
            continue
        t = np.arange(3 - big + 2 * s, 3 - big + 2 * e, 2, dtype=np.float64)  # np.hanning's n at i + 1
        t *= np.pi
        t /= big - 1
        np.cos(t, out=t)
        t *= 0.5
        t += 0.5
        yield s, e, t


def _ses_from_spec(spec, nfft, n, fs, lo, hi, max_hz):
    """SES of band ``[lo, hi]`` of the rfft ``spec`` up to ``max_hz`` [Hz]: ``(f, ses)``, both float64.

    The squared envelope and its transform are single precision, computed over the envelope block's own
    memory (a long record's SES needs no double-precision copy of its envelope): the SES spans < 100 dB
    and float32 resolves ~140 dB. The envelope is that of the band divided by its peak (float32's exponent
    range never bites), so the double-precision means are taken in float64 and the peak's square is
    applied to the result.
    """
    c, peak, rate, m = _band_block(spec, nfft, n, fs, lo, hi)
    length = c.shape[-1]
    env = c.view(np.float32)[..., :length]  # env[..., i] lies in the bytes of c[..., i // 2]: read before written
    mean = 0.0
    for s in range(0, m, _CHUNK):
        part = c[..., s:min(s + _CHUNK, m)]
        e2 = part.real * part.real
        e2 += part.imag * part.imag
        env[..., s:s + e2.shape[-1]] = e2
        mean = mean + e2.sum(axis=-1, keepdims=True, dtype=np.float64)
    del c
    mean = mean / m
    # Hann window with coherent-gain correction: lines between bins lose at most 1.42 dB, and strong
    # shaft lines leak less into their neighbours' noise floor. The window-weighted mean is removed too.
    w_sum, acc = 0.0, 0.0
    for s, e, w in _hann_pieces(m):
        d = env[..., s:e].astype(np.float64)
        d -= mean
        acc = acc + (d * w).sum(axis=-1, keepdims=True)
        w_sum += float(w.sum())
    centre = mean + acc / w_sum
    for s, e, w in _hann_pieces(m):
        d = env[..., s:e].astype(np.float64)
        d -= centre
        d *= w
        env[..., s:e] = d
    env[..., m:] = 0.0
    # keep the frequency resolution of the original record: fs/nfft
    nfft_env = max(m, int(round(rate * nfft / fs)))
    f, k = _frequency_prefix(nfft_env, rate, min(hi - lo, max_hz if max_hz is not None else np.inf))
    # env is zero after m: its transform is that of the envelope padded to nfft_env
    if nfft_env == length and length % 2 == 0:
        ses = np.abs(_rfft_head_in_place(env, k))
    else:
        ses = np.abs(sfft.rfft(env.astype(np.float64), n=nfft_env, axis=-1)[..., :k])
    del env
    ses *= (2.0 / w_sum) * (peak * peak)
    return f, ses


def _frequency_prefix(nfft, rate, top_hz):
    """The bins ``i·Δf`` (``Δf = rate/nfft`` [Hz]) of an ``nfft``-point rfft up to ``top_hz`` (+ half a bin):
    ``(f, k)`` — the first ``k`` values of ``scipy.fft.rfftfreq(nfft, 1/rate)``, the same numbers, without the
    full-length array (for a long record's envelope that is two arrays the size of the spectrum)."""
    val = 1.0 / (nfft * (1.0 / rate))       # rfftfreq's bin spacing, computed as it does
    n_bins = nfft // 2 + 1
    limit = min(top_hz, (n_bins - 1) * val) + 0.5 * val
    k = min(n_bins, int(limit // val) + 1)
    while k > 0 and (k - 1) * val > limit:  # the rounding of the division, either way
        k -= 1
    while k < n_bins and k * val <= limit:
        k += 1
    return np.arange(k) * val, k


def _rfft_head_in_place(x, k):
    """The first ``k`` bins of ``rfft(x)`` (complex128) of a float32 ``x`` of even length ``L`` (last axis),
    by the half-length complex transform of ``x`` read as complex64 pairs, done in place (``x`` is
    destroyed): ``z_j = x_2j + i·x_2j+1``, ``Z = FFT_{L/2}(z)``, and
    ``X_k = (Z_k + Z*_{L/2-k})/2 − i·e^{−2πik/L}·(Z_k − Z*_{L/2-k})/2``.
    """
    big = x.shape[-1]
    half = big // 2
    z = x.view(np.complex64)
    z = sfft.fft(z, axis=-1, overwrite_x=True)
    j = np.arange(k)
    a = z[..., j % half].astype(np.complex128)
    b = np.conj(z[..., (half - j) % half].astype(np.complex128))
    return 0.5 * (a + b) - 0.5j * np.exp(-2j * np.pi * j / big) * (a - b)


def squared_envelope_spectrum(x, fs, *, band=None, max_hz=None, axis=-1):
    """Squared envelope spectrum (SES): amplitude spectrum of the squared envelope of ``x`` in ``band``.

    The FFT band-pass + analytic signal route (Randall & Antoni 2011, §3.3; Smith & Randall 2015).
    A localized bearing fault that strikes at ``f_d`` shows a ladder ``k·f_d`` (with ``±f_s`` or
    ``±FTF`` sidebands when the load on the defect is modulated).

    Parameters
    ----------
    x : array_like
        Signal [U].
    fs : float
        Sampling rate [Hz].
    band : (float, float), optional
        Pass band [Hz]; default the whole band ``[0, fs/2]``.
    max_hz : float, optional
        Highest envelope frequency returned [Hz]; the SES of a band of width ``B`` ends at ``B``.
    axis : int
        Time axis.

    Returns
    -------
    f : ndarray
        Envelope frequencies [Hz], resolution ``fs/nfft`` (that of the record).
    ses : ndarray
        Single-sided amplitude spectrum of the mean-removed squared envelope [U²] (Hann window,
        coherent gain corrected, as :func:`diagnostics.spectra.amplitude_spectrum`); ``axis``
        indexes ``f``.
    """
    fs = check_fs(fs)
    a = np.moveaxis(check_signal(x, axis), axis, -1)
    lo, hi = _check_band(band, fs)
    if max_hz is not None:
        check_range("max_hz", max_hz, 0.0, fs / 2.0, low_open=True, unit="Hz")
    n = a.shape[-1]
    nfft = sfft.next_fast_len(n, real=True)
    spec = sfft.rfft(_tapered(a), n=nfft, axis=-1)
    f, ses = _ses_from_spec(spec, nfft, n, fs, lo, hi, max_hz)
    return f, np.moveaxis(ses, -1, axis)
