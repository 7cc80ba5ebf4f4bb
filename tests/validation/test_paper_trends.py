"""The paper's trends reproduced by the locomotive model (docs/model.md §7.3, §7.4) — slow validation.

Every case uses the same irregularity seed (0), track (FRA class 5), motor torque (5 kN·m), speed (80 km/h)
and run length: 1.0 s simulated, the first 0.25 s discarded, 0.75 s analysed (15 000 samples at 20 kHz).
Why 1 s instead of the 3 s of docs/model.md §5.5: the run starts from the static equilibrium *under* the full
torque (no ramp, see docs/locomotive.md), the detailed bearing's cage settles within ~0.05 s, the
irregularity under wheelset 1 (which carries motor 1) is fully faded in after 6 m = 0.27 s, and T9
(tests/validation/test_locomotive_convergence.py) shows the DE RMS converged on runs of this kind. The 28 runs
(25 cases + 3 healthy seeds for the noise level) take 2–5 min on one loaded core.

Indicators (docs/model.md §5.5): RMS after removing the mean, PPV = max − min, of the DE-station housing
acceleration of motor 1 in x and z. Magnitudes are printed (``-s``); nothing is tuned to the paper.
"""
import functools

import numpy as np
import pytest
from scipy.signal import welch

from racewave.simulator.models import locomotive as L
from _paper import RUN, band_power, freqs

pytestmark = pytest.mark.slow

SWEEP = (0, 7, 12, 17, 22, 29, 34, 39)
AMPS = (0.0, 4.0, 8.0, 12.0, 16.0)
CHANNELS = ("de_housing_acc_x", "de_housing_acc_z")


@functools.lru_cache(maxsize=None)
def run(race="none", wavenumber=0, amplitude_um=0.0):
    if race == "none" or wavenumber == 0 or amplitude_um == 0.0:
        race, wavenumber, amplitude_um = "none", 0, 0.0
    return L.simulate_locomotive(race=race, wavenumber=wavenumber, amplitude_um=amplitude_um, **RUN)


def rms(x):
    x = np.asarray(x) - np.mean(x)
    return float(np.sqrt(np.mean(x * x)))


def ppv(x):
    return float(np.max(x) - np.min(x))


def line_amplitude(x, fs, f0, tol=2.5):
    """Single-sided amplitude of the strongest Hann-DFT bin within ``tol`` Hz of ``f0``."""
    w = np.hanning(x.size)
    spec = np.abs(np.fft.rfft((x - np.mean(x)) * w)) * 2 / w.sum()
    f = np.fft.rfftfreq(x.size, 1 / fs)
    return float(np.max(spec[np.abs(f - f0) < tol]))


def top_line(x, fs, lo, hi):
    f, p = welch(x - np.mean(x), fs=fs, nperseg=x.size, window="hann")
    sel = (f > lo) & (f < hi)
    return float(f[sel][np.argmax(p[sel])])


@functools.lru_cache(maxsize=None)
def healthy_noise():
    """Relative standard deviation of the healthy RMS/PPV over four track realisations (seeds 0–3)."""
    runs = [run()] + [L.simulate_locomotive(**{**RUN, "seed": s}) for s in (1, 2, 3)]
    out = {}
    for ch in CHANNELS:
        for k, f in ((0, rms), (1, ppv)):
            vals = np.array([f(r.signals[ch]) for r in runs])
            out[(ch, k)] = float(np.std(vals, ddof=1) / np.mean(vals))
    print("\nhealthy indicator scatter over seeds 0-3:", {f"{c}/{'RMS' if k == 0 else 'PPV'}": round(v, 3)
                                                       for (c, k), v in out.items()})
    return out


def indicator_table(race):
    rows = {n: run(race, n, 4.0) for n in SWEEP}
    table = {n: {ch: (rms(r.signals[ch]), ppv(r.signals[ch])) for ch in CHANNELS} for n, r in rows.items()}
    print(f"\n{race} race, 4 um: N_w -> (RMS, PPV) [m/s^2] x | z")
    for n in SWEEP:
        print(f"  {n:3d}  x {table[n]['de_housing_acc_x'][0]:7.3f} {table[n]['de_housing_acc_x'][1]:8.2f}"
              f"  z {table[n]['de_housing_acc_z'][0]:7.3f} {table[n]['de_housing_acc_z'][1]:8.2f}")
    return table


