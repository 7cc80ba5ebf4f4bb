"""Trend and fleet reports from the results store (:mod:`racewave.diagnostics.store`).

* **Asset page** (:func:`build_asset_view`): every measurement point of one asset, its indicators over
  time against alert levels, in one display unit per axis. Dimensional indicators (RMS, peak, PPV) are
  plotted from their SI value (``rms_si`` [m/s²]) converted to the display unit — the user's
  ``--units`` or, by default, the unit most of the asset's records are in — and tabulated in both; a
  record in another quantity (velocity among accelerations) or in raw counts without a sensitivity has
  no value on that axis and shows as a gap, with the reason. Records that failed are gaps too, with
  their reason. Dimensionless indicators (crest factor, kurtosis) need no unit.
* **Fleet page** (:func:`build_fleet_view`): every asset, worst first, with its latest verdict,
  severity, trend direction and a link to its asset page.

Alert levels (ISO 20816-1 practice: levels relative to the machine's own healthy baseline): level
``i`` of an indicator is ``factor_i × baseline`` (factors 2, 4, 8 by default), the baseline being the
median of the point's first ``baseline_count`` scored records; ``--level`` gives absolute levels (in
the display unit). The three levels are named **watch**, **warning** and **alarm**; every badge
carries its name and a symbol (✓, ▲, ◆, ■), and every level line its own dash pattern and label, so
they stay apart in black-and-white print and for colour-blind readers (Okabe–Ito colours).

Severity of a record: the worse of the diagnosis (ok / watch for uncertain / warning for waviness /
alarm for a localised defect, raised by ISO zone C/D; :func:`racewave.diagnostics.report.fault.assess`)
and the highest level its indicators exceed. Trend direction of a point: the change of its RMS (SI)
over its last five scored records, from a least-squares line through log RMS: "rising" above +20 %,
"falling" below −20 %, else "steady" (fewer than three records: "—").
"""
from __future__ import annotations

import datetime as _dt
import json
import math
import re
from pathlib import Path

import numpy as np

from racewave.diagnostics.errors import InputError

from . import _render
from .plots import Level, LinePlot, Series, render_svg

SEVERITY_ORDER = ("ok", "watch", "warning", "alarm")
SEVERITY_LABEL = {"ok": "OK", "watch": "Watch", "warning": "Warning", "alarm": "Alarm", "failed": "No value",
                  "unknown": "Unknown"}
SEVERITY_SYMBOL = {"ok": "✓", "watch": "▲", "warning": "◆", "alarm": "■", "failed": "×", "unknown": "?"}
LEVEL_NAMES = ("watch", "warning", "alarm")
#: Okabe–Ito colours and distinct dash patterns per level (distinguishable without colour)
LEVEL_STYLE = {"watch": ("#E69F00", ":"), "warning": ("#D55E00", "--"), "alarm": ("#7A0019", "-.")}
POINT_COLOURS = ("#0072B2", "#009E73", "#CC79A7", "#56B4E9", "#000000", "#E69F00")
DIRECTION_RATIO = 1.2
DIRECTION_WINDOW = 5

#: indicator key -> (display name, kind): "signal" (converted from SI), "-" dimensionless, or a unit
INDICATORS = {
    "rms": ("RMS", "signal"),
    "peak": ("Peak", "signal"),
    "ppv": ("Peak-to-peak", "signal"),
    "crest_factor": ("Crest factor", "-"),
    "kurtosis": ("Kurtosis", "-"),
    "velocity_rms_mm_s": ("Velocity RMS (ISO 20816 band)", "mm/s"),
}


def _parse_time(text):
    if not text:
        return None
    try:
        t = _dt.datetime.fromisoformat(str(text).replace("Z", "+00:00"))
    except ValueError:
        return None
    return t.astimezone(_dt.timezone.utc).replace(tzinfo=None) if t.tzinfo else t


def _natural(text):
    return [int(p) if p.isdigit() else p.lower() for p in re.split(r"(\d+)", str(text))]


def _pretty_unit(u):
    return str(u or "").replace("^2", "²")


