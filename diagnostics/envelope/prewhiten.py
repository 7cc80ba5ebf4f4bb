"""Cepstral prewhitening (Sawalhi, Randall & Borghesani 2013) and the kurtosis of a prewhitened record
without its ends, where whitening turns the leakage of strong discrete lines into transients."""
from __future__ import annotations

import numpy as np
from .. import _fft as sfft

from ..errors import check_range
from ..spectra import check_fs, check_signal
from .band import _tapered

__all__ = ["prewhiten_cepstral"]

#: fraction of a prewhitened record left out at each end of the kurtogram and kurtosis statistics
_PREWHITENED_EDGE = 0.05


def prewhiten_cepstral(x, fs, *, eps=1e-12, axis=-1):
    """Cepstral prewhitening ``x_w = IFFT(X / |X|)`` (Sawalhi, Randall & Borghesani 2013).

    Parameters
    ----------
    x : array_like
        Signal [U], finite.
    fs : float
        Sampling rate [Hz] (checked; the operation itself is rate-free).
    eps : float
        Relative floor added to ``|X|`` (fraction of its mean) to avoid division by zero [-].
    axis : int
        Time axis.

    Returns
    -------
    ndarray
        Prewhitened signal, same shape as ``x``, dimensionless (unit magnitude spectrum, scaled so its
        RMS is 1 per record). The padding to a fast FFT length is cropped off.
    """
    check_fs(fs)
    a = np.moveaxis(check_signal(x, axis), axis, -1)
    eps = check_range("eps", eps, 0.0, 1.0)
    n = a.shape[-1]
    nfft = sfft.next_fast_len(n, real=True)
    spec = sfft.rfft(_tapered(a), n=nfft, axis=-1)
    mag = np.abs(spec)
    mag += eps * mag.mean(axis=-1, keepdims=True) + np.finfo(float).tiny
    spec /= mag
    spec[..., 0] = 0.0
    y = sfft.irfft(spec, n=nfft, axis=-1)[..., :n]
    rms = np.sqrt(np.mean(y * y, axis=-1, keepdims=True))
    y /= np.where(rms > 0, rms, 1.0)
    return np.moveaxis(y, -1, axis)


def _trimmed_kurtosis(y):
    """Pearson kurtosis ``m4/m2²`` of a prewhitened record without its first and last 5 % [-].

    Whitening sets every bin to unit magnitude, including the leakage skirts of strong discrete lines
    (shaft harmonics 60–80 dB above the floor); that leakage is the lines switching on and off at the
    record's tapered, zero-padded ends, so after whitening the ends are about twice as loud as the
    middle (a Gaussian record under 70 dB lines gets kurtosis 3.24 instead of 3). Measured on the
    CWRU records, the kurtosis with 0, 1, 2, 3, 5, 10 % trimmed is 7.68, 6.54, 5.66, 5.69, 5.77, 5.90
    (130.mat) and 3.05, 3.04, 3.04, 3.03, 3.03, 3.03 (97.mat). In narrow low-frequency bands of short
    records the zone is longer: on the 2 s crops of 197/198.mat the kurtogram of the prewhitened
    signal picks 0–750 Hz with 2 % trimmed and, with 5 %, the same 3.5–4 kHz (197) band as the full
    10 s record. Hence 5 % (:data:`_PREWHITENED_EDGE`), for the kurtogram and this kurtosis; the
    statistic then uses 90 % of the samples.
    """
    cut = int(_PREWHITENED_EDGE * y.size) if y.size >= 100 else 0
    core = y[cut:y.size - cut]
    d = core - core.mean()
    np.multiply(d, d, out=d)  # d², then d⁴, in the one array
    m2 = float(np.mean(d))
    np.multiply(d, d, out=d)
    return float(np.mean(d) / (m2 * m2)) if m2 > 0 else 0.0
