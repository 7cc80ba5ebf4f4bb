"""Detailed roller bearing against closed forms, docs/model.md check values and waviness theory.

* static load distribution (Stribeck, docs/model.md §7.5 T4), series stiffness and Palmgren (§3.3);
* log-type line contact check values and the Figs. 6–7 analogues (§3.5);
* traction curve (§3.6); cage speed under load (T5);
* waviness bench T6: dominant force line and direction for N_w ∈ {16, 17, 18, 34}, inner and outer,
  against :func:`diagnostics.kinematics.waviness_lines` (§7.3), and the uniform-preload variant.
"""
import math

import numpy as np
import pytest

from racewave.diagnostics.kinematics import CATALOGUE, bearing_frequencies, waviness_lines
from racewave.simulator.core import bearing as cb
from racewave.simulator.models.bearing import (
    BearingModel, log_contact_deflection, log_contact_stiffness, palmgren_coefficient, series_coefficient,
    waviness_profile,
)
from racewave.simulator.models.rig import RigModel, static_equilibrium
from _bearing_bench import FS, bench, dominant_line, line_amplitude

GEO = CATALOGUE["hx-traction-motor-de"]


# -- static -----------------------------------------------------------------------------------------

@pytest.mark.parametrize("load_n", [5e3, 20e3, 150e3])
def test_stribeck_qmax_zero_clearance(load_n):
    """Q_max ≈ 4.08 F_r/Z for a line-contact bearing with zero clearance (Stribeck; Harris & Kotzalas)."""
    rig = RigModel(bearing=BearingModel(clearance_m=0.0), radial_load_n=load_n)
    eq = static_equilibrium(rig)
    f_de = eq["de_force_n"]
    assert f_de == pytest.approx(0.5 * load_n, rel=1e-6)  # identical NDE geometry shares the load equally
    assert eq["q_max_n"] == pytest.approx(4.08 * f_de / GEO.n_elements, rel=0.05)


def test_stribeck_between_rollers_and_t4_example():
    # load line between two rollers: still within 5 % of Stribeck's constant
    rig = RigModel(bearing=BearingModel(clearance_m=0.0), radial_load_n=20e3, load_angle_deg=180.0 / 17)
    eq = static_equilibrium(rig)
    assert eq["q_max_n"] == pytest.approx(4.08 * eq["de_force_n"] / 17, rel=0.05)
    # docs/model.md §7.5 T4: 75 kN on the DE bearing -> Q_max ≈ 18 kN, roller approach ≈ 27 µm (e = 1 µm)
    eq = static_equilibrium(RigModel(radial_load_n=150e3))
    assert eq["de_force_n"] == pytest.approx(75e3, rel=1e-6)
    assert eq["q_max_n"] == pytest.approx(18e3, rel=0.03)
    assert eq["z_m"] == pytest.approx(27e-6, rel=0.05)


def test_series_stiffness_and_palmgren():
    # docs/model.md §3.3: K = 8.06e10 l^(8/9) -> 4.61e9 for 40 mm; K_e = 2.13e9 N/m^(10/9)
    assert palmgren_coefficient(0.04) == pytest.approx(4.61e9, rel=2e-3)
    m = BearingModel()
    assert m.k_equivalent == pytest.approx(2.13e9, rel=3e-3)
    # two equal contacts in series: each carries Q with δ/2, so K_e = K 2^(-n)
    assert series_coefficient(4e9, 4e9) == pytest.approx(4e9 * 2 ** (-10 / 9), rel=1e-12)
    # Palmgren in N, mm: δ = 3.84e-5 Q^0.9 / l^0.8 -> same approach from the SI coefficient
    q = 5000.0
    delta_mm = 3.84e-5 * q ** 0.9 / 40.0 ** 0.8
    assert (q / palmgren_coefficient(0.04)) ** 0.9 == pytest.approx(delta_mm * 1e-3, rel=2e-3)