def _worse(a, b):
    return a if SEVERITY_ORDER.index(a) >= SEVERITY_ORDER.index(b) else b


def _summary(row):
    try:
        v = json.loads(row.get("summary_json") or "{}")
    except ValueError:
        v = {}
    return v if isinstance(v, dict) else {}


def display_unit(rows, units=None):
    """(quantity, display unit, SI unit) of an asset's dimensional indicators."""
    from racewave.diagnostics.io.units import normalize_unit, quantity_of

    ok = [r for r in rows if r.get("status") == "ok" and r.get("si_units")]
    counts = {}
    for r in ok:
        counts[quantity_of(r["units"])] = counts.get(quantity_of(r["units"]), 0) + 1
    quantity = max(counts, key=lambda q: (counts[q], q == "acceleration")) if counts else "acceleration"
    si = {"acceleration": "m/s^2", "velocity": "m/s", "displacement": "m"}.get(quantity, "m/s^2")
    if units is not None:
        u = normalize_unit(units)
        if quantity_of(u) == quantity:
            return quantity, u, si
    used = {}
    for r in ok:
        if quantity_of(r["units"]) == quantity:
            used[r["units"]] = used.get(r["units"], 0) + 1
    return quantity, (max(used, key=used.get) if used else si), si


def _direction(values):
    v = [x for x in values if x is not None and x > 0 and math.isfinite(x)][-DIRECTION_WINDOW:]
    if len(v) < 3:
        return "—", None
    k = np.arange(len(v), dtype=float)
    slope = np.polyfit(k, np.log(v), 1)[0]
    change = float(np.exp(slope * (len(v) - 1)))
    if change >= DIRECTION_RATIO:
        return "rising", change
    if change <= 1.0 / DIRECTION_RATIO:
        return "falling", change
    return "steady", change


def _point_view(point, rows, *, quantity, unit, si, factors, levels, baseline_count, fault_links, colour):
    """The trend of one measurement point: its records in order, the indicator values drawn in the display
    ``unit`` (gaps with the reason where a record cannot be drawn), the alert levels, each record's row
    and the trend direction."""
    rows, xs, timed = _in_order(rows)
    table, values = _value_table(rows, xs, quantity=quantity, unit=unit)
    indicators, plots = _indicator_plots(point, table, values, xs, timed, unit=unit, si=si, factors=factors,
                                         levels=levels, baseline_count=baseline_count, colour=colour)
    out_rows = _record_rows(table, indicators, timed, fault_links)
    ok_rows = [r for r in out_rows if r["status"] == "ok"]
    latest = ok_rows[-1] if ok_rows else None
    direction, change = _direction([r["rms_si"] if r["rms_si"] is not None else r["values"].get("rms") for r in ok_rows])
    origins = sorted({r.get("time_source") for r in rows if r.get("time_source") and r.get("status") == "ok"})
    ordered_by = ("time from " + " and ".join(origins)) if timed else "file name (no time in every record)"
    return {"point": point, "rows": out_rows, "ordered_by": ordered_by, "indicators": indicators, "_plots": plots, "latest": latest,
            "direction": direction, "change": change, "timed": timed, "n_records": len(out_rows),
            "n_failed": sum(r["status"] != "ok" for r in out_rows),
            "n_gaps": sum(1 for r in out_rows if r["gap"]),
            "severity": latest["severity"] if latest else "failed"}


def _in_order(rows):
    """(rows, x of each, timed): in time order when every scored record has a time (a failed record
    without one is listed last, not drawn); otherwise in the natural order of the file names, x = 1, 2, ..."""
    timed = all(_parse_time(r.get("recorded_at")) is not None for r in rows if r.get("status") == "ok") and \
        any(_parse_time(r.get("recorded_at")) is not None for r in rows)
    late = _dt.datetime.max
    rows = sorted(rows, key=lambda r: ((_parse_time(r.get("recorded_at")) or late) if timed else 0,
                                       _natural(Path(str(r.get("source"))).name)))
    xs = [(_parse_time(r["recorded_at"]) if timed else i + 1) for i, r in enumerate(rows)]
    return rows, xs, timed


