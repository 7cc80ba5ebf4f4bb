"""Step (discontinuity) detection of the data-quality check: the block-wise differences give the numbers of the
whole array, a planted step is found where it is, and white noise gives none at the false-alarm level."""
from statistics import NormalDist

import numpy as np
import pytest

from racewave.diagnostics import quality


def _whole_array_steps(x):
    """The definition on the whole array of first differences (the oracle)."""
    d = np.diff(x)
    n = d.size
    sub = d[:: max(1, n // 100_000)]
    sigma = 1.4826 * float(np.median(np.abs(sub - np.median(sub))))
    if sigma <= 0:
        sigma = float(np.std(d))
    if sigma <= 0:
        return np.zeros(0, dtype=np.intp)
    ad = np.abs(d)
    cand = np.flatnonzero(ad > -NormalDist().inv_cdf(quality._ALPHA / n) * sigma)
    k = quality._NEIGHBOURS
    keep = [i for i in cand
            if ad[i] > quality._ISOLATION * max(ad[max(0, i - k):i].max(initial=0.0), ad[i + 1:i + k + 1].max(initial=0.0))]
    return np.asarray(keep, dtype=np.intp) + 1


@pytest.mark.parametrize("seed", range(12))
def test_block_wise_steps_equal_the_whole_array_definition(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(100, 300_000))
    x = np.cumsum(rng.standard_normal(n)) if seed % 3 == 0 else rng.standard_normal(n)
    for at in rng.integers(0, n, int(rng.integers(0, 5))):
        x[at:] += rng.choice([-1.0, 1.0]) * rng.uniform(5.0, 40.0)
    if seed % 4 == 1:
        x = np.round(x)                          # quantised: many equal differences
    for block in (7, 1000, 1 << 16):
        assert np.array_equal(quality._discontinuities(x, block=block), _whole_array_steps(x))


def test_a_planted_step_is_found_and_white_noise_gives_none():
    rng = np.random.default_rng(5)
    assert quality._discontinuities(rng.standard_normal(1_000_000)).size == 0   # P(any false step) < 1e-3
    t = np.arange(1_000_000) / 10_000.0                    # a smooth 5 Hz signal at 10 kHz with a little noise
    x = np.sin(2 * np.pi * 5.0 * t) + 1e-3 * rng.standard_normal(t.size)
    x[612_345:] += 0.5                                     # a splice: 0.5 against differences of at most ~0.008
    assert quality._discontinuities(x).tolist() == [612_345]
