"""The fault report: one self-contained HTML page per scored record.

Input is the :class:`~diagnostics.results.ScoreResult` of :func:`diagnostics.scoring.score_record`
(or its ``to_dict()`` read back from JSON) plus the :class:`diagnostics.record.Record` itself, from which the waveform, spectrum and squared envelope
spectrum are drawn. The verdict, severity and action are the scoring's own (``result.severity``): the
page never re-rates a record. :func:`build_fault_view` turns both into a plain dict (everything the page shows,
numbers already reduced for display); the HTML page and its JSON twin are two renderings of it.

Spectra: :func:`diagnostics.spectra.amplitude_spectrum` (Hann, coherent-gain corrected) and
:func:`diagnostics.envelope.squared_envelope_spectrum` (FFT band-pass + analytic signal) in the band
the scoring chose (kurtogram), else the whole band. Markers come from
:func:`diagnostics.harmonics.characteristic_lines`.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from racewave.diagnostics import __version__
from racewave.diagnostics.errors import InputError
from racewave.diagnostics.kinematics import TRACTION_MOTOR_PINION_TEETH
from racewave.diagnostics.results import ScoreResult
from racewave.diagnostics.severity import ISO_ZONES, SEVERITY_LABELS as SEVERITY_LABEL

from . import _render
from .plots import HarmonicChart, KurtogramPlot, Marker, SpectrumPlot, WaveformPlot, render_svg

#: Traction-motor bearings whose pinion sits on the same shaft (GMF markers): name -> pinion teeth.
#: hx-traction-motor-de: :data:`diagnostics.kinematics.TRACTION_MOTOR_PINION_TEETH` (P-Table 1).
TRACTION_MOTOR_PINIONS = {"hx-traction-motor-de": TRACTION_MOTOR_PINION_TEETH}

#: display name, unit kind ("signal" = the record's unit) of the :class:`~diagnostics.results.Indicators` fields
_INDICATORS = {
    "rms": ("RMS", "signal"),
    "ppv": ("Peak-to-peak (PPV)", "signal"),
    "peak": ("Peak", "signal"),
    "crest_factor": ("Crest factor", "-"),
    "kurtosis": ("Kurtosis", "-"),
    "skewness": ("Skewness", "-"),
    "prewhitened_kurtosis": ("Kurtosis, prewhitened", "-"),
    "band_kurtosis": ("Spectral kurtosis in the envelope band", "-"),
    "velocity_rms_mm_s": ("Velocity RMS (ISO 20816 band)", "mm/s"),
    "rms_m_s2": ("RMS (SI units)", "m/s²"),
}


def _float(v):
    try:
        f = float(v)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def as_score_result(result) -> ScoreResult:
    """A :class:`~diagnostics.results.ScoreResult`, or its ``to_dict()`` form (e.g. ``racewave score
    --json`` read back), as a ScoreResult."""
    if isinstance(result, ScoreResult):
        return result
    if isinstance(result, dict):
        return ScoreResult.from_dict(result)
    raise InputError(f"result must be a ScoreResult (score_record) or its to_dict(), got {type(result).__name__}")


def _indicator_rows(indicators):
    """Indicator table rows (name, value, unit, key) of an :class:`~diagnostics.results.Indicators`."""
    rows = []
    units = indicators.units
    for key, (name, kind) in _INDICATORS.items():
        value = _float(getattr(indicators, key))
        if value is None:
            continue
        unit = units if kind == "signal" else kind
        rows.append({"key": key, "name": name, "value": value, "unit": str(unit).replace("^2", "²")})
    return rows


def _harmonic_rows(harmonics):
    """Main lines (no sidebands) of the harmonic table for the chart."""
    dom = {"raw": "spectrum"}
    return [{"line": h.family, "harmonic": h.harmonic, "domain": dom.get(h.spectrum, h.spectrum),
             "prominence_db": _float(h.prominence_db), "significant": h.significant,
             "threshold_db": _float(h.threshold_db)} for h in harmonics if h.sideband == 0]


def _evidence_rows(diagnosis):
    return [{"line": e.line, "harmonic": e.harmonic, "sideband": {-1: "−", 1: "+"}.get(e.sideband, ""),
             "excess_db": _float(e.excess_db), "spectrum": e.spectrum, "frequency_hz": _float(e.frequency_hz),
             "prominence_db": _float(e.prominence_db), "note": ""} for e in diagnosis.evidence]


def verdict_view(result: ScoreResult) -> dict:
    """The verdict as the page shows it: the scoring's own severity and diagnosis, nothing recomputed."""
    sev, d = result.severity, result.diagnosis
    return {"severity": sev.level, "label": sev.label, "headline": sev.headline, "reason": d.reason or None,
            "finding": sev.finding, "recommendation": sev.action, "notes": list(sev.notes), "basis": sev.basis,
            "location": d.location, "kind": d.kind, "route": d.route, "channel": d.channel, "score": d.score}


