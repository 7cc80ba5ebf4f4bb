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

from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
from . import _fft as sfft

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
from .order_domain import order_domain
from .speed import DEFAULT_SEARCH, resolve_speed

__all__ = ["score_record", "analyse_signal", "speed_from_metadata", "accelerometer_channels"]

_RPM_KEYS = ("rpm", "shaft_rpm", "speed_rpm")
_HZ_KEYS = ("shaft_hz", "speed_hz", "rate")
_NOT_ACCELEROMETER = ("tacho", "tach", "keyphasor", "key", "rpm", "speed", "trigger", "pulse", "encoder")
_N_FAMILIES = 3  # BPFO, BPFI, 2xBSF: the location families a verdict can name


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

    speed, raw0 = _first_speed(record, geometry, x0, fs_hz, shaft_hz, estimate_speed, speed_search, tolerance,
                               warnings)
    n_rev = speed.shaft_hz * x0.size / fs_hz
    if tacho is not None or speed_profile is not None or (speed.source not in ("refined",) and n_rev >= 30):
        tacho_index = None if tacho is None else _pick_channel(record, tacho)
        speed, tracked = order_domain(record, data, idx, x0, fs_hz, speed, raw0, warnings, tacho_index=tacho_index,
                                      pulses_per_rev=pulses_per_rev, speed_profile=speed_profile,
                                      speed_search=speed_search, tolerance=tolerance)
        if tracked is not None:
            data, fs_hz = tracked
            tracked = None
            x0 = data[idx[0]]
            raw0 = amplitude_spectrum(x0, fs_hz)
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

    route_names, p_line, p_raw = _line_false_alarms(routes, rules, len(idx), n_harmonics, n_raw_harmonics)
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
    diag, lead, severity, per_channel = _verdict(chans, rules, speed, geometry, asset=asset, iso_note=iso_note,
                                                 baseline=baseline)
    return ScoreResult(
        record=record.source or "", channel=lead.name, fs_hz=fs_hz, n_samples=int(x0.size), bearing=geometry,
        frequencies=fr, speed=speed, indicators=lead.indicators, envelope=lead.envelope,
        harmonics=_harmonic_lines(lead.table), diagnosis=diag, severity=severity, quality=lead.quality,
        channels=per_channel, warnings=tuple(warnings), rules=rules.to_dict(), gear_teeth=gear_teeth,
        spectra=lead.spectra)


def _first_speed(record, geometry, x0, fs_hz, shaft_hz, estimate_speed, speed_search, tolerance, warnings):
    """The shaft speed from the given, stored or estimated one refined on the first channel's amplitude
    spectrum (:func:`diagnostics.speed.resolve_speed`), and that spectrum ``(f [Hz], amplitude [U])``; the
    speed's warnings are appended to ``warnings``."""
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
    return speed, raw0


def _line_false_alarms(routes, rules, n_channels, n_harmonics, n_raw_harmonics):
    """The routes to run, and the false-alarm probability [-] of one line in an envelope spectrum and in the
    raw spectrum: the record's ``rules.false_alarm`` shared (Bonferroni) by every fused route, channel,
    location family and harmonic searched."""
    route_names = DEFAULT_ROUTES if routes is None else tuple(routes)
    bad = [r for r in route_names if r not in ROUTES]
    if bad:
        raise InputError(f"unknown routes {bad}; allowed {list(ROUTES)}")
    n_fused = max(1, len([r for r in route_names if r in FUSED_ROUTES]))
    n_tests = n_fused * n_channels * _N_FAMILIES * n_harmonics
    p_line = line_false_alarm(rules.false_alarm, n_tests)
    p_raw = line_false_alarm(rules.false_alarm, n_channels * _N_FAMILIES * n_raw_harmonics)
    return route_names, p_line, p_raw


def _verdict(chans, rules, speed, geometry, *, asset, iso_note, baseline):
    """The diagnosis over every channel's evidence, the channel that carried it, its severity and the
    per-channel results (each channel's own diagnosis where there are several)."""
    diag = diagnose(Evidence(tuple(c.evidence for c in chans)), rules)
    if speed.varying:
        diag = replace(diag, reason=diag.reason + f" (order domain: the speed varied {100 * speed.variation:.1f} %)")
        for c in chans:
            c.envelope = replace(c.envelope, order_domain=True)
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
    return diag, lead, severity, per_channel
