"""Score one accelerometer record: speed, data quality, indicators, envelope routes, harmonic evidence,
the rule-based diagnosis and its severity.

:func:`score_record` is the public entry of ``racewave score``. The chain:

1. **channels**: every accelerometer channel of the record (``channel=`` forces one);
2. **speed** (:func:`diagnostics.speed.resolve_speed`): the given or stored shaft frequency refined by
   the shaft-harmonic comb of the first channel's amplitude spectrum within ±8 %, both values reported;
3. per channel: **data quality** (:mod:`.quality`: discontinuities and dropouts cut out, clipping
   flagged), statistical **indicators** and velocity r.m.s. (:mod:`.indicators`), the **amplitude
   spectrum** (``"raw"``: waviness, shaft and mesh lines) and every **envelope route**
   (:mod:`.routes`: raw SES, cepstral prewhitening + SES, DRS + constrained kurtogram + SES,
   prewhitening + constrained band search + SES);
4. **harmonic tables** of FTF, BPFO, BPFI, BSF, 2×BSF (and GMF with ``gear_teeth``): 1..5 in every SES,
   1..12 in the raw spectrum (:func:`.harmonics.harmonic_table`), with one false-alarm probability per
   line — the record-level 1e-3 shared (Bonferroni) by every line, route and channel searched;
5. the **diagnosis** (:mod:`.diagnosis`): evidence collection, then the ordered rules; the verdict names
   the route and the channel that carried it;
6. the **severity** (:mod:`.severity`): ISO 20816-3 zones only for assets on fixed foundations.

The result is a frozen :class:`~diagnostics.results.ScoreResult` (``to_dict()`` for JSON).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import scipy.fft as sfft

from .diagnosis import DiagnosisRules, Evidence, collect_channel_evidence, diagnose, line_false_alarm
from .errors import InputError, check_range
from .harmonics import harmonic_table
from .indicators import STANDARD_GRAVITY, iso20816_zone, time_indicators
from .kinematics import BearingGeometry, get_bearing
from .quality import check_quality, mend
from .record import Record
from .results import (ChannelResult, EnvelopeAnalysis, HarmonicLine, Indicators, RouteAnalysis, ScoreResult,
                      Spectra)
from .envelope.prewhiten import _trimmed_kurtosis
from .routes import (DEFAULT_ROUTES, FUSED_ROUTES, ROUTE_DESCRIPTIONS, ROUTES, analyse_routes, prewhitened_signal,
                     tapered_spectrum, usable_band, velocity_rms_from_spectrum)
from .severity import ASSETS, asset_from_metadata, assess_severity
from .spectra import amplitude_spectrum, check_signal
from .order import read_speed_profile, resample_to_angle, shaft_angle, shaft_phase, tacho_pulse_times
from .speed import DEFAULT_SEARCH, estimate_speed_ramp, refine_shaft_speed, resolve_speed

__all__ = ["score_record", "analyse_signal", "speed_from_metadata", "accelerometer_channels"]

_RPM_KEYS = ("rpm", "shaft_rpm", "speed_rpm")
_HZ_KEYS = ("shaft_hz", "speed_hz", "rate")
_NOT_ACCELEROMETER = ("tacho", "tach", "keyphasor", "key", "rpm", "speed", "trigger", "pulse", "encoder")
_N_FAMILIES = 3  # BPFO, BPFI, 2xBSF: the location families a verdict can name
_PROFILE_SPREAD = 0.15  # speed range [-] the tacholess phase band follows


def speed_from_metadata(metadata) -> float | None:
    """Shaft frequency [Hz] stored in a record's metadata (rpm or Hz keys), or None."""
    md = metadata or {}
    for keys, to_hz in ((_RPM_KEYS, 1.0 / 60.0), (_HZ_KEYS, 1.0)):
        for key in keys:
            v = md.get(key)
            if v is None:
                continue
            try:
                v = float(np.ravel(v)[0])
            except (TypeError, ValueError, IndexError):
                continue
            if np.isfinite(v) and v > 0:
                return v * to_hz
    return None


def accelerometer_channels(record):
    """Indices of the channels that are vibration signals (not tacho, key-phasor or speed channels)."""
    out = []
    for i, name in enumerate(record.channels):
        tokens = str(name).lower().replace(".", "_").replace("-", "_").replace(" ", "_").split("_")
        if not any(t in _NOT_ACCELEROMETER for t in tokens):
            out.append(i)
    return out or [0]


