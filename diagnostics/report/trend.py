"""The trend report: one asset measured again and again, each indicator over time against alert levels.

Alert levels (ISO 20816-1 §6 and common condition-monitoring practice: alarms set relative to the
machine's own healthy baseline): unless absolute levels are given, level ``i`` of an indicator is
``factor_i × baseline`` with factors 2, 4, 8, where the baseline is the median of the first
``baseline_count`` records (the records the asset started from). Levels apply to indicators that are
positive by nature (RMS, PPV, peak, crest factor, kurtosis, velocity RMS); skewness has no ratio level.
"""
from __future__ import annotations

import datetime as _dt
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from racewave.diagnostics.errors import InputError

from . import _render
from .fault import SEVERITY_LABEL, _indicator_rows, as_score_result, verdict_view
from .plots import Level, LinePlot, Series, render_svg

DEFAULT_FACTORS = (2.0, 4.0, 8.0)
_LEVEL_NAMES = ("watch", "warning", "alarm")
_LEVEL_COLOURS = ("#c98a00", "#d9621c", "#b42318")
#: indicators without a meaningful ratio level
_NO_RATIO = {"skewness"}
#: indicators that repeat another one in other units
_REDUNDANT = {"rms_m_s2"}


@dataclass
class TrendEntry:
    """One scored record in a trend.

    label : str            display name (the file name)
    result : ScoreResult   output of score_record (or its to_dict())
    time : datetime or None  when the record was taken
    time_origin : str      "metadata", "file name" or "" (unknown)
    report_href : str or None  relative link to the record's own fault report
    units : str            unit of the record's signal
    """

    label: str
    result: dict
    time: _dt.datetime | None = None
    time_origin: str = ""
    report_href: str | None = None
    units: str = ""
    extra: dict = field(default_factory=dict)


def _parse_time(value):
    """datetime from a metadata value (ISO string, datetime, POSIX seconds), else None."""
    try:
        from racewave.diagnostics.io._common import timestamp_to_iso
    except ImportError:  # pragma: no cover - the io package is part of the distribution
        timestamp_to_iso = None
    iso = None
    if timestamp_to_iso is not None:
        try:
            iso = timestamp_to_iso(value)
        except (TypeError, ValueError):
            iso = None
    elif isinstance(value, str):
        iso = value
    if not iso:
        return None
    try:
        t = _dt.datetime.fromisoformat(str(iso).replace("Z", "+00:00"))
    except ValueError:
        return None
    return t.replace(tzinfo=None) if t.tzinfo is None else t.astimezone(_dt.timezone.utc).replace(tzinfo=None)


def _time_from_name(name):
    try:
        from racewave.diagnostics.io._common import timestamp_from_name
    except ImportError:  # pragma: no cover
        return None
    iso = timestamp_from_name(str(name))
    return _parse_time(iso) if iso else None


def record_time(record):
    """(datetime or None, origin) of a record: ``metadata['timestamp']`` (or ``time``/``date``/
    ``start_time``) first, then a date/time in the file name."""
    meta = getattr(record, "metadata", None) or {}
    for key in ("timestamp", "time", "datetime", "date", "start_time", "recorded"):
        if key in meta:
            t = _parse_time(meta[key])
            if t is not None:
                # diagnostics.io fills metadata["timestamp"] from the file name when the file has none,
                # and says so in "timestamp_source"
                origin = "file name" if (key == "timestamp" and "name" in str(meta.get("timestamp_source", ""))) \
                    else "metadata"
                return t, origin
    t = _time_from_name(Path(str(getattr(record, "source", "")).split("::")[0]).name)
    if t is not None:
        return t, "file name"
    return None, ""


def _natural_key(text):
    return [int(p) if p.isdigit() else p.lower() for p in re.split(r"(\d+)", str(text))]


def order_records(items, *, key=lambda item: item):
    """Order records of one asset in time.

    Each item (or ``key(item)``) is a :class:`~diagnostics.record.Record`. When every record has a
    time (metadata or file name) they are sorted by it; otherwise by the natural order of their file
    names (``rec2`` before ``rec10``).

    Returns
    -------
    list of (item, datetime or None, origin)
    """
    rows = []
    for it in items:
        rec = key(it)
        t, origin = record_time(rec)
        rows.append((it, t, origin, Path(str(getattr(rec, "source", ""))).name))
    if rows and all(t is not None for _, t, _, _ in rows):
        rows.sort(key=lambda r: (r[1], _natural_key(r[3])))
    else:
        rows.sort(key=lambda r: _natural_key(r[3]))
    return [(it, t, origin) for it, t, origin, _ in rows]


