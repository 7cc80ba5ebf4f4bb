"""Order tracking and tacholess speed estimation.

* :func:`tacho_pulse_times` — once-per-mark times of a tacho channel (rising threshold crossings,
  linearly interpolated between samples) [s].
* :func:`shaft_angle` — shaft angle [rad] at every sample from tacho pulse times (monotone cubic
  interpolation of the angle ``2π k / pulses_per_rev`` over the pulse times) or from a speed
  profile (trapezoidal integral of ``2π f_s(t)``).
* :func:`resample_to_angle` — computed order tracking: the signal interpolated (cubic spline) at
  equal increments of shaft angle, so shaft-locked lines become sharp *orders* even when the speed
  drifts (Fyfe & Munck 1997; Randall & Antoni 2011 §3.1). The order spectrum of the result is the
  amplitude spectrum with ``fs = samples_per_rev`` (frequencies then read in orders).
* :func:`estimate_shaft_speed` — tacholess: the shaft frequency from a known line (``order`` = 1 for
  the shaft, = tooth count for a gear mesh) searched within a range, as the maximum of a harmonic
  comb of the amplitude spectrum (sum over ``k = 1..n_harmonics`` of the dB amplitude at
  ``k·order·f``), refined by parabolic interpolation.
* :func:`estimate_speed_profile` — the same search on short-time spectra, giving ``f_s(t)`` for
  :func:`resample_to_angle` when no tacho exists.
* :func:`shaft_phase` — tacholess shaft angle from the phase of one shaft harmonic isolated over the
  speed range (Bonnardot, El Badaoui, Randall et al. 2005), for order tracking of a drifting speed.
* :func:`read_speed_profile` — a speed-profile file (time [s], rpm or Hz) as the speed at every sample.
"""
from __future__ import annotations

import numpy as np
from . import _fft as sfft

from .errors import InputError, check_range
from .spectra import amplitude_spectrum, check_fs, check_signal

__all__ = [
    "tacho_pulse_times",
    "shaft_angle",
    "resample_to_angle",
    "estimate_shaft_speed",
    "estimate_speed_profile",
]


def tacho_pulse_times(tacho, fs, *, threshold=None):
    """Times [s] of the rising crossings of ``threshold`` by a 1-D tacho signal.

    ``threshold`` defaults to the mid-level between the 5th and 95th percentiles. The crossing time
    is interpolated linearly between the two samples that straddle it.
    """
    fs = check_fs(fs)
    t = check_signal(tacho, -1, name="tacho")
    if t.ndim != 1:
        raise InputError(f"tacho must be 1-D, got shape {t.shape}")
    lo, hi = np.percentile(t, [5, 95])
    if not hi > lo:
        raise InputError("tacho is flat: no pulses to find")
    thr = 0.5 * (lo + hi) if threshold is None else float(threshold)
    i = np.flatnonzero((t[:-1] < thr) & (t[1:] >= thr))
    if i.size < 2:
        raise InputError(f"tacho has {i.size} rising crossings of {thr:g}; at least 2 are needed")
    frac = (thr - t[i]) / (t[i + 1] - t[i])
    return (i + frac) / fs


