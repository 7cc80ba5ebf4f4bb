"""Robustness properties of the rule-based diagnosis (not figures: benchmarks/robustness.py prints those).

Records: 2 s crops of CWRU drive-end recordings (tests/data; CWRU Bearing Data Center) and synthetic
signals. The perturbations are those of :mod:`racewave.diagnostics.perturb` (benchmarks/robustness.py uses
them too): a wrong nominal speed, a drifting speed, other sampling rates, a DC offset, strong lines at the
defect frequencies of a healthy record, a mildly impulsive healthy machine, a band-limited sensor, clipping,
spliced buffers.
"""
import numpy as np
import pytest

from racewave.diagnostics import perturb
from racewave.diagnostics.io import read_record
from racewave.diagnostics.kinematics import get_bearing
from racewave.diagnostics.record import Record
from racewave.diagnostics.scoring import score_record
from _paths import DATA

BEARING = "skf-6205"
RACES = {"cwru_105_inner_007.npz": "inner_race", "cwru_130_outer_007.npz": "outer_race",
         "cwru_209_inner_021.npz": "inner_race", "cwru_234_outer_021.npz": "outer_race"}
HEALTHY = "cwru_97_normal.npz"


def _rec(name):
    return read_record(DATA / name)


def _loc(rec, **kw):
    return score_record(rec, BEARING, **kw).diagnosis.location


@pytest.mark.parametrize("name", sorted(RACES))
@pytest.mark.parametrize("error", [-0.05, -0.03, -0.01, 0.01, 0.03, 0.05])
def test_wrong_nominal_speed_alone_is_refined(name, error):
    rec = perturb.without_speed(_rec(name))
    true_hz = _rec(name).metadata["rpm"] / 60.0
    res = score_record(rec, BEARING, true_hz * (1 + error))
    assert res.diagnosis.location == RACES[name]
    assert res.speed.source == "refined" and res.shaft_hz == pytest.approx(true_hz, rel=0.003)
    assert res.speed.given_hz == pytest.approx(true_hz * (1 + error))  # both reported
    if abs(error) > 0.02:
        assert any("beyond the" in w for w in res.warnings)


@pytest.mark.parametrize("rpm, name", [(1750.0, "cwru_130_outer_007.npz"), (1500.0, "cwru_130_outer_007.npz"),
                                       (1850.0, "cwru_105_inner_007.npz")])
def test_given_speed_never_silently_overrides_a_supported_stored_one(rpm, name):
    res = score_record(_rec(name), BEARING, rpm / 60.0)
    assert res.diagnosis.location == RACES[name]
    assert res.shaft_hz == pytest.approx(res.speed.record_hz, rel=0.003)
    assert any("supports the record's" in w for w in res.warnings)


@pytest.mark.parametrize("name", sorted(RACES))
def test_speed_drifting_10_percent_is_order_tracked(name):
    res = score_record(perturb.drifting(_rec(name)), BEARING)
    assert res.diagnosis.location == RACES[name]
    assert res.speed.varying and res.envelope.order_domain and "order domain" in res.diagnosis.reason
    assert 0.12 < res.speed.variation < 0.25  # 0.9 -> 1.1 of the stored speed