# --------------------------------------------------------------------------------------------------
# markers and spectra
# --------------------------------------------------------------------------------------------------
def _markers(bearing, shaft_hz, *, n_harmonics, gear_teeth, emphasise, traction_motor, f_max):
    """Markers of the characteristic lines: main lines labelled for harmonic 1–2 (all harmonics for
    the emphasised family), sidebands as short unlabelled ticks."""
    from racewave.diagnostics.harmonics import characteristic_lines

    table = characteristic_lines(bearing, shaft_hz, n_harmonics=n_harmonics, gear_teeth=gear_teeth)
    rename = {"BPFO": "RPFO", "BPFI": "WPF"} if traction_motor else {}
    out = []
    for fam, h, sb, f in table[["family", "harmonic", "sideband", "expected_hz"]].itertuples(index=False):
        if f > f_max or f <= 0:
            continue
        name = rename.get(fam, fam)
        if sb == 0:
            label = name if h == 1 else f"{h}×{name}"
            labelled = fam in emphasise or h == 1
            out.append(Marker(float(f), label, fam, labelled))
        else:
            out.append(Marker(float(f), f"{name}{'+' if sb > 0 else '−'}sb", "sideband", False))
    return out


def _channel_signal(record, channel):
    if record is None:
        return None
    if channel is not None and channel in record.channels:
        x = record.channel(channel)
    else:
        x = record.data[0] if record.data.ndim == 2 else record.data
    return np.asarray(x, dtype=float)


def _spectra(x, fs, band, spectra=None, ses_name="ses_band", *, bearing=None, shaft_hz=None, gear_teeth=None):
    """Amplitude spectrum and SES for display: the scoring's own arrays when it kept them
    (:class:`~diagnostics.results.Spectra`, ``score_record(..., keep_arrays=True)``), else recomputed by
    the scoring's own chain (:func:`diagnostics.scoring.analyse_signal`) when bearing and speed are
    known, else with cepstral prewhitening and the SES of ``band``. NaN/inf samples are set to 0 for display.

    Returns ``(f, amp), (fe, ses), kurtogram`` (the :class:`~diagnostics.envelope.Kurtogram` or None).
    """
    if spectra is not None:
        ses = spectra.routes.get(ses_name) or spectra.ses_band or spectra.ses
        return tuple(spectra.raw), tuple(ses), spectra.kurtogram
    if bearing is not None and shaft_hz:
        from racewave.diagnostics.scoring import analyse_signal

        try:
            spectra = analyse_signal(np.where(np.isfinite(x), x, 0.0), fs, bearing, shaft_hz,
                                     gear_teeth=gear_teeth)["spectra"]
        except InputError:
            spectra = None
        if spectra is not None:
            return _spectra(x, fs, band, spectra, ses_name)
    from racewave.diagnostics.envelope import prewhiten_cepstral, squared_envelope_spectrum
    from racewave.diagnostics.spectra import amplitude_spectrum

    x = np.where(np.isfinite(x), x, 0.0)
    f, amp = amplitude_spectrum(x, fs)
    xw = prewhiten_cepstral(x, fs)
    fe, ses = squared_envelope_spectrum(xw, fs, band=band if ses_name != "ses" else None)
    return (f, amp), (fe, ses), None


def _band_from(result, fs):
    """The envelope band [Hz] the scoring used (kurtogram), or None."""
    lo, hi = (float(v) for v in result.envelope.ses_band_hz)
    lo, hi = max(0.0, lo), min(fs / 2.0, hi)
    return (lo, hi) if hi > lo else None


def _ses_choice(diagnosis):
    """Which SES to draw: the route the evidence cites, else the band search's."""
    for e in diagnosis.evidence:
        if e.spectrum != "raw":
            return e.spectrum
    return "band_search"