def _pick_channel(record, channel):
    if isinstance(channel, (int, np.integer)) or (isinstance(channel, str) and channel.isdigit()):
        i = int(channel)
        if not 0 <= i < len(record.channels):
            raise InputError(f"channel must be in [0, {len(record.channels) - 1}] or a name in "
                             f"{record.channels}, got {channel!r}")
        return i
    if channel in record.channels:
        return record.channels.index(channel)
    token = str(channel).lower()
    hits = [i for i, name in enumerate(record.channels)
            if token in str(name).lower().replace(".", "_").split("_")]
    if len(hits) == 1:
        return hits[0]
    raise InputError(f"channel {channel!r} not in the record (or not unique); channels: {record.channels}")


def _harmonic_lines(table):
    cols = ["spectrum", "family", "harmonic", "sideband", "expected_hz", "order", "search_hz", "anchored",
            "found_hz", "amplitude", "floor", "prominence_db", "threshold_db", "significant"]
    arrays = [table[c].to_numpy() for c in cols]
    out = []
    for row in zip(*arrays):
        v = dict(zip(cols, row))
        opt = {k: (float(v[k]) if np.isfinite(v[k]) else None)
               for k in ("found_hz", "amplitude", "floor", "prominence_db", "threshold_db")}
        out.append(HarmonicLine(spectrum=str(v["spectrum"]), family=str(v["family"]), harmonic=int(v["harmonic"]),
                                sideband=int(v["sideband"]), expected_hz=float(v["expected_hz"]), order=float(v["order"]),
                                search_hz=float(v["search_hz"]), anchored=bool(v["anchored"]),
                                significant=bool(v["significant"]), **opt))
    return tuple(out)


class _Channel:
    """Everything computed for one channel (internal)."""

    def __init__(self, **kw):
        self.__dict__.update(kw)