def _weak_comb_outer_race(seed, fs=20_000.0, seconds=4.0, shaft=25.0, comb=0.03, fault=True):
    """Outer-race impacts (1 % jitter, 3 kHz resonance) under 40 shaft harmonics each far below the noise
    (amplitude ``comb`` against unit white noise, random phases): no single harmonic can be followed."""
    import scipy.signal as ss

    rng = np.random.default_rng(seed)
    n = int(fs * seconds)
    t = np.arange(n) / fs
    x = sum(comb * np.sin(2 * np.pi * k * shaft * t + rng.uniform(0, 2 * np.pi)) for k in range(1, 41))
    if fault:
        bpfo = get_bearing(BEARING).frequencies(shaft).bpfo_hz
        times = np.cumsum((1 / bpfo) * (1 + 0.01 * rng.standard_normal(int(seconds * bpfo) + 5)))
        train = np.zeros(n)
        train[np.rint(times[times < seconds - 0.01] * fs).astype(int)] = 1.0
        th = np.arange(int(0.004 * fs)) / fs
        x = x + 3.0 * ss.fftconvolve(train, np.exp(-2 * np.pi * 150 * th) * np.sin(2 * np.pi * 3000 * th))[:n]
    x = x + rng.standard_normal(n)
    return Record(data=x[None, :], fs_hz=fs, channels=["acc"], units="g", source="weak-comb",
                  metadata={"shaft_hz": shaft})


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_speed_ramp_is_found_from_the_whole_shaft_comb(seed):
    from racewave.diagnostics.speed import estimate_speed_ramp

    rec = _weak_comb_outer_race(seed)
    drifting = perturb.drifting(rec)  # 0.9 -> 1.1 of 25 Hz over the record
    fit = estimate_speed_ramp(np.asarray(drifting.data[0]), drifting.fs_hz, 25.0)
    assert fit.supported and fit.slope == pytest.approx(0.2, abs=0.005)
    assert fit.shaft_hz == pytest.approx(25.0, rel=0.002)
    steady = estimate_speed_ramp(np.asarray(rec.data[0]), rec.fs_hz, 25.0)
    assert steady.supported and abs(steady.slope) < 0.005
    noise = np.random.default_rng(seed).standard_normal(rec.n_samples)
    assert not estimate_speed_ramp(noise, rec.fs_hz, 25.0).supported  # 1e-3 family-wise over the slopes
    res = score_record(drifting, BEARING)
    assert res.diagnosis.location == "outer_race"
    assert res.speed.varying and res.speed.profile_source == "ramp" and "order domain" in res.diagnosis.reason
    assert res.speed.variation == pytest.approx(0.2, abs=0.01)


def test_drift_search_on_a_steady_healthy_record_with_an_unconfirmed_speed_is_none():
    # a healthy record whose shaft comb is too weak to confirm the given speed: no ramp is invented
    rec = _weak_comb_outer_race(4, comb=0.0, fault=False)
    res = score_record(rec, BEARING)
    assert not res.speed.varying and res.diagnosis.location == "none", res.diagnosis.reason


@pytest.mark.parametrize("fs", [20_000.0, 25_600.0, 48_000.0, 51_200.0])
@pytest.mark.parametrize("name", ["cwru_105_inner_007.npz", "cwru_130_outer_007.npz", HEALTHY])
def test_other_sampling_rates(name, fs):
    want = RACES.get(name, "none")
    assert _loc(perturb.resampled(_rec(name), fs)) == want


@pytest.mark.parametrize("name", sorted(RACES) + [HEALTHY])
def test_dc_offset_of_three_sigma_changes_nothing(name):
    rec = _rec(name)
    assert _loc(perturb.with_offset(rec)) == _loc(rec)


@pytest.mark.parametrize("families", [("bpfo_hz",), ("bpfi_hz",), ("bpfo_hz", "bpfi_hz"),
                                      ("bpfo_hz", "bpfi_hz", "two_bsf_hz")])
def test_strong_lines_at_defect_frequencies_of_a_healthy_record_are_no_fault(families):
    rec = _rec(HEALTHY)
    d = score_record(perturb.with_lines(rec, BEARING, rec.metadata["rpm"] / 60.0, families=families), BEARING).diagnosis
    assert d.location == "none", d.reason


