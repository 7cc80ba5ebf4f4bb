"""The results store: one row per scored record, in one SQLite file or any SQLAlchemy database.

A maintenance engineer scores the same folders again and again; the store is what makes that cheap
and safe (:mod:`racewave.diagnostics.batch` fills it, the trend and fleet reports read it).

Where
-----
``open_store("results.sqlite")`` (a path: the embedded default, one SQLite file) or
``open_store("postgresql+psycopg://user@host/fleet")`` (any SQLAlchemy URL; the PostgreSQL driver is the
``postgresql`` extra: ``pip install 'racewave[postgresql]'``). The table is created on first use.

What a row holds (table ``scores``)
-----------------------------------
Key: ``asset``, ``point`` (measurement point), ``recorded_at`` (ISO 8601 time of the recording, ``""``
when unknown), ``content_sha256`` (of the file's bytes) and ``settings_key`` (sha256 of the racewave
version and every setting that changes the result: bearing, speed, channel, units, sensitivity, model,
...). Then: ``status`` (``ok`` or ``failed``) and ``failure_reason``; ``source`` (the path as given),
``channel``, ``fs_hz``, ``duration_s``; the speed as given (``shaft_hz_given`` [Hz], NULL when it came
from the record or an estimate) and as used (``shaft_hz`` [Hz], refined when estimated) with
``shaft_hz_source``; ``units`` of the record; the indicators in those units (``rms``, ``peak``,
``ppv``, ``crest_factor``, ``kurtosis``, ``skewness``) and the dimensional ones in SI (``rms_si``,
``peak_si``, ``ppv_si`` in ``si_units``: m/s² for acceleration, m/s for velocity; NULL when the units
are not physical, e.g. raw counts without a sensitivity);
``velocity_rms_mm_s`` [mm/s] and ``iso_zone``; the verdict (``location``, ``kind``, ``severity``
ok/watch/warning/alarm, ``reason``); ``summary_json`` (indicators, evidence lines, warnings, the
classifier's answer); ``model`` (path and sha256 of a classifier, if any); ``code_version`` and
``settings_json``; ``scored_at`` (UTC).

Guarantees
----------
* **No half rows, nothing committed is lost**: every row is written in its own transaction (SQLite in
  WAL mode, ``synchronous=FULL``), so a ``kill -9`` at any moment leaves every committed row and no
  partial one.
* **Exactly once**: the key is a unique constraint and a row is inserted with "on conflict do nothing",
  so a batch resumed after a kill, or two scorers on one store, never duplicate a row.
* **Incremental**: :meth:`ResultStore.existing_keys` tells the batch which files are already scored
  with the same code and settings; those are skipped.
* **Two writers**: SQLite serialises writers (busy timeout 60 s); PostgreSQL does it natively. Two
  scorers that create the table of a new store at the same moment both go on with the one created.
"""
from __future__ import annotations

import datetime as _dt
import json
import os
from dataclasses import dataclass
from pathlib import Path

from racewave.diagnostics.errors import OPTIONAL, InputError, missing_dependency

__all__ = ["ResultStore", "open_store", "store_url", "COLUMNS", "KEY_COLUMNS", "FLOAT_COLUMNS"]

#: the columns that make a row unique
KEY_COLUMNS = ("asset", "point", "recorded_at", "content_sha256", "settings_key")
#: float columns (SI where stated in the module docstring)
FLOAT_COLUMNS = ("fs_hz", "duration_s", "shaft_hz_given", "shaft_hz", "rms", "peak", "ppv", "crest_factor",
                 "kurtosis", "skewness", "rms_si", "peak_si", "ppv_si", "velocity_rms_mm_s")
#: text columns besides the key
TEXT_COLUMNS = ("status", "failure_reason", "source", "time_source", "channel", "shaft_hz_source", "units", "si_units",
                "iso_zone", "location", "kind", "severity", "reason", "summary_json", "model", "code_version",
                "settings_json", "scored_at")
COLUMNS = KEY_COLUMNS + TEXT_COLUMNS + FLOAT_COLUMNS

_TABLE_NAME = "scores"


def store_url(location) -> str:
    """A SQLAlchemy URL for ``location``: a URL (``scheme://...``) as it is, a path as SQLite."""
    text = os.fspath(location)
    if "://" in text:
        return text
    p = Path(text)
    if p.is_dir():
        raise InputError(f"--store {p} is a folder; give a file name (e.g. {p / 'results.sqlite'})")
    if not p.parent.exists():
        raise InputError(f"--store: folder {p.parent} does not exist")
    if p.exists() and p.stat().st_size:
        with open(p, "rb") as fh:
            if fh.read(16) != b"SQLite format 3\x00":
                raise InputError(f"--store {p} exists and is not a SQLite database; refusing to touch it")
    return f"sqlite:///{p.resolve()}"


