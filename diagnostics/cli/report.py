"""``racewave report`` — trend and fleet reports from the results store.

``racewave report RECORD... -o TREND.html --bearing B`` scores the records (files, folders, glob
patterns; :func:`racewave.diagnostics.batch.score_batch`) into ``--store`` or, without one, into a
temporary store, then writes the reports; ``racewave report --store S -o FLEET.html`` reports what a
store holds, without scoring.

Pages: when the records belong to one asset, ``-o`` is that asset's trend page; with several assets
``-o`` is the fleet page (every asset worst first) and each asset's page is written beside it as
``<stem>--<asset>.html``. The newest ``--record-reports N`` records of every measurement point (5 by
default; ``all`` or 0) also get a fault report, ``<asset page stem>--<record>.html``, linked from the
trend page. A record that cannot be scored is a gap in the trend with its reason; the report is still
written (exit code 1 says that some records failed). Existing pages are replaced only with
``--overwrite``.
"""
from __future__ import annotations

import re
from pathlib import Path

from racewave.diagnostics.cli.common import add_json_flag


def register(sub):
    from racewave.diagnostics.cli.score import add_record_options

    p = sub.add_parser(
        "report",
        help="trend report of an asset, or a fleet report, from records or from a results store",
        description="Score records into a results store (or read one with --store) and write trend reports: "
        "each indicator of each measurement point over time against watch / warning / alarm levels (2x, 4x, "
        "8x the baseline unless --level is given), in one unit per axis, failed records as gaps with their "
        "reason, and a fleet page listing every asset worst first.",
    )
    p.add_argument("records", nargs="*", metavar="RECORD", help="record files, folders (FOLDER/ASSET/POINT/...) or "
                   "glob patterns; none: report what --store holds")
    p.add_argument("-o", "--output", required=True, metavar="REPORT.html",
                   help="the trend page (one asset) or the fleet page (several)")
    add_record_options(p, single=False, bearing_required=False)
    levels = p.add_argument_group("alert levels")
    levels.add_argument("--baseline-records", type=int, default=1, metavar="N",
                        help="the first N scored records of each point form its healthy baseline (median); default 1")
    levels.add_argument("--factors", type=float, nargs=3, default=(2.0, 4.0, 8.0), metavar=("WATCH", "WARNING", "ALARM"),
                        help="watch / warning / alarm levels as multiples of the baseline (default 2 4 8)")
    levels.add_argument("--level", action="append", default=[], metavar="NAME=WATCH,WARNING,ALARM",
                        help="absolute levels for one indicator in the display unit (e.g. rms=0.5,1,2), repeatable")
    p.add_argument("--record-reports", default="5", metavar="N|all",
                   help="fault reports for the newest N records of every point (default 5; 0 for none, 'all')")
    p.add_argument("--no-record-reports", action="store_true", help="no per-record fault reports (= --record-reports 0)")
    p.add_argument("--json-twin", action="store_true", help="also write a .json beside every HTML file")
    p.add_argument("--overwrite", action="store_true", help="replace existing report pages")
    add_json_flag(p)
    return p


def _safe_stem(name):
    return re.sub(r"[^A-Za-z0-9._-]+", "_", name).strip("._") or "record"


def record_report_names(trend_path, sources):
    """File names of the per-record reports beside ``trend_path``: ``<trend stem>--<record stem>.html``,
    made unique and safe (no path separators or markup characters)."""
    trend_path = Path(trend_path)
    used, names = {trend_path.name}, []
    for src in sources:
        base = f"{trend_path.stem}--{_safe_stem(Path(str(src)).stem)}"
        name, k = f"{base}.html", 2
        while name in used:
            name, k = f"{base}-{k}.html", k + 1
        used.add(name)
        names.append(name)
    return names


def _n_record_reports(args):
    from racewave.diagnostics.errors import InputError

    if args.no_record_reports:
        return 0
    text = str(args.record_reports).strip().lower()
    if text == "all":
        return None
    try:
        n = int(text)
    except ValueError:
        raise InputError(f"--record-reports takes a number or 'all', got {args.record_reports!r}") from None
    if n < 0:
        raise InputError(f"--record-reports must be >= 0 or 'all', got {n}")
    return n


