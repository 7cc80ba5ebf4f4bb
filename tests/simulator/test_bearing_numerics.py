"""Numerics of the bearing kernels: RK4 order, solve_ivp oracle, numba on/off, errors."""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from racewave.diagnostics.errors import InputError
from racewave.diagnostics.kinematics import BearingGeometry
from racewave.simulator.core import bearing as cb
from racewave.simulator.core.jit import jit_environment
from racewave.simulator.errors import SimulationDiverged
from racewave.simulator.models.bearing import BearingModel
from racewave.simulator.models.rig import RigModel, integrate_rig

OMEGA = 2 * math.pi * 29.524
NZ = 17


def preloaded_start(model, z0=1e-6, slip=0.995):
    """All rollers in contact (uniform preload + small radial offset), orbital rates perturbed by ``slip``."""
    f, i = model.pack()
    kin0 = np.zeros(cb.N_KIN)
    kin0[cb.K_Z] = z0
    kin0[cb.K_THETADOT] = OMEGA
    state = np.zeros(model.state_size)
    cb.initialize_bearing_state(kin0, f, i, state)
    state[NZ:2 * NZ] *= slip
    return f, i, kin0, state


SMOOTH = BearingModel(race="inner", wavenumber=17, wave_amplitude_m=2e-6, clearance_m=-4e-6,
                      stiffness_excitation="off", cage_friction=0.0)


def test_rk4_observed_order_is_four():
    """Self-convergence on a smooth problem (every contact loaded, so [δ]_+^n stays smooth)."""
    f, i, kin0, state0 = preloaded_start(SMOOTH)
    assert state0[4 * NZ + 2:].min() > 100.0  # all rollers loaded
    duration = 2e-3
    kin1 = kin0.copy()
    kin1[cb.K_THETA] = OMEGA * duration

    def final(n_sub):
        s = state0.copy()
        assert cb.advance_bearing(s, kin0, kin1, duration, n_sub, f, i) == cb.STATUS_OK
        return s[:4 * NZ + 2]

    ref = final(2560)
    errs = [np.max(np.abs(final(n) - ref)) for n in (40, 80, 160, 320)]
    orders = [math.log2(errs[k] / errs[k + 1]) for k in range(3)]
    assert all(3.5 < p < 4.5 for p in orders), orders


def test_semi_implicit_observed_order_is_two():
    """The linearly implicit ROS2 sub-steps (advance_bearing_semi) are second order on the same smooth problem
    (a W-method: order 2 with the approximate, traction-only Jacobian); reference: RK4 at 2560 sub-steps."""
    f, i, kin0, state0 = preloaded_start(SMOOTH)
    duration = 2e-3
    kin1 = kin0.copy()
    kin1[cb.K_THETA] = OMEGA * duration
    work = np.empty(cb.work_size(NZ))

    def final(n_sub, step):
        s = state0.copy()
        assert step(s, kin0, kin1, duration, n_sub, f, i, work) == cb.STATUS_OK
        return s[:4 * NZ + 2]

    ref = final(2560, cb.advance_bearing_work)
    errs = [np.max(np.abs(final(n, cb.advance_bearing_semi) - ref)) for n in (100, 200, 400, 800)]
    orders = [math.log2(errs[k] / errs[k + 1]) for k in range(3)]
    assert all(1.8 < p < 2.5 for p in orders), orders


