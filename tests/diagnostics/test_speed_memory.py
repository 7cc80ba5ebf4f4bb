"""Memory of the tacholess speed ramp and of the data checks on long records, and the exactness of the
band-limited transform the ramp search now uses instead of the record's whole spectrum."""
import tracemalloc

import numpy as np
import pytest
import scipy.fft as sfft

from racewave.diagnostics import speed as sp
from racewave.diagnostics.io.checks import check_record
from racewave.diagnostics.record import Record


@pytest.mark.parametrize("n, keep", [(3_072_000 // 16, 9_601), (240_000, 20_001), (100_003, 3_000), (4_096, 2_049)])
def test_low_band_is_the_head_of_the_records_spectrum(n, keep):
    """Polyphase components (n with a divisor <= 16 whose components hold ``keep`` bins) or the whole
    spectrum (a prime n, or keep = every bin): the first ``keep`` bins of rfft(x - mean), bin 0 zero."""
    x = np.random.default_rng(n).standard_normal(n) + 0.3
    ref = sfft.rfft(x - x.mean())[:keep]
    band = sp._low_band(x, keep)
    assert band.shape == (keep,) and band[0] == 0
    assert np.max(np.abs(band[1:] - ref[1:])) < 1e-12 * np.max(np.abs(ref))


def test_ramp_angle_and_speed_are_the_integral_pair():
    fit = sp.RampFit(shaft_hz=25.0, slope=0.2, z=10.0, z_critical=5.0, n_slopes=100, n_samples=20_001, fs_hz=1000.0)
    t = np.arange(fit.n_samples) / fit.fs_hz
    speed, angle = fit.speed_hz, fit.angle
    assert speed[0] == pytest.approx(25.0 * 0.9) and speed[-1] == pytest.approx(25.0 * 1.1)
    assert angle[0] == 0.0 and angle[-1] == pytest.approx(2 * np.pi * 25.0 * t[-1], rel=1e-12)  # mean speed x T
    trapezoid = np.concatenate(([0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(t)))) * 2 * np.pi
    assert np.max(np.abs(angle - trapezoid)) < 1e-9 * angle[-1]  # a linear speed: the trapezoid rule is exact


def _peak_beyond(fn):
    tracemalloc.start()
    try:
        base = tracemalloc.get_traced_memory()[0]
        tracemalloc.reset_peak()
        out = fn()
        return out, tracemalloc.get_traced_memory()[1] - base
    finally:
        tracemalloc.stop()


def test_ramp_search_and_checks_hold_at_most_about_one_copy_of_a_long_record():
    """20 s at 51.2 kHz: the ramp search held the record's spectrum and a mean-free copy (3.1 record
    sizes); now the shaft band only (measured 1.0: the comb search's own work arrays). The data checks made
    |x| and a copy of it for the median (2.2); now one copy."""
    fs, n = 51_200.0, 1_024_000
    rng = np.random.default_rng(3)
    t = np.arange(n) / fs
    x = 0.05 * rng.standard_normal(n) + 0.01 * np.sin(2 * np.pi * 25.0 * t * (1 + 0.05 * t / t[-1]))
    size = x.nbytes
    fit, peak = _peak_beyond(lambda: sp.estimate_speed_ramp(x, fs, 25.0))
    assert peak < 1.5 * size, peak / size
    assert isinstance(fit.slope, float)
    rec = Record(x[None, :], fs, ["acc"], "g", "synthetic", {}, [])
    findings, peak = _peak_beyond(lambda: check_record(rec))
    assert not [f for f in findings if f.level == "error"]
    assert peak < 1.3 * size, peak / size
