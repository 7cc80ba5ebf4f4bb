"""``racewave score`` — diagnose one accelerometer record, or score many into a results store.

One file: prints a one-line verdict and a short table (indicators, the evidence lines); ``--json``
prints the full result of :func:`racewave.diagnostics.scoring.score_record`; ``--report`` writes an
HTML report with :func:`racewave.diagnostics.report.write_fault_report`.

Many files, folders or glob patterns (or ``--store``): a batch (:func:`racewave.diagnostics.batch.score_batch`)
into the results store (:mod:`racewave.diagnostics.store`), on ``--workers N`` local processes or a
Dask cluster (``--scheduler tcp://...``), with a progress bar. Records already in the store with the
same code and settings are skipped; a record that fails is listed with its reason and the batch goes
on. Exit code 0 when every record is scored, 1 when some failed (they are in the store as failed
rows, with the reason), 2 for bad input to the command itself.
"""
from __future__ import annotations

import argparse

from .common import add_json_flag, print_json


def _search_range(text):
    """``"LO:HI"`` or ``"LO,HI"`` [Hz] -> (lo, hi); ``"auto"`` -> True."""
    from racewave.diagnostics.errors import InputError

    if text in (None, "auto"):
        return True
    parts = text.replace(",", ":").split(":")
    try:
        lo, hi = (float(p) for p in parts)
    except ValueError:
        raise InputError(f"--estimate-speed takes LO:HI in Hz (e.g. 28:31), got {text!r}") from None
    if not (0.0 < lo < hi < float("inf")):
        raise InputError(f"--estimate-speed LO:HI needs 0 < LO < HI < inf [Hz], got {text!r}")
    return (lo, hi)


def add_record_options(p, *, single=True, bearing_required=True):
    """Options shared by ``score`` and ``report`` (same names, same meaning)."""
    p.add_argument("--bearing", required=bearing_required, help="catalogue name (skf-6205, mfpt-nice, hx-traction-motor-de, ...) "
                   "or a TOML geometry file")
    speed = p.add_argument_group(
        "shaft speed", "give at most one; without any, the speed stored in the record is used (CWRU X###RPM, "
        "MFPT rate, a '# Speed: 1797 rpm' header, fixture rpm), and a record without one is refused. The speed "
        "is then refined from the shaft-harmonic comb (JSON speed.source 'refined'; given and stored values are "
        "both reported), and a given speed never silently overrides a stored one the spectrum supports"
    ).add_mutually_exclusive_group()
    speed.add_argument("--rpm", type=float, help="shaft speed [rpm]")
    speed.add_argument("--shaft-hz", type=float, help="shaft speed [Hz]")
    p.add_argument("--estimate-speed", nargs="?", const="auto", metavar="LO:HI",
                   help="estimate the shaft speed from the 1x shaft line, searching LO..HI Hz "
                   "(default: +-5 %% around the given or stored speed)")
    p.add_argument("--channel", help="analyse only this channel: name, token (e.g. DE) or index (default for one "
                   "record: a simulated record's load-line channel, else every accelerometer channel, the verdict "
                   "combined over them)")
    p.add_argument("--fs", type=float, help="sampling rate [Hz] for files that do not store it")
    p.add_argument("--units", help="unit of records that do not state one (g, m/s^2, mm/s, ...); records in "
                   "other stated units are converted to it")
    p.add_argument("--sensitivity", help="transducer sensitivity for raw records, e.g. '100 mV/g' or "
                   "'3276.8 counts/g' (WAV files hold counts)")
    p.add_argument("--full-scale-v", type=float, metavar="V",
                   help="WAV: volts at digital full scale, so that a sensitivity in mV/g applies")
    p.add_argument("--pinion-teeth", type=int, help="teeth of a pinion on the shaft: adds the gear mesh lines "
                   "(GMF = z*f_s, with +-f_s sidebands) to the table and to the competitors of bearing lines")
    p.add_argument("--iso-group", type=int, choices=(1, 2), default=2,
                   help="ISO 20816-3 machine group for the velocity zone: 1 large (> 300 kW), 2 medium (default)")
    p.add_argument("--iso-support", choices=("rigid", "flexible"), default="rigid",
                   help="ISO 20816-3 support class (default rigid)")
    p.add_argument("--mounting", choices=("fixed", "rail-vehicle"),
                   help="where the machine sits: ISO 20816-3 zones apply only to machines on fixed foundations "
                   "(default: rail-vehicle when the record says so, else fixed)")
    p.add_argument("--baseline", type=float, metavar="MM_S",
                   help="the asset's own healthy velocity r.m.s. [mm/s] (r.m.s. in the record's unit when no "
                   "velocity is computed): 4x raises the severity to warning, 8x to alarm")
    p.add_argument("--model", metavar="MODEL.skops", help="also apply a classifier from 'racewave train' (class "
                   "probabilities); falls back to the rule-based diagnosis, saying why, whenever the model does not "
                   "apply (model family, channel, sensor band, bearing, speed)")
    batch = p.add_argument_group("many records", "folders give assets and measurement points by their layout "
                                 "(FOLDER/ASSET/POINT/files) or a manifest")
    batch.add_argument("--store", metavar="FILE.sqlite|URL", help="results store: a SQLite file (created on first "
                       "use) or a SQLAlchemy URL such as postgresql+psycopg://host/fleet (extra: racewave[postgresql])" +
                       ("; default for many records: racewave-results.sqlite here" if single else
                        "; default: a temporary store"))
    batch.add_argument("--manifest", metavar="FILE.csv|.toml", help="asset, point and per-record settings by file "
                       "or glob (columns path, asset, point, bearing, rpm, shaft_hz, units, sensitivity, channel, fs, "
                       "pinion_teeth)")
    batch.add_argument("--asset", help="asset name for every record (default: from the folders or the manifest)")
    batch.add_argument("--point", help="measurement point for every record (default: from the folders or the manifest)")
    batch.add_argument("--workers", type=int, default=0, metavar="N",
                       help="score on N local processes (default 0: in this process)")
    batch.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="score on an existing Dask cluster")
    batch.add_argument("--rescore-failed", action="store_true",
                       help="score again records whose earlier attempt with the same settings failed")
    batch.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                       help="progress bar on stderr (default: when stderr is a terminal)")