def test_log_contact_check_values():
    # docs/model.md §3.5: E = 2.08e11, ν = 0.3, Q = 5 kN: P-Eq.(20) 4.50 µm per contact; K_rw = 1.20e9 N/m
    m = BearingModel()
    assert log_contact_deflection(m, 5000.0) == pytest.approx(4.50e-6, rel=5e-3)
    assert log_contact_stiffness(m, 5000.0) == pytest.approx(1.20e9, rel=5e-3)
    # the tangent stiffness is the derivative of the deflection law (P-Eq.(22) closed form)
    h = 1.0
    num = 2 * h / (log_contact_deflection(m, 5000.0 + h) - log_contact_deflection(m, 5000.0 - h))
    assert log_contact_stiffness(m, 5000.0) == pytest.approx(num, rel=1e-5)


# -- Figs. 6-7 analogues ----------------------------------------------------------------------------

@pytest.mark.parametrize("race", ["inner", "outer"])
def test_fig6_fig7_radius_and_stiffness_variation(race):
    m = BearingModel(race=race, wavenumber=17, wave_amplitude_m=4e-6)
    prof = waviness_profile(m, load_n=5000.0)
    r0 = GEO.inner_race_radius_m if race == "inner" else GEO.outer_race_radius_m
    assert prof.radius_m.max() - r0 == pytest.approx(4e-6, rel=1e-4)
    assert r0 - prof.radius_m.min() == pytest.approx(4e-6, rel=1e-4)
    # 17 waves around the race: 17 maxima of the radius
    r = prof.radius_m[:-1]
    n_max = np.sum((r > np.roll(r, 1)) & (r >= np.roll(r, -1)))
    assert n_max == 17
    # curvature ±2.2 % (inner, docs/model.md §3.5); stiffness swing only ≈ ±0.15 %
    if race == "inner":
        assert prof.curvature_ratio.max() - 1 == pytest.approx(0.022, abs=0.001)
    swing = 0.5 * (prof.stiffness_ratio.max() - prof.stiffness_ratio.min())
    assert 0.0012 < swing < 0.0018
    # modulation is periodic at order N_w in the signed mode
    spec = np.abs(np.fft.rfft(prof.stiffness_ratio[:-1] - prof.stiffness_ratio[:-1].mean()))
    assert np.argmax(spec) == 17


def test_stiffness_swing_grows_with_wavenumber():
    # docs/model.md §3.5: inner race, 4 µm, 5 kN: 0.15 %, 0.6 %, 0.8 % for N_w = 17, 34, 39
    swings = []
    for nw in (17, 34, 39):
        prof = waviness_profile(BearingModel(race="inner", wavenumber=nw, wave_amplitude_m=4e-6))
        swings.append(0.5 * (prof.stiffness_ratio.max() - prof.stiffness_ratio.min()))
    assert swings[0] == pytest.approx(0.0015, rel=0.1)
    assert swings[1] == pytest.approx(0.006, rel=0.1)
    assert swings[2] == pytest.approx(0.008, rel=0.1)


def test_literal_mode_doubles_the_order_and_caps_the_radius():
    # P-Eqs.(18)-(19) literally: |curvature| of the wave alone -> order 2 N_w; for N_w = 17, 4 µm the wave
    # radius exceeds the 1 m cap everywhere, so the stiffness change is a constant (module docstring)
    prof = waviness_profile(BearingModel(race="inner", wavenumber=17, wave_amplitude_m=4e-6,
                                         stiffness_excitation="literal"))
    assert np.ptp(prof.stiffness_ratio) < 1e-12
    prof = waviness_profile(BearingModel(race="inner", wavenumber=39, wave_amplitude_m=4e-6,
                                         stiffness_excitation="literal"))
    spec = np.abs(np.fft.rfft(prof.stiffness_ratio[:-1] - prof.stiffness_ratio[:-1].mean()))
    assert np.argmax(spec) % 78 == 0 and np.ptp(prof.stiffness_ratio) > 1e-3


@pytest.mark.parametrize("race,mode", [("inner", "signed"), ("outer", "signed"), ("inner", "literal"),
                                       ("outer", "literal")])
