"""Discrete/random separation without a tacho (DRS; Antoni & Randall 2004).

The deterministic (discrete, shaft-locked) part of a vibration signal can be predicted from the same
signal ``Δ`` seconds earlier; the random part — including the bearing's impacts, whose timing jitters
by the rolling elements' slip — cannot, once ``Δ`` exceeds its correlation length. The optimal
predictor is the frequency-domain filter

    H(f) = S_{x, x_Δ}(f) · e^{−j2πfΔ} / S_xx(f),

the cross-spectrum of the signal and its delayed copy over the auto-spectrum (Antoni J., Randall R.B.
(2004) Unsupervised noise cancellation for vibration signals: part II — a novel frequency-domain
algorithm. MSSP 18:103–117). ``H`` is 1 on discrete lines and about 0 elsewhere; the random part is
``X_r(f) = X(f)·(1 − H(f))``.

Implementation: Welch-type averages over Hann-windowed blocks of ``N`` samples with 50 % overlap; the
delay is one hop (``Δ = N/2``), so the delayed block is the previous block and one set of block FFTs
serves both spectra. ``N`` is the power of two that resolves a quarter of the shaft order
(``fs/N <= f_s/4``), and at most 64 blocks are averaged; ``H`` is clipped to [0, 1] and interpolated
onto the record's frequency grid. A
random bin's estimate has magnitude about ``1/sqrt(M)`` for ``M`` block pairs, which removes as
little of the random part.
"""
from __future__ import annotations

import functools
import math

import numpy as np
from . import _fft as sfft

from .errors import InputError, check_range
from .spectra import check_fs, check_signal

__all__ = ["drs_gain", "discrete_random_separation", "drs_block_length"]

#: block pairs averaged at most (the estimate of a random bin is ~1/sqrt(M): 0.13 at M = 63)
_MAX_BLOCKS = 64


@functools.lru_cache(maxsize=8)
def _hann(n):
    w = np.hanning(n)
    w.flags.writeable = False
    return w


def drs_block_length(n_samples, fs, shaft_hz):
    """Block length [samples] of the DRS filter: a power of two with ``fs/N <= shaft_hz/4``, and at
    least 8 blocks in the record (module docstring)."""
    want = 1 << int(math.ceil(math.log2(max(16.0, 4.0 * fs / shaft_hz))))
    cap = 1 << int(math.floor(math.log2(max(16.0, n_samples / 8.0))))
    return int(min(want, cap))


def drs_gain(x, fs, shaft_hz, *, block=None):
    """DRS filter gain ``H(f)`` in [0, 1] (module docstring).

    Parameters
    ----------
    x : array_like, 1-D
        Signal [U].
    fs : float
        Sampling rate [Hz].
    shaft_hz : float
        Shaft frequency [Hz] (sets the block length, :func:`drs_block_length`).
    block : int, optional
        Block length [samples] instead of the default.

    Returns
    -------
    f : ndarray
        Frequencies [Hz] of the block spectra.
    gain : ndarray
        ``H(f)`` [-]: 1 on discrete lines, about 0 on random content.
    """
    fs = check_fs(fs)
    a = check_signal(x, -1)
    if a.ndim != 1:
        raise InputError(f"x must be 1-D, got shape {a.shape}")
    check_range("shaft_hz", shaft_hz, 0.0, 1e4, low_open=True, unit="Hz")
    n = a.size
    N = drs_block_length(n, fs, shaft_hz) if block is None else int(block)
    if N < 16 or 3 * N // 2 > n:
        raise InputError(f"the DRS block length ({N}) needs a record of at least {3 * N // 2} samples, got {n}")
    hop = N // 2
    n_blocks = min((n - N) // hop + 1, _MAX_BLOCKS)
    view = np.lib.stride_tricks.sliding_window_view(a[: (n_blocks - 1) * hop + N], N)[::hop]
    seg = view - view.mean(axis=1, keepdims=True)
    B = sfft.rfft(seg * _hann(N), axis=-1)
    cross = np.einsum("ij,ij->j", B[1:], np.conj(B[:-1]))
    p = B.real ** 2 + B.imag ** 2
    auto = 0.5 * (p[1:].sum(axis=0) + p[:-1].sum(axis=0))
    f = sfft.rfftfreq(N, 1.0 / fs)
    delay = hop / fs
    tiny = np.finfo(float).tiny
    gain = np.real(cross * np.exp(-2j * np.pi * f * delay)) / np.maximum(auto, tiny)
    return f, np.clip(gain, 0.0, 1.0)


def discrete_random_separation(x, fs, shaft_hz, *, block=None):
    """Random part of ``x`` [U] (discrete lines removed by the DRS filter, same length as ``x``)."""
    fs = check_fs(fs)
    a = check_signal(x, -1)
    f, g = drs_gain(a, fs, shaft_hz, block=block)
    n = a.size
    nfft = sfft.next_fast_len(n, real=True)
    X = sfft.rfft(a - a.mean(), n=nfft)
    fx = np.arange(X.size) * (fs / nfft)
    return sfft.irfft(X * (1.0 - np.interp(fx, f, g)), n=nfft)[:n]