def test_semi_implicit_one_substep_at_heavy_load():
    """75 kN-class roller loads (Q_max 17.5 kN, h λ = 2.84 at 10 µs, beyond RK4's 2.785): one ROS2 sub-step per
    10 µs macro step follows a traction transient (orbit rates 1 % slow) like RK4 with 40 sub-steps: spin
    rates within 1e-3 relative (measured 1e-4), housing force within 1 % of its swing (measured 0.3 %)."""
    m = BearingModel()
    f, i = m.pack()
    kin0 = np.zeros(cb.N_KIN)
    kin0[cb.K_Z] = 27e-6
    kin0[cb.K_THETADOT] = OMEGA
    s0 = np.zeros(m.state_size)
    cb.initialize_bearing_state(kin0, f, i, s0)
    dt = 1e-5
    assert dt * cb.bearing_stiff_rate(s0, f, i) > cb.RK4_STABILITY
    s0[NZ:2 * NZ] *= 0.99
    work = np.empty(cb.work_size(NZ))

    def run(step, n_sub):
        s = s0.copy()
        k0, k1 = kin0.copy(), kin0.copy()
        out, n_in, fz = np.zeros(cb.N_OUT), np.zeros(NZ), []
        for n in range(200):
            k0[cb.K_THETA] = OMEGA * n * dt
            k1[cb.K_THETA] = OMEGA * (n + 1) * dt
            assert step(s, k0, k1, dt, n_sub, f, i, work) == cb.STATUS_OK
            cb.bearing_resultants(s, k1, f, i, out, n_in)
            fz.append(out[cb.R_FZ_HOUSING])
        return s, np.array(fz)

    ref, f_ref = run(cb.advance_bearing_work, 40)
    semi, f_semi = run(cb.advance_bearing_semi, 1)
    spin = slice(3 * NZ, 4 * NZ)
    assert np.max(np.abs(semi[spin] - ref[spin])) < 1e-3 * np.max(ref[spin])
    assert np.max(np.abs(f_semi - f_ref)) < 0.01 * np.ptp(f_ref)


def test_advance_agrees_with_solve_ivp_on_the_same_rhs():
    from scipy.integrate import solve_ivp

    f, i, kin0, state0 = preloaded_start(SMOOTH)
    duration = 2e-3
    kin1 = kin0.copy()
    kin1[cb.K_THETA] = OMEGA * duration
    s = state0.copy()
    cb.advance_bearing(s, kin0, kin1, duration, 1280, f, i)
    lag = state0[4 * NZ + 2:]

    def fun(t, y):
        kin = kin0.copy()
        kin[cb.K_THETA] = OMEGA * t
        dy = np.zeros(4 * NZ + 2)
        cb.bearing_rhs(np.concatenate([y, lag]), kin, f, i, dy)
        return dy

    sol = solve_ivp(fun, (0.0, duration), state0[:4 * NZ + 2], method="DOP853", rtol=1e-10, atol=1e-12)
    assert sol.success
    y = sol.y[:, -1]
    np.testing.assert_allclose(s[NZ:2 * NZ], y[NZ:2 * NZ], rtol=1e-8)          # orbital rates
    np.testing.assert_allclose(s[3 * NZ:4 * NZ], y[3 * NZ:4 * NZ], rtol=1e-8)  # spin rates
    np.testing.assert_allclose(s[:NZ], y[:NZ], atol=1e-9)                        # orbit angles


def test_hermite_ring_interpolation_is_exact_for_cubics():
    # positions of a cubic are reproduced by the Hermite interpolant of docs/model.md §5.3 item 2
    p = lambda t: 1e-6 * (1 + 2 * t - 3 * t ** 2 + 5 * t ** 3)  # noqa: E731
    v = lambda t: 1e-6 * (2 - 6 * t + 15 * t ** 2)  # noqa: E731
    t0, t1 = 0.3, 0.7
    for s in np.linspace(0, 1, 7):
        pos, vel = cb._hermite(p(t0), v(t0), p(t1), v(t1), t1 - t0, s)
        assert pos == pytest.approx(p(t0 + s * (t1 - t0)), rel=1e-12)
        assert vel == pytest.approx(v(t0 + s * (t1 - t0)), rel=1e-12)


