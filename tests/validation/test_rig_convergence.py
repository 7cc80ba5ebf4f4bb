"""Long validations of the rig integration (marked slow; CI runs them): step-halving convergence (docs/model.md
§7.5 T9), the whole rig against ``solve_ivp`` on the same right-hand side, and sub-cycling at heavy load."""
import numpy as np
import pytest

from racewave.simulator.run import simulate

pytestmark = pytest.mark.slow


def rms(x):
    return float(np.sqrt(np.mean((x - x.mean()) ** 2)))


CASES = [{}, dict(race="inner", wavenumber=17, amplitude_um=4.0), dict(race="outer", wavenumber=17, amplitude_um=4.0),
         dict(race="inner", wavenumber=34, amplitude_um=8.0, load_kn=40.0)]


@pytest.mark.parametrize("opts", CASES)
def test_halving_the_steps_changes_housing_rms_below_2_percent(opts):
    a = simulate("rig", duration_s=0.4, roller_loads="none", **opts)
    b = simulate("rig", duration_s=0.4, roller_loads="none", macro_step_s=0.5 * a.config["macro_step_s"], **opts)
    for ch in ("housing_acc_x", "housing_acc_z"):
        assert rms(b.signals[ch]) == pytest.approx(rms(a.signals[ch]), rel=0.02), ch


@pytest.mark.parametrize("opts", CASES + [dict(load_kn=150.0)])
def test_semi_implicit_agrees_with_rk4_reference(opts):
    """Default semi-implicit bearing sub-steps vs the RK4 reference at the same macro step: housing RMS within
    the T9 tolerance (measured ≤ 1e-4 relative), waveform difference ≤ 2 % of the RMS (measured ≤ 8e-4)."""
    a = simulate("rig", duration_s=0.4, roller_loads="none", bearing_scheme="rk4", **opts)
    b = simulate("rig", duration_s=0.4, roller_loads="none", bearing_scheme="semi-implicit", **opts)
    for ch in ("housing_acc_x", "housing_acc_z"):
        ref = rms(a.signals[ch])
        assert rms(b.signals[ch]) == pytest.approx(ref, rel=0.02), ch
        assert rms(b.signals[ch] - a.signals[ch]) < 0.02 * ref, ch


def test_rig_scheme_agrees_with_solve_ivp_on_the_same_rhs():
    """Zhai outer DOFs + RK4 bearing (macro-step coupling) vs DOP853 on ``rig_rhs`` (stiffness excitation off)."""
    from racewave.simulator.core import rig as kr
    from racewave.simulator.models.rig import integrate_rig
    from racewave.simulator.models.rig.reference import reference_setup, solve_ivp_reference

    window = 0.01
    base = reference_setup(window)[0]
    n = int(round(window / base.macro_step_s))
    az_ref, ax_ref, *_ = solve_ivp_reference(window, "DOP853", 1e-9, n + 1)
    rec, _info = integrate_rig(base, n_steps=n)
    keep = slice(n // 10, None)
    for ours, ref in ((rec[:, kr.C_AZH], az_ref), (rec[:, kr.C_AXH], ax_ref)):
        err = np.sqrt(np.mean((ours[keep] - ref[keep]) ** 2)) / np.std(ref[keep])
        assert err < 0.02


@pytest.mark.parametrize("scheme", ["rk4", "semi-implicit"])
def test_heavy_load_sub_cycles_and_matches_stribeck(scheme):
    # 150 kN on the rotor -> 75 kN on the DE bearing: λ ≈ 3e5 1/s needs several RK4 sub-steps per macro step;
    # the semi-implicit scheme stays at one
    r = simulate("rig", duration_s=0.2, load_kn=150.0, bearing_scheme=scheme)
    if scheme == "rk4":
        assert r.scalars["substeps_mean"] > 2.0
    else:
        assert r.scalars["substeps_mean"] == 1.0
    loads = np.vstack([r.signals[c] for c in r.signals if c.startswith("roller_load_")])
    # the largest roller load over a cage revolution equals the static Stribeck value (docs/model.md §7.5 T4)
    assert loads.max() == pytest.approx(r.scalars["static_q_max_n"], rel=0.03)
    assert r.scalars["static_q_max_n"] == pytest.approx(18e3, rel=0.03)
