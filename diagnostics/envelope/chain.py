"""The envelope chain in one pass (:func:`analyse_envelope`): prewhitening, kurtogram and both SES from
one forward FFT of the record."""
from __future__ import annotations

import math

import numpy as np
from .. import _fft as sfft

from ..errors import InputError, check_range
from ..spectra import check_fs, check_signal
from .band import _band_power, _sk_of_envelope, _tapered
from .kurtogram import _kurtogram_cap, _kurtogram_from_spec
from .prewhiten import _trimmed_kurtosis
from .ses import _ses_from_spec

__all__ = ["analyse_envelope"]


def analyse_envelope(x, fs, *, min_bandwidth_hz=None, max_level=None, ses_max_hz=None, prewhiten=True,
                     min_envelope_samples=256, return_prewhitened=False):
    """The envelope chain in one pass: cepstral prewhitening, fast kurtogram, SES of the whole band and
    SES of the kurtogram's band, all from one forward FFT of the (prewhitened) record.

    Parameters
    ----------
    x : array_like, 1-D
        Signal [U].
    fs : float
        Sampling rate [Hz].
    min_bandwidth_hz, max_level, min_envelope_samples
        Kurtogram limits (:func:`fast_kurtogram`).
    ses_max_hz : float, optional
        Highest envelope frequency kept in both SES [Hz].
    prewhiten : bool
        Cepstral prewhitening first (default). It is applied in the frequency domain: the spectrum
        ``X/|X|`` of the tapered record *is* the spectrum of the prewhitened signal, so the
        kurtogram and both SES use it directly (no inverse and second forward FFT).
    return_prewhitened : bool
        Also return the prewhitened signal (the inverse FFT, RMS 1).

    Returns
    -------
    dict
        ``band_kurtosis_raw`` (:func:`band_kurtosis` of the *raw* signal in the selected band),
        ``prewhitened_kurtosis`` (Pearson kurtosis of the prewhitened signal, its first and last 5 %
        left out; 3 for Gaussian noise; None without prewhitening),
        ``prewhitened`` (ndarray, or None unless asked), ``kurtogram`` (:class:`Kurtogram`), ``ses`` (f, SES) of the
        whole band, ``ses_band`` (f, SES) of the selected band.
    """
    fs = check_fs(fs)
    a = check_signal(x, -1)
    if a.ndim != 1:
        raise InputError(f"x must be 1-D, got shape {a.shape}")
    if ses_max_hz is not None:
        check_range("ses_max_hz", ses_max_hz, 0.0, fs / 2.0, low_open=True, unit="Hz")
    n = a.size
    cap = _kurtogram_cap(n, fs, max_level, min_bandwidth_hz, min_envelope_samples)
    nfft = sfft.next_fast_len(n, real=True)
    spec = sfft.rfft(_tapered(a), n=nfft)
    raw_spec = spec
    xw = None
    pw_kurtosis = None
    if prewhiten:
        mag = np.abs(spec)
        mag += 1e-12 * mag.mean() + np.finfo(float).tiny
        spec = spec / mag
        spec[0] = 0.0
        # scale to RMS 1 over the record (Parseval for the one-sided spectrum), as prewhiten_cepstral
        power = (2.0 * np.sum(np.abs(spec[1:]) ** 2) - (np.abs(spec[-1]) ** 2 if nfft % 2 == 0 else 0.0)) / nfft
        spec *= 1.0 / math.sqrt(max(power / n, np.finfo(float).tiny))
        y = sfft.irfft(spec, n=nfft)[:n]
        pw_kurtosis = _trimmed_kurtosis(y)
        if return_prewhitened:
            xw = y
    kg = _kurtogram_from_spec(spec, n, nfft, fs, cap)
    ses = _ses_from_spec(spec, nfft, n, fs, 0.0, fs / 2.0, ses_max_hz)
    lo, hi = kg.band
    top = kg.bandwidth_hz if ses_max_hz is None else min(ses_max_hz, kg.bandwidth_hz)
    ses_band = _ses_from_spec(spec, nfft, n, fs, max(lo, 0.0), min(hi, fs / 2.0), top)
    e2, valid, _ = _band_power(raw_spec, nfft, n, fs, max(lo, 0.0), min(hi, fs / 2.0))
    band_sk = float(_sk_of_envelope(e2[..., :valid]))
    return {"prewhitened": xw, "kurtogram": kg, "ses": ses, "ses_band": ses_band, "band_kurtosis_raw": band_sk,
            "prewhitened_kurtosis": pw_kurtosis}