def register(sub):
    p = sub.add_parser(
        "score",
        help="diagnose one accelerometer record, or score many into a results store",
        description="Score a recording: indicators, ISO 20816-3 velocity zone, prewhitened squared envelope "
        "spectrum with the fast kurtogram, harmonic ladders of the bearing's characteristic frequencies, and "
        "a rule-based verdict (none / inner_race / outer_race / rolling_element / uncertain). Several files, "
        "folders or glob patterns (or --store) score a batch into a results store; exit code 1 then means "
        "that some records failed (listed, and stored with their reason).",
    )
    p.add_argument("records", nargs="+", metavar="RECORD", help="recording files (.npz, .mat, .csv, .wav, .h5, "
                   ".tdms, .uff), folders of them, or glob patterns")
    add_record_options(p)
    speed2 = p.add_argument_group("speed refinement, varying speed and envelope routes (one record)")
    speed2.add_argument("--speed-search", type=float, default=8.0, metavar="PERCENT",
                        help="search the shaft-harmonic comb within +-PERCENT of the given or stored speed and use "
                        "the speed the spectrum supports (default 8; 0 uses the speed as it is)")
    speed2.add_argument("--tacho", metavar="CHANNEL", help="tacho channel of the record (rising edges): order tracking "
                        "when the speed varies")
    speed2.add_argument("--pulses-per-rev", type=int, default=1, help="tacho marks per revolution (default 1)")
    speed2.add_argument("--speed-profile", metavar="FILE", help="text file of time [s] and shaft speed [rpm] (a header "
                        "naming hz for Hz): order tracking when the speed varies; without --tacho or this, a varying "
                        "speed is estimated from the phase of a shaft harmonic")
    speed2.add_argument("--routes", help="comma-separated envelope routes (default cpw_ses,drs_kurtogram_ses,"
                        "band_search; ses, the raw-signal SES, is reported but never fused)")
    p.add_argument("--report", metavar="OUT.html", help="also write an HTML report (one record)")
    p.add_argument("--overwrite", action="store_true", help="replace an existing --report file")
    add_json_flag(p)
    return p


