"""The discrete Fourier transforms of the analysis: :mod:`scipy.fft` for short transforms, :mod:`numpy.fft` for
long double-precision ones.

Both libraries run the same pocketfft code, and for float64/complex128 input they give the same numbers to the
last bit (checked by ``tests/diagnostics/test_fft_dispatch.py`` at record lengths). They differ in memory:
scipy keeps the plan (twiddle factors) of every transform length and kind it has seen for the life of the process
— for a 60 s record at 51.2 kHz about 48 MB per kind, never returned — while numpy builds the plan per call (about
a quarter more CPU per transform). Short transforms (batches of short records, windows) keep scipy's cached plans;
transforms of at least :data:`LONG` points in double precision go to numpy, so scoring a long record does not leave
(or peak with) record-sized plans. Single-precision transforms stay on scipy (numpy's float32 path rounds
differently).

The functions take the subset of :mod:`scipy.fft`'s signature the package uses (``n``, ``axis``, ``norm``,
``overwrite_x``); ``overwrite_x`` lets a complex transform reuse its input array as output.
"""
from __future__ import annotations

import numpy as np
import scipy.fft as _sfft

next_fast_len = _sfft.next_fast_len
rfftfreq = _sfft.rfftfreq

#: transforms of at least this many points (input or output length) in double precision use numpy.fft
LONG = 1 << 18

_DOUBLE = (np.dtype(np.float64), np.dtype(np.complex128))


def _long(x, n, axis) -> bool:
    x = np.asarray(x)
    if x.dtype not in _DOUBLE or x.ndim == 0:
        return False
    return max(x.shape[axis], n or 0) >= LONG


def rfft(x, n=None, axis=-1, norm=None, overwrite_x=False):
    """Real-input DFT [same units as ``x``] (:func:`scipy.fft.rfft`)."""
    if _long(x, n, axis):
        return np.fft.rfft(x, n=n, axis=axis, norm=norm)
    return _sfft.rfft(x, n=n, axis=axis, norm=norm, overwrite_x=overwrite_x)


def irfft(x, n=None, axis=-1, norm=None, overwrite_x=False):
    """Inverse of :func:`rfft` (:func:`scipy.fft.irfft`)."""
    if _long(x, n, axis):
        return np.fft.irfft(x, n=n, axis=axis, norm=norm)
    return _sfft.irfft(x, n=n, axis=axis, norm=norm, overwrite_x=overwrite_x)


def _c2c(npf, spf, x, n, axis, norm, overwrite_x):
    if _long(x, n, axis):
        x = np.asarray(x)
        if (overwrite_x and n in (None, x.shape[axis]) and x.dtype == np.complex128
                and x.flags.writeable and x.flags.c_contiguous):
            return npf(x, axis=axis, norm=norm, out=x)
        return npf(x, n=n, axis=axis, norm=norm)
    return spf(x, n=n, axis=axis, norm=norm, overwrite_x=overwrite_x)


def fft(x, n=None, axis=-1, norm=None, overwrite_x=False):
    """Complex DFT (:func:`scipy.fft.fft`)."""
    return _c2c(np.fft.fft, _sfft.fft, x, n, axis, norm, overwrite_x)


def ifft(x, n=None, axis=-1, norm=None, overwrite_x=False):
    """Inverse complex DFT (:func:`scipy.fft.ifft`)."""
    return _c2c(np.fft.ifft, _sfft.ifft, x, n, axis, norm, overwrite_x)