def _value_table(rows, xs, *, quantity, unit):
    """(one entry per record: row, x, values, gap reason; the values of each indicator in record order):
    dimensional indicators from their SI value in the display ``unit``, ``None`` (a gap, with the reason)
    for a failed record or one of another quantity or without a physical unit."""
    from racewave.diagnostics.io.units import UNITS, quantity_of

    k_display = UNITS[unit][1]  # SI per display unit
    table, values = [], {k: [] for k in INDICATORS}
    for r, x in zip(rows, xs):
        vals, why = {}, None
        if r.get("status") != "ok":
            why = r.get("failure_reason") or "failed"
        for key, (_, kind) in INDICATORS.items():
            v = None
            if why is None:
                if kind == "signal":
                    si_v = r.get(f"{key}_si")
                    if r.get("si_units") and quantity_of(r["units"]) == quantity and si_v is not None:
                        v = si_v / k_display
                    elif key == "rms":
                        why = (f"in {r['units']} (no physical unit: give --sensitivity)" if not r.get("si_units")
                               else f"a {quantity_of(r['units'])} record ({r['units']}) among {quantity} records: not "
                               f"on this axis")
                else:
                    v = r.get(key)
            values[key].append(v)
            vals[key] = v
        table.append({"row": r, "x": x, "values": vals, "gap": why})
    return table, values


def _indicator_plots(point, table, values, xs, timed, *, unit, si, factors, levels, baseline_count, colour):
    """(indicator summaries: name, units, baseline, alert levels and where they come from; a trend plot per
    indicator with its baseline, levels and gaps)."""
    indicators, plots = [], {}
    for key, (name, kind) in INDICATORS.items():
        ys = values[key]
        if not any(v is not None for v in ys):
            continue
        u = unit if kind == "signal" else ("" if kind == "-" else kind)
        good = [v for v in ys if v is not None and math.isfinite(v)]
        baseline = float(np.median(good[:baseline_count])) if good else None
        if key in levels:
            lv, origin = tuple(levels[key]), "given"
        elif baseline and baseline > 0:
            lv, origin = tuple(f * baseline for f in factors), "baseline"
        else:
            lv, origin = None, ""
        indicators.append({"key": key, "name": name, "unit": _pretty_unit(u), "si_unit": _pretty_unit(si)
                           if kind == "signal" else "", "baseline": baseline, "levels": lv, "origin": origin})
        lines = []
        if baseline is not None:
            lines.append(Level(baseline, "baseline", "#1b7f3b", (0, (1, 1))))
        for i, name_ in enumerate(LEVEL_NAMES):
            if lv is not None:
                c, ls = LEVEL_STYLE[name_]
                text = f"{name_} ({factors[i]:g}×)" if origin == "baseline" else name_
                lines.append(Level(lv[i], text, c, ls))
        gap_x = [t["x"] for t, v in zip(table, ys) if v is None and t["x"] is not None]
        drawn = [(x, v) for x, v in zip(xs, ys) if x is not None]
        plots[key] = LinePlot([Series(tuple(x for x, _ in drawn), tuple(math.nan if v is None else v for _, v in drawn),
                                      point, colour)],
                              xlabel="time" if timed else "record", ylabel=f"{name} [{u or '-'}]",
                              title=f"{name} — {point}", levels=lines, x_is_time=timed, gaps_x=gap_x,
                              x_ticklabels=None if timed else [str(i + 1) for i in range(len(drawn))])
    return indicators, plots