def _fault_page(row, target, back_href):
    """Score one stored record again with its stored settings and write its fault report."""
    import json
    import warnings

    import numpy as np

    from racewave.diagnostics.batch import BatchSettings
    from racewave.diagnostics.io import read_record
    from racewave.diagnostics.report import write_fault_report
    from racewave.diagnostics.scoring import score_record

    s = BatchSettings(**json.loads(row["settings_json"]))
    kwargs = {k: v for k, v in (("channel", s.channel), ("fs", s.fs), ("units", s.units),
                                ("sensitivity", s.sensitivity), ("full_scale_v", s.full_scale_v)) if v is not None}
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore", RuntimeWarning)
        record = read_record(row["source"], **kwargs)
        est = tuple(s.estimate_speed) if isinstance(s.estimate_speed, list) else s.estimate_speed
        from racewave.diagnostics.batch import default_channel

        result = score_record(record, s.bearing, s.shaft_hz, estimate_speed=est, gear_teeth=s.pinion_teeth,
                              channel=default_channel(record, s.channel),
                              iso_group=s.iso_group, iso_support=s.iso_support, asset=s.mounting,
                              baseline=s.baseline, keep_arrays=True)
        if s.model:
            from dataclasses import replace

            from racewave.diagnostics.classify import apply_model

            result = replace(result, classifier=apply_model(s.model, record, result, result.shaft_hz, s.bearing))
        write_fault_report(result, record, target, back_href=back_href)


def run(args):
    from racewave.diagnostics.report.fleet import (asset_page_names, build_asset_view, build_fleet_view,
                                                   write_asset_report, write_fleet_report)

    out, levels, factors, n_reports = _checked_options(args)
    rows, summary = _report_rows(args)
    by_asset = {}
    for r in rows:
        by_asset.setdefault(r["asset"], []).append(r)
    one = len(by_asset) == 1
    page_of = {next(iter(by_asset)): out.name} if one else asset_page_names(out, sorted(by_asset))
    fleet_href = None if one else out.name
    plan, links = _plan_record_reports(by_asset, out, page_of, n_reports)
    targets = [out.parent / n for n in page_of.values()] + [t for _, t, _ in plan]
    if not args.overwrite:
        from racewave.diagnostics.errors import InputError

        clash = [str(t) for t in targets if t.exists() and t != out]
        if clash:
            raise InputError(f"{clash[0]} exists" + (f" (and {len(clash) - 1} more pages)" if len(clash) > 1 else "")
                             + "; pass --overwrite to replace the report pages")
    written, page_failures = _write_record_reports(plan, links)
    views = []
    for asset in sorted(by_asset):
        view = build_asset_view(by_asset[asset], asset=asset, units=args.units, factors=factors, levels=levels,
                                baseline_count=args.baseline_records, fault_links=links, fleet_href=fleet_href)
        write_asset_report(view, out.parent / page_of[asset], json_twin=args.json_twin)
        views.append(view)
    if not one:
        fleet = build_fleet_view(views, page_of)
        write_fleet_report(fleet, out, store_text=str(args.store or ""), json_twin=args.json_twin)
    n_failed = sum(v["n_failed"] for v in views)
    _print_outcome(args, out, by_asset, page_of, views, written, page_failures, summary)
    return 1 if n_failed else 0


def _checked_options(args):
    """The report path (its folder made if new) and the checked alert options: ``(out, levels, factors,
    n_reports)``; one :class:`InputError` for the first bad option."""
    from racewave.diagnostics.cli.common import check_output_file
    from racewave.diagnostics.errors import InputError
    from racewave.diagnostics.report.trend import _check_factors, parse_levels

    out = Path(args.output)
    if out.suffix.lower() not in (".html", ".htm"):
        raise InputError(f"-o must name an .html file, got {out}")
    if not out.parent.exists() and not out.parent.is_file():
        out.parent.mkdir(parents=True, exist_ok=True)  # a new report folder is made; an existing report is kept
    check_output_file(out, overwrite=args.overwrite)
    levels = parse_levels(args.level)
    factors = _check_factors(args.factors)
    n_reports = _n_record_reports(args)
    from racewave.diagnostics.report.fleet import INDICATORS

    unknown = sorted(set(levels) - set(INDICATORS))
    if unknown:
        raise InputError(f"--level given for unknown indicators {unknown}; indicators are {sorted(INDICATORS)}")
    if args.baseline_records < 1:
        raise InputError(f"--baseline-records must be an integer >= 1, got {args.baseline_records}")
    if args.units is not None:
        from racewave.diagnostics.io.units import normalize_unit

        normalize_unit(args.units)
    if not args.records and not args.store:
        raise InputError("give records to score, or --store to report what a results store holds")
    return out, levels, factors, n_reports