def _am_gaussian(m, seed, fs=12_000.0, seconds=4.0, shaft=29.95):
    """Healthy machine: shaft harmonics + a Gaussian background amplitude-modulated at shaft rate."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(fs * seconds)) / fs
    lines = sum(a * np.sin(2 * np.pi * k * shaft * t + k) for k, a in ((1, 2.0), (2, 0.8), (3, 0.5), (4, 0.3)))
    noise = (1 + m * np.cos(2 * np.pi * shaft * t)) * rng.standard_normal(t.size)
    return Record(data=(lines + noise)[None, :], fs_hz=fs, channels=["acc"], units="g", source="am-gaussian")


@pytest.mark.parametrize("m, seed", [(0.3, 1), (0.6, 2), (0.9, 3)])
def test_mildly_impulsive_healthy_machine_is_none(m, seed):
    rec = _am_gaussian(m, seed)
    res = score_record(rec, BEARING, 29.95)
    assert 2.5 < res.indicators.prewhitened_kurtosis < 5.83
    assert res.diagnosis.location == "none", res.diagnosis.reason


def test_healthy_record_with_mild_kurtosis_is_none():
    # the healthy baseline with sparse aperiodic knocks (no bearing period) raising its kurtosis to 3-4.5
    rec = _rec(HEALTHY)
    x = np.asarray(rec.data[0], float).copy()
    rng = np.random.default_rng(4)
    th = np.arange(2000) / rec.fs_hz
    burst = np.exp(-500 * th) * np.sin(2 * np.pi * 2500 * th)
    for i in rng.choice(x.size - 2000, 30, replace=False):
        x[i:i + 2000] += 4 * x.std() * burst
    res = score_record(Record(x[None, :], rec.fs_hz, rec.channels, rec.units, metadata=rec.metadata), BEARING)
    assert 3.0 < max(res.indicators.kurtosis, res.indicators.prewhitened_kurtosis) < 5.83
    assert res.diagnosis.location == "none", res.diagnosis.reason


@pytest.mark.parametrize("name", ["cwru_105_inner_007.npz", "cwru_130_outer_007.npz"])
def test_band_limited_sensor(name):
    assert _loc(perturb.band_limited(_rec(name))) == RACES[name]


@pytest.mark.parametrize("name", sorted(RACES))
def test_clipping_is_flagged_and_never_gives_a_wrong_location(name):
    res = score_record(perturb.clipped(_rec(name)), BEARING)
    assert res.diagnosis.location in (RACES[name], "uncertain", "none")
    assert res.quality.clipped_fraction > 0 and any("clipping" in f for f in res.quality.findings)


def test_spliced_buffers_of_a_healthy_record_are_found_and_cut_out():
    res = score_record(perturb.spliced(_rec(HEALTHY)), BEARING)
    assert res.diagnosis.location == "none", res.diagnosis.reason
    assert len(res.quality.discontinuities_s) >= 2
    assert any("discontinuit" in w for w in res.warnings)


def test_a_dropout_is_found():
    rec = _rec(HEALTHY)
    x = np.asarray(rec.data[0], float).copy()
    x[30_000:30_400] = 0.0
    res = score_record(Record(x[None, :], rec.fs_hz, rec.channels, rec.units, metadata=rec.metadata), BEARING)
    assert res.quality.dropouts_s and res.diagnosis.location == "none"


def test_several_channels_are_combined_and_channel_forces_one():
    a, b = _rec("cwru_130_outer_007.npz"), _rec(HEALTHY)
    n = a.n_samples
    x = np.vstack([a.data[0], b.data[0][::4][:n]])  # a faulty and a quiet accelerometer
    rec = Record(x, a.fs_hz, ["X130_DE_time", "quiet_FE"], a.units, metadata=a.metadata)
    res = score_record(rec, BEARING)
    assert res.diagnosis.location == "outer_race" and res.diagnosis.channel == "X130_DE_time"
    assert [c.channel for c in res.channels] == ["X130_DE_time", "quiet_FE"]
    assert score_record(rec, BEARING, channel="quiet_FE").channel == "quiet_FE"
    assert len(score_record(rec, BEARING, channel="quiet_FE").channels) == 1
    assert get_bearing(BEARING).name == res.bearing.name


def test_a_sharp_shaft_line_shows_a_steady_speed_and_a_drifting_one_does_not():
    from racewave.diagnostics.order_domain import _steady_shaft_line
    from racewave.diagnostics.spectra import amplitude_spectrum

    fs, shaft = 12_000.0, 29.95
    t = np.arange(int(10 * fs)) / fs
    noise = np.random.default_rng(5).standard_normal(t.size)
    rec = Record((0.3 * np.sin(2 * np.pi * shaft * t) + noise)[None, :], fs, ["acc"], "g")
    assert _steady_shaft_line(amplitude_spectrum(rec.data[0], fs), shaft, fs, 0.02)
    drifted = np.asarray(perturb.drifting(rec).data[0])
    assert not _steady_shaft_line(amplitude_spectrum(drifted, fs), shaft, fs, 0.02)
    # a 3 s record cannot resolve 2 % at the 1x line of 25 Hz (two bins are 2.7 % of it): it tells nothing
    ts = t[: int(3 * fs)]
    short = 0.3 * np.sin(2 * np.pi * 25.0 * ts) + noise[: ts.size]
    assert _steady_shaft_line(amplitude_spectrum(short, fs), 25.0, fs, 0.05)  # resolves 5 %
    assert not _steady_shaft_line(amplitude_spectrum(short, fs), 25.0, fs, 0.02)
    assert not _steady_shaft_line(amplitude_spectrum(noise, fs), shaft, fs, 0.02)