# --------------------------------------------------------------------------------------------------
def build_fault_view(result, record=None, *, n_harmonics=5) -> dict:
    """Everything the fault report shows, as a plain dict (plots as plot objects under ``_plots``).

    Parameters
    ----------
    result : ScoreResult or dict
        Output of :func:`diagnostics.scoring.score_record` (or its ``to_dict()``).
    record : diagnostics.record.Record, optional
        The record that was scored; without it the page has no waveform or spectra.
    n_harmonics : int
        Harmonics per characteristic line in the markers [-].
    """
    result = as_score_result(result)
    source = result.record or (record.source if record is not None else "") or "—"
    channel = result.channel
    units = result.indicators.units or (record.units if record is not None else "")
    bearing_name = result.bearing.name
    gear_teeth = result.gear_teeth or TRACTION_MOTOR_PINIONS.get(bearing_name)
    traction_motor = bearing_name in TRACTION_MOTOR_PINIONS
    zone = result.severity.iso_zone
    verdict = verdict_view(result)
    harmonic_rows = _harmonic_rows(result.harmonics)
    evidence = _evidence_rows(result.diagnosis)
    if traction_motor:  # the paper's names (P-Table 1): RPFO = BPFO, WPF = RPFI = BPFI
        names = {"BPFO": "RPFO", "BPFI": "WPF"}
        for r in harmonic_rows + evidence:
            r["line"] = names.get(r["line"], r["line"])
    warnings = list(result.warnings)
    if record is not None:
        for w in record.warnings or []:
            if str(w) not in warnings:
                warnings.append(str(w))
    meta = record.metadata if record is not None else {}
    plots = _signal_plots(result, _channel_signal(record, channel), units, verdict["location"],
                          gear_teeth=gear_teeth, traction_motor=traction_motor, n_harmonics=n_harmonics)
    if harmonic_rows:
        thr = [r["threshold_db"] for r in harmonic_rows if r["threshold_db"] is not None]
        plots["harmonics"] = HarmonicChart(harmonic_rows, title="Harmonic indicators",
                                           threshold_db=float(np.median(thr)) if thr else None)
    return {
        "title": f"{Path(source).name or source}" + (f" · {channel}" if channel else ""),
        "identity": _identity_rows(result, source, units),
        "metadata": [(str(k), _short(v)) for k, v in (meta or {}).items()],
        "verdict": verdict,
        "zone": zone,
        "zone_text": ISO_ZONES.get(zone) if zone else None,
        "zone_standard": result.severity.iso_note,
        "warnings": warnings,
        "indicators": _indicator_rows(result.indicators),
        "frequencies": _frequency_rows(result.frequencies, gear_teeth, traction_motor),
        "evidence": evidence,
        "harmonics": harmonic_rows,
        "classifier": _classifier(result.classifier),
        "traction_motor": traction_motor,
        "_plots": plots,
    }


def _identity_rows(result, source, units) -> list:
    """(label, text) rows of the record's identity: file, channel, rate, duration, unit, speed, bearing."""
    fs, shaft_hz = result.fs_hz, result.shaft_hz
    return [
        ("File", str(source)),
        ("Channel", result.channel or "—"),
        ("Sampling rate", f"{_render.format_number(fs, 6)} Hz"),
        ("Duration", f"{_render.format_number(result.duration_s, 4)} s ({result.n_samples:,} samples)"),
        ("Unit", str(units).replace("^2", "²") if units else "—"),
        ("Shaft speed", f"{_render.format_number(shaft_hz, 5)} Hz = {_render.format_number(shaft_hz * 60, 5)} rpm"
                        f" ({result.speed.description})"),
        ("Bearing", result.bearing.name),
        ("racewave", __version__),
    ]


def _frequency_rows(fr, gear_teeth, traction_motor) -> list:
    """The characteristic frequencies [Hz] and orders [-] of the bearing (and the gear mesh)."""
    names = [("Shaft", "f_s", fr.shaft_hz), ("Cage (FTF)", "f_c", fr.ftf_hz),
             ("Outer race (BPFO" + (" = RPFO)" if traction_motor else ")"), "", fr.bpfo_hz),
             ("Inner race (BPFI" + (" = WPF)" if traction_motor else ")"), "", fr.bpfi_hz),
             ("Element spin (BSF)", "", fr.bsf_hz), ("Element defect (2×BSF)", "", fr.two_bsf_hz)]
    if gear_teeth:
        names.append((f"Gear mesh (GMF, {gear_teeth} teeth)", "", gear_teeth * fr.shaft_hz))
    return [{"name": a, "symbol": s, "hz": float(v), "order": float(v / fr.shaft_hz)} for a, s, v in names]


