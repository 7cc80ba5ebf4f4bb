"""Truncated or damaged files of every format give one-line InputErrors (or a valid record), never
another exception: files cut at any length and with flipped bytes."""
import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from racewave.diagnostics.errors import InputError  # SchemaError is one too
from racewave.diagnostics.io import read_record
from _formats import EXT, FORMATS, FS, X, make



def read_or_input_error(path):
    try:
        rec = read_record(path, fs=FS if path.suffix == ".mat" else None)
    except InputError as exc:
        msg = str(exc)
        assert msg and "\n" not in msg and path.name in msg
        return None
    assert rec.data.ndim == 2 and np.isfinite(rec.data).all()
    return rec


@pytest.mark.parametrize("fmt", FORMATS)
def test_intact_file_reads(tmp_path, fmt):
    make(fmt, tmp_path / f"r{EXT[fmt]}")
    rec = read_record(tmp_path / f"r{EXT[fmt]}", fs=FS if EXT[fmt] == ".mat" and fmt != "mat5z" else None)
    assert rec.fs_hz == pytest.approx(20000.0 if fmt == "racewave" else FS, rel=1e-5)
    json.dumps(rec.metadata)  # plain Python values only: `racewave score --json` may print them
    json.dumps(rec.warnings)


@pytest.mark.parametrize("fmt", FORMATS)
def test_half_file_is_an_input_error(tmp_path, fmt):
    raw = make(fmt, tmp_path / f"full{EXT[fmt]}")
    cut = tmp_path / f"half{EXT[fmt]}"
    cut.write_bytes(raw[: len(raw) // 2])
    if fmt == "csv":  # a text table cut in half is a shorter table, its broken last line dropped
        rec = read_record(cut)
        assert 700 < rec.n_samples < 1500 and any("truncated" in w for w in rec.warnings)
        np.testing.assert_allclose(rec.data[0], X[: rec.n_samples], atol=5.1e-7)  # no half-number kept
        return
    with pytest.raises(InputError) as info:
        read_record(cut, fs=FS)
    assert "\n" not in str(info.value) and cut.name in str(info.value)


@pytest.mark.parametrize("fmt", FORMATS)
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(frac=st.floats(0.0, 0.999), flips=st.lists(st.tuples(st.floats(0, 0.999), st.integers(1, 255)), max_size=3))
def test_cut_or_damaged_anywhere(tmp_path, fmt, frac, flips):
    raw = bytearray(make(fmt, tmp_path / f"src{EXT[fmt]}"))
    for where, xor in flips:
        raw[int(where * len(raw))] ^= xor
    path = tmp_path / f"bad{EXT[fmt]}"
    path.write_bytes(bytes(raw[: max(1, int(frac * len(raw)))]))
    read_or_input_error(path)