def test_incremental_trig_matches_direct():
    m = BearingModel(race="outer", wavenumber=34, wave_amplitude_m=4e-6)
    f, i = m.pack()
    rng = np.random.default_rng(1)
    y0 = np.zeros(m.state_size)
    y0[:NZ] = rng.uniform(0, 50, NZ)
    y = y0.copy()
    y[:NZ] += rng.uniform(-0.04, 0.04, NZ)
    y[5] += 0.3  # beyond the series range: libm branch
    trig0 = np.empty((4, NZ))
    cb._trig_direct(y0, 0.0, 0.01, f, i, trig0)
    inc = np.empty((4, NZ))
    cb._trig_increment(y, y0, trig0, 0.002, i, inc)
    direct = np.empty((4, NZ))
    cb._trig_direct(y, 0.0, 0.012, f, i, direct)
    np.testing.assert_allclose(inc, direct, atol=2e-14)
    # a second single-order race (inner 17 on top of the outer 34: rows 4-5, docs/faults.md §1)
    from racewave.simulator.models.faults import WavinessSpectrum
    f, i = BearingModel(race="outer", wavenumber=34, wave_amplitude_m=4e-6,
                        inner_waviness=WavinessSpectrum.single(17, 2e-6, 0.3)).pack()
    assert i[cb.I_RACE2] == cb.RACE_INNER
    trig0 = np.zeros((6, NZ))
    cb._trig_direct(y0, 0.05, 0.01, f, i, trig0)
    inc = np.zeros((6, NZ))
    cb._trig_increment(y, y0, trig0, 0.002, i, inc)
    cb._trig_increment2(y, y0, trig0, 0.004, f, i, inc)
    direct = np.zeros((6, NZ))
    cb._trig_direct(y, 0.054, 0.012, f, i, direct)
    np.testing.assert_allclose(inc, direct, atol=2e-14)


@pytest.mark.parametrize("race,n_w,amp_um", [("inner", 17, 4.0), ("outer", 34, 16.0), ("inner", 7, 1.0),
                                             ("inner", 39, 16.0)])
def test_stiffness_series_equal_the_direct_formula(race, n_w, amp_um):
    """The power series of the signed stiffness excitation (stiffness_series, packed in fpar) give the log
    stiffness factor of the direct formula (the logarithms of docs/model.md §3.5, expm1 form) to 1e-13 of the
    factor over the whole sin φ range and lagged loads from the floor to 60 kN. Inner 39 at 16 µm has
    max |e U| = 0.46 > 0.35: no series for P there (direct logarithms), G still by its series."""
    m = BearingModel(race=race, wavenumber=n_w, wave_amplitude_m=amp_um * 1e-6)
    f, i = m.pack()
    assert (f[cb.P_ST_NP] > 0) == (not (race == "inner" and n_w == 39))
    rng = np.random.default_rng(4)
    trig = np.empty((4, NZ))
    phase = rng.uniform(0, 2 * np.pi, NZ)
    trig[2], trig[3] = np.sin(phase), np.cos(phase)
    q = rng.uniform(50.0, 6e4, NZ)
    a = np.array([cb._load_term(x, f) for x in q])
    s0 = np.array([cb._smooth_log_sum(x, race == "inner", f) for x in a])
    g = np.empty(NZ)
    cb._stiffness_g_all(trig, a, s0, f, i, g, np.empty(NZ))
    ref = []
    for j in range(NZ):  # the direct formula: P by its logarithms, G = -n log1p(u_w expm1(log1p(w)/n))
        e = f[cb.P_ST_GAIN] * trig[2, j]
        c1, c2 = f[cb.P_COMPL_ROLLER], f[cb.P_COMPL_RACE]
        w = (0.5 * (c1 + c2) * math.log1p(e * f[cb.P_ST_U1]) - c2 * math.log1p(e * f[cb.P_ST_U2])) / s0[j]
        ref.append(-f[cb.P_EXPONENT] * math.log1p(f[cb.P_ST_UW] * math.expm1(math.log1p(w) / f[cb.P_EXPONENT])))
    ref = np.array(ref)
    np.testing.assert_allclose(g, ref, rtol=0, atol=1e-13 * np.max(np.abs(ref)))
    # and the reference stiffness ratio of the contact (wavy_stiffness_ratio) through the compliance form
    for j in range(0, NZ, 4):
        ratio = cb.wavy_stiffness_ratio(phase[j], q[j], race == "inner", f, int(i[cb.I_STIFFNESS_MODE]), n_w)
        fac = ratio ** (-1.0 / f[cb.P_EXPONENT])
        u = f[cb.P_ST_UW] * (fac - 1.0)
        assert g[j] == pytest.approx(-f[cb.P_EXPONENT] * math.log1p(u), rel=1e-9, abs=1e-15)


