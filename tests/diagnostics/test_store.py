"""The results store and batch scoring: one row per record, exactly once, through kills, concurrent
scorers and a Dask cluster; incremental re-scoring; failures stored with their reason.

The store tests run on the embedded SQLite store and, when ``RACEWAVE_TEST_POSTGRES_URL`` names a
PostgreSQL server (a SQLAlchemy URL such as ``postgresql+psycopg://user@127.0.0.1:5432/postgres`` of a
role that may create databases; the driver is the ``postgresql`` extra), on PostgreSQL too: each test
gets a database of its own, dropped afterwards. Without the variable the PostgreSQL cases skip.
"""
from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time
import uuid
from pathlib import Path

import numpy as np
import pytest

from racewave.diagnostics.batch import BatchSettings, score_batch
from racewave.cli import main
from racewave.diagnostics.io import read_record
from racewave.diagnostics.io.npz import write_npz
from racewave.diagnostics.store import KEY_COLUMNS, open_store
from racewave.diagnostics.store.assets import collect_items
from _paths import DATA

RACEWAVE = Path(sys.executable).with_name("racewave")
SETTINGS = BatchSettings(bearing="skf-6205")
POSTGRES_URL = os.environ.get("RACEWAVE_TEST_POSTGRES_URL", "").strip()


