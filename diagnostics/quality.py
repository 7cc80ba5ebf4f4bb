"""Data-quality checks that bear on the envelope analysis, and the mending of what they find.

* **Discontinuities** (concatenated buffers, restarts of an acquisition): a step between two samples
  is a broadband impulse. It dominates the high-frequency, low-level bands of a kurtogram (spectral
  kurtosis of 60–100) and, repeated, puts lines at the buffer rate into every envelope spectrum. A
  step shows as an *isolated* outlier of the first difference ``d = diff(x)``: ``|d_i|`` above the
  Gaussian level ``z·σ`` (``σ = 1.4826·MAD(d)``, ``z`` the one-sided quantile of 1e-3 with a
  Bonferroni correction over the samples) *and* more than 8 times every other ``|d|`` within 8
  samples on either side. The impacts of a bearing fault ring a resonance, so their large differences
  come in trains of similar size and are never isolated. Smaller steps still dominate the prewhitened
  signal (whitening is their matched filter); those are found there and told from impacts by the raw
  signal's energy, which an impact raises and a splice does not (:func:`_whitened_steps`).
* **Dropouts**: runs of at least ``max(8, fs/1000)`` identical samples (a stalled converter, zero fill).
* **Clipping**: samples at the record's extreme values, when at least four of them sit exactly there
  (a continuous signal reaches its maximum once).

Mending (:func:`mend`): every discontinuity and dropout is cut out with raised-cosine ramps of
``max(16, fs/2000)`` samples on either side, so the analysis sees pieces of clean record separated by
short gaps of zeros instead of steps. A record whose findings cover more than 10 % of it is not usable.
"""
from __future__ import annotations

import numpy as np
from statistics import NormalDist  # inverse normal CDF without importing scipy.stats (start-up cost)

from .results import DataQuality

__all__ = ["check_quality", "mend"]

_ALPHA = 1e-3
_ISOLATION = 8.0
_NEIGHBOURS = 8
_UNUSABLE_FRACTION = 0.10


def _runs(mask):
    """(start, stop) index pairs of the True runs of a bool array."""
    if not mask.any():
        return np.zeros((0, 2), dtype=np.intp)
    d = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    return np.stack([np.flatnonzero(d == 1), np.flatnonzero(d == -1)], axis=1)


def _abs_differences(x, idx):
    """``|x[i+1] − x[i]|`` at the indices ``idx`` (the same numbers as ``np.abs(np.diff(x))[idx]``)."""
    return np.abs(x[idx + 1] - x[idx])


