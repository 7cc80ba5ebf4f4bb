"""Antoni's fast kurtogram on the 1/3-binary tree (Antoni 2007): levels, the minimum bandwidth that keeps
a fault line and its sidebands, the computation from one forward FFT, and its result :class:`Kurtogram`."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from .. import _fft as sfft

from ..errors import InputError, check_range
from ..spectra import check_fs, check_signal
from .band import _tapered
from .prewhiten import _PREWHITENED_EDGE

__all__ = ["kurtogram_levels", "minimum_bandwidth", "fast_kurtogram", "Kurtogram"]


def kurtogram_levels(max_level):
    """Levels of the 1/3-binary tree up to ``max_level``: ``[(level, n_bands), …]``.

    ``n_bands`` runs over ``1, 2, 3, 4, 6, 8, 12, 16, …`` (``2**k`` and ``3·2**(k-1)``); the level is
    ``log2(n_bands)`` (so 1.585 for 3 bands, printed "1.6" by Antoni 2007).
    """
    check_range("max_level", max_level, 0, 16)
    out = [(0.0, 1)]
    k = 1
    while True:
        for nb in (2 ** k, 3 * 2 ** (k - 1)):
            lev = math.log2(nb)
            if lev <= max_level + 1e-9:
                out.append((lev, nb))
        if k > max_level:
            break
        k += 1
    return sorted(set(out))


def minimum_bandwidth(fault_hz, shaft_hz, *, n_harmonics=1):
    """Smallest kurtogram band [Hz] that still shows a fault line and its ``±f_s`` sidebands.

    The squared envelope of a band of width ``B`` has content up to ``B`` only, and the band must pass
    the carrier (resonance) with the fault harmonics and their sidebands on both sides (Smith & Randall
    2015, §4; Randall & Antoni 2011, §3.4). Hence ``B_min = 2·(n_harmonics·f_d,max + f_s)`` [Hz].

    Parameters
    ----------
    fault_hz : float or sequence of float
        Characteristic frequencies considered [Hz]; the largest counts.
    shaft_hz : float
        Shaft frequency [Hz] (sideband spacing of an inner-race fault).
    n_harmonics : int
        Fault harmonics the SES of the band must contain, >= 1.
    """
    fmax = float(np.max(np.atleast_1d(np.asarray(fault_hz, dtype=float))))
    check_range("fault_hz", fmax, 0.0, 1e6, low_open=True, unit="Hz")
    fsh = check_range("shaft_hz", shaft_hz, 0.0, 1e4, unit="Hz")
    if isinstance(n_harmonics, bool) or not isinstance(n_harmonics, (int, np.integer)) or n_harmonics < 1:
        raise InputError(f"n_harmonics must be an integer >= 1, got {n_harmonics!r}")
    return 2.0 * (n_harmonics * fmax + fsh)


@dataclass(frozen=True)
class Kurtogram:
    """Result of :func:`fast_kurtogram` (computed once, drawn later by the report).

    Attributes
    ----------
    levels : ndarray, shape (n_levels,)
        Tree levels ``log2(n_bands)`` [-].
    n_bands : ndarray of int, shape (n_levels,)
    kurtosis : ndarray, shape (n_levels, max_bands)
        Spectral kurtosis of the complex envelope of each band [-]; NaN where a level has fewer bands.
    fs_hz : float
        Sampling rate of the analysed signal [Hz].
    level, band_index : float, int
        Location of the maximum.
    center_hz, bandwidth_hz : float
        Centre and width of the selected band [Hz].
    max_kurtosis : float
        SK at the maximum [-].
    null_threshold : float
        SK a stationary Gaussian signal would exceed with probability 1 % anywhere in the map (Gaussian
        null, std ``2/√n`` per band, Bonferroni over all bands) [-]; for the impulsiveness test. Real
        healthy machines exceed it (CWRU 97.mat, healthy: SK 0.56 against 0.16): an SK above it shows
        that the background is not Gaussian, not that a bearing is damaged.
    """

    levels: np.ndarray
    n_bands: np.ndarray
    kurtosis: np.ndarray
    fs_hz: float
    level: float
    band_index: int
    center_hz: float
    bandwidth_hz: float
    max_kurtosis: float
    null_threshold: float

    @property
    def band(self):
        """Selected pass band ``(low, high)`` [Hz]."""
        return (self.center_hz - 0.5 * self.bandwidth_hz, self.center_hz + 0.5 * self.bandwidth_hz)

    @property
    def impulsive(self) -> bool:
        """True when the maximum SK exceeds the Gaussian-null threshold."""
        return bool(self.max_kurtosis > self.null_threshold)

    def plot(self, ax):
        """Draw the kurtogram on a matplotlib ``ax`` (SK per band and level; the selected band boxed).

        Nothing global is touched (no pyplot state, no rcParams); returns the image artist.
        """
        from matplotlib.patches import Rectangle

        n_lv, n_max = self.kurtosis.shape
        # resample every level to the finest band grid so the map is a rectangle
        grid = np.full((n_lv, n_max), np.nan)
        for i, nb in enumerate(self.n_bands):
            grid[i] = np.repeat(self.kurtosis[i, :nb], n_max // nb)[:n_max] if n_max % nb == 0 else \
                np.interp(np.linspace(0, nb - 1e-9, n_max), np.arange(nb), self.kurtosis[i, :nb])
        img = ax.imshow(grid, aspect="auto", origin="upper", interpolation="nearest",
                        extent=(0.0, self.fs_hz / 2.0, n_lv - 0.5, -0.5))
        ax.set_yticks(range(n_lv))
        ax.set_yticklabels([f"{lv:.1f}" for lv in self.levels])
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("level")
        i = int(np.argmin(np.abs(self.levels - self.level)))
        lo, hi = self.band
        ax.add_patch(Rectangle((lo, i - 0.5), hi - lo, 1.0, fill=False, lw=1.5, ec="w"))
        return img

    def to_dict(self) -> dict:
        return {
            "level": self.level, "band_index": self.band_index, "center_hz": self.center_hz,
            "bandwidth_hz": self.bandwidth_hz, "max_kurtosis": self.max_kurtosis,
            "null_threshold": self.null_threshold, "impulsive": self.impulsive,
        }


def fast_kurtogram(x, fs, *, max_level=None, min_bandwidth_hz=None, min_envelope_samples=256):
    """Antoni's fast kurtogram on the 1/3-binary tree, with a level cap and a minimum bandwidth.

    Each level ``L`` splits ``[0, fs/2]`` into ``2**L`` equal bands (``1, 2, 3, 4, 6, 8, …``); the spectral
    kurtosis of the complex envelope of every band, ``K = <|c|⁴>/<|c|²>² − 2`` (Antoni & Randall 2006),
    is computed with ideal FFT band filters from one forward FFT of the record.

    Parameters
    ----------
    x : array_like, 1-D
        Signal [U] (prewhiten it first to keep discrete lines out of the SK).
    fs : float
        Sampling rate [Hz].
    max_level : float, optional
        Deepest level allowed (level cap), in [0, 12]; default as deep as the other limits allow.
    min_bandwidth_hz : float, optional
        Bands narrower than this are not computed [Hz] — tie it to the fault frequencies and their
        sidebands with :func:`minimum_bandwidth`. Default ``fs/2**max_level``.
    min_envelope_samples : int
        A band must hold at least this many independent envelope samples (caps the level for short
        records, since the SK estimate has std ``≈ 2/√n``), >= 16.

    Returns
    -------
    Kurtogram
    """
    fs = check_fs(fs)
    a = check_signal(x, -1)
    if a.ndim != 1:
        raise InputError(f"x must be 1-D for the kurtogram, got shape {a.shape}")
    if isinstance(min_envelope_samples, bool) or not isinstance(min_envelope_samples, (int, np.integer)) \
            or min_envelope_samples < 16:
        raise InputError(f"min_envelope_samples must be an integer >= 16, got {min_envelope_samples!r}")
    n = a.size
    cap = _kurtogram_cap(n, fs, max_level, min_bandwidth_hz, min_envelope_samples)
    nfft = sfft.next_fast_len(n, real=True)
    spec = sfft.rfft(_tapered(a), n=nfft)
    return _kurtogram_from_spec(spec, n, nfft, fs, cap)


def _kurtogram_cap(n, fs, max_level, min_bandwidth_hz, min_envelope_samples):
    """Deepest level allowed by the record length, the level cap and the minimum bandwidth."""
    # every band must still hold min_envelope_samples envelope samples: n / 2**L >= m
    cap = math.log2(max(n / float(min_envelope_samples), 1.0))
    if max_level is not None:
        cap = min(cap, check_range("max_level", max_level, 0, 12))
    if min_bandwidth_hz is not None:
        bmin = check_range("min_bandwidth_hz", min_bandwidth_hz, 0.0, fs / 2.0, unit="Hz")
        if bmin > 0:
            cap = min(cap, math.log2(fs / 2.0 / bmin))
    return max(cap, 0.0)


def _kurtogram_from_spec(spec, n, nfft, fs, cap):
    """Kurtogram core on the rfft ``spec`` (length ``nfft//2+1``) of an ``n``-sample record, levels <= cap.

    The band envelopes are computed in single precision (the SK needs far less than float32's
    ~140 dB of dynamic range), which halves the cost of the inverse FFTs.
    """
    levels = kurtogram_levels(cap)
    spec = spec.astype(np.complex64, copy=False)
    nbins = spec.size - 1  # bins 0 .. nfft/2 span [0, fs/2]; use 0 .. nbins-1
    max_bands = max(nb for _, nb in levels)
    K = np.full((len(levels), max_bands), np.nan)
    n_eff = np.zeros(len(levels))
    for i, (lev, nb) in enumerate(levels):
        m = nbins // nb
        starts = np.rint(np.arange(nb) * (nbins / nb)).astype(np.intp)
        blocks = spec[starts[:, None] + np.arange(m)[None, :]]
        if nb == 1:
            blocks[:, 0] = 0.0
        length = sfft.next_fast_len(m)
        c = sfft.ifft(blocks, n=length, axis=-1)
        valid = max(2, int(math.floor(length * n / nfft)))
        # leave out the record's ends (_PREWHITENED_EDGE): whitening puts transients there that
        # dominate the SK of narrow low-frequency bands (see _trimmed_kurtosis)
        cut = int(_PREWHITENED_EDGE * valid) if valid >= 100 else 0
        p = c[:, cut:valid - cut]
        p2 = p.real ** 2 + p.imag ** 2
        m2 = p2.mean(axis=-1)
        m4 = (p2 * p2).mean(axis=-1)
        with np.errstate(invalid="ignore", divide="ignore"):
            K[i, :nb] = np.where(m2 > 0, m4 / (m2 * m2) - 2.0, 0.0)
        # independent envelope samples of a band of width fs/(2 nb) over n/fs seconds
        n_eff[i] = n * (valid - 2 * cut) / valid / (2.0 * nb)
    i_best, j_best = np.unravel_index(np.nanargmax(K), K.shape)
    lev, nb = levels[i_best]
    bw = fs / 2.0 / nb
    total_bands = sum(nb_ for _, nb_ in levels)
    # Gaussian null: K_hat ~ N(0, 4/n_eff); one-sided 1 % family-wise (Bonferroni) threshold
    # (the standard library's inverse normal CDF: within 1 ulp of scipy.stats.norm.isf, without its import)
    from statistics import NormalDist

    z = -NormalDist().inv_cdf(0.01 / total_bands)
    thr = float(np.max(z * 2.0 / np.sqrt(n_eff)))
    return Kurtogram(
        levels=np.array([lv for lv, _ in levels]),
        n_bands=np.array([b for _, b in levels]),
        kurtosis=K,
        fs_hz=fs,
        level=float(lev),
        band_index=int(j_best),
        center_hz=(j_best + 0.5) * bw,
        bandwidth_hz=bw,
        max_kurtosis=float(K[i_best, j_best]),
        null_threshold=thr,
    )