def _record_rows(table, indicators, timed, fault_links) -> list:
    """One row per record for the page: its severity (the worse of the verdict's and the trend's: the
    highest alert level any indicator reached), the levels exceeded, the headline and the link to its
    fault report."""
    lv_of = {i["key"]: i["levels"] for i in indicators}
    name_of = {i["key"]: i["name"] for i in indicators}
    out_rows = []
    for t in table:
        r = t["row"]
        exceeded, worst = [], 0
        for key, v in t["values"].items():
            lv = lv_of.get(key)
            if v is None or lv is None:
                continue
            k = sum(v >= x for x in lv)
            if k:
                exceeded.append((k, name_of[key]))
            worst = max(worst, k)
        trend_sev = ["ok", *LEVEL_NAMES][worst]
        verdict_sev = r.get("severity") or "ok"
        sev = _worse(verdict_sev, trend_sev) if r.get("status") == "ok" else "failed"
        by = {}
        for k, n in exceeded:
            by.setdefault(k, []).append(n)
        summ = _summary(r)
        name = Path(str(r.get("source"))).name
        out_rows.append({
            "label": name, "source": r.get("source"),
            "time": t["x"].isoformat(sep=" ") if (timed and t["x"] is not None) else "—",
            "status": r.get("status"), "gap": t["gap"], "severity": sev, "verdict_severity": verdict_sev,
            "trend_severity": trend_sev, "headline": summ.get("headline") or (r.get("location") or ""),
            "reason": r.get("reason") or "", "location": r.get("location"), "kind": r.get("kind"),
            "zone": r.get("iso_zone"), "units": r.get("units"),
            "exceeded": [f"{LEVEL_NAMES[k - 1]}: {', '.join(by[k])}" for k in sorted(by, reverse=True)],
            "values": t["values"], "rms_si": r.get("rms_si"), "href": (fault_links or {}).get(r.get("source")),
            "classifier": summ.get("classifier"),
        })
    return out_rows


def build_asset_view(rows, *, asset, units=None, factors=(2.0, 4.0, 8.0), levels=None, baseline_count=1,
                     fault_links=None, fleet_href=None) -> dict:
    """Everything the asset page shows (plots under ``_plots`` of each point).

    Parameters
    ----------
    rows : list of dict
        Store rows of one asset (:meth:`ResultStore.rows`), every point.
    asset : str
    units : str, optional
        Display unit of the dimensional indicators (default: the unit most records are in).
    factors : three increasing floats
        Alert levels as multiples of each point's baseline [-].
    levels : dict name -> (watch, warning, alarm), optional
        Absolute levels, in the display unit.
    baseline_count : int
        Scored records at the start of each point whose median is its baseline (>= 1).
    fault_links : dict source -> href, optional
        Links to the records' fault pages.
    fleet_href : str, optional
        Link back to the fleet page.
    """
    rows = list(rows)
    if not rows:
        raise InputError(f"asset {asset!r} has no records in the store")
    levels = dict(levels or {})
    unknown = sorted(set(levels) - set(INDICATORS))
    if unknown:
        raise InputError(f"--level given for unknown indicators {unknown}; indicators are {sorted(INDICATORS)}")
    if isinstance(baseline_count, bool) or not isinstance(baseline_count, int) or baseline_count < 1:
        raise InputError(f"--baseline must be an integer >= 1, got {baseline_count!r}")
    quantity, unit, si = display_unit(rows, units)
    by_point = {}
    for r in rows:
        by_point.setdefault(r["point"], []).append(r)
    points = [_point_view(p, by_point[p], quantity=quantity, unit=unit, si=si, factors=tuple(factors), levels=levels,
                          baseline_count=baseline_count, fault_links=fault_links,
                          colour=POINT_COLOURS[i % len(POINT_COLOURS)])
              for i, p in enumerate(sorted(by_point, key=_natural))]
    scored = [p for p in points if p["latest"] is not None]
    worst = max(scored, key=lambda p: (SEVERITY_ORDER.index(p["severity"]), p["direction"] == "rising")) \
        if scored else points[0]
    note = None
    if units is not None and _pretty_unit(unit) != _pretty_unit(units):
        note = (f"--units {units} is not a unit of {quantity}; the {quantity} indicators are shown in "
                f"{_pretty_unit(unit)}")
    return {"asset": str(asset), "points": points, "quantity": quantity, "unit": _pretty_unit(unit),
            "si_unit": _pretty_unit(si), "unit_note": note, "factors": tuple(factors), "baseline_count": baseline_count,
            "n_records": len(rows), "n_failed": sum(r.get("status") != "ok" for r in rows),
            "severity": worst["severity"] if scored else "failed", "worst_point": worst["point"],
            "direction": worst["direction"], "latest": worst["latest"], "fleet_href": fleet_href}


