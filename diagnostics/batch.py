"""Batch scoring: many records in one process (imports paid once), on local processes or a Dask
cluster, into a results store (:mod:`racewave.diagnostics.store`).

:func:`score_batch` is what ``racewave score FILES... --store S`` runs:

1. the parent hashes every file (sha256 of its bytes) and asks the store which ones are already scored
   with the same code and settings (:func:`settings_key`); those are skipped;
2. the rest are scored by :func:`score_task` — in this process (``workers=0``), on ``workers`` local
   processes (``spawn``: nothing inherited, at most ``2 × workers`` records in flight) or on an
   existing Dask distributed cluster (``scheduler="tcp://host:port"``, the engine style of
   ``racewave generate``); a worker never touches the store, it returns one row;
3. the parent writes each row as it arrives, one transaction per row, so a kill loses only the records
   in flight and a rerun scores exactly those.

A record that cannot be scored (damaged file, NaN dropout, units that need a sensitivity, a speed
outside the record's band...) becomes a row with ``status = "failed"`` and the one-line reason; the
batch goes on. Numeric warnings of numpy are silenced inside a task: the data checks of
:func:`racewave.diagnostics.io.check_record` refuse the records that would cause them.

"Same code" is :func:`code_version`: the racewave version and a hash of the analysis modules'
sources, so a changed analysis re-scores everything and an unchanged one skips everything.
"""
from __future__ import annotations

import hashlib
import json
import time
import warnings as _warnings
from dataclasses import asdict, dataclass, field
from pathlib import Path

from .errors import InputError

__all__ = ["BatchSettings", "BatchSummary", "score_batch", "score_task", "settings_key", "code_version",
           "row_from_result"]

#: modules whose source decides a score (the code part of the settings key)
# What a score depends on: every module of the package except the presentation and storage layers (reports,
# command line, results store, process pools). Listed by exclusion so that a new analysis module can never be
# left out of the hash (a stale list would keep old scores after the analysis changed).
_NOT_ANALYSIS = ("report", "cli", "store", "parallel.py")


def _analysis_sources(root: Path) -> list[Path]:
    """The package's ``.py`` files that can change a score, sorted by relative path."""
    return sorted(p for p in root.rglob("*.py")
                  if p.relative_to(root).parts[0] not in _NOT_ANALYSIS and "__pycache__" not in p.parts)


@dataclass(frozen=True)
class BatchSettings:
    """Everything that changes a score, besides the file itself (units in the names).

    A manifest may override ``bearing``, ``rpm``, ``shaft_hz``, ``units``, ``sensitivity``, ``channel``,
    ``fs`` and ``pinion_teeth`` per record (:mod:`racewave.diagnostics.store.assets`).
    """

    bearing: str | None = None
    shaft_hz: float | None = None          # [Hz]; None: the record's own speed (or estimate_speed)
    estimate_speed: object = None          # None, True or (low_hz, high_hz)
    channel: str | None = None
    fs: float | None = None                # [Hz] for files that do not state it
    units: str | None = None               # unit of records that do not state one / to convert to
    sensitivity: str | None = None         # e.g. "100 mV/g" or "3276.8 counts/g"
    full_scale_v: float | None = None      # [V] WAV full scale, for a sensitivity in V
    pinion_teeth: int | None = None
    iso_group: int = 2
    iso_support: str = "rigid"
    mounting: str | None = None            # "fixed" or "rail-vehicle" (ISO 20816-3 applies to fixed only)
    baseline: float | None = None          # the asset's healthy velocity r.m.s. [mm/s]
    model: str | None = None               # a classifier from `racewave train`

    def with_overrides(self, overrides: dict) -> "BatchSettings":
        if not overrides:
            return self
        values = asdict(self)
        for key, value in overrides.items():
            if key == "rpm":
                values["shaft_hz"] = float(value) / 60.0
            elif key in values:
                values[key] = value
        return BatchSettings(**values)

    def to_dict(self) -> dict:
        d = asdict(self)
        if isinstance(d["estimate_speed"], tuple):
            d["estimate_speed"] = list(d["estimate_speed"])
        return d


_CODE_VERSION = None


def code_version() -> str:
    """``"<racewave version>+src.<12 hex digits>"``: the version and a hash of the analysis sources."""
    global _CODE_VERSION
    if _CODE_VERSION is None:
        from . import __version__

        root = Path(__file__).resolve().parent
        h = hashlib.sha256()
        for p in _analysis_sources(root):
            h.update(p.relative_to(root).as_posix().encode())
            h.update(p.read_bytes())
        _CODE_VERSION = f"{__version__}+src.{h.hexdigest()[:12]}"
    return _CODE_VERSION