def _report_rows(args):
    """The store rows to report, after scoring the records given (into ``--store`` or a temporary store):
    ``(rows, batch summary or None)``."""
    import tempfile

    from racewave.diagnostics.errors import InputError
    from racewave.diagnostics.store import open_store

    summary = None
    with tempfile.TemporaryDirectory(prefix="racewave-report-") as tmp:
        location = args.store or str(Path(tmp) / "results.sqlite")
        with open_store(location) as store:
            wanted_assets = None
            if args.records:
                if not args.bearing:
                    raise InputError("the following arguments are required: --bearing (to score records)")
                from racewave.diagnostics.batch import score_batch
                from racewave.diagnostics.cli.score import settings_from_args
                from racewave.diagnostics.store.assets import collect_items

                settings = settings_from_args(args)
                if args.model is not None:
                    from racewave.diagnostics.classify import load_model

                    load_model(args.model)
                items, not_records = collect_items(args.records, asset=args.asset, point=args.point,
                                                   manifest=args.manifest)
                summary = score_batch(items, store, settings, workers=args.workers, scheduler=args.scheduler,
                                      progress=args.progress, not_records=not_records,
                                      rescore_failed=args.rescore_failed)
                wanted_assets = sorted({it.asset for it in items})
                wanted_sources = {it.path for it in items}
            elif args.asset:
                wanted_assets = [args.asset]
            rows = store.rows()
            if args.records:  # the trend of the records given (the store may hold others)
                rows = [r for r in rows if r["source"] in wanted_sources or r["asset"] in wanted_assets]
            if wanted_assets is not None:
                rows = [r for r in rows if r["asset"] in wanted_assets]
            if not rows:
                raise InputError(f"the store {location} holds no records" + (f" of asset {args.asset!r}" if args.asset
                                                                              else ""))
            if args.point:
                rows = [r for r in rows if r["point"] == args.point] or rows
    return rows, summary


def _plan_record_reports(by_asset, out, page_of, n_reports):
    """The fault pages to write: the newest ``n_reports`` ok records of each point (all for None) whose file
    is still there, as ``[(row, target path, back link)]``, and ``{source: page name}`` for the links."""
    links, plan = {}, []
    for asset, arows in by_asset.items():
        page = out.parent / page_of[asset]
        per_point = {}
        for r in arows:
            if r["status"] == "ok" and Path(str(r["source"])).is_file():
                per_point.setdefault(r["point"], []).append(r)
        chosen = []
        for prow in per_point.values():
            prow = sorted(prow, key=lambda r: (r["recorded_at"], r["source"]))
            chosen.extend(prow if n_reports is None else prow[max(0, len(prow) - n_reports):] if n_reports else [])
        names = record_report_names(page, [r["source"] for r in chosen])
        for r, name in zip(chosen, names):
            plan.append((r, out.parent / name, page.name))
            links[r["source"]] = name
    return plan, links


def _write_record_reports(plan, links):
    """Write the planned fault pages; a page that fails is left out (its link dropped from ``links``) with its
    reason. Returns ``(written paths, [(source, reason)])``."""
    from racewave.diagnostics.errors import InputError

    written, page_failures = [], []
    for r, target, back in plan:
        try:
            _fault_page(r, target, back)
            written.append(str(target))
        except (InputError, ValueError, OSError) as exc:
            links.pop(r["source"], None)
            page_failures.append((r["source"], " ".join(str(exc).split())))
    return written, page_failures


def _print_outcome(args, out, by_asset, page_of, views, written, page_failures, summary):
    """What was written, as JSON (``--json``) or as lines."""
    from racewave.diagnostics.cli.common import print_json

    one = len(by_asset) == 1
    if args.json:
        print_json({"report": str(out), "kind": "asset" if one else "fleet",
                    "asset_pages": [str(out.parent / page_of[a]) for a in sorted(by_asset)],
                    "record_reports": written, "n_records": sum(v["n_records"] for v in views),
                    "n_failed": sum(v["n_failed"] for v in views),
                    "assets": [{"asset": v["asset"], "severity": v["severity"], "direction": v["direction"]}
                               for v in views],
                    "batch": summary.to_dict() if summary is not None else None,
                    "record_report_failures": [{"record": s, "reason": m} for s, m in page_failures]})
        return
    if summary is not None:
        from racewave.diagnostics.cli.score import print_batch_summary

        print_batch_summary(summary, args.store or "(temporary)")
    kind = "trend report" if one else f"fleet report ({len(by_asset)} assets, pages beside it)"
    print(f"{kind}: {out}")
    if written:
        print(f"record reports: {len(written)} beside it")
    for s, m in page_failures:
        print(f"  no record report for {s}: {m}")
