"""What the analysis of one channel measured: indicators, the envelope routes, the speed used, the data
quality, the harmonic table, and the arrays kept for plots."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._base import _ResultBase

__all__ = ["Indicators", "RouteAnalysis", "EnvelopeAnalysis", "SpeedEstimate", "DataQuality", "HarmonicLine",
           "Spectra"]


@dataclass(frozen=True)
class Indicators(_ResultBase):
    """Statistical indicators of the analysed channel.

    Attributes
    ----------
    units : str
        Unit of the signal (``"g"``, ``"m/s^2"``, ...); ``rms``, ``peak`` and ``ppv`` are in it.
    rms, peak, ppv : float
        R.m.s. of the mean-removed signal, largest deviation from the mean, peak-to-peak [units].
    crest_factor : float
        ``peak / rms`` [-].
    kurtosis, skewness : float
        Pearson kurtosis (3 Gaussian) and skewness of the raw signal [-].
    prewhitened_kurtosis : float or None
        Kurtosis of the cepstrally prewhitened signal (ends trimmed) [-].
    band_kurtosis : float or None
        Spectral kurtosis of the raw signal's complex envelope in the kurtogram band (0 Gaussian) [-].
    velocity_rms_mm_s : float or None
        Broadband velocity r.m.s. in ``velocity_band_hz`` [mm/s] (acceleration records with fs > 2 kHz).
    velocity_band_hz : tuple of float or None
        Band of the velocity r.m.s. [Hz].
    rms_m_s2 : float or None
        ``rms`` in m/s² (records in g) [m/s²].
    """

    units: str
    rms: float
    peak: float
    ppv: float
    crest_factor: float
    kurtosis: float
    skewness: float
    prewhitened_kurtosis: float | None = None
    band_kurtosis: float | None = None
    velocity_rms_mm_s: float | None = None
    velocity_band_hz: tuple | None = None
    rms_m_s2: float | None = None


@dataclass(frozen=True)
class RouteAnalysis(_ResultBase):
    """One envelope-analysis route on one channel (inspectable on its own).

    Attributes
    ----------
    name : str
        Route name (``"ses"``: SES of the raw signal, whole band; ``"cpw_ses"``: cepstral prewhitening
        + SES; ``"drs_kurtogram_ses"``: discrete/random separation + fast kurtogram band + SES;
        ``"band_search"``: SES in the band chosen by the fault-frequency-constrained search).
    description : str
        What the route does, in words.
    band_hz : tuple of float
        Demodulation band ``(low, high)`` [Hz].
    spectral_kurtosis : float or None
        Spectral kurtosis of the band's complex envelope (0 for Gaussian noise) [-].
    n_bands_searched : int
        Bands the route chose from (Bonferroni factor of its false-alarm probability) [-].
    p_false : float
        False-alarm probability per searched line after the corrections for bands and lines [-].
    """

    name: str
    description: str
    band_hz: tuple
    spectral_kurtosis: float | None = None
    n_bands_searched: int = 1
    p_false: float = 1e-3


@dataclass(frozen=True)
class EnvelopeAnalysis(_ResultBase):
    """Envelope analysis of the analysed channel.

    Attributes
    ----------
    kurtogram : dict
        Summary of the fast kurtogram (level, band_index, center_hz, bandwidth_hz, max_kurtosis,
        null_threshold, impulsive) [Hz, -].
    ses_band_hz : tuple of float
        Band of the kurtogram SES ``(low, high)`` [Hz].
    prewhitened_kurtosis : float or None
        Kurtosis of the prewhitened signal [-].
    band_kurtosis : float or None
        Spectral kurtosis of the raw signal in ``ses_band_hz`` [-].
    band_kurtosis_threshold : float or None
        Gaussian-null level of the spectral kurtosis (1 % family-wise) [-].
    routes : tuple of RouteAnalysis
        Every envelope route run.
    order_domain : bool
        The envelope spectra are order spectra of the angular-resampled signal (speed varied).
    """

    kurtogram: dict
    ses_band_hz: tuple
    prewhitened_kurtosis: float | None = None
    band_kurtosis: float | None = None
    band_kurtosis_threshold: float | None = None
    routes: tuple = ()
    order_domain: bool = False


@dataclass(frozen=True)
class SpeedEstimate(_ResultBase):
    """The shaft speed used, where it came from, and how far the spectrum agrees with it.

    Attributes
    ----------
    shaft_hz : float
        Shaft frequency used for the analysis (mean over the record when the speed varies) [Hz].
    source : str
        ``"record"`` (the record's metadata), ``"given"`` (the caller), ``"estimated"`` (spectrum,
        within an explicit search range), ``"refined"`` (the spectrum, around the given or stored
        value), ``"tacho"`` or ``"profile"`` (a tacho channel or a speed-profile file).
    description : str
        The same in words, with the numbers.
    record_hz : float or None
        Speed stored in the record [Hz].
    given_hz : float or None
        Speed given by the caller [Hz].
    refined_hz : float or None
        Speed the spectrum supports (shaft and fault combs) within ``search_hz`` [Hz].
    search_hz : tuple of float or None
        Search range of the refinement or estimate ``(low, high)`` [Hz].
    tolerance : float
        Relative disagreement between nominal and refined speed that raises a warning [-].
    variation : float
        Peak-to-peak speed variation over the record relative to its mean (0 when not measured) [-].
    varying : bool
        ``variation`` exceeds ``tolerance``: the analysis ran in the order domain.
    profile_source : str or None
        ``"tacho"``, ``"file"``, ``"estimated"`` (phase of a shaft harmonic) or ``"ramp"`` (a speed ramp
        fitted to the shaft comb) when a speed profile was used, else None.
    """

    shaft_hz: float
    source: str
    description: str
    record_hz: float | None = None
    given_hz: float | None = None
    refined_hz: float | None = None
    search_hz: tuple | None = None
    tolerance: float = 0.02
    variation: float = 0.0
    varying: bool = False
    profile_source: str | None = None

    @property
    def nominal_hz(self) -> float | None:
        """The value the refinement started from: given, else stored [Hz]."""
        return self.given_hz if self.given_hz is not None else self.record_hz


@dataclass(frozen=True)
class DataQuality(_ResultBase):
    """Data-quality findings on the analysed channel that bear on the diagnosis.

    Attributes
    ----------
    ok : bool
        No finding that compromises the envelope analysis.
    discontinuities_s : tuple of float
        Times of step discontinuities (concatenated buffers, restarts) [s].
    dropouts_s : tuple of (float, float)
        Start and end of runs of constant samples (dropouts, zero fill) [s].
    clipped_fraction : float
        Share of samples at the record's extreme values (saturated converter) [-].
    segments_s : tuple of (float, float)
        Pieces of the record analysed (the whole record when there is no finding) [s].
    findings : tuple of str
        The findings in words.
    """

    ok: bool = True
    discontinuities_s: tuple = ()
    dropouts_s: tuple = ()
    clipped_fraction: float = 0.0
    segments_s: tuple = ()
    findings: tuple = ()


@dataclass(frozen=True)
class HarmonicLine(_ResultBase):
    """One row of the harmonic table (:func:`diagnostics.harmonics.harmonic_table`).

    Attributes
    ----------
    spectrum : str
        Spectrum name (``"raw"`` or an envelope route).
    family : str
        ``FTF``, ``BPFO``, ``BPFI``, ``BSF``, ``2xBSF`` or ``GMF``.
    harmonic, sideband : int
        Harmonic number and sideband index [-].
    expected_hz : float
        Kinematic frequency [Hz].
    order : float
        ``expected_hz / shaft_hz`` [-].
    search_hz : float
        Centre of the search window [Hz].
    anchored : bool
        Searched around ``h·f_1`` of a found fundamental.
    found_hz : float or None
        Frequency of the maximum in the window [Hz].
    amplitude, floor : float or None
        Maximum and local floor [unit of the spectrum].
    prominence_db, threshold_db : float or None
        Level over the floor and its significance threshold [dB].
    significant : bool
        ``prominence_db > threshold_db``.
    """

    spectrum: str
    family: str
    harmonic: int
    sideband: int
    expected_hz: float
    order: float
    search_hz: float
    anchored: bool
    found_hz: float | None
    amplitude: float | None
    floor: float | None
    prominence_db: float | None
    threshold_db: float | None
    significant: bool


@dataclass(frozen=True)
class Spectra:
    """Arrays of the analysed channel for plots (never in JSON).

    Attributes
    ----------
    raw : (ndarray, ndarray)
        Frequencies [Hz] and amplitude spectrum [units].
    ses : (ndarray, ndarray)
        Frequencies [Hz] and SES of the whole prewhitened band [-].
    ses_band : (ndarray, ndarray)
        Frequencies [Hz] and SES in the kurtogram band [-].
    kurtogram : diagnostics.envelope.Kurtogram
        The kurtogram map.
    routes : dict
        Route name -> (frequencies [Hz] or orders [-], SES) of every envelope route.
    prewhitened : ndarray or None
        The prewhitened signal (RMS 1).
    """

    raw: tuple
    ses: tuple
    ses_band: tuple
    kurtogram: object
    routes: dict = field(default_factory=dict)
    prewhitened: np.ndarray | None = None


EnvelopeAnalysis._nested = {"routes": RouteAnalysis}