def parse_levels(specs):
    """``["rms=1.5,3,6", ...]`` → ``{"rms": (1.5, 3.0, 6.0)}`` (three increasing positive levels)."""
    out = {}
    for spec in specs or []:
        name, sep, values = str(spec).partition("=")
        if not sep or not name.strip():
            raise InputError(f"level must look like NAME=L1,L2,L3, got {spec!r}")
        try:
            vals = tuple(float(v) for v in values.split(","))
        except ValueError:
            raise InputError(f"levels of {name!r} must be numbers, got {values!r}") from None
        if len(vals) != 3 or not all(math.isfinite(v) for v in vals) or not (vals[0] < vals[1] < vals[2]):
            raise InputError(f"levels of {name!r} must be three increasing finite numbers, got {values!r}")
        out[name.strip()] = vals
    return out


def _check_factors(factors):
    f = tuple(float(v) for v in factors)
    if len(f) != 3 or not all(math.isfinite(v) and v > 0 for v in f) or not (f[0] < f[1] < f[2]):
        raise InputError(f"factors must be three increasing positive numbers, got {list(factors)!r}")
    return f


def build_trend_view(entries, *, factors=DEFAULT_FACTORS, levels=None, baseline_count=1, asset=None):
    """Everything the trend page shows, as a dict (plots under ``_plots``).

    Parameters
    ----------
    entries : list of TrendEntry
        Already in time order (see :func:`order_records`).
    factors : three increasing floats
        Alert levels as multiples of the baseline [-] (default 2, 4, 8).
    levels : dict name -> (L1, L2, L3), optional
        Absolute levels in the indicator's unit; they replace the factors for that indicator.
    baseline_count : int
        Number of first records whose median is the baseline, 1 <= n <= len(entries).
    asset : str, optional
        Name of the asset (default: the common folder of the records).
    """
    entries = list(entries)
    if not entries:
        raise InputError("a trend needs at least one record, got none")
    factors = _check_factors(factors)
    levels = dict(levels or {})
    if isinstance(baseline_count, bool) or not isinstance(baseline_count, int) or \
            not 1 <= baseline_count <= len(entries):
        raise InputError(f"baseline_count must be an integer in [1, {len(entries)}], got {baseline_count!r}")

    per_entry, names, units, display = _indicator_table(entries)
    unknown = sorted(set(levels) - set(names))
    if unknown:
        raise InputError(f"levels given for unknown indicators {unknown}; indicators are {names}")
    timed = all(e.time is not None for e in entries)
    indicator_levels, plots = _trend_plots(entries, per_entry, names, units, display, timed, factors=factors,
                                           levels=levels, baseline_count=baseline_count)
    rows = _trend_rows(entries, per_entry, names, display, indicator_levels)
    order_origin = sorted({e.time_origin for e in entries if e.time_origin})
    if asset is None:
        parents = {str(Path(str(e.extra.get("source", e.label))).parent) for e in entries}
        asset = parents.pop() if len(parents) == 1 else "several folders"
    return {
        "asset": str(asset),
        "n_records": len(entries),
        "ordered_by": ("time from " + " and ".join(order_origin)) if timed else "file name (no time found in every record)",
        "factors": factors,
        "baseline_count": baseline_count,
        "indicators": [{"key": n, "name": display[n], "unit": units[n], **indicator_levels[n]} for n in names],
        "rows": rows,
        "latest": rows[-1],
        "_plots": plots,
    }


def _indicator_table(entries):
    """(per entry: its numeric indicator values and score result; the indicator keys in first-seen order;
    their units; their display names)."""
    per_entry, names, units, display = [], [], {}, {}
    for e in entries:
        result = as_score_result(e.result)
        vals = {}
        for r in _indicator_rows(result.indicators):
            if r["key"] in _REDUNDANT:
                continue
            if isinstance(r["value"], (int, float)) and r["value"] is not None:
                vals[r["key"]] = float(r["value"])
                if r["key"] not in names:
                    names.append(r["key"])
                units.setdefault(r["key"], r["unit"])
                display.setdefault(r["key"], r["name"])
        per_entry.append((vals, result))
    return per_entry, names, units, display