def settings_from_args(args):
    """:class:`~racewave.diagnostics.batch.BatchSettings` of a ``score``/``report`` command line."""
    from racewave.diagnostics.batch import BatchSettings
    from racewave.diagnostics.cli.common import shaft_hz_from
    from racewave.diagnostics.errors import check_range

    if args.pinion_teeth is not None and args.pinion_teeth < 1:
        from racewave.diagnostics.errors import InputError

        raise InputError(f"--pinion-teeth must be a positive integer, got {args.pinion_teeth}")
    if args.fs is not None:
        check_range("--fs", args.fs, 0.0, None, low_open=True, unit="Hz")
    if args.baseline is not None:
        check_range("--baseline", args.baseline, 0.0, None, low_open=True, unit="mm/s")
    if args.full_scale_v is not None:
        check_range("--full-scale-v", args.full_scale_v, 0.0, None, low_open=True, unit="V")
    if args.units is not None:
        from racewave.diagnostics.io.units import normalize_unit

        normalize_unit(args.units)  # refuse a unit nobody can read before any work
    if args.sensitivity is not None:
        from racewave.diagnostics.io.units import parse_sensitivity

        try:
            parse_sensitivity(float(args.sensitivity), args.units) if _is_number(args.sensitivity) \
                else parse_sensitivity(args.sensitivity, args.units)
        except ValueError as exc:
            raise type(exc)(str(exc).replace("units=", "--units ").replace("sensitivity", "--sensitivity", 1)) from None
    estimate = _search_range(args.estimate_speed) if args.estimate_speed is not None else None
    sens = args.sensitivity
    if sens is not None and _is_number(sens):
        sens = float(sens)
    return BatchSettings(bearing=args.bearing, shaft_hz=shaft_hz_from(args.rpm, args.shaft_hz),
                         estimate_speed=estimate, channel=args.channel, fs=args.fs, units=args.units,
                         sensitivity=sens, full_scale_v=args.full_scale_v, pinion_teeth=args.pinion_teeth,
                         iso_group=args.iso_group, iso_support=args.iso_support, mounting=args.mounting,
                         baseline=args.baseline, model=str(args.model) if args.model else None)


def _is_number(text) -> bool:
    try:
        float(text)
        return True
    except (TypeError, ValueError):
        return False


def _fmt(v, spec=".3g"):
    try:
        return format(float(v), spec)
    except (TypeError, ValueError):
        return str(v)


def _is_batch(args) -> bool:
    import glob
    from pathlib import Path

    if len(args.records) != 1 or args.store or args.manifest or args.workers or args.scheduler:
        return True
    one = args.records[0]
    return Path(one).is_dir() or (glob.has_magic(one) and not Path(one).exists())


def run(args) -> int:
    settings = settings_from_args(args)
    if args.model is not None:  # refuse a missing or untrusted model file before the analysis
        from racewave.diagnostics.errors import require

        require("sklearn", "scoring with a classifier (--model)")
        require("skops", "loading a classifier (--model)")
        from racewave.diagnostics.classify import load_model

        load_model(args.model)
    if _is_batch(args):
        return run_batch(args, settings)
    return run_single(args, settings)


def open_batch_store(args, *, default="racewave-results.sqlite"):
    from racewave.diagnostics.store import open_store

    location = args.store or default
    return open_store(location), location


def print_batch_summary(summary, location, *, stream=None):
    import sys

    out = stream or sys.stdout
    parts = [f"{summary.n_records} records: {summary.n_scored} scored", f"{summary.n_already} already in the store"]
    if summary.n_failed:
        parts.append(f"{summary.n_failed} failed")
    if summary.n_failed_before:
        parts.append(f"{summary.n_failed_before} failed before (--rescore-failed tries them again)")
    if summary.n_duplicates:
        parts.append(f"{summary.n_duplicates} written meanwhile by another scorer")
    rate = f", {summary.records_per_s:.2f} records/s" if summary.n_scored + summary.n_failed else ""
    print("; ".join(parts) + f" ({summary.wall_s:.1f} s{rate}); store: {location}", file=out)
    for path, reason in summary.not_records:
        print(f"  skipped {path}: {reason}", file=out)
    for path, reason in summary.failures + summary.failed_before:
        print(f"  failed {path}: {reason}", file=out)