@pytest.mark.parametrize("race", ["none", "inner"])
def test_semi_implicit_carry_equals_a_fresh_step(race):
    """advance_bearing_semi_resultants carries the end-of-step sines/cosines and roller pass to the next step
    in its work buffer; stepping with one buffer (carry used, refreshed every CARRY_REFRESH steps) and with a
    fresh zeroed buffer every step (everything evaluated directly) gives the same states and resultants to
    rounding, over more than one refresh period; a changed state or ring is never taken from the carry."""
    m = BearingModel(race=race, wavenumber=17, wave_amplitude_m=4e-6) if race != "none" else BearingModel()
    f, i = m.pack()
    kin0 = np.zeros(cb.N_KIN)
    kin0[cb.K_Z] = 20e-6
    kin0[cb.K_THETADOT] = OMEGA
    s_a = np.zeros(m.state_size)
    cb.initialize_bearing_state(kin0, f, i, s_a)
    s_b = s_a.copy()
    dt = 1e-5
    work = np.zeros(cb.work_size(NZ))
    out_a, out_b, n_a, n_b = np.zeros(cb.N_OUT), np.zeros(cb.N_OUT), np.zeros(NZ), np.zeros(NZ)
    k0, k1 = kin0.copy(), kin0.copy()
    worst = 0.0
    for n in range(cb.CARRY_REFRESH + 100):
        k0[:] = k1
        k1[cb.K_THETA] = OMEGA * (n + 1) * dt
        k1[cb.K_X] = 2e-6 * math.sin(3e3 * (n + 1) * dt)
        assert cb.advance_bearing_semi_resultants(s_a, k0, k1, dt, 1, f, i, work, out_a, n_a) == cb.STATUS_OK
        assert cb.advance_bearing_semi_resultants(s_b, k0, k1, dt, 1, f, i, np.zeros(cb.work_size(NZ)), out_b,
                                                  n_b) == cb.STATUS_OK
        worst = max(worst, np.max(np.abs(out_a - out_b)) / np.max(np.abs(out_b)))
        assert cb.carried_steps(work, NZ) == n % cb.CARRY_REFRESH + 1  # carried, refreshed every CARRY_REFRESH
    assert worst < 1e-11
    np.testing.assert_allclose(s_a, s_b, rtol=1e-11, atol=1e-9)
    # a state changed behind the step's back is evaluated afresh (the carry no longer matches)
    s_c = s_a.copy()
    s_c[NZ] *= 1.01
    s_d = s_c.copy()
    k0[:] = k1
    k1[cb.K_THETA] += OMEGA * dt
    cb.advance_bearing_semi_resultants(s_c, k0, k1, dt, 1, f, i, work, out_a, n_a)
    cb.advance_bearing_semi_resultants(s_d, k0, k1, dt, 1, f, i, np.zeros(cb.work_size(NZ)), out_b, n_b)
    np.testing.assert_array_equal(s_c, s_d)
    np.testing.assert_array_equal(out_a, out_b)


NUMBA_SCRIPT = r"""
import json, numpy as np
from racewave.simulator.models.rig import RigModel, integrate_rig
from racewave.simulator.models.bearing import BearingModel
rig = RigModel(bearing=BearingModel(race="inner", wavenumber=18, wave_amplitude_m=3e-6), radial_load_n=8e3)
rec, info = integrate_rig(rig, n_steps=60)
print(json.dumps({"rec": rec[-1].tolist(), "state": info["bearing_state"].tolist()}))
"""


