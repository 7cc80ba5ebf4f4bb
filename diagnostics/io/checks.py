"""Data-quality checks run on every record that :func:`diagnostics.io.read_record` returns.

Each check yields a :class:`Finding` with a level (``"error"`` or ``"warning"``), a short code and a
one-line message naming the channel and the numbers behind the finding:

==================  =======  ==============================================================
code                level    condition
==================  =======  ==============================================================
``nonfinite``       error    NaN or +-inf samples (``read_record(nan_policy="interpolate")``
                             repairs up to 1 % of a channel and reports a warning instead)
``fs``              error    sampling rate outside [100 Hz, 10 MHz] (implausible for vibration;
                             usually kHz given as Hz or a time column in ms read as s)
``too_short``       error    duration below ``min_duration_s`` (e.g. ``1/df`` for a spectral
                             resolution ``df``), or fewer than 16 samples
``overflow``        error    a sample of magnitude >= 1e12 in the record's units: beyond any
                             accelerometer or converter (|int32| < 2.2e9 counts), and large
                             enough that squares and spectra overflow float64 (a flipped
                             exponent bit gives 1e308)
``spike``           error    a sample >= 1e6 times the channel's median level (the median of
                             |x|; the 90th percentile when more than half the samples are 0):
                             120 dB above the signal, which no sensor chain resolves
``denormal``        error    non-zero samples below 1.2e-38 in magnitude (subnormal in the
                             float32 many files store, and far below any converter's step),
                             in a channel whose level is not itself that small: bit garbage
``constant``        error    every channel is constant (warning if only some are)
``few_levels``      warning  fewer than 16 distinct values in >= 1000 samples (dead sensor,
                             range far too coarse)
``clipping``        warning  flat tops: runs of >= 3 consecutive samples at the channel's
                             extreme value (or at the converter's full scale when known)
``duplicate``       warning  two channels with |correlation| > 0.999 (scaled copies)
==================  =======  ==============================================================
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: plausible sampling rates for vibration records [Hz]
FS_MIN_HZ = 100.0
FS_MAX_HZ = 10e6
#: |Pearson correlation| above which two channels are reported as scaled copies
DUPLICATE_CORRELATION = 0.999
#: minimum run length (samples) at an extreme value reported as clipping
CLIP_RUN = 3
#: largest fraction of a channel that nan_policy="interpolate" may repair
MAX_REPAIR_FRACTION = 0.01
#: magnitude no accelerometer record holds in any unit [record units]
OVERFLOW_LIMIT = 1e12
#: a sample this many times the channel's median level is a spike no sensor chain produces [-]
SPIKE_RATIO = 1e6
#: smallest normal float32 [record units]; non-zero samples below it are garbage bits
DENORMAL_LIMIT = float(np.finfo(np.float32).tiny)


_CHUNK = 1 << 16


def _first_and_count(x: np.ndarray, test) -> tuple[int, int]:
    """(index of the first sample where ``test(|x|)`` holds, how many do) of a 1-D array, computed in
    pieces of ``_CHUNK`` samples (no record-sized temporaries); ``(-1, 0)`` when none does."""
    first, count = -1, 0
    for s in range(0, x.size, _CHUNK):
        hit = test(np.abs(x[s:s + _CHUNK]))
        k = int(np.count_nonzero(hit))
        if k and first < 0:
            first = s + int(np.argmax(hit))
        count += k
    return first, count


def _magnitude_findings(x: np.ndarray, name: str) -> list:
    """Overflow-prone magnitudes, spikes far above the median level and denormal garbage in one
    finite 1-D channel; each message names the channel and the first offending sample. One copy of the
    channel (its magnitudes, for the median) is made and freed before the spike and denormal scans."""
    out = []
    i, n_big = _first_and_count(x, lambda a: a >= OVERFLOW_LIMIT)
    if n_big:
        out.append(Finding("error", "overflow",
                           f"channel {name!r}: {n_big} samples of magnitude >= "
                           f"{OVERFLOW_LIMIT:.0e} (first at sample {i}: {x[i]:.6g}); no accelerometer gives "
                           f"that: a damaged file or the wrong data type", name))
        return out
    a = np.abs(x)
    level = float(np.median(a, overwrite_input=True))  # partitions the copy in place: the same median
    if level == 0.0:
        level = float(np.percentile(a, 90, overwrite_input=True))
    del a
    if level > 0.0:
        i, n_spike = _first_and_count(x, lambda a: a >= SPIKE_RATIO * level)
        if n_spike:
            out.append(Finding("error", "spike",
                               f"channel {name!r}: {n_spike} samples >= {SPIKE_RATIO:.0e} times "
                               f"the channel's median level {level:.3g} (first at sample {i}: {x[i]:.6g}); "
                               f"a damaged file?", name))
    if level >= 1e6 * DENORMAL_LIMIT:
        i, n_tiny = _first_and_count(x, lambda a: (a > 0.0) & (a < DENORMAL_LIMIT))
        if n_tiny:
            out.append(Finding("error", "denormal",
                               f"channel {name!r}: {n_tiny} non-zero samples below "
                               f"{DENORMAL_LIMIT:.2g} in magnitude (first at sample {i}: {x[i]:.3g}) in a signal "
                               f"of level {level:.3g}: garbage bits, a damaged file?", name))
    return out


@dataclass(frozen=True)
class Finding:
    """One data-quality finding."""

    level: str  # "error" | "warning"
    code: str
    message: str
    channel: str | None = None

    def __str__(self) -> str:
        return f"{self.code}: {self.message}"


def _runs_at(mask: np.ndarray) -> tuple[int, int]:
    """(number of runs of True of length >= CLIP_RUN, samples in those runs)."""
    if not mask.any():
        return 0, 0
    padded = np.concatenate(([False], mask, [False])).astype(np.int8)
    edges = np.flatnonzero(np.diff(padded))
    lengths = edges[1::2] - edges[::2]
    long = lengths[lengths >= CLIP_RUN]
    return int(long.size), int(long.sum())


def _count_near(x: np.ndarray, value: float, tol: float, chunk: int = 1 << 16) -> int:
    """``count_nonzero(abs(x - value) <= tol)`` in pieces (no record-sized temporaries)."""
    return sum(int(np.count_nonzero(np.abs(x[s:s + chunk] - value) <= tol)) for s in range(0, x.size, chunk))


def _check_clipping(x: np.ndarray, name: str, full_scale) -> list:
    """Flat tops: runs of >= CLIP_RUN samples at an extreme value that also *pile up* there.

    A quantised but unclipped smooth signal dwells longest at its top level too (a sine spends
    sqrt(1/2) : sqrt(3/2) - sqrt(1/2) = 1.37 : 1 of its time at the top level versus the next one),
    so a run alone is not clipping; a clipped signal holds many times more samples at the rail than
    one quantisation step inside it. Reported when the rail holds >= 3x the next level's samples.
    """
    out = []
    hi, lo = float(np.max(x)), float(np.min(x))
    span = hi - lo
    if span <= 0:
        return out
    tol = 1e-9 * span
    levels = np.unique(x[: min(x.size, 200_000)])
    steps = np.diff(levels)
    steps = steps[steps > tol]
    q = float(steps.min()) if steps.size else span
    for side, value in (("upper", hi), ("lower", lo)):
        mask = (x >= value - tol) if side == "upper" else (x <= value + tol)
        n_runs, n_samples = _runs_at(mask)
        if not n_runs:
            continue
        inward = value - q if side == "upper" else value + q
        n_rail = int(np.count_nonzero(mask))
        n_next = _count_near(x, inward, 0.5 * q)
        if n_rail >= 3 * max(n_next, 1):
            out.append(Finding("warning", "clipping",
                               f"channel {name!r}: {n_samples} samples in {n_runs} flat runs at the {side} "
                               f"extreme {value:.6g} (clipped signal?)", name))
    if full_scale is not None:
        lo_fs, hi_fs = full_scale
        n_fs = int(np.count_nonzero((x >= hi_fs) | (x <= lo_fs)))
        if n_fs:
            out.append(Finding("warning", "clipping",
                               f"channel {name!r}: {n_fs} samples at the converter's full scale "
                               f"[{lo_fs:.6g}, {hi_fs:.6g}]", name))
    return out


def check_record(record, *, min_duration_s=None, full_scale=None, max_corr_samples=1_000_000) -> list:
    """Data-quality findings for ``record`` (a :class:`diagnostics.record.Record`).

    Parameters
    ----------
    record : Record
    min_duration_s : float, optional
        Shortest acceptable duration [s], e.g. ``1/df`` for a wanted spectral resolution ``df`` [Hz].
    full_scale : (float, float), optional
        Converter limits in the record's units; samples at or beyond them are reported as clipping.
    max_corr_samples : int
        Samples used to compute channel correlations (the head of the record).

    Returns
    -------
    list[Finding]
        Errors first, then warnings; empty when the record is clean.
    """
    findings = []
    data = np.asarray(record.data)
    names = [str(c) for c in record.channels]
    fs = float(record.fs_hz)
    if not np.isfinite(fs) or fs < FS_MIN_HZ or fs > FS_MAX_HZ:
        hint = " (kHz given as Hz?)" if 0 < fs < FS_MIN_HZ else ""
        findings.append(Finding("error", "fs", f"fs_hz must be in [{FS_MIN_HZ:g}, {FS_MAX_HZ:g}] Hz for a "
                                f"vibration record, got {fs:g}{hint}"))
    n = data.shape[-1] if data.ndim else 0
    if n < 16:
        findings.append(Finding("error", "too_short", f"record has {n} samples; at least 16 are needed"))
    elif min_duration_s is not None and np.isfinite(fs) and fs > 0 and n / fs < float(min_duration_s):
        findings.append(Finding("error", "too_short",
                                f"record lasts {n / fs:.6g} s, shorter than the {float(min_duration_s):.6g} s "
                                f"needed for a resolution of {1.0 / float(min_duration_s):.6g} Hz"))
    finite_rows = []
    constant = []
    for i, name in enumerate(names):
        x = data[i]
        first, n_bad = _first_and_count(x, lambda a: ~np.isfinite(a))
        if n_bad:
            findings.append(Finding("error", "nonfinite",
                                    f"channel {name!r}: {n_bad} of {x.size} samples are NaN or inf "
                                    f"(first at sample {first})", name))
            continue
        if x.size == 0:
            continue
        magnitude = _magnitude_findings(x, name)
        findings.extend(magnitude)
        if magnitude:
            continue
        finite_rows.append(i)
        hi, lo = float(np.max(x)), float(np.min(x))  # |x|.max() without a copy of the channel
        if hi - lo <= 1e-12 * max(1.0, abs(hi), abs(lo)):
            constant.append(name)
            continue
        if x.size >= 1000:
            k = np.unique(x[: min(x.size, 200_000)]).size
            if k < 16:
                findings.append(Finding("warning", "few_levels",
                                        f"channel {name!r} takes only {k} distinct values (dead sensor or "
                                        f"range far too coarse?)", name))
        findings.extend(_check_clipping(x, name, full_scale))
    if constant:
        level = "error" if len(constant) == len(names) else "warning"
        findings.append(Finding(level, "constant", f"constant (flat) channel(s): {', '.join(map(repr, constant))}",
                                constant[0]))
    live = [i for i in finite_rows if names[i] not in constant]
    if len(live) > 1 and n >= 16:
        m = min(n, int(max_corr_samples))
        block = data[live, :m].astype(np.float64)
        block = block - block.mean(axis=1, keepdims=True)
        norm = np.sqrt(np.sum(block * block, axis=1))
        corr = (block @ block.T) / np.outer(norm, norm)
        for a in range(len(live)):
            for b in range(a + 1, len(live)):
                if abs(corr[a, b]) > DUPLICATE_CORRELATION:
                    na, nb = names[live[a]], names[live[b]]
                    findings.append(Finding("warning", "duplicate",
                                            f"channels {na!r} and {nb!r} are scaled copies "
                                            f"(correlation {corr[a, b]:+.5f})", nb))
    findings.sort(key=lambda f: 0 if f.level == "error" else 1)
    return findings


def repair_nonfinite(x: np.ndarray, name: str):
    """Replace NaN/inf in the 1-D array ``x`` by linear interpolation between finite neighbours.

    Returns ``(repaired, n_repaired)``; raises :class:`InputError` when more than
    ``MAX_REPAIR_FRACTION`` of the channel is non-finite (a repair would invent the signal).
    """
    from racewave.diagnostics.errors import InputError

    bad = ~np.isfinite(x)
    n_bad = int(np.count_nonzero(bad))
    if n_bad == 0:
        return x, 0
    if n_bad > MAX_REPAIR_FRACTION * x.size or n_bad == x.size:
        raise InputError(f"channel {name!r}: {n_bad} of {x.size} samples are NaN or inf, more than the "
                         f"{MAX_REPAIR_FRACTION:.0%} nan_policy='interpolate' may repair")
    idx = np.arange(x.size)
    out = x.copy()
    out[bad] = np.interp(idx[bad], idx[~bad], x[~bad])
    return out, n_bad