def run_batch(args, settings) -> int:
    from racewave.diagnostics.batch import score_batch
    from racewave.diagnostics.errors import InputError
    from racewave.diagnostics.store.assets import collect_items

    if args.report is not None:
        raise InputError("--report writes the fault report of one record; for many records use "
                         "'racewave report' (trend and fleet pages from the store)")
    if args.scheduler and args.workers:
        raise InputError("give either --workers or --scheduler, not both")
    opts = _analysis_options(args)
    if opts["tacho"] or opts["speed_profile"] or opts["routes"] or opts["speed_search"] != 0.08:
        raise InputError("--tacho, --speed-profile, --routes and --speed-search apply to one record; batch scoring "
                         "uses the defaults")
    items, not_records = collect_items(args.records, asset=args.asset, point=args.point, manifest=args.manifest)
    store, location = open_batch_store(args)
    with store:
        summary = score_batch(items, store, settings, workers=args.workers, scheduler=args.scheduler,
                              progress=args.progress, not_records=not_records, rescore_failed=args.rescore_failed)
    if args.json:
        print_json(summary.to_dict())
    else:
        print_batch_summary(summary, location)
    return 1 if (summary.n_failed or summary.n_failed_before) else 0


def _analysis_options(args):
    """The single-record analysis options (``--speed-search``, ``--tacho``, ``--speed-profile``, ``--routes``)."""
    from racewave.diagnostics.errors import InputError

    search = getattr(args, "speed_search", 8.0)
    if not 0.0 <= search <= 50.0:
        raise InputError(f"--speed-search must be in [0, 50] %, got {search!r}")
    ppr = getattr(args, "pulses_per_rev", 1)
    if ppr < 1:
        raise InputError(f"--pulses-per-rev must be a positive integer, got {ppr}")
    routes = getattr(args, "routes", None)
    routes = None if routes is None else tuple(r.strip() for r in routes.split(",") if r.strip())
    return {"speed_search": search / 100.0, "tacho": getattr(args, "tacho", None), "pulses_per_rev": ppr,
            "speed_profile": getattr(args, "speed_profile", None), "routes": routes}


def run_single(args, settings) -> int:
    import warnings
    from dataclasses import replace

    import numpy as np

    from racewave.diagnostics.io import read_record
    from racewave.diagnostics.scoring import score_record

    if args.report is not None:  # refuse an unusable report path before the analysis
        from racewave.diagnostics.cli.common import check_output_file

        check_output_file(args.report, suffixes=(".html", ".htm"), option="--report", overwrite=args.overwrite)
    kwargs = {k: v for k, v in (("channel", settings.channel), ("fs", settings.fs), ("units", settings.units),
                                ("sensitivity", settings.sensitivity), ("full_scale_v", settings.full_scale_v))
              if v is not None}
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore", RuntimeWarning)  # the data checks refuse what would raise them
        record = read_record(args.records[0], **kwargs)
        from racewave.diagnostics.batch import check_speed_known, default_channel

        check_speed_known(record, settings)
        result = score_record(record, settings.bearing, settings.shaft_hz, estimate_speed=settings.estimate_speed,
                              channel=default_channel(record, settings.channel),
                              gear_teeth=settings.pinion_teeth, iso_group=settings.iso_group,
                              iso_support=settings.iso_support, asset=settings.mounting, baseline=settings.baseline,
                              keep_arrays=args.report is not None, **_analysis_options(args))
        if args.model is not None:  # trained classifier; falls back to the rules, saying why, where it does not apply
            from racewave.diagnostics.classify import apply_model

            result = replace(result, classifier=apply_model(args.model, record, result, result.shaft_hz,
                                                            settings.bearing))
        if args.report is not None:
            from racewave.diagnostics.report import write_fault_report

            write_fault_report(result, record, args.report)
    if args.json:
        print_json(result.to_dict())
        return 0
    _print_result(result)
    if args.report is not None:
        print(f"  report: {args.report}")
    return 0