def test_integrator_stiffness_form_matches_reference(race, mode):
    """The compliance form used in the RHS equals the reference ratio of docs/model.md §3.5 (to rounding)."""
    m = BearingModel(race=race, wavenumber=34, wave_amplitude_m=8e-6, stiffness_excitation=mode)
    f, i = m.pack()
    rng = np.random.default_rng(3)
    for phase, q in zip(rng.uniform(0, 2 * np.pi, 50), rng.uniform(50, 2e4, 50)):
        ref = cb.wavy_stiffness_ratio(phase, q, race == "inner", f, int(i[cb.I_STIFFNESS_MODE]), 34)
        a = cb._load_term(q, f)
        s0 = cb._smooth_log_sum(a, race == "inner", f)
        fac = cb._compliance_factor(math.sin(phase), math.cos(phase), a, s0, race == "inner",
                                    int(i[cb.I_STIFFNESS_MODE]), 34, f)
        assert fac ** (-10 / 9) == pytest.approx(ref, rel=1e-12)


# -- traction ---------------------------------------------------------------------------------------

def test_traction_curve_resolved_eq5():
    a, b, c, d = -0.03, 0.3, 2.0, 0.03
    mu = np.array([cb._traction(v, a, b, c, d) for v in np.linspace(-5, 5, 20001)])
    v = np.linspace(-5, 5, 20001)
    assert cb._traction(0.0, a, b, c, d) == 0.0
    np.testing.assert_allclose(mu, -mu[::-1], atol=1e-15)            # odd extension
    k = np.argmax(mu)
    assert v[k] == pytest.approx(1 / c - a / b, abs=1e-3)              # peak at 0.6 m/s
    assert mu[k] == pytest.approx(0.075, abs=2e-4)
    assert cb._traction(50.0, a, b, c, d) == pytest.approx(d, abs=1e-12)  # asymptote d
    # small-argument series branch and libm branch agree at the switch-over
    for x in (0.0499999, 0.0500001, 0.01):
        assert cb._exp_neg(x) == pytest.approx(math.exp(-x), rel=1e-15)


# -- bearing bench with prescribed rings ------------------------------------------------------------

@pytest.fixture(scope="module")
def healthy_bench():
    return bench(BearingModel())


def test_cage_speed_under_load_matches_ftf(healthy_bench):
    # docs/model.md §7.5 T5: mean cage speed within 2 % of the kinematic cage frequency (traction slip allowed)
    _t, force, cage = healthy_bench
    ftf = bearing_frequencies(GEO, FS).ftf_hz
    assert np.mean(cage) / (2 * np.pi) == pytest.approx(ftf, rel=0.02)
    assert np.mean(force[:, 1]) > 2e4  # the bench is loaded (12 µm approach)


def test_healthy_bench_shows_rpfo(healthy_bench):
    t, force, _c = healthy_bench
    f0, df = dominant_line(t, force)
    assert abs(f0 - bearing_frequencies(GEO, FS).bpfo_hz) <= df  # varying-compliance line at RPFO


@pytest.mark.parametrize("race", ["inner", "outer"])
@pytest.mark.parametrize("wavenumber", [16, 17, 18, 34])
def test_waviness_bench_line_and_direction(healthy_bench, race, wavenumber):
    """T6: dominant force line at the theory frequency, along the load line for qZ, rotating for qZ ± 1."""
    expect = waviness_lines(GEO, FS, race, wavenumber)[0]
    t, force, _c = bench(BearingModel(race=race, wavenumber=wavenumber, wave_amplitude_m=2e-6))
    f0, df = dominant_line(t, force)
    assert abs(f0 - expect["frequency_hz"]) <= df, (f0, expect)
    ax = line_amplitude(t, force[:, 0], expect["frequency_hz"])
    az = line_amplitude(t, force[:, 1], expect["frequency_hz"])
    # docs/model.md §7.3 quasi-static check (12 µm approach, 2 µm waviness): ≈ 5.5–7 kN lines
    assert max(ax, az) > 3e3
    h_t, h_force, _ = healthy_bench
    healthy = max(line_amplitude(h_t, h_force[:, k], expect["frequency_hz"]) for k in range(2))
    assert max(ax, az) > 20 * healthy
    if expect["mechanism"].startswith("load-line"):
        assert ax < 0.05 * az  # along z, the load direction
    else:
        assert 0.5 < ax / az < 2.0  # rotating force: both directions


