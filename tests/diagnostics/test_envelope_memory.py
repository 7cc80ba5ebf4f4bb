"""The envelope chain's memory-bounded implementation against the plain one it replaced.

The squared envelope spectrum (SES) is computed in single precision over the envelope block's own
memory (diagnostics.envelope.ses._ses_from_spec); the reference below is the double-precision chain written
out plainly (band-pass by FFT, analytic signal, squared envelope, Hann window, FFT). Both must give the
same harmonic lines, to a few parts in a million of their amplitudes and the same significance, on real
recordings (CWRU, MFPT crops in tests/data) and on a synthetic outer-race record.
"""
import math
import tracemalloc

import numpy as np
import pytest
import scipy.fft as sfft

from racewave.diagnostics.envelope import band as env_band, ses as env_ses
from racewave.diagnostics.harmonics import harmonic_table
from racewave.diagnostics.io import read_record
from racewave.diagnostics.kinematics import get_bearing
from racewave.diagnostics.record import Record
from racewave.diagnostics.routes import prewhitened_signal, tapered_spectrum, usable_band
from racewave.diagnostics.scoring import score_record

from pathlib import Path
from _paths import DATA



def _reference_ses(spec, nfft, n, fs, lo, hi, max_hz):
    """The double-precision SES: band [lo, hi] of ``spec`` to baseband, |c|², Hann, rfft (plain numpy)."""
    df = fs / nfft
    k0 = max(int(math.floor(lo / df)), 1)
    k1 = min(int(math.ceil(hi / df)), spec.size - 1)
    m = k1 - k0 + 1
    length = sfft.next_fast_len(2 * m + 2, real=True)
    block = np.zeros(length, dtype=complex)
    block[:m] = spec[k0:k1 + 1]
    c = np.fft.ifft(block) * (2.0 * length / nfft)
    e2 = np.abs(c[: max(1, int(math.floor(length * n / nfft)))]) ** 2
    e2 = e2 - e2.mean()
    w = np.hanning(e2.size + 2)[1:-1]
    e2 = (e2 - np.sum(e2 * w) / w.sum()) * w
    rate = length * df
    ses = np.abs(np.fft.rfft(e2, n=length)) * 2.0 / w.sum()
    f = np.fft.rfftfreq(length, 1.0 / rate)
    keep = f <= min(hi - lo, max_hz, f[-1]) + 0.5 * (f[1] - f[0])
    return f[keep], ses[keep]


def _synthetic(seconds=4.0, fs=51_200.0, rpm=1771.4):
    rng = np.random.default_rng(7)
    n = int(seconds * fs)
    t = np.arange(n) / fs
    x = 0.05 * rng.standard_normal(n) + 0.02 * np.sin(2 * np.pi * rpm / 60 * t)
    bpfo = 7.0 * rpm / 60
    impacts = (np.floor(t * bpfo) != np.floor((t - 1 / fs) * bpfo)).astype(float)
    ring = np.exp(-np.arange(200) / 30.0) * np.sin(2 * np.pi * 3500 * np.arange(200) / fs)
    x += 0.3 * np.convolve(impacts, ring)[:n]
    return Record(x[None, :], fs, ["de_acc"], "g", "", {"rpm": rpm}, [])


CASES = [("cwru_130_outer_007.npz", "skf-6205"), ("cwru_105_inner_007.npz", "skf-6205"),
         ("cwru_97_normal.npz", "skf-6205"), ("mfpt_inner_vload_3.npz", None), ("synthetic", "hx-traction-motor-de")]


def _case(name, bearing):
    if name == "synthetic":
        return _synthetic(), bearing
    rec = read_record(DATA / name)
    if bearing is None:
        import csv

        rows = {r["file"]: r for r in csv.DictReader(open(DATA / "records.csv"))}
        bearing = rows[name]["bearing"]
    return rec, bearing