def _analyse_channel(x, fs, geometry, fr, *, name, units, n_harmonics, n_raw_harmonics, tolerance, gear_teeth,
                     p_line, p_raw, zone_of, rules, keep_arrays, raw=None, route_names=DEFAULT_ROUTES,
                     fused=FUSED_ROUTES):
    ind = {k: float(v) for k, v in time_indicators(x).items()}
    # the raw spectrum's lines first, so that a long record's raw spectrum need not live beside the
    # prewhitening and the routes (computed again from the mended record if the quality check cuts)
    given_raw = raw.pop() if raw else None  # raw: [(f, amp)] of this channel, handed over (not kept by the caller)
    f_raw, amp = given_raw if given_raw is not None else amplitude_spectrum(x, fs)
    del given_raw
    table_raw = harmonic_table({"raw": (f_raw, amp)}, geometry, fr.shaft_hz, n_harmonics=n_raw_harmonics,
                               tolerance=tolerance, gear_teeth=gear_teeth, p_false=p_raw)
    raw_kept = (f_raw, amp) if keep_arrays else None
    del f_raw, amp
    spec = tapered_spectrum(x)
    w, y = prewhitened_signal(spec, x.size, fs, usable_band(spec, fs, sfft.next_fast_len(x.size, real=True)))
    quality, cuts = check_quality(x, fs, prewhitened=y)
    usable = cuts is not None
    whitened = None
    if cuts:
        xa = mend(x, cuts, fs)
        del w, y
        spec = tapered_spectrum(xa)  # the routes whiten the mended record themselves
        raw_kept = f_raw, amp = amplitude_spectrum(xa, fs)
        table_raw = harmonic_table({"raw": (f_raw, amp)}, geometry, fr.shaft_hz, n_harmonics=n_raw_harmonics,
                                   tolerance=tolerance, gear_teeth=gear_teeth, p_false=p_raw)
        del f_raw, amp
        if not keep_arrays:
            raw_kept = None
    else:
        xa = x
        whitened = (w, y if keep_arrays else None, _trimmed_kurtosis(y))
        del w, y
    velocity = band = None
    if units in ("g", "m/s^2") and fs > 2000.0:
        velocity = velocity_rms_from_spectrum(spec, xa.size, fs, units, fr.shaft_hz)
        band = (2.0, 1000.0) if fr.shaft_hz * 60 < 600 else (10.0, 1000.0)
    routes = analyse_routes(xa, fs, fr, n_ses_harmonics=n_harmonics, routes=route_names,
                            return_prewhitened=keep_arrays, spec=spec, whitened=whitened)
    del spec, whitened
    table = pd.concat([
        table_raw,
        harmonic_table(routes.spectra, geometry, fr.shaft_hz, n_harmonics=n_harmonics, tolerance=tolerance,
                       gear_teeth=gear_teeth, p_false=p_line),
    ], ignore_index=True)
    zone = zone_of(velocity)
    indicators = Indicators(
        units=units, rms=ind["rms"], peak=ind["peak"], ppv=ind["ppv"], crest_factor=ind["crest_factor"],
        kurtosis=ind["kurtosis"], skewness=ind["skewness"], prewhitened_kurtosis=routes.prewhitened_kurtosis,
        band_kurtosis=routes.band_kurtosis_raw, velocity_rms_mm_s=velocity, velocity_band_hz=band,
        rms_m_s2=ind["rms"] * STANDARD_GRAVITY if units == "g" else None)
    evidence = collect_channel_evidence(
        table, fr, name, n_samples=x.size, kurtosis=ind["kurtosis"], signal_rms=ind["rms"],
        prewhitened_kurtosis=routes.prewhitened_kurtosis, velocity_zone=zone,
        fused=tuple(r for r in fused if r in route_names), shown=tuple(r for r in route_names if r not in fused),
        gear_teeth=gear_teeth, usable=usable, rules=rules)
    kg = routes.kurtogram if routes.kurtogram is not None else routes.kurtogram_drs
    kg_dict = kg.to_dict() if kg is not None else {}
    band_hz = routes.bands.get("band_search", routes.bands.get("cpw_ses", (0.0, fs / 2)))
    route_info = tuple(
        RouteAnalysis(name=r, description=ROUTE_DESCRIPTIONS[r], band_hz=tuple(float(v) for v in routes.bands[r]),
                      spectral_kurtosis=routes.band_sk.get(r), n_bands_searched=int(routes.n_bands.get(r, 1)),
                      p_false=p_line)
        for r in routes.spectra)
    envelope = EnvelopeAnalysis(kurtogram=kg_dict, ses_band_hz=tuple(float(v) for v in band_hz),
                                prewhitened_kurtosis=routes.prewhitened_kurtosis,
                                band_kurtosis=routes.band_kurtosis_raw,
                                band_kurtosis_threshold=kg.null_threshold if kg is not None else None,
                                routes=route_info)
    spectra = None
    if keep_arrays:
        ses = routes.spectra.get("cpw_ses")
        spectra = Spectra(raw=raw_kept, ses=ses, ses_band=routes.spectra.get("band_search", ses),
                          kurtogram=kg, routes=dict(routes.spectra), prewhitened=routes.prewhitened)
    return _Channel(name=name, indicators=indicators, envelope=envelope, table=table, evidence=evidence,
                    quality=quality, spectra=spectra, zone=zone, velocity=velocity)