def _signal_plots(result, x, units, location, *, gear_teeth, traction_motor, n_harmonics) -> dict:
    """The waveform, the two amplitude spectra, the squared envelope spectrum and the kurtogram of the
    channel signal ``x`` (none without it)."""
    fs, shaft_hz, bearing = result.fs_hz, result.shaft_hz, result.bearing
    plots = {}
    if x is None or not fs:
        return plots
    quantity = "velocity" if str(units).replace(" ", "") in ("mm/s", "m/s", "in/s") else "acceleration"
    plots["waveform"] = WaveformPlot.from_signal(x, fs, units or "-", title="Waveform (min/max per pixel)",
                                                 quantity=quantity)
    ses_name = _ses_choice(result.diagnosis)
    route = next((r for r in result.envelope.routes if r.name == ses_name), None)
    band = tuple(route.band_hz) if route is not None else _band_from(result, fs)
    if result.spectra is None and ses_name != "band_search":
        ses_name, route = "band_search", None  # recomputed from the record: the band search's SES
        band = _band_from(result, fs)
    (f, amp), (fe, ses), kurtogram = _spectra(x, fs, band, result.spectra, ses_name, bearing=bearing,
                                              shaft_hz=shaft_hz, gear_teeth=result.gear_teeth)
    fr = result.frequencies
    fault_top = n_harmonics * max(fr.bpfi_hz, fr.two_bsf_hz) * 1.08
    full_markers = _full_band_markers(result, location, gear_teeth=gear_teeth, traction_motor=traction_motor,
                                      n_harmonics=n_harmonics)
    emphasise = {"inner_race": {"BPFI"}, "outer_race": {"BPFO"}, "rolling_element": {"BSF", "2xBSF"}}.get(location, set())
    low_markers = _markers(bearing, shaft_hz, n_harmonics=n_harmonics, gear_teeth=None,
                           emphasise=emphasise, traction_motor=traction_motor, f_max=fault_top)
    plots["spectrum"] = SpectrumPlot.from_spectrum(
        f, amp, f"amplitude [{units}]", title="Amplitude spectrum, full band", markers=full_markers)
    plots["spectrum_low"] = SpectrumPlot.from_spectrum(
        f, amp, f"amplitude [{units}]", title=f"Amplitude spectrum, 0–{fault_top:.0f} Hz",
        markers=low_markers, f_max_hz=min(fault_top, fs / 2))
    band_text = f"band {band[0]:.0f}–{band[1]:.0f} Hz" if band else "whole band"
    what = route.description if route is not None else "band search (prewhitened signal, constrained kurtogram)"
    plots["ses"] = SpectrumPlot.from_spectrum(
        fe, ses, "squared envelope [-]",
        title=f"Squared envelope spectrum: {what} ({band_text})",
        markers=low_markers, f_max_hz=min(fault_top, fe[-1]), log_y=False,
        f_min_hz=min(2.0, 0.1 * shaft_hz) if shaft_hz else 2.0)
    if kurtogram is not None and getattr(kurtogram, "kurtosis", None) is not None:
        plots["kurtogram"] = KurtogramPlot.from_kurtogram(kurtogram)
    return plots


def _full_band_markers(result, location, *, gear_teeth, traction_motor, n_harmonics) -> list:
    """Markers of the full-band spectrum: the gear mesh and, on a traction motor, the 1st–12th harmonics
    of WPF (or RPFO for an outer-race verdict) that the paper reads in the high band (P §3.1–3.2)."""
    fs, shaft_hz, fr = result.fs_hz, result.shaft_hz, result.frequencies
    markers = []
    if gear_teeth:
        markers = [m for m in _markers(result.bearing, shaft_hz, n_harmonics=n_harmonics, gear_teeth=gear_teeth,
                                       emphasise={"GMF"}, traction_motor=traction_motor, f_max=fs / 2)
                   if m.family == "GMF"]
    if traction_motor:
        line = "BPFI" if location != "outer_race" else "BPFO"
        base = fr.bpfi_hz if line == "BPFI" else fr.bpfo_hz
        name = "WPF" if line == "BPFI" else "RPFO"
        markers += [Marker(k * base, f"{k}×{name}", line, k in (1, 8, 10, 12)) for k in range(1, 13) if k * base < fs / 2]
    return markers