def test_other_orders_are_weak(healthy_bench):
    # N_w = 12 is neither qZ nor qZ ± 1: no line of the size of the 16/17/18 cases (docs/model.md §7.3)
    t, force, _c = bench(BearingModel(race="inner", wavenumber=12, wave_amplitude_m=2e-6))
    assert waviness_lines(GEO, FS, "inner", 12) == []
    fr = np.fft.rfftfreq(len(t), t[1] - t[0])
    w = np.hanning(len(t))
    spec = 2 * np.abs(np.fft.rfft((force[:, 1] - force[:, 1].mean()) * w)) / w.sum()
    assert spec[(fr > 150) & (fr < 1500)].max() < 500.0


def test_uniform_preload_17_gives_no_net_force():
    """Uniform preload (negative clearance, no radial load): N_w = Z only 'breathes'; N_w = Z − 1 rotates."""
    wpf = bearing_frequencies(GEO, FS).bpfi_hz
    t, f17, _c = bench(BearingModel(race="inner", wavenumber=17, wave_amplitude_m=2e-6, clearance_m=-20e-6), z0=0.0)
    a17 = max(line_amplitude(t, f17[:, k], wpf) for k in range(2))
    t, f16, _c = bench(BearingModel(race="inner", wavenumber=16, wave_amplitude_m=2e-6, clearance_m=-20e-6), z0=0.0)
    line16 = waviness_lines(GEO, FS, "inner", 16)[0]["frequency_hz"]
    a16 = max(line_amplitude(t, f16[:, k], line16) for k in range(2))
    assert a16 > 5e3
    assert a17 < 1e-3 * a16


@pytest.mark.parametrize("race,wavenumber", [("none", 0), ("inner", 17), ("outer", 17), ("inner", 16),
                                             ("outer", 34)])
def test_semi_implicit_bench_matches_rk4(race, wavenumber):
    """The semi-implicit (ROS2) sub-steps at the bench step (h = 25 µs) reproduce the converged RK4 bench
    (h = 6.25 µs): same dominant line (T6), both force components of that line and the mean cage speed within
    2 % (the T9 tolerance; measured ≤ 0.2 %), cage speed within 2 % of the FTF (T5).

    RK4 at the bench step itself is *less* accurate here: for inner 17 it puts a spurious 54 N x-component on
    the load-line WPF force (converged: 0.085 N; ROS2 at 25 µs: 0.085 N) because h λ of the heaviest roller's
    traction relaxation is 2.81 at this fixed step, at RK4's stability limit (2.785), where RK4 does not damp
    that mode (|R(−2.8)| ≈ 1 against e^{−2.8} = 0.06); ROS2 is L-stable there."""
    model = BearingModel(race=race, wavenumber=wavenumber, wave_amplitude_m=2e-6 if race != "none" else 0.0)
    t, f_ref, c_ref = bench(model, scheme="rk4", n_sub=16)
    _t, f_semi, c_semi = bench(model, scheme="semi", n_sub=4)
    f0_ref, df = dominant_line(t, f_ref)
    f0_semi, _df = dominant_line(t, f_semi)
    assert f0_semi == f0_ref
    a_ref = [line_amplitude(t, f_ref[:, k], f0_ref) for k in range(2)]
    a_semi = [line_amplitude(t, f_semi[:, k], f0_ref) for k in range(2)]
    for k in range(2):
        assert a_semi[k] == pytest.approx(a_ref[k], rel=0.02, abs=1e-3 * max(a_ref)), k
    assert np.mean(c_semi) == pytest.approx(np.mean(c_ref), rel=0.02)
    assert np.mean(c_semi) / (2 * np.pi) == pytest.approx(bearing_frequencies(GEO, FS).ftf_hz, rel=0.02)