def shaft_angle(n_samples, fs, *, pulse_times=None, pulses_per_rev=1, speed_hz=None):
    """Shaft angle [rad] at the sample times ``k/fs``, ``k = 0..n_samples-1``.

    Parameters
    ----------
    n_samples : int
        Samples of the signal.
    fs : float
        Sampling rate [Hz].
    pulse_times : array_like, optional
        Tacho pulse times [s] (:func:`tacho_pulse_times`); the angle is interpolated by a monotone
        cubic (PCHIP) and extrapolated linearly beyond the first and last pulse.
    pulses_per_rev : int
        Tacho marks per revolution.
    speed_hz : array_like, optional
        Shaft speed [Hz] at each sample (length ``n_samples``) — instead of ``pulse_times``.

    Returns
    -------
    ndarray
        Angle [rad], starting at 0 for a speed profile, at the first pulse (angle 0) for a tacho.
    """
    fs = check_fs(fs)
    if isinstance(n_samples, bool) or not isinstance(n_samples, (int, np.integer)) or n_samples < 2:
        raise InputError(f"n_samples must be an integer >= 2, got {n_samples!r}")
    t = np.arange(n_samples) / fs
    if (pulse_times is None) == (speed_hz is None):
        raise InputError("give exactly one of pulse_times and speed_hz")
    if speed_hz is not None:
        s = check_signal(speed_hz, -1, name="speed_hz", min_samples=2)
        if s.shape != (n_samples,):
            raise InputError(f"speed_hz must have shape ({n_samples},), got {s.shape}")
        if np.any(s <= 0):
            raise InputError("speed_hz must be > 0 everywhere")
        import scipy.integrate as sint

        return 2.0 * np.pi * sint.cumulative_trapezoid(s, t, initial=0.0)
    if isinstance(pulses_per_rev, bool) or not isinstance(pulses_per_rev, (int, np.integer)) or pulses_per_rev < 1:
        raise InputError(f"pulses_per_rev must be a positive integer, got {pulses_per_rev!r}")
    p = check_signal(pulse_times, -1, name="pulse_times", min_samples=3)
    if p.ndim != 1 or np.any(np.diff(p) <= 0):
        raise InputError("pulse_times must be a strictly increasing 1-D array")
    ang = 2.0 * np.pi * np.arange(p.size) / pulses_per_rev
    import scipy.interpolate as sin

    interp = sin.PchipInterpolator(p, ang, extrapolate=False)
    out = interp(t)
    w0 = (ang[1] - ang[0]) / (p[1] - p[0])
    w1 = (ang[-1] - ang[-2]) / (p[-1] - p[-2])
    before, after = t < p[0], t > p[-1]
    out[before] = ang[0] + w0 * (t[before] - p[0])
    out[after] = ang[-1] + w1 * (t[after] - p[-1])
    return out


def resample_to_angle(x, fs, *, angle=None, pulse_times=None, pulses_per_rev=1, speed_hz=None,
                      samples_per_rev=None, axis=-1):
    """Computed order tracking: ``x`` resampled at equal shaft-angle increments.

    Parameters
    ----------
    x : array_like
        Signal [U] sampled at ``fs``; leading axes are batch axes.
    fs : float
        Sampling rate [Hz].
    angle : array_like, optional
        Shaft angle at each sample [rad] (else computed by :func:`shaft_angle` from ``pulse_times`` or
        ``speed_hz``).
    samples_per_rev : int, optional
        Angular sampling [samples/rev]; default keeps the mean sampling rate (``fs/mean speed``),
        rounded to an even integer. The highest order resolved is ``samples_per_rev/2``.
    axis : int
        Time axis.

    Returns
    -------
    y : ndarray
        Signal at angles ``2π k / samples_per_rev`` [U].
    samples_per_rev : int
        Angular sampling used [1/rev].
    """
    fs = check_fs(fs)
    a = np.moveaxis(check_signal(x, axis), axis, -1)
    n = a.shape[-1]
    if angle is None:
        angle = shaft_angle(n, fs, pulse_times=pulse_times, pulses_per_rev=pulses_per_rev, speed_hz=speed_hz)
    th = check_signal(angle, -1, name="angle")
    if th.shape != (n,):
        raise InputError(f"angle must have shape ({n},), got {th.shape}")
    if np.any(np.diff(th) <= 0):
        raise InputError("angle must increase strictly (the shaft must turn one way)")
    revs = (th[-1] - th[0]) / (2 * np.pi)
    if samples_per_rev is None:
        samples_per_rev = max(8, 2 * int(round(0.5 * n / revs)))
    if isinstance(samples_per_rev, bool) or not isinstance(samples_per_rev, (int, np.integer)) or samples_per_rev < 4:
        raise InputError(f"samples_per_rev must be an integer >= 4, got {samples_per_rev!r}")
    k = np.arange(int(np.floor(revs * samples_per_rev)) + 1)
    grid = th[0] + 2 * np.pi * k / samples_per_rev
    import scipy.interpolate as sin

    spline = sin.CubicSpline(th, a, axis=-1)
    y = spline(grid)
    return np.moveaxis(y, -1, axis), int(samples_per_rev)


