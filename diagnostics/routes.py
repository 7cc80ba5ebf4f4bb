"""The envelope-analysis routes, each a first-class, inspectable analysis of one channel.

All routes start from one forward FFT of the (mean-removed, edge-tapered) record and demodulate a
band with the FFT band-pass + analytic-signal route of :mod:`diagnostics.envelope`; each ends in a
squared envelope spectrum (SES) searched for the fault ladders by the same rule
(:mod:`diagnostics.diagnosis`):

* ``ses`` — the SES of the raw signal over the usable band (Randall & Antoni 2011's baseline). Run on
  request and shown, not fused: every pair of discrete lines beats in it, so shaft, mesh and
  electrical lines put lines into it that no false-alarm probability of a noise spectrum describes.
* ``cpw_ses`` — cepstral prewhitening (``X/|X|``; Sawalhi, Randall & Borghesani 2013) and the SES over
  the usable band: Smith & Randall's (2015) benchmark method 2.
* ``drs_kurtogram_ses`` — discrete/random separation (:mod:`diagnostics.separation`), the fast kurtogram
  of the random part with the band constraint below, and the SES of that band: Smith & Randall's
  method 3 with a band that cannot sit under the bearing's resonances.
* ``band_search`` — the fast kurtogram of the prewhitened signal under the same constraint, and the SES
  of the prewhitened signal in that band.

**Band constraint** (:func:`band_constraint`): a demodulation band must (a) be at least
``2·(3·f_max + f_s)`` wide, so its SES holds three harmonics of the highest fault frequency
``f_max`` with their ``±f_s`` sidebands on both sides of the carrier (Smith & Randall 2015, §4), and
(b) start above ``6·f_max`` — above every line the SES is searched for (five harmonics and a
sideband), where shaft-rate transients and the fault lines themselves live and a kurtogram finds spectral
kurtosis of 20–60 that no bearing resonance carries. Bands also end below the usable band.

**Usable band** (:func:`usable_band`): a sensor with a low cut-off, or a record resampled to a higher
rate, holds no signal above some frequency; whitening would raise the empty band to the level of the
rest and drown the fault's modulation. The usable band ends where the block-median power spectrum has
fallen 40 dB below its 90th percentile for good.

**Record length**: the kurtograms use at most the first 2^17 samples (2.6 s at 51.2 kHz: the SK of the
narrowest band allowed keeps at least 1000 envelope samples, a spread of ±0.06), the SES always the
whole record.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from . import _fft as sfft

from .envelope.band import _band_power, _sk_of_envelope, _tapered
from .envelope.kurtogram import _kurtogram_cap, _kurtogram_from_spec
from .envelope.prewhiten import _trimmed_kurtosis
from .envelope.ses import _ses_from_spec
from .errors import InputError
from .separation import drs_gain

__all__ = ["ROUTES", "FUSED_ROUTES", "DEFAULT_ROUTES", "tapered_spectrum", "velocity_rms_from_spectrum", "prewhitened_signal", "ROUTE_DESCRIPTIONS", "band_constraint", "usable_band", "ChannelRoutes",
           "analyse_routes"]

ROUTES = ("ses", "cpw_ses", "drs_kurtogram_ses", "band_search")
#: routes whose evidence the diagnosis fuses (``ses`` is kept for inspection only)
FUSED_ROUTES = ("cpw_ses", "drs_kurtogram_ses", "band_search")
#: routes run by default (``racewave score``): the fused ones; ``ses`` on request
DEFAULT_ROUTES = FUSED_ROUTES
ROUTE_DESCRIPTIONS = {
    "ses": "squared envelope spectrum of the raw signal, usable band (shown, not fused)",
    "cpw_ses": "cepstral prewhitening + squared envelope spectrum of the usable band",
    "drs_kurtogram_ses": "discrete/random separation + fast kurtogram (constrained band) + squared envelope spectrum",
    "band_search": "cepstral prewhitening + fast kurtogram (band constrained by the fault frequencies) + squared "
                   "envelope spectrum",
}
_KURTOGRAM_SAMPLES = 1 << 17
_USABLE_DROP_DB = 40.0
_N_BLOCKS = 128


def band_constraint(frequencies, *, n_ses_harmonics=5):
    """``(min_low_hz, min_width_hz)`` of a demodulation band (module docstring).

    Parameters
    ----------
    frequencies : diagnostics.kinematics.BearingFrequencies
    n_ses_harmonics : int
        Harmonics searched in the SES (the band starts above ``(n + 1)·f_max``).
    """
    fmax = max(frequencies.bpfi_hz, frequencies.bpfo_hz, frequencies.two_bsf_hz)
    return (n_ses_harmonics + 1) * fmax, 2.0 * (3.0 * fmax + frequencies.shaft_hz)


def usable_band(spec, fs, nfft):
    """Upper end [Hz] of the band that holds signal (module docstring), from the rfft ``spec``."""
    p = np.abs(spec[1:])
    p *= p
    m = p.size // _N_BLOCKS
    if m < 4:
        return fs / 2.0
    blocks = np.median(p[: m * _N_BLOCKS].reshape(_N_BLOCKS, m), axis=1)
    tiny = np.finfo(float).tiny
    level = 10.0 * np.log10(np.maximum(blocks, tiny))
    ref = np.percentile(level, 90)
    live = np.flatnonzero(level >= ref - _USABLE_DROP_DB)
    if live.size == 0:
        return fs / 2.0
    return float(min(fs / 2.0, (live[-1] + 1) * m * fs / nfft))


@dataclass(frozen=True)
class ChannelRoutes:
    """Envelope analysis of one channel by every route (arrays; :func:`analyse_routes`).

    Attributes
    ----------
    spectra : dict
        Route name -> (frequencies [Hz], SES [-]) for every route that ran.
    bands : dict
        Route name -> demodulation band ``(low, high)`` [Hz].
    band_sk : dict
        Route name -> spectral kurtosis of the chosen band (kurtogram routes) [-].
    n_bands : dict
        Route name -> bands the route chose from [-].
    kurtogram : diagnostics.envelope.Kurtogram or None
        Kurtogram of the prewhitened signal (the ``band_search`` route's map).
    kurtogram_drs : diagnostics.envelope.Kurtogram or None
        Kurtogram of the random part.
    prewhitened_kurtosis : float
        Kurtosis of the prewhitened signal, 5 % trimmed at each end [-].
    band_kurtosis_raw : float or None
        Spectral kurtosis of the raw signal in the ``band_search`` band [-].
    usable_hz : float
        Upper end of the usable band [Hz].
    prewhitened : ndarray or None
        The prewhitened signal (RMS 1), when asked for.
    """

    spectra: dict
    bands: dict
    band_sk: dict
    n_bands: dict
    kurtogram: object
    kurtogram_drs: object
    prewhitened_kurtosis: float
    band_kurtosis_raw: float | None
    usable_hz: float
    prewhitened: np.ndarray | None = field(default=None, repr=False)


def tapered_spectrum(x):
    """``rfft`` of the mean-removed, edge-tapered record at a fast FFT length (shared by every route)."""
    a = np.asarray(x, dtype=float)
    return sfft.rfft(_tapered(a), n=sfft.next_fast_len(a.size, real=True))


def velocity_rms_from_spectrum(spec, n, fs, units, shaft_hz):
    """Velocity r.m.s. [mm/s] in the ISO 20816-3 band from the tapered spectrum (as
    :func:`diagnostics.indicators.velocity_rms`, without a second FFT; the 0.5 % end ramps lower it by
    about 0.3 %)."""
    from .indicators import STANDARD_GRAVITY

    nfft = sfft.next_fast_len(n, real=True)
    lo, hi = (2.0, 1000.0) if shaft_hz * 60 < 600 else (10.0, 1000.0)
    df = fs / nfft
    i0, i1 = max(0, int(lo / df) - 2), min(spec.size, int(hi / df) + 3)  # the bins of the band, and a margin
    f = np.arange(i0, i1) * df
    sel = (f >= lo) & (f <= hi)
    k = STANDARD_GRAVITY if units == "g" else 1.0
    v = spec[i0:i1][sel] * k / (2j * np.pi * f[sel])
    return float(np.sqrt(2.0 * np.sum(np.abs(v) ** 2) / (nfft * n)) * 1e3)


def _whiten(spec):
    mag = np.abs(spec)
    mag += 1e-12 * mag.mean() + np.finfo(float).tiny
    w = spec / mag
    w[0] = 0.0
    return w


def _best_band(kg, low_min, width_min, top):
    """(low, high, SK, n_allowed) of the kurtogram band with the highest SK under the constraint, or None."""
    best, n_ok = None, 0
    for i, nb in enumerate(kg.n_bands):
        bw = kg.fs_hz / 2.0 / nb
        if bw < width_min * (1 - 1e-9):
            continue
        for j in range(int(nb)):
            lo, hi = j * bw, (j + 1) * bw
            if lo < low_min * (1 - 1e-9) or hi > top * (1 + 1e-9) + 1e-9:
                continue
            n_ok += 1
            k = float(kg.kurtosis[i, j])
            if np.isfinite(k) and (best is None or k > best[2]):
                best = (lo, hi, k)
    return (best + (n_ok,)) if best is not None else None


def prewhitened_signal(spec, n, fs, top_hz=None):
    """(whitened spectrum scaled to RMS 1, prewhitened signal) of the tapered spectrum ``spec``; nothing above
    ``top_hz`` [Hz] (the usable band)."""
    nfft = sfft.next_fast_len(n, real=True)
    w = _whiten(spec)
    p = np.abs(w[1:])
    p *= p
    power = (2.0 * np.sum(p) - (np.abs(w[-1]) ** 2 if nfft % 2 == 0 else 0.0)) / nfft
    del p
    w *= 1.0 / math.sqrt(max(power / n, np.finfo(float).tiny))
    if top_hz is not None and top_hz < fs / 2.0:  # nothing above the usable band: whitening must not raise it
        w[int(math.ceil(top_hz * nfft / fs)) + 1:] = 0.0
    return w, sfft.irfft(w, n=nfft)[:n]


def analyse_routes(x, fs, frequencies, *, n_ses_harmonics=5, routes=DEFAULT_ROUTES, return_prewhitened=False,
                   spec=None, whitened=None):
    """Every envelope route on one channel (module docstring).

    Parameters
    ----------
    x : ndarray, 1-D
        Signal [U] (finite).
    fs : float
        Sampling rate [Hz].
    frequencies : diagnostics.kinematics.BearingFrequencies
        Characteristic frequencies at the shaft speed used [Hz].
    n_ses_harmonics : int
        Harmonics per family searched in the SES (sets the band constraint and the SES length).
    routes : sequence of str
        Routes to run (subset of :data:`ROUTES`).
    return_prewhitened : bool
        Keep the prewhitened signal.
    spec : ndarray, optional
        ``rfft`` of the tapered record (:func:`tapered_spectrum`), when the caller has it.
    whitened : (ndarray, ndarray or None, float), optional
        ``(w, y, kurtosis)``: :func:`prewhitened_signal` of ``spec`` with the usable band's top, and the
        trimmed kurtosis of ``y``, when the caller has them (``y`` is needed only with
        ``return_prewhitened``). ``w`` is overwritten (its memory holds the random part's spectrum).

    Returns
    -------
    ChannelRoutes
    """
    unknown = [r for r in routes if r not in ROUTES]
    if unknown:
        raise InputError(f"unknown routes {unknown}; allowed {list(ROUTES)}")
    a = np.asarray(x, dtype=float)
    n = a.size
    nfft = sfft.next_fast_len(n, real=True)
    if spec is None:
        spec = tapered_spectrum(a)
    top_hz = usable_band(spec, fs, nfft)
    fmax = max(frequencies.bpfi_hz, frequencies.bpfo_hz, frequencies.two_bsf_hz)
    ses_top = min((n_ses_harmonics + 1) * fmax + frequencies.shaft_hz, top_hz, fs / 2.0)
    low_min, width_min = band_constraint(frequencies, n_ses_harmonics=n_ses_harmonics)
    spectra, bands, band_sk, n_bands = {}, {}, {}, {}
    if whitened is None:
        w, y = prewhitened_signal(spec, n, fs, top_hz)
        pw_kurtosis = _trimmed_kurtosis(y)
    else:
        w, y, pw_kurtosis = whitened
    if not return_prewhitened:
        y = None
    if "ses" in routes:
        spectra["ses"] = _ses_from_spec(spec, nfft, n, fs, 0.0, top_hz, ses_top)
        bands["ses"] = (0.0, top_hz)
    if "cpw_ses" in routes:
        spectra["cpw_ses"] = _ses_from_spec(w, nfft, n, fs, 0.0, top_hz, ses_top)
        bands["cpw_ses"] = (0.0, top_hz)
    kg = kg_drs = None
    band_raw_sk = None
    need_kg = "band_search" in routes or "drs_kurtogram_ses" in routes
    if need_kg and width_min < top_hz - low_min:
        nk = min(n, _KURTOGRAM_SAMPLES)
        nfk = sfft.next_fast_len(nk, real=True)
        sk_spec = sfft.rfft(_tapered(a[:nk]), n=nfk) if nk < n else spec
        nfk = nfk if nk < n else nfft
        cap = _kurtogram_cap(nk, fs, None, min(width_min, fs / 2.0), 256)
        if "band_search" in routes:
            wk = _whiten(sk_spec) if nk < n else w
            kg = _kurtogram_from_spec(wk, nk, nfk, fs, cap)
            pick = _best_band(kg, low_min, width_min, top_hz)
            if pick is not None:
                lo, hi, sk, n_ok = pick
                spectra["band_search"] = _ses_from_spec(w, nfft, n, fs, lo, hi, min(ses_top, hi - lo))
                bands["band_search"], band_sk["band_search"], n_bands["band_search"] = (lo, hi), sk, n_ok
                e2, valid, _ = _band_power(spec, nfft, n, fs, lo, hi)
                band_raw_sk = float(_sk_of_envelope(e2[:valid]))
                del e2
        if "drs_kurtogram_ses" in routes:
            fg, g = drs_gain(a, fs, frequencies.shaft_hz)
            fx = np.arange(spec.size, dtype=np.float64)
            fx *= fs / nfft
            keep = np.interp(fx, fg, g)
            del fx
            np.subtract(1.0, keep, out=keep)
            residual = np.multiply(spec, keep, out=w)  # w is not needed any more: its memory takes the residual
            del keep, w
            r_k = residual if nk == n else sk_spec * (1.0 - np.interp(np.arange(sk_spec.size) * (fs / nfk), fg, g))
            kg_drs = _kurtogram_from_spec(r_k, nk, nfk, fs, cap)
            pick = _best_band(kg_drs, low_min, width_min, top_hz)
            if pick is not None:
                lo, hi, sk, n_ok = pick
                spectra["drs_kurtogram_ses"] = _ses_from_spec(residual, nfft, n, fs, lo, hi, min(ses_top, hi - lo))
                bands["drs_kurtogram_ses"], band_sk["drs_kurtogram_ses"] = (lo, hi), sk
                n_bands["drs_kurtogram_ses"] = n_ok
    return ChannelRoutes(spectra=spectra, bands=bands, band_sk=band_sk, n_bands=n_bands, kurtogram=kg,
                         kurtogram_drs=kg_drs, prewhitened_kurtosis=float(pw_kurtosis), band_kurtosis_raw=band_raw_sk,
                         usable_hz=float(top_hz), prewhitened=y)