def _metadata():
    import sqlalchemy as sa

    md = sa.MetaData()
    cols = [sa.Column("id", sa.Integer, primary_key=True, autoincrement=True)]
    for name in KEY_COLUMNS:
        cols.append(sa.Column(name, sa.String(255) if name != "recorded_at" else sa.String(40), nullable=False))
    for name in TEXT_COLUMNS:
        long = name.endswith("_json") or name in ("failure_reason", "reason", "source", "model")
        cols.append(sa.Column(name, sa.Text if long else sa.String(255), nullable=name != "status"))
    for name in FLOAT_COLUMNS:
        cols.append(sa.Column(name, sa.Float, nullable=True))
    table = sa.Table(_TABLE_NAME, md, *cols, sa.UniqueConstraint(*KEY_COLUMNS, name="uq_scores_key"),
                     sa.Index("ix_scores_asset_point", "asset", "point"))
    return md, table


@dataclass
class ResultStore:
    """A connection to a results store (use :func:`open_store`)."""

    url: str
    engine: object
    table: object

    # ------------------------------------------------------------------------------------------ writing
    def insert(self, row: dict) -> bool:
        """Insert one row in its own transaction; ``False`` when a row with the same key exists already
        (nothing is changed then). Unknown keys are an error; missing ones are NULL."""
        import sqlalchemy as sa

        unknown = set(row) - set(COLUMNS)
        if unknown:
            raise InputError(f"store rows have no columns {sorted(unknown)}")
        missing = [k for k in KEY_COLUMNS if row.get(k) is None]
        if missing:
            raise InputError(f"a store row needs {', '.join(missing)}")
        values = {k: row.get(k) for k in COLUMNS}
        values["scored_at"] = values["scored_at"] or _now()
        dialect = self.engine.dialect.name
        if dialect in ("sqlite", "postgresql"):
            mod = __import__(f"sqlalchemy.dialects.{dialect}", fromlist=["insert"])
            stmt = mod.insert(self.table).values(**values).on_conflict_do_nothing(index_elements=list(KEY_COLUMNS))
            if self.engine.dialect.insert_returning:  # PostgreSQL, SQLite >= 3.35: the new row's id, or none
                # (psycopg reports no row count for this statement: -1 whether a row was written or not)
                with self.engine.begin() as conn:
                    return conn.execute(stmt.returning(self.table.c.id)).first() is not None
            with self.engine.begin() as conn:
                return conn.execute(stmt).rowcount == 1
        try:  # any other database: a plain insert, the unique constraint refuses a duplicate
            with self.engine.begin() as conn:
                conn.execute(sa.insert(self.table).values(**values))
            return True
        except sa.exc.IntegrityError:
            return False

    # ------------------------------------------------------------------------------------------ reading
    def existing_keys(self, settings_keys, hashes=None) -> set:
        """``(asset, point, content_sha256, settings_key)`` of every row scored with one of
        ``settings_keys`` (restricted to the content hashes ``hashes`` when given)."""
        import sqlalchemy as sa

        t = self.table
        keys = sorted({settings_keys} if isinstance(settings_keys, str) else set(settings_keys))
        q = sa.select(t.c.asset, t.c.point, t.c.content_sha256, t.c.settings_key).where(t.c.settings_key.in_(keys))
        out = set()
        with self.engine.connect() as conn:
            if hashes is None:
                out.update(tuple(r) for r in conn.execute(q))
            else:
                hashes = sorted(set(hashes))
                for i in range(0, len(hashes), 500):
                    chunk = hashes[i:i + 500]
                    out.update(tuple(r) for r in conn.execute(q.where(t.c.content_sha256.in_(chunk))))
        return out

    def known_places(self, hashes) -> dict:
        """``{content_sha256: (asset, point)}`` for hashes stored under exactly one asset and point."""
        import sqlalchemy as sa

        t = self.table
        hashes = sorted(set(hashes))
        found = {}
        with self.engine.connect() as conn:
            for i in range(0, len(hashes), 500):
                q = sa.select(t.c.content_sha256, t.c.asset, t.c.point).where(
                    t.c.content_sha256.in_(hashes[i:i + 500])).distinct()
                for h, a, p in conn.execute(q):
                    found.setdefault(h, set()).add((a, p))
        return {h: next(iter(v)) for h, v in found.items() if len(v) == 1}

    def failures(self, settings_keys, hashes) -> dict:
        """``{(asset, point, content_sha256, settings_key): (source, reason)}`` of failed rows."""
        import sqlalchemy as sa

        t = self.table
        keys = sorted(set(settings_keys))
        hashes = sorted(set(hashes))
        out = {}
        with self.engine.connect() as conn:
            for i in range(0, len(hashes), 500):
                q = sa.select(t.c.asset, t.c.point, t.c.content_sha256, t.c.settings_key, t.c.source,
                              t.c.failure_reason).where(t.c.status == "failed", t.c.settings_key.in_(keys),
                                                        t.c.content_sha256.in_(hashes[i:i + 500]))
                for r in conn.execute(q):
                    out[tuple(r[:4])] = (r[4], r[5])
        return out

    def rows(self, *, asset=None, point=None, latest_only=True) -> list:
        """Rows as dicts ordered by asset, point, time and source; with ``latest_only`` (default) only the
        newest scoring of each recording (asset, point, time, content hash) — the one with the
        highest id, i.e. the last written."""
        import sqlalchemy as sa

        t = self.table
        q = sa.select(t)
        if asset is not None:
            q = q.where(t.c.asset == asset)
        if point is not None:
            q = q.where(t.c.point == point)
        q = q.order_by(t.c.asset, t.c.point, t.c.recorded_at, t.c.source, t.c.id)
        with self.engine.connect() as conn:
            rows = [dict(r._mapping) for r in conn.execute(q)]
        if latest_only:
            newest = {}
            for r in rows:
                newest[(r["asset"], r["point"], r["recorded_at"], r["content_sha256"])] = r
            keep = {id(r) for r in newest.values()}
            rows = [r for r in rows if id(r) in keep]
        return rows

    def count(self) -> int:
        import sqlalchemy as sa

        with self.engine.connect() as conn:
            return int(conn.execute(sa.select(sa.func.count()).select_from(self.table)).scalar_one())

    def assets(self) -> list:
        import sqlalchemy as sa

        t = self.table
        with self.engine.connect() as conn:
            return [r[0] for r in conn.execute(sa.select(t.c.asset).distinct().order_by(t.c.asset))]

    def close(self) -> None:
        self.engine.dispose()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat()