def _classifier(c):
    """Classifier section from ``result["classifier"]`` (:func:`diagnostics.classify.apply_model`):
    ``{probabilities: [(label, p)], predicted, amplitude_um, status, reasons, details}``."""
    if not c or not isinstance(c, dict):
        return None
    probs = c.get("probabilities", c.get("proba"))
    pairs = []
    if isinstance(probs, dict):
        pairs = [(str(k), _float(v)) for k, v in probs.items()]
    elif probs is not None:
        pairs = [(str(r.get("label", r.get("class"))), _float(r.get("probability", r.get("p"))))
                 for r in _as_records(probs)]
    pairs = sorted(((k, v) for k, v in pairs if v is not None), key=lambda kv: -kv[1])
    status = str(c.get("status", "ok"))
    reasons = [str(r) for r in (c.get("reasons") or [])]
    shown = {"probabilities", "proba", "reasons", "status"}
    details = [(str(k).replace("_", " "), _short(v)) for k, v in c.items()
               if k not in shown and isinstance(v, (str, int, float, bool))]
    return {"probabilities": pairs, "status": status, "outside_domain": status != "ok", "reasons": reasons,
            "predicted": c.get("predicted"), "amplitude_um": _float(c.get("amplitude_um")), "details": details}


def _as_records(probs):
    """Class probabilities given as a list — of ``{"label", "probability"}`` mappings or ``(label, p)``
    pairs (a JSON round trip of the classifier section) — as mappings."""
    out = []
    for r in probs:
        if isinstance(r, dict):
            out.append(r)
        elif isinstance(r, (list, tuple)) and len(r) == 2:
            out.append({"label": r[0], "probability": r[1]})
    return out


def _short(v, limit=200):
    text = v if isinstance(v, str) else repr(v) if not isinstance(v, (int, float)) else _render.format_number(v, 6)
    text = str(text)
    return text if len(text) <= limit else text[:limit - 1] + "…"


_FIGURE_CAPTIONS = {
    "waveform": "Each pixel column shows the minimum and maximum of the samples it covers, so short impacts stay visible.",
    "spectrum": "Whole band, logarithmic amplitude. Dashed lines: gear mesh and, for traction motors, the "
                "WPF/RPFO harmonics the paper uses (8th–12th in the high band).",
    "spectrum_low": "Low band with the bearing's characteristic frequencies (dashed, labelled) and their "
                    "sidebands (short ticks at the bottom).",
    "ses": "Squared envelope spectrum: repeated impacts of a localized defect show as a ladder of lines at "
           "the defect frequency.",
    "harmonics": "Prominence of each harmonic over the local noise floor; bars above the dashed threshold are "
                 "significant (false-alarm probability 0.1 % per line).",
    "kurtogram": "Where the impulses are: spectral kurtosis of every band of the 1/3-binary tree (Antoni 2007); "
                 "the outlined band is the one it selected for the band-limited envelope spectrum.",
}


def render_fault_html(view: dict, *, json_name: str | None = None, back_href: str | None = None) -> str:
    figures = []
    sizes = {"harmonics": (9.0, 2.6), "kurtogram": (9.0, 2.2)}
    for key, plot in view["_plots"].items():
        w, h = sizes.get(key, (9.0, 2.5))
        figures.append({"key": key, "svg": _render.Markup(render_svg(plot, key, width_in=w, height_in=h)),
                        "caption": _FIGURE_CAPTIONS.get(key, "")})
    return _render.render("fault.html", view=view, figures=figures, json_name=json_name,
                          severity_labels=SEVERITY_LABEL, back_href=back_href)


def view_to_json(view: dict) -> dict:
    out = {k: v for k, v in view.items() if not k.startswith("_")}
    out["identity"] = dict(view["identity"])
    out["metadata"] = dict(view["metadata"])
    out["plots"] = {k: p.to_dict() for k, p in view["_plots"].items()}
    out["racewave_version"] = __version__
    out["kind"] = "racewave-fault-report"
    return out


def write_fault_report(result, record, path, *, json_twin=False, back_href=None) -> Path:
    """Write the fault report of one scored record (and, with ``json_twin``, ``<path>.json`` beside it).

    Parameters
    ----------
    result : ScoreResult or dict
        Output of :func:`diagnostics.scoring.score_record` (or its ``to_dict()``).
    record : diagnostics.record.Record or None
        The scored record (waveform and spectra).
    path : str or Path
        Output HTML file; its folder is created.
    json_twin : bool
        Also write a JSON file with everything the page shows (same stem, ``.json``).
    back_href : str, optional
        Relative link to the page this report belongs to (the trend report), shown at the top.

    Returns
    -------
    Path of the HTML file.
    """
    from racewave.diagnostics.io.jsonio import to_json

    path = Path(path)
    view = build_fault_view(result, record)
    json_path = path.with_suffix(".json") if json_twin else None
    html = render_fault_html(view, json_name=json_path.name if json_path else None, back_href=back_href)
    if json_path is not None:
        _render.write_text_atomic(json_path, to_json(view_to_json(view)) + "\n")
    return _render.write_text_atomic(path, html)