def _comb(f, spec_db, candidates, order, n_harmonics):
    df = f[1] - f[0]
    total = np.zeros((spec_db.shape[0], candidates.size)) if spec_db.ndim == 2 else np.zeros(candidates.size)
    for k in range(1, n_harmonics + 1):
        idx = np.rint(k * order * candidates / df).astype(np.intp)
        idx = np.clip(idx, 0, f.size - 1)
        total = total + spec_db[..., idx]
    return total


def estimate_shaft_speed(x, fs, search_hz, *, order=1.0, n_harmonics=1, resolution_hz=None):
    """Shaft frequency [Hz] from a known shaft-locked line, without a tacho.

    Parameters
    ----------
    x : array_like, 1-D
        Signal [U].
    fs : float
        Sampling rate [Hz].
    search_hz : (float, float)
        Range of the *shaft* frequency to search [Hz], ``0 < low < high``.
    order : float
        Multiple of the shaft frequency the line sits at: 1 for the shaft line, ``z_p`` for the
        mesh of a ``z_p``-tooth pinion on the shaft (GMF), or any other known order.
    n_harmonics : int
        Harmonics ``k·order`` summed in the comb (1..20); more harmonics make the search robust to a
        strong neighbour of the fundamental.
    resolution_hz : float, optional
        Spectral resolution [Hz]; default that of the record, refined ×8 by zero-padding.

    Returns
    -------
    float
        Estimated shaft frequency [Hz].
    """
    fs = check_fs(fs)
    a = check_signal(x, -1)
    if a.ndim != 1:
        raise InputError(f"x must be 1-D, got shape {a.shape}")
    try:
        lo, hi = (float(v) for v in search_hz)
    except (TypeError, ValueError):
        raise InputError(f"search_hz must be a pair (low, high) in Hz, got {search_hz!r}") from None
    check_range("search_hz[0]", lo, 0.0, None, low_open=True, unit="Hz")
    check_range("search_hz[1]", hi, lo, None, low_open=True, unit="Hz")
    order = check_range("order", order, 0.0, 1e4, low_open=True)
    if isinstance(n_harmonics, bool) or not isinstance(n_harmonics, (int, np.integer)) or not 1 <= n_harmonics <= 20:
        raise InputError(f"n_harmonics must be an integer in [1, 20], got {n_harmonics!r}")
    top = hi * order * n_harmonics
    if top >= fs / 2:
        raise InputError(f"search_hz[1]*order*n_harmonics must be below fs/2 = {fs / 2:g} Hz, got {top:g} Hz")
    n = a.size
    nfft = sfft.next_fast_len(8 * n, real=True)
    if resolution_hz is not None:
        r = check_range("resolution_hz", resolution_hz, 0.0, None, low_open=True, unit="Hz")
        nfft = max(nfft, sfft.next_fast_len(int(np.ceil(fs / r)), real=True))
    f, amp = amplitude_spectrum(a, fs, nfft=nfft)
    sdb = 20 * np.log10(amp + 1e-12 * amp.max() + np.finfo(float).tiny)
    df = f[1] - f[0]
    step = df / (order * n_harmonics)
    cand = np.arange(lo, hi + step, step)
    comb = _comb(f, sdb, cand, order, n_harmonics)
    i = int(np.argmax(comb))
    if 0 < i < cand.size - 1:
        y0, y1, y2 = comb[i - 1], comb[i], comb[i + 1]
        den = y0 - 2 * y1 + y2
        shift = 0.5 * (y0 - y2) / den if den < 0 else 0.0
        return float(cand[i] + np.clip(shift, -1, 1) * step)
    return float(cand[i])