def _discontinuities(x, block=1 << 16):
    """Isolated steps: first differences beyond the false-alarm level ``z(α/n)·σ`` (σ from the differences' MAD)
    that exceed ``_ISOLATION`` times every other difference within ``_NEIGHBOURS`` samples.

    The differences are formed ``block`` samples at a time (no record-sized array beside the record): the MAD
    from at most 10^5 evenly spaced differences, the candidates block by block, their neighbours at the
    candidates only — the same numbers as on the whole array of differences.
    """
    n = x.size - 1
    if n < 4 * _NEIGHBOURS:
        return np.zeros(0, dtype=np.intp)
    step = max(1, n // 100_000)
    sub = x[1:n + 1:step] - x[0:n:step]  # every step-th difference (ample for a MAD)
    sigma = 1.4826 * float(np.median(np.abs(sub - np.median(sub))))
    if sigma <= 0:
        sigma = float(np.std(np.diff(x)))  # a mostly constant record: rare, the whole array is fine
    if sigma <= 0:
        return np.zeros(0, dtype=np.intp)
    level = float(-NormalDist().inv_cdf(_ALPHA / n)) * sigma
    cand = np.concatenate([np.flatnonzero(np.abs(np.diff(x[lo:min(n, lo + block) + 1])) > level) + lo
                           for lo in range(0, n, block)])  # n >= 32: at least one block
    if cand.size == 0:
        return cand
    # the _NEIGHBOURS differences on either side of each candidate (zero beyond the record)
    offsets = np.arange(-_NEIGHBOURS, _NEIGHBOURS + 1)
    at = cand[:, None] + offsets[None, :]
    inside = (at >= 0) & (at < n)
    win = np.where(inside, _abs_differences(x, np.clip(at, 0, n - 1)), 0.0)
    around = np.maximum(win[:, :_NEIGHBOURS].max(axis=1), win[:, _NEIGHBOURS + 1:].max(axis=1))
    return (cand[_abs_differences(x, cand) > _ISOLATION * around] + 1).astype(np.intp)  # step between i, i + 1


def _whitened_steps(x, fs, y, mean=0.0):
    """Steps too small to see in the raw differences but not in the prewhitened signal ``y``.

    Whitening is the matched filter of a step in coloured noise: a step (spectrum ∝ 1/f) becomes an
    isolated impulse that dominates the bands where the machine has little energy. An impact does too,
    but it then rings the structure: the raw signal's r.m.s. over the 2 ms after it exceeds that over
    the 2 ms before by more than 2, a splice leaves it unchanged. More than one candidate per second
    of record is a train of impacts, among which a splice cannot be told: none is flagged then (the
    raw-difference test still runs). The first and last 5 % are left out (whitening transients of the
    tapered ends).
    """
    n = y.size
    sigma = 1.4826 * float(np.median(np.abs(y[:: max(1, n // 100_000)])))
    if sigma <= 0:
        return np.zeros(0, dtype=np.intp)
    z = float(-NormalDist().inv_cdf(_ALPHA / n))
    cand = np.flatnonzero(np.abs(y) > z * sigma)
    if cand.size == 0:
        return cand
    edge = int(0.05 * n)  # whitening puts transients at the tapered ends (diagnostics.envelope): not steps
    cand = cand[(cand >= edge) & (cand < n - edge)]
    if cand.size == 0:
        return cand
    keep = [cand[0]]
    m = max(8, int(round(0.002 * fs)))
    for i in cand[1:]:
        if i - keep[-1] > m:
            keep.append(i)
    if len(keep) > n / fs + 1:  # a train of impacts: whitened steps cannot be told from it
        return np.zeros(0, dtype=np.intp)
    out = []
    for i in keep:
        if i < m or i + m > n:
            continue
        before = float(np.sqrt(np.mean((x[i - m:i] - mean) ** 2)))
        after = float(np.sqrt(np.mean((x[i:i + m] - mean) ** 2)))
        if after <= 2.0 * before:
            out.append(int(i))
    return np.asarray(out, dtype=np.intp)


def check_quality(x, fs, prewhitened=None) -> tuple[DataQuality, list]:
    """Findings on one channel and the sample intervals to cut out (module docstring).

    Parameters
    ----------
    x : ndarray, 1-D
        Signal [U], finite.
    fs : float
        Sampling rate [Hz].
    prewhitened : ndarray, optional
        The cepstrally prewhitened record (same length): finds the steps that whitening would raise
        (:func:`_whitened_steps`).

    Returns
    -------
    (DataQuality, list of (int, int))
        The findings, and the ``[start, stop)`` sample intervals :func:`mend` cuts out.
    """
    a = np.asarray(x, dtype=float)
    n = a.size
    findings, cuts = [], []
    steps = _discontinuities(a)
    if prewhitened is not None:
        steps = np.union1d(steps, _whitened_steps(a, fs, np.asarray(prewhitened, dtype=float), mean=a.mean()))
    min_run = max(8, int(round(fs / 1000.0)))
    same = np.zeros(n, dtype=bool)
    same[1:] = a[1:] == a[:-1]
    runs = _runs(same)
    drops = [(int(s) - 1, int(e)) for s, e in runs if e - s + 1 >= min_run]
    if drops and len(drops) == 1 and drops[0][0] <= 0 and drops[0][1] >= n:
        drops = []  # a constant record: nothing to mend (and nothing to analyse)
    hi, lo = a.max(), a.min()
    at_ext = int(np.count_nonzero(a == hi) + np.count_nonzero(a == lo)) if hi > lo else 0
    clipped = at_ext / n if at_ext >= 4 else 0.0
    ramp = max(16, int(round(fs / 2000.0)))
    if steps.size:
        findings.append(f"{steps.size} discontinuit{'y' if steps.size == 1 else 'ies'} (steps between samples, e.g. "
                        f"concatenated buffers) at {', '.join(f'{s / fs:.3f}' for s in steps[:5])}"
                        f"{' ...' if steps.size > 5 else ''} s; cut out for the analysis")
        cuts.extend((max(0, int(s) - ramp), min(n, int(s) + ramp)) for s in steps)
    if drops:
        findings.append(f"{len(drops)} dropout{'s' if len(drops) > 1 else ''} (runs of >= {min_run} identical samples), "
                        f"{sum(e - s for s, e in drops) / fs:.3g} s in all; cut out for the analysis")
        cuts.extend((max(0, s - ramp), min(n, e + ramp)) for s, e in drops)
    if clipped > 0:
        findings.append(f"{100 * clipped:.2g} % of the samples sit at the extreme values (clipping): impacts are "
                        "flattened and the envelope spectra understated")
    cut_total = sum(e - s for s, e in _merge(cuts))
    usable = cut_total <= _UNUSABLE_FRACTION * n
    if not usable:
        findings.append(f"the findings cover {100 * cut_total / n:.0f} % of the record: not usable for a diagnosis")
    segments = _segments(_merge(cuts), n)
    q = DataQuality(ok=not findings, discontinuities_s=tuple(float(s / fs) for s in steps),
                    dropouts_s=tuple((float(s / fs), float(e / fs)) for s, e in drops), clipped_fraction=float(clipped),
                    segments_s=tuple((float(s / fs), float(e / fs)) for s, e in segments), findings=tuple(findings))
    return q, (_merge(cuts) if usable else None)


def _merge(cuts):
    out = []
    for s, e in sorted(cuts):
        if out and s <= out[-1][1]:
            out[-1] = (out[-1][0], max(out[-1][1], e))
        else:
            out.append((s, e))
    return out


def _segments(cuts, n):
    segs, start = [], 0
    for s, e in cuts:
        if s > start:
            segs.append((start, s))
        start = max(start, e)
    if start < n:
        segs.append((start, n))
    return segs


def mend(x, cuts, fs):
    """``x`` with each ``[start, stop)`` of ``cuts`` set to zero behind raised-cosine ramps (module docstring)."""
    if not cuts:
        return x
    a = np.array(x, dtype=float)
    a -= a.mean()
    ramp = max(16, int(round(fs / 2000.0)))
    w = np.ones(a.size)
    r = 0.5 - 0.5 * np.cos(np.pi * (np.arange(ramp) + 0.5) / ramp)
    for s, e in cuts:
        w[s:e] = 0.0
        lo = max(0, s - ramp)
        w[lo:s] = np.minimum(w[lo:s], r[::-1][ramp - (s - lo):])
        hi = min(a.size, e + ramp)
        w[e:hi] = np.minimum(w[e:hi], r[: hi - e])
    return a * w

