"""Shaft speed from the spectrum: refinement of a nominal speed by the shaft-harmonic comb, and a speed
profile for records whose speed drifts.

* :func:`shaft_comb` — for every candidate shaft frequency ``f`` in a search range, the comb statistic
  ``C(f)``: the prominence [dB] of the amplitude spectrum over its local floor at ``k·f``,
  ``k = 1..K``, averaged over the lowest 75 % of the ``K`` harmonics (a trimmed mean). Every shaft-locked
  machine shows a ladder of shaft harmonics (unbalance, misalignment, looseness, electrical and mesh
  sidebands); the trimmed mean asks for *most* of them, so a strong family of other lines (a fault
  ladder at BPFO = 3.25·f_s, which lines up with every third harmonic of ``BPFO/3``) cannot win.
* :func:`refine_shaft_speed` — the maximum of ``C`` within ``±search`` of a nominal speed, and whether
  the spectrum *supports* it: its distance above the median of ``C`` over the range, in robust
  standard deviations (``1.4826·MAD``), must exceed the one-sided Gaussian quantile of a 1e-3
  family-wise false-alarm probability with a Bonferroni correction over the candidates (one per
  ``df/K`` of the range: combs that far apart see different bins at their highest harmonic). Without
  support the nominal speed is kept.
* :func:`estimate_speed_profile` — the same refinement on short windows (a tacholess speed profile), with
  the relative variation over the record, for order tracking when the speed drifts.
* :func:`estimate_speed_ramp` — tacholess order tracking of a speed ramp where no single shaft harmonic
  is strong enough to follow: the slope of ``f_s(t) = f̄·(1 + a·(t/T − ½))`` that makes the shaft comb
  of the order-tracked record stand out most (a dechirping search), coarse to fine, with a Bonferroni
  correction over the slopes tried.

The floor is a running median over half a shaft order, computed on blocks and interpolated (cost
``O(N)``). Comb frequencies are looked up at the nearest bin and its two neighbours (the maximum), so
the statistic does not depend on where a line falls between bins.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from . import _fft as sfft
from statistics import NormalDist  # inverse normal CDF without importing scipy.stats (start-up cost)

from .errors import InputError, check_range
from .spectra import amplitude_spectrum, check_fs, check_signal

__all__ = ["SpeedFit", "shaft_comb", "refine_shaft_speed", "estimate_speed_profile", "SpeedProfile",
           "estimate_speed_ramp", "RampFit", "DEFAULT_SEARCH"]

#: default relative half-width of the refinement search around a nominal speed [-]
DEFAULT_SEARCH = 0.08
_TRIM = 0.75
_MAX_HARMONICS = 40
_ALPHA = 1e-3
#: shaft revolutions a record needs before the refinement searches beyond the tolerance: in shorter records
#: a strong fault ladder in the raw spectrum (BPFI = 4.75·f_s is 5 × (0.95·f_s)) outweighs the shaft comb
_MIN_REVOLUTIONS = 50


@dataclass(frozen=True)
class SpeedFit:
    """Result of :func:`refine_shaft_speed`.

    Attributes
    ----------
    shaft_hz : float
        Best candidate shaft frequency [Hz].
    nominal_hz : float
        Centre of the search [Hz].
    search_hz : (float, float)
        Search range [Hz].
    comb_db : float
        Comb statistic at ``shaft_hz`` (trimmed mean prominence of the harmonics) [dB].
    z : float
        Its distance above the median of the comb over the range, in robust standard deviations [-].
    z_critical : float
        Level ``z`` must exceed (1e-3 family-wise, Bonferroni over the candidates) [-].
    n_harmonics : int
        Shaft harmonics in the comb [-].
    """

    shaft_hz: float
    nominal_hz: float
    search_hz: tuple
    comb_db: float
    z: float
    z_critical: float
    n_harmonics: int

    @property
    def supported(self) -> bool:
        """The comb maximum stands out of the range: the spectrum supports ``shaft_hz``."""
        return bool(self.z > self.z_critical)


def _local_prominence(f, amp, width_hz):
    """``20·log10(amp / floor)`` [dB] with the floor a running median of ``width_hz`` (block medians)."""
    df = f[1] - f[0]
    ldb = 20.0 * np.log10(np.maximum(amp, np.finfo(float).tiny))
    w = max(8, int(round(width_hz / df)))
    nblk = ldb.size // w
    if nblk < 2:
        return ldb - np.median(ldb)
    blocks = np.median(ldb[: nblk * w].reshape(nblk, w), axis=1)
    centres = (np.arange(nblk) + 0.5) * w
    floor = np.interp(np.arange(ldb.size), centres, blocks)
    return ldb - floor


def shaft_comb(f, amp, candidates_hz, *, n_harmonics=None):
    """Comb statistic ``C`` [dB] at each candidate shaft frequency (module docstring).

    Parameters
    ----------
    f : ndarray
        Uniform frequency axis [Hz] of ``amp``.
    amp : ndarray
        Amplitude spectrum [any unit].
    candidates_hz : ndarray
        Candidate shaft frequencies [Hz].
    n_harmonics : int, optional
        Harmonics in the comb; default as many as fit below 90 % of ``f[-1]``, at most 40.

    Returns
    -------
    (ndarray, int)
        ``C`` per candidate [dB] and the number of harmonics used.
    """
    f = np.asarray(f, dtype=float)
    cand = np.asarray(candidates_hz, dtype=float)
    df = f[1] - f[0]
    top = float(cand.max())
    k_max = int(min(_MAX_HARMONICS, math.floor(0.9 * f[-1] / top)))
    K = k_max if n_harmonics is None else min(int(n_harmonics), k_max)
    if K < 2:
        raise InputError(f"the spectrum (up to {f[-1]:g} Hz) holds fewer than 2 harmonics of {top:g} Hz")
    sub = f <= (K + 1) * top
    prom = np.clip(_local_prominence(f[sub], amp[sub], 0.5 * float(cand.min())), 0.0, None)
    p3 = np.maximum(prom, np.maximum(np.roll(prom, 1), np.roll(prom, -1)))
    idx = np.rint(np.outer(cand, np.arange(1, K + 1)) / df).astype(np.intp)
    np.clip(idx, 0, p3.size - 1, out=idx)
    vals = p3[idx]
    keep = max(1, int(math.floor(_TRIM * K)))
    vals = np.partition(vals, keep - 1, axis=1)[:, :keep]
    return vals.mean(axis=1), K


def refine_shaft_speed(f, amp, nominal_hz, *, search=DEFAULT_SEARCH, search_hz=None, near=None) -> SpeedFit:
    """Shaft frequency supported by the spectrum near ``nominal_hz`` (module docstring).

    Parameters
    ----------
    f, amp : ndarray
        Amplitude spectrum of the record ([Hz], [any unit]).
    nominal_hz : float
        Given or stored shaft frequency [Hz].
    search : float
        Relative half-width of the search, in (0, 0.5] [-].
    search_hz : (float, float), optional
        Explicit search range [Hz] instead of ``±search``.
    near : float, optional
        Relative half-width [-] of an inner range around ``nominal_hz``: the maximum is taken there,
        against the null statistics (median, spread) of the whole search range, and the Bonferroni
        correction counts only the inner candidates.
    """
    nominal = check_range("nominal_hz", nominal_hz, 0.0, 1e4, low_open=True, unit="Hz")
    f = np.asarray(f, dtype=float)
    amp = np.asarray(amp, dtype=float)
    if search_hz is None:
        rel = check_range("search", search, 0.0, 0.5, low_open=True)
        lo, hi = nominal * (1 - rel), nominal * (1 + rel)
    else:
        lo, hi = (float(v) for v in search_hz)
        check_range("search_hz[0]", lo, 0.0, None, low_open=True, unit="Hz")
        check_range("search_hz[1]", hi, lo, None, low_open=True, unit="Hz")
    df = f[1] - f[0]
    k_guess = int(min(_MAX_HARMONICS, max(2, math.floor(0.9 * f[-1] / hi))))
    step = df / k_guess
    cand = np.arange(lo, hi + 0.5 * step, step)
    comb, K = shaft_comb(f, amp, cand)
    med = float(np.median(comb))
    sigma = 1.4826 * float(np.median(np.abs(comb - med)))
    pick = np.ones(cand.size, dtype=bool)
    if near is not None:
        pick = np.abs(cand / nominal - 1.0) <= float(near)
        if not pick.any():
            pick[int(np.argmin(np.abs(cand - nominal)))] = True
    sub = np.flatnonzero(pick)
    i = int(sub[np.argmax(comb[sub])])
    best = float(cand[i])
    if 0 < i < cand.size - 1:  # parabolic refinement of the maximum
        y0, y1, y2 = comb[i - 1], comb[i], comb[i + 1]
        den = y0 - 2 * y1 + y2
        if den < 0:
            best += float(np.clip(0.5 * (y0 - y2) / den, -1, 1)) * step
    z = (float(comb[i]) - med) / sigma if sigma > 0 else (math.inf if comb[i] > med else 0.0)
    # combs of candidates more than df/K apart see different bins at their highest harmonics: count the
    # candidates at that spacing as independent (conservative)
    width = float(cand[sub[-1]] - cand[sub[0]]) + step
    n_indep = max(1.0, width * K / df)
    z_crit = float(-NormalDist().inv_cdf(_ALPHA / n_indep))
    return SpeedFit(shaft_hz=best, nominal_hz=nominal, search_hz=(lo, hi), comb_db=float(comb[i]), z=float(z),
                    z_critical=z_crit, n_harmonics=int(K))


@dataclass(frozen=True)
class SpeedProfile:
    """Tacholess speed profile (:func:`estimate_speed_profile`).

    Attributes
    ----------
    times_s : ndarray
        Window centres [s].
    speeds_hz : ndarray
        Shaft frequency in each window [Hz] (NaN where the window's comb is not supported).
    speed_hz : ndarray
        Shaft frequency at every sample [Hz] (interpolated between supported windows).
    variation : float
        ``(max - min) / mean`` of the supported window speeds [-].
    n_supported : int
        Windows whose comb is supported [-].
    """

    times_s: np.ndarray
    speeds_hz: np.ndarray
    speed_hz: np.ndarray
    variation: float
    n_supported: int


def estimate_speed_profile(x, fs, nominal_hz, *, window_s=None, search=0.15, max_step=0.04) -> SpeedProfile:
    """Speed profile ``f_s(t)`` from the shaft comb in short windows (no tacho).

    Each window (default ``max(0.5 s, 20 shaft revolutions)``, half overlapping) gives a
    :func:`refine_shaft_speed` estimate within ``±search`` of ``nominal_hz``; consecutive windows may
    differ by at most ``max_step`` (relative) — a jump larger than that is a locking error, and the
    window is dropped. The profile is interpolated linearly to every sample (constant beyond the
    first and last window).

    Parameters
    ----------
    x : array_like, 1-D
        Signal [U].
    fs : float
        Sampling rate [Hz].
    nominal_hz : float
        Mean or nominal shaft frequency [Hz].
    window_s : float, optional
        Window length [s].
    search : float
        Relative half-width of each window's search [-].
    max_step : float
        Largest relative change between consecutive supported windows [-].
    """
    fs = check_fs(fs)
    a = check_signal(x, -1)
    if a.ndim != 1:
        raise InputError(f"x must be 1-D, got shape {a.shape}")
    nominal = check_range("nominal_hz", nominal_hz, 0.0, 1e4, low_open=True, unit="Hz")
    w = max(0.5, 20.0 / nominal) if window_s is None else check_range("window_s", window_s, 0.0, None,
                                                                        low_open=True, unit="s")
    nw = int(round(w * fs))
    if nw > a.size:
        raise InputError(f"window_s ({w:g} s) is longer than the record ({a.size / fs:g} s)")
    hop = max(1, nw // 2)
    starts = np.arange(0, a.size - nw + 1, hop)
    speeds = np.full(starts.size, np.nan)
    nfft = sfft.next_fast_len(nw, real=True)
    for j, s in enumerate(starts):
        fj, aj = amplitude_spectrum(a[s:s + nw], fs, nfft=nfft)
        fit = refine_shaft_speed(fj, aj, nominal, search=search)
        if fit.supported:
            speeds[j] = fit.shaft_hz
    # drop isolated jumps (locking on another comb): compare with the median of the supported windows
    ok = np.isfinite(speeds)
    if ok.sum() >= 3:
        med = np.median(speeds[ok])
        prev = np.nan
        for j in range(speeds.size):
            if not np.isfinite(speeds[j]):
                continue
            ref = prev if np.isfinite(prev) else med
            if abs(speeds[j] / ref - 1.0) > max_step * max(1, 1):
                if np.isfinite(prev) and abs(speeds[j] / med - 1.0) > search:
                    speeds[j] = np.nan
                    continue
            prev = speeds[j]
    ok = np.isfinite(speeds)
    tc = (starts + 0.5 * nw) / fs
    t = np.arange(a.size) / fs
    if ok.sum() == 0:
        return SpeedProfile(tc, speeds, np.full(a.size, nominal), 0.0, 0)
    prof = np.interp(t, tc[ok], speeds[ok])
    sv = speeds[ok]
    return SpeedProfile(tc, speeds, prof, float((sv.max() - sv.min()) / sv.mean()), int(ok.sum()))


#: harmonics × revolutions of the coarse ramp search: the slope step 4/(K·revolutions) keeps the phase
#: error of the K-th harmonic within a quarter cycle, so this fixes the number of slopes tried
#: (``0.5·spread·_RAMP_LINES``) whatever the record's length; long records reach the same comb
#: significance with fewer harmonics
_RAMP_LINES = 1500
_RAMP_FINE_HARMONICS = 40


@dataclass(frozen=True)
class RampFit:
    """Result of :func:`estimate_speed_ramp`.

    Attributes
    ----------
    shaft_hz : float
        Mean shaft frequency over the record [Hz].
    slope : float
        Relative change of the speed from the start to the end of the record, ``a`` [-].
    z : float
        Comb statistic of the order-tracked record at the best slope, in robust standard deviations [-].
    z_critical : float
        Level ``z`` must exceed: 1e-3 family-wise over the comb candidates and the slopes tried [-].
    n_slopes : int
        Slopes tried in the coarse stage (the Bonferroni count) [-].
    n_samples : int
        Samples of the record [-].
    fs_hz : float
        Sampling rate of the record [Hz].

    The speed and the shaft angle at every sample (:attr:`speed_hz`, :attr:`angle`) are a record's worth
    each; they are computed when asked for, not held.
    """

    shaft_hz: float
    slope: float
    z: float
    z_critical: float
    n_slopes: int
    n_samples: int
    fs_hz: float

    @property
    def speed_hz(self) -> np.ndarray:
        """Shaft frequency at every sample, ``f̄·(1 + a·(t/T − ½))`` [Hz]."""
        speed = np.arange(self.n_samples, dtype=np.float64)
        speed /= self.n_samples - 1
        speed -= 0.5
        speed *= self.slope
        speed += 1
        speed *= self.shaft_hz
        return speed

    @property
    def angle(self) -> np.ndarray:
        """Shaft angle at every sample, the integral of :attr:`speed_hz` from the first sample [rad]
        (starts at 0), computed in two arrays in place."""
        n = self.n_samples
        tau = np.arange(n, dtype=np.float64)
        tau /= n - 1
        tau -= 0.5
        angle = tau * tau
        angle -= 0.25
        angle *= 0.5 * self.slope
        tau += 0.5
        tau += angle
        angle = tau
        del tau
        angle *= 2 * np.pi * self.shaft_hz * ((n - 1) / self.fs_hz)
        return angle

    @property
    def supported(self) -> bool:
        """The comb of the order-tracked record stands out beyond the slopes tried."""
        return bool(self.z > self.z_critical)


#: most polyphase components of :func:`_low_band` (each is ``1/P`` of the record)
_MAX_PHASES = 16


def _band_bins(n, fs, f_top):
    """Samples ``m`` of the record low-passed at about ``f_top`` [Hz] and decimated, and the spectrum bins
    ``m//2 + 1`` that it keeps."""
    m = int(min(n, max(16, math.ceil(2.5 * f_top * n / fs))))
    return m, m // 2 + 1


def _low_band(a, keep):
    """The first ``keep`` bins of ``rfft(a − mean(a))`` (``a`` 1-D of ``n`` samples), bin 0 set to 0.

    Without the whole record's spectrum: for a divisor ``P`` of ``n`` (at most :data:`_MAX_PHASES`, with
    ``n/P`` long enough for ``keep`` bins), ``X[k] = Σ_p e^{−2πikp/n}·X_p[k]`` where ``X_p`` is the
    ``n/P``-point DFT of the polyphase component ``a[p::P]``; only one component and its spectrum are held
    at a time. Where ``n`` has no such divisor the whole spectrum is computed and cut.
    """
    n = a.size
    phases = next((p for p in range(_MAX_PHASES, 1, -1) if n % p == 0 and (n // p) // 2 + 1 >= keep), 1)
    if phases == 1:
        band = sfft.rfft(a)[:keep].copy()
    else:
        k = np.arange(keep, dtype=np.float64)
        band = np.zeros(keep, dtype=np.complex128)
        for p in range(phases):
            comp = sfft.rfft(a[p::phases])[:keep]
            if p:
                comp *= np.exp((-2j * np.pi * p / n) * k)
            band += comp
            del comp
    band[0] = 0.0  # the mean removed
    return band


def _lowpass(band, n, fs, f_top):
    """The record (the head ``band`` of its rfft, ``n`` samples) low-passed at about ``f_top`` and
    decimated, with its new rate [Hz]; ``f_top`` at most the Nyquist frequency."""
    m, keep = _band_bins(n, fs, f_top)
    y = sfft.irfft(band[:keep], n=m) * (m / n)
    return y, fs * m / n


def _ramp_comb(y, fs_d, nominal_hz, slope, n_harmonics, search):
    """:func:`refine_shaft_speed` of ``y`` order-tracked along the ramp of ``slope`` (linear interpolation)."""
    n = y.size
    duration = (n - 1) / fs_d
    tau = np.arange(n) / (n - 1) - 0.5
    rev = nominal_hz * duration * (tau + 0.5 + 0.5 * slope * (tau * tau - 0.25))
    spr = 2 * int(math.ceil((n_harmonics + 1) * (1 + search) / 0.9))
    grid = np.arange(0.0, rev[-1], 1.0 / spr)
    fo, ao = amplitude_spectrum(np.interp(grid, rev, y), spr * nominal_hz)
    return refine_shaft_speed(fo, ao, nominal_hz, search=search)


def estimate_speed_ramp(x, fs, nominal_hz, *, spread=0.15, search=DEFAULT_SEARCH) -> RampFit:
    """Speed ramp of a record whose shaft comb is smeared by a drifting speed (module docstring).

    The record is low-passed and decimated once (the comb needs the first 40 shaft harmonics); for each
    slope ``a`` in ``[−2·spread, 2·spread]`` it is resampled at equal increments of the ramp's shaft
    angle and the shaft comb of its order spectrum is refined within ``±search`` of ``nominal_hz``
    (:func:`refine_shaft_speed`). The coarse stage uses ``K = 1500 / revolutions`` harmonics (5 to 40)
    and slope steps of ``4/(K·revolutions)``; each finer stage doubles the harmonics (up to 40) and
    halves the step within four steps of the previous optimum.

    Parameters
    ----------
    x : array_like, 1-D
        Signal [U].
    fs : float
        Sampling rate [Hz].
    nominal_hz : float
        Nominal (mean) shaft frequency [Hz].
    spread : float
        Largest relative deviation of the speed from its mean at the record's ends, in (0, 0.3] [-].
    search : float
        Relative half-width of the mean-speed search, in (0, 0.2] [-].
    """
    fs = check_fs(fs)
    a = check_signal(x, -1)
    if a.ndim != 1:
        raise InputError(f"x must be 1-D, got shape {a.shape}")
    nominal = check_range("nominal_hz", nominal_hz, 0.0, 1e4, low_open=True, unit="Hz")
    spread = check_range("spread", spread, 0.0, 0.3, low_open=True)
    search = check_range("search", search, 0.0, 0.2, low_open=True)
    n = a.size
    n_rev = nominal * (n - 1) / fs
    if n_rev < 10:
        raise InputError(f"the record covers only {n_rev:.3g} shaft revolutions; a speed ramp needs 10")
    top = (1 + spread) * (1 + search) * nominal
    k_coarse = int(np.clip(round(_RAMP_LINES / n_rev), 5, _RAMP_FINE_HARMONICS))
    f_tops = [min(0.5 * fs, (k + 2) * top) for k in (k_coarse, _RAMP_FINE_HARMONICS)]
    band = _low_band(a, max(_band_bins(n, fs, f)[1] for f in f_tops))  # the shaft band, not the whole spectrum
    y_c, fs_c = _lowpass(band, n, fs, f_tops[0])
    step = 4.0 / (k_coarse * n_rev)
    slopes = np.arange(-2 * spread, 2 * spread + 0.5 * step, step)
    coarse = [(_ramp_comb(y_c, fs_c, nominal, s, k_coarse, search).z, s) for s in slopes]
    z_c, s_c = max(coarse)
    k, best = k_coarse, None
    while k < _RAMP_FINE_HARMONICS:  # doubling the harmonics halves the step, within 4 steps of the last best
        k_next = min(2 * k, _RAMP_FINE_HARMONICS)
        y_f, fs_f = _lowpass(band, n, fs, min(0.5 * fs, (k_next + 2) * top))
        fine_step = 4.0 / (k_next * n_rev)
        best = None
        for s in s_c + np.arange(-4 * step, 4 * step + 0.5 * fine_step, fine_step):
            fit = _ramp_comb(y_f, fs_f, nominal, float(s), k_next, search)
            if best is None or fit.z > best[0].z:
                best = (fit, float(s))
        k, step, s_c = k_next, fine_step, best[1]
    if best is None:
        best = (_ramp_comb(y_c, fs_c, nominal, s_c, k_coarse, search), float(s_c))
    fit, slope = best
    p_each = NormalDist().cdf(-fit.z_critical) / slopes.size
    z_crit = float(-NormalDist().inv_cdf(p_each))
    return RampFit(shaft_hz=float(fit.shaft_hz), slope=slope, z=float(fit.z), z_critical=z_crit,
                   n_slopes=int(slopes.size), n_samples=int(n), fs_hz=float(fs))


def resolve_speed(f, amp, *, given_hz=None, record_hz=None, estimate_hz=None, search=DEFAULT_SEARCH,
                  tolerance=0.02):
    """The shaft speed to analyse with, from the given and stored values and the spectrum.

    * ``estimate_hz`` (a search range ``(low, high)`` [Hz]): the comb maximum in that range, supported or
      not (an explicit request); compared with the stored value.
    * Otherwise each of the given and the stored speed is refined within ``±search``
      (:func:`refine_shaft_speed`); a record of fewer than 50 revolutions only within ``±tolerance``
      (in so short a record a strong fault ladder of the raw spectrum can outweigh the shaft comb).
      A supported refinement is used; a refined value further than
      ``tolerance`` from its nominal one raises a warning. When the given and stored speeds disagree by
      more than ``tolerance``, the one the spectrum supports better wins and a warning says so: a
      user-given speed never silently overrides a stored one the spectrum supports. When the spectrum
      supports neither, the given speed is used as it is (with a warning), else the stored one.
    * ``search = 0`` turns refinement off (the given, else the stored value is used as it is).

    Parameters
    ----------
    f, amp : ndarray
        Amplitude spectrum [Hz], [any unit] of the reference channel.
    given_hz, record_hz : float, optional
        Speed given by the caller and stored in the record [Hz].
    estimate_hz : (float, float), optional
        Explicit search range [Hz].
    search : float
        Relative half-width of the refinement around a nominal value, in [0, 0.5] [-].
    tolerance : float
        Relative disagreement that raises a warning [-].

    Returns
    -------
    (SpeedEstimate, list of str)
        The speed and the warnings.
    """
    from .results import SpeedEstimate

    warnings = []
    if estimate_hz is not None:
        lo, hi = (float(v) for v in estimate_hz)
        fit = refine_shaft_speed(f, amp, 0.5 * (lo + hi), search_hz=(lo, hi))
        desc = (f"estimated from the shaft-harmonic comb in [{lo:g}, {hi:g}] Hz"
                + ("" if fit.supported else " (comb not significant: low confidence)"))
        if not fit.supported:
            warnings.append(f"the shaft-harmonic comb in [{lo:g}, {hi:g}] Hz is not significant (z {fit.z:.1f} <= "
                            f"{fit.z_critical:.1f}); the estimate {fit.shaft_hz:.3f} Hz is uncertain")
        if record_hz is not None and abs(fit.shaft_hz / record_hz - 1) > tolerance:
            warnings.append(f"estimated shaft speed {fit.shaft_hz:.3f} Hz differs from the record's {record_hz:.3f} Hz "
                            f"by more than {100 * tolerance:g} %")
        return SpeedEstimate(shaft_hz=fit.shaft_hz, source="estimated", description=desc, record_hz=record_hz,
                             given_hz=given_hz, refined_hz=fit.shaft_hz, search_hz=(lo, hi),
                             tolerance=tolerance), warnings
    if given_hz is None and record_hz is None:
        raise InputError("shaft speed unknown: give shaft_hz (--rpm/--shaft-hz) or estimate_speed")
    search = check_range("search", search, 0.0, 0.5)
    nominal_src = "given" if given_hz is not None else "record"
    nominal = given_hz if given_hz is not None else record_hz

    def plain(value, src, note=""):
        desc = ("given" if src == "given" else "record metadata") + note
        return SpeedEstimate(shaft_hz=float(value), source=src, description=desc, record_hz=record_hz,
                             given_hz=given_hz, tolerance=tolerance)

    if search == 0.0:
        return plain(nominal, nominal_src), warnings
    def fit_near(nominal_hz):
        # first within the tolerance of the nominal value, and only without support there within the search;
        # a record of fewer than _MIN_REVOLUTIONS revolutions is searched within the tolerance only
        if nominal_hz * duration_s >= _MIN_REVOLUTIONS:
            return refine_shaft_speed(f, amp, nominal_hz, search=search)
        return refine_shaft_speed(f, amp, nominal_hz, search=search, near=min(search, max(tolerance, 1e-3)))

    duration_s = 1.0 / (f[1] - f[0]) if f.size > 1 else 0.0  # the spectrum's resolution is 1/T (no padding)
    fits = {}
    if given_hz is not None:
        fits["given"] = fit_near(given_hz)
    if record_hz is not None and (given_hz is None or abs(given_hz / record_hz - 1) > tolerance):
        fits["record"] = fit_near(record_hz)
    supported = {k: v for k, v in fits.items() if v.supported}
    if not supported:
        if len(fits) == 2:
            warnings.append(f"the given shaft speed {given_hz:.3f} Hz and the record's {record_hz:.3f} Hz differ by "
                            f"{100 * abs(given_hz / record_hz - 1):.1f} % and the spectrum confirms neither; using "
                            "the given one")
        else:
            lo, hi = fits[nominal_src].search_hz
            warnings.append(f"the shaft-harmonic comb does not confirm the {nominal_src} speed {nominal:.3f} Hz within "
                            f"±{50 * (hi - lo) / nominal:.3g} % (used as it is)")
        est = plain(nominal, nominal_src, " (not confirmed by the spectrum)")
        return replace(est, search_hz=fits[nominal_src].search_hz), warnings
    src = max(supported, key=lambda k: supported[k].z)
    fit = supported[src]
    base = given_hz if src == "given" else record_hz
    if len(fits) == 2 and src == "record":
        warnings.append(f"the given shaft speed {given_hz:.3f} Hz differs from the record's {record_hz:.3f} Hz by "
                        f"{100 * abs(given_hz / record_hz - 1):.1f} %, and the spectrum supports the record's: using "
                        f"{fit.shaft_hz:.3f} Hz refined from it")
    elif len(fits) == 2:
        warnings.append(f"the record's shaft speed {record_hz:.3f} Hz differs from the given {given_hz:.3f} Hz by "
                        f"{100 * abs(given_hz / record_hz - 1):.1f} %; the spectrum supports the given one")
    if abs(fit.shaft_hz / base - 1) > tolerance:
        warnings.append(f"the spectrum puts the shaft at {fit.shaft_hz:.3f} Hz, {100 * (fit.shaft_hz / base - 1):+.1f} % "
                        f"from the {'given' if src == 'given' else 'stored'} {base:.3f} Hz (beyond the ±{100 * tolerance:g} % "
                        "tolerance): check the speed")
    rel = 0.5 * (fit.search_hz[1] - fit.search_hz[0]) / fit.nominal_hz
    desc = (f"refined from the shaft-harmonic comb ({fit.n_harmonics} harmonics, z {fit.z:.0f}) within "
            f"±{100 * rel:.3g} % of the {'given' if src == 'given' else 'stored'} {base:.3f} Hz")
    return SpeedEstimate(shaft_hz=fit.shaft_hz, source="refined", description=desc, record_hz=record_hz,
                         given_hz=given_hz, refined_hz=fit.shaft_hz, search_hz=fit.search_hz,
                         tolerance=tolerance), warnings


__all__ += ["resolve_speed"]