def _trend_plots(entries, per_entry, names, units, display, timed, *, factors, levels, baseline_count):
    """(per indicator: baseline, alert levels and their origin; a trend plot per indicator)."""
    xs = [e.time for e in entries] if timed else list(range(1, len(entries) + 1))
    ticklabels = None if timed else [e.label for e in entries]
    indicator_levels, plots = {}, {}
    for name in names:
        ys = [v.get(name, math.nan) for v, _ in per_entry]
        base_vals = [y for y in ys[:baseline_count] if math.isfinite(y)]
        baseline = float(np.median(base_vals)) if base_vals else None
        if name in levels:
            lv, origin = levels[name], "given"
        elif baseline is not None and baseline > 0 and name not in _NO_RATIO:
            lv, origin = tuple(f * baseline for f in factors), "baseline"
        else:
            lv, origin = None, ""
        indicator_levels[name] = {"baseline": baseline, "levels": lv, "origin": origin}
        lines = []
        if lv is not None:
            for i, (value, colour) in enumerate(zip(lv, _LEVEL_COLOURS)):
                text = (f"{factors[i]:g}× baseline" if origin == "baseline" else _LEVEL_NAMES[i])
                lines.append(Level(value, text, colour))
        if baseline is not None:
            lines.insert(0, Level(baseline, "baseline", "#1b7f3b", ":"))
        plots[f"trend-{_safe_key(name)}"] = LinePlot(
            [Series(tuple(xs), tuple(ys), "", "#1f5f99")], xlabel="time" if timed else "",
            ylabel=f"{display[name]} [{units[name] or '-'}]", title=display[name], levels=lines,
            x_ticklabels=ticklabels, x_is_time=timed)
    return indicator_levels, plots


def _trend_rows(entries, per_entry, names, display, indicator_levels) -> list:
    """One row per record: its verdict, ISO zone and the highest alert level its indicators reached."""
    rows = []
    for e, (vals, result) in zip(entries, per_entry):
        by_level, worst = {}, 0
        for name, v in vals.items():
            lv = indicator_levels[name]["levels"]
            if lv is None or not math.isfinite(v):
                continue
            k = sum(v >= x for x in lv)
            if k:
                by_level.setdefault(k, []).append(display[name])
            worst = max(worst, k)
        exceeded = [f"{_LEVEL_NAMES[k - 1]}: {', '.join(by_level[k])}" for k in sorted(by_level, reverse=True)]
        trend_sev = ["ok", *_LEVEL_NAMES][worst]
        rows.append({
            "label": e.label, "time": e.time.isoformat(sep=" ") if e.time else "—", "origin": e.time_origin,
            "href": e.report_href, "verdict": verdict_view(result), "zone": result.severity.iso_zone,
            "trend_severity": trend_sev, "trend_label": SEVERITY_LABEL[trend_sev], "exceeded": exceeded,
            "values": {n: vals.get(n) for n in names},
        })
    return rows


def _safe_key(name):
    return re.sub(r"[^A-Za-z0-9_-]", "_", str(name)) or "x"


def render_trend_html(view):
    figures = [{"key": k, "svg": _render.Markup(render_svg(p, k, width_in=5.6, height_in=2.9 if p.x_ticklabels else 2.5)), "title": p.title}
               for k, p in view["_plots"].items()]
    return _render.render("trend.html", view=view, figures=figures)


def trend_view_to_json(view):
    out = {k: v for k, v in view.items() if not k.startswith("_")}
    out["rows"] = [{**r, "verdict": {k: r["verdict"][k] for k in ("severity", "headline", "location", "kind")}}
                   for r in view["rows"]]
    out["latest"] = out["rows"][-1]
    out["plots"] = {k: p.to_dict() for k, p in view["_plots"].items()}
    out["kind"] = "racewave-trend-report"
    return out


def write_trend_report(entries, path, *, factors=DEFAULT_FACTORS, levels=None, baseline_count=1, asset=None,
                       json_twin=False) -> Path:
    """Write the trend report of ``entries`` (a list of :class:`TrendEntry` in time order) to ``path``.

    See :func:`build_trend_view` for the parameters; ``json_twin`` also writes ``<path>.json``.
    Returns the path of the HTML file.
    """
    from racewave.diagnostics.io.jsonio import to_json

    path = Path(path)
    view = build_trend_view(entries, factors=factors, levels=levels, baseline_count=baseline_count, asset=asset)
    if json_twin:
        _render.write_text_atomic(path.with_suffix(".json"), to_json(trend_view_to_json(view)) + "\n")
    return _render.write_text_atomic(path, render_trend_html(view))