def estimate_speed_profile(x, fs, search_hz, *, order=1.0, n_harmonics=1, window_s=1.0, overlap=0.5):
    """Shaft-speed profile ``f_s(t)`` [Hz] from a known line tracked in short-time spectra.

    Each window of ``window_s`` seconds gives one :func:`estimate_shaft_speed`-style comb maximum
    within ``search_hz``; the profile is interpolated linearly to every sample.

    Returns
    -------
    t_centres : ndarray
        Window centres [s].
    speed_centres : ndarray
        Shaft frequency in each window [Hz].
    speed_hz : ndarray
        Shaft frequency at every sample [Hz] (for :func:`resample_to_angle`).
    """
    fs = check_fs(fs)
    a = check_signal(x, -1)
    if a.ndim != 1:
        raise InputError(f"x must be 1-D, got shape {a.shape}")
    w = check_range("window_s", window_s, 0.0, a.size / fs, low_open=True, unit="s")
    ov = check_range("overlap", overlap, 0.0, 0.9)
    nw = int(round(w * fs))
    hop = max(1, int(round(nw * (1 - ov))))
    starts = np.arange(0, a.size - nw + 1, hop)
    speeds = np.array([estimate_shaft_speed(a[s:s + nw], fs, search_hz, order=order, n_harmonics=n_harmonics)
                       for s in starts])
    tc = (starts + 0.5 * nw) / fs
    t = np.arange(a.size) / fs
    return tc, speeds, np.interp(t, tc, speeds)