def analyse_signal(x, fs, bearing, shaft_hz, *, n_harmonics=5, n_raw_harmonics=12, tolerance=0.02, gear_teeth=None,
                   units="g", keep_arrays=True, rules=None, routes=DEFAULT_ROUTES, fused=FUSED_ROUTES):
    """The per-channel chain on one signal at a known speed (no speed refinement, one channel).

    Parameters
    ----------
    x : array_like, 1-D
        Acceleration [U].
    fs : float
        Sampling rate [Hz].
    bearing : BearingGeometry
    shaft_hz : float
        Shaft frequency [Hz].
    n_harmonics, n_raw_harmonics, tolerance, gear_teeth
        See :func:`score_record`.
    units : str
        Unit of ``x`` (velocity r.m.s. for ``g`` and ``m/s^2``).
    keep_arrays : bool
        Keep the spectra (``"spectra"``).
    rules : DiagnosisRules, optional
    routes : sequence of str
        Envelope routes to run (:data:`diagnostics.routes.ROUTES`).
    fused : sequence of str
        Routes whose ladders the rules fuse (the others are reported only).

    Returns
    -------
    dict
        ``indicators`` (Indicators), ``envelope`` (EnvelopeAnalysis), ``table`` (harmonic DataFrame),
        ``evidence`` (ChannelEvidence), ``quality``, ``spectra`` (Spectra or None), ``frequencies``,
        ``diagnosis`` (this channel alone).
    """
    a = check_signal(x, -1)
    if a.ndim != 1:
        raise InputError(f"x must be 1-D, got shape {a.shape}")
    rules = DiagnosisRules() if rules is None else rules
    fr = bearing.frequencies(shaft_hz)
    n_tests = max(1, len([r for r in routes if r in fused])) * _N_FAMILIES * n_harmonics
    ch = _analyse_channel(a, float(fs), bearing, fr, name="x", units=units, n_harmonics=n_harmonics,
                          n_raw_harmonics=n_raw_harmonics, tolerance=tolerance, gear_teeth=gear_teeth,
                          p_line=line_false_alarm(rules.false_alarm, n_tests),
                          p_raw=line_false_alarm(rules.false_alarm, _N_FAMILIES * n_raw_harmonics),
                          zone_of=lambda v: None if v is None else iso20816_zone(v), rules=rules,
                          keep_arrays=keep_arrays, route_names=tuple(routes), fused=tuple(fused))
    return {"indicators": ch.indicators, "envelope": ch.envelope, "table": ch.table, "evidence": ch.evidence,
            "quality": ch.quality, "spectra": ch.spectra, "frequencies": fr,
            "diagnosis": diagnose(Evidence((ch.evidence,)), rules)}


def _profile(record, data, x0, fs, speed, *, tacho, pulses_per_rev, speed_profile, raw):
    """(angle [rad], speed [Hz] per sample, source) of the shaft from a tacho, a profile or the 1x phase."""
    n = x0.size
    if tacho is not None:
        t = data[_pick_channel(record, tacho)]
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


def _check_speed(geometry, shaft_hz, n, fs, what):
    """Plausibility of a speed against the record: the envelope/harmonic analysis needs the inner-race line
    (the highest fundamental, BPFI) below Nyquist and a record long enough to resolve the cage frequency
    (FTF) from its neighbours; we ask for 5 shaft revolutions (≈ 2 cage revolutions)."""
    fr = geometry.frequencies(shaft_hz)
    if fr.bpfi_hz >= 0.5 * fs:
        raise InputError(f"shaft speed {shaft_hz:g} Hz ({what}) puts BPFI at {fr.bpfi_hz:g} Hz, above the Nyquist "
                         f"frequency {0.5 * fs:g} Hz of this record; check --rpm/--shaft-hz or --fs")
    revolutions = shaft_hz * n / fs
    if revolutions < 5.0:
        raise InputError(f"the record covers only {revolutions:.3g} shaft revolutions at {shaft_hz:g} Hz ({what}); "
                         f"at least 5 are needed (check --rpm/--shaft-hz, or give a longer record)")


def _read(record, channel, fs):
    if isinstance(record, Record):
        return record, channel
    from .io import read_record  # lazily: the readers pull in h5py, npTDMS, ...

    kwargs = {}
    if channel is not None:
        kwargs["channel"] = channel
    if fs is not None:
        kwargs["fs"] = fs
    return read_record(Path(record), **kwargs), None  # the reader has selected the channel


def _estimate_range(estimate_speed, guess):
    if estimate_speed is None or estimate_speed is False:
        return None
    if estimate_speed is True:
        if guess is None:
            raise InputError("estimate_speed (--estimate-speed) needs a search range LO:HI [Hz]: the record stores no speed")
        return (0.95 * guess, 1.05 * guess)
    try:
        search = tuple(float(v) for v in estimate_speed)
    except (TypeError, ValueError):
        raise InputError(f"estimate_speed must be True or (low_hz, high_hz), got {estimate_speed!r}") from None
    if len(search) != 2 or not 0 < search[0] < search[1]:
        raise InputError(f"estimate_speed must be True or (low_hz, high_hz) with 0 < low < high, got {estimate_speed!r}")
    return search