def build_fleet_view(asset_views, hrefs) -> dict:
    """The fleet page: every asset, worst first (severity, then a rising trend, then name)."""
    rank = {s: i for i, s in enumerate(("failed",) + SEVERITY_ORDER)}
    items = []
    for v in asset_views:
        latest = v["latest"] or {}
        items.append({"asset": v["asset"], "href": hrefs.get(v["asset"]), "severity": v["severity"],
                      "point": v["worst_point"], "direction": v["direction"], "time": latest.get("time", "—"),
                      "headline": latest.get("headline", "no record could be scored"),
                      "exceeded": latest.get("exceeded", []), "n_records": v["n_records"], "n_failed": v["n_failed"],
                      "zone": latest.get("zone")})
    items.sort(key=lambda a: (-rank[a["severity"]], a["direction"] != "rising", _natural(a["asset"])))
    counts = {s: sum(1 for a in items if a["severity"] == s) for s in ("alarm", "warning", "watch", "ok", "failed")}
    return {"assets": items, "n_assets": len(items), "counts": counts,
            "n_records": sum(a["n_records"] for a in items), "n_failed": sum(a["n_failed"] for a in items)}


def _figures(view, *, width_in=5.6, height_in=2.5):
    figs = []
    for p_i, p in enumerate(view["points"]):
        row = []
        for key, plot in p["_plots"].items():
            fkey = f"p{p_i}-{key.replace('_', '-')}"
            row.append({"key": fkey, "title": plot.title,
                        "svg": _render.Markup(render_svg(plot, fkey, width_in=width_in, height_in=height_in))})
        figs.append(row)
    return figs


def _context():
    return {"severity_labels": SEVERITY_LABEL, "severity_symbols": SEVERITY_SYMBOL, "level_styles": LEVEL_STYLE}


def render_asset_html(view) -> str:
    return _render.render("asset.html", view=view, figures=_figures(view), **_context())


def render_fleet_html(view, *, store_text="") -> str:
    return _render.render("fleet.html", view=view, store_text=store_text, **_context())


def view_to_json(view) -> dict:
    def clean(o):
        if isinstance(o, dict):
            return {k: clean(v) for k, v in o.items() if not str(k).startswith("_")}
        if isinstance(o, (list, tuple)):
            return [clean(v) for v in o]
        if isinstance(o, _dt.datetime):
            return o.isoformat()
        return o

    out = clean(view)
    if "points" in view:
        for p_out, p in zip(out["points"], view["points"]):
            p_out["plots"] = {k: pl.to_dict() for k, pl in p["_plots"].items()}
    return out


def asset_page_names(fleet_path, assets) -> dict:
    """File names of the asset pages beside the fleet page: ``<fleet stem>--<asset>.html`` (safe, unique)."""
    fleet_path = Path(fleet_path)
    used, names = {fleet_path.name}, {}
    for a in assets:
        base = f"{fleet_path.stem}--{re.sub(r'[^A-Za-z0-9._-]+', '_', str(a)).strip('._') or 'asset'}"
        name, k = f"{base}.html", 2
        while name in used:
            name, k = f"{base}-{k}.html", k + 1
        used.add(name)
        names[a] = name
    return names


def write_asset_report(view, path, *, json_twin=False) -> Path:
    from racewave.diagnostics.io.jsonio import to_json

    path = Path(path)
    if json_twin:
        _render.write_text_atomic(path.with_suffix(".json"), to_json({"kind": "racewave-asset-report",
                                                                       **view_to_json(view)}) + "\n")
    return _render.write_text_atomic(path, render_asset_html(view))


def write_fleet_report(view, path, *, store_text="", json_twin=False) -> Path:
    from racewave.diagnostics.io.jsonio import to_json

    path = Path(path)
    if json_twin:
        _render.write_text_atomic(path.with_suffix(".json"), to_json({"kind": "racewave-fleet-report",
                                                                       **view_to_json(view)}) + "\n")
    return _render.write_text_atomic(path, render_fleet_html(view, store_text=store_text))