@pytest.mark.parametrize("name,bearing", CASES)
def test_single_precision_ses_gives_the_lines_of_the_double_precision_one(name, bearing):
    rec, bearing = _case(name, bearing)
    x = np.asarray(rec.data[0], dtype=float)
    fs = float(rec.fs_hz)
    geometry = get_bearing(bearing)
    shaft = float(rec.metadata["rpm"]) / 60.0
    n = x.size
    nfft = sfft.next_fast_len(n, real=True)
    spec = tapered_spectrum(x)
    top = usable_band(spec, fs, nfft)
    w, _ = prewhitened_signal(spec, n, fs, top)
    fr = geometry.frequencies(shaft)
    fmax = max(fr.bpfi_hz, fr.bpfo_hz, fr.two_bsf_hz)
    ses_top = min(6 * fmax + shaft, top, fs / 2)
    bands = [(0.0, top, ses_top), (0.25 * top, 0.75 * top, ses_top)]
    for source in (w, spec):
        for lo, hi, max_hz in bands:
            f_new, s_new = env_ses._ses_from_spec(source, nfft, n, fs, lo, hi, max_hz)
            f_ref, s_ref = _reference_ses(source, nfft, n, fs, lo, hi, max_hz)
            np.testing.assert_array_equal(f_new, f_ref)
            assert s_new.dtype == np.float64
            assert np.max(np.abs(s_new - s_ref)) <= 2e-6 * np.max(s_ref)
            t_new = harmonic_table({"ses": (f_new, s_new)}, geometry, shaft, n_harmonics=5, p_false=1e-4)
            t_ref = harmonic_table({"ses": (f_ref, s_ref)}, geometry, shaft, n_harmonics=5, p_false=1e-4)
            assert t_new["significant"].tolist() == t_ref["significant"].tolist()
            np.testing.assert_array_equal(t_new["found_hz"].to_numpy(), t_ref["found_hz"].to_numpy())
            np.testing.assert_allclose(t_new["prominence_db"].to_numpy(), t_ref["prominence_db"].to_numpy(),
                                       rtol=0, atol=1e-4)


def test_band_power_is_the_squared_envelope_to_the_last_bit():
    rec = _synthetic(2.0)
    x = rec.data[0]
    n = x.size
    nfft = sfft.next_fast_len(n, real=True)
    spec = tapered_spectrum(x)
    for lo, hi in ((0.0, 25_600.0), (2000.0, 6000.0)):
        c, _ = env_band._band_envelope(spec, nfft, n, rec.fs_hz, lo, hi)
        buf, valid, _ = env_band._band_power(spec, nfft, n, rec.fs_hz, lo, hi)
        np.testing.assert_array_equal(buf[:valid], c.real ** 2 + c.imag ** 2)
        assert not np.any(buf[valid:])


@pytest.mark.parametrize("m", [5, 1000, env_ses._CACHE_MAX + 12_345])
def test_hann_windows_computed_in_place_equal_numpy_s(m):
    want = np.hanning(m + 2)[1:-1]
    np.testing.assert_array_equal(env_ses._hann(m), want)
    np.testing.assert_array_equal(np.concatenate([w for _, _, w in env_ses._hann_pieces(m)]), want)


def test_scoring_a_long_record_holds_about_four_copies_of_it():
    """Peak of the arrays numpy allocates while scoring a 20 s record at 51.2 kHz (tracemalloc: the
    FFT library's own scratch is not counted), in units of the record's float64 size. The chain holds the
    record, its spectrum and its whitened spectrum, and one envelope block at a time: 4.2 copies; the
    chain before the memory work held 16."""
    rec = _synthetic(20.0)
    score_record(_synthetic(1.0), "hx-traction-motor-de")  # first-call caches (numba, catalogue) outside
    tracemalloc.start()
    try:
        res = score_record(rec, "hx-traction-motor-de")
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert res.n_samples == rec.data.shape[1]
    assert peak <= 5.0 * rec.data.nbytes, f"peak {peak / rec.data.nbytes:.2f} record sizes"