def _sqlite_pragmas(dbapi_conn, _record):
    cur = dbapi_conn.cursor()
    cur.execute("PRAGMA journal_mode=WAL")    # readers never block the writer; a commit is one append
    cur.execute("PRAGMA synchronous=FULL")     # a committed row survives a kill (and a power cut)
    cur.execute("PRAGMA busy_timeout=60000")   # a second scorer waits for the lock instead of failing
    cur.close()


def _has_table(engine) -> bool:
    """Whether the store's table exists (``False`` when the database cannot even be inspected)."""
    import sqlalchemy as sa

    try:
        return bool(sa.inspect(engine).has_table(_TABLE_NAME))
    except sa.exc.SQLAlchemyError:
        return False


def open_store(location) -> ResultStore:
    """Open (and create on first use) the results store at ``location`` (a path or SQLAlchemy URL)."""
    try:
        import sqlalchemy as sa
    except ImportError as exc:  # pragma: no cover - a dependency
        raise InputError(f"the results store needs SQLAlchemy ({exc})") from None
    url = store_url(location)
    kwargs = {}
    if url.startswith("sqlite"):
        kwargs["connect_args"] = {"timeout": 60.0}
    try:
        engine = sa.create_engine(url, **kwargs)
    except ImportError as exc:          # the URL's database driver is not installed
        driver = (exc.name or "").split(".")[0]
        if driver in OPTIONAL:
            raise missing_dependency(driver, f"--store {location}: this database") from None
        raise InputError(f"--store {location}: the database driver {driver or exc} is not installed") from None
    except (sa.exc.ArgumentError, sa.exc.NoSuchModuleError) as exc:
        raise InputError(f"--store {location}: not a usable database URL ({exc})") from None
    if engine.dialect.name == "sqlite":
        sa.event.listen(engine, "connect", _sqlite_pragmas)
    md, table = _metadata()
    _create_table(md, engine, location)
    return ResultStore(url, engine, table)


def _create_table(md, engine, location, attempts=6) -> None:
    """Create the store's table unless it exists. Two scorers creating it at the same moment: the loser's
    error (SQLite: "already exists", or "database is locked" when its read snapshot went stale under the
    winner's commit; PostgreSQL: "relation already exists" or a unique violation in its catalogue) is not
    a failure when the table exists afterwards, and a lock is waited for (up to ~1.6 s in all); anything
    else is the database's own problem, said in one line."""
    import time

    import sqlalchemy as sa

    transient = (sa.exc.OperationalError, sa.exc.IntegrityError, sa.exc.ProgrammingError)
    for attempt in range(attempts):
        try:
            md.create_all(engine, checkfirst=True)
            return
        except sa.exc.DBAPIError as exc:
            if _has_table(engine):
                return
            if isinstance(exc, transient) and attempt + 1 < attempts:
                time.sleep(0.05 * 2 ** attempt)
                continue
            msg = " ".join(str(exc.orig if getattr(exc, "orig", None) else exc).split())
            what = "cannot open the database" if isinstance(exc, sa.exc.OperationalError) else "not a results database"
            raise InputError(f"--store {location}: {what} ({msg})") from None


def summary_of(row: dict) -> dict:
    """The decoded ``summary_json`` of a row (``{}`` when absent)."""
    text = row.get("summary_json")
    if not text:
        return {}
    try:
        value = json.loads(text)
    except ValueError:
        return {}
    return value if isinstance(value, dict) else {}