# ----------------------------------------------------------------- §7.4 items 2 and 4: wavenumber sweeps
@pytest.mark.parametrize("race", ["inner", "outer"])
def test_rms_and_ppv_peak_at_multiples_of_the_roller_count(race):
    t = indicator_table(race)
    for ch in CHANNELS:
        for k, name in ((0, "RMS"), (1, "PPV")):
            v = {n: t[n][ch][k] for n in SWEEP}
            assert v[17] > v[12] and v[17] > v[22], (race, ch, name, v)
            assert v[34] > v[29] and v[34] > v[39], (race, ch, name, v)
            # every wavy case at least the healthy level "within noise", the noise being the scatter of the
            # healthy indicator over track realisations (seeds 0-3; measured 3-9 %). The non-resonant orders
            # change the response deterministically by a few per cent of either sign (a 0.01 um waviness
            # changes it by < 0.1 %, so this is not numerical scatter): the waviness force adds to, and
            # slightly detunes, the mesh and track response, and a PPV can drop when peaks partly cancel.
            noise = healthy_noise()[(ch, k)]
            assert all(v[n] >= (1.0 - noise) * v[0] for n in SWEEP[1:]), (race, ch, name, noise, v)


# ----------------------------------------------------------------- §7.4 item 5: amplitude sweep
@pytest.mark.parametrize("race", ["inner", "outer"])
def test_rms_and_ppv_grow_monotonically_with_amplitude(race):
    rows = [run(race, 17, a) for a in AMPS]
    for ch in CHANNELS:
        r_ = [rms(r.signals[ch]) for r in rows]
        p_ = [ppv(r.signals[ch]) for r in rows]
        print(f"\n{race} N_w=17 {ch}: amplitude {AMPS} um -> RMS {np.round(r_, 3)} PPV {np.round(p_, 2)}")
        assert all(b > a for a, b in zip(r_, r_[1:])), (race, ch, r_)
        assert all(b > a for a, b in zip(p_, p_[1:])), (race, ch, p_)


# ----------------------------------------------------------------- §7.3 and §7.4 items 1, 3, 4: lines
def test_healthy_spectrum_dominated_by_gear_mesh():
    r = run()
    _fs, _fc, _wpf, rpfo, gmf = freqs(r)
    x = r.signals["de_housing_acc_z"]
    f0 = top_line(x, r.fs_hz, 100.0, 4000.0)
    assert abs(f0 - gmf) < 2.0 or abs(f0 - 2 * gmf) < 3.0
    # RPFO (varying compliance) line present in the healthy bearing force
    fz = r.signals["de_bearing_force_z"]
    assert line_amplitude(fz, r.fs_hz, rpfo) > 5 * line_amplitude(fz, r.fs_hz, rpfo + 40.0)


@pytest.mark.parametrize("race, n, expected", [
    ("inner", 17, "WPF"), ("inner", 34, "2WPF"), ("inner", 16, "WPF-fs"), ("inner", 18, "WPF+fs"),
    ("outer", 17, "RPFO"), ("outer", 34, "2RPFO"), ("outer", 16, "RPFO"), ("outer", 18, "RPFO"),
])
def test_dominant_waviness_line_matches_theory(race, n, expected):
    """docs/model.md §7.3 (radially loaded): inner n = qZ -> q·WPF along the load line, qZ ± 1 -> q·WPF ± f_s;
    outer n = qZ, qZ ± 1 -> q·RPFO. Strongest line of the DE bearing force and of the housing acceleration
    between 150 and 650 Hz."""
    r = run(race, n, 4.0)
    fs_, _fc, wpf, rpfo, _gmf = freqs(r)
    target = {"WPF": wpf, "2WPF": 2 * wpf, "WPF-fs": wpf - fs_, "WPF+fs": wpf + fs_, "RPFO": rpfo,
              "2RPFO": 2 * rpfo}[expected]
    for ch in ("de_bearing_force_x", "de_bearing_force_z", "de_housing_acc_z"):
        assert abs(top_line(r.signals[ch], r.fs_hz, 150.0, 650.0) - target) < 2.0, (race, n, ch)