def shaft_phase(x, fs, nominal_hz, *, harmonic=1, spread=0.15, smooth_s=None):
    """Tacholess shaft angle from the phase of one shaft harmonic (Bonnardot et al. 2005).

    The band ``[(1 - spread), (1 + spread)]·harmonic·nominal_hz`` is isolated with an ideal FFT filter;
    the unwrapped phase of its analytic signal, divided by ``harmonic``, is the shaft angle, and its
    derivative the instantaneous shaft speed. ``harmonic`` must stay below ``(1 - spread)/(2·spread)``
    so the band holds no neighbouring harmonic at any speed of the range. The speed is smoothed by a
    moving average over ``smooth_s`` (default 10 nominal revolutions) and the angle re-integrated from
    it, so noise in the band does not jitter the resampling.

    Parameters
    ----------
    x : array_like, 1-D
        Signal [U].
    fs : float
        Sampling rate [Hz].
    nominal_hz : float
        Mean shaft frequency [Hz].
    harmonic : int
        Shaft harmonic to follow.
    spread : float
        Relative speed range the band covers, in (0, 0.3] [-].
    smooth_s : float, optional
        Smoothing window of the speed [s].

    Returns
    -------
    angle : ndarray
        Shaft angle at every sample [rad] (starts at 0).
    speed_hz : ndarray
        Smoothed instantaneous shaft frequency at every sample [Hz].
    """
    fs = check_fs(fs)
    a = check_signal(x, -1)
    if a.ndim != 1:
        raise InputError(f"x must be 1-D, got shape {a.shape}")
    f0 = check_range("nominal_hz", nominal_hz, 0.0, fs / 4.0, low_open=True, unit="Hz")
    sp = check_range("spread", spread, 0.0, 0.3, low_open=True)
    if isinstance(harmonic, bool) or not isinstance(harmonic, (int, np.integer)) or harmonic < 1 \
            or harmonic >= (1 - sp) / (2 * sp):
        raise InputError(f"harmonic must be an integer in [1, {(1 - sp) / (2 * sp):.3g}) for spread {sp:g}, "
                         f"got {harmonic!r}")
    n = a.size
    nfft = sfft.next_fast_len(n, real=True)
    spec = sfft.rfft(a - a.mean(), n=nfft)
    df = fs / nfft
    lo, hi = harmonic * f0 * (1 - sp), harmonic * f0 * (1 + sp)
    k0, k1 = max(1, int(np.floor(lo / df))), min(spec.size - 1, int(np.ceil(hi / df)))
    m = k1 - k0 + 1
    if m < 4:
        raise InputError(f"the record is too short to follow the shaft harmonic at {harmonic * f0:g} Hz")
    # the positive band shifted to baseband and decimated (8x its width: the phase unwraps safely)
    length = sfft.next_fast_len(8 * m)
    block = np.zeros(length, dtype=complex)
    block[:m] = spec[k0:k1 + 1]
    del spec  # a record's worth: only the band is needed
    c = sfft.ifft(block, overwrite_x=True)
    rate = length * df
    valid = max(4, int(np.floor(length * n / nfft)))
    tc = np.arange(valid) / rate
    phase = (np.unwrap(np.angle(c[:valid])) + 2 * np.pi * k0 * df * tc) / harmonic
    inst = np.gradient(phase, tc) / (2 * np.pi)
    w = max(3, int(round((10.0 / f0 if smooth_s is None else float(smooth_s)) * rate)))
    w = min(w, valid)
    pad = np.pad(inst, (w // 2, w - 1 - w // 2), mode="edge")
    cs = np.concatenate(([0.0], np.cumsum(pad)))
    smooth = np.clip((cs[w:] - cs[:-w]) / w, f0 * (1 - sp), f0 * (1 + sp))  # moving average, O(n)
    t = np.arange(n, dtype=np.float64)
    t /= fs
    speed = np.interp(t, tc, smooth)
    del t
    # cumulative trapezoid of the speed [Hz] over time: the shaft angle [rad] (in one array)
    angle = np.empty(n)
    angle[0] = 0.0
    np.add(speed[1:], speed[:-1], out=angle[1:])
    angle[1:] *= 0.5
    np.cumsum(angle[1:], out=angle[1:])
    angle[1:] /= fs
    angle *= 2.0 * np.pi
    return angle, speed


def read_speed_profile(path, n_samples, fs):
    """Shaft frequency [Hz] at every sample from a speed-profile file.

    The file is text (CSV, TSV or whitespace) with two columns, time [s] and shaft speed, and an
    optional header line; the speed is in rpm unless the header names ``hz``. The profile is
    interpolated linearly (constant beyond its ends).
    """
    from pathlib import Path

    p = Path(path)
    if not p.is_file():
        raise InputError(f"speed-profile file not found: {p}")
    text = p.read_text(errors="replace").splitlines()
    if not text:
        raise InputError(f"{p}: empty speed-profile file")
    header = text[0].lower()
    has_header = any(c.isalpha() for c in header.replace("e", "").replace("nan", ""))
    unit_hz = has_header and "hz" in header
    rows = []
    for k, line in enumerate(text[1:] if has_header else text, start=2 if has_header else 1):
        parts = [v for v in line.replace(",", " ").replace(";", " ").replace("\t", " ").split() if v]
        if not parts:
            continue
        try:
            t, v = float(parts[0]), float(parts[1])
        except (ValueError, IndexError):
            raise InputError(f"{p}: line {k} must hold two numbers (time [s], speed), got {line!r}") from None
        rows.append((t, v))
    if len(rows) < 2:
        raise InputError(f"{p}: a speed profile needs at least 2 rows, got {len(rows)}")
    arr = np.asarray(rows)
    if np.any(np.diff(arr[:, 0]) <= 0) or not np.all(np.isfinite(arr)) or np.any(arr[:, 1] <= 0):
        raise InputError(f"{p}: times must increase and speeds be finite and > 0")
    hz = arr[:, 1] if unit_hz else arr[:, 1] / 60.0
    return np.interp(np.arange(n_samples) / check_fs(fs), arr[:, 0], hz)


__all__ += ["shaft_phase", "read_speed_profile"]