def _print_result(result):
    """The verdict, indicators, severity, ladders, strongest evidence, classifier and warnings of one record."""
    d = result.diagnosis
    sev = result.severity
    ind = result.indicators
    loc = d.location.replace("_", " ").upper()
    kind = f" ({d.kind})" if d.kind != "null" else ""
    carried = f" [{d.route}, {d.channel}, score {d.score:.2f}]" if d.route else ""
    print(f"{result.record}: {sev.label.upper()}: {loc}{kind}{carried} - {d.reason}; shaft {result.shaft_hz:.3f} Hz "
          f"({result.speed.description}), fs {result.fs_hz:g} Hz, channel {result.channel}")
    u = ind.units
    row = [("rms", _fmt(ind.rms) + f" {u}"), ("peak", _fmt(ind.peak) + f" {u}"),
           ("crest", _fmt(ind.crest_factor)), ("kurtosis", _fmt(ind.kurtosis))]
    if ind.prewhitened_kurtosis is not None:
        row.append(("kurtosis prewhitened", _fmt(ind.prewhitened_kurtosis)))
    if ind.velocity_rms_mm_s is not None:
        zone = f" (ISO 20816-3 zone {sev.iso_zone})" if sev.iso_zone else ""
        row.append(("v_rms", f"{ind.velocity_rms_mm_s:.3g} mm/s{zone}"))
    for r in result.envelope.routes:
        if r.spectral_kurtosis is not None:
            row.append((r.name, f"{r.band_hz[0]:.0f}-{r.band_hz[1]:.0f} Hz (SK {r.spectral_kurtosis:.2f})"))
    print("  " + "   ".join(f"{k} {v}" for k, v in row))
    print(f"  severity {sev.label} ({sev.basis}): {sev.action}")
    if len(result.channels) > 1:
        print("  channels: " + ", ".join(f"{c.channel} {c.diagnosis.location}" for c in result.channels))
    if not sev.iso_applicable:
        print(f"  {sev.iso_note}")
    _print_evidence(d, several=len(result.channels) > 1)
    if result.classifier is not None:
        _print_classifier(result.classifier)
    for w in result.warnings:
        print(f"  warning: {w}")


def _print_evidence(d, *, several):
    """The detected envelope ladders and the ten strongest lines of a diagnosis."""
    detected = [lad for lad in d.ladders if lad.detected and lad.route != "raw"]
    if detected:
        print("  envelope ladders [score 0-1]: " + ", ".join(
            (f"{lad.channel}: " if several else "") +
            f"{lad.location} {lad.route} {lad.score:.2f} ({lad.n_significant}/{lad.n_searched})" for lad in detected))
    ev = d.evidence[:10]
    if ev:
        print(f"  {'line':<7s}{'spectrum':<18s}{'h':>3s}{'sb':>4s}{'expected Hz':>13s}{'found Hz':>11s}"
              f"{'dB over floor':>15s}")
        for e in ev:
            print(f"  {e.line:<7s}{e.spectrum:<18s}{e.harmonic:>3d}{e.sideband:>+4d}{e.expected_hz:>13.2f}"
                  f"{e.frequency_hz:>11.2f}{e.prominence_db:>15.1f}")


def _print_classifier(clf):
    """What a trained classifier (``--model``) said, or why it did not apply."""
    if clf["status"] == "ok" and "probabilities" in clf:
        probs = ", ".join(f"{k} {v:.2f}" for k, v in sorted(clf["probabilities"].items(), key=lambda kv: -kv[1]))
        print(f"  classifier ({clf['target']}): {clf['predicted']} - {probs} over {clf['n_windows']} windows")
    elif clf["status"] == "ok":
        print(f"  classifier (amplitude): {clf['amplitude_um']:.2f} um over {clf['n_windows']} windows")
    else:
        print(f"  classifier: outside the model's domain ({'; '.join(clf['reasons'])}); "
              "the verdict above is the rule-based diagnosis")
    if clf.get("measured_accuracy"):
        print(f"  model: {clf['measured_accuracy']}; trained on {clf.get('training_domain', '?')}")
