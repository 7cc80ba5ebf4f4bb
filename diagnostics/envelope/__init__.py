"""Envelope analysis: cepstral prewhitening, FFT band-pass + Hilbert squared envelope spectrum (SES),
and Antoni's fast kurtogram on the 1/3-binary tree for the choice of the band.

References
----------
* Antoni J. (2007) Fast computation of the kurtogram for the detection of transient faults.
  MSSP 21:108–124 — the 1/3-binary tree of levels ``0, 1, 1.6, 2, 2.6, …``; level ``L`` splits
  ``[0, fs/2]`` into ``2**L`` equal bands (``1, 2, 3, 4, 6, 8, 12, …`` bands).
* Antoni J., Randall R.B. (2006) The spectral kurtosis: application to the vibratory surveillance and
  diagnostics of rotating machines. MSSP 20:308–331 — SK of a complex envelope
  ``K = <|c|⁴>/<|c|²>² − 2``: 0 for stationary Gaussian noise, −1 for a pure tone, large for impulses;
  its standard deviation under the Gaussian null is ``≈ 2/√n`` for ``n`` independent envelope samples.
* Sawalhi N., Randall R.B., Borghesani P. (2013) Cepstral prewhitening: ``x_w = IFFT(X/|X|)`` sets
  the real cepstrum to zero outside quefrency 0 and removes discrete (gear, shaft) lines.
* Randall R.B., Antoni J. (2011) Rolling element bearing diagnostics — a tutorial. MSSP 25:485–520;
  Smith W.A., Randall R.B. (2015) Rolling element bearing diagnostics using the CWRU data: a benchmark
  study. MSSP 64–65:100–131 — the squared envelope spectrum of the (prewhitened) band-passed signal
  as the reference diagnostic, and the advice to keep the kurtogram's band wide enough to contain the
  fault frequency and its sidebands.

Implementation notes: the band-pass is an ideal (brick-wall) FFT filter and the analytic signal comes
from the positive-frequency bins only (the "Hilbert route" done in the frequency domain). For the SES
the band is shifted to baseband and decimated losslessly (the squared envelope of a band of width
``B`` has no content above ``B``), so the SES costs one forward FFT of the record and FFTs of the
band's length. The kurtogram re-uses one forward FFT of the record for every level: each level is a
batched inverse FFT of equal-width bin blocks. Records are zero-padded to fast FFT lengths; envelope
statistics use only the samples that correspond to real data, and those of a prewhitened record
(kurtogram SK, prewhitened kurtosis) leave out 5 % at each end, where whitening turns the leakage of
strong discrete lines into transients (measured on CWRU records:
:func:`racewave.diagnostics.envelope.prewhiten._trimmed_kurtosis`).

Modules: :mod:`.band` (taper, band-pass, envelopes, spectral kurtosis), :mod:`.ses` (squared envelope
spectrum), :mod:`.prewhiten` (cepstral prewhitening), :mod:`.kurtogram` (fast kurtogram),
:mod:`.chain` (:func:`analyse_envelope`).
"""
from .band import band_kurtosis, squared_envelope
from .chain import analyse_envelope
from .kurtogram import Kurtogram, fast_kurtogram, kurtogram_levels, minimum_bandwidth
from .prewhiten import prewhiten_cepstral
from .ses import squared_envelope_spectrum

__all__ = [
    "prewhiten_cepstral",
    "squared_envelope",
    "band_kurtosis",
    "squared_envelope_spectrum",
    "kurtogram_levels",
    "minimum_bandwidth",
    "fast_kurtogram",
    "analyse_envelope",
    "Kurtogram",
]