@pytest.fixture(params=["sqlite", "postgresql"])
def store_at(request, tmp_path):
    """Where a test's store lives: a SQLite file path, or the URL of a fresh PostgreSQL database."""
    if request.param == "sqlite":
        yield str(tmp_path / "s.sqlite")
        return
    if not POSTGRES_URL:
        pytest.skip("no PostgreSQL server given (set RACEWAVE_TEST_POSTGRES_URL)")
    pytest.importorskip("psycopg")
    import sqlalchemy as sa

    admin_url = sa.engine.make_url(POSTGRES_URL)
    name = f"racewave_test_{uuid.uuid4().hex[:12]}"
    admin = sa.create_engine(admin_url, isolation_level="AUTOCOMMIT")
    try:
        with admin.connect() as conn:
            conn.execute(sa.text(f'CREATE DATABASE "{name}"'))
        yield admin_url.set(database=name).render_as_string(hide_password=False)
    finally:
        with admin.connect() as conn:
            conn.execute(sa.text(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)'))
        admin.dispose()


def make_records(folder: Path, n: int, *, asset="loco-7", point="tm1-de", seconds=1.0) -> list:
    """``n`` distinct 1 s records cut from a real CWRU record, dated a week apart."""
    rec = read_record(DATA / "cwru_130_outer_007.npz")
    d = folder / asset / point
    d.mkdir(parents=True, exist_ok=True)
    k = int(seconds * rec.fs_hz)
    paths = []
    for i in range(n):
        start = (i * 997) % (rec.n_samples - k)
        p = d / f"rec_2024{1 + i // 28:02d}{1 + i % 28:02d}.npz"
        write_npz(p, rec.data[0, start:start + k], rec.fs_hz, channels=["DE"], units="g", rpm=1796.0)
        paths.append(p)
    return paths


def _engine(db):
    import sqlalchemy as sa

    return sa.create_engine(db if "://" in str(db) else f"sqlite:///{db}")


def _rows(db):
    import sqlalchemy as sa

    engine = _engine(db)
    try:
        with engine.connect() as conn:
            return [dict(r._mapping) for r in conn.execute(sa.text("SELECT * FROM scores ORDER BY source"))]
    finally:
        engine.dispose()


def _check_integrity(db):
    import sqlalchemy as sa

    if "://" not in str(db):
        con = sqlite3.connect(db)
        try:
            assert con.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
        finally:
            con.close()
    engine = _engine(db)
    try:
        with engine.connect() as conn:
            dup = conn.execute(sa.text(f"SELECT COUNT(*) FROM (SELECT {', '.join(KEY_COLUMNS)}, COUNT(*) AS c FROM "
                                       f"scores GROUP BY {', '.join(KEY_COLUMNS)} HAVING COUNT(*) > 1) AS d")).scalar_one()
        assert dup == 0
    finally:
        engine.dispose()
    for r in _rows(db):  # never a half row: an ok row has its verdict and indicators, a failed one its reason
        if r["status"] == "ok":
            assert r["location"] and r["severity"] and r["rms"] is not None and r["rms_si"] is not None, r
            assert r["summary_json"] and r["code_version"] and r["settings_json"], r
        else:
            assert r["status"] == "failed" and r["failure_reason"], r


def test_rows_keys_and_incremental_rescoring(tmp_path, store_at):
    paths = make_records(tmp_path / "fleet", 4)
    (tmp_path / "fleet" / "loco-7" / "tm1-de" / "notes.txt").write_text("oil changed, see paper log\n")
    items, foreign = collect_items([tmp_path / "fleet"])
    assert {(i.asset, i.point) for i in items} == {("loco-7", "tm1-de")}
    with open_store(store_at) as store:
        first = score_batch(items, store, SETTINGS)
        assert (first.n_scored, first.n_failed, first.n_already, first.n_duplicates) == (4, 1, 0, 0)
        again = score_batch(items, store, SETTINGS)
        assert (again.n_scored, again.n_failed, again.n_already, again.n_failed_before) == (0, 0, 4, 1)
        other = score_batch(items, store, BatchSettings(bearing="skf-6205", shaft_hz=1796.0 / 60))  # new settings
        assert other.n_scored == 4
        assert store.count() == 10  # 5 files x 2 settings, nothing twice
        latest = store.rows()
        assert len(latest) == 5  # the newest scoring of each recording
        again_row = {k: v for k, v in latest[0].items() if k != "id"}
        assert store.insert(again_row) is False and store.count() == 10  # a duplicate key writes nothing
    rows = _rows(store_at)
    ok = [r for r in rows if r["status"] == "ok"]
    assert {r["recorded_at"] for r in ok} == {f"2024-01-0{i}" for i in range(1, 5)}
    assert all(r["units"] == "g" and r["si_units"] == "m/s^2" for r in ok)
    for r in ok:
        assert r["rms_si"] == pytest.approx(r["rms"] * 9.80665, rel=1e-12)
    given = [r for r in ok if r["shaft_hz_given"] is not None]
    # the given speed is refined from the shaft-harmonic comb around it: the row keeps both
    assert len(given) == 4 and all(r["shaft_hz_source"] in ("given", "refined") for r in given)
    assert all(abs(r["shaft_hz"] / r["shaft_hz_given"] - 1) < 0.02 for r in given)
    bad = [r for r in rows if r["status"] == "failed"]
    assert len(bad) == 2 and all("notes.txt" in r["failure_reason"] for r in bad)
    _check_integrity(store_at)
    assert len(paths) == 4


def test_cli_batch_exit_code_and_listing(tmp_path, capsys, store_at):
    make_records(tmp_path / "fleet", 2)
    bad = tmp_path / "fleet" / "loco-7" / "tm1-de" / "rec_20240301.npz"
    bad.write_bytes((DATA / "cwru_130_outer_007.npz").read_bytes()[:5000])
    db = store_at
    assert main(["score", str(tmp_path / "fleet"), "--bearing", "skf-6205", "--store", str(db)]) == 1
    out = capsys.readouterr().out
    assert "3 records: 2 scored" in out and "1 failed" in out
    assert "rec_20240301.npz: truncated or corrupt .npz file" in out
    assert main(["score", str(tmp_path / "fleet" / "loco-7" / "tm1-de" / "rec_2024010*.npz"), "--bearing", "skf-6205",
                 "--store", str(db)]) == 0  # a glob; already scored
    assert "2 already in the store" in capsys.readouterr().out


def _wait_for_rows(db, n, proc, timeout=240):
    import sqlalchemy as sa

    url = db if "://" in str(db) else f"sqlite:///file:{db}?mode=ro&uri=true"
    engine = sa.create_engine(url, poolclass=sa.pool.NullPool)
    t0 = time.time()
    try:
        while time.time() - t0 < timeout:
            if proc.poll() is not None:
                return
            try:
                with engine.connect() as conn:
                    if conn.execute(sa.text("SELECT COUNT(*) FROM scores")).scalar_one() >= n:
                        return
            except sa.exc.SQLAlchemyError:  # not created yet, or locked for a moment
                pass
            time.sleep(0.05)
    finally:
        engine.dispose()


@pytest.mark.skipif(not RACEWAVE.exists(), reason="console script not installed beside this interpreter")
def test_kill_9_during_a_batch_loses_nothing_and_scores_each_record_once(tmp_path, store_at):
    n = 24
    make_records(tmp_path / "fleet", n)
    db = store_at
    argv = [str(RACEWAVE), "score", str(tmp_path / "fleet"), "--bearing", "skf-6205", "--store", str(db)]
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _wait_for_rows(db, 5, proc)
    assert proc.poll() is None, "the batch finished before it could be killed"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    _check_integrity(db)
    before = _rows(db)
    assert 5 <= len(before) < n
    done = subprocess.run(argv, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert f"{len(before)} already in the store" in done.stdout
    _check_integrity(db)
    after = _rows(db)
    assert len(after) == n and len({r["content_sha256"] for r in after}) == n  # exactly once
    kept = {r["id"]: r for r in after}
    assert all(kept[r["id"]] == r for r in before)  # what was committed before the kill is untouched


@pytest.mark.skipif(not RACEWAVE.exists(), reason="console script not installed beside this interpreter")
def test_two_scorers_on_one_store(tmp_path, store_at):
    n = 12
    make_records(tmp_path / "fleet", n)
    db = store_at
    argv = [str(RACEWAVE), "score", str(tmp_path / "fleet"), "--bearing", "skf-6205", "--store", str(db)]
    procs = [subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for _ in range(2)]
    outs = [p.communicate(timeout=600) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], outs
    _check_integrity(db)
    rows = _rows(db)
    assert len(rows) == n and len({r["content_sha256"] for r in rows}) == n


def _comparable(rows):
    drop = {"id", "scored_at"}
    return sorted((tuple((k, v) for k, v in sorted(r.items()) if k not in drop) for r in rows))


def test_dask_local_cluster_gives_the_same_rows_as_local_processes(tmp_path):
    distributed = pytest.importorskip("distributed")
    make_records(tmp_path / "fleet", 6)
    items, _ = collect_items([tmp_path / "fleet"])
    with open_store(tmp_path / "local.sqlite") as store:
        s = score_batch(items, store, SETTINGS, workers=2)
        assert s.n_scored == 6
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        with open_store(tmp_path / "dask.sqlite") as store:
            s = score_batch(items, store, SETTINGS, scheduler=client)
            assert s.n_scored == 6
    a, b = _rows(tmp_path / "local.sqlite"), _rows(tmp_path / "dask.sqlite")
    assert _comparable(a) == _comparable(b)


def test_manifest_gives_asset_point_and_settings(tmp_path):
    from scipy.io import wavfile

    rec = read_record(DATA / "cwru_130_outer_007.npz")
    folder = tmp_path / "inbox"
    folder.mkdir()
    counts = np.round(rec.data[0, :24000] * 3276.8).astype(np.int16)  # 3276.8 counts per g
    wavfile.write(folder / "tm3_07.06.2024_0815.wav", int(rec.fs_hz), counts)
    write_npz(folder / "x.npz", rec.data[0, :24000], rec.fs_hz, units="g", rpm=1796.0)
    (folder / "manifest.csv").write_text("path,asset,point,sensitivity,rpm\n"
                                         "*.wav,loco-9,tm3-de,3276.8 counts/g,1796\n"
                                         "x.npz,loco-9,tm3-nde,,\n")
    items, _ = collect_items([folder])
    got = {Path(i.path).name: (i.asset, i.point, i.overrides) for i in items}
    assert got["tm3_07.06.2024_0815.wav"] == ("loco-9", "tm3-de", {"sensitivity": "3276.8 counts/g", "rpm": 1796.0})
    assert got["x.npz"][:2] == ("loco-9", "tm3-nde")
    with open_store(tmp_path / "s.sqlite") as store:
        s = score_batch(items, store, SETTINGS)
        assert s.n_scored == 2, s.failures
        rows = {Path(r["source"]).name: r for r in store.rows()}
    wav = rows["tm3_07.06.2024_0815.wav"]
    assert wav["units"] == "g" and wav["recorded_at"] == "2024-06-07T08:15:00"
    assert wav["rms"] == pytest.approx(rows["x.npz"]["rms"], rel=2e-3)  # the same signal, through the sensitivity


def test_code_version_covers_every_module_a_score_runs(tmp_path):
    """Incremental re-scoring keys on a hash of the analysis sources: every diagnostics module that scoring a
    record loads (in a fresh interpreter) must be in it, or a change there would leave stale scores."""
    import racewave.diagnostics.batch as batch

    probe = ("import sys; from racewave.diagnostics.batch import BatchSettings, score_batch; "
             "from racewave.diagnostics.store import open_store; "
             "from racewave.diagnostics.store.assets import collect_items; "
             f"items, _ = collect_items([{str(DATA / 'cwru_130_outer_007.npz')!r}]); "
             f"store = open_store({str(tmp_path / 's.sqlite')!r}); "
             "s = score_batch(items, store, BatchSettings(bearing='skf-6205')); store.close(); "
             "assert s.n_scored == 1, s; "
             "print('\\n'.join(m.__file__ for n, m in list(sys.modules.items()) "
             "if n.startswith('racewave.diagnostics') and getattr(m, '__file__', None)))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout
    root = Path(batch.__file__).resolve().parent
    hashed = set(batch._analysis_sources(root))
    loaded = {Path(f).resolve() for f in out.split()}
    presentation = ("report", "cli", "store", "parallel.py")
    analysis = {p for p in loaded if p.relative_to(root).parts[0] not in presentation}
    assert analysis and analysis <= hashed, sorted(str(p.relative_to(root)) for p in analysis - hashed)
    for rel in ("diagnosis/rules.py", "speed.py", "routes.py", "envelope/chain.py"):
        assert root / rel in hashed, rel
    assert not any(p.relative_to(root).parts[0] in presentation for p in hashed)


def _open_after(barrier, location, queue):
    barrier.wait()
    try:
        open_store(location).close()
        queue.put("ok")
    except BaseException as exc:  # noqa: BLE001 - reported to the parent
        queue.put(f"{type(exc).__name__}: {exc}")


def test_two_scorers_creating_a_new_store_at_the_same_moment_both_go_on(tmp_path, store_at):
    """Both create the table of an empty store at once; the loser's error is not a failure (PostgreSQL:
    'relation already exists' or a unique violation on pg_type, 9 of 20 rounds before; SQLite under load:
    'database is locked', its read snapshot gone stale under the winner's commit)."""
    import multiprocessing as mp
    import sqlalchemy as sa

    ctx = mp.get_context("fork")
    errors = []
    for i in range(10):
        location = store_at if "://" in store_at else str(tmp_path / f"new{i}.sqlite")
        barrier, queue = ctx.Barrier(2), ctx.Queue()
        procs = [ctx.Process(target=_open_after, args=(barrier, location, queue)) for _ in range(2)]
        for p in procs:
            p.start()
        for p in procs:
            p.join(timeout=120)
        errors += [m for m in (queue.get(timeout=5), queue.get(timeout=5)) if m != "ok"]
        engine = _engine(location)
        try:
            assert sa.inspect(engine).has_table("scores")
            if "://" in location:  # the next round starts from an empty database again
                with engine.begin() as conn:
                    conn.execute(sa.text("DROP TABLE scores"))
        finally:
            engine.dispose()
    assert errors == []


def test_a_missing_database_driver_names_the_extra(monkeypatch):
    """A PostgreSQL URL without its driver: one line naming the extra that installs it (not a traceback)."""
    from racewave.diagnostics.errors import MissingDependency

    monkeypatch.setitem(sys.modules, "psycopg", None)      # import psycopg now fails as if not installed
    with pytest.raises(MissingDependency, match=r"psycopg\[binary\].*pip install 'racewave\[postgresql\]'"):
        open_store("postgresql+psycopg://nobody@127.0.0.1:1/fleet")