@pytest.mark.parametrize("race", ["inner", "outer"])
def test_order_34_gives_even_harmonics(race):
    """For N_w = 34 all rollers meet the waves in phase twice per roller pitch: the fundamental is 2·WPF
    (2·RPFO) and the even harmonics dominate (P §3.1–3.2). Inner race: no mechanism makes odd WPF harmonics
    (the load-zone modulation runs at RPFO, giving 2·WPF ± RPFO side bands instead), so they must be tiny.
    Outer race: the same modulation falls on the RPFO grid itself (2·RPFO ± RPFO = 1×, 3× RPFO), so odd
    lines are allowed but weaker than the even ones."""
    r = run(race, 34, 4.0)
    _fs, _fc, wpf, rpfo, _gmf = freqs(r)
    base = wpf if race == "inner" else rpfo
    f = r.signals["de_bearing_force_z"]
    even = [line_amplitude(f, r.fs_hz, k * base) for k in (2, 4, 6)]
    odd = [line_amplitude(f, r.fs_hz, k * base) for k in (1, 3, 5)]
    print(f"\n{race} 34: even {np.round(even, 1)} N, odd {np.round(odd, 1)} N")
    assert even[0] > max(odd) and even[0] > max(even[1:])
    assert sum(even) > 3 * sum(odd)
    if race == "inner":
        assert max(odd) < 0.05 * even[0]


@pytest.mark.xfail(strict=True, reason=(
    "Not reproduced by racewave's physics (docs/locomotive.md, 'Paper trends'): the signed-curvature stiffness "
    "excitation is a smooth 0.2 % modulation and the 10/9 contact law nearly linear at 4 um against ~20 um roller "
    "approach, so the WPF/RPFO harmonics 8-12 are 1e-4 of the fundamental and GMF harmonics 3-5 keep the high band. "
    "The paper's formula read literally (paper emulation) does reproduce it: tests/validation/test_paper_emulation.py"))
@pytest.mark.parametrize("race, n", [("inner", 17), ("inner", 34), ("outer", 17), ("outer", 34)])
def test_waviness_harmonics_dominate_high_band(race, n):
    """§7.4 items 3–4: at N_w = 17 the 8th–12th WPF (RPFO) harmonics carry more of the 2–3.6 kHz power
    than the GMF harmonics; at 34 the even ones."""
    r = run(race, n, 4.0)
    _fs, _fc, wpf, rpfo, gmf = freqs(r)
    base = wpf if race == "inner" else rpfo
    ks = [k for k in range(1, 20) if 2000 < k * base < 3600 and (n == 17 or k % 2 == 0)]
    x = r.signals["de_housing_acc_z"]
    wav = band_power(x, r.fs_hz, [k * base for k in ks])
    mesh = band_power(x, r.fs_hz, [k * gmf for k in (3, 4, 5)])
    print(f"\n{race} {n}: 2-3.6 kHz power share waviness harmonics {wav:.3f}, GMF harmonics {mesh:.3f}")
    assert wav > mesh


# ----------------------------------------------------------------- §7.4 item 6: roller contact force
@pytest.mark.parametrize("race", ["inner", "outer"])
def test_roller_force_cage_fundamental_with_wave_meeting_line(race):
    r = run(race, 17, 4.0)
    _fs, fc, wpf, rpfo, _gmf = freqs(r)
    x = r.signals["de_roller1_inner_force"]
    assert abs(top_line(x, r.fs_hz, 2.0, 2000.0) - fc) < 2.0  # load-zone passage at the cage frequency
    meet = wpf if race == "inner" else rpfo  # N_w(f_s − f_c) or N_w f_c for N_w = 17
    healthy = run().signals["de_roller1_inner_force"]
    assert line_amplitude(x, r.fs_hz, meet) > 20 * line_amplitude(healthy, r.fs_hz, meet)


# ----------------------------------------------------------------- §7.4 item 7: vehicle filtering
@pytest.mark.parametrize("race", ["inner", "outer"])
def test_car_body_and_bogie_respond_far_less_than_motor_and_wheelset(race):
    """Same seed, so the difference to the healthy run is the waviness response itself."""
    h, w = run(), run(race, 17, 4.0)

    def resp(ch):
        return rms(w.signals[ch] - h.signals[ch])

    motor = max(resp("de_housing_acc_x"), resp("de_housing_acc_z"))
    wheel = max(resp("wheelset1_acc_x"), resp("wheelset1_acc_z"))
    bogie = max(resp("bogie1_acc_x"), resp("bogie1_acc_z"))
    car = max(resp("carbody_acc_x"), resp("carbody_acc_z_front"))
    print(f"\n{race} 17: waviness response RMS motor {motor:.3g}, wheelset {wheel:.3g}, bogie {bogie:.3g}, "
          f"car body {car:.3g} m/s^2")
    assert wheel > 0.2 * motor
    assert bogie < 0.05 * motor and bogie < 0.05 * wheel
    assert car < 0.1 * bogie
