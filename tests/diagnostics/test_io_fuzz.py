"""Damaged files at volume: seeded mutations (truncation, byte flips, zeroed blocks, junk, a flipped
exponent bit in a sample) of a real recording written in every format, scored through the CLI.

Each one is either scored (exit 0) or refused in one line naming the file (exit 2, no "internal
error"), and no numpy ``RuntimeWarning`` is emitted on the way. The fast tier runs a few dozen
mutations; the slow tier several hundred.
"""
from __future__ import annotations

import contextlib
import io
import warnings

import numpy as np
import pytest

from racewave.cli import main

from _formats import EXT, FORMATS, make

MUTATIONS = ("truncate", "flip", "zero_block", "junk_tail", "junk_insert", "exponent", "many_flips")


def mutate(raw: bytes, kind: str, rng: np.random.Generator) -> bytes:
    b = bytearray(raw)
    n = len(b)
    if kind == "truncate":
        return bytes(b[: int(rng.integers(1, n))])
    if kind == "flip":
        i = int(rng.integers(0, n))
        b[i] ^= int(rng.integers(1, 256))
    elif kind == "many_flips":
        for i in rng.integers(0, n, size=int(rng.integers(2, 40))):
            b[int(i)] ^= int(rng.integers(1, 256))
    elif kind == "zero_block":
        i = int(rng.integers(0, n))
        k = int(rng.integers(1, max(2, n // 8)))
        b[i:i + k] = bytes(len(b[i:i + k]))
    elif kind == "junk_tail":
        b += rng.integers(0, 256, size=int(rng.integers(1, 4096)), dtype=np.uint8).tobytes()
    elif kind == "junk_insert":
        i = int(rng.integers(0, n))
        b[i:i] = rng.integers(0, 256, size=int(rng.integers(1, 512)), dtype=np.uint8).tobytes()
    elif kind == "exponent":  # the top exponent bits of one float64/float32 sample in the back half
        i = int(rng.integers(n // 2, n - 1))
        b[i] |= 0x7F
    return bytes(b)


def score_cli(path):
    out, err = io.StringIO(), io.StringIO()
    argv = ["score", str(path), "--bearing", "skf-6205", "--rpm", "1797", "--json"]
    if path.suffix == ".mat":
        argv += ["--fs", "8000"]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = main(argv)
    numeric = [w for w in caught if issubclass(w.category, RuntimeWarning)]
    return rc, err.getvalue(), numeric


def _cases(n_per_format, seed0):
    return [(fmt, seed0 + k) for fmt in FORMATS for k in range(n_per_format)]


def _run(tmp_path, fmt, seed):
    rng = np.random.default_rng(seed)
    raw = make(fmt, tmp_path / f"src{EXT[fmt]}")
    kind = MUTATIONS[seed % len(MUTATIONS)]
    path = tmp_path / f"m{seed}-{kind}{EXT[fmt]}"
    path.write_bytes(mutate(raw, kind, rng))
    rc, err, numeric = score_cli(path)
    assert numeric == [], f"{fmt}/{kind}: numpy warnings {[str(w.message) for w in numeric]}"
    assert rc in (0, 2), (rc, err)
    if rc == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1, err
        assert "internal error" not in err, err
        assert path.name in err or "shaft" in err, err  # the file is named (speed checks name the option)
        for python_name in ("Traceback", "must be finite", "velocity_mm_s", "spectrum must"):
            assert python_name not in err, err


@pytest.mark.parametrize("fmt,seed", _cases(4, 0))
def test_mutated_file_scored_or_refused_in_one_line(tmp_path, fmt, seed):
    _run(tmp_path, fmt, seed)


@pytest.mark.slow
@pytest.mark.parametrize("fmt,seed", _cases(40, 1000))
def test_mutated_file_at_volume(tmp_path, fmt, seed):
    _run(tmp_path, fmt, seed)


def test_flipped_exponent_sample_is_named():
    """A sample of 1e308 (one flipped exponent bit) is caught before analysis, with channel and index."""
    from racewave.diagnostics.io import check_record
    from racewave.diagnostics.record import Record

    x = np.sin(np.arange(4000) / 5.0)
    x[1234] = 1e308
    f = check_record(Record(x[None, :], 8000.0, ["acc"], "g"))
    assert f[0].level == "error" and f[0].code == "overflow"
    assert "'acc'" in f[0].message and "sample 1234" in f[0].message
    x[1234] = 3e7  # finite, below overflow, 4e7 times the median level
    f = check_record(Record(x[None, :], 8000.0, ["acc"], "g"))
    assert f[0].code == "spike" and "sample 1234" in f[0].message
    x[1234] = 0.3
    x[77] = 1e-300
    f = check_record(Record(x[None, :], 8000.0, ["acc"], "g"))
    assert f[0].code == "denormal" and "sample 77" in f[0].message
    x[77] = 0.0
    assert [g for g in check_record(Record(x[None, :], 8000.0, ["acc"], "g")) if g.level == "error"] == []