def test_numba_on_and_off_agree():
    env = jit_environment(os.environ, enabled=False)
    out = subprocess.run([sys.executable, "-c", NUMBA_SCRIPT], env=env, capture_output=True, text=True,
                         timeout=300, check=True)
    pure = json.loads(out.stdout)
    rig = RigModel(bearing=BearingModel(race="inner", wavenumber=18, wave_amplitude_m=3e-6), radial_load_n=8e3)
    rec, info = integrate_rig(rig, n_steps=60)
    np.testing.assert_allclose(rec[-1], pure["rec"], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(info["bearing_state"], pure["state"], rtol=1e-10, atol=1e-12)


# -- bad parameters -------------------------------------------------------------------------------------

@pytest.mark.parametrize("kwargs,match", [
    (dict(wave_amplitude_m=-1e-6), "wave_amplitude_m"),
    (dict(wave_amplitude_m=200e-6), "wave_amplitude_m"),
    (dict(wave_amplitude_m=30e-6, wave_offset_m=30e-6), "wave_amplitude_m"),
    (dict(wavenumber=-2), "wavenumber"),
    (dict(wavenumber=2.5), "wavenumber"),
    (dict(race="middle"), "race"),
    (dict(stiffness_excitation="maybe"), "stiffness_excitation"),
    (dict(traction_a=-0.02), "traction_a"),
    (dict(clearance_m=-1e-3), "clearance_m"),
    (dict(wave_amplitude_m=float("nan")), "wave_amplitude_m"),
    (dict(race="inner", wavenumber=400, wave_amplitude_m=40e-6), "waviness too sharp"),
])
def test_bad_bearing_parameters_raise_clear_errors(kwargs, match):
    with pytest.raises(InputError, match=match):
        BearingModel(**kwargs)


def test_inconsistent_radii_are_refused():
    with pytest.raises(InputError, match="inconsistent radii"):
        BearingGeometry(name="bad", n_elements=17, element_diameter_m=19e-3, pitch_diameter_m=126e-3,
                        inner_race_radius_m=50e-3, outer_race_radius_m=72.5e-3, contact_length_m=0.04)
    # ball bearings run with the Hertz point contact (docs/faults.md §4); a roller geometry without race radii
    # or contact length cannot
    assert BearingModel(geometry="skf-6205").exponent == 1.5
    with pytest.raises(InputError, match="race radii or contact length"):
        BearingModel(geometry=BearingGeometry(name="bare", n_elements=17, element_diameter_m=19e-3,
                                              pitch_diameter_m=126e-3))


def test_bad_rig_parameters():
    with pytest.raises(InputError, match="shaft_hz"):
        RigModel(shaft_hz=-1.0)
    with pytest.raises(InputError, match="macro_step_s"):
        RigModel(macro_step_s=3e-5)  # 33.3 kHz is not a multiple of 20 kHz
    with pytest.raises(InputError, match="omega_max"):
        RigModel(macro_step_s=5e-4, output_rate_hz=2000.0, radial_load_n=3e5)
    with pytest.raises(InputError, match="housing"):
        RigModel(housing="floating")


def test_diverging_integration_raises_with_time_and_state():
    # housing damping far beyond the explicit method's limit Δt c/m < 1 (docs/model.md §5.2)
    rig = RigModel(housing_damping_ns_m=1e8, duration_s=0.05, transient_s=0.0)
    with pytest.raises(SimulationDiverged) as exc:
        integrate_rig(rig)
    err = exc.value
    assert err.time_s is not None and 0 < err.time_s < 0.06
    assert "t = " in str(err) and "x_h=" in str(err)
    assert set(err.state) >= {"x_r", "z_r", "x_h", "z_h"}


def test_advance_reports_nonfinite_state():
    m = BearingModel()
    f, i = m.pack()
    kin = np.zeros(cb.N_KIN)
    kin[cb.K_THETADOT] = OMEGA
    s = np.zeros(m.state_size)
    cb.initialize_bearing_state(kin, f, i, s)
    s[NZ + 3] = np.nan
    kin1 = kin.copy()
    assert cb.advance_bearing(s, kin, kin1, 1e-5, 1, f, i) == cb.STATUS_NONFINITE


def test_stiff_rate_estimate_matches_jacobian():
    """bearing_stiff_rate (used to choose the RK4 sub-steps) ≈ the largest eigenvalue of the rate Jacobian."""
    m = BearingModel()
    f, i = m.pack()
    kin = np.zeros(cb.N_KIN)
    kin[cb.K_Z] = 8e-6
    kin[cb.K_THETADOT] = OMEGA
    s = np.zeros(m.state_size)
    cb.initialize_bearing_state(kin, f, i, s)
    idx = np.r_[NZ:2 * NZ, 3 * NZ:4 * NZ]
    base = np.zeros(4 * NZ + 2)
    cb.bearing_rhs(s, kin, f, i, base)
    jac = np.empty((idx.size, idx.size))
    for col, k in enumerate(idx):
        sp = s.copy()
        h = 1e-7 * max(1.0, abs(s[k]))
        sp[k] += h
        d = np.zeros(4 * NZ + 2)
        cb.bearing_rhs(sp, kin, f, i, d)
        jac[:, col] = (d[idx] - base[idx]) / h
    lam = np.max(-np.linalg.eigvals(jac).real)
    est = cb.bearing_stiff_rate(s, f, i)
    assert est == pytest.approx(lam, rel=0.1)
    assert est * 2.5e-5 < cb.RK4_STABILITY  # the default macro step needs no sub-cycling at this load


def test_initial_state_is_pure_rolling_with_housing_pitch_rate():
    m = BearingModel()
    f, i = m.pack()
    kin = np.zeros(cb.N_KIN)
    kin[cb.K_THETADOT] = OMEGA
    kin[cb.K_BETADOT] = 3.0
    s = np.zeros(m.state_size)
    cb.initialize_bearing_state(kin, f, i, s)
    r_in, r_ou, r_r, r_m = f[cb.P_R_IN], f[cb.P_R_OU], f[cb.P_R_R], f[cb.P_R_M]
    sigd, thrd = s[NZ], s[3 * NZ]
    assert r_in * OMEGA - (r_m * sigd + r_r * thrd) == pytest.approx(0.0, abs=1e-12)
    assert (r_m * sigd - r_r * thrd) - r_ou * 3.0 == pytest.approx(0.0, abs=1e-12)


def test_stiffness_excitation_is_a_minor_refinement():
    """docs/model.md §3.5: the stiffness excitation changes the waviness force line by well under 1 %."""
    from _bearing_bench import bench, line_amplitude

    wpf = 288.79626984126986
    amps = {}
    for mode in ("signed", "off"):
        t, force, _c = bench(BearingModel(race="inner", wavenumber=17, wave_amplitude_m=4e-6,
                                          stiffness_excitation=mode), duration=0.15)
        amps[mode] = line_amplitude(t, force[:, 1], wpf)
    rel = abs(amps["signed"] / amps["off"] - 1)
    assert 1e-5 < rel < 1e-2


def test_optional_roller_lateral_motion_closed_form():
    """P-Eqs.(8), (12): after a lateral step of the inner ring each roller oscillates about the midpoint with
    ω = √(2 K_ry/M_r); the rib forces on the two rings balance the rollers' inertia."""
    m = BearingModel(rib_stiffness_n_m=1e8)
    f, i = m.pack()
    lat = np.zeros(2 * NZ)
    y_in = 2e-6
    omega = math.sqrt(2 * 1e8 / m.roller_mass_kg)
    dt = 2.5e-5
    n = 200
    for _ in range(n):
        assert cb.advance_roller_lateral(lat, y_in, y_in, 0.0, 0.0, dt, 32, f, i) == cb.STATUS_OK
    t = n * dt
    expect = 0.5 * y_in * (1 - math.cos(omega * t))
    np.testing.assert_allclose(lat[:NZ], expect, rtol=1e-4)
    out = np.zeros(2)
    cb.roller_lateral_resultants(lat, y_in, 0.0, f, i, out)
    accel = (1e8 * (y_in - lat[0]) - 1e8 * lat[0]) / m.roller_mass_kg
    assert out[0] + out[1] == pytest.approx(-NZ * m.roller_mass_kg * accel, rel=1e-9)
