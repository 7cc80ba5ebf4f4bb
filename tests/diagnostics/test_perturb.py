"""The record perturbations of racewave.diagnostics.perturb do what they say, measured on synthetic
signals whose answer is known in closed form (tone frequencies, the digital Butterworth gain, sample
multisets)."""
import numpy as np
import pytest
import scipy.signal as ss

from racewave.diagnostics import perturb
from racewave.diagnostics.kinematics import get_bearing
from racewave.diagnostics.record import Record
from racewave.diagnostics.scoring import speed_from_metadata
from racewave.diagnostics.spectra import amplitude_spectrum

FS = 20_000.0


def _record(x, fs=FS, **metadata):
    return Record(data=np.atleast_2d(np.asarray(x, float)), fs_hz=fs, units="g", channels=["acc"],
                  metadata={"rpm": 1500.0, "load": "2 hp", **metadata})


def _tone(f_hz, seconds=2.0, fs=FS, amp=1.0):
    t = np.arange(int(seconds * fs)) / fs
    return amp * np.sin(2 * np.pi * f_hz * t)


def _peak_hz(x, fs):
    f, a = amplitude_spectrum(x, fs)
    return f[int(np.argmax(a))], float(a.max())


def test_without_speed_drops_every_speed_key_and_keeps_the_rest():
    rec = _record(_tone(100.0), shaft_hz=25.0, speed_hz=25.0)
    out = perturb.without_speed(rec)
    assert speed_from_metadata(rec.metadata) == pytest.approx(25.0)
    assert speed_from_metadata(out.metadata) is None
    assert out.metadata == {"load": "2 hp"}
    assert rec.metadata["rpm"] == 1500.0  # the input is not changed


def test_drifting_sweeps_a_tone_from_0_9_to_1_1_of_its_frequency():
    f0 = 500.0
    out = perturb.drifting(_record(_tone(f0, seconds=4.0)))
    y = np.asarray(out.data[0])
    inst = np.diff(np.unwrap(np.angle(ss.hilbert(y)))) * FS / (2 * np.pi)  # instantaneous frequency [Hz]
    n = y.size
    for u in (0.25, 0.5, 0.75):  # the speed ratio at time u·T is 1 + 0.1 (2u - 1)
        i = int(u * n)
        got = np.median(inst[i - 200:i + 200])
        assert got == pytest.approx(f0 * (1 + 0.1 * (2 * u - 1)), rel=0.005)
    assert 0.99 * 4.0 * FS < n <= 4.0 * FS  # the mean speed ratio is 1: about the same length


def test_resampled_keeps_frequencies_and_duration():
    rec = _record(_tone(1234.0))
    out = perturb.resampled(rec, 51_200.0)
    assert out.fs_hz == pytest.approx(51_200.0)
    assert out.data.shape[-1] == pytest.approx(rec.data.shape[-1] * 51_200.0 / FS, abs=1)
    f, a = _peak_hz(out.data[0], out.fs_hz)
    assert f == pytest.approx(1234.0, abs=0.5) and a == pytest.approx(1.0, rel=0.02)


def test_with_offset_adds_three_standard_deviations():
    x = np.random.default_rng(1).standard_normal(10_000) * 0.3 + 0.1
    out = np.asarray(perturb.with_offset(_record(x)).data[0])
    assert out.mean() - x.mean() == pytest.approx(3 * x.std(), rel=1e-12)
    assert out.std() == pytest.approx(x.std(), rel=1e-12)


def test_with_lines_puts_lines_of_three_rms_at_the_defect_frequencies():
    x = 0.2 * np.random.default_rng(2).standard_normal(int(2 * FS))
    out = np.asarray(perturb.with_lines(_record(x), "skf-6205", 25.0).data[0])
    fr = get_bearing("skf-6205").frequencies(25.0)
    f, a = amplitude_spectrum(out, FS)
    for line in (fr.bpfo_hz, fr.bpfi_hz):
        near = np.abs(f - line) < 3.0
        assert a[near].max() == pytest.approx(3 * x.std(), rel=0.05)  # Hann, coherent gain corrected


def test_band_limited_is_a_four_pole_butterworth_at_the_new_rate():
    fs_new, cutoff = 25_600.0, 5000.0
    out = perturb.band_limited(_record(_tone(1000.0) + _tone(8000.0)), cutoff_hz=cutoff, fs_new=fs_new)
    assert out.fs_hz == pytest.approx(fs_new)
    y = np.asarray(out.data[0])[int(0.1 * fs_new):]  # past the filter's start-up
    f, a = amplitude_spectrum(y, out.fs_hz)
    # |H| of the digital 4-pole Butterworth (bilinear transform: frequencies prewarped by tan(pi f / fs))
    warp = lambda hz: np.tan(np.pi * hz / fs_new)  # noqa: E731
    gain = lambda hz: 1.0 / np.sqrt(1.0 + (warp(hz) / warp(cutoff)) ** 8)  # noqa: E731
    for hz in (1000.0, 8000.0):
        assert a[np.abs(f - hz) < 3.0].max() == pytest.approx(gain(hz), rel=0.03)


def test_clipped_at_half_the_peak():
    x = _tone(50.0) * np.linspace(0.2, 1.0, int(2 * FS))
    out = np.asarray(perturb.clipped(_record(x)).data[0])
    assert np.abs(out).max() == pytest.approx(0.5 * np.abs(x).max())
    small = np.abs(x) < 0.5 * np.abs(x).max()
    np.testing.assert_array_equal(out[small], x[small])


def test_spliced_reverses_the_buffers_and_keeps_every_sample():
    x = np.arange(103, dtype=float)
    out = np.asarray(perturb.spliced(_record(x), n_buffers=5).data[0])
    parts = np.array_split(x, 5)
    np.testing.assert_array_equal(out, np.concatenate(parts[::-1]))
    np.testing.assert_array_equal(np.sort(out), x)
