"""Whether :func:`diagnostics.scoring.score_record` analyses a record in the order domain, and the channels
resampled to equal shaft angles when it does.

The shaft angle comes from a tacho channel, a speed-profile file, the phase of a shaft harmonic (tacholess,
:func:`diagnostics.order.shaft_phase`) or a speed ramp fitted to the shaft-harmonic comb (tacholess,
:func:`diagnostics.speed.estimate_speed_ramp`). A profile is used when its speed varies by more than the
tolerance; a tacholess phase profile only when order tracking sharpens the shaft comb, and no ramp is
searched where a sharp shaft line shows a steady speed by itself (:func:`_steady_shaft_line`). The channels
are then resampled (:func:`diagnostics.order.resample_to_angle`) and analysed at the mean speed.

Units: frequencies and speeds [Hz], angles [rad], tolerances and variations [-] (relative).
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from .errors import InputError
from .order import read_speed_profile, resample_to_angle, shaft_angle, shaft_phase, tacho_pulse_times
from .spectra import amplitude_spectrum, check_signal
from .speed import estimate_speed_ramp, refine_shaft_speed

__all__ = ["order_domain"]

_PROFILE_SPREAD = 0.15  # speed range [-] the tacholess phase band follows
#: where a profile came from, as the warnings and the speed's description say it
_PROFILE_SOURCES = {"tacho": "a tacho channel", "file": "the speed-profile file",
                    "estimated": "the phase of a shaft harmonic (tacholess)",
                    "ramp": "a speed ramp fitted to the shaft-harmonic comb (tacholess)"}


def order_domain(record, data, idx, x0, fs_hz, speed, raw0, warnings, *, tacho_index, pulses_per_rev, speed_profile,
                 speed_search, tolerance):
    """The speed to analyse ``record`` at, and its channels at equal shaft angles when its speed varies.

    Parameters
    ----------
    record : Record
        The record (its channels are read again where ``data`` holds only some of them).
    data : ndarray, shape (channel, sample)
        The record's signals [U]; ``idx`` are the analysed channels, ``x0`` the first of them.
    fs_hz : float
        Sampling rate [Hz].
    speed : SpeedEstimate
        The speed resolved from the spectrum ``raw0`` = (f [Hz], amplitude [U]) of ``x0``.
    warnings : list of str
        Appended to: the variation found and the order-domain analysis.
    tacho_index : int or None
        Tacho channel (``pulses_per_rev`` marks per revolution), or None.
    speed_profile : path, ndarray or None
        Speed-profile file or the speed [Hz] at every sample.
    speed_search, tolerance : float
        Relative half-width of the speed refinement, and the variation above which the order domain is
        used [-].

    Returns
    -------
    (SpeedEstimate, tracked)
        ``tracked`` is None (the record is analysed as it is) or ``(data, fs)``: the channels resampled to
        equal shaft angles ([channel, sample], the record's channel indices; others zero) and their sampling
        rate [Hz] (samples per revolution × the mean speed).
    """
    tacholess = tacho_index is None and speed_profile is None
    found = _choose_profile(data, x0, fs_hz, speed, raw0, tacho_index=tacho_index, pulses_per_rev=pulses_per_rev,
                            speed_profile=speed_profile, speed_search=speed_search, tolerance=tolerance)
    if found is None:
        return speed, None
    angle, prof_src, mean_hz, variation, spr, use = found
    if not use:
        if not tacholess:  # a tacholess estimate that was not used says nothing
            speed = replace(speed, variation=variation, profile_source=prof_src)
        return speed, None
    what = _PROFILE_SOURCES[prof_src]
    warnings.append(f"the shaft speed varies by {100 * variation:.1f} % within the record (from {what}): "
                    f"analysed in the order domain, {spr} samples per revolution at the mean "
                    f"{mean_hz:.3f} Hz")
    speed = replace(speed, shaft_hz=mean_hz, source="tacho" if prof_src == "tacho" else "profile",
                    description=f"mean of the speed profile from {what}; varies by "
                                f"{100 * variation:.1f} % (order domain)",
                    variation=variation, varying=True, profile_source=prof_src)
    return speed, (_tracked_channels(record, data, idx, fs_hz, angle, spr), spr * mean_hz)


def _samples_per_rev(fs_hz, mean_hz):
    """Samples per shaft revolution of the order-domain signal: even, at least 16, about the record's own."""
    return max(16, 2 * int(round(0.5 * fs_hz / mean_hz)))


def _choose_profile(data, x0, fs_hz, speed, raw0, *, tacho_index, pulses_per_rev, speed_profile, speed_search,
                    tolerance):
    """``(angle [rad], source, mean [Hz], variation [-], samples per revolution, use)`` of the shaft-speed
    profile that stands (a tacholess one only if used), or None."""
    angle, prof, prof_src = _profile(data, x0, fs_hz, speed, tacho_index=tacho_index, pulses_per_rev=pulses_per_rev,
                                     speed_profile=speed_profile, raw=raw0)
    tacholess = tacho_index is None and speed_profile is None
    search = max(speed_search, 2 * tolerance)
    z_t = refine_shaft_speed(*raw0, speed.shaft_hz, search=search).z if tacholess else None
    use = False
    z_phase = -np.inf
    if angle is not None:
        lo_hz, hi_hz = np.percentile(prof, [2.5, 97.5], overwrite_input=True)  # prof is not needed after
        prof = None
        mean_hz = float((angle[-1] - angle[0]) / (2 * np.pi) / ((x0.size - 1) / fs_hz))
        variation = float((hi_hz - lo_hz) / mean_hz)
        spr = _samples_per_rev(fs_hz, mean_hz)
        use = variation > tolerance
        if use and prof_src == "estimated":  # a tacholess profile must sharpen the shaft comb to be used
            y0 = _order_track(x0, fs_hz, angle, spr, quick=True)
            f_o, a_o = amplitude_spectrum(y0, spr * mean_hz)
            fit_o = refine_shaft_speed(f_o, a_o, mean_hz, search=search)
            use = fit_o.supported and fit_o.z > max(z_t, 0.0)
            z_phase = fit_o.z if use else -np.inf
            del y0, f_o, a_o
    steady = prof_src == "estimated" and not use and _steady_shaft_line(raw0, speed.shaft_hz, fs_hz, tolerance)
    if tacholess and not use:  # a phase profile that is not used (tacholess: nothing reads it) need not live on
        angle = prof = None
    if tacholess and not steady:
        # the speed ramp that sharpens the whole shaft comb (where no single harmonic is strong enough to
        # follow, or where it sharpens the comb more than the harmonic's phase does); not where a sharp
        # shaft line shows a steady speed by itself
        ramp = estimate_speed_ramp(x0, fs_hz, speed.shaft_hz, spread=_PROFILE_SPREAD, search=search)
        if ramp.supported and ramp.z > max(z_t, z_phase, 0.0) and abs(ramp.slope) > tolerance:
            angle, prof_src = ramp.angle, "ramp"
            mean_hz = ramp.shaft_hz
            variation = abs(ramp.slope)
            spr = _samples_per_rev(fs_hz, mean_hz)
            use = True
        ramp = None  # its angle and speed are a record's worth each
    if angle is None:
        return None
    return angle, prof_src, mean_hz, variation, spr, use


def _tracked_channels(record, data, idx, fs_hz, angle, spr):
    """The analysed channels ``idx`` at ``spr`` samples per revolution, as a [channel, sample] array indexed
    like the record's channels (the channels not analysed are zeros)."""
    if len(idx) == data.shape[0]:
        return np.stack([_order_track(check_signal(data[i], -1), fs_hz, angle, spr) if i in idx
                         else np.zeros(1) for i in range(data.shape[0])], axis=0)
    tracked = {i: _order_track(check_signal(np.asarray(record.data[i], float), -1), fs_hz, angle, spr)
               for i in idx}
    m = min(v.size for v in tracked.values())
    out = np.zeros((max(idx) + 1, m))
    for i, v in tracked.items():
        out[i] = v[:m]
    return out


def _profile(data, x0, fs, speed, *, tacho_index, pulses_per_rev, speed_profile, raw):
    """(angle [rad], speed [Hz] per sample, source) of the shaft from a tacho, a profile or the 1x phase."""
    n = x0.size
    if tacho_index is not None:
        t = data[tacho_index]
        pulses = tacho_pulse_times(t, fs)
        angle = shaft_angle(n, fs, pulse_times=pulses, pulses_per_rev=int(pulses_per_rev))
        return angle, np.gradient(angle) * fs / (2 * np.pi), "tacho"
    if speed_profile is not None:
        hz = read_speed_profile(speed_profile, n, fs) if isinstance(speed_profile, (str, Path)) \
            else check_signal(speed_profile, -1, name="speed_profile")
        if hz.shape != (n,):
            raise InputError(f"speed_profile must give the speed at each of the {n} samples, got shape {hz.shape}")
        return shaft_angle(n, fs, speed_hz=hz), hz, "file"
    f, amp = raw
    best = None
    for k in (1, 2):  # the shaft harmonic that stands out most from its band carries the phase
        band = (f >= k * speed.shaft_hz * (1 - _PROFILE_SPREAD)) & (f <= k * speed.shaft_hz * (1 + _PROFILE_SPREAD))
        if (1 + _PROFILE_SPREAD) * k * speed.shaft_hz >= fs / 2 or band.sum() < 8:
            break
        contrast = float(np.sum(amp[band] ** 2) / (band.sum() * np.median(amp[band]) ** 2 + np.finfo(float).tiny))
        if best is None or contrast > best[1]:
            best = (k, contrast)
    if best is None:
        return None, None, None
    angle, hz = shaft_phase(x0, fs, speed.shaft_hz, harmonic=best[0], spread=_PROFILE_SPREAD)
    return angle, hz, "estimated"


def _steady_shaft_line(raw, shaft_hz, fs, tolerance, *, alpha=1e-3):
    """A shaft harmonic (1x or 2x) that shows a steady speed by itself: its peak bin stands out of the
    ``±_PROFILE_SPREAD`` band (periodogram of Gaussian noise: exponential, so a peak ``r`` times the band's
    median power has probability ``2^-r`` per bin; Bonferroni over the band's bins at ``alpha``), and at
    least half the band's power above its median sits within two bins of the peak (the window's main
    lobe: a speed drifting by more than the tolerance would spread it over many bins). Only harmonics whose
    two bins are finer than ``tolerance`` [-] of their frequency can tell."""
    f, amp = raw
    for k in (1, 2):
        if 2.0 * (f[1] - f[0]) > tolerance * k * shaft_hz:
            continue
        lo, hi = k * shaft_hz * (1 - _PROFILE_SPREAD), k * shaft_hz * (1 + _PROFILE_SPREAD)
        if hi >= fs / 2:
            break
        band = np.flatnonzero((f >= lo) & (f <= hi))
        if band.size < 8:
            break
        p = amp[band] ** 2
        med = float(np.median(p))
        i = int(np.argmax(p))
        if not med > 0 or p[i] / med <= np.log(band.size / alpha) / np.log(2.0):
            continue
        excess = np.clip(p - med, 0.0, None)
        if excess[max(0, i - 2):i + 3].sum() >= 0.5 * excess.sum():
            return True
    return False


def _order_track(x, fs, angle, samples_per_rev, *, quick=False):
    """``x`` at equal shaft angles; ``quick`` interpolates linearly (enough for the shaft comb's low orders,
    a tenth of the cubic spline's cost) to check a tacholess profile before the real resampling."""
    if quick:
        grid = angle[0] + 2 * np.pi * np.arange(int((angle[-1] - angle[0]) / (2 * np.pi) * samples_per_rev))
        return np.interp(grid / samples_per_rev, angle, x)
    y, spr = resample_to_angle(x, fs, angle=angle, samples_per_rev=samples_per_rev)
    return y