def score_record(record, bearing, shaft_hz=None, *, estimate_speed=None, speed_search=DEFAULT_SEARCH, channel=None,
                 fs=None, n_harmonics=5, n_raw_harmonics=12, tolerance=0.02, gear_teeth=None, rules=None,
                 iso_group=2, iso_support="rigid", asset=None, baseline=None, routes=None, tacho=None,
                 pulses_per_rev=1, speed_profile=None, keep_arrays=False) -> ScoreResult:
    """Diagnose one record (module docstring).

    Parameters
    ----------
    record : Record or path
        A :class:`~diagnostics.record.Record`, or a path read with :func:`diagnostics.io.read_record`.
    bearing : str, path or BearingGeometry
        Catalogue name, TOML file or geometry.
    shaft_hz : float, optional
        Shaft frequency given by the caller [Hz]; refined from the spectrum (``speed_search``), and
        never used silently against a stored speed the spectrum supports.
    estimate_speed : bool or (float, float), optional
        Estimate the shaft frequency from the shaft-harmonic comb within a search range [Hz];
        ``True`` searches ±5 % around ``shaft_hz`` or the stored speed.
    speed_search : float
        Relative half-width of the refinement around the given or stored speed, in [0, 0.5]; 0 uses
        the speed as it is [-].
    channel : str or int, optional
        Channel name, token (e.g. ``DE``) or index: analyse only this one. Default: every
        accelerometer channel, the verdict combined over them.
    fs : float, optional
        Sampling rate [Hz] for readers of files that do not store it (CSV without a time column).
    n_harmonics : int
        Harmonics per family searched in each envelope spectrum.
    n_raw_harmonics : int
        Harmonics per family in the raw spectrum: waviness lines of a traction-motor bearing reach the
        8th–12th WPF harmonic (docs/model.md §7.2).
    tolerance : float
        Relative search half-width around each fault fundamental (rolling-element slip, 1–2 %; Randall &
        Antoni 2011 §2.1), and the speed disagreement that raises a warning [-].
    gear_teeth : int, optional
        Pinion teeth on the shaft (adds GMF and its sidebands as competitors).
    rules : DiagnosisRules, optional
    iso_group, iso_support
        ISO 20816-3 machine group (1 or 2) and support (rigid/flexible) for the zone.
    asset : {"fixed", "rail-vehicle"}, optional
        Where the machine sits; ISO 20816-3 zones apply only to ``"fixed"``. Default: ``"rail-vehicle"``
        when the record says so (:func:`diagnostics.severity.asset_from_metadata`), else ``"fixed"``.
    baseline : float, optional
        The asset's own healthy velocity r.m.s. [mm/s] (or r.m.s. in the record's unit when no velocity
        is computed), for the severity.
    routes : sequence of str, optional
        Envelope routes to run (:data:`diagnostics.routes.ROUTES`); default the fused ones. ``"ses"``
        (raw-signal SES) is reported, never fused.
    tacho : str or int, optional
        Tacho channel of the record (rising edges, ``pulses_per_rev`` per revolution): the shaft angle
        for order tracking.
    pulses_per_rev : int
        Tacho marks per revolution.
    speed_profile : path or ndarray, optional
        Shaft speed over the record: a two-column text file (time [s], rpm; a header naming ``hz`` for
        Hz) or the speed [Hz] at every sample.

    Speed variation: with a tacho or a profile whose speed varies by more than ``tolerance``, and without
    one when the shaft comb does not support a constant speed but the phase of a shaft harmonic shows a
    varying one (and order tracking sharpens the comb) — or, where no harmonic is strong enough to follow,
    a speed ramp does (:func:`diagnostics.speed.estimate_speed_ramp`) — every channel is resampled to equal shaft
    angles (:func:`diagnostics.order.resample_to_angle`) and analysed in the order domain at the mean
    speed; the verdict says so.
    keep_arrays : bool
        Keep the spectra and the kurtogram in :attr:`ScoreResult.spectra` (for reports).

    Returns
    -------
    ScoreResult
    """
    rules = DiagnosisRules() if rules is None else rules
    record, channel = _read(record, channel, fs)
    warnings = [str(w) for w in (record.warnings or [])]
    geometry = bearing if isinstance(bearing, BearingGeometry) else get_bearing(bearing)
    if asset is None:
        asset = asset_from_metadata(record.metadata)
    elif asset not in ASSETS:
        raise InputError(f"asset must be one of {list(ASSETS)}, got {asset!r}")
    tolerance = check_range("tolerance", tolerance, 0.0, 0.2)
    data = np.asarray(record.data, dtype=float)
    data = data[None, :] if data.ndim == 1 else data
    idx = [_pick_channel(record, channel)] if channel is not None else accelerometer_channels(record)
    names = [str(record.channels[i]) for i in idx]
    fs_hz = float(record.fs_hz)
    x0 = check_signal(data[idx[0]], -1)

    given = None if shaft_hz is None else check_range("shaft_hz", shaft_hz, 0.0, 1e4, low_open=True, unit="Hz")
    meta_hz = speed_from_metadata(record.metadata)
    est_range = _estimate_range(estimate_speed, given if given is not None else meta_hz)
    if given is None and meta_hz is None and est_range is None:
        raise InputError("shaft speed unknown: give shaft_hz (--rpm/--shaft-hz) or estimate_speed")
    for hz, what in ((given, "--rpm/--shaft-hz"), (meta_hz, "the record's stored speed")):
        if hz is not None:
            _check_speed(geometry, hz, x0.size, fs_hz, what)
    raw0 = amplitude_spectrum(x0, fs_hz)
    speed, speed_warnings = resolve_speed(*raw0, given_hz=given, record_hz=meta_hz, estimate_hz=est_range,
                                          search=speed_search, tolerance=tolerance)
    warnings.extend(speed_warnings)
    n_rev = speed.shaft_hz * x0.size / fs_hz
    angle = None
    if tacho is not None or speed_profile is not None or (speed.source not in ("refined",) and n_rev >= 30):
        angle, prof, prof_src = _profile(record, data, x0, fs_hz, speed, tacho=tacho, pulses_per_rev=pulses_per_rev,
                                         speed_profile=speed_profile, raw=raw0)
        tacholess = tacho is None and speed_profile is None
        search = max(speed_search, 2 * tolerance)
        z_t = refine_shaft_speed(*raw0, speed.shaft_hz, search=search).z if tacholess else None
        use = False
        z_phase = -np.inf
        if angle is not None:
            lo_hz, hi_hz = np.percentile(prof, [2.5, 97.5], overwrite_input=True)  # prof is not needed after
            mean_hz = float((angle[-1] - angle[0]) / (2 * np.pi) / ((x0.size - 1) / fs_hz))
            variation = float((hi_hz - lo_hz) / mean_hz)
            spr = max(16, 2 * int(round(0.5 * fs_hz / mean_hz)))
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
                angle, prof, prof_src = ramp.angle, ramp.speed_hz, "ramp"
                mean_hz = ramp.shaft_hz
                variation = abs(ramp.slope)
                spr = max(16, 2 * int(round(0.5 * fs_hz / mean_hz)))
                use = True
            ramp = None  # its angle and speed are a record's worth each
        if angle is not None:
            if use:
                from dataclasses import replace as _replace

                what = {"tacho": "a tacho channel", "file": "the speed-profile file",
                        "estimated": "the phase of a shaft harmonic (tacholess)",
                        "ramp": "a speed ramp fitted to the shaft-harmonic comb (tacholess)"}[prof_src]
                warnings.append(f"the shaft speed varies by {100 * variation:.1f} % within the record (from {what}): "
                                f"analysed in the order domain, {spr} samples per revolution at the mean "
                                f"{mean_hz:.3f} Hz")
                speed = _replace(speed, shaft_hz=mean_hz, source="tacho" if prof_src == "tacho" else "profile",
                                 description=f"mean of the speed profile from {what}; varies by "
                                             f"{100 * variation:.1f} % (order domain)",
                                 variation=variation, varying=True, profile_source=prof_src)
                data = np.stack([_order_track(check_signal(data[i], -1), fs_hz, angle, spr) if i in idx
                                 else np.zeros(1) for i in range(data.shape[0])], axis=0) \
                    if len(idx) == data.shape[0] else None
                if data is None:
                    tracked = {i: _order_track(check_signal(np.asarray(record.data[i], float), -1), fs_hz, angle, spr)
                               for i in idx}
                    m = min(v.size for v in tracked.values())
                    data = np.zeros((max(idx) + 1, m))
                    for i, v in tracked.items():
                        data[i] = v[:m]
                fs_hz = spr * mean_hz
                x0 = data[idx[0]]
                raw0 = amplitude_spectrum(x0, fs_hz)
            else:
                from dataclasses import replace as _replace

                if not tacholess:  # a tacholess estimate that was not used says nothing
                    speed = _replace(speed, variation=variation, profile_source=prof_src)
        angle = prof = None  # a record's worth each: not needed beyond here
    shaft = speed.shaft_hz
    _check_speed(geometry, shaft, x0.size, fs_hz, "the speed used")
    fr = geometry.frequencies(shaft)
    units = record.units
    if not (units in ("g", "m/s^2") and fs_hz > 2000.0):
        warnings.append(f"velocity r.m.s. not computed (units {units!r}, fs {fs_hz:g} Hz; needs acceleration "
                        "and fs > 2 kHz)")
    iso_note = f"ISO 20816-3:2022 Table A.{iso_group}, group {iso_group}, {iso_support} support"
    iso20816_zone(0.0, group=iso_group, support=iso_support)  # checks group and support

    def zone_of(v):
        return None if (v is None or asset != "fixed") else iso20816_zone(v, group=iso_group, support=iso_support)

    route_names = DEFAULT_ROUTES if routes is None else tuple(routes)
    bad = [r for r in route_names if r not in ROUTES]
    if bad:
        raise InputError(f"unknown routes {bad}; allowed {list(ROUTES)}")
    n_fused = max(1, len([r for r in route_names if r in FUSED_ROUTES]))
    n_tests = n_fused * len(idx) * _N_FAMILIES * n_harmonics
    p_line = line_false_alarm(rules.false_alarm, n_tests)
    p_raw = line_false_alarm(rules.false_alarm, len(idx) * _N_FAMILIES * n_raw_harmonics)
    chans = []
    first_raw = [raw0]  # the first channel's spectrum is handed to its analysis, which frees it once used
    del raw0
    for j, (i, name) in enumerate(zip(idx, names)):
        x = x0 if j == 0 else check_signal(data[i], -1)
        chans.append(_analyse_channel(x, fs_hz, geometry, fr, name=name, units=units, n_harmonics=n_harmonics,
                                      n_raw_harmonics=n_raw_harmonics, tolerance=tolerance, gear_teeth=gear_teeth,
                                      p_line=p_line, p_raw=p_raw, zone_of=zone_of, rules=rules,
                                      keep_arrays=keep_arrays, raw=first_raw if j == 0 else None,
                                      route_names=route_names))
    for c in chans:
        warnings.extend(f"{c.name}: {q}" for q in c.quality.findings)
    diag = diagnose(Evidence(tuple(c.evidence for c in chans)), rules)
    if speed.varying:
        from dataclasses import replace as _replace

        diag = _replace(diag, reason=diag.reason + f" (order domain: the speed varied {100 * speed.variation:.1f} %)")
        for c in chans:
            c.envelope = _replace(c.envelope, order_domain=True)
    lead = next((c for c in chans if c.name == diag.channel), chans[0])
    ratio = None
    if baseline is not None:
        b = check_range("baseline", baseline, 0.0, None, low_open=True)
        ratio = (lead.velocity if lead.velocity is not None else lead.indicators.rms) / b
    severity = assess_severity(diag, zone=lead.zone, asset=asset, iso_note=iso_note, baseline_ratio=ratio,
                               quality_findings=lead.quality.findings, traction_motor="traction" in geometry.name)
    per_channel = tuple(
        ChannelResult(channel=c.name, indicators=c.indicators, envelope=c.envelope, quality=c.quality,
                      diagnosis=diag if len(chans) == 1 else diagnose(Evidence((c.evidence,)), rules))
        for c in chans)
    return ScoreResult(
        record=record.source or "", channel=lead.name, fs_hz=fs_hz, n_samples=int(x0.size), bearing=geometry,
        frequencies=fr, speed=speed, indicators=lead.indicators, envelope=lead.envelope,
        harmonics=_harmonic_lines(lead.table), diagnosis=diag, severity=severity, quality=lead.quality,
        channels=per_channel, warnings=tuple(warnings), rules=rules.to_dict(), gear_teeth=gear_teeth,
        spectra=lead.spectra)
