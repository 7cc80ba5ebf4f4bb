"""Perturbations of a record that field recordings bring about, for robustness checks of the diagnosis.

Each function takes a :class:`~diagnostics.record.Record` and returns a new one (the input is never changed):
its stored speed dropped (:func:`without_speed`), a drifting speed (:func:`drifting`), another sampling rate
(:func:`resampled`), a DC offset (:func:`with_offset`), strong discrete lines at defect frequencies
(:func:`with_lines`), a band-limited sensor (:func:`band_limited`), clipping (:func:`clipped`) and buffers
spliced out of order (:func:`spliced`). ``benchmarks/robustness.py`` prints how the verdicts of real
recordings fare under them; ``tests/validation/test_robustness.py`` asserts the properties on the fixtures.

Units: sampling rates and frequencies [Hz], levels in the record's unit; relative quantities [-].
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .record import Record
from .scoring import _HZ_KEYS, _RPM_KEYS

__all__ = ["without_speed", "drifting", "resampled", "with_offset", "with_lines", "band_limited", "clipped",
           "spliced"]


def without_speed(rec: Record) -> Record:
    """The record with every stored speed (the keys :func:`diagnostics.scoring.speed_from_metadata` reads)
    removed from its metadata."""
    return replace(rec, metadata={k: v for k, v in rec.metadata.items() if k not in _RPM_KEYS + _HZ_KEYS})


def drifting(rec: Record, depth=0.10, cycles=None) -> Record:
    """Time-warped so the speed drifts linearly from ``1 - depth`` to ``1 + depth`` [-] of the original over
    the record (or follows ``1 + depth·sin(2π·cycles·t/T)``), by cubic interpolation: the shaft, fault
    lines and resonances all move with it, as a resampled record does. The result is slightly shorter
    (the warped time stops at the record's end)."""
    from scipy.interpolate import CubicSpline

    x = np.asarray(rec.data, float)
    fs, n = rec.fs_hz, x.shape[-1]
    t = np.arange(n) / fs
    r = 1.0 + (depth * (2 * t / t[-1] - 1) if cycles is None else depth * np.sin(2 * np.pi * cycles * t / t[-1]))
    tau = np.concatenate([[0.0], np.cumsum(0.5 * (r[1:] + r[:-1])) / fs])
    tau = tau[tau <= t[-1]]
    y = CubicSpline(t, x, axis=-1)(tau)
    return replace(rec, data=y)


def resampled(rec: Record, fs_new) -> Record:
    """Resampled to ``fs_new`` [Hz] (polyphase, Kaiser window; the ratio rounded to a fraction with a
    denominator of at most 1000, and ``fs_hz`` set to the rate actually reached)."""
    from fractions import Fraction

    import scipy.signal as ss

    q = Fraction(fs_new / rec.fs_hz).limit_denominator(1000)
    y = ss.resample_poly(np.asarray(rec.data, float), q.numerator, q.denominator, axis=-1)
    return replace(rec, data=y, fs_hz=float(rec.fs_hz * q.numerator / q.denominator))


def with_offset(rec: Record, sigmas=3.0) -> Record:
    """A DC offset of ``sigmas`` [-] standard deviations added to every channel."""
    x = np.asarray(rec.data, float)
    return replace(rec, data=x + sigmas * x.std(axis=-1, keepdims=True))


def with_lines(rec: Record, bearing, shaft_hz, families=("bpfo_hz", "bpfi_hz"), factor=3.0) -> Record:
    """Strong discrete lines of amplitude ``factor`` × the channel's r.m.s. each, exactly at the defect
    frequencies ``families`` (fields of :class:`~diagnostics.kinematics.BearingFrequencies`) of ``bearing``
    at ``shaft_hz`` [Hz]; the ``i``-th line starts at phase ``i`` [rad]."""
    from .kinematics import get_bearing

    fr = get_bearing(bearing).frequencies(shaft_hz)
    x = np.asarray(rec.data, float)
    t = np.arange(x.shape[-1]) / rec.fs_hz
    add = sum(np.sin(2 * np.pi * getattr(fr, fam) * t + i) for i, fam in enumerate(families))
    return replace(rec, data=x + factor * x.std(axis=-1, keepdims=True) * add)


def band_limited(rec: Record, cutoff_hz=5000.0, fs_new=25_600.0) -> Record:
    """A sensor with a 4-pole Butterworth low-pass at ``cutoff_hz`` [Hz], sampled at ``fs_new`` [Hz] (a record
    sampled faster keeps its rate)."""
    import scipy.signal as ss

    r = resampled(rec, fs_new) if rec.fs_hz < fs_new else rec
    sos = ss.butter(4, cutoff_hz, fs=r.fs_hz, output="sos")
    return replace(r, data=ss.sosfilt(sos, np.asarray(r.data, float), axis=-1))


def clipped(rec: Record, fraction=0.5) -> Record:
    """Clipped at ``fraction`` [-] of each channel's largest absolute sample."""
    x = np.asarray(rec.data, float)
    lim = fraction * np.abs(x).max(axis=-1, keepdims=True)
    return replace(rec, data=np.clip(x, -lim, lim))


def spliced(rec: Record, n_buffers=5) -> Record:
    """The record cut into ``n_buffers`` equal buffers put back in reverse order (a step at every splice)."""
    x = np.asarray(rec.data, float)
    parts = np.array_split(np.arange(x.shape[-1]), n_buffers)
    order = [parts[i] for i in (np.arange(n_buffers)[::-1])]
    return replace(rec, data=x[..., np.concatenate(order)])