def settings_key(settings: BatchSettings, model_sha256: str = "") -> str:
    """sha256 (hex) of the code version, the settings and the model file's hash."""
    text = json.dumps({"code": code_version(), "settings": settings.to_dict(), "model_sha256": model_sha256},
                      sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def file_sha256(path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


# ------------------------------------------------------------------------------------------ one record
def _float_or_none(v):
    try:
        f = float(v)
    except (TypeError, ValueError):
        return None
    return f if f == f and abs(f) != float("inf") else None


def _time_of(metadata: dict, path) -> tuple:
    """(ISO time or "", origin) of a record: its metadata, else a date in the file name."""
    from .io._common import timestamp_from_name, timestamp_to_iso

    ts = timestamp_to_iso((metadata or {}).get("timestamp")) if metadata else None
    if ts:
        origin = "file name" if "name" in str((metadata or {}).get("timestamp_source", "")) else "metadata"
        return ts, origin
    ts = timestamp_from_name(Path(str(path)).name)
    return (ts, "file name") if ts else ("", "")


def row_from_result(result, *, item: dict, settings: BatchSettings, key: str, sha256: str, record=None) -> dict:
    """The store row of one scored record (``result``: a :class:`~racewave.diagnostics.results.ScoreResult`)."""
    from .io.units import UNITS, quantity_of

    ind, diag, sev, speed = result.indicators, result.diagnosis, result.severity, result.speed
    units = str(ind.units or (record.units if record is not None else "") or "unknown")
    quantity = quantity_of(units)
    si_units = {"acceleration": "m/s^2", "velocity": "m/s", "displacement": "m"}.get(quantity)
    k_si = UNITS[units][1] if (si_units and units in UNITS) else None
    recorded_at, origin = _time_of(record.metadata if record is not None else {}, item["path"])
    evidence = [{k: getattr(e, k) for k in ("line", "spectrum", "harmonic", "sideband", "frequency_hz",
                                           "prominence_db", "excess_db")} for e in diag.evidence[:12]]
    summary = {
        "indicators": ind.to_dict(),
        "evidence": evidence,
        "ladders": [lad.to_dict() for lad in diag.ladders if lad.detected],
        "warnings": [str(w) for w in result.warnings],
        "classifier": result.classifier,
        "headline": sev.headline,
        "action": sev.action,
        "severity_basis": sev.basis,
        "speed": speed.description,
    }
    row = {
        "asset": item["asset"], "point": item["point"], "recorded_at": recorded_at, "time_source": origin,
        "content_sha256": sha256, "settings_key": key, "status": "ok", "failure_reason": None,
        "source": item["path"], "channel": str(result.channel or ""), "fs_hz": _float_or_none(result.fs_hz),
        "duration_s": _float_or_none(result.duration_s),
        "shaft_hz_given": _float_or_none(speed.given_hz) if speed.given_hz is not None else settings.shaft_hz,
        "shaft_hz": _float_or_none(result.shaft_hz), "shaft_hz_source": speed.source, "units": units,
        "si_units": si_units, "iso_zone": sev.iso_zone, "location": diag.location, "kind": diag.kind,
        "severity": sev.level, "reason": diag.reason,
        "summary_json": json.dumps(summary, default=_json_default, allow_nan=False),
        "model": settings.model, "code_version": code_version(),
        "settings_json": json.dumps(settings.to_dict(), sort_keys=True, default=str),
        "velocity_rms_mm_s": _float_or_none(ind.velocity_rms_mm_s),
    }
    for name in ("rms", "peak", "ppv", "crest_factor", "kurtosis", "skewness"):
        row[name] = _float_or_none(getattr(ind, name))
    for name in ("rms", "peak", "ppv"):
        row[f"{name}_si"] = row[name] * k_si if (row[name] is not None and k_si is not None) else None
    return row


def _json_default(o):
    import math

    import numpy as np

    if isinstance(o, tuple):
        return list(o)
    if isinstance(o, np.generic):
        o = o.item()
    if isinstance(o, float):
        return o if math.isfinite(o) else None
    if isinstance(o, np.ndarray):
        return o.tolist()
    if hasattr(o, "to_dict"):
        return o.to_dict()
    return str(o)


def failed_row(item: dict, reason: str, *, settings: BatchSettings, key: str, sha256: str) -> dict:
    recorded_at, origin = _time_of({}, item["path"])
    return {"asset": item["asset"], "point": item["point"], "recorded_at": recorded_at, "time_source": origin,
            "content_sha256": sha256, "settings_key": key, "status": "failed", "failure_reason": reason,
            "source": item["path"], "code_version": code_version(), "model": settings.model,
            "settings_json": json.dumps(settings.to_dict(), sort_keys=True, default=str)}


def _clean_reason(exc: BaseException, path) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    name = Path(str(path)).name
    if not isinstance(exc, (InputError, ValueError, OSError)):
        text = f"internal error ({type(exc).__name__}: {text}); please report it"
    if not text.startswith(name):
        text = f"{name}: {text}"
    return text


def score_task(payload: dict) -> dict:
    """Score one record of a batch (runs in a worker) and return its store row; never raises."""
    item, settings = payload["item"], BatchSettings(**payload["settings"])
    key, sha = payload["settings_key"], payload["sha256"]
    try:
        import numpy as np

        with _warnings.catch_warnings(), np.errstate(all="ignore"):
            _warnings.simplefilter("ignore")
            row = _score_one(item, settings, key, sha)
    except Exception as exc:  # noqa: BLE001 - a record that fails is data of the batch, with its reason
        return failed_row(item, _clean_reason(exc, item["path"]), settings=settings, key=key, sha256=sha)
    return row


#: shaft revolutions a record needs for the envelope analysis (the scoring refuses fewer: the cage line
#: must be resolved from its neighbours)
MIN_REVOLUTIONS = 5.0


def _too_short_for_envelope(record, settings):
    """(revolutions, shaft_hz) when the record is too short for envelope analysis at its speed, else None."""
    from .scoring import speed_from_metadata

    shaft = settings.shaft_hz or speed_from_metadata(record.metadata)
    if shaft is None and isinstance(settings.estimate_speed, (tuple, list)):
        shaft = 0.5 * (float(settings.estimate_speed[0]) + float(settings.estimate_speed[1]))
    if not shaft:
        return None
    revolutions = shaft * record.duration_s
    return (revolutions, float(shaft)) if revolutions < MIN_REVOLUTIONS else None


def indicator_only_row(record, short, *, item, settings, key, sha256) -> dict:
    """The row of a record too short for envelope analysis (a 0.1 s snapshot is 3 revolutions at
    1800 rpm): statistical indicators and velocity r.m.s. only, no verdict, and the reason stated."""
    import numpy as np

    from .indicators import time_indicators, velocity_rms
    from .io.units import UNITS, quantity_of
    from .scoring import _pick_channel, accelerometer_channels

    revolutions, shaft = short
    wanted = default_channel(record, settings.channel)
    if wanted is not None:
        idx = _pick_channel(record, wanted)
    else:  # the first accelerometer, a drive-end one when the reader kept several (CWRU: *_DE_time)
        accs = accelerometer_channels(record)
        idx = next((i for i in accs if "DE" in str(record.channels[i]).upper().split("_")), accs[0])
    name = record.channels[idx]
    x = np.asarray(record.data[idx], dtype=float)
    ind = {k: float(v) for k, v in time_indicators(x).items()}
    units = record.units
    velocity = None
    if units in ("g", "m/s^2") and record.fs_hz > 2000.0:
        try:
            velocity = float(velocity_rms(x, record.fs_hz, units=units, shaft_hz=shaft))
        except (InputError, ValueError):
            velocity = None
    quantity = quantity_of(units)
    si_units = {"acceleration": "m/s^2", "velocity": "m/s", "displacement": "m"}.get(quantity)
    k_si = UNITS[units][1] if (si_units and units in UNITS) else None
    recorded_at, origin = _time_of(record.metadata, item["path"])
    why = (f"indicators only: the record covers {revolutions:.3g} shaft revolutions at {shaft:g} Hz; envelope "
           f"analysis needs at least {MIN_REVOLUTIONS:g}")
    summary = {"indicators": {**ind, "units": units, "velocity_rms_mm_s": velocity}, "evidence": [],
               "warnings": [str(w) for w in record.warnings], "headline": "Indicators only (record too short "
               "for envelope analysis)", "note": why}
    row = {"asset": item["asset"], "point": item["point"], "recorded_at": recorded_at, "time_source": origin,
           "content_sha256": sha256, "settings_key": key, "status": "ok", "failure_reason": None,
           "source": item["path"], "channel": str(name), "fs_hz": float(record.fs_hz), "duration_s": record.duration_s,
           "shaft_hz_given": settings.shaft_hz, "shaft_hz": shaft,
           "shaft_hz_source": "given" if settings.shaft_hz else "record", "units": units, "si_units": si_units,
           "iso_zone": None, "location": "not_assessed", "kind": "indicators_only", "severity": "ok",
           "reason": why, "summary_json": json.dumps(summary, default=_json_default, allow_nan=False),
           "model": settings.model, "code_version": code_version(),
           "settings_json": json.dumps(settings.to_dict(), sort_keys=True, default=str),
           "velocity_rms_mm_s": velocity}
    for k in ("rms", "peak", "ppv", "crest_factor", "kurtosis", "skewness"):
        row[k] = _float_or_none(ind.get(k))
    for k in ("rms", "peak", "ppv"):
        row[f"{k}_si"] = row[k] * k_si if (row[k] is not None and k_si is not None) else None
    return row


def default_channel(record, channel=None):
    """The channel to analyse: the one asked for (already picked by the reader), else a simulated
    record's acceleration along the load line (the axis across the load can miss a fault), else None
    (the scoring's own choice)."""
    if channel is not None:
        return None
    name = (record.metadata or {}).get("load_line_channel")
    return name if name in record.channels else None


def check_speed_known(record, settings: BatchSettings) -> None:
    """Refuse, in the command line's words and naming the file, a record whose speed nobody gives."""
    from .scoring import speed_from_metadata

    if settings.shaft_hz is None and not isinstance(settings.estimate_speed, (tuple, list)) and \
            speed_from_metadata(record.metadata) is None:
        name = Path(str(record.source).split(":")[0]).name or "record"
        raise InputError(f"{name}: shaft speed unknown (the file stores none): give --rpm or --shaft-hz, or "
                         f"--estimate-speed LO:HI [Hz]")


def _score_one(item, settings, key, sha):
    from .io import read_record
    from .scoring import score_record

    kwargs = {k: v for k, v in (("channel", settings.channel), ("fs", settings.fs), ("units", settings.units),
                                ("sensitivity", settings.sensitivity), ("full_scale_v", settings.full_scale_v))
              if v is not None}
    record = read_record(item["path"], **kwargs)
    if settings.bearing is None:
        raise InputError("no bearing: give --bearing (or a bearing column in the manifest)")
    check_speed_known(record, settings)
    short = _too_short_for_envelope(record, settings)
    if short is not None:
        return indicator_only_row(record, short, item=item, settings=settings, key=key, sha256=sha)
    estimate = settings.estimate_speed
    if isinstance(estimate, list):
        estimate = tuple(estimate)
    result = score_record(record, settings.bearing, settings.shaft_hz, estimate_speed=estimate,
                          channel=default_channel(record, settings.channel),
                          gear_teeth=settings.pinion_teeth, iso_group=settings.iso_group,
                          iso_support=settings.iso_support, asset=settings.mounting, baseline=settings.baseline)
    if settings.model:
        from dataclasses import replace

        from .classify import apply_model

        result = replace(result, classifier=apply_model(settings.model, record, result, result.shaft_hz,
                                                        settings.bearing))
    return row_from_result(result, item=item, settings=settings, key=key, sha256=sha, record=record)


# ------------------------------------------------------------------------------------------ executors
def _run_local(payloads, workers, on_row):
    from .parallel import run_bounded

    run_bounded(score_task, payloads, workers, on_row,
                died="the scored records are in the store, run the same command again to score the rest")


def _run_dask(payloads, scheduler, on_row):
    from .parallel import run_dask

    run_dask(score_task, payloads, scheduler, on_row, key=lambda p: f"racewave-score-{p['sha256'][:12]}-{p['index']}",
             purpose="scoring records on a Dask cluster (--scheduler)",
             failed="the scored records are in the store, run the same command again to score the rest")


# ------------------------------------------------------------------------------------------ the batch
@dataclass
class BatchSummary:
    """What :func:`score_batch` did."""

    store: str
    n_records: int = 0
    n_scored: int = 0
    n_already: int = 0          # in the store with the same code and settings: skipped
    n_failed: int = 0
    n_failed_before: int = 0    # failed in an earlier batch with the same settings (not retried)
    n_duplicates: int = 0       # written meanwhile by another scorer: not written twice
    failures: list = field(default_factory=list)      # [(path, reason)] of this batch
    failed_before: list = field(default_factory=list)  # [(path, reason)] failed earlier, kept as they were
    not_records: list = field(default_factory=list)   # [(path, reason)] files in the folders that are no records
    workers: int = 0
    scheduler: str = ""
    wall_s: float = 0.0
    cpu_s: float = 0.0

    @property
    def records_per_s(self) -> float:
        n = self.n_scored + self.n_failed
        return n / self.wall_s if self.wall_s > 0 else float("nan")

    def to_dict(self) -> dict:
        d = asdict(self)
        d["failures"] = [{"record": p, "reason": r} for p, r in self.failures]
        d["failed_before"] = [{"record": p, "reason": r} for p, r in self.failed_before]
        d["not_records"] = [{"file": p, "reason": r} for p, r in self.not_records]
        d["records_per_s"] = self.records_per_s
        return d


def score_batch(items, store, settings: BatchSettings, *, workers=0, scheduler=None, progress=None,
                not_records=(), rescore_failed=False) -> BatchSummary:
    """Score ``items`` (:class:`~racewave.diagnostics.store.assets.RecordItem`) into ``store``.

    Parameters
    ----------
    items : list of RecordItem
    store : ResultStore
    settings : BatchSettings
        Settings of the command line (a manifest's per-record overrides apply on top).
    workers : int
        0 scores in this process; N > 0 uses N local processes.
    scheduler : str or distributed.Client, optional
        An existing Dask cluster; overrides ``workers``.
    progress : bool, optional
        A tqdm bar on stderr (default: when stderr is a terminal).
    not_records : list of (path, reason)
        Files found in the folders that are not records (reported in the summary).
    rescore_failed : bool
        Score again records whose earlier attempt with the same settings failed.
    """
    import resource
    import sys

    t0 = time.perf_counter()
    c0 = resource.getrusage(resource.RUSAGE_SELF)
    if isinstance(workers, bool) or not isinstance(workers, int) or not 0 <= workers <= 512:
        raise InputError(f"--workers must be an integer in [0, 512], got {workers!r}")
    summary = BatchSummary(store=store.url, n_records=len(items), workers=0 if scheduler else workers,
                           scheduler=str(scheduler) if isinstance(scheduler, str) else ("dask client" if scheduler else ""),
                           not_records=list(not_records))
    model_sha = file_sha256(settings.model) if settings.model else ""
    todo, keys = [], set()
    for i, it in enumerate(items):
        try:
            sha = file_sha256(it.path)
        except OSError as exc:
            summary.failures.append((it.path, f"{Path(it.path).name}: cannot read ({exc.strerror or exc})"))
            summary.n_failed += 1
            continue
        eff = settings.with_overrides(it.overrides)
        key = settings_key(eff, model_sha)
        keys.add(key)
        todo.append({"index": i, "item": {"path": it.path, "asset": it.asset, "point": it.point},
                     "settings": eff.to_dict(), "settings_key": key, "sha256": sha})
    by_name = [p for p, it in zip(todo, [items[p["index"]] for p in todo]) if it.origin == "file"]
    if by_name:  # a file named directly keeps the asset and point the store knows its content under
        places = store.known_places([p["sha256"] for p in by_name])
        for p in by_name:
            if p["sha256"] in places:
                p["item"]["asset"], p["item"]["point"] = places[p["sha256"]]
    existing = store.existing_keys(keys, [p["sha256"] for p in todo]) if todo else set()
    failed_before = store.failures(keys, [p["sha256"] for p in todo]) if existing else {}
    pending = []
    for p in todo:
        k = (p["item"]["asset"], p["item"]["point"], p["sha256"], p["settings_key"])
        if k in failed_before and rescore_failed:
            pending.append(p)
        elif k in failed_before:
            summary.n_failed_before += 1
            summary.failed_before.append((p["item"]["path"], failed_before[k][1]))
        elif k in existing:
            summary.n_already += 1
        else:
            pending.append(p)
    from tqdm import tqdm

    show = sys.stderr.isatty() if progress is None else bool(progress)
    bar = tqdm(total=len(pending), unit="record", desc="scoring", disable=not show, dynamic_ncols=True,
               smoothing=0.1, file=sys.stderr)

    def on_row(row):
        if row["status"] == "ok":
            summary.n_scored += 1
        else:
            summary.n_failed += 1
            summary.failures.append((row["source"], row["failure_reason"]))
            bar.set_postfix(failed=summary.n_failed, refresh=False)
        if not store.insert(row):
            summary.n_duplicates += 1
        bar.update(1)

    try:
        if not pending:
            pass
        elif scheduler:
            _run_dask(pending, scheduler, on_row)
        elif workers == 0 or len(pending) == 1:
            for p in pending:
                on_row(score_task(p))
        else:
            _run_local(pending, min(workers, len(pending)), on_row)
    finally:
        bar.close()
        summary.wall_s = time.perf_counter() - t0
        c1 = resource.getrusage(resource.RUSAGE_SELF)
        ch = resource.getrusage(resource.RUSAGE_CHILDREN)
        summary.cpu_s = (c1.ru_utime + c1.ru_stime - c0.ru_utime - c0.ru_stime) + ch.ru_utime + ch.ru_stime
    return summary
